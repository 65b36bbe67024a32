"""The floe DEM against analytic and conservation results, on every Warp device present."""

import math

import numpy as np
import pytest
import warp as wp

from solver.dem import ContactSettings, DivergenceError, FloeDEM, WaterSettings

from helpers.meshes import box_mesh, prism_mesh

wp.config.quiet = True
DEVICES = ["cpu"] + (["cuda:0"] if wp.is_cuda_available() else [])
STILL = WaterSettings(form_drag=0.0, skin_drag=0.0, heave_drag=0.0)
H, RHO_I, RHO_W, G = 0.05, 900.0, 997.0, 9.81
Z_EQ = 0.5 * H - H * RHO_I / RHO_W  # centroid height of a floe floating level


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("n_sides", [0, 3, 4])
def test_floe_settles_at_its_draft_and_heaves_at_the_hydrostatic_period(device, n_sides):
    # Undamped: period 2 pi sqrt(rho_i h / (rho_w g)) (no added mass in this model).
    dem = FloeDEM([[0.0, 0.0]], [0.3], [n_sides], [0.2], H, RHO_I, water=STILL, device=device,
                  z=[Z_EQ + 0.002], dt_safety=0.05)
    z = []
    for _ in range(1500):
        dem.stepper.step()
        z.append(dem.state.x.numpy()[0, 2])
    s = np.array(z) - Z_EQ
    t = dem.stepper.dt * np.arange(1, len(z) + 1)
    ups = t[1:][(s[:-1] < 0) & (s[1:] >= 0)]
    period = np.diff(ups).mean()
    assert period == pytest.approx(2 * math.pi * math.sqrt(RHO_I * H / (RHO_W * G)), rel=0.05)
    # Damped by the heave drag, it settles at draft h rho_i / rho_w (within 1 %).
    # Quadratic drag damps slowly at small amplitude, so the draft is the mean over the
    # last 2 s, and the swing must have shrunk to a quarter.
    dem = FloeDEM([[0.0, 0.0]], [0.3], [n_sides], [0.2], H, RHO_I, device=device,
                  z=[Z_EQ + 0.004])
    z = []
    for _ in range(int(20.0 / dem.stepper.dt)):
        dem.stepper.step()
        z.append(dem.state.x.numpy()[0, 2])
    tail = np.array(z[-int(2.0 / dem.stepper.dt):])
    draft = 0.5 * H - tail.mean()
    assert draft == pytest.approx(H * RHO_I / RHO_W, rel=0.01)
    assert np.ptp(tail) < 0.25 * 2 * 0.004


def collide(device, n_sides, model, restitution, steps):
    extra = {} if model == "linear" else {"stiffness_from": "modulus", "youngs_modulus_pa": 1e6}
    contact = ContactSettings(model=model, restitution=restitution, friction_ice_ice=0.0, **extra)
    gap = 0.05
    r = 0.2
    width = 2 * r * (math.cos(math.pi / n_sides) if n_sides else 1.0)
    dem = FloeDEM([[0.0, 0.0], [width + gap, 0.0]], [0.0, 0.0], [n_sides] * 2, [r] * 2, H, RHO_I,
                  water=STILL, contact=contact, device=device, dt_safety=0.02)
    v = np.zeros((2, 3))
    v[0, 0] = 0.1
    dem.state.v.assign(v)
    m = dem.model.mass.numpy()
    p0 = (m[:, None] * dem.state.v.numpy()).sum(0)
    dem.stepper.step(steps)
    return dem, m, p0


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("model", ["linear", "hertz"])
@pytest.mark.parametrize("n_sides", [0, 4])
def test_head_on_collision_conserves_momentum_and_rebounds_at_the_restitution(device, model, n_sides):
    dem, m, p0 = collide(device, n_sides, model, 0.5, 12000 if model == "hertz" else 3000)
    v = dem.state.v.numpy()
    p1 = (m[:, None] * v).sum(0)
    assert np.abs(p1 - p0).max() <= 1e-6 * np.abs(p0).max()
    assert v[1, 0] > v[0, 0], "the floes must have separated"
    assert (v[1, 0] - v[0, 0]) / 0.1 == pytest.approx(0.5, rel=0.05)


def pressed_floe(device, target: str, mu: float, press: float, along: float = 0.0):
    """A square floe pressed with `press` N (and pushed with `along` N along the face)
    against a fixed square floe or a box mesh, x-facing. Returns the DEM and the floe."""
    contact = ContactSettings(restitution=0.3, friction_ice_ice=mu, friction_ice_body=mu)
    half = 0.2 * math.cos(math.pi / 4)
    if target == "floe":
        dem = FloeDEM([[0.0, 0.0], [2 * half, 0.0]], [0.0, 0.0], [4, 4], [0.2, 0.2], H, RHO_I,
                      water=STILL, contact=contact, device=device, dt_safety=0.05, fixed=[1, 0])
        i = 1
    else:
        dem = FloeDEM([[2 * half, 0.0]], [0.0], [4], [0.2], H, RHO_I, water=STILL,
                      contact=contact, device=device, dt_safety=0.05)
        dem.bodies.set_mesh(*box_mesh((-1.0, -1.0, -0.5), (half, 1.0, 0.5)))
        i = 0
    f = np.zeros((dem.model.n, 3))
    f[i, 0], f[i, 1] = -press, along
    dem.state.external_force.assign(f)
    return dem, i


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("target", ["floe", "mesh"])
def test_sliding_floe_decelerates_at_the_friction_limit(device, target):
    mu, press = 0.3, 2.0
    dem, i = pressed_floe(device, target, mu, press)
    dem.stepper.step(int(1.0 / dem.stepper.dt))  # let the normal spring settle (damped)
    v = dem.state.v.numpy()
    v[i, 1] = 0.1
    dem.state.v.assign(v)
    dem.stepper.step(5)
    t0, v0 = dem.state.time, dem.state.v.numpy()[i, 1]
    dem.stepper.step(int(0.2 / dem.stepper.dt))
    decel = (v0 - dem.state.v.numpy()[i, 1]) / (dem.state.time - t0)
    mass = dem.model.mass.numpy()[i]
    assert decel == pytest.approx(mu * press / mass, rel=0.05)


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("target", ["floe", "mesh"])
def test_tangential_spring_holds_below_the_friction_limit(device, target):
    mu, press = 0.3, 2.0
    dem, i = pressed_floe(device, target, mu, press, along=0.5 * mu * press)
    dem.stepper.step(int(3.0 / dem.stepper.dt))
    y = dem.state.x.numpy()[i, 1]
    vy = dem.state.v.numpy()[i, 1]
    assert abs(vy) < 1e-4
    assert 0.0 < y < 0.5 * mu * press / 1000.0 * 3  # a spring's stretch, not a slide


@pytest.mark.parametrize("device", DEVICES)
def test_hull_stem_striking_a_side_edge_gives_the_overlap_force(device):
    """A wedge's vertical edge pushed d into the middle of a square's side face: K d."""
    half = 0.2 * math.cos(math.pi / 4)
    depth = 0.004
    apex = half - depth
    span = 0.5 * math.tan(math.radians(20))
    v, t = prism_mesh([[apex, 0.0], [apex + 0.5, -span], [apex + 0.5, span]], -0.5, 0.5)
    dem = FloeDEM([[0.0, 0.0]], [0.0], [4], [0.2], H, RHO_I, water=STILL, device=device,
                  contact=ContactSettings(friction_ice_body=0.0), dt=1e-12)
    dem.bodies.set_mesh(v, t)
    assert dem.bodies.n_features > 0
    dem.stepper.step()
    fx = dem.bodies.body_force.numpy()[dem.bodies.mesh_body_id]
    assert fx[0] == pytest.approx(1000.0 * depth, rel=0.02)  # the reaction on the wedge
    assert abs(fx[1]) < 1e-6 * 1000.0 * depth


@pytest.mark.parametrize("device", DEVICES)
@pytest.mark.parametrize("n_sides", [4, 0])
def test_off_centre_strike_spins_a_square_but_not_a_circle(device, n_sides):
    """A small circle hits the target floe 0.8 of its half-width off its centre line."""
    contact = ContactSettings(restitution=0.5, friction_ice_ice=0.0)
    r = 0.2
    half = r * (math.cos(math.pi / 4) if n_sides == 4 else 1.0)
    offset = 0.8 * half
    start_x = -(half + 0.05 + 0.02)
    if n_sides == 0:  # same line of impact for the circle: aim at the same offset
        start_x = -(math.sqrt((r + 0.05) ** 2 - offset ** 2) + 0.02)
    dem = FloeDEM([[0.0, 0.0], [start_x, offset]], [0.0, 0.0], [n_sides, 0], [r, 0.05], H, RHO_I,
                  water=STILL, contact=contact, device=device, dt_safety=0.02)
    v = np.zeros((2, 3))
    v[1, 0] = 0.3
    dem.state.v.assign(v)
    dem.stepper.step(int(0.6 / dem.stepper.dt))
    m, inertia = dem.model.mass.numpy()[0], dem.model.inertia.numpy()[0, 2]
    dp = m * dem.state.v.numpy()[0]
    wz = dem.state.w.numpy()[0, 2]
    assert np.linalg.norm(dp) > 1e-3, "the strike must have happened"
    if n_sides == 4:
        # Frictionless face contact at (-half, offset): J along +x, L_z = -offset J_x.
        assert inertia * wz == pytest.approx(-offset * dp[0], rel=0.02)
    else:
        assert abs(inertia * wz) < 1e-9 * abs(offset * dp[0]) + 1e-15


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


def stacked(device, water, restitution, gap):
    """Two equal squares one over the other: the upper floating level, the lower (fully
    submerged, so buoyant) released `gap` below it."""
    contact = ContactSettings(normal_stiffness_n_m=1e4, restitution=restitution)
    return FloeDEM([[0.0, 0.0], [0.0, 0.0]], [0.0, 0.0], [4, 4], [0.2, 0.2], H, RHO_I,
                   contact=contact, water=water, device=device, z=[Z_EQ, Z_EQ - H - gap])


@pytest.mark.parametrize("device", DEVICES)
def test_floe_rising_under_another_lifts_it_without_gaining_energy(device):
    # Rafting: the floes' outlines overlap fully but their thickness ranges do not, so the
    # contact is vertical, its depth growing from zero as the lower floe rises. Undamped
    # (restitution 1, still water), the bounce must return the energy it took, to the
    # shadow-energy error of the explicit step: 5 % of the impact's kinetic energy (1.5 %
    # measured). Judged in the plane, the same contact is as deep as the floes are wide
    # (0.28 m) and throws them apart sideways with 1e4 times that energy.
    dem = stacked(device, STILL, 1.0, 0.01)
    books, kinetic = [], []
    for _ in range(60):
        dem.stepper.step(int(round(0.005 / dem.stepper.dt)))
        e = dem.diagnostics.energies()
        books.append(e["kinetic_j"] + e["potential_j"] + e["elastic_j"])
        kinetic.append(e["kinetic_j"])
    assert max(kinetic) > 0.03                               # it did rise and strike
    assert abs(books[-1] - books[0]) < 0.05 * max(kinetic)
    assert np.abs(dem.state.v.numpy()[:, :2]).max() < 1e-9    # straight up, no sideways kick


@pytest.mark.parametrize("device", DEVICES)
def test_floes_that_start_deep_in_each_other_are_eased_apart_not_thrown(device):
    # Two squares made 5 cm into each other (as floes tilted or pushed under can meet all
    # at once): a 1e5 N/m spring at that depth would give each 0.5 k d^2 / m ~ 35 m2/s2,
    # 6 m/s. The start depth is an offset that shrinks at 5 cm/s, so they part at about
    # that speed (bound: 0.1 m/s) and are apart within 2 s.
    contact = ContactSettings(normal_stiffness_n_m=1e5, friction_ice_ice=0.0)
    width = 2 * 0.2 * math.cos(math.pi / 4)
    dem = FloeDEM([[0.0, 0.0], [width - 0.05, 0.0]], [0.0, 0.0], [4, 4], [0.2, 0.2], H, RHO_I,
                  contact=contact, device=device)
    fastest = 0.0
    for _ in range(40):
        dem.stepper.step(int(round(0.05 / dem.stepper.dt)))
        fastest = max(fastest, float(np.abs(dem.state.v.numpy()).max()))
    assert fastest < 0.1
    gap = np.diff(dem.state.x.numpy()[:, 0])[0] - width
    assert gap > 0.0


@pytest.mark.parametrize("device", DEVICES)
def test_two_stacked_floes_float_at_the_hydrostatic_drafts(device):
    # At rest the pair displaces its weight, 2 rho_i h: the lower floe is submerged and
    # presses the upper one with its net buoyancy F = (rho_w - rho_i) g A h, so the upper
    # floe's draft is (2 rho_i / rho_w - 1) h and the contact is compressed by F / k
    # (0.38 mm). Means over the last 2 s of 10 s, damped by the water and the contact.
    dem = stacked(device, WaterSettings(), 0.3, 0.001)
    z = []
    for _ in range(100):
        dem.stepper.step(int(round(0.1 / dem.stepper.dt)))
        z.append(dem.state.x.numpy()[:, 2].copy())
    upper, lower = np.array(z[-20:]).T
    draft = 0.5 * H - upper.mean()
    assert draft == pytest.approx((2 * RHO_I / RHO_W - 1) * H, rel=0.01)
    squeeze = (RHO_W - RHO_I) * G * 0.08 * H / 1e4   # a square of circumradius 0.2: 0.08 m2
    assert (lower - upper).mean() == pytest.approx(-H + squeeze, abs=0.05 * squeeze)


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


def test_compaction_by_a_moving_wall_closes_the_energy_books():
    """2 000 V1 floes (1000 N/m) in a 2 m channel, compacted by a wall at 0.05 m/s for 3 s.

    Kinetic + potential (gravity and buoyancy) + elastic + dissipated (damping, friction
    slip and drag power, accumulated each step with the step's mean velocities) = work done
    by the wall, within 2 %; no contact deeper than 10 % of the thickness. At the default
    time step the books close to about 0.1 %.
    """
    from solver.config import complete_case
    from solver.ice import inject

    side, h, width = 0.067778, 0.049207, 2.0
    length = 2000 * side * side / 0.6522 / width
    ice = complete_case({"ice": {
        "shape": "square", "side_m": side, "thickness_m": h, "concentration": 0.6522,
        "orientation_spread_deg": 0, "packing": {"method": "lattice", "relax_sweeps": 2},
        "region": {"kind": "field", "x_min_m": 0.0, "x_max_m": length, "y_min_m": -width / 2,
                   "y_max_m": width / 2}}})["ice"]
    field = inject(ice)
    assert field.n_floes == 2000
    dem = FloeDEM(np.column_stack([field.x_m, field.y_m]), field.theta_rad, [4] * 2000,
                  field.shape.circumradius_m, h, 900.0, device="cpu", track_energy=True)
    dem.bodies.add_plane((0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    dem.bodies.add_plane((0.0, -width / 2, 0.0), (0.0, 1.0, 0.0))
    dem.bodies.add_plane((0.0, width / 2, 0.0), (0.0, -1.0, 0.0))
    dem.bodies.add_plane((length, 0.0, 0.0), (-1.0, 0.0, 0.0), velocity=(-0.05, 0.0, 0.0))
    e0 = dem.diagnostics.energies()
    start = e0["kinetic_j"] + e0["potential_j"] + e0["elastic_j"]
    deepest = 0.0
    for _ in range(6):
        dem.stepper.step(int(0.5 / dem.stepper.dt))
        deepest = max(deepest, float(dem.state.max_depth.numpy().max()))
    e = dem.diagnostics.energies()
    assert dem.bodies.body_force.numpy()[3, 0] > 0.0  # the floes push back on the moving wall (+x)
    total = e["kinetic_j"] + e["potential_j"] + e["elastic_j"] + e["dissipated_j"] - start
    assert e["body_work_j"] > 0.05 and e["dissipated_j"] > 0.0
    assert total == pytest.approx(e["body_work_j"], rel=0.02)
    assert deepest < 0.10 * h
    assert int(dem.state.n_contacts.numpy().sum()) > 100


def test_dem_builds_from_a_case_and_its_ice_file(tmp_path):
    import xarray as xr

    from solver.dem import dem_from_case
    from solver.ice import inject_case

    from helpers.cases import make_case

    case = make_case(shape="triangle", side_m=0.4, concentration=0.3)
    inject_case(case, tmp_path / "ice.nc")
    ice = xr.load_dataset(tmp_path / "ice.nc")
    dem = dem_from_case(case, ice, device="cpu")
    assert dem.model.n == ice.sizes["floe"]
    assert np.allclose(dem.state.x.numpy()[:, :2], np.column_stack([ice.x, ice.y]))
    assert np.allclose(dem.model.mass.numpy(), ice.mass.values)
    # Level floes at rest float in equilibrium: the first step leaves them in place.
    dem.stepper.step(10)
    assert np.abs(dem.state.v.numpy()).max() < 1e-9
    assert dem.model.contact_stiffness() == case["contact"]["normal_stiffness_N_m"]
    case["contact"]["stiffness_from"] = "modulus"
    stiff = dem_from_case(case, ice, device="cpu")
    # K = (pi/4) E* h with E* = E / (1 - nu^2) against a rigid body (the larger of the two).
    assert stiff.model.contact_stiffness() == pytest.approx(
        math.pi / 4 * 290e6 / (1 - 0.3 ** 2) * 0.05, rel=1e-12)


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


def _stiff_sparse_run(multirate, device, seconds=1.5):
    """A box hull pushed at 0.3 m/s through a sparse field of stiff floes (E = 200 MPa:
    a 5e-5 s contact step, 100 times shorter than the floes' heave step)."""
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
        dem.bodies.set_mesh_pose((-0.5 + 0.3 * s * interval, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0),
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
