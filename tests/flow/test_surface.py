"""The double-body water surface (solver.flow.surface) against the exact potential flow of a
sphere whose centre is on the lid (with its image, a whole sphere in unbounded fluid), in
translation and in yaw about a point off its centre; and the floes' kernel against the
direct panel sum on the reference hull."""

import math
from types import SimpleNamespace

import numpy as np
import warp as wp

from solver.constants import GRAVITY_M_S2 as G
from solver.flow.model import FlowModel
from solver.flow.panels import HullPanels
from solver.flow.surface import surface_height

from helpers.meshes import uv_sphere

wp.config.quiet = True
FLOW_CFG = dict(hull_flow=True, slipstream=False, jet_spreading_rate=0.08)


def floes_at(points, radius_m):
    """A stand-in DEM state (what FlowModel reads and writes) with floes of circumradius
    radius_m at points, and a FlowModel of the sphere mesh for it."""
    pts = np.asarray(points, float)
    floes = SimpleNamespace(n=len(pts), device="cpu", x=wp.array(pts, dtype=wp.vec3d, device="cpu"),
                            water_velocity=wp.zeros(len(pts), dtype=wp.vec3d, device="cpu"),
                            water_surface=wp.zeros(len(pts), dtype=wp.vec3d, device="cpu"))
    return floes


def sphere_flow(points, radius_m, a=1.0):
    v, t = uv_sphere(a)
    floes = floes_at(points, radius_m)
    flow = FlowModel(floes, v, t, FLOW_CFG, (0.0, 0.0, -0.3), 0.1, 997.0, 100.0, free_surface=True,
                     floe_radius_m=radius_m)
    return floes, flow


def dipole_velocity(points, centre, w, a):
    """Earth-frame disturbance of a sphere of radius a (centre `centre`) translating at w:
    u = a^3 / 2 (3 (w . e) e - w) / d^3, e = d / |d| (Lamb 1932, sec. 92)."""
    d = np.asarray(points, float) - np.asarray(centre, float)
    dd = np.linalg.norm(d, axis=-1)[..., None]
    e = d / dd
    return 0.5 * a ** 3 * (3.0 * np.sum(w * e, axis=-1)[..., None] * e - w) / dd ** 3


def test_surface_ahead_of_a_translating_sphere_is_the_exact_potentials():
    # Sphere radius a at U along +x: on the axis ahead u = U a^3 / x^3 (along x), V_p = U,
    # so zeta = (2 U u - u^2) / (2 g) = U^2 / (2 g) (2 (a/x)^3 - (a/x)^6): U^2 / (2 g) at
    # the stagnation point, U^2 a^3 / (g x^3) far away, and its slope
    # U^2 / (2 g) (-6 a^3 / x^4 + 6 a^6 / x^7). Panels of the 24 x 48 sphere are up to
    # 0.092 a across (the square root of the largest area). Beyond one panel size (x >= 1.1 a)
    # zeta is within 2 % of the exact one (measured: 1.7 % at most, the inscribed polyhedron's
    # smaller dipole), by the direct sum and by the floes' kernel; the slope beyond two panel
    # sizes (the kernel's central differences over +-R/2, R = 0.02 a), within 2 %; and
    # zeta -> 0 far away. (Within a panel size the ball sources, panels.py, flatten it:
    # 1 mm off the stagnation point zeta is 0.52 of the head U^2 / (2 g).)
    a, U = 1.0, 1.0
    xs = np.array([1.1, 1.15, 1.2, 1.3, 1.5, 2.0, 3.0, 5.0, 10.0, 30.0])
    pts = np.column_stack([xs, 0 * xs, 0 * xs])
    head = U ** 2 / (2.0 * G)
    exact = head * (2.0 * (a / xs) ** 3 - (a / xs) ** 6)
    slope = head * (-6.0 * a ** 3 / xs ** 4 + 6.0 * a ** 6 / xs ** 7)
    v, t = uv_sphere(a)
    panels = HullPanels(v, t)
    assert math.sqrt(panels.areas.max()) < 0.1 * a
    direct = surface_height(pts, panels, U, 0.0, 0.0)
    np.testing.assert_allclose(direct, exact, rtol=0.02)
    floes, flow = sphere_flow(pts, 0.02 * a)
    flow.update((0.0, 0.0, 0.0), 0.0, U, 0.0, 0.0, 0.0, 1.0)
    got = floes.water_surface.numpy()
    np.testing.assert_allclose(got[:, 0], exact, rtol=0.02)
    far = xs >= 1.2
    np.testing.assert_allclose(got[far, 1], slope[far], rtol=0.02)
    assert np.all(np.abs(got[far, 2]) < 0.02 * np.abs(slope[far]))   # none across the axis
    assert abs(got[-1, 0]) < 1e-4 * head                           # 30 a ahead: 7e-5 of the head


def test_surface_round_a_sphere_in_yaw_has_the_hull_points_velocity():
    # The sphere's centre at (x0, 0) of the body frame, the body turning at r about the
    # origin: its surface moves at (-r y, r x), whose normal part is r x0 n_y, so the flow
    # is that of the sphere translating at w = (0, r x0) (a sphere's own spin moves no
    # potential flow); the hull-fixed point's velocity in zeta is V_p = (-r y, r x), not
    # w. On rings 1.5 a and 2.5 a round the centre, zeta of the panels (direct sum) is
    # within 2 % of the ring's largest of the exact one (a 32 x 64 sphere: measured 1.4 %;
    # 1.6 % on the 24 x 48 one, whose inscribed polyhedron's dipole is 1.7 % short); with
    # w for V_p, 31 to 44 % off. The floes' kernel is held to the direct sum on the hull
    # (next test).
    a, x0, r = 1.0, 3.0, 0.4
    v, t = uv_sphere(a, 32, 64, centre=(x0, 0.0, 0.0))
    panels = HullPanels(v, t)
    ang = np.linspace(0.0, 2 * math.pi, 24, endpoint=False)
    for ring in (1.5, 2.5):
        pts = np.column_stack([x0 + ring * a * np.cos(ang), ring * a * np.sin(ang), 0 * ang])
        u = dipole_velocity(pts, (x0, 0.0, 0.0), np.array([0.0, r * x0, 0.0]), a)
        vp = np.column_stack([-r * pts[:, 1], r * pts[:, 0], 0 * ang])
        exact = (2.0 * np.sum(vp * u, axis=1) - np.sum(u * u, axis=1)) / (2.0 * G)
        got = surface_height(pts, panels, 0.0, 0.0, r)
        assert np.abs(got - exact).max() < 0.02 * np.abs(exact).max()
        # V_p is not the sphere's own velocity w: with it, zeta would be far off
        wrong = (2.0 * (r * x0) * u[:, 1] - np.sum(u * u, axis=1)) / (2.0 * G)
        assert np.abs(got - wrong).max() > 0.2 * np.abs(exact).max()


def test_surface_at_the_floes_matches_the_direct_sum_on_the_hull():
    # The floes' kernel (treecode, one walk for its five points) against the direct panel
    # sum (surface_height, central differences over the same stencil) on the reference
    # hull, turning at the study's 1.22 m/s, the floes (R = 0.1 m: differences over +-5 cm)
    # turned by a heading and moved. From 0.3 m off the hull's box out to 6 m, zeta within
    # 1 % of the head V^2 / (2 g) and the slope within 0.005 (measured: 0.51 % and 0.0023,
    # of slopes up to 0.07; nearer, the treecode's error grows to 2 % of the head). A floe
    # under the hull (inside its waterline) keeps the flat surface.
    from solver.config import load_study
    from solver.ship.build import flow_panel_mesh

    cfg = load_study("configs/paper.yaml").cases["V2"]
    ship = cfg["ship"]
    pv, pt = flow_panel_mesh(cfg, 997.0)
    rng = np.random.default_rng(7)
    body = np.column_stack([rng.uniform(-6, 6, 1500), rng.uniform(-4, 4, 1500), np.full(1500, -0.02)])
    body = body[(np.abs(body[:, 0]) > 3.79 + 0.3) | (np.abs(body[:, 1]) > 0.547 + 0.3)]
    under = np.array([[0.0, 0.0, -0.47], [2.0, 0.3, -0.2], [-3.0, -0.2, -0.1]])
    body = np.vstack([body, under])
    heading, at = 0.6, np.array([2.0, -1.0, 0.0])
    c, s = math.cos(heading), math.sin(heading)
    rot = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    radius = 0.1
    floes = floes_at(body @ rot.T + at, radius)
    flow = FlowModel(floes, pv, pt, dict(cfg["flow"], slipstream=False), (0.0, 0.0, -0.3), 0.122,
                     997.0, ship["lpp_m"], free_surface=True, floe_radius_m=radius)
    u, v, r = 1.22, 0.15, 0.08
    flow.update(at, heading, u, v, r, 0.0, 1.0)
    got = floes.water_surface.numpy()
    assert np.all(got[-3:] == 0.0)
    got, body = got[:-3], body[:-3]
    zeta = lambda p: surface_height(p, flow.panels, u, v, r)   # noqa: E731
    d = 0.5 * radius
    ex, ey = np.array([d, 0.0, 0.0]), np.array([0.0, d, 0.0])
    slope = np.column_stack([zeta(body + ex) - zeta(body - ex), zeta(body + ey) - zeta(body - ey)]) / (2 * d)
    head = (u * u + v * v) / (2.0 * G)
    assert np.abs(got[:, 0] - zeta(body)).max() < 0.01 * head
    assert np.abs(got[:, 1:] - slope @ rot[:2, :2].T).max() < 0.005


def test_frozen_floes_keep_their_water_and_the_others_get_the_same():
    """FlowModel.update with `frozen` (the far-field freeze's, simulate): a frozen floe's
    water velocity and surface plane are left as they were, every other floe's is bit for
    bit what the update without it gives."""
    rng = np.random.default_rng(7)
    pts = np.column_stack([rng.uniform(1.2, 4.0, 40), rng.uniform(-2.0, 2.0, 40), np.zeros(40)])
    mask = np.zeros(40, np.int32)
    mask[::3] = 1
    floes, flow = sphere_flow(pts, 0.05)
    flow.update((0.0, 0.0, 0.0), 0.0, 1.0, 0.2, 0.1, 0.0, 1.0)
    every_velocity, every_surface = floes.water_velocity.numpy(), floes.water_surface.numpy()
    assert np.all(np.abs(every_velocity[mask == 1]).max(axis=1) > 0)
    assert np.all(np.abs(every_surface[mask == 1]).max(axis=1) > 0)
    stale = np.full((40, 3), 123.0)
    floes.water_velocity.assign(stale)
    floes.water_surface.assign(stale)
    flow.update((0.0, 0.0, 0.0), 0.0, 1.0, 0.2, 0.1, 0.0, 1.0,
                frozen=wp.array(mask, dtype=wp.int32, device="cpu"))
    for got, every in ((floes.water_velocity.numpy(), every_velocity),
                       (floes.water_surface.numpy(), every_surface)):
        assert np.array_equal(got[mask == 1], stale[mask == 1])
        assert np.array_equal(got[mask == 0], every[mask == 0])


def test_each_field_of_a_batch_gets_the_water_of_its_own_ship():
    """FlowModel with `field` (a batched DEM, a ship a field): three ships at their own pose,
    motion and thrust (hull flow, slipstream and surface on); every floe's water velocity
    and surface plane are bit for bit what a one-field model gives it with its field's
    ship, and the fields' waters differ."""
    from solver.config import load_study
    from solver.ship.build import flow_panel_mesh

    cfg = load_study("configs/paper.yaml").cases["V2"]
    pv, pt = flow_panel_mesh(cfg, 997.0)
    rng = np.random.default_rng(11)
    pts = np.column_stack([rng.uniform(-8, 8, 600), rng.uniform(-5, 5, 600), np.full(600, -0.02)])
    field = np.arange(600) % 3
    ships = [((0.5, -0.3, 0.0), 0.2, 1.1, 0.05, 0.02, 30.0, 0.9),
             ((-1.0, 0.8, 0.0), -0.5, 0.8, -0.1, -0.06, 12.0, 0.7),
             ((2.0, 1.5, 0.0), 1.4, 1.3, 0.2, 0.1, 45.0, 1.0)]

    def model(field_array=None):
        floes = floes_at(pts, 0.1)
        flow = FlowModel(floes, pv, pt, dict(cfg["flow"], slipstream=True), (-3.5, 0.0, -0.3), 0.122,
                         997.0, cfg["ship"]["lpp_m"], free_surface=True, floe_radius_m=0.1,
                         field=field_array, n_fields=len(ships) if field_array is not None else 1)
        return floes, flow

    floes, flow = model(wp.array(field.astype(np.int32), dtype=wp.int32, device="cpu"))
    flow.update(*(np.array([s[k] for s in ships]) for k in range(7)))
    got = floes.water_velocity.numpy(), floes.water_surface.numpy()
    alone = []
    for k, ship in enumerate(ships):
        own_floes, own = model()
        own.update(*ship)
        alone.append((own_floes.water_velocity.numpy(), own_floes.water_surface.numpy()))
        mine = field == k
        assert np.array_equal(got[0][mine], alone[k][0][mine]), k
        assert np.array_equal(got[1][mine], alone[k][1][mine]), k
    # the control: with another ship the same floes get other water
    for k in (1, 2):
        mine = field == k
        assert np.abs(alone[0][0][mine] - got[0][mine]).max() > 1e-3
        assert np.abs(alone[0][1][mine] - got[1][mine]).max() > 1e-5
