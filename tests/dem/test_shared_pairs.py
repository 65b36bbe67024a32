"""Each floe pair evaluated once and gathered by both floes (floe_contact.find_floe_pairs)
against each floe evaluating all its pairs itself (Stepper.shared_pairs False, the one
evaluation the DEM had before): bit for bit the same motion, including where the shared
tables overflow (a large floe among many small ones), where the two floes of a pair
remember it differently (a frozen floe let go) and on the multirate listed short steps."""

import math

import numpy as np
import pytest

from solver.dem import ContactSettings, FloeDEM
from solver.dem.constants import MAX_NEIGHBOURS, PAIR_SLOTS

from helpers.dem import DEVICES, RHO_I

SIDE, PITCH, BIG_R = 0.1, 0.115, 0.7
STIFF = ContactSettings(stiffness_from="modulus", youngs_modulus_pa=203.335e6)


def pile(device, shared, **kwargs):
    """Squares of 0.1 m on a 0.115 m lattice in a walled box, around a 0.7 m disk (floe 0)
    that pushes on a ring of them, every floe moving at up to 0.3 m/s."""
    rng = np.random.default_rng(7)
    k = 20
    ij = np.stack(np.meshgrid(np.arange(k), np.arange(k)), -1).reshape(-1, 2)
    xy = (ij - (k - 1) / 2) * PITCH + rng.uniform(-0.01, 0.01, ij.shape)
    # the ring: squares whose centres are within a half side of the disk's edge overlap it
    xy = xy[np.hypot(*xy.T) > BIG_R - 0.02]
    xy = np.vstack([[0.0, 0.0], xy])
    n = len(xy)
    radius = np.full(n, SIDE / math.sqrt(2))
    radius[0] = BIG_R
    sides = np.full(n, 4)
    sides[0] = 0
    dem = FloeDEM(xy, rng.uniform(-0.4, 0.4, n), sides, radius, 0.03, RHO_I, device=device,
                  **kwargs)
    dem.stepper.shared_pairs = shared
    half = (k / 2 + 0.5) * PITCH
    for point, normal in (((-half, 0, 0), (1, 0, 0)), ((half, 0, 0), (-1, 0, 0)),
                          ((0, -half, 0), (0, 1, 0)), ((0, half, 0), (0, -1, 0))):
        dem.bodies.add_plane(point, normal)
    v = np.zeros((n, 3))
    v[:, :2] = rng.uniform(-0.3, 0.3, (n, 2))
    dem.state.v.assign(v)
    return dem


def same_motion(a, b):
    for key, value in a.state.arrays().items():
        np.testing.assert_array_equal(value, b.state.arrays()[key], err_msg=key)


@pytest.mark.parametrize("device", DEVICES)
def test_overflowing_tables_graph_replay(device):
    """Floe 0, the disk, has more neighbours than the neighbour table (MAX_NEIGHBOURS) and
    more contacts with higher floes than its pair slots (PAIR_SLOTS): it evaluates its
    pairs alone, and the ring's floes evaluate their pairs with it themselves."""
    shared, alone = pile(device, True), pile(device, False)
    shared.stepper.step(1)
    store = shared.stepper._pairs
    assert store.n_near.numpy()[0] == -1 and store.n_pairs.numpy()[0] == -1
    assert int(shared.state.n_contacts.numpy()[0]) > max(MAX_NEIGHBOURS, PAIR_SLOTS)
    alone.stepper.step(1)
    for dem in (shared, alone):
        dem.stepper.run(600, graph_steps=50)
    assert int(shared.state.n_contacts.numpy().sum()) > 100   # still a pile
    same_motion(shared, alone)


@pytest.mark.parametrize("device", DEVICES)
def test_frozen_neighbours_let_go(device):
    """Frozen floes touch the ones stepped but are not stepped themselves, and forget their
    contacts; let go, they remember their pairs otherwise than their neighbours do, for
    which the shared tables mark the pair unshared and the higher floe evaluates it."""
    shared, alone = pile(device, True), pile(device, False)
    mask = np.zeros(shared.model.n, bool)
    mask[1::3] = True
    unshared = 0
    for dem in (shared, alone):
        dem.stepper.step(100)
        dem.stepper.freeze(mask)
        dem.stepper.step(50)
        dem.stepper.release(mask)
        dem.stepper._update_sleep()    # the let-go floes that are touched wake at once
    for _ in range(20):
        shared.stepper.step(1)
        alone.stepper.step(1)
        store = shared.stepper._pairs
        counts = store.n_pairs.numpy()
        kinds = store.kind.numpy()
        used = np.arange(PAIR_SLOTS)[None, :] < counts[:, None]
        unshared += int(((kinds & 2) != 0)[used].sum())
    assert unshared > 0
    same_motion(shared, alone)


def test_multirate_listed_short_steps():
    """The stiff floes' multirate path on the CPU (sleep checks, listed short steps)."""
    shared = pile("cpu", True, contact=STIFF, interval_s=0.01, cull=True, dt_safety=0.2)
    alone = pile("cpu", False, contact=STIFF, interval_s=0.01, cull=True, dt_safety=0.2)
    assert shared.stepper.coarse_ratio > 1
    for dem in (shared, alone):
        for _ in range(30):
            dem.stepper.run(dem.stepper.steps_per_interval, graph_steps=dem.stepper.steps_per_interval)
    same_motion(shared, alone)
