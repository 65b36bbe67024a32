"""Metrics that explain a turn in ice (issue 16 item 5), each over its named window, against
hand computations on synthetic runs: steady-turn ice yaw moment and lateral force, ice force
per hull zone, the track length in 60 s, heave sinkage and oscillation amplitude."""

from __future__ import annotations

import math

import numpy as np
import pytest

from solver.post.metrics import ZONES, case_metrics

from helpers import synthetic_runs as syn
from helpers import tracks

D, U = 37.239, 0.841


def _circle(steady_from_deg, dt=0.05, turn_deg=560.0, execute_s=13.0, **loads_after):
    """A starboard circle after a straight approach (as syn.circle_turn), with the given
    steady_from_deg and loads: before / after the execute, and after the steady start."""
    r = 0.5 * D
    omega = U / r
    t = np.arange(int(round((execute_s + math.radians(turn_deg) / omega) / dt)) + 1) * dt
    phi = np.clip(t - execute_s, 0.0, None) * omega
    x = np.where(t < execute_s, U * t, U * execute_s + r * np.sin(phi))
    y = np.where(t < execute_s, 0.0, -r * (1.0 - np.cos(phi)))
    t_steady = execute_s + math.radians(steady_from_deg) / omega
    loads = {name: np.where(t < execute_s, before, np.where(t < t_steady, turning, steady))
             for name, (before, turning, steady) in loads_after.items()}
    run = tracks.run_from_track(t, x, y, -np.degrees(phi), U, ice=tracks.FIELD_ICE, loads=loads,
                                execute_s=execute_s, steady_from_deg=steady_from_deg)
    return run, t_steady


@pytest.mark.parametrize("steady_from", [180.0, 360.0])
def test_steady_turn_ice_yaw_moment_and_lateral_force(steady_from):
    """Loads 100 before the execute, 50 in the turn's start, then -3 N m / 2 N from
    steady_from_deg of heading change: the steady means are exactly the last values; the
    existing ice_lateral_force_mean_N (execute to end) is the time-weighted mix."""
    run, t_steady = _circle(steady_from, ice_yaw_moment=(100.0, 50.0, -3.0), ice_force_y=(100.0, 50.0, 2.0))
    m = case_metrics(run, None)
    assert float(m.ice_yaw_moment_steady_mean_N_m) == pytest.approx(-3.0, abs=1e-12)
    assert float(m.ice_lateral_force_steady_mean_N) == pytest.approx(2.0, abs=1e-12)
    t = run.time.values
    n_turn, n_steady = np.sum((t >= 13.0) & (t < t_steady)), np.sum(t >= t_steady)
    mixed = (50 * n_turn + 2 * n_steady) / (n_turn + n_steady)
    assert float(m.ice_lateral_force_mean_N) == pytest.approx(mixed, rel=1e-12)
    assert "counter-clockwise" in m.ice_yaw_moment_steady_mean_N_m.attrs["long_name"]
    assert "to port" in m.ice_lateral_force_steady_mean_N.attrs["long_name"]


def test_steady_means_nan_short_of_the_steady_part():
    run, _ = _circle(360.0, turn_deg=300.0, ice_yaw_moment=(0.0, 1.0, 1.0))
    assert math.isnan(float(case_metrics(run, None).ice_yaw_moment_steady_mean_N_m))


def test_ice_force_per_zone_over_the_window():
    """Zone k: x force -(k + 1) N and y force 0.5 (k + 1) N after the execute, 1000 N
    before it (outside the window): the means are exactly those."""
    run = syn.circle_turn(dt=0.05, ice=tracks.FIELD_ICE)
    zone = np.full((run.sizes["time"], 6, 3), 1000.0)
    after = run.time.values >= 13.0
    for k in range(6):
        zone[after, k, 0] = -(k + 1.0)
        zone[after, k, 1] = 0.5 * (k + 1.0)
    run["ice_force_zone"] = (("time", "zone", "axis"), zone)
    m = case_metrics(run, None)
    assert ZONES == ("bow_port", "bow_starboard", "midship_port", "midship_starboard", "stern_port",
                     "stern_starboard")   # solver.simulate's order
    for k, zone_name in enumerate(ZONES):
        assert float(m[f"ice_force_x_{zone_name}_mean_N"]) == pytest.approx(-(k + 1.0), abs=1e-12)
        assert float(m[f"ice_force_y_{zone_name}_mean_N"]) == pytest.approx(0.5 * (k + 1.0), abs=1e-12)
    # labelled zones are read by their labels, whatever their order
    flipped = run.isel(zone=slice(None, None, -1)).assign_coords(zone=list(ZONES)[::-1])
    assert float(case_metrics(flipped, None).ice_force_x_bow_port_mean_N) == pytest.approx(-1.0, abs=1e-12)


def test_track_length_in_60_s():
    """Straight at 0.5 m/s: 30 m exactly. Circle at U: U x 60 s less the chord's shortfall,
    (U 60) (w dt)^2 / 24 at most. A run ending 59 s after the execute: NaN."""
    straight = case_metrics(tracks.straight_run(speed_m_s=0.5, duration_s=80.0, dt=0.1), None)
    assert float(straight.track_length_60s_m) == pytest.approx(30.0, rel=1e-12)
    dt = 0.05
    circle = case_metrics(syn.circle_turn(diameter_m=D, speed_m_s=U, dt=dt), None)
    omega = U / (0.5 * D)
    assert float(circle.track_length_60s_m) == pytest.approx(U * 60.0, abs=U * 60.0 * (omega * dt) ** 2 / 24)
    short = tracks.straight_run(speed_m_s=0.5, duration_s=72.0, dt=0.1)
    assert math.isnan(float(case_metrics(short, None).track_length_60s_m))
    tow = case_metrics(syn.tow(), None)
    assert math.isnan(float(tow.track_length_60s_m))   # no rudder execute


def test_heave_sinkage_and_oscillation_amplitude():
    """Heave -4 mm + 3 mm sin(2 pi (t - 13) / 7) over ten whole periods after the execute
    (7001 samples, every 0.01 s; 0.1 m before it, outside the window): sinkage 4 mm (the
    sine sums to 0); sqrt(2) std = 3 mm sqrt(7000 / 7001) (sum of sin^2 over whole periods
    = 7000 / 2)."""
    t = np.arange(8301) * 0.01
    heave = np.where(t < 13.0 - 1e-9, 0.1, -0.004 + 0.003 * np.sin(2 * math.pi * (t - 13.0) / 7.0))
    run = tracks.run_from_track(t, 0.5 * t, 0 * t, 0 * t, 0.5, loads={"heave": heave})
    m = case_metrics(run, None)
    assert float(m.heave_mean_sinkage_m) == pytest.approx(0.004, rel=1e-9)
    assert float(m.heave_oscillation_amplitude_m) == pytest.approx(0.003 * math.sqrt(7000 / 7001), rel=1e-9)
    assert float(m.heave_amplitude_m) == pytest.approx(0.003, rel=1e-9)   # half the range, kept
