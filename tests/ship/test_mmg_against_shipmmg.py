"""The project's MMG model (solver/ship/mmg.py) against an independent implementation,
shipmmg 0.0.11 (a test extra), on the KVLCC2 L7 inputs fed to both in the same units.

Where the two codes write the same equation the terms agree within 0.5 % (they agree to
rounding). Where they differ, each test evaluates the difference by hand
(docs/validation.md, "MMG against shipmmg"):

- speed and drift angle: shipmmg takes U and beta from v - x_G r while its motion equations
  and v' = v/U take v as the midship sway v_m; the standard (Yasukawa & Yoshimura 2015) and
  the project use v_m throughout;
- wake in manoeuvring: shipmmg w_P = w_P0 exp(-4 beta_P^2); the standard and the project
  1 - w_P = (1 - w_P0)(1 + (1 - exp(-C1 |beta_P|))(C2 - 1));
- shipmmg's post-processing function (not its simulation) writes Y_R with (1 - t_R) in place
  of the standard's (1 + a_H).
"""

import dataclasses
import math

import numpy as np
import pytest

from solver.manoeuvre_metrics import turning_metrics
from solver.ship.mmg import accelerations, kvlcc2_l7, loads, simulate

from helpers.shipmmg_inputs import shipmmg_derivatives, shipmmg_terms, shipmmg_turn

N_RPS = 17.95                  # shipmmg's KVLCC2 turning test
U0 = 2.29 * 0.512              # its approach speed, 1.1725 m/s
REL = 5e-3                     # "the same equation": within 0.5 %
D35 = math.radians(35.0)
# (u m/s, v_m m/s, r rad/s, delta rad): the project's 35 deg turn passes through the turning
# states (at 20 s and 200 s); the port turn exercises beta_P < 0, beta_R < 0.
STATES = {
    "straight": (U0, 0.0, 0.0, 0.0),
    "execute 35 deg": (U0, 0.0, 0.0, D35),
    "drifting": (1.1, -0.15, 0.0, 0.0),
    "turning, rudder amidships": (0.84, -0.27, 0.092, 0.0),
    "turning 35 deg": (0.84, -0.27, 0.092, D35),
    "steady turn 35 deg": (0.65, -0.22, 0.084, D35),
    "turning to port": (0.84, 0.27, -0.092, -D35),
}
UNYAWED = [k for k, s in STATES.items() if s[2] == 0.0]
YAWED = [k for k, s in STATES.items() if s[2] != 0.0]


def close(a, b, rel=REL):
    return a == pytest.approx(b, rel=rel, abs=1e-9)


@pytest.mark.parametrize("name", UNYAWED)
def test_hull_forces_agree_without_yaw(name):
    ship = kvlcc2_l7()
    u, v, r, delta = STATES[name]
    mine, theirs = loads(ship, u, v, r, delta, N_RPS), shipmmg_terms(ship, u, v, r, delta, N_RPS)
    for key in ("x_h", "y_h", "n_h"):
        assert close(theirs[key.upper()], mine[key]), key


@pytest.mark.parametrize("name", YAWED)
def test_hull_forces_in_a_turn_differ_by_shipmmgs_speed(name):
    """With x_G = 0 the two agree. With x_G = 0.25 m, shipmmg's U is |(u, v_m - x_G r)|
    while v' = v_m/U and r' = r L/U: the project's hull at the state with that U and the
    same v_m, r, that is at u* = sqrt(U^2 - v_m^2), gives shipmmg's forces."""
    ship = kvlcc2_l7()
    u, v, r, delta = STATES[name]
    on_axis = dataclasses.replace(ship, x_g_m=0.0)
    mine, theirs = loads(on_axis, u, v, r, delta, N_RPS), shipmmg_terms(on_axis, u, v, r, delta, N_RPS)
    for key in ("x_h", "y_h", "n_h"):
        assert close(theirs[key.upper()], mine[key]), key
    theirs = shipmmg_terms(ship, u, v, r, delta, N_RPS)
    speed = math.hypot(u, v - ship.x_g_m * r)
    assert theirs["U"] == pytest.approx(speed, rel=1e-12)
    by_hand = loads(ship, math.sqrt(speed ** 2 - v ** 2), v, r, delta, N_RPS)
    mine = loads(ship, u, v, r, delta, N_RPS)
    for key in ("x_h", "y_h", "n_h"):
        assert close(theirs[key.upper()], by_hand[key]), key
    assert abs(theirs["N_H"] / mine["n_h"] - 1.0) > REL          # the difference is real


@pytest.mark.parametrize("name", list(STATES))
def test_each_wake_model_is_the_form_it_states(name):
    ship = kvlcc2_l7()
    u, v, r, delta = STATES[name]
    L, x_g = ship.lpp_m, ship.x_g_m
    # the standard's form, the project's: midship U and beta
    U = math.hypot(u, v)
    beta_p = math.atan2(-v, u) - ship.x_p * r * L / U
    c2 = ship.c2_pos if beta_p > 0 else ship.c2_neg
    standard = 1.0 - (1.0 - ship.w_p0) * (1.0 + (1.0 - math.exp(-ship.c1 * abs(beta_p))) * (c2 - 1.0))
    assert 1.0 - loads(ship, u, v, r, delta, N_RPS)["u_p"] / u == pytest.approx(standard, rel=1e-12)
    # shipmmg's: w_P0 exp(-4 beta_P^2), with its U and beta from v - x_G r
    Us = math.hypot(u, v - x_g * r)
    beta_ps = math.asin(-(v - x_g * r) / Us) - ship.x_p * r * L / Us
    theirs = shipmmg_terms(ship, u, v, r, delta, N_RPS)
    assert theirs["beta_P"] == pytest.approx(beta_ps, rel=1e-12, abs=1e-15)
    assert theirs["w_P"] == pytest.approx(ship.w_p0 * math.exp(-4.0 * beta_ps ** 2), rel=1e-12)
    if beta_p == 0.0:
        assert theirs["w_P"] == pytest.approx(standard, rel=1e-12)     # straight ahead: both w_P0
    else:
        assert abs((1.0 - theirs["w_P"]) / (1.0 - standard) - 1.0) > REL


@pytest.mark.parametrize("name", list(STATES))
def test_propeller_and_rudder_agree_given_the_same_wake_and_inflow(name):
    """The project evaluated at (u, v_m - x_G r, r), which has shipmmg's U and beta, with a
    constant wake equal to shipmmg's w_P there (C2 = 1): every propeller and rudder term
    agrees. shipmmg's post-processed Y_R is the standard's times (1 - t_R)/(1 + a_H)."""
    ship = kvlcc2_l7()
    u, v, r, delta = STATES[name]
    theirs = shipmmg_terms(ship, u, v, r, delta, N_RPS)
    same_wake = dataclasses.replace(ship, w_p0=theirs["w_P"], c2_pos=1.0, c2_neg=1.0)
    mine = loads(same_wake, u, v - ship.x_g_m * r, r, delta, N_RPS)
    kt = mine["thrust"] / (ship.rho_kg_m3 * N_RPS ** 2 * ship.propeller_diameter_m ** 4)
    assert close(theirs["J"], mine["j_p"]) and close(theirs["K_T"], kt)
    for theirs_key, key in (("X_P", "x_p"), ("u_R", "u_r"), ("v_R", "v_r"), ("F_N", "f_n"),
                            ("X_R", "x_r"), ("N_R", "n_r")):
        assert close(theirs[theirs_key], mine[key]), key
    assert close(theirs["Y_R"], mine["y_r"] * (1.0 - ship.t_r) / (1.0 + ship.a_h))


@pytest.mark.parametrize("name", list(STATES))
def test_motion_equations_agree(name):
    """shipmmg's integrated right-hand side against the project's `accelerations` given
    shipmmg's forces (its simulation's Y_R, -(1 + a_H) F_N cos delta, by hand)."""
    ship = kvlcc2_l7()
    u, v, r, delta = STATES[name]
    f = shipmmg_terms(ship, u, v, r, delta, N_RPS)
    y_r = -(1.0 + ship.a_h) * f["F_N"] * math.cos(delta)
    mine = accelerations(ship, u, v, r, f["X_H"] + f["X_R"] + f["X_P"], f["Y_H"] + y_r, f["N_H"] + f["N_R"])
    theirs = shipmmg_derivatives(ship, u, v, r, delta, N_RPS)
    scale = max(abs(a) for a in theirs)
    assert np.allclose(mine, theirs, rtol=REL, atol=1e-9 * scale)


def turn(ship, code):
    """Advance, tactical diameter, steady speed of the 35 deg turn, rudder at once."""
    if code == "project":
        out = simulate(ship, 200.0, 0.05, U0, N_RPS, lambda t, s: 35.0)
        t, x0, y0, psi, speed = out["t"], out["x0"], out["y0"], out["psi"], np.hypot(out["u"], out["v_m"])
    else:
        out = shipmmg_turn(ship, 200.0, U0, N_RPS, 35.0, 4001)
        t, x0, y0, psi, speed = out["t"], out["x0"], out["y0"], out["psi"], np.hypot(out["u"], out["v"])
    m = turning_metrics(t, x0, y0, psi, speed, 0.0, 360.0, 180.0)
    return np.array([m.advance_m, m.tactical_diameter_m, m.steady_speed_m_s])


def test_turns_agree_where_the_equations_are_the_same():
    """x_G = 0 (one speed) and w_P0 = 0 with C2 = 1 (one wake): the same equations."""
    ship = dataclasses.replace(kvlcc2_l7(), x_g_m=0.0, w_p0=0.0, c2_pos=1.0, c2_neg=1.0)
    assert np.allclose(turn(ship, "shipmmg"), turn(ship, "project"), rtol=REL)


def test_the_wake_model_is_most_of_the_kvlcc2_turns_difference():
    """On the KVLCC2 inputs shipmmg's tactical diameter is more than 1 % smaller; with the
    wake made the same (w_P0 = 0, C2 = 1 in both) its speed at -x_G alone leaves < 0.5 %."""
    ship = kvlcc2_l7()
    mine, theirs = turn(ship, "project"), turn(ship, "shipmmg")
    assert theirs[1] < 0.99 * mine[1]
    one_wake = dataclasses.replace(ship, w_p0=0.0, c2_pos=1.0, c2_neg=1.0)
    assert turn(one_wake, "shipmmg")[1] == pytest.approx(turn(one_wake, "project")[1], rel=REL)


def test_rudder_inflow_with_the_propeller_stopped_and_at_bollard():
    """J_P = 0 cases. Propeller stopped (n = 0): the standard's u_R reduces to
    epsilon u (1 - w_P), as in the project; shipmmg's J = 0 branch gives
    sqrt(eta) kappa epsilon 8 k_0 n^2 D_P^4 / pi, which is 0 there (and not a speed: m^4/s^2).
    Towards bollard (u -> 0, n > 0) the standard's u_R tends to
    epsilon kappa sqrt(8 eta K_T(0) / pi) n D_P; the project's follows it down to u = 0,
    where it returns no hull or rudder force at all (U = 0)."""
    ship = kvlcc2_l7()
    eta = ship.propeller_diameter_m / ship.rudder_span_m
    mine, theirs = loads(ship, U0, 0.0, 0.0, D35, 0.0), shipmmg_terms(ship, U0, 0.0, 0.0, D35, 0.0)
    assert mine["u_r"] == pytest.approx(ship.epsilon * U0 * (1.0 - ship.w_p0), rel=1e-12)
    assert theirs["u_R"] == 0.0
    dp, k0 = ship.propeller_diameter_m, ship.kt[0]
    limit = ship.epsilon * ship.kappa * math.sqrt(8.0 * eta * k0 / math.pi) * N_RPS * dp
    assert loads(ship, 1e-6, 0.0, 0.0, D35, N_RPS)["u_r"] == pytest.approx(limit, rel=1e-4)
    theirs = shipmmg_terms(ship, 0.0, 0.0, 0.0, D35, N_RPS)
    by_hand = math.sqrt(eta) * ship.kappa * ship.epsilon * 8.0 * k0 * N_RPS ** 2 * dp ** 4 / math.pi
    assert theirs["u_R"] == pytest.approx(by_hand, rel=1e-12)
    assert abs(by_hand / limit - 1.0) > 0.5
    assert loads(ship, 0.0, 0.0, 0.0, D35, N_RPS)["f_n"] == 0.0
