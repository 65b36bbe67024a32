"""Floe shapes and overlap tests against analytic areas and shapely's exact geometry."""

import math

import numpy as np
import pytest
import shapely

from solver.ice.injector import CLEARANCE_FRACTION, _densest_scale
from solver.ice.overlap import RegularPolygonPair, polygons_overlap, regular_polygons_overlap
from solver.ice.packing import FloeSet, lattice_sites, relax, shape_lattice
from solver.ice.regions import Rect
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


def test_math_trig_rounds_as_numpy():
    """RegularPolygonPair's exactness rests on math.cos/sin giving numpy's float64 results
    (both the C library's with the pinned numpy); a numpy with its own SIMD trig breaks it."""
    angles = np.random.default_rng(3).uniform(-4 * math.pi, 4 * math.pi, 200_000)
    as_list = angles.tolist()
    assert np.array_equal(np.cos(angles), [math.cos(a) for a in as_list])
    assert np.array_equal(np.sin(angles), [math.sin(a) for a in as_list])


def _touching_pairs(m, n_sides, r, clearance, rng):
    """Random pairs scaled to the last float distance where the closed form still flags
    them and the first where it does not, and one ulp either side of each."""
    ta, tb = rng.uniform(-7, 7, (2, m))
    phi = rng.uniform(0, 2 * math.pi, m)
    ux, uy = np.cos(phi), np.sin(phi)
    lo, hi = np.zeros(m), np.full(m, 2.5 * r)  # apart: an axis within 30 deg of the line
    for _ in range(80):  # bisect the centre distance on the overlap flag
        mid = 0.5 * (lo + hi)
        hit = regular_polygons_overlap(mid * ux, mid * uy, ta, tb, n_sides, r, clearance)
        lo, hi = np.where(hit, mid, lo), np.where(hit, hi, mid)
    dist = np.concatenate([lo, hi] + [np.nextafter(d, d + s) for d in (lo, hi) for s in (-1, 1)])
    k = len(dist) // m
    return dist * np.tile(ux, k), dist * np.tile(uy, k), np.tile(ta, k), np.tile(tb, k)


@pytest.mark.parametrize("n_sides", [3, 4, 5, 6, 7, 8])
def test_scalar_pair_test_is_the_closed_form_bit_for_bit(n_sides):
    """The packer's scalar twin makes the same decision as regular_polygons_overlap on
    random pairs and on pairs within an ulp of touching (where rounding decides)."""
    shape = regular_shape("polygon", n_sides, side_m=1.0)
    r, clearance = shape.circumradius_m, 1e-4 * shape.circumradius_m
    rng = np.random.default_rng(n_sides)
    m = 4000
    dx, dy = rng.uniform(-2.1 * r, 2.1 * r, (2, m))
    ta, tb = rng.uniform(-7, 7, (2, m))
    near = _touching_pairs(1000, n_sides, r, clearance, rng)
    dx, dy, ta, tb = (np.concatenate([a, b]) for a, b in zip((dx, dy, ta, tb), near))
    closed = regular_polygons_overlap(dx, dy, ta, tb, n_sides, r, clearance)
    pair = RegularPolygonPair(n_sides, r, clearance)
    scalar = [pair.overlap(x, y, a, pair.axes(a), b, pair.axes(b))
              for x, y, a, b in zip(dx.tolist(), dy.tolist(), ta.tolist(), tb.tolist())]
    assert np.array_equal(closed, scalar)
    assert 0.2 < closed.mean() < 0.8  # both decisions well represented


def _clear_of_all_by_brute_force(floes, x, y, theta, exclude):
    """The floe-floe part of FloeSet.admissible over every floe, vectorised, no cell grid."""
    shape, c, n = floes.shape, floes.clearance_m, floes.n
    others = np.arange(n) != exclude
    dx, dy = floes.x[:n][others] - x, floes.y[:n][others] - y
    d2 = dx * dx + dy * dy
    if (d2 < (2.0 * shape.inradius_m + c) ** 2).any():
        return False
    band = d2 < (2.0 * shape.circumradius_m + c) ** 2
    return not regular_polygons_overlap(dx[band], dy[band], theta, floes.theta[:n][others][band],
                                        shape.n_sides, shape.circumradius_m, c).any()


@pytest.mark.parametrize("kind,n,step_r", [("triangle", None, 0.1), ("square", None, 0.15),
                                           ("polygon", 6, 0.6)])
def test_admissible_is_the_brute_force_vectorised_test(kind, n, step_r):
    """FloeSet.admissible (cell grid, scalar pair test) decides as the vectorised closed form
    over all floes does, for trial moves (up to step_r R) in a dense lattice field."""
    shape = regular_shape(kind, n, side_m=0.3)
    region = Rect(0.0, 6.0, 0.0, 6.0)
    clearance = CLEARANCE_FRACTION * shape.circumradius_m
    floes = FloeSet(shape, region, None, clearance, 2000)
    lattice = shape_lattice(shape)
    scale = 1.1 * _densest_scale(lattice, clearance)
    for x, y, t in zip(*lattice_sites(floes, lattice, scale, 0.1, (0.05, 0.05))):
        floes.add(x, y, t)
    rng = np.random.default_rng(5)
    relax(floes, 2, 0.05 * lattice.neighbour_m, rng, floes.theta[: floes.n].copy(), 0.2)
    step = step_r * shape.circumradius_m
    moved = []
    for i in rng.integers(0, floes.n, 3000).tolist():
        x, y = floes.x[i] + rng.uniform(-step, step), floes.y[i] + rng.uniform(-step, step)
        t = floes.theta[i] + rng.uniform(-0.05, 0.05)
        if min(x, y, 6.0 - x, 6.0 - y) < 2.0 * shape.circumradius_m:
            continue  # the region checks are the same code in both
        moved.append(floes.admissible(x, y, t, exclude=i))
        assert moved[-1] == _clear_of_all_by_brute_force(floes, x, y, t, i)
        assert not floes.admissible(x, y, t)  # not excluded, the floe is in its own way
    assert 0.2 < np.mean(moved) < 0.8  # both decisions well represented


@pytest.mark.parametrize("kind,n,theta", [("triangle", None, 0.3), ("square", None, 0.7),
                                          ("polygon", 6, 0.0), ("polygon", 5, 1.1)])
def test_lattice_sites_near_the_patch_are_tested_as_every_site_would_be(kind, n, theta):
    """lattice_sites runs the exact overlap test only on the sites near the ice-free patch's
    box: it keeps the same sites as that test run on every site, at lattice offsets that
    put sites all around the patch, and none it keeps is closer to the patch than the
    clearance (shapely's distance)."""
    shape = regular_shape(kind, n, side_m=0.25)
    region = Rect(0.0, 5.0, 0.0, 4.0)
    patch = Rect(1.3, 2.9, 0.8, 2.1)
    clearance = CLEARANCE_FRACTION * shape.circumradius_m
    lattice = shape_lattice(shape)
    scale = _densest_scale(lattice, clearance)
    box = shapely.box(patch.x_min, patch.y_min, patch.x_max, patch.y_max)
    for offset in ((0.0, 0.0), (0.011, 0.037), (0.1234, 0.0567)):
        kept = lattice_sites(FloeSet(shape, region, patch, clearance, 1), lattice, scale, theta,
                             offset)
        x, y, t = lattice_sites(FloeSet(shape, region, None, clearance, 1), lattice, scale,
                                theta, offset)
        clear = ~polygons_overlap(shape.outline(x, y, t), patch.outline()[None], clearance)
        for got, want in zip(kept, (x[clear], y[clear], t[clear])):
            assert np.array_equal(got, want)
        assert min(shapely.Polygon(shape.outline(*site)).distance(box)
                   for site in zip(*kept)) >= clearance
        assert (~clear).sum() > 10                  # sites at the patch were tested
