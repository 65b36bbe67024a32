"""The floe DEM's stepping: determinism, divergence, CPU against CUDA, graph replay, culling,
freezing and multirate steps, on every Warp device present."""

import math

import numpy as np
import pytest
import warp as wp

from solver.dem import ContactSettings, DivergenceError, FloeDEM
from solver.dem.stepper import Stepper

from helpers.dem import DEVICES, RHO_I, STILL, H
from helpers.meshes import box_mesh


@pytest.mark.parametrize("device", DEVICES)
def test_same_run_twice_is_bitwise_identical(device):
    rng = np.random.default_rng(1)
    xy = np.column_stack([np.arange(40) % 8 * 0.3, np.arange(40) // 8 * 0.3])
    def run():
        dem = FloeDEM(xy, rng.uniform(0, 1, 40) * 0 + np.arange(40) * 0.1, [4] * 40, [0.15] * 40,
                      H, RHO_I, device=device)
        dem.bodies.add_plane((-0.2, 0.0, 0.0), (1.0, 0.0, 0.0))
        dem.bodies.add_plane((2.4, 0.0, 0.0), (-1.0, 0.0, 0.0), velocity=(-0.05, 0.0, 0.0))
        dem.bodies.add_plane((0.0, -0.2, 0.0), (0.0, 1.0, 0.0))
        dem.bodies.add_plane((0.0, 1.7, 0.0), (0.0, -1.0, 0.0))
        dem.stepper.step(300)
        return dem.state.arrays(), dem.bodies.body_force.numpy()
    (a, fa), (b, fb) = run(), run()
    for k in a:
        assert np.array_equal(a[k], b[k]), k
    assert np.array_equal(fa, fb)


@pytest.mark.parametrize("device", DEVICES)
def test_far_too_large_time_step_stops_with_the_floe_and_time(device):
    dem = FloeDEM([[0.0, 0.0], [0.3, 0.0]], [0.0, 0.0], [4, 4], [0.2, 0.2], H, RHO_I,
                  device=device, dt=0.5)
    v = np.zeros((2, 3))
    v[0, 0] = 1.0
    dem.state.v.assign(v)
    with pytest.raises(DivergenceError, match=r"floe \d+: .* at t = [0-9.]+ s"):
        for _ in range(50):
            dem.stepper.step()
            dem.diagnostics.check(dem.stepper.dt)


def boxed_field(device, n=500, seed=3):
    """n squares at 40 % in a walled box, with random velocities of up to 0.2 m/s."""
    side = 0.2
    pitch = side / math.sqrt(0.40)
    k = int(math.ceil(math.sqrt(n)))
    ij = np.stack(np.meshgrid(np.arange(k), np.arange(k)), -1).reshape(-1, 2)[:n]
    rng = np.random.default_rng(seed)
    dem = FloeDEM(ij * pitch, rng.uniform(-0.3, 0.3, n), [4] * n, side / math.sqrt(2), 0.03,
                  RHO_I, device=device)
    lo, hi = -pitch / 2, (k - 0.5) * pitch
    for point, normal in (((lo, 0, 0), (1, 0, 0)), ((hi, 0, 0), (-1, 0, 0)),
                          ((0, lo, 0), (0, 1, 0)), ((0, hi, 0), (0, -1, 0))):
        dem.bodies.add_plane(point, normal)
    v = np.zeros((n, 3))
    v[:, :2] = rng.uniform(-0.2, 0.2, (n, 2))
    dem.state.v.assign(v)
    return dem


def aggregates(dem):
    v, f = dem.state.v.numpy(), dem.state.force.numpy()
    m = dem.model.mass.numpy()
    return {"momentum": np.abs((m[:, None] * v).sum(0)[:2]).sum(),
            "kinetic": float(0.5 * (m * (v ** 2).sum(1)).sum()),
            "horizontal_force": float(np.linalg.norm(f[:, :2], axis=1).mean()),
            "contacts": int(dem.state.n_contacts.numpy().sum())}


@pytest.mark.skipif(not wp.is_cuda_available(), reason="needs a CUDA device")
def test_cpu_and_cuda_agree_on_a_500_floe_field():
    """Per floe to 1e-9 m over the first 20 steps; aggregates within 1 % after 2000."""
    cpu, gpu = boxed_field("cpu"), boxed_field("cuda:0")
    cpu.stepper.step(20)
    gpu.stepper.step(20)
    assert np.abs(cpu.state.x.numpy() - gpu.state.x.numpy()).max() < 1e-9
    cpu.stepper.step(1980)
    gpu.stepper.run(1980)
    a, b = aggregates(cpu), aggregates(gpu)
    assert a["contacts"] > 0
    for key in ("kinetic", "horizontal_force"):
        assert b[key] == pytest.approx(a[key], rel=0.01), key
    total_p = (cpu.model.mass.numpy() * np.linalg.norm(cpu.state.v.numpy(), axis=1)).sum()
    assert abs(a["momentum"] - b["momentum"]) < 0.01 * total_p
    assert abs(a["contacts"] - b["contacts"]) <= 0.02 * a["contacts"] + 2


@pytest.mark.parametrize("device", DEVICES)
def test_graph_replay_matches_step_by_step(device):
    """A captured graph (hash-grid rebuild included) gives bitwise the same run, long enough
    for floes to cross grid cells (0.2 m/s for 7 s against 0.28 m cells)."""
    a, b = boxed_field(device, n=200), boxed_field(device, n=200)
    a.stepper.step(2000)
    b.stepper.run(2000, graph_steps=50)
    assert b.state.steps == 2000
    moved = np.abs(a.state.x.numpy() - boxed_field(device, n=200).state.x.numpy())[:, :2].max()
    assert moved > 0.3
    assert np.array_equal(a.state.x.numpy(), b.state.x.numpy())


@pytest.mark.parametrize("device", DEVICES)
def test_culling_resting_floes_leaves_the_result_unchanged(device):
    """A wall sweeping into a resting field: with culling, floes far from it sleep, yet
    every floe ends within 1e-9 m of the unculled run (rest speed 1e-6 m/s, equilibrium
    force 1e-9 m g: the margins the culling drops)."""
    def run(cull):
        n = 300
        k = 30
        ij = np.stack(np.meshgrid(np.arange(k), np.arange(n // k)), -1).reshape(-1, 2)
        dem = FloeDEM(ij * 0.25, np.zeros(n), [4] * n, 0.1, 0.03, RHO_I, device=device, cull=cull)
        dem.bodies.add_plane((-0.3, 0.0, 0.0), (1.0, 0.0, 0.0), velocity=(0.3, 0.0, 0.0))
        asleep = 0
        for _ in range(20):
            dem.stepper.step(int(0.1 / dem.stepper.dt))
            asleep = max(asleep, int((dem.state.awake.numpy() == 0).sum()))
        return dem.state.x.numpy(), asleep, int((dem.state.v.numpy()[:, 0] > 0.01).sum())

    x_all, _, moving = run(False)
    x_cull, asleep, _ = run(True)
    assert moving > 20          # the wall has swept floes along
    assert asleep > 150         # most of the field slept some of the time
    assert np.abs(x_cull - x_all).max() < 1e-9


@pytest.mark.parametrize("device", DEVICES)
def test_culling_in_captured_graphs_leaves_the_result_unchanged(device):
    """The coupled solver's path: a hull (a box mesh) moved by its owner through a resting
    field, stepped by captured-graph replay. Culling must engage there too (one sleep check
    per graph) and every floe must end within 1e-9 m of the unculled run."""
    def run(cull):
        n = 300
        k = 30
        ij = np.stack(np.meshgrid(np.arange(k), np.arange(n // k)), -1).reshape(-1, 2)
        dem = FloeDEM(ij * 0.25, np.zeros(n), [4] * n, 0.1, 0.03, RHO_I, device=device,
                      cull=cull, mesh_moving=True)
        dem.bodies.set_mesh(*box_mesh((-0.3, -0.4, -0.2), (0.3, 0.4, 0.2)))
        speed = 0.3
        dt = dem.stepper.dt
        n_sub = 2 * max(1, int(0.01 / dt / 2))
        asleep = 0
        for s in range(200):
            dem.bodies.set_mesh_pose((-0.5 + speed * s * n_sub * dt, 1.1, 0.0), (0.0, 0.0, 0.0, 1.0),
                                     (speed, 0.0, 0.0))
            dem.stepper.run(n_sub, graph_steps=n_sub)
            asleep = max(asleep, int((dem.state.awake.numpy() == 0).sum()))
        v = dem.state.v.numpy()
        return dem.state.x.numpy(), asleep, int((np.linalg.norm(v, axis=1) > 0.01).sum())

    x_all, _, moving = run(False)
    x_cull, asleep, _ = run(True)
    assert moving > 5           # the box has pushed floes along
    assert asleep > 150         # most of the field slept some of the time
    assert np.abs(x_cull - x_all).max() < 1e-9


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("stiffness", [1e3, 3e4])
def test_a_frozen_floe_stays_put_and_turns_back_a_floe_that_hits_it(device, stiffness):
    """Stepper.freeze (the far-wake cut-off of a channel tow): the frozen floe keeps its
    position bit for bit through a hit, with culling on and by graph replay (nothing wakes
    it), while the floe that hits it rebounds, slower than it came: a fixed obstacle. At
    3e4 N/m the contact step is a few times shorter than the heave step: two rates, the
    listed short steps and the sleep check every few long steps."""
    contact = ContactSettings(restitution=0.5, friction_ice_ice=0.0, normal_stiffness_n_m=stiffness)
    width = 2 * 0.2 * math.cos(math.pi / 4)
    dem = FloeDEM([[0.0, 0.0], [width + 0.05, 0.0]], [0.0, 0.0], [4, 4], [0.2, 0.2], H, RHO_I,
                  water=STILL, contact=contact, device=device, interval_s=0.01, cull=True)
    stepper, state = dem.stepper, dem.state
    n_sub = stepper.steps_per_interval
    assert stepper.coarse_ratio == 1 if stiffness < 1e4 else 1 < stepper.coarse_ratio < stepper.cull_interval
    v = np.zeros((2, 3))
    v[1, 0] = -0.1
    state.v.assign(v)
    assert stepper.freeze(np.array([True, False])) == 1
    assert stepper.freeze(np.array([True, False])) == 1     # freezing again changes nothing
    x_frozen = state.x.numpy()[0].copy()
    hit = False
    for _ in range(150):
        stepper.run(n_sub, graph_steps=n_sub)
        hit = hit or int(state.n_contacts.numpy()[1]) > 0
    assert hit
    assert np.array_equal(state.x.numpy()[0], x_frozen)
    assert state.awake.numpy()[0] == 0
    assert 0.0 < state.v.numpy()[1, 0] < 0.1


@pytest.mark.parametrize("device", DEVICES)
def test_a_released_floe_is_pushed_again(device):
    """Stepper.release (the far-field cut-off's return): a frozen floe let go is at rest
    and asleep, and the next floe that hits it wakes it and pushes it on (momentum shared:
    the pair's x momentum after the hit within 2 % of what came in, water drag in between)."""
    contact = ContactSettings(restitution=0.5, friction_ice_ice=0.0, normal_stiffness_n_m=1e3)
    width = 2 * 0.2 * math.cos(math.pi / 4)
    dem = FloeDEM([[0.0, 0.0], [width + 0.05, 0.0]], [0.0, 0.0], [4, 4], [0.2, 0.2], H, RHO_I,
                  water=STILL, contact=contact, device=device, interval_s=0.01, cull=True)
    stepper, state = dem.stepper, dem.state
    n_sub = stepper.steps_per_interval
    assert stepper.freeze(np.array([True, False])) == 1
    assert stepper.release(np.array([False, True])) == 1     # not frozen: nothing to let go
    assert stepper.release(np.array([True, False])) == 0
    assert state.awake.numpy()[0] == 0 and state.v.numpy()[0, 0] == 0.0
    v = np.zeros((2, 3))
    v[1, 0] = -0.1
    state.v.assign(v)
    p_in = float(dem.model.mass.numpy()[1]) * -0.1
    for _ in range(100):
        stepper.run(n_sub, graph_steps=n_sub)
    vx = state.v.numpy()[:, 0]
    assert state.awake.numpy()[0] == 1 and vx[0] < -0.01
    assert float(dem.model.mass.numpy() @ vx) == pytest.approx(p_in, rel=0.02)


def _stiff_sparse_run(multirate, device, seconds=1.5, start_s=0.0):
    """A box hull pushed at 0.3 m/s through a sparse field of stiff floes (E = 200 MPa:
    a 5e-5 s contact step, 100 times shorter than the floes' heave step), from where it is
    at start_s (it meets the first floe at about 0.4 s)."""
    rng = np.random.default_rng(7)
    pts = np.column_stack([rng.uniform(0.0, 3.0, 160), rng.uniform(-0.6, 0.6, 160)])
    keep = [0]
    for k in range(1, len(pts)):   # at least 0.05 m between rims (radius 0.1 m)
        if np.min(np.linalg.norm(pts[keep] - pts[k], axis=1)) > 0.25:
            keep.append(k)
    pts = pts[keep]
    contact = ContactSettings(stiffness_from="modulus", youngs_modulus_pa=200e6)
    interval = 0.01
    dem = FloeDEM(pts, np.zeros(len(pts)), [0] * len(pts), 0.1, 0.02, RHO_I, contact=contact,
                  device=device, interval_s=interval, multirate=multirate, cull=True,
                  mesh_moving=True)
    dem.bodies.set_mesh(*box_mesh((-0.3, -0.25, -0.2), (0.3, 0.25, 0.2)))
    n_sub = dem.stepper.steps_per_interval
    force = []
    for s in range(int(seconds / interval)):
        dem.bodies.set_mesh_pose((-0.5 + 0.3 * (start_s + s * interval), 0.0, 0.0), (0.0, 0.0, 0.0, 1.0),
                                 (0.3, 0.0, 0.0))
        dem.stepper.run(n_sub, graph_steps=n_sub)
        force.append(dem.bodies.take_mesh_load(dem.state.steps)["force"][0])
    return dem, np.array(force)


@pytest.mark.parametrize("device", DEVICES)
def test_multirate_stepping_matches_one_short_step_for_all(device):
    """Multirate (free floes on their long heave step, floes near contacts on the short
    contact step) against every floe on the short step: the box's mean resistance agrees
    within 2 % and every floe ends within 2 mm (the long step's error in the free floes'
    drift; measured 0.2 % and 0.3 mm on the CPU)."""
    one, f_one = _stiff_sparse_run(False, device)
    two, f_two = _stiff_sparse_run(True, device)
    assert two.stepper.coarse_ratio >= 20 and one.stepper.coarse_ratio == 1
    assert (np.abs(f_one) > 0).sum() > 20              # the box has met floes
    assert f_two.mean() == pytest.approx(f_one.mean(), rel=0.02)
    assert np.abs(two.state.x.numpy() - one.state.x.numpy()).max() < 2e-3



def _assert_same_runs(one, other):
    """Two (state arrays, box forces) of _stiff_sparse_run, bit for bit, the box having met
    floes."""
    (a, fa), (b, fb) = one, other
    assert (np.abs(fa) > 0).sum() >= 3
    assert np.array_equal(fa, fb)
    for k in a:
        assert np.array_equal(a[k], b[k]), k


def test_short_steps_on_the_long_steps_grid_find_every_contact(monkeypatch):
    """The GPU's way of multirate (every short step over all floes, in a graph) with the
    short steps querying the grid of their long step's start, widened by what a floe can
    travel in one long step, against a rebuild at every short step: the same run, bit for
    bit (a contact the widened query missed would change it). Run on the CPU with the GPU's
    path forced: the lists and the floes' order are the same on every device."""
    original = FloeDEM.__init__
    runs = {}
    for reuse in (False, True):
        def forced(self, *args, reuse=reuse, **kwargs):
            original(self, *args, **kwargs)
            self.stepper.compact_short_steps = False
            self.stepper.short_steps_reuse_grid = reuse

        monkeypatch.setattr(FloeDEM, "__init__", forced)
        dem, force = _stiff_sparse_run(True, "cpu", seconds=0.45, start_s=0.3)
        assert dem.stepper.coarse_ratio >= 20
        runs[reuse] = (dem.state.arrays(), force)
    _assert_same_runs(runs[False], runs[True])


def test_the_cpus_replayed_multirate_steps_are_the_step_by_step_run(monkeypatch):
    """The CPU's multirate run (each long step's first short step replayed from a graph, the
    listed floes' short steps from another) against the same run launched step by step
    over every floe: bit for bit, through contacts with the moving box and sleep checks."""
    runs = {}
    for replayed in (True, False):
        if not replayed:
            monkeypatch.setattr(Stepper, "run", lambda self, n, graph_steps=50: self.step(n))
        dem, force = _stiff_sparse_run(True, "cpu", seconds=0.45, start_s=0.3)
        assert dem.stepper.coarse_ratio >= 20
        assert (len(dem.stepper._long_graphs) > 0) == replayed
        runs[replayed] = (dem.state.arrays(), force)
    _assert_same_runs(runs[True], runs[False])
