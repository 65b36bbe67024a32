"""Open-water manoeuvres on one CPU core, timed: the reference ship's 15/25/35 deg turns and
10/10, 20/20 zig-zags (with the schema's calibration and the previous one), and the KVLCC2
(L7) of the MMG standard method with its published coefficients (solver.ship.mmg.kvlcc2_l7)
in a 35 deg turn and a 10/10 zig-zag.

    python benchmarks/open_water_manoeuvres.py

The MMG paper's own KVLCC2 results were not found in any reachable source
(docs/research-notes.md), so the KVLCC2 figures are printed for comparison by hand.
"""

from __future__ import annotations

import copy
import math
import time

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split
import numpy as np

from solver.config import load_study
from solver.manoeuvre_metrics import turning_metrics, zigzag_overshoots_deg
from solver.ship.build import ship_from_case
from solver.ship.manoeuvre import run_open_water
from solver.ship.mmg import kvlcc2_l7, simulate
from solver.ship.steering import ZigZag

# The calibration before the rule-sized rudder (7dfeef7): a rudder of 1/220 of L T fitted with
# X'_vr to V2, N'_r Kijima's; docs/validation.md#a-rudder-of-a-real-size
PREVIOUS_CALIBRATION = {"rudder": {"area_m2": 0.0155255}, "n_r": None, "x_vr": -0.308879}


def reference_ship(ship_overrides: dict | None = None, label: str = "the schema's defaults") -> None:
    study = load_study("configs/paper.yaml")
    base = copy.deepcopy(study.cases["V2"])
    for key, value in (ship_overrides or {}).items():
        if isinstance(value, dict):
            base["ship"][key].update(value)
        else:
            base["ship"][key] = value
    t0 = time.perf_counter()
    ship = ship_from_case(base)
    print(f"reference ship ({label}) built in {time.perf_counter() - t0:.1f} s")
    for rudder in (15, 25, 35):
        case = copy.deepcopy(base)
        case["manoeuvre"]["rudder_angle_deg"] = rudder
        t0 = time.perf_counter()
        tr = run_open_water(ship, case)
        wall = time.perf_counter() - t0
        m = turning_metrics(tr["t"], tr["x0"], tr["y0"], tr["heading"], np.hypot(tr["u"], tr["v"]),
                            13.0, 180.0, 3600.0)
        print(f"turn {rudder:2d} deg: advance {m.advance_m:6.2f} m, tactical diameter "
              f"{m.tactical_diameter_m:6.2f} m ({m.tactical_diameter_m / 7.571:.2f} L), steady speed "
              f"{m.steady_speed_m_s:.3f} m/s; {tr['t'][-1]:.0f} s simulated in {wall:.2f} s")
    for angle in (10, 20):
        case = copy.deepcopy(base)
        case["manoeuvre"].update(zigzag_deg=angle, duration_s=120.0)
        t0 = time.perf_counter()
        tr = run_open_water(ship, case, record_every=1)
        wall = time.perf_counter() - t0
        over = zigzag_overshoots_deg(tr["t"], tr["heading"], -np.radians(tr["rudder_deg"]), angle)
        print(f"zig-zag {angle}/{angle}: overshoots " + ", ".join(f"{o:.2f}" for o in over[:3])
              + f" deg; {tr['t'][-1]:.0f} s simulated in {wall:.2f} s")


def kvlcc2() -> None:
    ship = kvlcc2_l7()
    n_rps, u0 = 17.95, 1.179            # SIMMAN / ShipMMG test values (docs/research-notes.md)
    t0 = time.perf_counter()
    out = simulate(ship, 200.0, 0.05, u0, n_rps, lambda t, s: 35.0 if t >= 0 else 0.0)
    wall = time.perf_counter() - t0
    # MMG axes: y to starboard, psi to starboard; the metrics take either sense
    m = turning_metrics(out["t"], out["x0"], out["y0"], out["psi"], np.hypot(out["u"], out["v_m"]),
                        0.0, 360.0, 180.0)
    L = ship.lpp_m
    print(f"KVLCC2 L7 35 deg (rudder at once, n {n_rps} rps, U0 {u0} m/s): advance "
          f"{m.advance_m / L:.2f} L, tactical diameter {m.tactical_diameter_m / L:.2f} L; "
          f"{wall:.2f} s")
    zz = ZigZag(rudder_deg=10.0, check_deg=10.0, rate_deg_s=15.8)
    # the zig-zag needs the heading each step: run step by step
    dt, t = 0.05, 0.0
    psi_hist, rud_hist, t_hist = [], [], []
    s = np.array([0.0, 0.0, 0.0, u0, 0.0, 0.0])
    from solver.ship.mmg import accelerations, forces
    for _ in range(int(120 / dt)):
        # ZigZag takes the heading change positive to port: MMG psi is to starboard
        delta = zz.step(t, -math.degrees(s[2]), dt)
        X, Y, N, _ = forces(ship, s[3], s[4], s[5], math.radians(delta), n_rps)
        du, dv, dr = accelerations(ship, s[3], s[4], s[5], X, Y, N)
        s = s + dt * np.array([s[3] * math.cos(s[2]) - s[4] * math.sin(s[2]),
                               s[3] * math.sin(s[2]) + s[4] * math.cos(s[2]), s[5], du, dv, dr])
        t += dt
        psi_hist.append(s[2])
        rud_hist.append(math.radians(delta))
        t_hist.append(t)
    over = zigzag_overshoots_deg(np.array(t_hist), np.array(psi_hist), np.array(rud_hist), 10.0)
    print("KVLCC2 L7 10/10 zig-zag overshoots: " + ", ".join(f"{o:.2f}" for o in over[:2]) + " deg")


if __name__ == "__main__":
    reference_ship()
    reference_ship(PREVIOUS_CALIBRATION, "the previous calibration")
    kvlcc2()
