"""The force kernel's stages launched one after another, the outline points' holds on the
bodies found one thread a point (Stepper.set_staged_forces, body_contact.Holds: the GPU's
candidate), against one launch in which each floe's thread does it all: bit for bit the
same motion on each device, with a box hull ploughing through circles and squares between
two walls, on one rate and on the multirate listed short steps."""

import pytest

from helpers.dem import DEVICES
from helpers.plough import STIFF, ploughed_field, same_motion


@pytest.mark.parametrize("device", DEVICES)
def test_staged_forces_give_the_one_launchs(device):
    """One rate, graph replay: the hull pushes into the field for 0.3 s."""
    staged, one = ploughed_field(device, True), ploughed_field(device, False)
    for dem in (staged, one):
        dem.stepper.run(int(0.3 / dem.stepper.dt), graph_steps=50)
    assert int(staged.bodies.mesh_contacts.numpy().sum()) > 100     # the hull met the floes
    same_motion(staged, one)


@pytest.mark.parametrize("device", DEVICES)
def test_staged_forces_on_the_multirate_steps(device):
    """Stiff contacts: long and short steps (the CPU's listed ones), sleep checks."""
    kwargs = dict(contact=STIFF, interval_s=0.01, cull=True, dt_safety=0.2)
    staged, one = ploughed_field(device, True, **kwargs), ploughed_field(device, False, **kwargs)
    assert staged.stepper.coarse_ratio > 1
    for dem in (staged, one):
        for _ in range(12):
            dem.stepper.run(dem.stepper.steps_per_interval, graph_steps=dem.stepper.steps_per_interval)
    assert int(staged.bodies.mesh_contacts.numpy().sum()) > 100
    same_motion(staged, one)
