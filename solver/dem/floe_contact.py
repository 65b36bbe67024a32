"""Floe-floe contact, in the water plane or vertical (rafting, one floe pushed under another).

A floe pair is always evaluated in index order (lower index as `a`), so the two threads that
see it compute bit-identical forces of opposite sign: momentum is conserved to rounding and
the tangential springs stored on both sides stay equal.
"""

import warp as wp

from .constants import F0, F1, HALF, MAX_NEIGHBOURS, OVERLAP_RECOVERY_M_S
from .contact_law import ContactLaw, friction_spring, normal_spring
from .floe_arrays import ContactHistory, Floe, Floes, Load
from .geometry import PlanarContact, planar_contact, yaw_of

# A pair's contact direction, kept in its history (ContactHistory.nb_up) while it lasts.
UP_NONE = wp.constant(-1)      # not touching last step
UP_PLANE = wp.constant(0)      # in the water plane
UP_B_ABOVE = wp.constant(1)    # vertical (rafting), floe b on top
UP_A_ABOVE = wp.constant(2)    # vertical, floe a on top


@wp.struct
class Faces:
    bottom: wp.float64         # heights of a floe's two faces above a point of the plane, m
    top: wp.float64
    level: int                 # 0: tilted past 30 deg (no longer a level plate there)


@wp.func
def face_heights(c: wp.vec3d, q: wp.quatd, h: wp.float64, p: wp.vec2d) -> Faces:
    """Where the vertical through p meets the floe's faces n.(X - c) = +-h/2 (n its axis).
    Only for a floe within 30 deg of level: tipped further (a thick floe rolled over by
    the stem), its faces' heights a radius away differ from its centre's by more than its
    thickness and the level-plate picture of a rafting contact no longer holds."""
    n = wp.quat_rotate(q, wp.vec3d(F0, F0, F1))
    r = Faces()
    if wp.abs(n[2]) < wp.float64(0.866):
        return r
    r.level = 1
    s = -(n[0] * (p[0] - c[0]) + n[1] * (p[1] - c[1]))
    z1 = c[2] + (s + HALF * h) / n[2]
    z2 = c[2] + (s - HALF * h) / n[2]
    r.bottom = wp.min(z1, z2)
    r.top = wp.max(z1, z2)
    return r


@wp.struct
class Vertical:
    """The vertical contact of a level pair at a point of the plane: depth of the lower floe's
    top face above the upper one's bottom face (m; -1: none), the normal from a to b, and
    the height between the two faces (m)."""

    depth: wp.float64
    normal: wp.vec3d
    z: wp.float64
    order: int                     # UP_B_ABOVE or UP_A_ABOVE


@wp.func
def vertical_contact(xa: wp.vec3d, qa: wp.quatd, ha: wp.float64, xb: wp.vec3d, qb: wp.quatd,
                     hb: wp.float64, p: wp.vec2d, up_prev: int) -> Vertical:
    """Floes a and b (centres, orientations, thicknesses) one above the other at p; looked for
    only where the contact was not in the plane last step (up_prev, see `add_floe_contacts`):
    an in-plane contact never turns vertical. Which floe is on top is the contact's own: a
    new contact takes it from the centres' heights, one that lasts keeps it (up_prev
    UP_B_ABOVE or UP_A_ABOVE), so the depth stays continuous when the lower floe, pushed up,
    reaches the upper one's height. Taken anew each step, the roles swapped there and the
    depth jumped by about a thickness in one step (E 133.6 MPa, realization 0, t = 21.1 s:
    2.3 cm, 2.7e4 N on a 0.76 kg floe)."""
    r = Vertical()
    r.depth = -F1
    r.normal = wp.vec3d(F0, F0, F1)
    r.z = F0
    r.order = UP_B_ABOVE
    if up_prev != UP_PLANE:
        fa = face_heights(xa, qa, ha, p)
        fb = face_heights(xb, qb, hb, p)
        if fa.level == 1 and fb.level == 1:
            if up_prev == UP_A_ABOVE or (up_prev == UP_NONE and xb[2] < xa[2]):
                r.order = UP_A_ABOVE
                r.normal = wp.vec3d(F0, F0, -F1)
                r.depth = fb.top - fa.bottom
                r.z = HALF * (fb.top + fa.bottom)
            else:                  # b above a: pushed up
                r.depth = fa.top - fb.bottom
                r.z = HALF * (fa.top + fb.bottom)
    return r


@wp.struct
class PairLoad:
    """The load of a floe pair on b (a takes the opposite), torques about floe i's centre."""

    force: wp.vec3d
    torque: wp.vec3d
    loss_force: wp.vec3d           # its dissipative part
    loss_torque: wp.vec3d
    energy: wp.float64             # elastic energy of the pair, J
    xi: wp.vec3d                   # the tangential spring, m
    max_depth: wp.float64          # the deepest geometric depth so far (carried in), m


@wp.func
def pair_load(law: ContactLaw, floes: Floes, a: int, b: int, x_i: wp.vec3d, pc: PlanarContact,
              vertical: Vertical, up: int, p_up: wp.vec2d, d0: wp.float64, zc: wp.float64,
              xi_prev: wp.vec3d, dt: wp.float64, max_depth: wp.float64) -> PairLoad:
    """The contact's manifold, one point (corners, circles, rafting) or two (an edge along an
    edge, whose two ends resist turning): a normal spring at each point, the stiffness shared
    between them, depths less the offset d0; one tangential spring at the manifold's centre,
    capped by mu times the elastic load."""
    count = pc.count
    nrm = wp.vec3d(pc.normal[0], pc.normal[1], F0)
    if up != UP_PLANE:
        count = 1
        nrm = vertical.normal
        zc = vertical.z
    xa = floes.x[a]
    xb = floes.x[b]
    m_eff = floes.mass[a] * floes.mass[b] / (floes.mass[a] + floes.mass[b])
    r_star = floes.radius[a] * floes.radius[b] / (floes.radius[a] + floes.radius[b])
    va = floes.v[a]
    vb = floes.v[b]
    wa = floes.w[a]
    wb = floes.w[b]
    share = F1 / wp.float64(count)
    r = PairLoad()
    r.max_depth = max_depth
    elastic = F0
    k_n = F0
    c_n = F0
    centre = wp.vec3d(F0, F0, F0)
    for m in range(count):
        p2 = pc.point
        dm = pc.depth
        if m == 1:
            p2 = pc.point2
            dm = pc.depth2
        if up != UP_PLANE:
            p2 = p_up
            dm = vertical.depth
        r.max_depth = wp.max(r.max_depth, dm)   # the geometric depth, for `check`
        dm = wp.max(dm - d0, F0)
        point = wp.vec3d(p2[0], p2[1], zc)
        v_rel = (vb + wp.cross(wb, point - xb)) - (va + wp.cross(wa, point - xa))
        nr = normal_spring(law, law.k_floe * share, r_star, m_eff * share, dm,
                           -wp.dot(v_rel, nrm))
        r.force = r.force + nrm * nr.force
        r.torque = r.torque + wp.cross(point - x_i, nrm * nr.force)
        r.loss_force = r.loss_force + nrm * (nr.force - nr.elastic)
        r.loss_torque = r.loss_torque + wp.cross(point - x_i, nrm * (nr.force - nr.elastic))
        elastic = elastic + nr.elastic
        k_n = k_n + nr.k_tangent
        c_n = c_n + nr.damping
        r.energy = r.energy + nr.energy
        centre = centre + point * share
    v_rel = (vb + wp.cross(wb, centre - xb)) - (va + wp.cross(wa, centre - xa))
    v_rel = wp.vec3d(v_rel[0], v_rel[1], F0)
    tr = friction_spring(law, k_n, c_n, law.mu_floe * elastic, nrm,
                         v_rel - nrm * wp.dot(v_rel, nrm), xi_prev, dt)
    r.force = r.force + tr.force
    r.torque = r.torque + wp.cross(centre - x_i, tr.force)
    r.loss_force = r.loss_force + tr.loss
    r.loss_torque = r.loss_torque + wp.cross(centre - x_i, tr.loss)
    r.energy = r.energy + tr.energy
    r.xi = tr.xi
    return r


@wp.func
def add_floe_contacts(load: Load, i: int, floe: Floe, floes: Floes, grid: wp.uint64,
                      query_radius: float, law: ContactLaw, dt: wp.float64, old: ContactHistory,
                      new: ContactHistory) -> Load:
    """Floe i against its neighbours within query_radius (m) in the hash grid: their pair
    loads, half of each pair's elastic energy, and the pairs' springs from `old` into `new`."""
    xi_ = floe.x
    ri = floe.radius
    hi = floe.thickness
    slot = int(0)
    query = wp.hash_grid_query(grid, wp.vec3(float(xi_[0]), float(xi_[1]), float(xi_[2])), query_radius,
                               floes.field[i])   # its own field's floes alone
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if j == i:
            continue
        xj = floes.x[j]
        rj = floes.radius[j]
        dx = xj[0] - xi_[0]
        dy = xj[1] - xi_[1]
        if dx * dx + dy * dy >= (ri + rj) * (ri + rj):
            continue
        hj = floes.thickness[j]
        z_lo = wp.max(xi_[2] - HALF * hi, xj[2] - HALF * hj)
        z_hi = wp.min(xi_[2] + HALF * hi, xj[2] + HALF * hj)
        if z_hi - z_lo <= -HALF * (hi + hj):
            continue               # a thickness or more apart: not even tilted can they meet
        a = wp.min(i, j)
        b = wp.max(i, j)
        xa = floes.x[a]
        xb = floes.x[b]
        pc = planar_contact(wp.vec2d(xa[0], xa[1]), yaw_of(floes.q[a]), int(floes.n_sides[a]),
                            floes.radius[a], wp.vec2d(xb[0], xb[1]), yaw_of(floes.q[b]),
                            int(floes.n_sides[b]), floes.radius[b])
        if pc.touching == 0:
            continue
        # The contact's direction: in the water plane (depth: the outlines' overlap) or
        # vertical (rafting: one floe under the other; depth: the overlap of the lower
        # floe's top face and the upper's bottom face where the footprints overlap). A new
        # contact takes the shallower of the two (the least-penetration axis, as for boxes),
        # so a floe pushed under its neighbour meets it gradually as it rises instead of at
        # the full in-plane depth; a contact then keeps its direction while it lasts, so a
        # jam whose soft springs overlap deeper than the ice is thick stays in the plane.
        xi_prev = wp.vec3d(F0, F0, F0)
        up_prev = int(UP_NONE)     # not touching last step, in the plane, or vertical (which on top)
        d0 = F0
        for s in range(MAX_NEIGHBOURS):
            if old.nb_id[i, s] == j:
                xi_prev = old.nb_xi[i, s]
                up_prev = old.nb_up[i, s]
                d0 = old.nb_d0[i, s]
        depth_plane = -F1          # not a contact in the plane unless the ranges overlap
        if z_hi > z_lo:
            depth_plane = pc.depth
            if pc.count == 2:
                depth_plane = wp.max(depth_plane, pc.depth2)
        # the vertical contact acts where the footprints overlap: between the centres,
        # nearer the smaller floe (the overlap's centroid for equal floes)
        p_up = (wp.vec2d(xa[0], xa[1]) * floes.radius[b] + wp.vec2d(xb[0], xb[1]) * floes.radius[a]) / (
            floes.radius[a] + floes.radius[b])
        vert = vertical_contact(xa, floes.q[a], floes.thickness[a], xb, floes.q[b], floes.thickness[b],
                                p_up, up_prev)
        up = up_prev
        if up_prev == UP_NONE:
            up = UP_PLANE
            if vert.depth > F0 and (depth_plane <= F0 or vert.depth < depth_plane):
                up = vert.order
        depth = depth_plane
        if up != UP_PLANE:
            depth = vert.depth
        if depth <= F0:
            continue
        # A contact that starts deeper than the pair can close in one step (floes tilted
        # or pushed under, whose simplified geometry meets all at once) would fire its
        # spring at full depth. Its start depth beyond that is taken as an offset d0 that
        # shrinks with the depth and at OVERLAP_RECOVERY_M_S, so the pair is eased apart
        # instead of thrown (a numerical shortcut, rare: see docs/model.md).
        if up_prev == UP_NONE:
            closing = dt * wp.float64(2.0) * (wp.length(floes.v[b] - floes.v[a])
                                              + wp.length(floes.w[a]) * floes.radius[a]
                                              + wp.length(floes.w[b]) * floes.radius[b])
            d0 = wp.max(depth - closing, F0)
        else:
            d0 = wp.max(wp.min(d0, depth) - OVERLAP_RECOVERY_M_S * dt, F0)
        pair = pair_load(law, floes, a, b, xi_, pc, vert, up, p_up, d0, HALF * (z_lo + z_hi),
                         xi_prev, dt, load.max_depth)
        sign = F1
        if i == a:
            sign = -F1
        load.force = load.force + pair.force * sign
        load.torque = load.torque + pair.torque * sign
        load.loss_force = load.loss_force + pair.loss_force * sign
        load.loss_torque = load.loss_torque + pair.loss_torque * sign
        load.elastic_energy = load.elastic_energy + HALF * pair.energy
        load.max_depth = pair.max_depth
        load.n_contacts = load.n_contacts + 1
        if slot < MAX_NEIGHBOURS:
            new.nb_id[i, slot] = j
            new.nb_xi[i, slot] = pair.xi
            new.nb_up[i, slot] = up
            new.nb_d0[i, slot] = d0
            slot = slot + 1
    for s in range(slot, MAX_NEIGHBOURS):
        new.nb_id[i, s] = -1
    return load
