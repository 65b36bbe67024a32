"""Floe-floe contact, in the water plane or vertical (rafting, one floe pushed under another).

A floe pair is always evaluated in index order (lower index as `a`), so its two floes get
bit-identical forces of opposite sign: momentum is conserved to rounding and the tangential
springs stored on both sides stay equal. Each step evaluates a pair once, by its lower
floe (`find_floe_pairs`), and both floes gather it from there in the hash grid's order
(`add_floe_contacts`): the same sums as when each floe evaluated all its pairs itself, for
half the work (a touching pair's evaluation is most of the force kernel's time in a pile).
"""

import warp as wp

from .constants import F0, F1, HALF, MAX_NEIGHBOURS, OVERLAP_RECOVERY_M_S, PAIR_SLOTS
from .contact_law import ContactLaw, friction_spring, normal_spring
from .floe_arrays import ContactHistory, Floes, Load, Selection, skipped, struct_from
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
    """The load of a floe pair on b (a takes the opposite), its torques about each floe's
    centre, and the contact's state for the histories."""

    contact: int                   # 1: in contact this step (0: the rest is unset)
    force: wp.vec3d
    torque_a: wp.vec3d             # about a's centre
    torque_b: wp.vec3d             # about b's centre
    loss_force: wp.vec3d           # its dissipative part
    loss_torque_a: wp.vec3d
    loss_torque_b: wp.vec3d
    energy: wp.float64             # elastic energy of the pair, J
    xi: wp.vec3d                   # the tangential spring, m
    up: int                        # its direction (UP_PLANE, UP_B_ABOVE, UP_A_ABOVE)
    d0: wp.float64                 # its start-depth offset, m
    max_depth: wp.float64          # the deepest geometric depth of its points, m


@wp.func
def pair_load(law: ContactLaw, floes: Floes, a: int, b: int, pc: PlanarContact,
              vertical: Vertical, up: int, p_up: wp.vec2d, d0: wp.float64, zc: wp.float64,
              xi_prev: wp.vec3d, dt: wp.float64) -> PairLoad:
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
    r.contact = 1
    r.up = up
    r.d0 = d0
    r.max_depth = wp.float64(-1.0e30)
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
        r.torque_a = r.torque_a + wp.cross(point - xa, nrm * nr.force)
        r.torque_b = r.torque_b + wp.cross(point - xb, nrm * nr.force)
        r.loss_force = r.loss_force + nrm * (nr.force - nr.elastic)
        r.loss_torque_a = r.loss_torque_a + wp.cross(point - xa, nrm * (nr.force - nr.elastic))
        r.loss_torque_b = r.loss_torque_b + wp.cross(point - xb, nrm * (nr.force - nr.elastic))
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
    r.torque_a = r.torque_a + wp.cross(centre - xa, tr.force)
    r.torque_b = r.torque_b + wp.cross(centre - xb, tr.force)
    r.loss_force = r.loss_force + tr.loss
    r.loss_torque_a = r.loss_torque_a + wp.cross(centre - xa, tr.loss)
    r.loss_torque_b = r.loss_torque_b + wp.cross(centre - xb, tr.loss)
    r.energy = r.energy + tr.energy
    r.xi = tr.xi
    return r


@wp.func
def may_touch(xi: wp.vec3d, ri: wp.float64, hi: wp.float64, xj: wp.vec3d, rj: wp.float64,
              hj: wp.float64) -> int:
    """0 where floes i and j (centres, circumradii, thicknesses) are told apart cheaply: their
    circumcircles apart, or their heights a thickness or more apart (not even tilted can
    they meet); else 1. Symmetric in i and j, bit for bit."""
    dx = xj[0] - xi[0]
    dy = xj[1] - xi[1]
    if dx * dx + dy * dy >= (ri + rj) * (ri + rj):
        return 0
    z_lo = wp.max(xi[2] - HALF * hi, xj[2] - HALF * hj)
    z_hi = wp.min(xi[2] + HALF * hi, xj[2] + HALF * hj)
    if z_hi - z_lo <= -HALF * (hi + hj):
        return 0
    return 1


@wp.func
def history_slot(nb_id: wp.array2d(dtype=wp.int32), i: int, j: int) -> int:
    """Floe i's history slot of its contact with j, -1: none. The slots fill from the first,
    -1 after the last (see `add_floe_contacts`), so the search stops at the first empty one."""
    for s in range(MAX_NEIGHBOURS):
        nb = nb_id[i, s]
        if nb == j:
            return s
        if nb == -1:
            return -1
    return -1


@wp.struct
class Spring:
    """What a floe remembers of a pair from the last step: its tangential spring (m), its
    direction (UP_NONE: they did not touch) and its start-depth offset (m)."""

    xi: wp.vec3d
    up: int
    d0: wp.float64


@wp.func
def remembered(nb_id: wp.array2d(dtype=wp.int32), nb_xi: wp.array2d(dtype=wp.vec3d),
               nb_up: wp.array2d(dtype=wp.int32), nb_d0: wp.array2d(dtype=wp.float64),
               i: int, j: int) -> Spring:
    """Floe i's `Spring` of its pair with j in a history (its nb_* arrays: a whole
    ContactHistory would be copied at each call)."""
    spring = Spring()
    spring.up = UP_NONE
    s = history_slot(nb_id, i, j)
    if s >= 0:
        spring.xi = nb_xi[i, s]
        spring.up = nb_up[i, s]
        spring.d0 = nb_d0[i, s]
    return spring


@wp.func
def remember(nb_id: wp.array2d(dtype=wp.int32), nb_xi: wp.array2d(dtype=wp.vec3d),
             nb_up: wp.array2d(dtype=wp.int32), nb_d0: wp.array2d(dtype=wp.float64),
             i: int, slot: int, j: int, pair: PairLoad) -> int:
    """Floe i's pair with j (in contact) into history slot `slot`, if the history has it;
    the next free slot."""
    if slot >= MAX_NEIGHBOURS:
        return slot
    nb_id[i, slot] = j
    nb_xi[i, slot] = pair.xi
    nb_up[i, slot] = pair.up
    nb_d0[i, slot] = pair.d0
    return slot + 1


@wp.func
def touching_pair(law: ContactLaw, floes: Floes, a: int, b: int, pc: PlanarContact,
                  prev: Spring, dt: wp.float64) -> PairLoad:
    """The contact of floes a < b whose outlines touch (`planar_contact` pc), with the pair's
    `Spring` from the last step (up UP_NONE: it is new). contact 0: it has no depth."""
    xa = floes.x[a]
    xb = floes.x[b]
    ha = floes.thickness[a]
    hb = floes.thickness[b]
    z_lo = wp.max(xa[2] - HALF * ha, xb[2] - HALF * hb)
    z_hi = wp.min(xa[2] + HALF * ha, xb[2] + HALF * hb)
    # The contact's direction: in the water plane (depth: the outlines' overlap) or
    # vertical (rafting: one floe under the other; depth: the overlap of the lower
    # floe's top face and the upper's bottom face where the footprints overlap). A new
    # contact takes the shallower of the two (the least-penetration axis, as for boxes),
    # so a floe pushed under its neighbour meets it gradually as it rises instead of at
    # the full in-plane depth; a contact then keeps its direction while it lasts, so a
    # jam whose soft springs overlap deeper than the ice is thick stays in the plane.
    depth_plane = -F1          # not a contact in the plane unless the ranges overlap
    if z_hi > z_lo:
        depth_plane = pc.depth
        if pc.count == 2:
            depth_plane = wp.max(depth_plane, pc.depth2)
    # the vertical contact acts where the footprints overlap: between the centres,
    # nearer the smaller floe (the overlap's centroid for equal floes)
    p_up = (wp.vec2d(xa[0], xa[1]) * floes.radius[b] + wp.vec2d(xb[0], xb[1]) * floes.radius[a]) / (
        floes.radius[a] + floes.radius[b])
    vert = vertical_contact(xa, floes.q[a], ha, xb, floes.q[b], hb, p_up, prev.up)
    up = prev.up
    if prev.up == UP_NONE:
        up = UP_PLANE
        if vert.depth > F0 and (depth_plane <= F0 or vert.depth < depth_plane):
            up = vert.order
    depth = depth_plane
    if up != UP_PLANE:
        depth = vert.depth
    if depth <= F0:
        return PairLoad()
    # A contact that starts deeper than the pair can close in one step (floes tilted
    # or pushed under, whose simplified geometry meets all at once) would fire its
    # spring at full depth. Its start depth beyond that is taken as an offset d0 that
    # shrinks with the depth and at OVERLAP_RECOVERY_M_S, so the pair is eased apart
    # instead of thrown (a numerical shortcut, rare: see docs/model.md).
    d0 = prev.d0
    if prev.up == UP_NONE:
        closing = dt * wp.float64(2.0) * (wp.length(floes.v[b] - floes.v[a])
                                          + wp.length(floes.w[a]) * floes.radius[a]
                                          + wp.length(floes.w[b]) * floes.radius[b])
        d0 = wp.max(depth - closing, F0)
    else:
        d0 = wp.max(wp.min(d0, depth) - OVERLAP_RECOVERY_M_S * dt, F0)
    return pair_load(law, floes, a, b, pc, vert, up, p_up, d0, HALF * (z_lo + z_hi), prev.xi, dt)


@wp.func
def own_pair(law: ContactLaw, floes: Floes, old: ContactHistory, i: int, j: int,
             dt: wp.float64) -> PairLoad:
    """The contact of floes i and j (which `may_touch`) as floe i evaluates it by itself: in
    index order (a the lower), with the spring, direction and offset floe i remembers."""
    a = wp.min(i, j)
    b = wp.max(i, j)
    xa = floes.x[a]
    xb = floes.x[b]
    pc = planar_contact(wp.vec2d(xa[0], xa[1]), yaw_of(floes.q[a]), int(floes.n_sides[a]),
                        floes.radius[a], wp.vec2d(xb[0], xb[1]), yaw_of(floes.q[b]),
                        int(floes.n_sides[b]), floes.radius[b])
    if pc.touching == 0:
        return PairLoad()
    return touching_pair(law, floes, a, b, pc,
                         remembered(old.nb_id, old.nb_xi, old.nb_up, old.nb_d0, i, j), dt)


@wp.func
def add_pair(load: Load, i: int, j: int, pair: PairLoad) -> Load:
    """The pair's load on floe i (b takes it, a the opposite; torques about i's centre)."""
    if i < j:
        load.force = load.force - pair.force
        load.torque = load.torque - pair.torque_a
        load.loss_force = load.loss_force - pair.loss_force
        load.loss_torque = load.loss_torque - pair.loss_torque_a
    else:
        load.force = load.force + pair.force
        load.torque = load.torque + pair.torque_b
        load.loss_force = load.loss_force + pair.loss_force
        load.loss_torque = load.loss_torque + pair.loss_torque_b
    load.elastic_energy = load.elastic_energy + HALF * pair.energy
    load.max_depth = wp.max(load.max_depth, pair.max_depth)
    load.n_contacts = load.n_contacts + 1
    return load


@wp.func
def add_floe_contacts_alone(load: Load, i: int, floes: Floes, grid: wp.uint64,
                            query_radius: float, law: ContactLaw, dt: wp.float64,
                            old: ContactHistory, new: ContactHistory) -> Load:
    """Floe i against its neighbours within query_radius (m) in the hash grid, each pair
    evaluated here (`own_pair`): their pair loads, half of each pair's elastic energy, and
    the pairs' springs from `old` into `new`."""
    xi_ = floes.x[i]
    ri = floes.radius[i]
    hi = floes.thickness[i]
    slot = int(0)
    query = wp.hash_grid_query(grid, wp.vec3(float(xi_[0]), float(xi_[1]), float(xi_[2])), query_radius,
                               floes.field[i])   # its own field's floes alone
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if j == i or may_touch(xi_, ri, hi, floes.x[j], floes.radius[j], floes.thickness[j]) == 0:
            continue
        # own_pair, in line: a call per neighbour would copy its struct arguments
        a = wp.min(i, j)
        b = wp.max(i, j)
        xa = floes.x[a]
        xb = floes.x[b]
        pc = planar_contact(wp.vec2d(xa[0], xa[1]), yaw_of(floes.q[a]), int(floes.n_sides[a]),
                            floes.radius[a], wp.vec2d(xb[0], xb[1]), yaw_of(floes.q[b]),
                            int(floes.n_sides[b]), floes.radius[b])
        if pc.touching == 0:
            continue
        pair = touching_pair(law, floes, a, b, pc,
                             remembered(old.nb_id, old.nb_xi, old.nb_up, old.nb_d0, i, j), dt)
        if pair.contact == 1:
            load = add_pair(load, i, j, pair)
            slot = remember(new.nb_id, new.nb_xi, new.nb_up, new.nb_d0, i, slot, j, pair)
    for s in range(slot, MAX_NEIGHBOURS):
        new.nb_id[i, s] = -1
    return load


# Each step's floe pairs, evaluated once by the pair's lower floe (`find_floe_pairs`) and
# gathered by both (`add_floe_contacts`). A slot's kind:
PAIR_CONTACT = wp.constant(1)     # the pair touches: the slot holds its load
PAIR_UNSHARED = wp.constant(2)    # the two floes remember the pair differently (one was not
                                  # stepped, or ran out of history slots): the higher floe
                                  # evaluates it for itself, as it did alone
# A slot's load: force, torque_a, torque_b, loss_force, loss_torque_a, loss_torque_b, xi
# (3 each), energy, d0, max_depth; its kind carries the direction up as kind // 4 - 1.
PairVec = wp.types.vector(length=24, dtype=wp.float64)


@wp.struct
class PairStore:
    """Per floe: the neighbours that `may_touch` it, in the grid's order, and its pairs with
    higher floes that touch or that the two remember differently. A count of -1: more
    than the table holds (the floe then evaluates each of its pairs by itself)."""

    n_near: wp.array(dtype=wp.int32)
    near: wp.array2d(dtype=wp.int32)         # MAX_NEIGHBOURS of them
    n_pairs: wp.array(dtype=wp.int32)
    pair_j: wp.array2d(dtype=wp.int32)       # PAIR_SLOTS of them: the higher floe
    kind: wp.array2d(dtype=wp.int32)
    load: wp.array2d(dtype=PairVec)


@wp.func
def packed(p: PairLoad) -> PairVec:
    v = PairVec()
    for k in range(3):
        v[k] = p.force[k]
        v[3 + k] = p.torque_a[k]
        v[6 + k] = p.torque_b[k]
        v[9 + k] = p.loss_force[k]
        v[12 + k] = p.loss_torque_a[k]
        v[15 + k] = p.loss_torque_b[k]
        v[18 + k] = p.xi[k]
    v[21] = p.energy
    v[22] = p.d0
    v[23] = p.max_depth
    return v


@wp.func
def unpacked(v: PairVec, kind: int) -> PairLoad:
    p = PairLoad()
    if kind % 2 == 0:          # no PAIR_CONTACT
        return p
    p.contact = 1
    p.force = wp.vec3d(v[0], v[1], v[2])
    p.torque_a = wp.vec3d(v[3], v[4], v[5])
    p.torque_b = wp.vec3d(v[6], v[7], v[8])
    p.loss_force = wp.vec3d(v[9], v[10], v[11])
    p.loss_torque_a = wp.vec3d(v[12], v[13], v[14])
    p.loss_torque_b = wp.vec3d(v[15], v[16], v[17])
    p.xi = wp.vec3d(v[18], v[19], v[20])
    p.energy = v[21]
    p.d0 = v[22]
    p.max_depth = v[23]
    p.up = kind / 4 - 1
    return p


@wp.func
def find_floe_pairs(i: int, floes: Floes, grid: wp.uint64, query_radius: float, law: ContactLaw,
                    dt: wp.float64, old: ContactHistory, store: PairStore):
    """Floe i's neighbours within query_radius (m) in the hash grid that `may_touch` it, and
    its pairs with the higher ones, into `store`."""
    xi_ = floes.x[i]
    ri = floes.radius[i]
    hi = floes.thickness[i]
    yaw_i = yaw_of(floes.q[i])     # i is the lower floe of every pair it evaluates
    n_near = int(0)
    n_pairs = int(0)
    query = wp.hash_grid_query(grid, wp.vec3(float(xi_[0]), float(xi_[1]), float(xi_[2])), query_radius,
                               floes.field[i])   # its own field's floes alone
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if j == i or may_touch(xi_, ri, hi, floes.x[j], floes.radius[j], floes.thickness[j]) == 0:
            continue
        if n_near >= 0:
            if n_near < MAX_NEIGHBOURS:
                store.near[i, n_near] = j
                n_near = n_near + 1
            else:
                n_near = -1
        if j < i or n_pairs < 0:
            continue
        # what each floe remembers of the pair: alike, unless one was not stepped
        prev = remembered(old.nb_id, old.nb_xi, old.nb_up, old.nb_d0, i, j)
        prev_j = remembered(old.nb_id, old.nb_xi, old.nb_up, old.nb_d0, j, i)
        kind = int(0)
        if prev_j.up != prev.up or prev_j.d0 != prev.d0 or prev_j.xi[0] != prev.xi[0] \
                or prev_j.xi[1] != prev.xi[1] or prev_j.xi[2] != prev.xi[2]:
            kind = PAIR_UNSHARED
        pair = PairLoad()
        xj = floes.x[j]
        pc = planar_contact(wp.vec2d(xi_[0], xi_[1]), yaw_i, int(floes.n_sides[i]), ri,
                            wp.vec2d(xj[0], xj[1]), yaw_of(floes.q[j]), int(floes.n_sides[j]),
                            floes.radius[j])
        if pc.touching == 1:
            pair = touching_pair(law, floes, i, j, pc, prev, dt)
        kind = kind + pair.contact + 4 * (pair.up + 1)
        if kind % 4 != 0:
            if n_pairs < PAIR_SLOTS:
                store.pair_j[i, n_pairs] = j
                store.kind[i, n_pairs] = kind
                store.load[i, n_pairs] = packed(pair)
                n_pairs = n_pairs + 1
            else:
                n_pairs = -1
    store.n_near[i] = n_near
    store.n_pairs[i] = n_pairs


# Inlined into floe_forces: out of line, the CPU build copied its struct arguments (about
# 2 KB) at every call, and the gather cost 3 to 16 % more of a case's wall time (V1, E, S,
# R; docs/performance.md). Inlining add_body_contacts as well made the R turn 10 % slower.
@wp.func(inline=True)
def add_floe_contacts(load: Load, i: int, floes: Floes, grid: wp.uint64, query_radius: float,
                      law: ContactLaw, dt: wp.float64, old: ContactHistory, new: ContactHistory,
                      store: PairStore, selection: Selection) -> Load:
    """Floe i's contacts with the neighbours `find_floe_pairs` listed, in the grid's order:
    their pair loads, half of each pair's elastic energy, and the pairs' springs from `old`
    into `new`. A pair's load is its lower floe's (that floe's slot), where that floe was
    stepped, met floe i, and remembers the pair as floe i does; else it is evaluated here,
    bit for bit as the lower floe would, as is every pair of a floe whose table overflowed
    (`add_floe_contacts_alone`)."""
    n_near = store.n_near[i]
    if n_near < 0:
        return add_floe_contacts_alone(load, i, floes, grid, query_radius, law, dt, old, new)
    n_own = store.n_pairs[i]
    own = int(0)
    slot = int(0)
    for c in range(n_near):
        j = store.near[i, c]
        src = int(-1)          # whose slot holds the pair (-1: none, it does not touch)
        s_src = int(0)
        alone = int(0)         # 1: evaluate it here
        if j > i:
            if n_own < 0:
                alone = int(1)
            elif own < n_own and store.pair_j[i, own] == j:
                src = i        # i's slots are in the grid's order: j's is next, or none
                s_src = own
                own = own + 1
        else:
            alone = int(1)
            n_j = store.n_pairs[j]
            if not skipped(selection, j) and store.n_near[j] >= 0 and n_j >= 0:
                for s in range(store.n_near[j]):
                    if store.near[j, s] == i:
                        alone = int(0)         # j met i: its slots hold the pair, if any
                if alone == 0:
                    for s in range(n_j):
                        if store.pair_j[j, s] == i:
                            src = j
                            s_src = s
                            if store.kind[j, s] & PAIR_UNSHARED != 0:
                                alone = int(1)
        pair = PairLoad()
        if alone == 1:
            pair = own_pair(law, floes, old, i, j, dt)
        elif src >= 0:
            pair = unpacked(store.load[src, s_src], store.kind[src, s_src])
        if pair.contact == 1:
            load = add_pair(load, i, j, pair)
            slot = remember(new.nb_id, new.nb_xi, new.nb_up, new.nb_d0, i, slot, j, pair)
    for s in range(slot, MAX_NEIGHBOURS):
        new.nb_id[i, s] = -1
    return load


def pair_store(n: int, device) -> PairStore:
    """An empty PairStore for n floes (counts -1: nothing found yet)."""
    return struct_from(PairStore, None, n_near=wp.full(n, -1, dtype=wp.int32, device=device),
                       near=wp.zeros((n, MAX_NEIGHBOURS), dtype=wp.int32, device=device),
                       n_pairs=wp.full(n, -1, dtype=wp.int32, device=device),
                       pair_j=wp.zeros((n, PAIR_SLOTS), dtype=wp.int32, device=device),
                       kind=wp.zeros((n, PAIR_SLOTS), dtype=wp.int32, device=device),
                       load=wp.zeros((n, PAIR_SLOTS), dtype=PairVec, device=device))
