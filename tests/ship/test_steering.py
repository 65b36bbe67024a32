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
