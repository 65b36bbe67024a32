"""The Finnish-Swedish Ice Class Rules' brash-channel resistance R_CH and required power.

Source: TRAFICOM, "Ice Class Regulations and the Application Thereof",
TRAFICOM/68863/03.04.01.00/2021 (issued 1 July 2021, in force 5 July 2021), section 3.2
"Required engine output": 3.2.1 (definitions), 3.2.2 (new ships: R_CH and P_min, Tables
3-1 and 3-2) and Annex I (sample ships). Read from the full-text OCR in the GitHub
repository saadahmedrana/NLTL_v2, file
MVP/2025_07_22_dfd3e559900bbd5d8782g/2025_07_22_dfd3e559900bbd5d8782g.mmd (commit
c93b1ff6d21a0e6a8b9e4190712e8a20faea18bc); the OCR's transcription is confirmed by the
rule's own Annex I sample ships (tests/ship/test_fsicr.py). The 2017 rules that the study cites
(TRAFI/494131/03.04.01.00/2016) could not be read: the 2021 text amends them, and it is
not verified from a source that section 3.2.2 is unchanged between the two.

Section 3.2.2, with every length in m, area in m^2 and angle in degrees (the rule uses the
angles in degrees inside the linear terms):

    R_CH = C1 + C2 + C3 C_mu (H_F + H_M)^2 (B + C_psi H_F) + C4 L_PAR H_F^2
           + C5 (L T / B^2)^3 A_wf / L                                   [N]
    C_mu  = 0.15 cos(phi2) + sin(psi) sin(alpha), at least 0.45
    psi   = arctan(tan(phi2) / sin(alpha))                               (flare angle)
    C_psi = 0.047 psi - 2.115, and 0 where psi <= 45 deg
    H_F   = 0.26 + (H_M B)^0.5                                           (brash displaced by the bow)
    H_M   = 1.0 m (IA Super, IA), 0.8 m (IB), 0.6 m (IC)                 (brash in mid channel)
    (L T / B^2)^3 is used within [5, 20]
    C3 = 845 kg/(m^2 s^2), C4 = 42 kg/(m^2 s^2), C5 = 825 kg/s^2
    C1 = C2 = 0 for IA, IB and IC; for IA Super (a consolidated upper layer):
    C1 = f1 B L_PAR / (2 T/B + 1) + (1 + 0.021 phi1) (f2 B + f3 L_BOW + f4 B L_BOW)
    C2 = (1 + 0.063 phi1) (g1 + g2 B) + g3 (1 + 1.2 T/B) B^2 / sqrt(L)
    f1..f4 = 23 N/m^2, 45.8 N/m, 14.7 N/m, 29 N/m^2; g1..g3 = 1530 N, 170 N/m, 400 N/m^1.5
    (phi1 = 90 deg for a ship with a bulbous bow)

    P_min = K_e (R_CH / 1000)^(3/2) / D_p                                [kW]

with K_e from Table 3-1 (KE below) and D_p the propeller diameter (m); the rule adds floors
of 1000 kW (IA, IB, IC) and 2800 kW (IA Super) (MIN_POWER_KW) and asks for P_min at the
upper and the lower ice waterline (the larger wins; L and B at the upper one only).

Definitions (3.2.1): L the length between perpendiculars, B the maximum breadth, T the ice
class draught, L_BOW the length of the bow, L_PAR the length of the parallel midship body,
A_wf the waterline area of the bow, alpha the waterline angle at B/4, phi1 the stem rake at
the centreline, phi2 the bow rake at B/4. How they are taken from this project's
parametric hull: hull_parameters() and docs/fsicr.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import CaseError

C3, C4, C5 = 845.0, 42.0, 825.0
F1, F2, F3, F4 = 23.0, 45.8, 14.7, 29.0
G1, G2, G3 = 1530.0, 170.0, 400.0
BRASH_THICKNESS_M = {"IA Super": 1.0, "IA": 1.0, "IB": 0.8, "IC": 0.6}
MIN_POWER_KW = {"IA Super": 2800.0, "IA": 1000.0, "IB": 1000.0, "IC": 1000.0}
# Table 3-1: K_e by number of propellers (1, 2, 3); CP also stands for electric or
# hydraulic propulsion machinery.
KE = {"CP": (2.03, 1.44, 1.18), "FP": (2.26, 1.60, 1.31)}


def ice_class_name(ice_class: str) -> str:
    """'IA Super', 'IA', 'IB' or 'IC' from the usual spellings ('1A', 'IAS', '1A Super')."""
    key = str(ice_class).upper().replace(" ", "").replace("_", "").replace("1", "I")
    names = {"IASUPER": "IA Super", "IAS": "IA Super", "IA": "IA", "IB": "IB", "IC": "IC"}
    if key not in names:
        raise CaseError("ice_class", f"{ice_class!r} is not a Finnish-Swedish ice class; "
                                     "allowed values: IA Super, IA, IB, IC")
    return names[key]


def channel_resistance_terms(*, length_m: float, beam_m: float, draught_m: float,
                             bow_length_m: float, parallel_length_m: float,
                             bow_waterplane_area_m2: float, alpha_deg: float, phi1_deg: float,
                             phi2_deg: float, ice_class: str = "IA",
                             brash_thickness_m: float | None = None) -> dict:
    """R_CH (N) and its parts, section 3.2.2 term by term (see the module docstring).

    `brash_thickness_m` replaces the class's H_M (the rule's design channel) when given.
    Returns R_CH_N, the terms C1_N, C2_N, C3_term_N, C4_term_N, C5_term_N (which sum to it),
    and H_M_m, H_F_m, psi_deg, C_mu (after its 0.45 floor), C_mu_raw, C_psi, shape_term
    ((L T / B^2)^3 after the [5, 20] clamp) and shape_term_raw.
    """
    cls = ice_class_name(ice_class)
    L, B, T = float(length_m), float(beam_m), float(draught_m)
    h_m = BRASH_THICKNESS_M[cls] if brash_thickness_m is None else float(brash_thickness_m)
    if not (math.isfinite(h_m) and h_m > 0.0):  # H_F takes its square root
        raise CaseError("brash_thickness_m", f"{h_m:g} is not a brash thickness; allowed range "
                                             "0 < H_M (full scale, m), a finite number")
    rad = math.radians
    h_f = 0.26 + math.sqrt(h_m * B)
    psi = math.degrees(math.atan(math.tan(rad(phi2_deg)) / math.sin(rad(alpha_deg))))
    c_mu_raw = 0.15 * math.cos(rad(phi2_deg)) + math.sin(rad(psi)) * math.sin(rad(alpha_deg))
    c_mu = max(0.45, c_mu_raw)
    c_psi = 0.0 if psi <= 45.0 else 0.047 * psi - 2.115
    shape_raw = (L * T / B ** 2) ** 3
    shape = min(max(shape_raw, 5.0), 20.0)
    c1 = c2 = 0.0
    if cls == "IA Super":
        c1 = (F1 * B * parallel_length_m / (2.0 * T / B + 1.0)
              + (1.0 + 0.021 * phi1_deg) * (F2 * B + F3 * bow_length_m + F4 * B * bow_length_m))
        c2 = (1.0 + 0.063 * phi1_deg) * (G1 + G2 * B) + G3 * (1.0 + 1.2 * T / B) * B ** 2 / math.sqrt(L)
    t3 = C3 * c_mu * (h_f + h_m) ** 2 * (B + c_psi * h_f)
    t4 = C4 * parallel_length_m * h_f ** 2
    t5 = C5 * shape * bow_waterplane_area_m2 / L
    return {"R_CH_N": c1 + c2 + t3 + t4 + t5, "C1_N": c1, "C2_N": c2, "C3_term_N": t3,
            "C4_term_N": t4, "C5_term_N": t5, "ice_class": cls, "H_M_m": h_m, "H_F_m": h_f,
            "psi_deg": psi, "C_mu": c_mu, "C_mu_raw": c_mu_raw, "C_psi": c_psi,
            "shape_term": shape, "shape_term_raw": shape_raw}


def channel_resistance_n(**inputs) -> float:
    """R_CH in N, FSICR section 3.2.2 as the rule states it; the keywords of
    channel_resistance_terms (the dict of hull_parameters plus ice_class and, optionally,
    brash_thickness_m)."""
    return channel_resistance_terms(**inputs)["R_CH_N"]


def required_power_kw(resistance_n: float, ke: float, propeller_diameter_m: float) -> float:
    """P_min = K_e (R_CH / 1000)^(3/2) / D_p in kW (formula 3.1), R_CH in N, D_p in m, K_e
    from Table 3-1 (KE). The rule's floors (MIN_POWER_KW) are not applied here."""
    return ke * (resistance_n / 1000.0) ** 1.5 / propeller_diameter_m


# ---------------------------------------------------------------- the parametric hull
def _bisect(f, lo: float, hi: float, n: int = 200) -> float:
    """The root of f between lo and hi (f(lo), f(hi) of opposite signs), to machine precision."""
    flo = f(lo)
    for _ in range(n):
        mid = 0.5 * (lo + hi)
        if mid in (lo, hi):
            break
        fm = f(mid)
        if (fm > 0) == (flo > 0):
            lo, flo = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi)


def hull_parameters(ship_cfg: dict, water_density_kg_m3: float = 997.0) -> dict:
    """The FSICR hull inputs of the parametric hull, at FULL scale (m, m^2, deg).

    `ship_cfg` is the `ship` section of a validated case (defaults filled); the hull is the
    one the solver builds from it (solver.ship.build, displacement = mass / water density).
    Lengths are multiplied by ship.scale_factor, areas by its square; angles are kept. Each
    is measured from the hull's defining functions (HullForm.half_breadth, HullForm.stem_x)
    at the design waterline z = T, the ice-class draught (the study gives one draught, so the
    rule's upper and lower ice waterlines coincide):

    * length_m: L = Lpp (the rule's length between perpendiculars).
    * beam_m: B = twice the largest half-breadth on the waterline.
    * draught_m: T = ship.draught_m.
    * bow_length_m: L_BOW, from the stem on the waterline (the fore end of the waterline)
      aft to where the waterline first reaches the full breadth B/2 (relative shortfall
      below 1e-12, found by bisection).
    * parallel_length_m: L_PAR, the length over which the waterline stays at full breadth.
    * bow_waterplane_area_m2: A_wf, the waterplane area over L_BOW (both sides), by the
      trapezoid rule on 20 001 points.
    * alpha_deg: the waterline's angle to the centreline where its half-breadth is B/4.
    * phi1_deg: the stem's rake to the waterline at the centreline (the parametric hull's
      stem is straight). The rule sets phi1 = 90 deg for a bulbous bow; the study's
      "invisible" bulb is not modelled, and phi1 enters only C1 and C2 (IA Super).
    * phi2_deg: the bow's rake at B/4: the angle to the waterline of the buttock line
      y = B/4 (the curve where the half-breadth is B/4), at the waterline.

    Also returned (not inputs of the rule): `scale_factor`, the bow's waterline exponent
    `bow_exponent` and `psi_deg` (the flare angle the rule derives from alpha and phi2).
    """
    if ship_cfg.get("hull_mesh"):
        raise CaseError("ship.hull_mesh", "the FSICR hull parameters are measured on the "
                                          "parametric hull only; give them to "
                                          "channel_resistance_n directly for a user's mesh")
    from .build import _parametric_hull  # the solver's own (cached) hull of this config

    form, _ = _parametric_hull(ship_cfg["lpp_m"], ship_cfg["lwl_m"], ship_cfg["beam_m"],
                               ship_cfg["draught_m"], ship_cfg["mass_kg"] / water_density_kg_m3,
                               ship_cfg["stem_angle_deg"], ship_cfg["waterline_angle_deg"])
    lam = float(ship_cfg["scale_factor"])
    t = form.draught_m

    def y_wl(x):
        return float(form.half_breadth(x, t))

    x_fp = float(form.stem_x(t))
    xs = np.linspace(form.x_aft, x_fp, 20001)
    ys = form.half_breadth(xs, np.full_like(xs, t))
    y_max = float(ys.max())
    full = ys >= y_max * (1.0 - 1e-12)
    idx = np.flatnonzero(full)
    if len(idx) and np.all(np.diff(idx) == 1) and 0 < idx[0] and idx[-1] < len(xs) - 1:
        def shortfall(x):
            return y_wl(x) - y_max * (1.0 - 1e-12)
        x_pf = _bisect(shortfall, float(xs[idx[-1]]), float(xs[idx[-1] + 1]))  # fore end of full breadth
        x_pa = _bisect(shortfall, float(xs[idx[0]]), float(xs[idx[0] - 1]))    # aft end
    else:
        raise CaseError("ship", "the parametric hull's waterline has no single stretch of "
                                "full breadth, so L_BOW and L_PAR are not defined")
    bow = np.linspace(x_pf, x_fp, 20001)
    a_wf = 2.0 * float(np.trapezoid(form.half_breadth(bow, np.full_like(bow, t)), bow))

    # alpha: slope of the waterline where y = B/4 (central difference).
    x_q = _bisect(lambda x: y_wl(x) - 0.5 * y_max, x_pf, x_fp)
    h = 1e-6 * form.lpp_m
    alpha = math.degrees(math.atan(abs(y_wl(x_q + h) - y_wl(x_q - h)) / (2 * h)))

    # phi2: the buttock y = B/4 at heights T -/+ dz; its rake to the waterline.
    def x_buttock(z):
        x_front = float(form.stem_x(z))
        return _bisect(lambda x: float(form.half_breadth(x, z)) - 0.5 * y_max,
                       x_front - (x_fp - x_pf) - 1e-9 * form.lpp_m, x_front)
    dz = 1e-4 * t
    phi2 = math.degrees(math.atan2(2 * dz, x_buttock(t + dz) - x_buttock(t - dz)))
    phi1 = math.degrees(math.atan2(2 * dz, float(form.stem_x(t + dz)) - float(form.stem_x(t - dz))))
    psi = math.degrees(math.atan(math.tan(math.radians(phi2)) / math.sin(math.radians(alpha))))
    return {"length_m": form.lpp_m * lam, "beam_m": 2.0 * y_max * lam,
            "draught_m": t * lam, "bow_length_m": (x_fp - x_pf) * lam,
            "parallel_length_m": (x_pf - x_pa) * lam,
            "bow_waterplane_area_m2": a_wf * lam ** 2,
            "alpha_deg": alpha, "phi1_deg": phi1, "phi2_deg": phi2,
            "scale_factor": lam, "bow_exponent": form.bow_exponent(), "psi_deg": psi}


RULE_INPUTS = ("length_m", "beam_m", "draught_m", "bow_length_m", "parallel_length_m",
               "bow_waterplane_area_m2", "alpha_deg", "phi1_deg", "phi2_deg")


@dataclass(frozen=True)
class FsicrResult:
    model_scale_n: float        # R_CH / lambda^3 (x density_ratio)
    full_scale_n: float         # R_CH at full scale
    scale_factor: float
    density_ratio: float        # model water / full-scale water; 1 unless asked for
    inputs: dict                # hull_parameters() at full scale, plus ice class and H_M
    terms: dict                 # channel_resistance_terms()


def model_scale_resistance_n(case: dict, ice_class: str = "IA",
                             brash_thickness_m: float | None = None,
                             full_scale_density_kg_m3: float | None = None) -> FsicrResult:
    """R_CH of a validated case's ship at full scale, and Froude-scaled to the model.

    Full scale: the parametric hull's parameters (hull_parameters), ice class IA (the
    study's 1A) and H_M = the case's floe thickness x scale factor (1.452 m for V1), unless
    `brash_thickness_m` (full scale, m) is given. Model scale: R_CH / lambda^3, the
    project's Froude scaling of forces at equal water density (solver.post.metrics), which
    is also how the study's 49.147 N and 1.263 MN relate. The rule's constants are
    empirical and state no water density (C3 and C4, in N/m^3, act like the net weight of
    the displaced brash, which depends on the ice and water densities together), so no
    density correction is made by default; `full_scale_density_kg_m3` multiplies the model
    value by (the case's water density / that), for a reader who wants one.
    """
    ship = case["ship"]
    lam = float(ship["scale_factor"])
    rho_m = float(case["water"]["density_kg_m3"])
    if brash_thickness_m is None:
        if not case.get("ice"):
            raise CaseError("ice", "this case has no ice: give the brash thickness H_M (full scale, m)")
        brash_thickness_m = float(case["ice"]["thickness_m"]) * lam
    params = hull_parameters(ship, rho_m)
    inputs = {k: params[k] for k in RULE_INPUTS}
    terms = channel_resistance_terms(**inputs, ice_class=ice_class,
                                     brash_thickness_m=brash_thickness_m)
    ratio = 1.0 if full_scale_density_kg_m3 is None else rho_m / float(full_scale_density_kg_m3)
    full = terms["R_CH_N"]
    return FsicrResult(model_scale_n=full / lam ** 3 * ratio, full_scale_n=full,
                       scale_factor=lam, density_ratio=ratio,
                       inputs={**inputs, "ice_class": terms["ice_class"],
                               "brash_thickness_m": brash_thickness_m},
                       terms=terms)
