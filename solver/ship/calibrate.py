"""Calibration of the reference ship in open water (what STUDY.md allows: hull, propeller
and rudder coefficients against V2 and the self-propulsion point).

1. Self-propulsion: the Wageningen B-series pitch ratio P/D at which the straight-ahead
   surge force is zero at the approach speed and the case's rev/s (bisection).
2. The 35 deg turn of V2: with the rudder sized by a rule (ship.rudder.area_m2, DNV's
   minimum-area guidance; the span kept, so the aspect ratio and lift slope follow), the
   hull's yaw damping N'_r and X'_vr (the surge force of the drift-yaw coupling, which sets
   the speed loss in the turn) so that the tactical diameter and the steady speed are the
   published 37.239 m and 0.841 m/s (Newton's method on the two, with finite-difference
   slopes).

`python -m solver calibrate-ship` runs both and prints the values that the schema's
defaults hold; tests/ship/test_ship_model.py checks the defaults meet the targets.
"""

from __future__ import annotations

import copy
import dataclasses

import numpy as np

from ..manoeuvre_metrics import turning_metrics
from .build import ship_from_case
from .manoeuvre import run_open_water
from .open_water import WageningenB
from .ship import ShipState


def straight_surge_force(ship, case: dict, pitch_ratio: float) -> float:
    """Surge force (N) straight ahead at the approach speed with the pitch ratio given."""
    prop = case["ship"]["propeller"]
    kt, kq = WageningenB(pitch_ratio, prop["area_ratio"], prop["blades"]).quadratic_fit()
    trial = dataclasses.replace(ship, mmg=dataclasses.replace(ship.mmg, kt=kt, kq=kq))
    return trial.loads(ShipState(u=case["manoeuvre"]["approach_speed_m_s"]), 0.0)["surge_force"]


def calibrate_pitch_ratio(case: dict, lo: float = 0.5, hi: float = 1.4, tol: float = 1e-7) -> float:
    ship = ship_from_case(case)
    f_lo = straight_surge_force(ship, case, lo)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        f_mid = straight_surge_force(ship, case, mid)
        if (f_mid > 0) == (f_lo > 0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def turn_figures(case: dict, ship=None):
    """(tactical diameter m, steady speed m/s) of the case's open-water turn."""
    ship = ship or ship_from_case(case)
    tr = run_open_water(ship, case)
    speed = np.hypot(tr["u"], tr["v"])
    m = turning_metrics(tr["t"], tr["x0"], tr["y0"], tr["heading"], speed,
                        case["manoeuvre"]["rudder_start_s"],
                        case["manoeuvre"]["steady_from_deg"], 3600.0)
    return m.tactical_diameter_m, m.steady_speed_m_s


def calibrate_turn(case: dict, tactical_diameter_m: float = 37.239,
                   steady_speed_m_s: float = 0.841, iterations: int = 12, tol: float = 1e-5):
    """(N'_r, X'_vr, figures) meeting both targets at the case's rudder; `case` is the V2
    case. N'_r starts from the case's (Kijima's estimate where it is null) and stays
    negative: the Newton step is on log(-N'_r)."""
    base_ship = ship_from_case(case)
    target = np.array([tactical_diameter_m, steady_speed_m_s])
    p = np.array([np.log(-base_ship.mmg.n_r), case["ship"]["x_vr"]])

    def figures(params):
        trial = dataclasses.replace(base_ship.mmg, n_r=-float(np.exp(params[0])), x_vr=float(params[1]))
        return np.array(turn_figures(case, dataclasses.replace(base_ship, mmg=trial)))

    for _ in range(iterations):
        f = figures(p)
        err = (f - target) / target
        if np.all(np.abs(err) < tol):
            break
        jac = np.empty((2, 2))
        for j, h in enumerate((0.02, 0.01)):
            q = p.copy()
            q[j] += h
            jac[:, j] = (figures(q) - f) / target / h
        p = p - np.linalg.solve(jac, err)
    return -float(np.exp(p[0])), float(p[1]), figures(p)


def calibrate(case: dict) -> dict:
    """Both steps on the V2 case; the values for the schema defaults and what they give."""
    case = copy.deepcopy(case)
    pitch = calibrate_pitch_ratio(case)
    case["ship"]["propeller"]["pitch_ratio"] = pitch
    n_r, x_vr, (td, speed) = calibrate_turn(case)
    case["ship"]["n_r"], case["ship"]["x_vr"] = n_r, x_vr
    ship = ship_from_case(case)
    straight = ship.loads(ShipState(u=case["manoeuvre"]["approach_speed_m_s"]), 0.0)
    return {"ship.propeller.pitch_ratio": pitch, "ship.n_r": n_r, "ship.x_vr": x_vr,
            "tactical_diameter_m": td, "steady_speed_m_s": speed,
            "straight_thrust_N": straight["thrust"], "straight_torque_N_m": straight["torque"]}
