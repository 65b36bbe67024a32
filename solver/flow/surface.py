"""The water surface the floes float on: the hull's double-body flow seen as a surface height.

The double-body flow (solver.flow.panels) keeps the surface flat, a rigid lid z = 0. Its
pressure on the lid is read as a surface height, the zero-Froude limit of the free-surface
problem (the double-body base flow of Dawson 1977, "A practical computer method for solving
ship-wave problems", 2nd Int. Conf. Numer. Ship Hydrodyn.; Newman 1977, Marine
Hydrodynamics, sec. 6.17 on the low-Froude limit and sec. 4.9 on Bernoulli's equation in a
moving frame).

Derivation. Let u = grad phi be the disturbance velocity in the earth frame (phi the
double-body potential, zero at infinity) and V_p = V + Omega x r the velocity of the point
fixed to the hull that is at x now (r from the turning centre: body frame V_p = (u - r y,
v + r x, 0) for surge u, sway v and yaw rate r). Bernoulli's equation for the unsteady
potential flow in the earth frame is

    p / rho + d phi / dt |_earth + |u|^2 / 2 + g z = p_atm / rho.

The flow is steady as seen from the hull (quasi-steady: u, v, r change slowly against the
time a particle takes to pass the hull), so phi(x, t) = Phi(x_body(x, t)) and
d phi / dt |_earth = -V_p . u. With p = p_atm on the surface z = zeta, evaluated on the
lid z = 0 to first order,

    zeta = (V_p . u - |u|^2 / 2) / g = (2 V_p . u - |u|^2) / (2 g),

which is the ship frame's p / rho + |V_p - u|^2 / 2 + g z = |V_p|^2 / 2: the relative
flow's Bernoulli head. At a stagnation point (u = V_p) zeta = |V_p|^2 / (2 g); where the
flow speeds up past the shoulders (|V_p - u| > |V_p|) the surface drops.

Limits: zero Froude number (the lid's pressure becomes a height, but no waves: the Kelvin
pattern and the wave resistance are absent; Fn = 0.14 for the study's hull), deep water (no
bottom image), planar motion (the ship's heave and pitch do not move the lid), and the
propeller jet left out (its momentum is not a potential flow's; the slipstream still sets
the floes' water velocity).

At each floe the surface is a plane: its height zeta at the floe's centre and its slope
grad zeta from central differences of zeta at four points a half circumradius R / 2 from
the centre (exact for a quadratic zeta; a floe cannot feel shorter waves of the surface,
since its buoyancy sums the columns of its footprint). Both are from the panel sources'
velocity on the lid alone, by the tree walk the floes' flow uses (solver.flow.treecode),
its choice of expanded nodes made once for all five points (else a node switching between
its expansion and its sources inside the stencil, an error of up to 0.6 % of the speed,
would be divided by the stencil's width); beyond the flow's cutoff the surface is flat.
Inside the hull's waterline there is no surface: a floe whose centre is there (pushed
under the hull) keeps the flat one, and a stencil point there is left out (a one-sided
difference).
"""

from __future__ import annotations

import numpy as np
import warp as wp

from ..constants import GRAVITY_M_S2
from ..dem.constants import KERNEL_OPTIONS, choose_atomics
from .treecode import TreeArrays, tree_velocity

wp.set_module_options(KERNEL_OPTIONS)


def surface_height(points_m, panels, u: float, v: float, r: float, g_m_s2: float = GRAVITY_M_S2):
    """zeta (m) at body-frame points (..., 3; their z is ignored: the lid z = 0) of `panels`
    (solver.flow.panels.HullPanels, by their direct sum) for body motion u, v (m/s), r (rad/s)."""
    p = np.array(points_m, float)
    p[..., 2] = 0.0
    w = panels.velocity(p, u, v, r)
    vp = np.stack([u - r * p[..., 1], v + r * p[..., 0], np.zeros(p.shape[:-1])], axis=-1)
    return (2.0 * np.einsum("...k,...k->...", vp, w) - np.einsum("...k,...k->...", w, w)) / (2.0 * g_m_s2)


@wp.func
def lid_height(tree: TreeArrays, x: wp.float64, y: wp.float64, near: wp.vec3d, reach: wp.float64,
               u: wp.float64, v: wp.float64, r: wp.float64, g: wp.float64, field: int) -> wp.float64:
    """zeta (m) at body-frame (x, y) on the lid of field `field`'s ship, as `surface_height`,
    the tree walked as for every point within reach (m) of near (`tree_velocity`)."""
    p = wp.vec3d(x, y, wp.float64(0.0))
    w = tree_velocity(tree, p, near, reach, field)
    vp = wp.vec3d(u - r * y, v + r * x, wp.float64(0.0))
    return (wp.float64(2.0) * wp.dot(vp, w) - wp.dot(w, w)) / (wp.float64(2.0) * g)


@wp.func
def inside_waterline(x: wp.float64, y: wp.float64, half_breadth: wp.array(dtype=wp.float64),
                     x0: wp.float64, dx: wp.float64) -> bool:
    """Whether body-frame (x, y) is inside the hull's waterline: |y| below the half breadth,
    tabulated from x0 (m) every dx (m)."""
    n = half_breadth.shape[0]
    t = (x - x0) / dx
    if t <= wp.float64(0.0) or t >= wp.float64(n - 1):
        return False
    k = int(wp.floor(t))
    f = t - wp.float64(k)
    b = half_breadth[k] * (wp.float64(1.0) - f) + half_breadth[k + 1] * f
    return wp.abs(y) < b


@wp.kernel
def floe_surface(x: wp.array(dtype=wp.vec3d), field: wp.array(dtype=wp.int32),
                 radius: wp.array(dtype=wp.float64), tree: TreeArrays,
                 half_breadth: wp.array(dtype=wp.float64), wl_x0: wp.float64, wl_dx: wp.float64,
                 ship_x: wp.array(dtype=wp.vec3d), ship_motion: wp.array(dtype=wp.vec4d),
                 cutoff: wp.float64, g: wp.float64, frozen: wp.array(dtype=wp.int32),
                 water_surface: wp.array(dtype=wp.vec3d)):
    """Each floe's surface plane: (zeta m, d zeta / dx, d zeta / dy), earth frame, from its
    field's ship (at ship_x, m; ship_motion its heading rad, u, v m/s, r rad/s); flat for a
    floe whose centre is inside the hull's waterline (under the hull), and one-sided where
    a point of the stencil is inside it. A floe `frozen` (1) keeps its old plane."""
    i = wp.tid()
    if frozen[i] == 1:
        return
    zero = wp.float64(0.0)
    f = field[i]
    heading = ship_motion[f][0]
    u = ship_motion[f][1]
    v = ship_motion[f][2]
    r = ship_motion[f][3]
    rel = x[i] - ship_x[f]
    c = wp.cos(heading)
    s = wp.sin(heading)
    px = c * rel[0] + s * rel[1]
    py = -s * rel[0] + c * rel[1]
    out = wp.vec3d(zero, zero, zero)
    if wp.sqrt(px * px + py * py) < cutoff and not inside_waterline(px, py, half_breadth, wl_x0, wl_dx):
        d = wp.float64(0.5) * radius[i]
        c0 = wp.vec3d(px, py, zero)   # the five points share one walk's choices (treecode.py)
        zeta = lid_height(tree, px, py, c0, d, u, v, r, g, f)
        slope = wp.vec2d(zero, zero)
        for axis in range(2):
            ex = wp.float64(1 - axis)
            ey = wp.float64(axis)
            hi = zeta
            lo = zeta
            span = zero
            if not inside_waterline(px + d * ex, py + d * ey, half_breadth, wl_x0, wl_dx):
                hi = lid_height(tree, px + d * ex, py + d * ey, c0, d, u, v, r, g, f)
                span = span + d
            if not inside_waterline(px - d * ex, py - d * ey, half_breadth, wl_x0, wl_dx):
                lo = lid_height(tree, px - d * ex, py - d * ey, c0, d, u, v, r, g, f)
                span = span + d
            if span > zero:
                slope[axis] = (hi - lo) / span
        out = wp.vec3d(zeta, c * slope[0] - s * slope[1], s * slope[0] + c * slope[1])   # earth frame
    water_surface[i] = out


def waterline_table(vertices_m, n: int = 256):
    """The hull's waterline half breadth (m) from its body-frame mesh vertices at z = 0 (the
    200 nearest to it where fewer lie on it), every dx from x0: (table, x0 m, dx m)."""
    v = np.asarray(vertices_m, float)
    near = v[np.abs(v[:, 2]) < 1e-6]
    if len(near) < 3:
        near = v[np.argsort(np.abs(v[:, 2]))[:200]]
    x0, x1 = float(near[:, 0].min()), float(near[:, 0].max())
    xs = np.linspace(x0, x1, n)
    # the largest |y| at each x of the mesh (both sides' vertices share their x)
    ux, inv = np.unique(near[:, 0], return_inverse=True)
    yb = np.zeros(len(ux))
    np.maximum.at(yb, inv, np.abs(near[:, 1]))
    return np.interp(xs, ux, yb), x0, (x1 - x0) / (n - 1)


class SurfaceModel:
    """The water surface at the floes of `floes` (a DEM state: n, device, x read, its
    water_surface written), from the panel tree `tree` (TreeArrays, its strengths set by the
    owner), the hull's body-frame mesh vertices (m, waterline at z = 0) and the floes'
    circumradii `floe_radius_m` (m, array), within `cutoff_m` of midship."""

    def __init__(self, floes, tree: TreeArrays, body_vertices, floe_radius_m, cutoff_m: float,
                 g_m_s2: float | None = None):
        choose_atomics()
        self.floes = floes
        self.tree = tree
        table, self.wl_x0, self.wl_dx = waterline_table(body_vertices)
        self.half_breadth = wp.array(table, dtype=wp.float64, device=floes.device)
        self.radius = (floe_radius_m if isinstance(floe_radius_m, wp.array) else
                       wp.array(np.broadcast_to(np.asarray(floe_radius_m, float), floes.n).copy(),
                                dtype=wp.float64, device=floes.device))
        self.cutoff = cutoff_m
        self.g = GRAVITY_M_S2 if g_m_s2 is None else g_m_s2

    def update(self, ship_x: wp.array, ship_motion: wp.array, field: wp.array, frozen) -> None:
        """The floes' surface planes for each field's ship (device arrays, one row a field:
        ship_x its position, m; ship_motion its heading rad, u, v m/s, r rad/s), but for the
        `frozen` ones (int32 device array, 1: skip; see FlowModel.update)."""
        if self.floes.n == 0:
            return
        f64 = wp.float64
        wp.launch(floe_surface, dim=self.floes.n, device=self.floes.device, inputs=[
            self.floes.x, field, self.radius, self.tree, self.half_breadth, f64(self.wl_x0),
            f64(self.wl_dx), ship_x, ship_motion, f64(self.cutoff), f64(self.g), frozen,
            self.floes.water_surface])
