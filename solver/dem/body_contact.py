"""Floes against rigid bodies: walls (half-spaces) and one triangle mesh (the hull), whose
reactions are summed by hull zone. Where the DEM batches several ice fields, each field has
the mesh at its own pose and its own reactions (the walls stand where they are in every
field): a field meets the bodies as it would alone.

A floe meets a body at its outline points, the vertices (or ring points) of its top and
bottom faces, each at its deepest penetration into any body; and, where the mesh is near,
at the sharp edges of the mesh (a stem) sampled as feature points, which the outline
points miss. The floe's load is gathered by its own thread; the bodies' reactions are
summed with atomics, repeatable in the kernel module's deterministic mode.
"""

import warp as wp

from .constants import F0, F1, HALF, MESH_SLACK_M, QUARTER, SAMPLES
from .contact_law import ContactLaw, contact_spring
from .edge_contact import deepest_edge_touch
from .floe_arrays import ContactHistory, Floe, Load, struct_from
from .geometry import face_points, local_outline_point


@wp.struct
class Bodies:
    """The walls (bodies 0 .. n_planes - 1) and at most one mesh (body n_planes), in each of
    the DEM's ice fields (the mesh at its own pose in each)."""

    n_planes: int
    plane_point: wp.array(dtype=wp.vec3d)     # a point of each wall, m
    plane_normal: wp.array(dtype=wp.vec3d)    # its unit normal, into the water side
    plane_velocity: wp.array(dtype=wp.vec3d)  # m/s
    has_mesh: int
    mesh: wp.uint64                           # the wp.Mesh, in its body frame (m)
    revision: int                             # the owner's (dem.bodies.Bodies) revision
    mesh_sides_sound: int                     # 1: a point changes sides only across it (mesh_sides)
    # per field f: position (m), velocity (m/s), angular velocity (rad/s), world frame, at
    # 3 f .. 3 f + 2; orientation (x, y, z, w) at f: device arrays, so a captured graph sees
    # the pose written between launches
    mesh_motion: wp.array(dtype=wp.vec3d)
    mesh_orientation: wp.array(dtype=wp.quatd)
    mesh_box: wp.array(dtype=wp.vec3d)        # its bounding box (low, high corner), body frame, m
    feature_grid: wp.uint64                   # hash grid over the feature points
    feature_points: wp.array(dtype=wp.vec3)   # points along the mesh's sharp edges, body frame, m
    # the sharp edges as segments, for edge-edge contact (see edge_contact; n_edges 0: off)
    n_edges: int
    edge_grid: wp.uint64                      # hash grid over their midpoints
    edge_a: wp.array(dtype=wp.vec3d)          # end points, body frame, m
    edge_b: wp.array(dtype=wp.vec3d)
    edge_n1: wp.array(dtype=wp.vec3d)         # the two faces' outward unit normals, body frame
    edge_n2: wp.array(dtype=wp.vec3d)
    edge_half_length: wp.float64              # the longest edge's half length, m


def body_arrays(n_planes: int, plane_point, plane_normal, plane_velocity, mesh, revision,
                mesh_sides_sound, mesh_motion, mesh_orientation, mesh_box, feature_grid,
                feature_points, edges) -> Bodies:
    """`Bodies` of the first n_planes walls of the plane arrays and of `mesh` (a wp.Mesh, or
    None; its sides sound or not) at the owner's `revision`, with the hash grid (a
    wp.HashGrid) over its feature points and `edges` (a dict of the edge fields of
    `Bodies`)."""
    return struct_from(Bodies, None, n_planes=n_planes, plane_point=plane_point,
                       plane_normal=plane_normal, plane_velocity=plane_velocity,
                       has_mesh=0 if mesh is None else 1, mesh=0 if mesh is None else mesh.id,
                       revision=revision, mesh_sides_sound=int(mesh_sides_sound),
                       mesh_motion=mesh_motion, mesh_orientation=mesh_orientation, mesh_box=mesh_box,
                       feature_grid=feature_grid.id, feature_points=feature_points, **edges)


@wp.struct
class Reactions:
    """The floes' loads on the bodies, summed over a step (the mesh's zones and contacts over
    the steps until their owner clears them)."""

    body_force: wp.array(dtype=wp.vec3d)      # on each body of each field (`reaction_slot`), N
    body_torque: wp.array(dtype=wp.vec3d)     # about its point (a wall's, the mesh's origin), N m
    zone_x: wp.float64                        # the zones split the mesh's local x at +-zone_x, m
    zone_force: wp.array(dtype=wp.vec3d)      # on the mesh by field and hull zone (6 f + zone), N
    mesh_contacts: wp.array(dtype=wp.int32)   # by field


@wp.func
def in_box(p: wp.vec3d, lo: wp.vec3d, hi: wp.vec3d, pad: wp.float64) -> bool:
    """p within the box [lo, hi] grown by pad on every side."""
    return (p[0] > lo[0] - pad and p[0] < hi[0] + pad and p[1] > lo[1] - pad
            and p[1] < hi[1] + pad and p[2] > lo[2] - pad and p[2] < hi[2] + pad)


@wp.func
def reaction_slot(bodies: Bodies, field: int, body: int) -> int:
    """Where a field's body sums its reaction: the fields' bodies one after another."""
    return field * (bodies.n_planes + bodies.has_mesh) + body


@wp.func
def body_within(xi: wp.vec3d, pad: wp.float64, bodies: Bodies, moving_only: int, with_mesh: int,
                field: int) -> int:
    """1 where a wall (only a moving one, with `moving_only`) or, `with_mesh`, the mesh's
    bounding box (at its pose in `field`) comes within `pad` of the point xi."""
    near = int(0)
    for b in range(bodies.n_planes):
        if moving_only == 0 or wp.length(bodies.plane_velocity[b]) > F0:
            if -wp.dot(xi - bodies.plane_point[b], bodies.plane_normal[b]) > -pad:
                near = 1
    if with_mesh == 1:
        c_mesh = wp.quat_rotate_inv(bodies.mesh_orientation[field], xi - bodies.mesh_motion[3 * field])
        if in_box(c_mesh, bodies.mesh_box[0], bodies.mesh_box[1], pad):
            near = 1
    return near


@wp.struct
class SurfaceGap:
    """A signed mesh query's answer, kept for the queries after it (see `kept_answer`): the
    point asked (mesh frame, m), its signed distance to the surface found there (m, < 0
    inside) and the bodies' revision it was asked of (`Bodies.revision`, at least 1 once a
    mesh is set; 0: nothing kept)."""

    at: wp.vec3d
    distance: wp.float64
    revision: int


@wp.func
def signed_gap(mesh: wp.uint64, p: wp.vec3d, search: wp.float64, revision: int):
    """The mesh's closest point to p (mesh frame, m) within `search`, and what is kept of the
    query (nothing where the surface is farther: the side is then unknown)."""
    mq = wp.mesh_query_point_sign_normal(mesh, wp.vec3(float(p[0]), float(p[1]), float(p[2])),
                                         float(search))
    gap = SurfaceGap()
    cl64 = p
    if mq.result:
        cl = wp.mesh_eval_position(mesh, mq.face, mq.u, mq.v)
        cl64 = wp.vec3d(wp.float64(cl[0]), wp.float64(cl[1]), wp.float64(cl[2]))
        gap.at = p
        gap.distance = wp.float64(mq.sign) * wp.length(cl64 - p)
        gap.revision = revision
    return cl64, gap


@wp.func
def kept_answer(kept: SurfaceGap, p: wp.vec3d, dist: wp.float64, revision: int,
                sides_sound: int) -> int:
    """What `mesh_within` answers at p (1: the surface within dist; 0: farther, p outside),
    where a query kept settles it (else -1). The distance to a surface that does not move in
    the mesh frame changes by at most what the point moved; and where the mesh's sides are
    sound (mesh_sides), a point changes sides only across the surface. The single-precision
    slack on both queries keeps the answer the one a query would give, bit for bit: a floe
    away from the hull, or on it, asks once in the many short steps in which it moves
    millimetres."""
    answer = int(-1)
    if revision > 0 and kept.revision == revision:
        moved = wp.length(p - kept.at)
        s = kept.distance
        if wp.abs(s) + moved + MESH_SLACK_M <= dist:
            answer = 1
        elif sides_sound == 1 and s > F0 and s - moved > dist + MESH_SLACK_M:
            answer = 0
    return answer


@wp.func
def mesh_within(bodies: Bodies, p: wp.vec3d, dist: wp.float64, search: wp.float64,
                kept: SurfaceGap):
    """1 where the mesh's surface comes within `dist` of the point p (mesh frame), or p is
    inside the mesh with the surface within `search` (>= dist); a point deeper inside than
    `search` is not seen (as by the outline points' own queries, which search as far). The
    query is made only where `kept` does not settle it; returns the answer and what is kept."""
    near = kept_answer(kept, p, dist, bodies.revision, bodies.mesh_sides_sound)
    gap = kept
    if near < 0:
        near = 0
        cl, gap = signed_gap(bodies.mesh, p, search, bodies.revision)
        if gap.revision > 0:
            if gap.distance < F0 or wp.length(cl - p) <= dist:
                near = 1
    return near, gap


@wp.func
def floe_near_mesh(bodies: Bodies, c_mesh: wp.vec3d, ri: wp.float64, hi: wp.float64,
                   margin: wp.float64, kept: SurfaceGap):
    """1 where a floe (centre c_mesh in the mesh frame, radius ri, thickness hi) may come
    within `margin` of the mesh: every part of it lies within r_corner of its centre, so
    a centre farther than r_corner + margin from the surface cannot; one query at the
    centre in place of the outline points' (a millimetre of slack for the single-precision
    mesh), or none where `kept` settles it. The bounding box is tried first. Returns the
    answer and what is kept of the centre's query."""
    near = int(0)
    gap = kept
    if in_box(c_mesh, bodies.mesh_box[0], bodies.mesh_box[1], ri + hi + margin):
        r_corner = wp.sqrt(ri * ri + QUARTER * hi * hi)
        near, gap = mesh_within(bodies, c_mesh, r_corner + margin + MESH_SLACK_M,
                                wp.float64(2.0) * ri + hi + margin, kept)
    return near, gap


@wp.func
def hull_zone(x_local: wp.float64, y_local: wp.float64, zone_x: wp.float64):
    """0..5: bow port, bow starboard, midship port, midship starboard, stern port, stern
    starboard (body frame: x forward, y to port)."""
    z = 2
    if x_local > zone_x:
        z = 0
    if x_local < -zone_x:
        z = 4
    if y_local < wp.float64(0.0):
        z = z + 1
    return z


@wp.func
def add_body_contact(load: Load, floe: Floe, body: int, p: wp.vec3d, depth: wp.float64,
                     n: wp.vec3d, v_body: wp.vec3d, xi_old: wp.vec3d, law: ContactLaw,
                     dt: wp.float64, bodies: Bodies, reactions: Reactions,
                     mass_share: wp.float64):
    """One contact of the floe with `body` at the point p (depth m, n the unit normal from the
    body into the floe, v_body the body's velocity at p, m/s): its spring's load on the floe
    (and on its books), the opposite load on the body and, on the mesh, on its hull zone.
    Returns the load and the spring's new extension (m)."""
    sp = contact_spring(law, law.k_body, law.mu_body, floe.radius, mass_share, depth, n,
                        floe.v + wp.cross(floe.w, p - floe.x) - v_body, xi_old, dt)
    load.force = load.force + sp.force
    load.torque = load.torque + wp.cross(p - floe.x, sp.force)
    load.elastic_energy = load.elastic_energy + sp.energy
    load.body_power = load.body_power + wp.dot(sp.force, v_body)
    load.loss_force = load.loss_force + sp.loss
    load.loss_torque = load.loss_torque + wp.cross(p - floe.x, sp.loss)
    load.loss_body = load.loss_body + wp.dot(sp.loss, v_body)
    load.max_depth = wp.max(load.max_depth, depth)
    load.n_contacts = load.n_contacts + 1
    f = floe.field
    mesh_x = bodies.mesh_motion[3 * f]
    body_at = mesh_x
    if body < bodies.n_planes:
        body_at = bodies.plane_point[body]
    slot = reaction_slot(bodies, f, body)
    wp.atomic_add(reactions.body_force, slot, -sp.force)
    wp.atomic_add(reactions.body_torque, slot, wp.cross(p - body_at, -sp.force))
    if body == bodies.n_planes:
        pz = wp.quat_rotate_inv(bodies.mesh_orientation[f], p - mesh_x)
        wp.atomic_add(reactions.zone_force, 6 * f + hull_zone(pz[0], pz[1], reactions.zone_x), -sp.force)
        wp.atomic_add(reactions.mesh_contacts, f, 1)
    return load, sp.xi


@wp.struct
class Penetration:
    """A point's deepest penetration into any body: depth (m, 0: none), the body (-1: none),
    the unit normal out of it, and its velocity at the point (m/s)."""

    depth: wp.float64
    body: int
    normal: wp.vec3d
    v_body: wp.vec3d


@wp.struct
class Holds:
    """What a floe's outline points hold of the bodies. Staged (`found` 1, see
    Stepper.set_staged_forces), they are found one thread a point, by the kernels
    `floes_mesh_reach` and `outline_holds`, before the floe's thread gathers them: on a
    GPU one floe's 2 n_face mesh queries in a row are the longest chain of a short step,
    which waits for its slowest floe. Otherwise (`found` 0) the floe's own thread finds
    them as it gathers, by the same functions. Either way the mesh queries at each floe's
    centre and outline points are kept (`centre_gap`, `point_gap`), and one is made again
    only where the floe has moved too far for the kept one to give its answer (see
    `kept_answer`): the holds are the queries' bit for bit."""

    found: int
    mesh_near: wp.array(dtype=wp.int32)          # per floe: the mesh may be within reach
    pen: wp.array2d(dtype=Penetration)           # per floe and outline point (SAMPLES)
    keep: int                                    # 0: every query made (the check of the kept)
    centre_gap: wp.array(dtype=SurfaceGap)       # per floe: the query at its centre
    point_gap: wp.array2d(dtype=SurfaceGap)      # per floe and outline point


def hold_store(n: int, device, found: bool, keep: bool = True) -> Holds:
    """Holds for n floes (the holds scratch, each step writes what it reads; not `found`: none
    held), with room to keep every floe's mesh queries (none kept yet; not `keep`: none ever)."""
    rows = n if found else 1
    kept = max(n, 1) if keep else 1
    return struct_from(Holds, None, found=int(found), keep=int(keep),
                       mesh_near=wp.zeros(rows, dtype=wp.int32, device=device),
                       pen=wp.zeros((rows, SAMPLES), dtype=Penetration, device=device),
                       centre_gap=wp.zeros(kept, dtype=SurfaceGap, device=device),
                       point_gap=wp.zeros((kept, SAMPLES), dtype=SurfaceGap, device=device))


@wp.func
def deepest_penetration(p: wp.vec3d, bodies: Bodies, mesh_near: int, search: wp.float64,
                        field: int, keep: int, point_gap: wp.array2d(dtype=SurfaceGap), i: int,
                        k: int) -> Penetration:
    """The walls' and, where `mesh_near`, the mesh's (at its pose in `field`; within `search`
    of p, m) deepest hold of p, floe i's outline point k (whose mesh query is kept in
    point_gap, where `keep`: a point kept outside the mesh holds nothing of it until it has
    moved as far)."""
    r = Penetration()
    r.depth = F0
    r.body = int(-1)
    r.normal = wp.vec3d(F0, F0, F1)
    r.v_body = wp.vec3d(F0, F0, F0)
    for b in range(bodies.n_planes):
        d = -wp.dot(p - bodies.plane_point[b], bodies.plane_normal[b])
        if d > r.depth:
            r.depth = d
            r.body = b
            r.normal = bodies.plane_normal[b]
            r.v_body = bodies.plane_velocity[b]
    if mesh_near == 1:
        mesh_x = bodies.mesh_motion[3 * field]
        mesh_q = bodies.mesh_orientation[field]
        pl = wp.quat_rotate_inv(mesh_q, p - mesh_x)
        # only a point inside the mesh's bounding box can be inside the mesh
        if in_box(pl, bodies.mesh_box[0], bodies.mesh_box[1], F0):
            kept = SurfaceGap()
            if keep == 1:
                kept = point_gap[i, k]
            if kept_answer(kept, pl, F0, bodies.revision, bodies.mesh_sides_sound) != 0:
                cl64, gap = signed_gap(bodies.mesh, pl, search, bodies.revision)
                if keep == 1:
                    point_gap[i, k] = gap
                if gap.revision > 0 and gap.distance < F0:
                    d = -gap.distance
                    if d > r.depth:
                        r.depth = d
                        r.body = bodies.n_planes
                        r.normal = wp.quat_rotate(mesh_q, (cl64 - pl) / d)
                        r.v_body = bodies.mesh_motion[3 * field + 1] + wp.cross(
                            bodies.mesh_motion[3 * field + 2], p - mesh_x)
    return r


@wp.func
def outline_points(floe: Floe, bodies: Bodies, mesh_near: int) -> int:
    """How many outline points (top and bottom faces) of the floe meet the bodies: 2 n_face
    where a wall or the mesh is near, else none."""
    ri = floe.radius
    hi = floe.thickness
    near = int(0)
    for b in range(bodies.n_planes):
        if -wp.dot(floe.x - bodies.plane_point[b], bodies.plane_normal[b]) > -(ri + hi):
            near = 1
    if mesh_near == 1:
        near = 1
    n_face = face_points(floe.n_sides)
    if near == 0:
        n_face = 0
    return 2 * n_face


@wp.func
def outline_point(floe: Floe, k: int) -> wp.vec3d:
    """The floe's outline point k (world frame, m): of its bottom face for k < n_face, of its
    top face above."""
    n_face = face_points(floe.n_sides)
    lp = local_outline_point(floe.n_sides, floe.radius, k % n_face)
    zk = -HALF * floe.thickness
    if k >= n_face:
        zk = HALF * floe.thickness
    return floe.x + wp.quat_rotate(floe.q, wp.vec3d(lp[0], lp[1], zk))


@wp.func
def mesh_frame_centre(floe: Floe, bodies: Bodies) -> wp.vec3d:
    """The floe's centre in the frame of its field's mesh (m)."""
    return wp.quat_rotate_inv(bodies.mesh_orientation[floe.field],
                              floe.x - bodies.mesh_motion[3 * floe.field])


@wp.func
def mesh_reach(i: int, floe: Floe, bodies: Bodies, c_mesh: wp.vec3d, holds: Holds) -> int:
    """1 where the mesh may be within reach of floe i (centre c_mesh in the mesh frame): one
    query at its centre (kept in holds.centre_gap) spares the 2 n_face point queries where
    the floe is off the hull."""
    mesh_near = int(0)
    if bodies.has_mesh == 1:
        gap = SurfaceGap()
        if holds.keep == 1:
            gap = holds.centre_gap[i]
        mesh_near, gap = floe_near_mesh(bodies, c_mesh, floe.radius, floe.thickness, F0, gap)
        if holds.keep == 1:
            holds.centre_gap[i] = gap
    return mesh_near


@wp.func
def outline_hold(i: int, floe: Floe, k: int, bodies: Bodies, mesh_near: int,
                 holds: Holds) -> Penetration:
    """Floe i's outline point k's deepest hold on the bodies."""
    return deepest_penetration(outline_point(floe, k), bodies, mesh_near,
                               wp.float64(2.0) * floe.radius + floe.thickness, floe.field,
                               holds.keep, holds.point_gap, i, k)


@wp.func
def find_outline_hold(i: int, k: int, floe: Floe, bodies: Bodies, holds: Holds):
    """Outline point k's hold into holds.pen (after holds.mesh_near); nothing where the
    floe's points meet no body."""
    mesh_near = holds.mesh_near[i]
    if k < outline_points(floe, bodies, mesh_near):
        holds.pen[i, k] = outline_hold(i, floe, k, bodies, mesh_near, holds)


@wp.func
def add_outline_contacts(load: Load, i: int, floe: Floe, bodies: Bodies, mesh_near: int,
                         holds: Holds, law: ContactLaw, dt: wp.float64, old: ContactHistory,
                         new: ContactHistory, reactions: Reactions) -> Load:
    """The floe's outline points (top and bottom faces) against every body near it, in the
    points' order (their holds found before, or now: see `Holds`)."""
    n_points = outline_points(floe, bodies, mesh_near)
    for k in range(SAMPLES):
        new.bs_body[i, k] = -1
    counted = int(-2)      # the body n_on was counted for (-2: none yet)
    n_on = int(0)
    for k in range(n_points):
        pen = Penetration()
        if holds.found == 1:
            pen = holds.pen[i, k]
        else:
            pen = outline_hold(i, floe, k, bodies, mesh_near, holds)
        if pen.body >= 0:
            p = outline_point(floe, k)
            xi_prev = wp.vec3d(F0, F0, F0)
            if old.bs_body[i, k] == pen.body:
                xi_prev = old.bs_xi[i, k]
            # n points on one body act in parallel: each damps 1/n of the floe's mass (n of
            # the step before), so a face pressed flat rebounds at the restitution of one
            # point (n springs k, n dashpots c / sqrt n: the damping ratio of one), and its
            # rocking mode, sqrt(2 n) times the point's frequency, is not overdamped past
            # the explicit step's limit (recounted only where the body differs from the last)
            if pen.body != counted:
                counted = pen.body
                n_on = int(0)
                for kk in range(n_points):
                    if old.bs_body[i, kk] == pen.body:
                        n_on = n_on + 1
            share = floe.mass / wp.float64(wp.max(n_on, 1))
            load, xi = add_body_contact(load, floe, pen.body, p, pen.depth, pen.normal, pen.v_body,
                                        xi_prev, law, dt, bodies, reactions, share)
            new.bs_body[i, k] = pen.body
            new.bs_xi[i, k] = xi
    return load


@wp.func
def prism_depth(pf: wp.vec3d, ni: int, ri: wp.float64, hi: wp.float64):
    """How deep the point pf (floe frame) lies inside the prism, below its nearest face (m),
    and that face's outward normal (floe frame)."""
    d_face = HALF * hi - wp.abs(pf[2])
    nloc = wp.vec3d(F0, F0, wp.sign(pf[2]))
    if ni == 0:
        rho = wp.sqrt(pf[0] * pf[0] + pf[1] * pf[1])
        d_side = ri - rho
        if d_side < d_face and rho > F0:
            d_face = d_side
            nloc = wp.vec3d(pf[0] / rho, pf[1] / rho, F0)
    else:
        r_in = ri * wp.cos(wp.float64(3.141592653589793) / wp.float64(ni))
        for e in range(ni):
            a_e = wp.float64(2.0) * wp.float64(3.141592653589793) * wp.float64(e + 1) / wp.float64(ni)
            ne = wp.vec3d(wp.cos(a_e), wp.sin(a_e), F0)
            d_side = r_in - wp.dot(pf, ne)
            if d_side < d_face:
                d_face = d_side
                nloc = ne
    return d_face, nloc


@wp.func
def add_feature_contact(load: Load, i: int, floe: Floe, c_mesh: wp.vec3d, bodies: Bodies,
                        law: ContactLaw, dt: wp.float64, old: ContactHistory, new: ContactHistory,
                        reactions: Reactions) -> Load:
    """The sharp body edges (a stem) inside the floe: the feature point deepest inside the
    prism (c_mesh: the floe's centre in the mesh frame) is one contact point, pushed out
    through the prism's nearest face. A feature point inside the floe lies within r + h of
    its centre."""
    f = floe.field
    mesh_x = bodies.mesh_motion[3 * f]
    mesh_q = bodies.mesh_orientation[f]
    fq = wp.hash_grid_query(bodies.feature_grid, wp.vec3(float(c_mesh[0]), float(c_mesh[1]),
                                                         float(c_mesh[2])),
                            float(floe.radius + floe.thickness))
    fj = int(0)
    deepest = F0
    deep_p = wp.vec3d(F0, F0, F0)
    deep_n = wp.vec3d(F0, F0, F1)
    while wp.hash_grid_query_next(fq, fj):
        fp = bodies.feature_points[fj]
        pw = mesh_x + wp.quat_rotate(mesh_q, wp.vec3d(wp.float64(fp[0]), wp.float64(fp[1]),
                                                       wp.float64(fp[2])))
        d_face, nloc = prism_depth(wp.quat_rotate_inv(floe.q, pw - floe.x), floe.n_sides,
                                   floe.radius, floe.thickness)
        if d_face > deepest:
            deepest = d_face
            deep_p = pw
            deep_n = wp.quat_rotate(floe.q, nloc)
    # Used only where it is deeper than every outline point's contact, so one overlap is
    # never counted twice.
    if deepest > load.max_depth:
        vb = bodies.mesh_motion[3 * f + 1] + wp.cross(bodies.mesh_motion[3 * f + 2], deep_p - mesh_x)
        # the floe is pushed against the face normal (n from body to floe is -deep_n)
        load, xi = add_body_contact(load, floe, bodies.n_planes, deep_p, deepest, -deep_n, vb,
                                    old.ft_xi[i], law, dt, bodies, reactions, floe.mass)
        new.ft_xi[i] = xi
    return load


@wp.func
def add_edge_contact(load: Load, i: int, floe: Floe, c_mesh: wp.vec3d, bodies: Bodies,
                     law: ContactLaw, dt: wp.float64, old: ContactHistory, new: ContactHistory,
                     reactions: Reactions) -> Load:
    """The floe's deepest edge crossing a sharp mesh edge (see edge_contact), used where it is
    deeper than every outline point's contact (as the feature point is), so one overlap is
    never counted twice; its spring kept while the same floe edge touches."""
    f = floe.field
    mesh_x = bodies.mesh_motion[3 * f]
    touch = deepest_edge_touch(floe.x, floe.q, floe.n_sides, floe.radius, floe.thickness, c_mesh,
                               mesh_x, bodies.mesh_orientation[f], bodies.edge_grid, bodies.edge_a,
                               bodies.edge_b, bodies.edge_n1, bodies.edge_n2, bodies.edge_half_length)
    if touch.edge >= 0 and touch.depth > load.max_depth:
        xi_prev = wp.vec3d(F0, F0, F0)
        if old.ed_edge[i] == touch.edge:
            xi_prev = old.ed_xi[i]
        vb = bodies.mesh_motion[3 * f + 1] + wp.cross(bodies.mesh_motion[3 * f + 2], touch.point - mesh_x)
        load, xi = add_body_contact(load, floe, bodies.n_planes, touch.point, touch.depth,
                                    touch.normal, vb, xi_prev, law, dt, bodies, reactions, floe.mass)
        new.ed_edge[i] = touch.edge
        new.ed_xi[i] = xi
    return load


@wp.func
def add_body_contacts(load: Load, i: int, floe: Floe, bodies: Bodies, holds: Holds,
                      law: ContactLaw, dt: wp.float64, old: ContactHistory, new: ContactHistory,
                      reactions: Reactions) -> Load:
    """Floe i against the walls and the mesh: at its outline points (their holds found
    before, see `Holds`), then (where the mesh has edges) its edges against the mesh's
    sharp edges, then at the mesh's feature points; its springs from `old`, into `new`."""
    c_mesh = mesh_frame_centre(floe, bodies)
    mesh_near = int(0)
    if holds.found == 1:
        mesh_near = holds.mesh_near[i]
    else:
        mesh_near = mesh_reach(i, floe, bodies, c_mesh, holds)
    load = add_outline_contacts(load, i, floe, bodies, mesh_near, holds, law, dt, old, new,
                                reactions)
    new.ft_xi[i] = wp.vec3d(F0, F0, F0)
    if bodies.n_edges > 0:
        new.ed_edge[i] = -1
        if mesh_near == 1:
            load = add_edge_contact(load, i, floe, c_mesh, bodies, law, dt, old, new, reactions)
    if mesh_near == 1:
        load = add_feature_contact(load, i, floe, c_mesh, bodies, law, dt, old, new, reactions)
    return load
