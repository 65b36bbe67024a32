"""MMG coefficients of a single-screw ship estimated from its main dimensions.

Each group comes from a published regression (sources below; see docs/research-notes.md for
where each was checked). Non-dimensionalisation as in the MMG standard method (Yasukawa &
Yoshimura 2015): forces over 1/2 rho L d U^2, moments over 1/2 rho L^2 d U^2, masses over
1/2 rho L^2 d, yaw inertia over 1/2 rho L^4 d; v' = v/U, r' = r L/U. k = 2d/L.

* Linear hull derivatives, Kijima, Tanaka, Furukawa & Nakiri (1990), "On a prediction method
  of ship manoeuvring characteristics", J. Soc. Naval Arch. Japan 168:
      Y'_v = -(pi k/2 + 1.4 C_b B/L)          Y'_r = (m' + m'_x) - 1.5 C_b B/L
      N'_v = -k                               N'_r = -(0.54 k - k^2)
* Non-linear hull derivatives, Kijima et al. (1990): Y'_vvr = 1.5 d C_b/B - 0.65,
  Y'_vrr = -5.95 d (1 - C_b)/B, N'_vvr = -(57.5 (C_b B/L)^2 - 18.4 C_b B/L + 1.6),
  N'_vrr = 0.5 d C_b/B - 0.05; cubic terms, Yoshimura & Masumoto (2012), "Hydrodynamic
  database and manoeuvring prediction method with medium high-speed merchant ships and
  fishing vessels", MARSIM 2012: Y'_vvv = -0.185 L/B + 0.48, N'_vvv = -(-0.69 C_b + 0.66),
  N'_rrr = 0.25 C_b/(L/B) - 0.056, Y'_rrr = 0 (no regression found).
* Added masses: sway and yaw, Clarke, Gedling & Hine (1983), Trans. RINA 125, 45-68
  (as in Fossen's MSS toolbox, VESSELS/clarke83.m), converted from their 1/2 rho L^3 and
  1/2 rho L^5 to the MMG 1/2 rho L^2 d and 1/2 rho L^4 d by L/d:
      m'_y = pi (d/L)^2 (1 + 0.16 C_b B/d - 5.1 (B/L)^2) L/d
      J'_z = pi (d/L)^2 (1/12 + 0.017 C_b B/d - 0.33 B/L) L/d
  surge, Soeding (1982), Schiffstechnik 29, 3-29: m_x = 2.7 rho V^(5/3) / L^2.
* Straight-ahead resistance: ITTC-1957 friction line with the form factor of Watanabe
  (as quoted e.g. by Kim et al. 2007), k_f = -0.095 + 25.6 C_b / ((L/B)^2 sqrt(B/d)):
      R_T = (1 + k_f) 0.075 / (log10 Re - 2)^2 1/2 rho S U^2,   R'_0 = R_T / (1/2 rho L d U^2).
  Wave resistance is neglected (Fn 0.14 for the study's approach).
* Wake and thrust deduction, single screw: Taylor's w_P0 = 0.5 C_b - 0.05 (Harvald 1983,
  Resistance and Propulsion of Ships); Holtrop & Mennen (1982) t = 0.25014 (B/L)^0.28956
  (sqrt(B d)/D_P)^0.2624 / (1 - C_p + 0.0225 lcb)^0.01762 (conventional stern).
* Rudder: f_alpha = 6.13 Lambda / (Lambda + 2.25), Lambda = H_R^2 / A_R (Fujii 1960);
  1 - t_R = 0.28 C_b + 0.55 and a_H = 0.627 C_b - 0.153 (Quadvlieg 2013, "Manoeuvring
  criteria: more than IMO A751 requirements alone", after Kijima's regressions).
  Where no regression was found the KVLCC2 values of the standard method are kept (a full
  form of similar C_b): x'_H, gamma_R, l'_R, epsilon, kappa, x'_R, x'_P, C1, C2.
* Rudder area (not published for the study's ship; a rule fixes it, see dnv_rudder_area_m2).
"""

from __future__ import annotations

import math

ITTC_NU_FRESH_15C_M2_S = 1.1386e-6   # ITTC 7.5-02-01-03 (2011): fresh water at 15 deg C
MIDSHIP_COEFFICIENT = 0.99           # C_M of a full form: C_P = C_B / C_M
# Holtrop & Mennen (1982), "An approximate power prediction method", Int. Shipbuilding
# Progress 29(335): their regressions were fitted on C_P 0.55 to 0.85 (0.73 to 0.85 for
# tankers and bulk carriers); the study's hull (C_P 0.87) extrapolates a little. The
# thrust deduction's (1 - C_P + 0.0225 lcb)^0.01762 is defined only for C_P < 1 (lcb = 0).
HOLTROP_CP_FITTED = (0.55, 0.85)


def ittc57_friction(reynolds: float) -> float:
    return 0.075 / (math.log10(reynolds) - 2.0) ** 2


def watanabe_form_factor(cb: float, lpp: float, beam: float, draught: float) -> float:
    return -0.095 + 25.6 * cb / ((lpp / beam) ** 2 * math.sqrt(beam / draught))


def holtrop_thrust_deduction(lwl, beam, draught, propeller_diameter, cp, lcb_pct=0.0):
    return (0.25014 * (beam / lwl) ** 0.28956
            * (math.sqrt(beam * draught) / propeller_diameter) ** 0.2624
            / (1.0 - cp + 0.0225 * lcb_pct) ** 0.01762)


def dnv_rudder_area_m2(lpp_m: float, draught_m: float, beam_m: float) -> float:
    """The movable rudder area of DNV's guidance for a minimum rudder, A_R = (L T / 100)
    (1 + 25 (B / L)^2) (m^2): a fraction of the lateral area L T that grows with the
    beam, since a broad ship is less stable on course. Its source (a guidance note of DNV's
    Rules for Classification of Ships on rudders) was confirmed only at second hand:
    docs/validation.md#a-rudder-of-a-real-size. For the study's ship, 1.52 % of L T, as
    Wartsila's encyclopedia's "about 1.5 % of L T for ships of usual width"."""
    return lpp_m * draught_m / 100.0 * (1.0 + 25.0 * (beam_m / lpp_m) ** 2)


def estimate_coefficients(lpp, beam, draught, displacement, wetted_surface, lwl,
                          propeller_diameter, rudder_area, rudder_span, design_speed,
                          rho=997.0, nu=ITTC_NU_FRESH_15C_M2_S,
                          midship_coefficient=MIDSHIP_COEFFICIENT):
    """The non-dimensional MMG set (a dict of MMGShip field values) and the intermediate
    figures (resistance, form factor) for the record."""
    L, B, d = lpp, beam, draught
    cb = displacement / (L * B * d)
    k = 2.0 * d / L
    cbbl = cb * B / L
    m_nd = displacement / (0.5 * L * L * d)
    mx = 2.7 * rho * displacement ** (5.0 / 3.0) / L ** 2 / (0.5 * rho * L * L * d)
    s_clarke = math.pi * (d / L) ** 2
    my = s_clarke * (1.0 + 0.16 * cb * B / d - 5.1 * (B / L) ** 2) * L / d
    jz = s_clarke * (1.0 / 12.0 + 0.017 * cb * B / d - 0.33 * B / L) * L / d
    reynolds = design_speed * L / nu
    cf = ittc57_friction(reynolds)
    form = watanabe_form_factor(cb, L, B, d)
    r_total = (1.0 + form) * cf * 0.5 * rho * wetted_surface * design_speed ** 2
    r0 = r_total / (0.5 * rho * L * d * design_speed ** 2)
    aspect = rudder_span ** 2 / rudder_area
    coeffs = dict(
        r0=r0, x_vv=-0.040, x_vr=0.002, x_rr=0.011, x_vvvv=0.771,  # KVLCC2: no regression
        y_v=-(math.pi * k / 2.0 + 1.4 * cbbl), y_r=(m_nd + mx) - 1.5 * cbbl,
        y_vvv=-0.185 * L / B + 0.48, y_vvr=1.5 * d * cb / B - 0.65,
        y_vrr=-5.95 * d * (1.0 - cb) / B, y_rrr=0.0,
        n_v=-k, n_r=-(0.54 * k - k * k), n_vvv=-(-0.69 * cb + 0.66),
        n_vvr=-(57.5 * cbbl ** 2 - 18.4 * cbbl + 1.6), n_vrr=0.5 * d * cb / B - 0.05,
        n_rrr=0.25 * cb / (L / B) - 0.056,
        mx=mx, my=my, jz=jz,
        w_p0=0.5 * cb - 0.05,
        t_p=holtrop_thrust_deduction(lwl, B, d, propeller_diameter, cb / midship_coefficient),
        t_r=1.0 - (0.28 * cb + 0.55), a_h=0.627 * cb - 0.153,
        f_alpha=6.13 * aspect / (aspect + 2.25),
    )
    record = dict(block_coefficient=cb, reynolds=reynolds, friction_coefficient=cf,
                  form_factor=form, resistance_at_design_speed_N=r_total)
    return coeffs, record
