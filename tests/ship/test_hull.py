"""The parametric hull: closed, outward, with the study's displacement, and hydrostatics
that agree with an independent integration of its own half-breadth function."""

import numpy as np
import pytest

from solver.dem import mesh_volume
from solver.ship.hull import HullForm


@pytest.fixture(scope="module")
def hull():
    return HullForm().solve_displacement()


def test_hull_is_closed_outward_and_displaces_the_study_volume(hull):
    v, t = hull.mesh()
    hs = hull.hydrostatics()
    assert mesh_volume(v, t) > hs.volume_m3 > 0          # the part above T adds volume
    assert hs.volume_m3 == pytest.approx(3.222, rel=0.02)
    # Every edge is shared by exactly two triangles (closed, manifold).
    edges = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)
    # ... once in each direction (consistently oriented).
    directed = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    _, counts = np.unique(directed, axis=0, return_counts=True)
    assert np.all(counts == 1)


def test_hydrostatics_agree_with_integrating_the_half_breadth(hull):
    hs = hull.hydrostatics()
    xs = np.linspace(hull.x_aft, hull.lpp_m, 3001)
    zs = np.linspace(0.0, hull.draught_m, 3001)
    X, Z = np.meshgrid(xs, zs)
    Y = hull.half_breadth(X, Z)
    area_x = np.trapezoid(2 * Y, zs, axis=0)                 # section areas
    volume = np.trapezoid(area_x, xs)
    lcb = np.trapezoid(area_x * xs, xs) / volume
    y_wl = hull.half_breadth(xs, np.full_like(xs, hull.draught_m))
    awp = np.trapezoid(2 * y_wl, xs)
    i_t = np.trapezoid(2 * y_wl ** 3 / 3, xs)
    assert hs.volume_m3 == pytest.approx(volume, rel=0.005)
    assert hs.centre_of_buoyancy_m[0] == pytest.approx(lcb, abs=0.01)
    assert hs.waterplane_area_m2 == pytest.approx(awp, rel=0.005)
    assert hs.waterplane_inertia_transverse_m4 == pytest.approx(i_t, rel=0.01)


def test_reported_form_figures(hull):
    """Block coefficient about 0.85 on Lwl; wetted surface compared with the study's."""
    hs = hull.hydrostatics()
    cb = hs.volume_m3 / (hull.lwl_m * hull.beam_m * hull.draught_m)
    assert cb == pytest.approx(0.85, abs=0.01)
    assert hs.wetted_surface_m2 == pytest.approx(13.806, rel=0.02)
    assert abs(hs.gm_transverse_m(0.441)) < 0.05   # small, as the study's KG implies


def test_a_waterline_angle_finer_than_a_straight_bow_is_refused():
    """q = 1 (a straight waterline from the stem to B/2) is the finest bow of this family:
    atan((B/2) / L_bow) = 25.7 deg for the reference ship. Below it the angle is an error
    naming the parameter and its range, not quietly taken as 25.7 deg."""
    from solver.errors import CaseError
    fine = HullForm(waterline_angle_deg=25.8)
    assert fine.bow_exponent() == pytest.approx(1.0, abs=0.02)
    with pytest.raises(CaseError, match=r"ship.waterline_angle_deg: .*allowed 25.7 to 60 deg"):
        HullForm(waterline_angle_deg=20.0).bow_exponent()
