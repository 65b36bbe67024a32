"""The figures of docs/validation.md, "MMG against shipmmg": the KVLCC2 L7 35 deg turn
(rudder at once, 17.95 rev/s) from the project's MMG and from shipmmg 0.0.11 with the same
inputs, each documented difference switched off or on in turn, through one metrics code
(solver.manoeuvre_metrics.turning_metrics); then the force terms at the test's states.

    PYTHONPATH=. python benchmarks/mmg_against_shipmmg.py   (needs the test extra: shipmmg)
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from solver.manoeuvre_metrics import turning_metrics  # noqa: E402
from solver.ship.mmg import kvlcc2_l7, loads, simulate  # noqa: E402

from helpers.shipmmg_inputs import shipmmg_terms, shipmmg_turn  # noqa: E402

N_RPS, U0, DURATION_S = 17.95, 2.29 * 0.512, 200.0


def metrics(t, x0, y0, psi, speed):
    m = turning_metrics(t, x0, y0, psi, speed, 0.0, 360.0, 180.0)
    return m.advance_m, m.tactical_diameter_m, m.steady_speed_m_s


def project(ship, u0=U0):
    o = simulate(ship, DURATION_S, 0.05, u0, N_RPS, lambda t, s: 35.0)
    return metrics(o["t"], o["x0"], o["y0"], o["psi"], np.hypot(o["u"], o["v_m"]))


def theirs(ship, u0=U0, rtol=1e-9, **overrides):
    o = shipmmg_turn(ship, DURATION_S, u0, N_RPS, 35.0, 4001, rtol=rtol, **overrides)
    return metrics(o["t"], o["x0"], o["y0"], o["psi"], np.hypot(o["u"], o["v"]))


def row(label, values, ref=None):
    ad, td, us = values
    rel = "" if ref is None else f"  ({100 * (ad / ref[0] - 1):+.2f} %, {100 * (td / ref[1] - 1):+.2f} %)"
    print(f"{label:62s} advance {ad:7.3f} m  tactical diameter {td:7.3f} m  U {us:.4f} m/s{rel}")


def main() -> None:
    ship = kvlcc2_l7()
    same = dataclasses.replace(ship, x_g_m=0.0, w_p0=0.0, c2_pos=1.0, c2_neg=1.0)
    one_wake = dataclasses.replace(ship, w_p0=0.0, c2_pos=1.0, c2_neg=1.0)
    on_axis = dataclasses.replace(ship, x_g_m=0.0)
    m = ship.mass_kg / 1000.0          # shipmmg's example: mass in tonnes beside rho in kg/m^3
    for label, s in (("identical equations (x_G 0, w_P0 0, C2 1)", same),
                     ("one wake (w_P0 0, C2 1): speed at -x_G only", one_wake),
                     ("x_G 0: the wake model only", on_axis)):
        ref = project(s)
        row("project,  " + label, ref)
        row("shipmmg,  " + label, theirs(s), ref)
    ref = project(ship)
    row("project,  kvlcc2_l7, u0 1.1725 m/s", ref)
    row("project,  kvlcc2_l7, u0 1.179 m/s (benchmarks/open_water_manoeuvres.py)", project(ship, 1.179), ref)
    row("shipmmg,  the same inputs", theirs(ship), ref)
    row("shipmmg,  the same inputs, solve_ivp's default rtol 1e-3", theirs(ship, rtol=1e-3), ref)
    row("shipmmg,  x_P -0.65 (its docstring example)", theirs(ship, x_P=-0.65), ref)
    row("shipmmg,  x_P -0.69 (its test inputs)", theirs(ship, x_P=-0.69), ref)
    row("shipmmg,  x_P -0.65, mass 3.35 kg (its example's units)",
        theirs(ship, x_P=-0.65, m=m, I_zG=m * (0.25 * ship.lpp_m) ** 2), ref)
    print()
    states = {"straight": (U0, 0.0, 0.0, 0.0), "execute 35 deg": (U0, 0.0, 0.0, math.radians(35)),
              "drifting": (1.1, -0.15, 0.0, 0.0), "turning 35 deg": (0.84, -0.27, 0.092, math.radians(35))}
    pairs = (("X_H", "x_h"), ("Y_H", "y_h"), ("N_H", "n_h"), ("X_P", "x_p"), ("J", "j_p"), ("u_R", "u_r"),
             ("v_R", "v_r"), ("F_N", "f_n"), ("X_R", "x_r"), ("Y_R", "y_r"), ("N_R", "n_r"))
    for name, (u, v, r, delta) in states.items():
        a, b = shipmmg_terms(ship, u, v, r, delta, N_RPS), loads(ship, u, v, r, delta, N_RPS)
        wake = (a["w_P"], 1.0 - b["u_p"] / u)
        print(f"{name}: w_P shipmmg {wake[0]:.4f} project {wake[1]:.4f}; "
              + "; ".join(f"{k} {a[k]:.4g}/{b[p]:.4g}" for k, p in pairs))


if __name__ == "__main__":
    main()
