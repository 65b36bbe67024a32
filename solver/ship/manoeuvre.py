"""What the ship does, by case: the rudder schedule, the prescribed approach, the tow.

Turn (STUDY.md): the ship runs at the approach speed on its course until the rudder starts
(prescribed: the propeller alone would need far longer than 13 s to get there), then it is
released, self-propelled at constant rev/s, with the rudder moving at its rate to the held
angle. Zig-zag: the same approach, then the Z-manoeuvre (solver.ship.steering.ZigZag).
Tow: constant speed along x, no propeller; heave and pitch free or fixed.
"""

from __future__ import annotations

import math

import numpy as np

from .ship import STATE, Ship, ShipState
from .steering import ZigZag, turning_rudder_deg


class Manoeuvre:
    def __init__(self, case: dict):
        m = case["manoeuvre"]
        self.mode = m["mode"]
        self.tow_speed = m["tow_speed_m_s"]
        self.approach_speed = m["approach_speed_m_s"]
        self.start_s = m["rudder_start_s"]
        self.rate = m["rudder_rate_deg_s"]
        self.target = m["rudder_angle_deg"]
        self.zigzag = (ZigZag(rudder_deg=m["zigzag_deg"], check_deg=m["zigzag_deg"],
                              rate_deg_s=self.rate, start_s=self.start_s)
                       if m["zigzag_deg"] and self.mode == "turn" else None)
        self.duration_s = m["duration_s"]
        self.stop_deg = m["stop_heading_change_deg"]
        self.rudder_deg = 0.0

    @property
    def propelled(self) -> bool:
        return self.mode == "turn"

    def prescribed(self, t: float) -> bool:
        """Is the in-plane motion prescribed at time t (tow, or the approach)?"""
        return self.mode == "tow" or t < self.start_s

    def initial_state(self) -> np.ndarray:
        u = self.tow_speed if self.mode == "tow" else self.approach_speed
        return ShipState(u=u).array()

    def rudder(self, t: float, state: np.ndarray, dt: float) -> float:
        """Rudder angle (deg, + starboard) over the step from t."""
        if self.mode == "tow":
            self.rudder_deg = 0.0
        elif self.zigzag is not None:
            # heading change positive to port (the ZigZag convention), from the approach course
            self.rudder_deg = self.zigzag.step(t, math.degrees(state[2]), dt)
        else:
            self.rudder_deg = float(turning_rudder_deg(t, self.start_s, self.rate, self.target))
        return self.rudder_deg

    def constrain(self, t: float, state: np.ndarray) -> np.ndarray:
        """Hold the prescribed part of the state: straight at constant speed."""
        if self.prescribed(t):
            s = state.copy()
            s[3] = self.tow_speed if self.mode == "tow" else self.approach_speed
            s[1] = s[2] = s[4] = s[5] = 0.0
            return s
        return state

    def finished(self, t: float, state: np.ndarray) -> bool:
        """At `duration_s`; a turn also at `stop_heading_change_deg`, a zig-zag once its
        second overshoot is known (ZigZag.complete)."""
        if t >= self.duration_s - 1e-9:
            return True
        if self.zigzag is not None:
            return self.zigzag.complete
        return self.mode == "turn" and abs(math.degrees(state[2])) >= self.stop_deg


def step_ships(ship: Ship, manoeuvres: list[Manoeuvre], t: float, states: np.ndarray, dt: float,
               external) -> tuple[np.ndarray, np.ndarray]:
    """One coupling step of several ships of one case, a manoeuvre each (the realizations
    of a case, so all propelled or none, as the first): their rudders, one RK4 step of them
    all together (Ship.step on the array of states), the constraints. states (ships, 10),
    external (ships, 6). Returns (states, rudders deg)."""
    rudders = np.array([m.rudder(t, s, dt) for m, s in zip(manoeuvres, states)])
    rps = ship.rps if manoeuvres[0].propelled else 0.0
    new = ship.step(states, dt, rudders, external, rps)
    return np.array([m.constrain(t + dt, s) for m, s in zip(manoeuvres, new)]), rudders


def step_ship(ship: Ship, man: Manoeuvre, t: float, state: np.ndarray, dt: float,
              external=(0.0,) * 6) -> tuple[np.ndarray, float]:
    """One coupling step of one ship (`step_ships` of one). Returns (state, rudder)."""
    states, rudders = step_ships(ship, [man], t, np.asarray(state, float)[None], dt,
                                 np.asarray(external, float)[None])
    return states[0], float(rudders[0])


def run_open_water(ship: Ship, case: dict, dt: float | None = None, record_every: int = 10):
    """The manoeuvre without ice: a dict of arrays (t, the STATE names, rudder_deg,
    thrust, torque) sampled every `record_every` steps."""
    dt = dt or case["dem"]["ship_step_s"]
    man = Manoeuvre(case)
    state = ship.settle(man.initial_state())
    rec = {k: [] for k in ("t", *STATE, "rudder_deg", "thrust", "torque")}
    t, k = 0.0, 0
    while True:
        if k % record_every == 0:
            f = ship.loads(ShipState.from_array(state), man.rudder_deg,
                           ship.rps if man.propelled else 0.0)
            rec["t"].append(t)
            for name, value in zip(STATE, state):
                rec[name].append(value)
            rec["rudder_deg"].append(man.rudder_deg)
            rec["thrust"].append(f["thrust"])
            rec["torque"].append(f["torque"])
        if man.finished(t, state):
            break
        state, _ = step_ship(ship, man, t, state, dt)
        k += 1
        t = k * dt
    return {key: np.array(v) for key, v in rec.items()}
