"""Warp kernels of the floe DEM: contact, water and rigid-body integration, in float64.

One thread per floe gathers every force on its floe (no atomics on floe forces). A floe
pair is always evaluated in index order (lower index as `a`), so the two threads that see
it compute bit-identical forces of opposite sign: momentum is conserved to rounding and
the tangential springs stored on both sides stay equal. Only the reactions on rigid
bodies are summed with atomics, which the module's deterministic mode makes repeatable.
"""

import os

import warp as wp

from .geometry import MAX_OUTLINE, PI, face_points, local_outline_point, planar_contact, yaw_of

# Deterministic atomics (the body reactions) unless BRASH_TURN_DETERMINISTIC=0, which
# exists to measure what the guarantee costs.
_DETERMINISTIC = os.environ.get("BRASH_TURN_DETERMINISTIC", "1") != "0"
wp.set_module_options({"enable_backward": False,
                       "deterministic": wp.DeterministicMode.RUN_TO_RUN if _DETERMINISTIC
                       else wp.DeterministicMode.NOT_GUARANTEED})

MAX_NEIGHBOURS = 16
SAMPLES = 2 * MAX_OUTLINE  # body-contact samples per floe: outline points, top and bottom
F0 = wp.constant(wp.float64(0.0))
F1 = wp.constant(wp.float64(1.0))
HALF = wp.constant(wp.float64(0.5))
QUARTER = wp.constant(wp.float64(0.25))
MESH_SLACK_M = wp.constant(wp.float64(1.0e-3))  # single-precision mesh queries: a safe margin
# How fast a contact that started too deep is eased apart (see floe_forces), m/s
OVERLAP_RECOVERY_M_S = wp.constant(wp.float64(0.05))


@wp.struct
class ContactLaw:
    hertz: int                 # 0 linear spring-dashpot, 1 Hertz
    k_floe: wp.float64         # K (N/m), or Hertz 4/3 E* (Pa) between floes
    k_body: wp.float64         # the same against rigid bodies
    kt_ratio: wp.float64       # k_t / k_n (Mindlin)
    damping: wp.float64        # zeta (linear) or alpha (Hertz), from the restitution
    mu_floe: wp.float64        # ice-ice Coulomb friction
    mu_body: wp.float64        # ice-hull (ice-body) Coulomb friction


@wp.struct
class Water:
    rho: wp.float64            # kg/m^3
    g: wp.float64              # m/s^2
    c_form: wp.float64         # form drag on the submerged side area
    c_skin: wp.float64         # skin friction on the bottom
    c_vert: wp.float64         # normal drag of the bottom in heave


@wp.struct
class Normal:
    """Normal force of one contact point."""

    force: wp.float64          # F_n >= 0, N
    elastic: wp.float64        # F_el, N
    energy: wp.float64         # elastic energy stored, J
    k_tangent: wp.float64      # dF_el/dd, N/m
    damping: wp.float64        # c (linear) or c d^(1/4) (Hertz), N s/m


@wp.func
def normal_spring(law: ContactLaw, stiffness: wp.float64, r_star: wp.float64,
                  m_eff: wp.float64, depth: wp.float64, ddot: wp.float64) -> Normal:
    """F_el = K d (Hertz K sqrt(R*) d^1.5); F_n = max(F_el + c d', 0); F_n - F_el is the
    dissipative part (with the clamp, it returns the elastic energy the spring gives back)."""
    r = Normal()
    k = stiffness
    r.elastic = k * depth
    r.energy = HALF * k * depth * depth
    r.k_tangent = k
    if law.hertz == 1:
        k = stiffness * wp.sqrt(r_star)
        sd = wp.sqrt(depth)
        r.elastic = k * depth * sd
        r.energy = wp.float64(0.4) * k * depth * depth * sd
        r.k_tangent = wp.float64(1.5) * k * sd
        r.damping = law.damping * wp.sqrt(m_eff * k) * wp.sqrt(sd)
    else:
        r.damping = wp.float64(2.0) * law.damping * wp.sqrt(m_eff * k)
    r.force = wp.max(r.elastic + r.damping * ddot, F0)
    return r


@wp.struct
class Tangential:
    force: wp.vec3d            # on b, N
    xi: wp.vec3d               # updated spring, m
    energy: wp.float64
    loss: wp.vec3d             # its dissipative part: damping when stuck, all of it on slip


@wp.func
def friction_spring(law: ContactLaw, k_n: wp.float64, c_n: wp.float64, cap: wp.float64,
                    n: wp.vec3d, v_t: wp.vec3d, xi_old: wp.vec3d, dt: wp.float64) -> Tangential:
    """The reference study's tangential law: xi += v_t dt, F_t = -k_t xi - c_t v_t with
    k_t = (k_t/k_n) k_n and c_t = c_n sqrt(k_t/k_n), capped at |F_t| <= cap = mu |F_el|
    (C_fs |K_n d_n|); on slip xi is reset to -F_t / k_t and all of F_t is dissipative,
    else only the damping -c_t v_t."""
    xi = xi_old - n * wp.dot(xi_old, n)  # turned with the contact plane, length kept
    len_new = wp.length(xi)
    if len_new > F0:
        xi = xi * (wp.length(xi_old) / len_new)
    xi = xi + v_t * dt
    k_t = law.kt_ratio * k_n
    c_t = c_n * wp.sqrt(law.kt_ratio)
    f_t = -xi * k_t - v_t * c_t
    f_len = wp.length(f_t)
    r = Tangential()
    if f_len > cap:
        if f_len > F0:
            f_t = f_t * (cap / f_len)
        if k_t > F0:
            xi = -f_t / k_t
        r.loss = f_t
    else:
        r.loss = -v_t * c_t
    r.force = f_t
    r.xi = xi
    r.energy = HALF * k_t * wp.dot(xi, xi)
    return r


@wp.struct
class Spring:
    """One single-point contact: total force on b, spring, energy, dissipative part."""

    force: wp.vec3d
    xi: wp.vec3d
    energy: wp.float64
    loss: wp.vec3d             # dissipative part of the force on b (damping, slip)


@wp.func
def contact_spring(law: ContactLaw, stiffness: wp.float64, mu: wp.float64, r_star: wp.float64,
                   m_eff: wp.float64, depth: wp.float64, n: wp.vec3d, v_rel: wp.vec3d,
                   xi_old: wp.vec3d, dt: wp.float64) -> Spring:
    """Normal and tangential force of a single-point contact; n from a to b,
    v_rel = v_b - v_a at the point."""
    ddot = -wp.dot(v_rel, n)
    nr = normal_spring(law, stiffness, r_star, m_eff, depth, ddot)
    tr = friction_spring(law, nr.k_tangent, nr.damping, mu * nr.elastic, n, v_rel + n * ddot,
                         xi_old, dt)
    s = Spring()
    s.force = n * nr.force + tr.force
    s.xi = tr.xi
    s.energy = nr.energy + tr.energy
    s.loss = n * (nr.force - nr.elastic) + tr.loss
    return s


@wp.func
def buoyancy_potential(z_bottom: wp.float64, h: wp.float64) -> wp.float64:
    """G(z) with -dG/dz = submerged length clamp(-z, 0, h) of a column whose bottom is at z."""
    if z_bottom >= F0:
        return F0
    if z_bottom >= -h:
        return HALF * z_bottom * z_bottom
    return -h * z_bottom - HALF * h * h


@wp.func
def quadrature_point(n_sides: int, radius: wp.float64, k: int) -> wp.vec3d:
    """(x, y, weight / area) of the area rule on a floe's footprint, exact for quadratics.

    n-gon: the edge-midpoint rule on its n centre triangles: the n spoke midpoints (weight
    2/(3n)) and the n outer edge midpoints (1/(3n)). Circle: 8 points on radius R/sqrt 2
    (weight 1/8), which integrate 1, x, y, x^2, xy, y^2 exactly over the disk.
    """
    if n_sides == 0:
        a = wp.float64(2.0) * wp.float64(3.141592653589793) * wp.float64(k) / wp.float64(8.0)
        r = radius / wp.sqrt(wp.float64(2.0))
        return wp.vec3d(r * wp.cos(a), r * wp.sin(a), F1 / wp.float64(8.0))
    n = n_sides
    if k < n:
        v = local_outline_point(n, radius, k)
        return wp.vec3d(HALF * v[0], HALF * v[1], wp.float64(2.0) / (wp.float64(3.0) * wp.float64(n)))
    v1 = local_outline_point(n, radius, k - n)
    v2 = local_outline_point(n, radius, (k - n + 1) % n)
    return wp.vec3d(HALF * (v1[0] + v2[0]), HALF * (v1[1] + v2[1]),
                    F1 / (wp.float64(3.0) * wp.float64(n)))


@wp.struct
class WaterLoad:
    force: wp.vec3d
    torque: wp.vec3d           # about the floe's centre
    drag: wp.vec3d             # the drag part of force and torque
    drag_torque: wp.vec3d


@wp.func
def water_column(acc: WaterLoad, water: Water, centre: wp.vec3d, rot: wp.mat33d, v: wp.vec3d,
                 omega: wp.vec3d, u_water: wp.vec3d, h: wp.float64, area: wp.float64,
                 lx: wp.float64, ly: wp.float64, weight: wp.float64, radius: wp.float64) -> WaterLoad:
    """Buoyancy and drag of one column of the floe (footprint point (lx, ly), area weight).

    Buoyancy rho_w g A_k s, s = clamp(-z_bottom, 0, h) the submerged length, upward at the
    centre of the column's submerged part (bottom + s/2 along the floe's axis), so a
    tilted floe has its true metacentric height GM = KB + I_wp/V - KG (applied at the
    bottom instead, the KB term would be lost and near-cubic floes would capsize). Drag
    against the water velocity u: skin friction 1/2 rho_w C_skin A_k |u_h| u_h on the bottom,
    form drag 1/2 rho_w C_form (2 R s) |u_h| u_h shared by area over the side, and heave
    drag 1/2 rho_w C_vert A_k |u_z| u_z.
    """
    a_k = weight * area
    bottom = centre + rot * wp.vec3d(lx, ly, -HALF * h)
    sub = wp.clamp(-bottom[2], F0, h)
    r_k = rot * wp.vec3d(lx, ly, -HALF * h + HALF * sub)
    f = wp.vec3d(F0, F0, water.rho * water.g * a_k * sub)
    if sub > F0:
        u = v + wp.cross(omega, r_k) - u_water
        uh = wp.vec3d(u[0], u[1], F0)
        side = water.c_form * wp.float64(2.0) * radius * sub * weight
        drag = -uh * (HALF * water.rho * (water.c_skin * a_k + side) * wp.length(uh))
        drag = drag - wp.vec3d(F0, F0, HALF * water.rho * water.c_vert * a_k * wp.abs(u[2]) * u[2])
        f = f + drag
        acc.drag = acc.drag + drag
        acc.drag_torque = acc.drag_torque + wp.cross(r_k, drag)
    acc.force = acc.force + f
    acc.torque = acc.torque + wp.cross(r_k, f)
    return acc


@wp.func
def water_load(water: Water, centre: wp.vec3d, rot: wp.mat33d, v: wp.vec3d, omega: wp.vec3d,
               u_water: wp.vec3d, n_sides: int, radius: wp.float64, h: wp.float64,
               area: wp.float64) -> WaterLoad:
    """Sum of `water_column` over the footprint's area rule, exact for quadratics:
    n-gon: the edge-midpoint rule on its n centre triangles (spoke midpoints 2/(3n), outer
    edge midpoints 1/(3n)); circle: 8 points on radius R/sqrt 2 (1/8 each), which
    integrate 1, x, y, x^2, xy, y^2 exactly over the disk."""
    wl = WaterLoad()
    if n_sides == 0:
        rq = radius / wp.sqrt(wp.float64(2.0))
        for k in range(8):
            ang = wp.float64(0.25) * PI * wp.float64(k)
            wl = water_column(wl, water, centre, rot, v, omega, u_water, h, area,
                              rq * wp.cos(ang), rq * wp.sin(ang), F1 / wp.float64(8.0), radius)
        return wl
    step = wp.float64(2.0) * PI / wp.float64(n_sides)
    cs = wp.cos(step)
    sn = wp.sin(step)
    c0 = radius * wp.cos(HALF * step)
    s0 = radius * wp.sin(HALF * step)
    w_spoke = wp.float64(2.0) / (wp.float64(3.0) * wp.float64(n_sides))
    w_edge = F1 / (wp.float64(3.0) * wp.float64(n_sides))
    for k in range(n_sides):
        c1 = c0 * cs - s0 * sn
        s1 = s0 * cs + c0 * sn
        wl = water_column(wl, water, centre, rot, v, omega, u_water, h, area, HALF * c0,
                          HALF * s0, w_spoke, radius)
        wl = water_column(wl, water, centre, rot, v, omega, u_water, h, area, HALF * (c0 + c1),
                          HALF * (s0 + s1), w_edge, radius)
        c0 = c1
        s0 = s1
    return wl


@wp.func
def quadrature_count(n_sides: int) -> int:
    if n_sides == 0:
        return 8
    return 2 * n_sides


@wp.func
def in_box(p: wp.vec3d, lo: wp.vec3d, hi: wp.vec3d, pad: wp.float64) -> bool:
    """p within the box [lo, hi] grown by pad on every side."""
    return (p[0] > lo[0] - pad and p[0] < hi[0] + pad and p[1] > lo[1] - pad
            and p[1] < hi[1] + pad and p[2] > lo[2] - pad and p[2] < hi[2] + pad)


@wp.func
def body_within(xi: wp.vec3d, pad: wp.float64, n_planes: int,
                plane_point: wp.array(dtype=wp.vec3d), plane_normal: wp.array(dtype=wp.vec3d),
                plane_velocity: wp.array(dtype=wp.vec3d), moving_only: int, has_mesh: int,
                mesh_motion: wp.array(dtype=wp.vec3d), mesh_orientation: wp.array(dtype=wp.quatd),
                mesh_box: wp.array(dtype=wp.vec3d)) -> int:
    """1 where a wall (only a moving one, with `moving_only`) or the mesh's bounding box
    comes within `pad` of the point xi."""
    near = int(0)
    for b in range(n_planes):
        if moving_only == 0 or wp.length(plane_velocity[b]) > F0:
            if -wp.dot(xi - plane_point[b], plane_normal[b]) > -pad:
                near = 1
    if has_mesh == 1:
        c_mesh = wp.quat_rotate_inv(mesh_orientation[0], xi - mesh_motion[0])
        if in_box(c_mesh, mesh_box[0], mesh_box[1], pad):
            near = 1
    return near


@wp.func
def mesh_within(mesh: wp.uint64, p: wp.vec3d, dist: wp.float64, search: wp.float64) -> int:
    """1 where the mesh's surface comes within `dist` of the point p (mesh frame), or p is
    inside the mesh with the surface within `search` (>= dist); a point deeper inside than
    `search` is not seen (as by the outline points' own queries, which search as far)."""
    mq = wp.mesh_query_point_sign_normal(mesh, wp.vec3(float(p[0]), float(p[1]), float(p[2])),
                                         float(search))
    near = int(0)
    if mq.result:
        if mq.sign < 0.0:
            near = 1
        else:
            cl = wp.mesh_eval_position(mesh, mq.face, mq.u, mq.v)
            d = wp.length(wp.vec3d(wp.float64(cl[0]), wp.float64(cl[1]), wp.float64(cl[2])) - p)
            if d <= dist:
                near = 1
    return near


@wp.func
def floe_near_mesh(mesh: wp.uint64, c_mesh: wp.vec3d, lo: wp.vec3d, hi_box: wp.vec3d,
                   ri: wp.float64, hi: wp.float64, margin: wp.float64) -> int:
    """1 where a floe (centre c_mesh in the mesh frame, radius ri, thickness hi) may come
    within `margin` of the mesh: every part of it lies within r_corner of its centre, so
    a centre farther than r_corner + margin from the surface cannot; one query at the
    centre in place of the outline points' (a millimetre of slack for the single-precision
    mesh). The bounding box is tried first."""
    near = int(0)
    if in_box(c_mesh, lo, hi_box, ri + hi + margin):
        r_corner = wp.sqrt(ri * ri + QUARTER * hi * hi)
        near = mesh_within(mesh, c_mesh, r_corner + margin + MESH_SLACK_M,
                           wp.float64(2.0) * ri + hi + margin)
    return near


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


@wp.kernel
def advance_mesh(mesh_motion: wp.array(dtype=wp.vec3d), mesh_orientation: wp.array(dtype=wp.quatd),
                 body_force: wp.array(dtype=wp.vec3d), body_torque: wp.array(dtype=wp.vec3d),
                 body: int, wrench_sum: wp.array(dtype=wp.vec3d), dt: wp.float64):
    """Move the mesh body on with its velocity over one step (the ship's owner sets the
    velocity every coupling interval) and add the step's load to the running sums."""
    wrench_sum[0] = wrench_sum[0] + body_force[body]
    wrench_sum[1] = wrench_sum[1] + body_torque[body]
    mesh_motion[0] = mesh_motion[0] + mesh_motion[1] * dt
    om = mesh_motion[2]
    q = mesh_orientation[0]
    dq = wp.quatd(om[0], om[1], om[2], wp.float64(0.0)) * q
    q = wp.quatd(q[0] + HALF * dt * dq[0], q[1] + HALF * dt * dq[1], q[2] + HALF * dt * dq[2],
                 q[3] + HALF * dt * dq[3])
    mesh_orientation[0] = wp.normalize(q)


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


@wp.kernel
def floe_forces(
    x: wp.array(dtype=wp.vec3d), q: wp.array(dtype=wp.quatd), v: wp.array(dtype=wp.vec3d),
    w: wp.array(dtype=wp.vec3d), mass: wp.array(dtype=wp.float64),
    n_sides: wp.array(dtype=wp.int32), radius: wp.array(dtype=wp.float64),
    thickness: wp.array(dtype=wp.float64), area: wp.array(dtype=wp.float64),
    water_velocity: wp.array(dtype=wp.vec3d), external_force: wp.array(dtype=wp.vec3d),
    awake: wp.array(dtype=wp.int32), fine: wp.array(dtype=wp.int32), fine_only: int,
    computed: wp.array(dtype=wp.int32), ids: wp.array(dtype=wp.int32), use_ids: int,
    grid: wp.uint64, query_radius: float,
    law: ContactLaw, water: Water, dt: wp.float64,
    nb_id_old: wp.array2d(dtype=wp.int32), nb_xi_old: wp.array2d(dtype=wp.vec3d),
    nb_up_old: wp.array2d(dtype=wp.int32), nb_d0_old: wp.array2d(dtype=wp.float64),
    nb_id: wp.array2d(dtype=wp.int32), nb_xi: wp.array2d(dtype=wp.vec3d),
    nb_up: wp.array2d(dtype=wp.int32), nb_d0: wp.array2d(dtype=wp.float64),
    # rigid bodies: planes (a point, the normal into the water side, a velocity)
    n_planes: int, plane_point: wp.array(dtype=wp.vec3d), plane_normal: wp.array(dtype=wp.vec3d),
    plane_velocity: wp.array(dtype=wp.vec3d),
    # and at most one mesh body (its id is body n_planes)
    has_mesh: int, mesh: wp.uint64, mesh_motion: wp.array(dtype=wp.vec3d),
    mesh_orientation: wp.array(dtype=wp.quatd), mesh_box: wp.array(dtype=wp.vec3d),
    feature_grid: wp.uint64, feature_points: wp.array(dtype=wp.vec3),
    bs_body_old: wp.array2d(dtype=wp.int32), bs_xi_old: wp.array2d(dtype=wp.vec3d),
    bs_body: wp.array2d(dtype=wp.int32), bs_xi: wp.array2d(dtype=wp.vec3d),
    ft_xi_old: wp.array(dtype=wp.vec3d), ft_xi: wp.array(dtype=wp.vec3d),
    # outputs
    force: wp.array(dtype=wp.vec3d), torque: wp.array(dtype=wp.vec3d),
    elastic_energy: wp.array(dtype=wp.float64),
    body_power: wp.array(dtype=wp.float64), max_depth: wp.array(dtype=wp.float64),
    n_contacts: wp.array(dtype=wp.int32),
    body_force: wp.array(dtype=wp.vec3d), body_torque: wp.array(dtype=wp.vec3d),
    loss_force: wp.array(dtype=wp.vec3d), loss_torque: wp.array(dtype=wp.vec3d),
    loss_body: wp.array(dtype=wp.float64),
    # the mesh's load by hull zone (summed over steps until the owner clears it) and its
    # contact count; zones split the mesh's local x at +-zone_x (bow, midship, stern)
    zone_x: wp.float64, zone_force: wp.array(dtype=wp.vec3d), mesh_contacts: wp.array(dtype=wp.int32),
):
    i = wp.tid()
    if use_ids == 1:       # a compacted launch over the listed floes only: count, ids
        if i >= ids[0]:
            return
        i = ids[i + 1]
    if awake[i] == 0 or (fine_only == 1 and fine[i] == 0):
        # At rest in equilibrium, touching nothing: no force to compute (see `sleep`); or a
        # free floe between its long steps (see `classify`): it touches nothing either.
        # On the first skipped step its outputs and both contact histories are cleared
        # (a later step must not read a stale spring); after that nothing is written.
        if computed[i] == 1:
            computed[i] = 0
            force[i] = wp.vec3d(F0, F0, F0)
            torque[i] = wp.vec3d(F0, F0, F0)
            elastic_energy[i] = F0
            body_power[i] = F0
            max_depth[i] = F0
            n_contacts[i] = 0
            for s in range(MAX_NEIGHBOURS):
                nb_id[i, s] = -1
                nb_id_old[i, s] = -1
            for k in range(SAMPLES):
                bs_body[i, k] = -1
                bs_body_old[i, k] = -1
            ft_xi[i] = wp.vec3d(F0, F0, F0)
            ft_xi_old[i] = wp.vec3d(F0, F0, F0)
            loss_force[i] = wp.vec3d(F0, F0, F0)
            loss_torque[i] = wp.vec3d(F0, F0, F0)
            loss_body[i] = F0
        return
    computed[i] = 1
    # the mesh body's pose and motion: position, velocity, angular velocity (world frame)
    mesh_x = mesh_motion[0]
    mesh_v = mesh_motion[1]
    mesh_w = mesh_motion[2]
    mesh_q = mesh_orientation[0]
    xi_ = x[i]
    qi = q[i]
    vi = v[i]
    wi = w[i]
    mi = mass[i]
    ni = int(n_sides[i])
    ri = radius[i]
    hi = thickness[i]
    f = wp.vec3d(F0, F0, -mi * water.g) + external_force[i]
    tau = wp.vec3d(F0, F0, F0)
    e_el = F0
    p_body = F0
    depth_max = F0
    contacts = int(0)

    # --- water: buoyancy of vertical columns and drag, on the footprint's quadrature points
    wl = water_load(water, xi_, wp.quat_to_matrix(qi), vi, wi, water_velocity[i], ni, ri, hi, area[i])
    f = f + wl.force
    tau = tau + wl.torque
    # The dissipative forces, for the energy books (see `integrate`).
    lf = wl.drag
    lt = wl.drag_torque
    lb = F0

    # --- floe-floe contacts, in the water plane
    slot = int(0)
    query = wp.hash_grid_query(grid, wp.vec3(float(xi_[0]), float(xi_[1]), float(xi_[2])), query_radius)
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if j == i:
            continue
        xj = x[j]
        rj = radius[j]
        dx = xj[0] - xi_[0]
        dy = xj[1] - xi_[1]
        if dx * dx + dy * dy >= (ri + rj) * (ri + rj):
            continue
        hj = thickness[j]
        z_lo = wp.max(xi_[2] - HALF * hi, xj[2] - HALF * hj)
        z_hi = wp.min(xi_[2] + HALF * hi, xj[2] + HALF * hj)
        if z_hi - z_lo <= -HALF * (hi + hj):
            continue               # a thickness or more apart: not even tilted can they meet
        a = wp.min(i, j)
        b = wp.max(i, j)
        xa = x[a]
        xb = x[b]
        pc = planar_contact(wp.vec2d(xa[0], xa[1]), yaw_of(q[a]), int(n_sides[a]), radius[a],
                            wp.vec2d(xb[0], xb[1]), yaw_of(q[b]), int(n_sides[b]), radius[b])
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
        up_prev = int(-1)          # -1: not touching last step; 0: in the plane; 1: vertical
        d0 = F0
        for s in range(MAX_NEIGHBOURS):
            if nb_id_old[i, s] == j:
                xi_prev = nb_xi_old[i, s]
                up_prev = nb_up_old[i, s]
                d0 = nb_d0_old[i, s]
        depth_plane = -F1          # not a contact in the plane unless the ranges overlap
        if z_hi > z_lo:
            depth_plane = pc.depth
            if pc.count == 2:
                depth_plane = wp.max(depth_plane, pc.depth2)
        # the vertical contact acts where the footprints overlap: between the centres,
        # nearer the smaller floe (the overlap's centroid for equal floes)
        p_up = (wp.vec2d(xa[0], xa[1]) * radius[b] + wp.vec2d(xb[0], xb[1]) * radius[a]) / (
            radius[a] + radius[b])
        depth_up = -F1
        nrm_up = wp.vec3d(F0, F0, F1)
        zc_up = F0
        if up_prev != 0:           # an in-plane contact never turns vertical: no need
            fa = face_heights(xa, q[a], thickness[a], p_up)
            fb = face_heights(xb, q[b], thickness[b], p_up)
            if fa.level == 1 and fb.level == 1:
                if xb[2] >= xa[2]:     # b above a: pushed up
                    depth_up = fa.top - fb.bottom
                    zc_up = HALF * (fa.top + fb.bottom)
                else:
                    nrm_up = wp.vec3d(F0, F0, -F1)
                    depth_up = fb.top - fa.bottom
                    zc_up = HALF * (fb.top + fa.bottom)
        up = up_prev
        if up_prev == -1:
            up = 0
            if depth_up > F0 and (depth_plane <= F0 or depth_up < depth_plane):
                up = 1
        depth = depth_plane
        if up == 1:
            depth = depth_up
        if depth <= F0:
            continue
        # A contact that starts deeper than the pair can close in one step (floes tilted
        # or pushed under, whose simplified geometry meets all at once) would fire its
        # spring at full depth. Its start depth beyond that is taken as an offset d0 that
        # shrinks with the depth and at OVERLAP_RECOVERY_M_S, so the pair is eased apart
        # instead of thrown (a numerical shortcut, rare: see the README's model section).
        if up_prev == -1:
            closing = dt * wp.float64(2.0) * (wp.length(v[b] - v[a]) + wp.length(w[a]) * radius[a]
                                              + wp.length(w[b]) * radius[b])
            d0 = wp.max(depth - closing, F0)
        else:
            d0 = wp.max(wp.min(d0, depth) - OVERLAP_RECOVERY_M_S * dt, F0)
        count = pc.count
        nrm = wp.vec3d(pc.normal[0], pc.normal[1], F0)
        zc = HALF * (z_lo + z_hi)
        if up == 1:
            count = 1
            nrm = nrm_up
            zc = zc_up
        m_eff = mass[a] * mass[b] / (mass[a] + mass[b])
        r_star = radius[a] * radius[b] / (radius[a] + radius[b])
        va = v[a]
        vb = v[b]
        wa = w[a]
        wb = w[b]
        # Normal force at each manifold point, the stiffness shared between them.
        share = F1 / wp.float64(count)
        f_pair = wp.vec3d(F0, F0, F0)
        tau_pair = wp.vec3d(F0, F0, F0)   # about floe i's centre
        elastic = F0
        k_n = F0
        c_n = F0
        e_pair = F0
        centre = wp.vec3d(F0, F0, F0)
        loss_pair = wp.vec3d(F0, F0, F0)
        loss_tau_pair = wp.vec3d(F0, F0, F0)
        for m in range(count):
            p2 = pc.point
            dm = pc.depth
            if m == 1:
                p2 = pc.point2
                dm = pc.depth2
            if up == 1:
                p2 = p_up
                dm = depth_up
            depth_max = wp.max(depth_max, dm)   # the geometric depth, for `check`
            dm = wp.max(dm - d0, F0)
            point = wp.vec3d(p2[0], p2[1], zc)
            v_rel = (vb + wp.cross(wb, point - xb)) - (va + wp.cross(wa, point - xa))
            nr = normal_spring(law, law.k_floe * share, r_star, m_eff * share, dm,
                               -wp.dot(v_rel, nrm))
            f_pair = f_pair + nrm * nr.force
            tau_pair = tau_pair + wp.cross(point - xi_, nrm * nr.force)
            loss_pair = loss_pair + nrm * (nr.force - nr.elastic)
            loss_tau_pair = loss_tau_pair + wp.cross(point - xi_, nrm * (nr.force - nr.elastic))
            elastic = elastic + nr.elastic
            k_n = k_n + nr.k_tangent
            c_n = c_n + nr.damping
            e_pair = e_pair + nr.energy
            centre = centre + point * share
        # One tangential spring at the manifold's centre, capped by mu times the elastic load.
        v_rel = (vb + wp.cross(wb, centre - xb)) - (va + wp.cross(wa, centre - xa))
        v_rel = wp.vec3d(v_rel[0], v_rel[1], F0)
        tr = friction_spring(law, k_n, c_n, law.mu_floe * elastic, nrm,
                             v_rel - nrm * wp.dot(v_rel, nrm), xi_prev, dt)
        f_pair = f_pair + tr.force
        tau_pair = tau_pair + wp.cross(centre - xi_, tr.force)
        loss_pair = loss_pair + tr.loss
        loss_tau_pair = loss_tau_pair + wp.cross(centre - xi_, tr.loss)
        sign = F1
        if i == a:
            sign = -F1
        f = f + f_pair * sign
        tau = tau + tau_pair * sign
        lf = lf + loss_pair * sign
        lt = lt + loss_tau_pair * sign
        e_el = e_el + HALF * (e_pair + tr.energy)
        contacts = contacts + 1
        if slot < MAX_NEIGHBOURS:
            nb_id[i, slot] = j
            nb_xi[i, slot] = tr.xi
            nb_up[i, slot] = up
            nb_d0[i, slot] = d0
            slot = slot + 1
    for s in range(slot, MAX_NEIGHBOURS):
        nb_id[i, s] = -1

    # --- rigid bodies: the floe's outline points (top and bottom faces) against each body
    reach = ri + hi
    near = int(0)
    for b in range(n_planes):
        if -wp.dot(xi_ - plane_point[b], plane_normal[b]) > -reach:
            near = 1
    c_mesh = wp.quat_rotate_inv(mesh_q, xi_ - mesh_x)  # the floe's centre in the mesh frame
    # one query at the centre spares the 2 n_face point queries where the floe is off the hull
    mesh_near = int(0)
    if has_mesh == 1:
        mesh_near = floe_near_mesh(mesh, c_mesh, mesh_box[0], mesh_box[1], ri, hi, F0)
    if mesh_near == 1:
        near = 1
    n_face = face_points(ni)
    if near == 0:
        n_face = 0
    for k in range(2 * MAX_OUTLINE):
        bs_body[i, k] = -1
    for k in range(2 * n_face):
        lp = local_outline_point(ni, ri, k % n_face)
        zk = -HALF * hi
        if k >= n_face:
            zk = HALF * hi
        p = xi_ + wp.quat_rotate(qi, wp.vec3d(lp[0], lp[1], zk))
        vp = vi + wp.cross(wi, p - xi_)
        # deepest penetration of this point into any body
        best = F0
        best_body = int(-1)
        best_n = wp.vec3d(F0, F0, F1)
        best_vb = wp.vec3d(F0, F0, F0)
        for b in range(n_planes):
            d = -wp.dot(p - plane_point[b], plane_normal[b])
            if d > best:
                best = d
                best_body = b
                best_n = plane_normal[b]
                best_vb = plane_velocity[b]
        if mesh_near == 1:
            pl = wp.quat_rotate_inv(mesh_q, p - mesh_x)
            # only a point inside the mesh's bounding box can be inside the mesh
            if in_box(pl, mesh_box[0], mesh_box[1], F0):
                pl32 = wp.vec3(float(pl[0]), float(pl[1]), float(pl[2]))
                mq = wp.mesh_query_point_sign_normal(mesh, pl32, float(wp.float64(2.0) * ri + hi))
                if mq.result and mq.sign < 0.0:
                    cl = wp.mesh_eval_position(mesh, mq.face, mq.u, mq.v)
                    cl64 = wp.vec3d(wp.float64(cl[0]), wp.float64(cl[1]), wp.float64(cl[2]))
                    d = wp.length(cl64 - pl)
                    if d > best:
                        best = d
                        best_body = n_planes
                        best_n = wp.quat_rotate(mesh_q, (cl64 - pl) / d)
                        best_vb = mesh_v + wp.cross(mesh_w, p - mesh_x)
        if best_body >= 0:
            xi_prev = wp.vec3d(F0, F0, F0)
            if bs_body_old[i, k] == best_body:
                xi_prev = bs_xi_old[i, k]
            mu = law.mu_body
            sp = contact_spring(law, law.k_body, mu, ri, mi, best, best_n, vp - best_vb,
                                xi_prev, dt)
            f = f + sp.force
            tau = tau + wp.cross(p - xi_, sp.force)
            e_el = e_el + sp.energy
            p_body = p_body + wp.dot(sp.force, best_vb)
            lf = lf + sp.loss
            lt = lt + wp.cross(p - xi_, sp.loss)
            lb = lb + wp.dot(sp.loss, best_vb)
            depth_max = wp.max(depth_max, best)
            contacts = contacts + 1
            bs_body[i, k] = best_body
            bs_xi[i, k] = sp.xi
            body_at = mesh_x
            if best_body < n_planes:
                body_at = plane_point[best_body]
            wp.atomic_add(body_force, best_body, -sp.force)
            wp.atomic_add(body_torque, best_body, wp.cross(p - body_at, -sp.force))
            if best_body == n_planes:
                pz = wp.quat_rotate_inv(mesh_q, p - mesh_x)
                wp.atomic_add(zone_force, hull_zone(pz[0], pz[1], zone_x), -sp.force)
                wp.atomic_add(mesh_contacts, 0, 1)

    # --- sharp body edges (a stem) inside the floe: feature points against the prism
    ft_xi[i] = wp.vec3d(F0, F0, F0)
    if mesh_near == 1:   # a feature point inside the floe is on the surface, near its centre
        c_loc = c_mesh
        fq = wp.hash_grid_query(feature_grid, wp.vec3(float(c_loc[0]), float(c_loc[1]), float(c_loc[2])),
                                float(ri + hi))
        fj = int(0)
        deepest = F0
        deep_p = wp.vec3d(F0, F0, F0)
        deep_n = wp.vec3d(F0, F0, F1)
        while wp.hash_grid_query_next(fq, fj):
            fp = feature_points[fj]
            pw = mesh_x + wp.quat_rotate(mesh_q, wp.vec3d(wp.float64(fp[0]), wp.float64(fp[1]),
                                                           wp.float64(fp[2])))
            pf = wp.quat_rotate_inv(qi, pw - xi_)
            # depth below each face of the prism; the smallest is the penetration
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
            if d_face > deepest:
                deepest = d_face
                deep_p = pw
                deep_n = wp.quat_rotate(qi, nloc)
        # Used only where it is deeper than every outline point's contact, so one
        # overlap is never counted twice.
        if deepest > depth_max:
            vp = vi + wp.cross(wi, deep_p - xi_)
            vb = mesh_v + wp.cross(mesh_w, deep_p - mesh_x)
            # the floe is pushed against the face normal (n from body to floe is -deep_n)
            sp = contact_spring(law, law.k_body, law.mu_body, ri, mi, deepest, -deep_n,
                                vp - vb, ft_xi_old[i], dt)
            f = f + sp.force
            tau = tau + wp.cross(deep_p - xi_, sp.force)
            e_el = e_el + sp.energy
            p_body = p_body + wp.dot(sp.force, vb)
            lf = lf + sp.loss
            lt = lt + wp.cross(deep_p - xi_, sp.loss)
            lb = lb + wp.dot(sp.loss, vb)
            depth_max = deepest
            contacts = contacts + 1
            ft_xi[i] = sp.xi
            wp.atomic_add(body_force, n_planes, -sp.force)
            wp.atomic_add(body_torque, n_planes, wp.cross(deep_p - mesh_x, -sp.force))
            pz = wp.quat_rotate_inv(mesh_q, deep_p - mesh_x)
            wp.atomic_add(zone_force, hull_zone(pz[0], pz[1], zone_x), -sp.force)
            wp.atomic_add(mesh_contacts, 0, 1)

    force[i] = f
    torque[i] = tau
    elastic_energy[i] = e_el
    body_power[i] = p_body
    max_depth[i] = depth_max
    n_contacts[i] = contacts
    loss_force[i] = lf
    loss_torque[i] = lt
    loss_body[i] = lb


@wp.kernel
def integrate(
    x: wp.array(dtype=wp.vec3d), q: wp.array(dtype=wp.quatd), v: wp.array(dtype=wp.vec3d),
    w: wp.array(dtype=wp.vec3d), x32: wp.array(dtype=wp.vec3),
    mass: wp.array(dtype=wp.float64), inertia: wp.array(dtype=wp.vec3d),
    fixed: wp.array(dtype=wp.int32), awake: wp.array(dtype=wp.int32),
    fine: wp.array(dtype=wp.int32), fine_only: int, coarse_ratio: wp.float64,
    ids: wp.array(dtype=wp.int32), use_ids: int,
    force: wp.array(dtype=wp.vec3d), torque: wp.array(dtype=wp.vec3d), dt_fine: wp.float64,
    loss_force: wp.array(dtype=wp.vec3d), loss_torque: wp.array(dtype=wp.vec3d),
    loss_body: wp.array(dtype=wp.float64), dissipation_step: wp.array(dtype=wp.float64),
):
    """Symplectic Euler: v += F/m dt, x += v dt; Euler's equations in the body frame,
    I w_b' = tau_b - w_b x I w_b; q += dt/2 (w, 0) q, renormalised.

    Also the step's dissipated power, with the step's mean velocities: the dissipative
    forces' work -(F_l . (v_n + v_n+1)/2 + tau_l . (w_n + w_n+1)/2), plus F_l . v_body for
    contacts with moving bodies. Over a symplectic Euler step the kinetic energy changes by
    F . v_mean dt exactly, so these books close to second order in dt (with v_n alone they
    drift at first order); `dissipation_step` is that power times the floe's step (J).

    Two rates (see `classify`): floes near a contact take the step dt_fine; free floes take
    coarse_ratio of them at once, on the first fine step of each coarse step, and are
    skipped on the others (fine_only = 1).
    """
    i = wp.tid()
    if use_ids == 1:
        if i >= ids[0]:
            return
        i = ids[i + 1]
    if (fine_only == 1 and fine[i] == 0) or awake[i] == 0:
        dissipation_step[i] = F0   # nothing moves (x32 stays as it is)
        return
    dt = dt_fine
    if fine[i] == 0:
        dt = dt_fine * coarse_ratio
    v_old = v[i]
    w_old = w[i]
    if fixed[i] == 0 and awake[i] == 1:
        vi = v[i] + force[i] * (dt / mass[i])
        xi = x[i] + vi * dt
        qi = q[i]
        wb = wp.quat_rotate_inv(qi, w[i])
        tb = wp.quat_rotate_inv(qi, torque[i])
        I = inertia[i]
        Iw = wp.vec3d(I[0] * wb[0], I[1] * wb[1], I[2] * wb[2])
        rhs = tb - wp.cross(wb, Iw)
        wb = wb + wp.vec3d(rhs[0] / I[0], rhs[1] / I[1], rhs[2] / I[2]) * dt
        wi = wp.quat_rotate(qi, wb)
        dq = wp.quatd(wi[0], wi[1], wi[2], F0) * qi
        qi = wp.normalize(wp.quatd(qi[0] + HALF * dt * dq[0], qi[1] + HALF * dt * dq[1],
                                   qi[2] + HALF * dt * dq[2], qi[3] + HALF * dt * dq[3]))
        v[i] = vi
        x[i] = xi
        q[i] = qi
        w[i] = wi
    xi = x[i]
    x32[i] = wp.vec3(float(xi[0]), float(xi[1]), float(xi[2]))
    dissipation_step[i] = dt * (-(wp.dot(loss_force[i], (v_old + v[i]) * HALF)
                                  + wp.dot(loss_torque[i], (w_old + w[i]) * HALF)) + loss_body[i])


@wp.kernel
def floe_energy(
    x: wp.array(dtype=wp.vec3d), q: wp.array(dtype=wp.quatd), v: wp.array(dtype=wp.vec3d),
    w: wp.array(dtype=wp.vec3d), mass: wp.array(dtype=wp.float64),
    inertia: wp.array(dtype=wp.vec3d), n_sides: wp.array(dtype=wp.int32),
    radius: wp.array(dtype=wp.float64), thickness: wp.array(dtype=wp.float64),
    area: wp.array(dtype=wp.float64), water: Water,
    kinetic: wp.array(dtype=wp.float64), potential: wp.array(dtype=wp.float64),
):
    """Kinetic energy and the potential of gravity and buoyancy: m g z plus, per column,
    rho_w g A_k G(z_bottom). Exact for level floes; for tilted ones the buoyancy acts at
    the centre of each column's submerged part, whose extra moment this potential omits
    (second order in the tilt)."""
    i = wp.tid()
    wb = wp.quat_rotate_inv(q[i], w[i])
    I = inertia[i]
    kinetic[i] = HALF * mass[i] * wp.dot(v[i], v[i]) + HALF * (
        I[0] * wb[0] * wb[0] + I[1] * wb[1] * wb[1] + I[2] * wb[2] * wb[2])
    pe = mass[i] * water.g * x[i][2]
    ni = int(n_sides[i])
    for k in range(quadrature_count(ni)):
        qp = quadrature_point(ni, radius[i], k)
        bottom = x[i] + wp.quat_rotate(q[i], wp.vec3d(qp[0], qp[1], -HALF * thickness[i]))
        pe = pe + water.rho * water.g * qp[2] * area[i] * buoyancy_potential(bottom[2], thickness[i])
    potential[i] = pe


@wp.kernel
def sleep(
    x: wp.array(dtype=wp.vec3d), v: wp.array(dtype=wp.vec3d), w: wp.array(dtype=wp.vec3d),
    radius: wp.array(dtype=wp.float64), thickness: wp.array(dtype=wp.float64),
    mass: wp.array(dtype=wp.float64), force: wp.array(dtype=wp.vec3d),
    torque: wp.array(dtype=wp.vec3d), n_contacts: wp.array(dtype=wp.int32),
    water_velocity: wp.array(dtype=wp.vec3d), awake_old: wp.array(dtype=wp.int32),
    frozen: wp.array(dtype=wp.int32),
    grid: wp.uint64, reach: float, margin: wp.float64, rest_speed: wp.float64,
    rest_force: wp.float64, g: wp.float64,
    n_planes: int, plane_point: wp.array(dtype=wp.vec3d), plane_normal: wp.array(dtype=wp.vec3d),
    plane_velocity: wp.array(dtype=wp.vec3d), has_mesh: int, mesh_motion: wp.array(dtype=wp.vec3d),
    mesh_orientation: wp.array(dtype=wp.quatd), mesh_box: wp.array(dtype=wp.vec3d),
    awake: wp.array(dtype=wp.int32),
):
    """Culling: which floes to skip until the next check.

    A floe is stirred when the water moves at it, a moving body (the mesh, or a wall with a
    velocity) is within `margin` of touching it, or a moving neighbour (a point faster than
    rest_speed, or in contact) is within `margin` of touching it. It sleeps when it is not stirred,
    at rest (speed of any point
    below rest_speed), touches nothing, and its net force and moment are below
    rest_force m g (the floating equilibrium); otherwise it is awake. The margin covers
    how far anything can move between two checks, so no contact is missed; the only change
    to the result is that a sleeping floe's residual motion (below rest_speed) and residual
    force (below rest_force m g) are dropped. A frozen floe stays asleep whatever stirs it.
    """
    i = wp.tid()
    if frozen[i] == 1:     # held for good (FloeDEM.freeze): nothing wakes it
        awake[i] = 0
        return
    xi = x[i]
    ri = radius[i]
    stirred = int(0)
    if wp.length(water_velocity[i]) > rest_speed:
        stirred = 1
    # only a moving wall can reach a floe at rest (a floe that moves is awake anyway)
    if body_within(xi, ri + thickness[i] + margin, n_planes, plane_point, plane_normal,
                   plane_velocity, 1, has_mesh, mesh_motion, mesh_orientation, mesh_box) == 1:
        stirred = 1
    query = wp.hash_grid_query(grid, wp.vec3(float(xi[0]), float(xi[1]), float(xi[2])), reach)
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if j != i and awake_old[j] == 1:
            moving = wp.length(v[j]) + wp.length(w[j]) * radius[j] >= rest_speed or n_contacts[j] > 0
            if moving and wp.length(x[j] - xi) < ri + radius[j] + margin:
                stirred = 1
    still = wp.length(v[i]) + wp.length(w[i]) * ri < rest_speed
    weight = mass[i] * g
    balanced = wp.length(force[i]) < rest_force * weight and \
        wp.length(torque[i]) < rest_force * weight * ri
    if stirred == 0 and still and balanced and n_contacts[i] == 0:
        awake[i] = 0
        v[i] = wp.vec3d(F0, F0, F0)
        w[i] = wp.vec3d(F0, F0, F0)
    else:
        awake[i] = 1


@wp.kernel
def classify(
    x: wp.array(dtype=wp.vec3d), radius: wp.array(dtype=wp.float64),
    thickness: wp.array(dtype=wp.float64), n_contacts: wp.array(dtype=wp.int32),
    grid: wp.uint64, reach: float, margin: wp.float64,
    n_planes: int, plane_point: wp.array(dtype=wp.vec3d), plane_normal: wp.array(dtype=wp.vec3d),
    plane_velocity: wp.array(dtype=wp.vec3d), has_mesh: int, mesh_motion: wp.array(dtype=wp.vec3d),
    mesh_orientation: wp.array(dtype=wp.quatd), mesh_box: wp.array(dtype=wp.vec3d),
    mesh: wp.uint64, awake: wp.array(dtype=wp.int32), fine: wp.array(dtype=wp.int32),
):
    """Multirate stepping (the idea of multiple-time-step DEM, e.g. Tuckerman, Berne &
    Martyna 1992, J. Chem. Phys. 97: 1990, applied by distance): a floe in contact, or
    within `margin` (what anything can travel in one coarse step) of another floe or a
    body, takes the short contact step; every other floe feels only water and buoyancy
    until the next check and takes the long step those allow. No contact can start
    between checks without both floes on the short step. A floe asleep is stepped at
    neither rate; it is put on the short step unclassified, so a check that wakes it
    later in the long step leaves it on the safe side."""
    i = wp.tid()
    if awake[i] == 0:
        fine[i] = 1
        return
    xi = x[i]
    ri = radius[i]
    near = int(0)
    if n_contacts[i] > 0:
        near = 1
    hi = thickness[i]
    if body_within(xi, ri + hi + margin, n_planes, plane_point, plane_normal,
                   plane_velocity, 0, 0, mesh_motion, mesh_orientation, mesh_box) == 1:
        near = 1
    if has_mesh == 1 and near == 0:
        # near the hull's surface, not just inside its bounding box (as in floe_forces)
        c_mesh = wp.quat_rotate_inv(mesh_orientation[0], xi - mesh_motion[0])
        near = floe_near_mesh(mesh, c_mesh, mesh_box[0], mesh_box[1], ri, hi, margin)
    if near == 0:
        query = wp.hash_grid_query(grid, wp.vec3(float(xi[0]), float(xi[1]), float(xi[2])), reach)
        j = int(0)
        while wp.hash_grid_query_next(query, j):
            if j != i:
                dx = x[j][0] - xi[0]
                dy = x[j][1] - xi[1]
                gap = ri + radius[j] + margin
                if dx * dx + dy * dy < gap * gap:
                    near = 1
    fine[i] = near
