"""The floe DEM's floe-floe contact against analytic and conservation results: collisions,
friction and the tangential spring, off-centre strikes, rafting and deep starts, on every
Warp device present."""

import math

import numpy as np
import pytest

from solver.dem import ContactSettings, FloeDEM, WaterSettings

from helpers.dem import DEVICES, RHO_I, RHO_W, STILL, Z_EQ, G, H
from helpers.meshes import box_mesh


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
def test_floe_pushed_up_to_its_neighbours_height_is_held_not_thrown(device):
    # Two E-like circles (0.2314 m, E 130 MPa) whose footprints overlap by 0.11 m, the
    # second 2.5 mm below the first and rising at 0.3 m/s: a vertical contact with the
    # first floe on top. It must stay so while it lasts: the lower floe is held, its depth
    # growing smoothly as its centre passes the upper one's height. When the roles were
    # taken anew each step from the centres' heights, the depth jumped by about a thickness
    # at the crossing and threw the pair at 8.7 m/s (the E 133.6 MPa study case stopped at
    # 21.1 s). Bound: the fastest point of either floe below 1 m/s (0.40 m/s measured).
    dem = FloeDEM([[0.0, 0.0], [0.12, 0.0]], [0.0, 0.0], [0, 0], [0.1157, 0.1157], H, RHO_I,
                  contact=ContactSettings(stiffness_from="modulus", youngs_modulus_pa=1.3e8),
                  water=STILL, device=device, z=[Z_EQ, Z_EQ - 0.05 * H])
    v = np.zeros((2, 3))
    v[1, 2] = 0.3
    dem.state.v.assign(v)
    fastest = 0.0
    for _ in range(100):
        dem.stepper.step(max(1, int(round(0.0005 / dem.stepper.dt))))
        point = np.abs(dem.state.v.numpy()).max() + 0.1157 * np.abs(dem.state.w.numpy()).max()
        fastest = max(fastest, point)
    assert fastest < 1.0
