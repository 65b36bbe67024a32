"""Floe geometry in Warp: outlines, sample points, and the in-plane contact of two floes.

Floes are rigid thin prisms: a regular n-gon (3 <= n <= MAX_SIDES) or a circle (n = 0) of
circumradius R, thickness h, with the body frame at the centroid, z along the thickness.
Vertex k of an n-gon lies at angle pi/n + 2 pi k/n in the body frame, so orientation 0
puts an edge normal on +x, as in the injector.

Floe-floe contact is computed between the side faces in the plane of the water, for
near-level floes: each floe's outline is its top face turned by its yaw. What that
leaves out: floes riding up on each other (rafting) and the tilt of a floe's sides. Two
floes whose vertical extents do not overlap (one pushed wholly under the other) do not
touch. For polygons the penetration is the separating-axis depth (the largest face
separation, Box2D's `FindMaxSeparation`, Catto 2005) and the contact point the mean of
the incident edge's points clipped to the reference face and behind it (Catto 2005,
"Iterative dynamics with temporal coherence", GDC); corners and edges meet as corners and
edges. Circles are exact.
"""

import warp as wp

MAX_SIDES = 12
RING_SAMPLES = 16  # sample points per face of a circle for body contact
MAX_OUTLINE = 16   # max(MAX_SIDES, RING_SAMPLES)
PI = wp.constant(wp.float64(3.141592653589793))


@wp.func
def face_points(n_sides: int) -> int:
    """Sample points on each of the top and bottom faces (vertices, or a ring on circles)."""
    if n_sides == 0:
        return RING_SAMPLES
    return n_sides


@wp.func
def local_outline_point(n_sides: int, radius: wp.float64, k: int) -> wp.vec2d:
    """Vertex k of an n-gon, or ring point k of a circle, in the body frame."""
    n = n_sides
    phi = wp.float64(0.0)
    if n == 0:
        phi = wp.float64(2.0) * PI * wp.float64(k) / wp.float64(RING_SAMPLES)
    else:
        phi = PI / wp.float64(n) + wp.float64(2.0) * PI * wp.float64(k) / wp.float64(n)
    return wp.vec2d(radius * wp.cos(phi), radius * wp.sin(phi))


@wp.func
def yaw_of(q: wp.quatd) -> wp.float64:
    """Heading of the body x axis in the water plane."""
    bx = wp.quat_rotate(q, wp.vec3d(wp.float64(1.0), wp.float64(0.0), wp.float64(0.0)))
    return wp.atan2(bx[1], bx[0])


@wp.func
def outline_vertex(c: wp.vec2d, yaw: wp.float64, n_sides: int, radius: wp.float64, k: int) -> wp.vec2d:
    p = local_outline_point(n_sides, radius, k % n_sides)
    cy = wp.cos(yaw)
    sy = wp.sin(yaw)
    return wp.vec2d(c[0] + cy * p[0] - sy * p[1], c[1] + sy * p[0] + cy * p[1])


@wp.func
def face_normal(yaw: wp.float64, n_sides: int, k: int) -> wp.vec2d:
    """Outward normal of edge k (from vertex k to k+1) of an n-gon: at yaw + 2 pi (k+1)/n,
    halfway between the vertex angles pi/n + 2 pi k/n and pi/n + 2 pi (k+1)/n."""
    a = yaw + wp.float64(2.0) * PI * wp.float64(k % n_sides + 1) / wp.float64(n_sides)
    return wp.vec2d(wp.cos(a), wp.sin(a))


@wp.struct
class PlanarContact:
    """In-plane contact of floe a with floe b, normal from a to b: one point (corners,
    circles) or two (an edge along an edge, whose two ends resist turning), each with its
    own depth >= 0."""

    touching: int
    count: int
    normal: wp.vec2d
    point: wp.vec2d
    depth: wp.float64
    point2: wp.vec2d
    depth2: wp.float64


@wp.func
def no_contact() -> PlanarContact:
    c = PlanarContact()
    c.touching = 0
    c.count = 0
    c.depth = wp.float64(0.0)
    c.depth2 = wp.float64(0.0)
    c.normal = wp.vec2d(wp.float64(1.0), wp.float64(0.0))
    c.point = wp.vec2d(wp.float64(0.0), wp.float64(0.0))
    c.point2 = c.point
    return c


@wp.func
def regular_support(n_sides: int, radius: wp.float64, angle: wp.float64) -> wp.float64:
    """Support h(e) = max_k v_k . e of a regular n-gon (yaw 0) along the unit direction at
    `angle`: R cos(u), u the angle from e to the nearest vertex (vertices at pi/n + 2 pi k/n)."""
    period = wp.float64(2.0) * PI / wp.float64(n_sides)
    w = angle - PI / wp.float64(n_sides)
    w = w - period * wp.floor(w / period)
    return radius * wp.cos(wp.min(w, period - w))


# A polygon's face normals, cos and sin of their angles (rows n.. unused).
FaceAngles = wp.types.vector(length=MAX_SIDES, dtype=wp.float64)


@wp.struct
class Separation:
    """The largest separation of b beyond a face of a (`max_separation`), that face, and the
    normals of a's faces (made once for the pair's contact point, as `face_normal` makes
    them: the same angles, bit for bit)."""

    best: wp.float64
    face: int
    cos_n: FaceAngles
    sin_n: FaceAngles


@wp.func
def max_separation(ca: wp.vec2d, ya: wp.float64, na: int, ra: wp.float64,
                   cb: wp.vec2d, yb: wp.float64, nb: int, rb: wp.float64) -> Separation:
    """The largest separation of b beyond a face of a, or the first separation > 0 found:
    then a's face separates the pair, and the caller needs no more (most pairs the broad
    phase passes do not touch).

    Separation beyond face k (outward normal n_k, at distance r_in from a's centre):
    n_k . (c_b - c_a) - r_in - h_b(-n_k), with b's support h_b in closed form.
    """
    r = Separation()
    r.best = wp.float64(-1.0e30)
    cos_n = FaceAngles()
    sin_n = FaceAngles()
    r_in = ra * wp.cos(PI / wp.float64(na))
    d = cb - ca
    for k in range(na):
        a = ya + wp.float64(2.0) * PI * wp.float64(k + 1) / wp.float64(na)
        c = wp.cos(a)
        sn = wp.sin(a)
        cos_n[k] = c
        sin_n[k] = sn
        s = c * d[0] + sn * d[1] - r_in - regular_support(nb, rb, a + PI - yb)
        if s > wp.float64(0.0):
            r.best = s
            r.face = k
            return r
        if s > r.best:
            r.best = s
            r.face = k
    r.cos_n = cos_n
    r.sin_n = sin_n
    return r


@wp.func
def vertex(c: wp.vec2d, cos_yaw: wp.float64, sin_yaw: wp.float64, n_sides: int,
           radius: wp.float64, k: int) -> wp.vec2d:
    """`outline_vertex` with the yaw's cosine and sine given (made once per polygon)."""
    p = local_outline_point(n_sides, radius, k % n_sides)
    return wp.vec2d(c[0] + cos_yaw * p[0] - sin_yaw * p[1], c[1] + sin_yaw * p[0] + cos_yaw * p[1])


@wp.struct
class Polygon:
    """A regular n-gon in the water plane: its centre (m), yaw, sides and circumradius (m)."""

    c: wp.vec2d
    yaw: wp.float64
    n: int
    r: wp.float64


@wp.func
def polygon(c: wp.vec2d, yaw: wp.float64, n_sides: int, radius: wp.float64) -> Polygon:
    p = Polygon()
    p.c = c
    p.yaw = yaw
    p.n = n_sides
    p.r = radius
    return p


@wp.func
def polygon_contact(ca: wp.vec2d, ya: wp.float64, na: int, ra: wp.float64,
                    cb: wp.vec2d, yb: wp.float64, nb: int, rb: wp.float64) -> PlanarContact:
    sep_a = max_separation(ca, ya, na, ra, cb, yb, nb, rb)
    if sep_a.best > wp.float64(0.0):
        return no_contact()
    sep_b = max_separation(cb, yb, nb, rb, ca, ya, na, ra)
    if sep_b.best > wp.float64(0.0):
        return no_contact()
    # Reference face: the one with the larger separation (a's on ties, for symmetry of use).
    ref_is_a = int(1)
    if sep_b.best > sep_a.best + wp.float64(1.0e-12):
        ref_is_a = 0
    # the reference face's polygon and its faces' normals, and the incident one's
    ref = polygon(ca, ya, na, ra)
    ref_sep = sep_a
    inc = polygon(cb, yb, nb, rb)
    inc_sep = sep_b
    if ref_is_a == 0:
        ref = polygon(cb, yb, nb, rb)
        ref_sep = sep_b
        inc = polygon(ca, ya, na, ra)
        inc_sep = sep_a
    k = ref_sep.face
    nref = wp.vec2d(ref_sep.cos_n[k], ref_sep.sin_n[k])
    cos_r = wp.cos(ref.yaw)
    sin_r = wp.sin(ref.yaw)
    r1 = vertex(ref.c, cos_r, sin_r, ref.n, ref.r, k)
    r2 = vertex(ref.c, cos_r, sin_r, ref.n, ref.r, k + 1)
    # Incident edge: the face of the other polygon most opposed to the reference normal.
    j_inc = int(0)
    most = wp.float64(1.0e30)
    for j in range(inc.n):
        d = wp.dot(wp.vec2d(inc_sep.cos_n[j], inc_sep.sin_n[j]), nref)
        if d < most:
            most = d
            j_inc = j
    cos_o = wp.cos(inc.yaw)
    sin_o = wp.sin(inc.yaw)
    p1 = vertex(inc.c, cos_o, sin_o, inc.n, inc.r, j_inc)
    p2 = vertex(inc.c, cos_o, sin_o, inc.n, inc.r, j_inc + 1)
    # Clip the incident edge to the reference face's extent along its tangent.
    t = wp.normalize(r2 - r1)
    lo = wp.dot(t, r1)
    hi = wp.dot(t, r2)
    s1 = wp.dot(t, p1)
    s2 = wp.dot(t, p2)
    if wp.abs(s2 - s1) > wp.float64(1.0e-15):
        u_lo = (lo - s1) / (s2 - s1)
        u_hi = (hi - s1) / (s2 - s1)
        u0 = wp.max(wp.float64(0.0), wp.min(u_lo, u_hi))
        u1 = wp.min(wp.float64(1.0), wp.max(u_lo, u_hi))
        if u1 >= u0:
            q1 = p1 + (p2 - p1) * u0
            q2 = p1 + (p2 - p1) * u1
            p1 = q1
            p2 = q2
    # Points of the clipped edge behind the reference face are in contact, each as deep
    # as it lies behind the face (the midpoint between it and the face is the point).
    s1_in = -wp.dot(nref, p1 - r1)
    s2_in = -wp.dot(nref, p2 - r1)
    c = no_contact()
    c.touching = 1
    if s1_in >= wp.float64(0.0) and s2_in >= wp.float64(0.0):
        c.count = 2
        c.point = p1 + nref * (s1_in * wp.float64(0.5))
        c.depth = s1_in
        c.point2 = p2 + nref * (s2_in * wp.float64(0.5))
        c.depth2 = s2_in
    elif s2_in > s1_in:
        c.count = 1
        c.point = p2 + nref * (s2_in * wp.float64(0.5))
        c.depth = s2_in
    else:
        c.count = 1
        c.point = p1 + nref * (wp.max(s1_in, wp.float64(0.0)) * wp.float64(0.5))
        c.depth = wp.max(s1_in, -ref_sep.best)
    if ref_is_a == 1:
        c.normal = nref
    else:
        c.normal = -nref
    return c


@wp.func
def circle_polygon_contact(cc: wp.vec2d, rc: wp.float64, cp: wp.vec2d, yp: wp.float64,
                           np_: int, rp: wp.float64) -> PlanarContact:
    """Circle vs polygon; normal from the polygon to the circle."""
    # Largest face separation of the centre, and the closest boundary point.
    s_max = wp.float64(-1.0e30)
    k_max = int(0)
    best_d2 = wp.float64(1.0e30)
    closest = cp
    for k in range(np_):
        nrm = face_normal(yp, np_, k)
        v1 = outline_vertex(cp, yp, np_, rp, k)
        v2 = outline_vertex(cp, yp, np_, rp, k + 1)
        s = wp.dot(nrm, cc - v1)
        if s > s_max:
            s_max = s
            k_max = k
        e = v2 - v1
        u = wp.clamp(wp.dot(cc - v1, e) / wp.dot(e, e), wp.float64(0.0), wp.float64(1.0))
        q = v1 + e * u
        d2 = wp.dot(cc - q, cc - q)
        if d2 < best_d2:
            best_d2 = d2
            closest = q
    c = no_contact()
    if s_max <= wp.float64(0.0):
        # Centre inside the polygon: push out through the nearest face.
        nrm = face_normal(yp, np_, k_max)
        c.touching = 1
        c.count = 1
        c.depth = rc - s_max
        c.normal = nrm
        c.point = cc - nrm * (rc - c.depth * wp.float64(0.5))
        return c
    dist = wp.sqrt(best_d2)
    if dist >= rc:
        return no_contact()
    c.touching = 1
    c.count = 1
    c.depth = rc - dist
    c.normal = (cc - closest) / dist
    c.point = closest - c.normal * (c.depth * wp.float64(0.5))
    return c


@wp.func
def planar_contact(ca: wp.vec2d, ya: wp.float64, na: int, ra: wp.float64,
                   cb: wp.vec2d, yb: wp.float64, nb: int, rb: wp.float64) -> PlanarContact:
    """Contact of floe a with floe b in the water plane; normal from a to b."""
    d = cb - ca
    dist = wp.length(d)
    if dist >= ra + rb:
        return no_contact()
    if na == 0 and nb == 0:
        c = no_contact()
        c.touching = 1
        c.count = 1
        c.depth = ra + rb - dist
        if dist > wp.float64(0.0):
            c.normal = d / dist
        else:
            c.normal = wp.vec2d(wp.float64(1.0), wp.float64(0.0))
        c.point = ca + c.normal * (ra - c.depth * wp.float64(0.5))
        return c
    if na == 0:
        c = circle_polygon_contact(ca, ra, cb, yb, nb, rb)
        c.normal = -c.normal
        return c
    if nb == 0:
        return circle_polygon_contact(cb, rb, ca, ya, na, ra)
    return polygon_contact(ca, ya, na, ra, cb, yb, nb, rb)
