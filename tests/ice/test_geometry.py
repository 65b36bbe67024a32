"""Floe shapes and overlap tests against analytic areas and shapely's exact geometry."""

import math

import numpy as np
import pytest
import shapely

from solver.ice.overlap import polygons_overlap, regular_polygons_overlap
from solver.ice.shapes import regular_shape


@pytest.mark.parametrize("kind,n,side", [("square", None, 0.4), ("triangle", None, 0.3),
                                         ("polygon", 6, 0.2), ("polygon", 5, 0.25)])
def test_polygon_area_and_side_match_the_outline(kind, n, side):
    shape = regular_shape(kind, n, side_m=side)
    poly = shapely.Polygon(shape.outline(1.0, -2.0, 0.3))
    assert poly.area == pytest.approx(shape.area_m2, rel=1e-12)
    edges = np.diff(np.vstack([poly.exterior.coords]), axis=0)
    assert np.hypot(*edges.T) == pytest.approx(np.full(len(edges), side), rel=1e-12)
    # Known closed forms: square a^2, triangle sqrt(3)/4 a^2, hexagon 3 sqrt(3)/2 a^2.
    expected = {"square": side ** 2, "triangle": math.sqrt(3) / 4 * side ** 2}.get(
        kind, 3 * math.sqrt(3) / 2 * side ** 2 if n == 6 else poly.area)
    assert shape.area_m2 == pytest.approx(expected, rel=1e-12)


def test_sizes_round_trip_between_side_area_and_diameter():
    sq = regular_shape("square", area_m2=0.042)
    assert sq.side_m == pytest.approx(math.sqrt(0.042), rel=1e-12)
    circle = regular_shape("circle", diameter_m=0.2314)
    assert circle.area_m2 == pytest.approx(math.pi * 0.1157 ** 2, rel=1e-12)
    assert regular_shape("circle", area_m2=circle.area_m2).circumradius_m == pytest.approx(0.1157)
    tri = regular_shape("triangle", area_m2=0.042)
    assert regular_shape("triangle", side_m=tri.side_m).area_m2 == pytest.approx(0.042, rel=1e-12)


def test_orientation_zero_puts_an_edge_normal_on_plus_x():
    sq = regular_shape("square", side_m=1.0).outline(0.0, 0.0, 0.0)
    assert sq[:, 0].max() == pytest.approx(0.5) and np.sum(np.isclose(sq[:, 0], 0.5)) == 2
    tri = regular_shape("triangle", side_m=1.0)
    v = tri.outline(0.0, 0.0, 0.0)
    assert np.sum(np.isclose(v[:, 0], tri.inradius_m)) == 2  # a vertical edge at x = r_in


def test_circle_outline_is_inscribed():
    circle = regular_shape("circle", diameter_m=1.0)
    v = circle.outline(0.0, 0.0, 0.7)
    assert np.hypot(v[:, 0], v[:, 1]) == pytest.approx(np.full(len(v), 0.5), rel=1e-12)
    assert shapely.Polygon(v).area < circle.area_m2


@pytest.mark.parametrize("kind,n", [("triangle", None), ("square", None), ("polygon", 5),
                                    ("polygon", 6)])
def test_separating_axis_tests_agree_with_shapely(kind, n):
    """Closed-form and general SAT against shapely's distance on 20 000 random pairs."""
    shape = regular_shape(kind, n, side_m=1.0)
    rng = np.random.default_rng(7)
    m, r = 20000, shape.circumradius_m
    dx, dy = rng.uniform(-2.2 * r, 2.2 * r, (2, m))
    ta, tb = rng.uniform(-7, 7, (2, m))
    a, b = shape.outline(np.zeros(m), np.zeros(m), ta), shape.outline(dx, dy, tb)
    clearance = 0.01
    closed = regular_polygons_overlap(dx, dy, ta, tb, shape.n_sides, r, clearance)
    general = polygons_overlap(a, b, clearance)
    assert np.array_equal(closed, general)
    dist = shapely.distance(shapely.polygons(a), shapely.polygons(b))
    # SAT's gap is a lower bound of the distance: "apart" implies distance >= clearance,
    # and any pair that shapely finds overlapping is flagged.
    assert np.all(dist[~closed] >= clearance - 1e-12)
    assert np.all(closed[dist == 0.0])
    # Where the closest features are a vertex and an edge, the bound is exact.
    assert np.mean(closed == (dist < clearance)) > 0.99
