"""Mesh hydrostatics against a box hull's closed forms (user mesh files: test_hull_mesh.py)."""

import pytest

from solver.ship.hydrostatics import hydrostatics

from helpers.meshes import box_mesh, prism_mesh

L, B, D, T = 7.0, 1.2, 0.8, 0.45


def test_box_hull_hydrostatics_are_exact():
    v, t = box_mesh((0.0, -B / 2, 0.0), (L, B / 2, D))
    h = hydrostatics(v, t, T)
    assert h.volume_m3 == pytest.approx(L * B * T, rel=1e-12)
    assert h.waterplane_area_m2 == pytest.approx(L * B, rel=1e-12)
    assert h.centre_of_buoyancy_m == pytest.approx((L / 2, 0.0, T / 2), abs=1e-12)
    assert h.centre_of_flotation_x_m == pytest.approx(L / 2, rel=1e-12)
    assert h.waterplane_inertia_transverse_m4 == pytest.approx(L * B ** 3 / 12, rel=1e-12)
    assert h.waterplane_inertia_longitudinal_m4 == pytest.approx(B * L ** 3 / 12, rel=1e-12)
    assert h.bm_transverse_m == pytest.approx(B ** 2 / (12 * T), rel=1e-12)
    assert h.wetted_surface_m2 == pytest.approx(L * B + 2 * L * T + 2 * B * T, rel=1e-12)
    assert h.gm_transverse_m(0.441) == pytest.approx(T / 2 + B ** 2 / (12 * T) - 0.441, rel=1e-12)


def test_wedge_prism_volume_is_exact_at_any_waterline():
    # A triangular prism (wedge) standing on its end: V = area * T at any draught.
    v, t = prism_mesh([[0.0, 0.0], [2.0, -0.5], [2.0, 0.5]], 0.0, 1.0)
    for draught in (0.1, 0.37, 0.9):
        assert hydrostatics(v, t, draught).volume_m3 == pytest.approx(1.0 * draught, rel=1e-12)
