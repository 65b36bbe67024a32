"""The force kernel's stages launched one after another, the outline points' holds on the
bodies found one thread a point (Stepper.set_staged_forces, body_contact.Holds: the GPU's
candidate), against one launch in which each floe's thread does it all: bit for bit the
same motion on each device, with a box hull ploughing through circles and squares between
two walls, on one rate and on the multirate listed short steps."""

import numpy as np
import pytest

from solver.dem import ContactSettings, FloeDEM

from helpers.dem import DEVICES, RHO_I
from helpers.meshes import box_mesh

STIFF = ContactSettings(stiffness_from="modulus", youngs_modulus_pa=203.335e6)
HULL_SPEED_M_S = 0.3


def ploughed_field(device, staged, **kwargs):
    """Circles and squares of 5 cm radius on a 0.12 m lattice ahead of a 1 m by 0.6 m box
    moving into them at HULL_SPEED_M_S, between walls at y = +-0.6 m; `staged`: the force
    kernel's stages one launch each."""
    rng = np.random.default_rng(11)
    gx, gy = np.meshgrid(np.arange(0.56, 1.6, 0.12), np.arange(-0.48, 0.49, 0.12))
    xy = np.column_stack([gx.ravel(), gy.ravel()]) + rng.uniform(-0.01, 0.01, (gx.size, 2))
    n = len(xy)
    sides = np.where(np.arange(n) % 2 == 0, 0, 4)
    dem = FloeDEM(xy, rng.uniform(-0.4, 0.4, n), sides, np.full(n, 0.05), 0.03, RHO_I,
                  device=device, mesh_moving=True, **kwargs)
    dem.stepper.set_staged_forces(staged)
    dem.bodies.set_mesh(*box_mesh((-0.5, -0.3, -0.1), (0.5, 0.3, 0.1)))
    dem.bodies.set_mesh_pose((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), (HULL_SPEED_M_S, 0.0, 0.0))
    for y in (-0.6, 0.6):
        dem.bodies.add_plane((0.0, y, 0.0), (0.0, -np.sign(y), 0.0))
    return dem


def same_motion(a, b):
    for key, value in a.state.arrays().items():
        np.testing.assert_array_equal(value, b.state.arrays()[key], err_msg=key)
    np.testing.assert_array_equal(a.bodies.mesh_wrench_sum.numpy(), b.bodies.mesh_wrench_sum.numpy())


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
