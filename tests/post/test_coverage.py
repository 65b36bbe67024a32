"""metrics.nc `ice_coverage_share`: the share of the manoeuvre's samples with the whole hull
waterline in ice, 2 beams inside the region's edges (tow in a channel: 2 beams of ice ahead
of the bow). Checked in closed form on straight tracks that leave the region at a known
time, and against shapely (an independent geometry) on quick-study-like circle turns."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from solver.post.coverage import COVERAGE_MARGIN_BEAMS, hull_points_earth, inside_with_margin
from solver.post.metrics import case_metrics

from helpers import synthetic_runs as syn
from helpers import tracks

B, HALF_L = syn.BEAM, 0.5 * syn.LPP
MARGIN = 2 * B
D, U = 37.239, 0.841     # the quick study's 35 deg open-water turn


def _share(run, ice):
    m = case_metrics(run, None, ice=ice)
    return float(m.ice_coverage_share), m.ice_coverage_share.attrs


def test_margin_is_two_beams():
    assert COVERAGE_MARGIN_BEAMS == 2.0


def test_straight_track_leaving_the_field_at_a_known_time():
    """Along +x at 0.5 m/s, sampled every 0.1 s; the bow (x0 + Lpp/2) reaches the field's
    x_max minus 2 B at t = 33.05 s. Window: execute (13 s) to the run's end (53 s; a straight
    run never turns 360 deg): 401 samples, of which 13.0 ... 33.0 s (201) are covered."""
    t_exit, speed = 33.05, 0.5
    x_max = speed * t_exit + HALF_L + MARGIN
    ice = tracks.field_ice((-10.0, x_max), (-10.0, 10.0))
    run = tracks.straight_run(speed_m_s=speed, duration_s=53.0, dt=0.1, ice=ice)
    share, attrs = _share(run, tracks.rectangle_ice(tracks.case_of(run), (-10.0, x_max), (-10.0, 10.0)))
    assert share == pytest.approx(201 / 401, abs=1e-15)
    assert attrs["n_samples"] == 401
    assert (attrs["window_start_s"], attrs["window_end_s"]) == (13.0, pytest.approx(53.0))
    assert attrs["margin_m"] == pytest.approx(2 * B, rel=1e-15) and attrs["margin_beams"] == 2.0
    # 10.0 m longer (the 20 s left at 0.5 m/s) it holds the whole run; 9.9 m, all but 1 sample
    for extra, covered in ((10.0, 401), (9.95, 400)):
        longer = tracks.field_ice((-10.0, x_max + extra), (-10.0, 10.0))
        run = tracks.straight_run(speed_m_s=speed, duration_s=53.0, dt=0.1, ice=longer)
        field = tracks.rectangle_ice(tracks.case_of(run), (-10.0, x_max + extra), (-10.0, 10.0))
        assert _share(run, field)[0] == pytest.approx(covered / 401, abs=1e-15)


def test_sides_need_two_beams_too():
    """A field whose side is 2 B minus 1 mm from the hull's widest point (B/2): never covered."""
    y_edge = 0.5 * B + MARGIN - 1e-3
    ice = tracks.field_ice((-10.0, 100.0), (-y_edge, y_edge))
    run = tracks.straight_run(ice=ice)
    assert _share(run, tracks.rectangle_ice(tracks.case_of(run), (-10.0, 100.0), (-y_edge, y_edge)))[0] == 0.0


def _shapely_share(run, region_xy, start, end):
    """Independent: shapely's polygon, the points inside it at least 2 B from its boundary."""
    poly = shapely.Polygon(region_xy)
    t = run.time.values
    window = (t >= start - 1e-9) & (t <= end + 1e-9)
    pts = hull_points_earth(run)[window]
    inside = shapely.contains_xy(poly, pts[..., 0], pts[..., 1])
    far = shapely.distance(poly.exterior, shapely.points(pts[..., 0], pts[..., 1])) >= MARGIN
    return float((inside & far).all(axis=-1).mean())


@pytest.mark.parametrize("x_max,covers", [(45.0, True), (31.0, False)])
def test_quick_study_like_turns_one_covered_one_not(x_max, covers):
    """The quick study's turn (D 37.2 m at 0.84 m/s, execute at 13 s, from x 10.9 m) in a
    field x -12 ... 45 m, y -42 ... 6 m is covered to 360 deg (x from -7.7 - 0.55 - 2.2 to
    29.5 + 0.55 + 2.2 m; the paper's R field, x from -6 m, is not); with x_max cut to 31 m
    the hull comes within 2 B of the edge near 90 deg. Share against shapely to one sample."""
    x_range, y_range = (-12.0, x_max), (-42.0, 6.0)
    ice = tracks.field_ice(x_range, y_range)
    run = syn.circle_turn("R", diameter_m=D, speed_m_s=U, dt=0.05, ice=ice, turn_deg=400.0)
    share, attrs = _share(run, tracks.rectangle_ice(tracks.case_of(run), x_range, y_range))
    omega = U / (0.5 * D)
    assert attrs["window_end_s"] == pytest.approx(13.0 + 2 * math.pi / omega, abs=1e-9)
    region = [(x_range[0], y_range[0]), (x_max, y_range[0]), (x_max, y_range[1]), (x_range[0], y_range[1])]
    expected = _shapely_share(run, region, 13.0, attrs["window_end_s"])
    assert share == pytest.approx(expected, abs=1.0 / attrs["n_samples"])
    assert (share == 1.0) is covers and share > 0.5


def test_non_convex_region_against_shapely():
    """An L-shaped region (the reflex corner erodes to an arc): 20 000 random points."""
    region = np.array([(0, 0), (30, 0), (30, 10), (12, 10), (12, 25), (0, 25), (0, 0)], float)
    pts = np.random.default_rng(3).uniform((-2, -2), (32, 27), (20000, 2))
    ours = inside_with_margin(pts, region, MARGIN)
    poly = shapely.Polygon(region)
    theirs = shapely.contains_xy(poly, pts[:, 0], pts[:, 1]) & (
        shapely.distance(poly.exterior, shapely.points(pts)) >= MARGIN)
    assert ours.sum() > 5000 and np.array_equal(ours, theirs)


def test_tow_in_a_channel_needs_ice_ahead_of_the_bow_only():
    """V1-like tow at 0.474 m/s, window 10-40 s: the channel (narrower than the hull, its
    width not checked) ends 2 B beyond the bow at t = 25.055 s: 1506 of 3001 samples."""
    speed, t_exit, start_x = 0.474, 25.055, 4.0
    length = speed * t_exit + HALF_L + MARGIN - start_x
    ice = {**tracks.FIELD_ICE, "region": {"kind": "channel", "width_m": 0.5, "length_m": length,
                                          "start_x_m": start_x}}
    run = syn.tow(speed_m_s=speed, duration_s=40.0, dt=0.01, averaging_start_s=10.0, ice=ice)
    field = tracks.rectangle_ice(tracks.case_of(run), (start_x, start_x + length), (-0.25, 0.25))
    share, attrs = _share(run, field)
    assert share == pytest.approx(1506 / 3001, abs=1e-15)
    assert (attrs["window_start_s"], attrs["window_end_s"]) == (10.0, 40.0)
    assert "ahead of the bow" in attrs["test"]


def test_open_water_is_nan():
    run = syn.circle_turn("OW", diameter_m=D, speed_m_s=U, dt=0.05)
    assert math.isnan(_share(run, None)[0])
    # an (empty) ice.nc given for an open-water case changes nothing
    assert math.isnan(_share(run, syn.ice_field())[0])
