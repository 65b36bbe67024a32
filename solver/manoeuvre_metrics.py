"""Manoeuvre metrics from a trajectory, by the IMO definitions (Standards for ship
manoeuvrability, MSC.137(76), 2002, and its explanatory notes MSC/Circ.1053).

Trajectory: time t (s), midship position x0, y0 (m, earth frame, x along the approach
course), heading psi (rad, counter-clockwise from +x, unwrapped), speed U (m/s). The
turn may go either way; lengths are returned as positive magnitudes.

* advance: distance travelled along the approach course, from the position at the rudder
  execute to where the heading has changed by 90 deg;
* transfer: the distance across the approach course at that 90 deg point;
* tactical diameter: the distance across the approach course where the heading has
  changed by 180 deg;
* steady turning diameter: the diameter of the circle the ship settles on, taken as
  2 U / |r| averaged over the part of the turn past `steady_from_deg` of heading change;
* steady speed and the times to 90 and 180 deg of heading change (from the execute);
* zig-zag: the overshoot angles, how far the heading swings past each check angle after
  each rudder reversal (`zigzag_metrics` from the heading alone, `zigzag_overshoots_deg`
  from the rudder history), the time to the second execute and the MSC.137(76) 5.3.3.3
  overshoot limits (`imo_zigzag_limit_deg`).

Crossing points are interpolated linearly between samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class TurnMetrics:
    advance_m: float
    transfer_m: float
    tactical_diameter_m: float
    steady_turning_diameter_m: float
    steady_speed_m_s: float
    time_to_90deg_s: float
    time_to_180deg_s: float


def _crossing(t, values, level):
    """First time `values` reaches `level` (linear interpolation), or NaN."""
    above = values >= level
    k = np.flatnonzero(above)
    if len(k) == 0:
        return math.nan, None
    i = int(k[0])
    if i == 0:
        return float(t[0]), (0, 0.0)
    f = (level - values[i - 1]) / (values[i] - values[i - 1])
    return float(t[i - 1] + f * (t[i] - t[i - 1])), (i - 1, f)


def _at(series, where):
    i, f = where
    return float(series[i] + f * (series[min(i + 1, len(series) - 1)] - series[i]))


def turning_metrics(t, x0, y0, psi, speed, execute_s: float, steady_from_deg: float = 360.0,
                    steady_span_deg: float = 180.0) -> TurnMetrics:
    """Turning-circle metrics; the approach course is the heading at `execute_s`.

    The steady part is taken from `steady_from_deg` to `steady_from_deg + steady_span_deg`
    of heading change (or to the end of the run); NaN where the run stops short.
    """
    t, x0, y0, psi, speed = (np.asarray(a, float) for a in (t, x0, y0, psi, speed))
    # Start exactly at the execute: the state there interpolated, then the later samples.
    k0 = int(np.searchsorted(t, execute_s, side="right"))
    t, x0, y0, psi, speed = (np.concatenate([[np.interp(execute_s, t, a)], a[k0:]])
                             for a in (t, x0, y0, psi, speed))
    psi0 = psi[0]
    turn = np.abs(psi - psi0)
    ex, ey = math.cos(psi0), math.sin(psi0)
    along = (x0 - x0[0]) * ex + (y0 - y0[0]) * ey
    across = np.abs(-(x0 - x0[0]) * ey + (y0 - y0[0]) * ex)
    t90, w90 = _crossing(t, turn, math.pi / 2)
    t180, w180 = _crossing(t, turn, math.pi)
    advance = _at(along, w90) if w90 else math.nan
    transfer = _at(across, w90) if w90 else math.nan
    tactical = _at(across, w180) if w180 else math.nan
    lo, hi = math.radians(steady_from_deg), math.radians(steady_from_deg + steady_span_deg)
    steady = (turn >= lo) & (turn <= hi)
    if steady.sum() >= 3:
        r = np.gradient(psi, t)
        diameter = float(np.mean(2.0 * speed[steady] / np.abs(r[steady])))
        u_steady = float(np.mean(speed[steady]))
    else:
        diameter = u_steady = math.nan
    return TurnMetrics(advance_m=advance, transfer_m=transfer, tactical_diameter_m=tactical,
                       steady_turning_diameter_m=diameter, steady_speed_m_s=u_steady,
                       time_to_90deg_s=t90 - execute_s if w90 else math.nan,
                       time_to_180deg_s=t180 - execute_s if w180 else math.nan)


def speed_loss_pct(steady_speed: float, reference_speed: float) -> float:
    """100 (1 - U / U_ref): the loss of steady speed against a reference (open water)."""
    return 100.0 * (1.0 - steady_speed / reference_speed)


def zigzag_overshoots_deg(t, psi, rudder, check_deg: float) -> list[float]:
    """Overshoot angles of a zig-zag: after each rudder reversal (the rudder crossing zero
    as it swings to the other side), how far the heading goes beyond the check angle
    before it turns back. psi and rudder in radians; returns degrees, first one first."""
    t, psi, rudder = (np.asarray(a, float) for a in (t, psi, rudder))
    heading = np.degrees(psi - psi[0])
    sign = np.sign(rudder)
    flips = np.flatnonzero((sign[1:] != sign[:-1]) & (sign[1:] != 0) & (sign[:-1] != 0)) + 1
    overshoots = []
    for a, b in zip(flips, list(flips[1:]) + [len(t)]):
        # The heading keeps turning the old way for a while after the flip: its extreme in
        # that direction, beyond the check angle, is the overshoot.
        segment = heading[a:b]
        if len(segment) == 0:
            continue
        turning_up = heading[a] >= heading[a - 1]
        extreme = segment.max() if turning_up else segment.min()
        overshoots.append(float(abs(extreme) - check_deg))
    return overshoots


@dataclass(frozen=True)
class ZigZagMetrics:
    first_overshoot_deg: float
    second_overshoot_deg: float
    time_to_second_execute_s: float   # from the first execute (MSC/Circ.1053 "initial turning time")


def _first_at_or_beyond(t, values, level, start: int):
    """First time at or after sample `start` where `values` >= level (linear interpolation
    between samples), and the sample index there; (NaN, None) if never."""
    k = np.flatnonzero(values[start:] >= level)
    if len(k) == 0:
        return math.nan, None
    i = start + int(k[0])
    if i == 0 or values[i - 1] >= level:
        return float(t[i]), i
    f = (level - values[i - 1]) / (values[i] - values[i - 1])
    return float(t[i - 1] + f * (t[i] - t[i - 1])), i


def _overshoot(side_heading, a: int, b: int | None, check_deg: float) -> float:
    """How far `side_heading` (heading change, positive towards the side just checked)
    goes beyond the check angle between samples a and b: NaN unless it has turned back
    before b (its extreme is not the last sample looked at)."""
    segment = side_heading[a:b]
    if len(segment) < 2:
        return math.nan
    k = int(np.argmax(segment))
    if k == len(segment) - 1:
        return math.nan
    return float(segment[k] - check_deg)


def zigzag_metrics(t, heading_deg, execute_s: float, check_deg: float) -> ZigZagMetrics:
    """Zig-zag metrics (MSC.137(76) 4.2.3 and MSC/Circ.1053) from the heading history.

    Heading change from the heading at the first execute (`execute_s`), either way first.
    The second execute is where it first reaches the check angle (the rudder is reversed
    there), the third where it reaches the check angle on the other side, the fourth back
    on the first side. First overshoot: the largest heading change beyond the check angle
    between the second and third executes; second overshoot: the same on the other side
    between the third and the fourth executes (or the run's end). NaN where the run stops
    before the heading has turned back. Crossings interpolated linearly between samples.
    """
    t, heading = np.asarray(t, float), np.asarray(heading_deg, float)
    change = heading - float(np.interp(execute_s, t, heading))
    k0 = int(np.searchsorted(t, execute_s, side="left"))
    t2, i2 = _first_at_or_beyond(t, np.abs(change), check_deg, k0)
    if i2 is None:
        return ZigZagMetrics(math.nan, math.nan, math.nan)
    side = 1.0 if change[i2] > 0 else -1.0      # the first turn's direction
    _, i3 = _first_at_or_beyond(t, -side * change, check_deg, i2)
    _, i4 = (math.nan, None) if i3 is None else _first_at_or_beyond(t, side * change, check_deg, i3)
    first = _overshoot(side * change, i2, i3, check_deg)
    second = math.nan if i3 is None else _overshoot(-side * change, i3, i4, check_deg)
    return ZigZagMetrics(first, second, t2 - execute_s)


def imo_zigzag_limit_deg(check_deg: float, which: str, lpp_over_speed_s: float) -> float:
    """Largest overshoot MSC.137(76) 5.3.3.3 allows (deg), NaN where it sets none.

    `lpp_over_speed_s`: L/V at full scale (Lpp in m over the test speed in m/s).
    10/10 first overshoot: 10 deg if L/V < 10 s, 20 deg if L/V >= 30 s, 5 + (L/V)/2 between;
    10/10 second overshoot: 25 deg, 40 deg, 17.5 + 0.75 L/V between; 20/20 first: 25 deg.
    `which`: "first" or "second".
    """
    lv = lpp_over_speed_s
    if check_deg == 20.0 and which == "first":
        return 25.0
    if check_deg != 10.0 or not math.isfinite(lv):
        return math.nan
    low, high, slope, offset = (10.0, 20.0, 0.5, 5.0) if which == "first" else (25.0, 40.0, 0.75, 17.5)
    if lv < 10.0:
        return low
    if lv >= 30.0:
        return high
    return offset + slope * lv
