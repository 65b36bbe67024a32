"""The water's load on a floe: buoyancy of vertical columns and drag against the local water
velocity, summed over an area rule on the floe's footprint (exact for quadratics). The
columns float on z = 0, or (water.free_surface) on the floe's local surface plane
(solver.flow.surface)."""

import warp as wp

from .constants import F0, F1, HALF
from .floe_arrays import Floe, Load
from .geometry import MAX_SIDES, PI, local_outline_point

# An n-gon's vertices turned by the floe's orientation, one row each (rows n.. unused).
Outline = wp.types.matrix(shape=(MAX_SIDES, 3), dtype=wp.float64)


@wp.struct
class Water:
    rho: wp.float64            # kg/m^3
    g: wp.float64              # m/s^2
    c_form: wp.float64         # form drag on the submerged side area
    c_skin: wp.float64         # skin friction on the bottom
    c_vert: wp.float64         # normal drag of the bottom in heave
    projected_width: int       # 1: form drag on the outline's width across the flow; 0: on 2 R
    free_surface: int          # 1: columns float on the floe's surface plane (water_surface); 0: on z = 0


@wp.func
def buoyancy_potential(z_bottom: wp.float64, h: wp.float64) -> wp.float64:
    """G(z) with -dG/dz = submerged length clamp(-z, 0, h) of a column whose bottom is at z."""
    if z_bottom >= F0:
        return F0
    if z_bottom >= -h:
        return HALF * z_bottom * z_bottom
    return -h * z_bottom - HALF * h * h


@wp.struct
class AreaRule:
    """The area rule on a floe's footprint, exact for quadratics, walked point by point (see
    `area_point` and `area_rule_next`).

    n-gon: the edge-midpoint rule on its n centre triangles, triangle by triangle: its spoke
    midpoint (weight 2/(3n)), then its outer edge midpoint (1/(3n)); the triangle's two
    vertices (c0, s0) and (c1, s1) are turned on by one triangle's angle 2 pi/n at a time.
    Circle: 8 points on radius R/sqrt 2 (weight 1/8), which integrate 1, x, y, x^2, xy,
    y^2 exactly over the disk. Weights are fractions of the footprint's area.
    """

    n_sides: int
    count: int                 # points: 2 n, or 8 on a circle
    radius: wp.float64         # circle: the points' radius R/sqrt 2, m
    cos_step: wp.float64       # n-gon: the turn by one triangle
    sin_step: wp.float64
    c0: wp.float64             # the triangle's first outer vertex (body frame), m
    s0: wp.float64
    c1: wp.float64             # and its second
    s1: wp.float64
    w_spoke: wp.float64
    w_edge: wp.float64


@wp.func
def area_rule(n_sides: int, radius: wp.float64) -> AreaRule:
    """The rule at its first point, for a floe of n_sides (0: circle) and circumradius (m)."""
    r = AreaRule()
    r.n_sides = n_sides
    if n_sides == 0:
        r.count = 8
        r.radius = radius / wp.sqrt(wp.float64(2.0))
        return r
    step = wp.float64(2.0) * PI / wp.float64(n_sides)
    r.count = 2 * n_sides
    r.cos_step = wp.cos(step)
    r.sin_step = wp.sin(step)
    r.c0 = radius * wp.cos(HALF * step)
    r.s0 = radius * wp.sin(HALF * step)
    r.c1 = r.c0 * r.cos_step - r.s0 * r.sin_step
    r.s1 = r.s0 * r.cos_step + r.c0 * r.sin_step
    r.w_spoke = wp.float64(2.0) / (wp.float64(3.0) * wp.float64(n_sides))
    r.w_edge = F1 / (wp.float64(3.0) * wp.float64(n_sides))
    return r


@wp.func
def area_point(rule: AreaRule, k: int) -> wp.vec3d:
    """Point k of the rule: (x, y, weight), for the rule walked on to k."""
    if rule.n_sides == 0:
        ang = wp.float64(0.25) * PI * wp.float64(k)
        return wp.vec3d(rule.radius * wp.cos(ang), rule.radius * wp.sin(ang), F1 / wp.float64(8.0))
    if k % 2 == 0:
        return wp.vec3d(HALF * rule.c0, HALF * rule.s0, rule.w_spoke)
    return wp.vec3d(HALF * (rule.c0 + rule.c1), HALF * (rule.s0 + rule.s1), rule.w_edge)


@wp.func
def area_rule_next(rule: AreaRule, k: int) -> AreaRule:
    """The rule walked on past point k: an n-gon's next triangle after an edge midpoint."""
    if rule.n_sides != 0 and k % 2 == 1:
        rule.c0 = rule.c1
        rule.s0 = rule.s1
        rule.c1 = rule.c0 * rule.cos_step - rule.s0 * rule.sin_step
        rule.s1 = rule.s0 * rule.cos_step + rule.c0 * rule.sin_step
    return rule


@wp.func
def turned_outline(rot: wp.mat33d, n_sides: int, radius: wp.float64) -> Outline:
    """The n-gon's vertices turned by rot (a circle's: none), made once per floe: each of its
    columns reads them for its width (`width_across`)."""
    outline = Outline()
    for k in range(n_sides):
        p = local_outline_point(n_sides, radius, k)
        outline[k] = rot * wp.vec3d(p[0], p[1], F0)
    return outline


@wp.func
def width_across(outline: Outline, n_sides: int, radius: wp.float64, uh: wp.vec3d) -> wp.float64:
    """The floe outline's width (m) projected on the horizontal normal to the flow uh: the
    spread (max - min) of its vertices' coordinates across uh, the vertices `turned_outline`
    by the floe's orientation; a circle's 2 R; 2 R where uh is zero (no drag then)."""
    speed = wp.length(uh)
    if n_sides == 0 or speed == F0:
        return wp.float64(2.0) * radius
    across = wp.vec3d(-uh[1] / speed, uh[0] / speed, F0)
    lo = radius
    hi = -radius
    for k in range(n_sides):
        c = wp.dot(outline[k], across)
        lo = wp.min(lo, c)
        hi = wp.max(hi, c)
    return hi - lo


@wp.struct
class WaterLoad:
    force: wp.vec3d
    torque: wp.vec3d           # about the floe's centre
    drag: wp.vec3d             # the drag part of force and torque
    drag_torque: wp.vec3d


@wp.struct
class Column:
    """One column of a floe (`column_at`): its submerged length (m), the lever from the floe's
    centre to the centre of its submerged part (m), and its velocity through the water there
    (m/s)."""

    sub: wp.float64
    lever: wp.vec3d
    u: wp.vec3d


@wp.func
def column_at(water: Water, centre: wp.vec3d, rot: wp.mat33d, v: wp.vec3d, omega: wp.vec3d,
              u_water: wp.vec3d, surface: wp.vec3d, h: wp.float64, lx: wp.float64,
              ly: wp.float64) -> Column:
    """The column of the floe at footprint point (lx, ly): s = clamp(-z_bottom, 0, h), or with
    water.free_surface s = clamp(zeta + grad zeta . (x_k - x_c) - z_bottom, 0, h) on the
    floe's surface plane `surface` = (zeta m, d zeta/dx, d zeta/dy) about its centre."""
    col = Column()
    bottom = centre + rot * wp.vec3d(lx, ly, -HALF * h)
    col.sub = wp.clamp(-bottom[2], F0, h)
    if water.free_surface == 1:
        level = surface[0] + surface[1] * (bottom[0] - centre[0]) + surface[2] * (bottom[1] - centre[1])
        col.sub = wp.clamp(level - bottom[2], F0, h)
    col.lever = rot * wp.vec3d(lx, ly, -HALF * h + HALF * col.sub)
    col.u = v + wp.cross(omega, col.lever) - u_water
    return col


@wp.func
def add_column(acc: WaterLoad, water: Water, col: Column, surface: wp.vec3d, area: wp.float64,
               weight: wp.float64, width: wp.float64) -> WaterLoad:
    """Buoyancy and drag of one column of the floe (`column_at`, its area weight).

    Buoyancy rho_w g A_k s, s the column's submerged length, upward at the centre of its
    submerged part (bottom + s/2 along the floe's axis), so a tilted floe has its true
    metacentric height GM = KB + I_wp/V - KG (applied at the bottom instead, the KB term
    would be lost and near-cubic floes would capsize). Drag against the water velocity u:
    skin friction 1/2 rho_w C_skin A_k |u_h| u_h on the bottom, form drag 1/2 rho_w C_form
    (W s) |u_h| u_h shared by area over the side, and heave drag 1/2 rho_w C_vert A_k |u_z|
    u_z. W (`width`) is the outline's width across the column's u_h (`width_across`: a
    square's side s head-on, s sqrt 2 corner first), or 2 R with water.projected_width off
    (the old rule, which overstates a square's by up to 41 %).

    With water.free_surface the buoyancy is normal to the floe's surface plane, rho_w g A_k
    s (-grad zeta, 1): the hydrostatic pressure rho_w g (zeta(x) - z) of the sloping
    surface, whose integral over the floe is rho_w g V_sub (-grad zeta, 1) exactly for a
    plane.
    """
    a_k = weight * area
    sub = col.sub
    f = wp.vec3d(F0, F0, water.rho * water.g * a_k * sub)
    if water.free_surface == 1:
        f = wp.vec3d(-f[2] * surface[1], -f[2] * surface[2], f[2])
    if sub > F0:
        u = col.u
        uh = wp.vec3d(u[0], u[1], F0)
        side = water.c_form * width * sub * weight
        drag = -uh * (HALF * water.rho * (water.c_skin * a_k + side) * wp.length(uh))
        drag = drag - wp.vec3d(F0, F0, HALF * water.rho * water.c_vert * a_k * wp.abs(u[2]) * u[2])
        f = f + drag
        acc.drag = acc.drag + drag
        acc.drag_torque = acc.drag_torque + wp.cross(col.lever, drag)
    acc.force = acc.force + f
    acc.torque = acc.torque + wp.cross(col.lever, f)
    return acc


@wp.func
def water_load(water: Water, centre: wp.vec3d, rot: wp.mat33d, v: wp.vec3d, omega: wp.vec3d,
               u_water: wp.vec3d, surface: wp.vec3d, n_sides: int, radius: wp.float64,
               h: wp.float64, area: wp.float64) -> WaterLoad:
    """Sum of `add_column` over the footprint's area rule (`AreaRule`). A polygon's turned
    outline is made once for its columns' widths; a circle's width is 2 R."""
    wl = WaterLoad()
    rule = area_rule(n_sides, radius)
    projected = int(0)
    outline = Outline()
    if water.projected_width == 1 and n_sides > 0:
        projected = 1
        outline = turned_outline(rot, n_sides, radius)
    for k in range(rule.count):
        p = area_point(rule, k)
        col = column_at(water, centre, rot, v, omega, u_water, surface, h, p[0], p[1])
        width = wp.float64(2.0) * radius
        if projected == 1 and col.sub > F0:
            width = width_across(outline, n_sides, radius, wp.vec3d(col.u[0], col.u[1], F0))
        wl = add_column(wl, water, col, surface, area, p[2], width)
        rule = area_rule_next(rule, k)
    return wl


@wp.func
def add_water(load: Load, water: Water, floe: Floe, u_water: wp.vec3d, surface: wp.vec3d) -> Load:
    """The water's load on the floe (`water_load`), with u_water the water's velocity at it
    (m/s) and surface its surface plane (zeta m, slope; read with water.free_surface); its
    drag is a dissipative force of the energy books (see `integrate`)."""
    wl = water_load(water, floe.x, wp.quat_to_matrix(floe.q), floe.v, floe.w, u_water, surface,
                    floe.n_sides, floe.radius, floe.thickness, floe.area)
    load.force = load.force + wl.force
    load.torque = load.torque + wl.torque
    load.loss_force = wl.drag
    load.loss_torque = wl.drag_torque
    return load
