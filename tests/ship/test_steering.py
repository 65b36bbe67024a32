"""Steering schedules: the study's rudder ramp and the zig-zag's reversals."""

import numpy as np
import pytest

from solver.ship.steering import ZigZag, turning_rudder_deg


def test_turn_ramps_at_the_gear_rate_from_13_s_and_holds():
    t = np.array([0.0, 13.0, 14.0, 15.0, 17.0, 18.0, 100.0])
    assert turning_rudder_deg(t, target_deg=35.0) == pytest.approx([0, 0, 7, 14, 28, 35, 35])
    assert turning_rudder_deg(30.0, target_deg=15.0) == 15.0
    assert turning_rudder_deg(30.0, target_deg=-25.0) == -25.0


def test_zigzag_reverses_at_the_check_angles():
    zz = ZigZag(rudder_deg=10.0, check_deg=10.0, rate_deg_s=5.0)
    dt = 0.1
    # a heading that follows the rudder like a first-order ship: d(heading)/dt = -0.5 * rudder
    heading, orders = 0.0, []
    for k in range(2000):
        rudder = zz.step(k * dt, heading, dt)
        heading += -0.5 * rudder * dt
        orders.append(zz.order_deg)
    flips = np.flatnonzero(np.diff(np.sign(orders)) != 0)
    assert len(flips) >= 4
    assert abs(zz.angle_deg) <= 10.0 + 1e-12
    rudder_path = []
    zz2 = ZigZag(rudder_deg=10.0, check_deg=10.0, rate_deg_s=5.0)
    for k in range(40):
        rudder_path.append(zz2.step(k * dt, 0.0, dt))
    assert np.diff(rudder_path).max() <= 5.0 * dt + 1e-12   # the gear's rate


def test_zigzag_is_complete_once_the_second_overshoot_is_known():
    """A Nomoto ship (T r' + r = -K rudder) overshoots; the zig-zag is complete the first step
    the heading is back 0.5 deg from its extreme after the third execute, not before."""
    zz = ZigZag(rudder_deg=10.0, check_deg=10.0, rate_deg_s=5.0)
    dt, gain, lag = 0.05, 0.5, 8.0
    heading = rate = 0.0
    history, done_at = [], None
    for k in range(20000):
        rudder = zz.step(k * dt, heading, dt)
        history.append((zz.executes, heading))
        if zz.complete:
            done_at = k
            break
        rate += dt * (-gain * rudder - rate) / lag
        heading += dt * rate
    assert done_at is not None
    after_third = np.array([h for n, h in history if n == 3])
    peak = after_third.max()
    assert peak > 10.0                                     # it overshot the +10 deg check
    assert peak - after_third[-1] >= ZigZag.TURNED_BACK_DEG
    assert peak - after_third[-2] < ZigZag.TURNED_BACK_DEG  # the step before: not yet back
