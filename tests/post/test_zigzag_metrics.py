"""Zig-zag metrics (IMO MSC.137(76), MSC/Circ.1053): overshoots and the time to the second
execute, exact on piecewise-linear heading histories; the 5.3.3.3 criteria at their
boundaries; metrics.nc's zig-zag and turning metrics each NaN for the other manoeuvre."""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver.manoeuvre_metrics import imo_zigzag_limit_deg, zigzag_metrics
from solver.post.metrics import case_metrics

from helpers import synthetic_runs as syn
from helpers import tracks

# heading (deg, + to port) at its knots: 0 until the execute at 13 s, to starboard at 1 deg/s
# to -23 (first overshoot 13 deg past the 10 deg check), to port at 2 deg/s to +15 (second
# overshoot 5 deg), back at 1.5 deg/s to -20.
KNOTS_T = [0.0, 13.0, 36.0, 55.0, 78.333333333333]
KNOTS_H = [0.0, 0.0, -23.0, 15.0, -20.0]


def heading_history(dt=0.07, end=KNOTS_T[-1], sign=1.0):
    t = np.union1d(np.arange(0.0, end, dt), [k for k in KNOTS_T if k <= end])
    return t, sign * np.interp(t, KNOTS_T, KNOTS_H)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_piecewise_linear_heading_exact(sign):
    """Second execute at 13 + 10 s; overshoots 13 and 5 deg; either first direction."""
    t, h = heading_history(sign=sign)
    zz = zigzag_metrics(t, h, 13.0, 10.0)
    assert zz.first_overshoot_deg == pytest.approx(13.0, abs=1e-12)
    assert zz.second_overshoot_deg == pytest.approx(5.0, abs=1e-12)
    assert zz.time_to_second_execute_s == pytest.approx(10.0, abs=1e-9)


def test_sinusoidal_heading():
    """h = -A sin(w (t - 13)), A 14 deg, period 25 s: overshoots A - 10 deg; the second
    execute at asin(10 / A) / w; sampled every 1 ms: extremes within A (w dt)^2 / 8, the
    crossing (linear interpolation) within |h''| dt^2 / (8 |h'|) there."""
    a, w, dt = 14.0, 2 * math.pi / 25.0, 1e-3
    t = np.arange(0.0, 80.0, dt)
    h = np.where(t < 13.0, 0.0, -a * np.sin(w * (t - 13.0)))
    zz = zigzag_metrics(t, h, 13.0, 10.0)
    tol = a * (w * dt) ** 2 / 8
    assert zz.first_overshoot_deg == pytest.approx(4.0, abs=tol)
    assert zz.second_overshoot_deg == pytest.approx(4.0, abs=tol)
    t2 = math.asin(10 / a) / w
    tol_t = 10 * w**2 * dt**2 / (8 * a * w * math.cos(w * t2))
    assert zz.time_to_second_execute_s == pytest.approx(t2, abs=tol_t)


def test_run_ending_before_the_heading_turns_back():
    """Stopped at 50 s, while the heading still swings to port: second overshoot unknown."""
    t, h = heading_history(end=50.0)
    zz = zigzag_metrics(t, h, 13.0, 10.0)
    assert zz.first_overshoot_deg == pytest.approx(13.0, abs=1e-12)
    assert math.isnan(zz.second_overshoot_deg)
    t, h = heading_history(end=20.0)     # not yet at the check angle
    assert all(math.isnan(v) for v in vars(zigzag_metrics(t, h, 13.0, 10.0)).values())


@pytest.mark.parametrize("which,lv,limit", [
    ("first", 0.0, 10.0), ("first", 9.999, 10.0), ("first", 10.0, 10.0), ("first", 20.0, 15.0),
    ("first", 29.999, 5 + 0.5 * 29.999), ("first", 30.0, 20.0), ("first", 100.0, 20.0),
    ("second", 9.999, 25.0), ("second", 10.0, 25.0), ("second", 20.0, 32.5),
    ("second", 29.999, 17.5 + 0.75 * 29.999), ("second", 30.0, 40.0), ("second", 60.0, 40.0),
])
def test_imo_10_10_limits_at_the_boundaries(which, lv, limit):
    """MSC.137(76) 5.3.3.3.1-2 (continuous at L/V = 10 and 30 s)."""
    assert imo_zigzag_limit_deg(10.0, which, lv) == pytest.approx(limit, abs=1e-12)


def test_imo_20_20_and_other_zigzags():
    assert imo_zigzag_limit_deg(20.0, "first", 5.0) == 25.0 == imo_zigzag_limit_deg(20.0, "first", 50.0)
    assert math.isnan(imo_zigzag_limit_deg(20.0, "second", 20.0))    # no criterion
    assert math.isnan(imo_zigzag_limit_deg(15.0, "first", 20.0))     # a 15/15: not assessed


def _zigzag_run(angle, speed, **kw):
    t, h = heading_history(**kw)
    x = np.cumsum(np.r_[0.0, np.diff(t)] * speed * np.cos(np.radians(h)))
    y = np.cumsum(np.r_[0.0, np.diff(t)] * speed * np.sin(np.radians(h)))
    return tracks.run_from_track(t, x, y, h, speed, zigzag_deg=angle)


def test_metrics_nc_of_a_zigzag():
    """10/10 with L/V 20 s at full scale (V from the approach speed): limits 15 and 32.5 deg,
    so 13 and 5 deg pass; at L/V 10 s the first (limit 10 deg) fails. Turning metrics NaN."""
    lam = syn.SCALE
    speed = syn.LPP * lam / (20.0 * math.sqrt(lam))
    m = case_metrics(_zigzag_run(10.0, speed), None)
    assert float(m.zigzag_first_overshoot_deg) == pytest.approx(13.0, abs=1e-12)
    assert float(m.zigzag_second_overshoot_deg) == pytest.approx(5.0, abs=1e-12)
    assert float(m.zigzag_time_to_second_execute_s) == pytest.approx(10.0, abs=1e-9)
    flags = (m.imo_zigzag_10_first_overshoot_ok, m.imo_zigzag_10_second_overshoot_ok,
             m.imo_zigzag_20_first_overshoot_ok)
    assert [int(f) for f in flags] == [1, 1, -1] and all(f.dtype == np.int8 for f in flags)
    assert m.imo_zigzag_10_first_overshoot_ok.attrs["limit_deg"] == pytest.approx(15.0, rel=1e-12)
    assert m.imo_zigzag_10_first_overshoot_ok.attrs["lpp_over_speed_full_scale_s"] == pytest.approx(20.0)
    for name in ("tactical_diameter_m", "advance_m", "steady_speed_m_s", "speed_loss_pct",
                 "ice_yaw_moment_steady_mean_N_m", "ice_lateral_force_steady_mean_N"):
        assert math.isnan(float(m[name])), name
    assert int(m.imo_tactical_diameter_ok) == -1 and int(m.imo_advance_ok) == -1
    assert math.isfinite(float(m.track_length_60s_m))
    slow = case_metrics(_zigzag_run(10.0, speed * 2.0), None)    # L/V 10 s
    assert int(slow.imo_zigzag_10_first_overshoot_ok) == 0
    assert int(slow.imo_zigzag_10_second_overshoot_ok) == 1      # 5 <= 25 deg


def test_20_20_and_15_15_flags():
    # as a 20/20: to -23 deg (3 past the check), then only +15: no third execute
    twenty = case_metrics(_zigzag_run(20.0, 1.0), None)
    assert float(twenty.zigzag_first_overshoot_deg) == pytest.approx(3.0, abs=1e-12)
    assert float(twenty.zigzag_time_to_second_execute_s) == pytest.approx(20.0, abs=1e-9)
    assert math.isnan(float(twenty.zigzag_second_overshoot_deg))
    assert int(twenty.imo_zigzag_20_first_overshoot_ok) == 1
    t, h = heading_history()
    run = tracks.run_from_track(t, t, 0 * t, 2.0 * h, 1.0, zigzag_deg=20.0)   # -46, +30 deg
    m = case_metrics(run, None)
    assert float(m.zigzag_first_overshoot_deg) == pytest.approx(26.0, abs=1e-12)
    assert int(m.imo_zigzag_20_first_overshoot_ok) == 0                 # 26 > 25 deg
    assert int(m.imo_zigzag_10_first_overshoot_ok) == -1
    m15 = case_metrics(tracks.run_from_track(t, t, 0 * t, 1.5 * h, 1.0, zigzag_deg=15.0), None)
    assert float(m15.zigzag_first_overshoot_deg) == pytest.approx(19.5, abs=1e-12)
    assert [int(m15[f]) for f in ("imo_zigzag_10_first_overshoot_ok", "imo_zigzag_10_second_overshoot_ok",
                                  "imo_zigzag_20_first_overshoot_ok")] == [-1, -1, -1]


def test_turn_has_no_zigzag_metrics():
    m = case_metrics(syn.circle_turn(dt=0.05), None)
    for name in ("zigzag_first_overshoot_deg", "zigzag_second_overshoot_deg",
                 "zigzag_time_to_second_execute_s"):
        assert math.isnan(float(m[name])), name
    assert int(m.imo_zigzag_10_first_overshoot_ok) == -1
    assert math.isfinite(float(m.tactical_diameter_m))
