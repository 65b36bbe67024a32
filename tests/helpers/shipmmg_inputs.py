"""The project's MMG ship fed to shipmmg (PyPI, MIT; Mitsuyuki's implementation of the MMG
standard method), with the same inputs, and shipmmg's forces and motion equations at a state.

Only `shipmmg.mmg_3dof` is imported: it needs numpy and scipy. The package's other modules
(ship_obj_3dof, kt) import matplotlib, and its metadata asks for scikit-learn and Pillow<11,
which no module imports.

Units and signs: both codes use the MMG standard's midship axes (x forward, y to starboard,
r > 0 and delta > 0 to starboard) and SI. shipmmg takes dimensional m, I_zG, m_x, m_y, J_z
(kg, kg m^2), x_G, x_R, x_H in m, and l_R, x_P over L. Its own KVLCC2 example gives the mass
as 3.27 x 1.025 (tonnes) beside the default rho 1025 kg/m^3; here every mass is in kg from
the project's rho and displacement, so differences are equation differences.
"""

from __future__ import annotations

import math
from unittest import mock

import numpy as np
import shipmmg.mmg_3dof as sm

from solver.ship.mmg import MMGShip

HULL = ("r0", "x_vv", "x_vr", "x_rr", "x_vvvv", "y_v", "y_r", "y_vvv", "y_vvr", "y_vrr", "y_rrr",
        "n_v", "n_r", "n_vvv", "n_vvr", "n_vrr", "n_rrr")
# get_sub_values_from_simulation_result(..., return_all_vals=True) returns these, in order
TERMS = ("X_H", "X_R", "X_P", "Y_H", "Y_R", "N_H", "N_R", "U", "beta", "v_dash", "r_dash",
         "beta_P", "w_P", "J", "K_T", "beta_R", "gamma_R", "v_R", "u_R", "U_R", "alpha_R", "F_N")


def shipmmg_params(ship: MMGShip, **basic_overrides):
    """(Mmg3DofBasicParams, Mmg3DofManeuveringParams) of the same ship."""
    rho, L, d = ship.rho_kg_m3, ship.lpp_m, ship.draught_m
    m = ship.mass_kg
    q2 = 0.5 * rho * L * L * d            # m'_x, m'_y are over 1/2 rho L^2 d, J'_z over 1/2 rho L^4 d
    basic = dict(L_pp=L, B=ship.beam_m, d=d, x_G=ship.x_g_m, D_p=ship.propeller_diameter_m, m=m,
                 I_zG=m * (ship.radius_of_gyration_fraction * L) ** 2, A_R=ship.rudder_area_m2,
                 η=ship.propeller_diameter_m / ship.rudder_span_m, m_x=ship.mx * q2, m_y=ship.my * q2,
                 J_z=ship.jz * q2 * L * L, f_α=ship.f_alpha, ϵ=ship.epsilon, t_R=ship.t_r,
                 x_R=ship.x_r * L, a_H=ship.a_h, x_H=ship.x_h * L, γ_R_minus=ship.gamma_r_neg,
                 γ_R_plus=ship.gamma_r_pos, l_R=ship.l_r, κ=ship.kappa, t_P=ship.t_p,
                 w_P0=ship.w_p0, x_P=ship.x_p)
    basic.update(basic_overrides)
    hull = {("R_0_dash" if k == "r0" else k[0].upper() + k[1:] + "_dash"): getattr(ship, k) for k in HULL}
    manoeuvring = sm.Mmg3DofManeuveringParams(k_0=ship.kt[0], k_1=ship.kt[1], k_2=ship.kt[2], **hull)
    return sm.Mmg3DofBasicParams(**basic), manoeuvring


def shipmmg_terms(ship: MMGShip, u, v, r, delta_rad, n_rps, **basic_overrides) -> dict:
    """shipmmg's force terms and their inputs at one state (its post-processing function)."""
    basic, manoeuvring = shipmmg_params(ship, **basic_overrides)
    values = sm.get_sub_values_from_simulation_result([u], [v], [r], [delta_rad], [n_rps], basic,
                                                      manoeuvring, ρ=ship.rho_kg_m3, return_all_vals=True)
    return {name: float(np.asarray(x[0])) for name, x in zip(TERMS, values)}


def shipmmg_derivatives(ship: MMGShip, u, v, r, delta_rad, n_rps, **basic_overrides):
    """shipmmg's own right-hand side (u', v', r') at one state, as its simulate() integrates
    it: the function handed to scipy's solve_ivp, caught instead of integrated."""
    basic, manoeuvring = shipmmg_params(ship, **basic_overrides)
    caught = {}

    def catch(fun, *args, **kwargs):
        caught["rhs"] = fun

    with mock.patch.object(sm, "solve_ivp", catch):
        sm.simulate_mmg_3dof(basic, manoeuvring, [0.0, 0.5, 1.0], [delta_rad] * 3, [n_rps] * 3,
                             ρ=ship.rho_kg_m3)
    du, dv, dr = caught["rhs"](0.0, [u, v, r, 0.0, 0.0, 0.0, delta_rad, n_rps])[:3]
    return float(du), float(dv), float(dr)


def shipmmg_turn(ship: MMGShip, duration_s, u0, n_rps, rudder_deg, samples, rtol=1e-9, **basic_overrides):
    """shipmmg's run with the rudder at `rudder_deg` from t = 0: t, x0, y0, psi, u, v."""
    basic, manoeuvring = shipmmg_params(ship, **basic_overrides)
    t = np.linspace(0.0, duration_s, samples)
    sol = sm.simulate_mmg_3dof(basic, manoeuvring, t, np.full(samples, math.radians(rudder_deg)),
                               np.full(samples, n_rps), u0=u0, ρ=ship.rho_kg_m3, rtol=rtol,
                               atol=rtol * 1e-2)
    u, v, r, x0, y0, psi = sol.sol(t)[:6]
    return dict(t=t, x0=x0, y0=y0, psi=psi, u=u, v=v)
