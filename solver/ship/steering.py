"""Steering schedules: the study's turning manoeuvre and the IMO zig-zag.

Rudder angles in degrees, positive to starboard (the ship turns to starboard: its heading,
counter-clockwise from +x in the z-up earth frame, decreases). The rudder moves at a
limited rate towards its order, as a steering gear does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def turning_rudder_deg(t, start_s: float = 13.0, rate_deg_s: float = 7.0,
                       target_deg: float = 35.0):
    """The study's turn: 0 until `start_s`, then at `rate_deg_s` to `target_deg`, held."""
    t = np.asarray(t, float)
    ramp = np.clip((t - start_s) * rate_deg_s, 0.0, abs(target_deg))
    return np.sign(target_deg) * ramp


@dataclass
class ZigZag:
    """The Z-manoeuvre (MSC.137(76)): rudder to `rudder_deg` to starboard; when the heading
    has changed `check_deg` that way, reverse to port; when it has changed `check_deg` to
    port, reverse again; and so on. `step` takes the heading change (deg, positive to port)
    and returns the rudder angle after dt at the gear's rate.

    `complete` turns true once the second overshoot is known: after the third execute (the
    second reversal) the heading has passed its extreme and come back `TURNED_BACK_DEG`.
    """

    TURNED_BACK_DEG = 0.5   # well above a step's heading change near the extreme, far below an overshoot

    rudder_deg: float = 10.0
    check_deg: float = 10.0
    rate_deg_s: float = 7.0
    start_s: float = 0.0
    order_deg: float = 0.0
    angle_deg: float = 0.0
    executes: int = 0
    extreme_deg: float = 0.0    # heading change furthest past the last execute, the old way
    complete: bool = False

    def step(self, t: float, heading_change_deg: float, dt: float) -> float:
        if t >= self.start_s:
            order = self.order_deg
            if self.order_deg == 0.0:
                self.order_deg = self.rudder_deg                # first: to starboard
            elif self.order_deg > 0 and heading_change_deg <= -self.check_deg:
                self.order_deg = -self.rudder_deg               # turned to starboard: reverse
            elif self.order_deg < 0 and heading_change_deg >= self.check_deg:
                self.order_deg = self.rudder_deg
            if self.order_deg != order:
                self.executes += 1
                self.extreme_deg = heading_change_deg
            self._track_overshoot(heading_change_deg)
        move = np.clip(self.order_deg - self.angle_deg, -self.rate_deg_s * dt, self.rate_deg_s * dt)
        self.angle_deg += float(move)
        return self.angle_deg

    def _track_overshoot(self, heading_change_deg: float) -> None:
        """After a reversal the heading still swings the old way: to port (up) after the rudder
        went to starboard (order > 0 means the swing before it was to port)."""
        if self.executes < 3 or self.complete:
            return
        swing_up = self.order_deg > 0
        if (heading_change_deg > self.extreme_deg) == swing_up:
            self.extreme_deg = heading_change_deg
        self.complete = abs(heading_change_deg - self.extreme_deg) >= self.TURNED_BACK_DEG
