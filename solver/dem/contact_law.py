"""The contact law of one contact point: a normal spring-dashpot (linear, or Hertz), the
reference study's tangential spring with Coulomb friction (Mindlin's stiffness ratio), and
the two together for a single-point contact. Forces in N, depths in m, float64."""

import warp as wp

from .constants import F0, HALF


@wp.struct
class ContactLaw:
    """A run's contact constants (see `calibration` for the formulas)."""

    hertz: int                 # 0 linear spring-dashpot, 1 Hertz
    k_floe: wp.float64         # K (N/m), or Hertz 4/3 E* (Pa) between floes
    k_body: wp.float64         # the same against rigid bodies
    kt_ratio: wp.float64       # k_t / k_n (Mindlin)
    damping: wp.float64        # zeta (linear) or alpha (Hertz), from the restitution
    mu_floe: wp.float64        # ice-ice Coulomb friction
    mu_body: wp.float64        # ice-hull (ice-body) Coulomb friction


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
    """Tangential force of one contact point."""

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
