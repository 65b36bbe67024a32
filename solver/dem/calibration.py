"""Contact constants from the case: stiffness from E and nu, damping from restitution, dt
(and the floes' heave added mass, and the split of a coupling interval into steps).

Normal force laws (overlap d >= 0, overlap rate d' = -v_rel . n, repulsive positive):

* linear spring-dashpot (the reference study's law):  F_n = K d + c d',
  c = 2 zeta sqrt(m* K);
* Hertz:  F_n = K_h d^(3/2) + c d^(1/4) d',  c = alpha sqrt(m* K_h), the damping of
  Tsuji, Tanaka & Ishida (1992, Powder Technol. 71, 239) that makes the restitution
  independent of the impact speed.

Both are clamped at F_n >= 0 (no adhesion). The damping factor (zeta or alpha) that gives
a set coefficient of restitution e is found by integrating the dimensionless contact
equation m* d'' = -F_n(d, d') once per law, with the clamp, and inverting e(factor) by
bisection, so the rebound ratio of the implemented law equals e (not only that of the
unclamped textbook law).

Stiffness from Young's modulus E and Poisson's ratio nu (`stiffness_from: modulus`):

* linear: the floes' side faces meet as parallel cylinders of length h (the thickness),
  whose load per unit overlap is about (pi/4) E* h (Johnson 1985, Contact Mechanics,
  sec. 4.3, the two-dimensional Hertz problem without its weak logarithmic term):
  K = (pi/4) E* h;
* Hertz: sphere-like contact, F = (4/3) E* sqrt(R*) d^(3/2) (Johnson 1985, eq. 4.22),
  with R* from the floes' inradii;

with E* = E / (2 (1 - nu^2)) between two ice floes and E / (1 - nu^2) against a rigid
(steel) body. The tangential stiffness is k_t = K 2 (1 - nu) / (2 - nu), the ratio of
Mindlin's (1949) tangential to normal compliance of elastic contacts.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..constants import GRAVITY_M_S2


@functools.cache
def _restitution(law: str, factor: float) -> float:
    """Rebound ratio of one normal impact in dimensionless form (m* = K = v0 = 1).

    linear: d'' = -(d + 2 zeta d');  hertz: d'' = -(d^1.5 + alpha d^0.25 d'). RK4 with
    a step of 1/2000 of the undamped contact time.
    """
    def force(d, v):
        if law == "linear":
            f = d + 2.0 * factor * v
        else:
            f = d ** 1.5 + factor * d ** 0.25 * v
        return max(f, 0.0)

    dt = (math.pi if law == "linear" else 3.2) / 2000.0
    d, v = 0.0, 1.0  # overlap and overlap rate; contact starts at d = 0 with d' = v0
    for _ in range(200000):
        def acc(dd, vv):
            return -force(max(dd, 0.0), vv)
        k1d, k1v = v, acc(d, v)
        k2d, k2v = v + 0.5 * dt * k1v, acc(d + 0.5 * dt * k1d, v + 0.5 * dt * k1v)
        k3d, k3v = v + 0.5 * dt * k2v, acc(d + 0.5 * dt * k2d, v + 0.5 * dt * k2v)
        k4d, k4v = v + dt * k3v, acc(d + dt * k3d, v + dt * k3v)
        d += dt / 6.0 * (k1d + 2 * k2d + 2 * k3d + k4d)
        v += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v)
        if d <= 0.0 or (v < 0.0 and force(d, v) == 0.0):
            return -v
    raise RuntimeError("restitution integration did not end")


@functools.cache
def damping_factor(law: str, restitution: float) -> float:
    """zeta (linear) or alpha (Hertz) whose impact rebounds at `restitution`."""
    if not 0.0 < restitution <= 1.0:
        raise ValueError("restitution must be in (0, 1]")
    if restitution == 1.0:
        return 0.0
    lo, hi = 0.0, 1.0
    while _restitution(law, hi) > restitution:
        hi *= 2.0
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _restitution(law, mid) > restitution else (lo, mid)
    return 0.5 * (lo + hi)


def effective_modulus(youngs_modulus_pa: float, poisson: float, rigid_partner: bool) -> float:
    """E*: E / (2 (1 - nu^2)) for two equal ice bodies, E / (1 - nu^2) against a rigid one."""
    e_star = youngs_modulus_pa / (1.0 - poisson ** 2)
    return e_star if rigid_partner else 0.5 * e_star


def tangential_ratio(poisson: float) -> float:
    """k_t / k_n = 2 (1 - nu) / (2 - nu) (Mindlin 1949)."""
    return 2.0 * (1.0 - poisson) / (2.0 - poisson)


def normal_stiffnesses(model: str, stiffness_from: str, spring_n_m: float,
                       youngs_modulus_pa: float, poisson: float,
                       h_min_m: float) -> tuple[float, float]:
    """(floe-floe, floe-body) normal stiffness: the spring (N/m); from E, the linear law's
    (pi/4) E* h with the thinnest floe's h (N/m); or Hertz's (4/3) E* (N/m^1.5, times
    sqrt(R*) in the kernels)."""
    if model != "hertz" and stiffness_from != "modulus":
        return spring_n_m, spring_n_m
    e_ice = effective_modulus(youngs_modulus_pa, poisson, False)
    e_body = effective_modulus(youngs_modulus_pa, poisson, True)
    if model == "hertz":
        return 4.0 / 3.0 * e_ice, 4.0 / 3.0 * e_body
    return math.pi / 4 * e_ice * h_min_m, math.pi / 4 * e_body * h_min_m


def max_stiffness(model: str, k_floe: float, k_body: float, r_max_m: float,
                  h_max_m: float) -> float:
    """The largest normal stiffness (N/m) a contact can have (Hertz: at 5 % of h)."""
    k = max(k_floe, k_body)
    if model == "hertz":
        k = hertz_reference_stiffness(k * math.sqrt(r_max_m), h_max_m)
    return k


def heave_omega(water_density_kg_m3, ice_density_kg_m3, thickness_m, added_mass_kg_m2=0.0):
    """A floating floe's heave frequency sqrt(rho_w g A / (m + a33)) (rad/s): buoyancy
    rho_w g A per metre of heave over the mass rho_i A h and the heave added mass a33, given
    per footprint area as added_mass_kg_m2 (0: added mass left out)."""
    return np.sqrt(water_density_kg_m3 * GRAVITY_M_S2
                   / (ice_density_kg_m3 * thickness_m + added_mass_kg_m2))


def time_step(min_mass_kg: float, stiffness_n_m: float, heave_omega: float,
              safety: float) -> float:
    """dt = safety / omega_max, omega_max the highest of the contact frequency
    sqrt(K / m_min) and the floes' heave frequency sqrt(rho_w g A / (m + a33)).

    A symplectic Euler step is stable below 2 / omega; `safety` = 0.1 puts about 30
    steps in one contact (contact time pi sqrt(m*/K) with m* = m/2)."""
    omega = max(math.sqrt(stiffness_n_m / min_mass_kg), heave_omega)
    return safety / omega


def hertz_reference_stiffness(k_hertz: float, thickness_m: float) -> float:
    """The tangent stiffness 1.5 K_h sqrt(d) of a Hertz contact at an overlap of 5 % of the
    floe thickness, used for the time step (Hertz stiffens as it compresses)."""
    return 1.5 * k_hertz * math.sqrt(0.05 * thickness_m)


def restitution_check(law: str, restitution: float) -> float:
    """The rebound ratio the calibrated factor gives (for tests)."""
    return _restitution(law, damping_factor(law, restitution))


def heave_added_mass(water_density_kg_m3, area_m2):
    """Heave added mass a33 = (4/3) rho_w a_eq^3 (kg) of floes of footprint area A, a_eq =
    sqrt(A / pi) the equivalent disc's radius.

    The high-frequency limit of a thin disc floating on the free surface: with phi = 0 on
    the surface the flow below is half that of a disc in unbounded fluid, whose added mass
    normal to its plane is (8/3) rho a^3 (Lamb 1932, Hydrodynamics, sec. 108; Newman 1977,
    Marine Hydrodynamics, ch. 4). Radiation damping and the frequency dependence are left
    out: benchmarks/floe_added_mass_bem.py compares it with a BEM solution.
    """
    a_eq = np.sqrt(np.asarray(area_m2, float) / np.pi)
    return 4.0 / 3.0 * water_density_kg_m3 * a_eq ** 3


def split_interval(interval_s: float, contact_dt_s: float, heave_omega_rad_s: float,
                   safety: float, multirate: bool) -> tuple[float, int, int]:
    """A coupling interval in steps: an even number of long steps no longer than
    safety / omega_heave (water and buoyancy alone), each split into `ratio` short steps
    no longer than the contact step. Returns (short step s, ratio, short steps per
    interval); without multirate, one rate (ratio 1)."""
    n_fine = max(2, math.ceil(interval_s / contact_dt_s - 1e-9))
    n_fine += n_fine % 2
    if not multirate:
        return interval_s / n_fine, 1, n_fine
    n_coarse = max(2, math.ceil(interval_s * heave_omega_rad_s / safety - 1e-9))
    n_coarse += n_coarse % 2
    n_coarse = min(n_coarse, n_fine)   # never shorter than the contact step (a given dt stays)
    ratio = max(1, math.ceil(n_fine / n_coarse))
    return interval_s / (n_coarse * ratio), ratio, n_coarse * ratio


__all__ = ["heave_omega", "damping_factor", "effective_modulus",
           "tangential_ratio", "time_step", "normal_stiffnesses", "max_stiffness",
           "hertz_reference_stiffness", "restitution_check", "heave_added_mass",
           "split_interval"]
