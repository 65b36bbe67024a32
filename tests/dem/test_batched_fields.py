"""Several ice fields batched in one DEM (FloeModel's `field`): laid over one another in the
same box, they never meet, and each steps bit for bit as it does alone, on every device,
through the graph replay, the sleep checks and the multirate short steps."""

import math

import numpy as np
import pytest

from solver.dem import ContactSettings, FloeDEM

from helpers.dem import DEVICES, RHO_I

N, SIDE, COVER = 120, 0.2, 0.40
PITCH = SIDE / math.sqrt(COVER)
K = int(math.ceil(math.sqrt(N)))
SEEDS = (3, 4, 5)
# the stiff floes of the E sweep (203 MPa): short contact steps beside the long water step
STIFF = ContactSettings(stiffness_from="modulus", youngs_modulus_pa=203.335e6)


def field_layout(seed: int):
    """One field: N squares on a jittered lattice at 40 %, random yaw and velocities of up to
    0.2 m/s (x, yaw, velocities)."""
    rng = np.random.default_rng(seed)
    ij = np.stack(np.meshgrid(np.arange(K), np.arange(K)), -1).reshape(-1, 2)[:N]
    xy = ij * PITCH + rng.uniform(-0.05, 0.05, (N, 2)) * PITCH
    v = np.zeros((N, 3))
    v[:, :2] = rng.uniform(-0.2, 0.2, (N, 2))
    return xy, rng.uniform(-0.3, 0.3, N), v


def make_dem(device, seeds, mode, field=True):
    """The fields of `seeds` in one DEM (field k: seeds[k]) in one walled box."""
    parts = [field_layout(s) for s in seeds]
    xy = np.concatenate([p[0] for p in parts])
    n = len(xy)
    kwargs = {}
    if mode == "multirate":
        kwargs = dict(contact=STIFF, interval_s=0.01, cull=True, dt_safety=0.2)
    dem = FloeDEM(xy, np.concatenate([p[1] for p in parts]), [4] * n, SIDE / math.sqrt(2), 0.03,
                  RHO_I, device=device, field=np.repeat(np.arange(len(seeds)), N) if field else None,
                  **kwargs)
    lo, hi = -PITCH, (K + 0.5) * PITCH
    for point, normal in (((lo, 0, 0), (1, 0, 0)), ((hi, 0, 0), (-1, 0, 0)),
                          ((0, lo, 0), (0, 1, 0)), ((0, hi, 0), (0, -1, 0))):
        dem.bodies.add_plane(point, normal)
    dem.state.v.assign(np.concatenate([p[2] for p in parts]))
    return dem


def advance(dem, mode):
    if mode == "multirate":
        assert dem.stepper.coarse_ratio > 1      # short contact steps inside the long ones
        for _ in range(40):                      # 40 coupling intervals, as a case runs them
            dem.stepper.run(dem.stepper.steps_per_interval, graph_steps=dem.stepper.steps_per_interval)
    else:
        dem.stepper.run(1500, graph_steps=50)
    return dem.state.arrays()


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("mode", ["graph", "multirate"])
def test_each_batched_field_steps_bit_for_bit_as_it_does_alone(device, mode):
    batched = advance(make_dem(device, SEEDS, mode), mode)
    alone = [advance(make_dem(device, (s,), mode), mode) for s in SEEDS]
    start = np.concatenate([field_layout(s)[0] for s in SEEDS])
    moved = np.abs(batched["x"][:, :2] - start).max()
    assert moved > 0.05, moved                    # the floes did move and collide
    for k, own in enumerate(alone):
        part = slice(k * N, (k + 1) * N)
        for name in ("x", "q", "v", "w"):
            assert np.array_equal(batched[name][part], own[name]), (k, name)


@pytest.mark.parametrize("device", DEVICES)
def test_the_same_floes_as_one_field_do_meet(device):
    """The control: without `field` the three layouts overlap and collide (deep overlaps at
    once), so the fields' separation above is the grouping's doing."""
    one = advance(make_dem(device, SEEDS, "graph", field=False), "graph")
    own = advance(make_dem(device, SEEDS[:1], "graph"), "graph")
    assert not np.array_equal(one["x"][:N], own["x"])


def test_a_field_index_per_floe_is_required():
    with pytest.raises(ValueError, match="field: one index >= 0 per floe"):
        FloeDEM([[0.0, 0.0], [1.0, 0.0]], [0.0, 0.0], [4, 4], 0.2, 0.03, RHO_I, device="cpu",
                field=[0, -1])
