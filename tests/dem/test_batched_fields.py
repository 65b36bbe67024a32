"""Several ice fields batched in one DEM (FloeModel's `field`): laid over one another in the
same box, they never meet, and each steps bit for bit as it does alone, on every device,
through the graph replay, the sleep checks and the multirate short steps; with a hull in
each field at its own pose and the far field frozen about it, each field's floes, hull
load, frozen floes and wall reactions are its own."""

import dataclasses
import math

import numpy as np
import pytest

from solver.dem import ContactSettings, FloeDEM

from helpers.dem import DEVICES, RHO_I
from helpers.meshes import box_mesh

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


def make_dem(device, seeds, mode, field=True, hull=False):
    """The fields of `seeds` in one DEM (field k: seeds[k]) in one walled box (`hull`: and a
    moving box hull with sharp edges, edge contact on)."""
    parts = [field_layout(s) for s in seeds]
    xy = np.concatenate([p[0] for p in parts])
    n = len(xy)
    kwargs = {}
    if mode == "multirate":
        kwargs = dict(contact=STIFF, interval_s=0.01, cull=True, dt_safety=0.2)
    if hull:
        kwargs.update(contact=dataclasses.replace(kwargs.get("contact", ContactSettings()),
                                                  hull_edge_contact=True),
                      interval_s=0.01, cull=True, mesh_moving=True)
    dem = FloeDEM(xy, np.concatenate([p[1] for p in parts]), [4] * n, SIDE / math.sqrt(2), 0.03,
                  RHO_I, device=device, field=np.repeat(np.arange(len(seeds)), N) if field else None,
                  **kwargs)
    if hull:
        dem.bodies.set_mesh(*box_mesh((-0.4, -0.25, -0.2), (0.4, 0.25, 0.2)))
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


def hull_pose(seed: int, t_s: float):
    """Field `seed`'s hull at t_s: a box at 0.4 m/s on a course and yaw rate of its own
    (position, quaternion xyzw, velocity, angular velocity)."""
    rng = np.random.default_rng(100 + seed)
    y0, course, rate = rng.uniform(0.8, 2.6), rng.uniform(-0.3, 0.3), rng.uniform(-0.4, 0.4)
    heading = course + rate * t_s
    speed = 0.4
    pos = (-0.75 + speed * t_s * math.cos(course), y0 + speed * t_s * math.sin(course), 0.0)
    quat = (0.0, 0.0, math.sin(0.5 * heading), math.cos(0.5 * heading))
    return pos, quat, (speed * math.cos(course), speed * math.sin(course), 0.0), (0.0, 0.0, rate)


def tow_hulls(dem, seeds, intervals=120):
    """Each field's hull set at its pose every coupling interval, as a case's ship sets it,
    and the far field frozen about it (beyond 0.8 m of the hull, 0.3 m behind its stern);
    the hull loads of every interval (one row a field), the frozen counts, and the state."""
    loads, frozen = [], []
    for k in range(intervals):
        poses = [hull_pose(s, dem.state.time) for s in seeds]
        dem.bodies.set_mesh_poses(*(np.array([p[c] for p in poses]) for c in range(4)))
        heading = [2.0 * math.atan2(p[1][2], p[1][3]) for p in poses]
        dem.stepper.freeze_far_field([p[0][:2] for p in poses], heading, 0.4, 0.25, 0.3, 0.8)
        frozen.append(dem.state.frozen.numpy().reshape(len(seeds), -1).sum(1))
        dem.stepper.run(dem.stepper.steps_per_interval, graph_steps=dem.stepper.steps_per_interval)
        loads.append(dem.bodies.take_mesh_loads(dem.state.steps))
    return loads, np.array(frozen), dem.state.arrays()


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("mode", ["graph", "multirate"])
def test_each_batched_field_meets_its_own_hull_as_it_does_alone(device, mode):
    """Three fields, each towed through by a box hull on its own course, the far field
    frozen about it: field k's floes, its hull's load (force, torque, zones, contacts)
    every interval, its frozen floes and its walls' reactions are bit for bit those of
    field k alone with its hull."""
    dem = make_dem(device, SEEDS, mode, hull=True)
    loads, frozen, state = tow_hulls(dem, SEEDS)
    assert frozen.min() > 0 and (np.diff(frozen, axis=0) < 0).any()   # held, and let go
    walls = dem.bodies.body_force.numpy().reshape(len(SEEDS), -1, 3)
    touched = (np.array([step["contacts"] for step in loads]) > 0).sum(0)
    assert touched.min() >= 20, touched           # every hull met floes in 20 of its 120 intervals
    for k, seed in enumerate(SEEDS):
        own = make_dem(device, (seed,), mode, hull=True)
        own_loads, own_frozen, own_state = tow_hulls(own, (seed,))
        assert np.array_equal(frozen[:, k], own_frozen[:, 0])
        part = slice(k * N, (k + 1) * N)
        for name in ("x", "q", "v", "w"):
            assert np.array_equal(state[name][part], own_state[name]), (k, name)
        for step, own_step in zip(loads, own_loads):
            for name in ("force", "torque", "zone_force", "contacts"):
                assert np.array_equal(step[name][k], own_step[name][0]), (k, name)
        assert np.array_equal(walls[k], own.bodies.body_force.numpy())
        # and the single-field reading gives the same
        assert np.array_equal(own.bodies.mesh_orientation.numpy()[0],
                              dem.bodies.mesh_orientation.numpy()[k])


def test_mesh_poses_are_one_per_field_or_one_for_all():
    dem = make_dem("cpu", SEEDS, "graph", hull=True)
    pose = hull_pose(3, 0.0)
    dem.bodies.set_mesh_pose(*pose)                    # one for all
    assert np.array_equal(dem.bodies.mesh_orientation.numpy(), np.tile(pose[1], (3, 1)))
    with pytest.raises(ValueError, match=r"one per field \(3\) or one for all"):
        dem.bodies.set_mesh_poses(*(np.array([p] * 2) for p in pose))
    with pytest.raises(ValueError, match="the model has 3 fields"):
        dem.bodies.take_mesh_load(dem.state.steps)
    with pytest.raises(ValueError, match=r"far-field freeze: ships: one per field \(3\) or one for all"):
        dem.stepper.freeze_far_field([[0.0, 0.0]] * 2, [0.0, 0.0], 0.4, 0.25, 0.3, 0.8)
    # a row for all beside a row a field: each is spread on its own
    dem.bodies.set_mesh_poses([pose[0]] * 3, [pose[1]] * 3, pose[2], pose[3])
    dem.stepper.freeze_far_field([[0.0, 0.0]] * 3, 0.1, 0.4, 0.25, 0.3, 0.8)
