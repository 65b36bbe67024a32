"""IMO manoeuvre metrics, exact on synthetic trajectories."""

import math

import numpy as np
import pytest

from solver.manoeuvre_metrics import speed_loss_pct, turning_metrics, zigzag_overshoots_deg

U, R, T_EXEC = 1.2, 18.0, 13.0


def circle_track(sign=-1.0, n=200001, turns=1.5):
    """Straight along +x until T_EXEC, then a circle of radius R (sign -1: to starboard)."""
    # samples on both sides of the execute, one of them at it (where the path kinks)
    t = np.concatenate([np.linspace(0.0, T_EXEC, 1000, endpoint=False),
                        np.linspace(T_EXEC, T_EXEC + turns * 2 * math.pi * R / U, n)])
    s = np.clip(t - T_EXEC, 0.0, None) * U
    phi = s / R
    x = np.where(t < T_EXEC, U * t, U * T_EXEC + R * np.sin(phi))
    y = np.where(t < T_EXEC, 0.0, sign * R * (1.0 - np.cos(phi)))
    psi = sign * phi
    return t, x, y, psi, np.full_like(t, U)


@pytest.mark.parametrize("sign", [-1.0, 1.0])
def test_circle_gives_exact_turning_metrics_both_ways(sign):
    m = turning_metrics(*circle_track(sign), execute_s=T_EXEC)
    assert m.advance_m == pytest.approx(R, rel=1e-6)
    assert m.transfer_m == pytest.approx(R, rel=1e-6)
    assert m.tactical_diameter_m == pytest.approx(2 * R, rel=1e-6)
    assert m.steady_turning_diameter_m == pytest.approx(2 * R, rel=1e-6)
    assert m.steady_speed_m_s == pytest.approx(U)
    assert m.time_to_90deg_s == pytest.approx(0.5 * math.pi * R / U, rel=1e-6)
    assert m.time_to_180deg_s == pytest.approx(math.pi * R / U, rel=1e-6)


def test_straight_line_never_turns():
    t = np.linspace(0, 100, 1001)
    m = turning_metrics(t, U * t, np.zeros_like(t), np.zeros_like(t), np.full_like(t, U), 13.0)
    assert math.isnan(m.advance_m) and math.isnan(m.tactical_diameter_m)
    assert math.isnan(m.time_to_90deg_s)


def test_speed_loss():
    assert speed_loss_pct(0.841, 1.22) == pytest.approx(31.0656, rel=1e-4)


def test_zigzag_overshoot_of_a_sinusoidal_heading():
    """Heading -A sin(w t), A = 14 deg, 10/10 logic: every overshoot is 4 deg."""
    t = np.linspace(0, 100, 400001)
    a, check = 14.0, 10.0
    heading = -a * np.sin(2 * math.pi * t / 25.0)
    rudder = np.empty_like(t)
    side = 1.0
    for k, h in enumerate(heading):
        if side > 0 and h <= -check:
            side = -1.0
        elif side < 0 and h >= check:
            side = 1.0
        rudder[k] = side
    over = zigzag_overshoots_deg(t, np.radians(heading), np.radians(10.0) * rudder, check)
    assert len(over) >= 6
    assert over == pytest.approx([4.0] * len(over), abs=1e-3)
