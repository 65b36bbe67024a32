"""Mesh hydrostatics against a box hull's closed forms, and user meshes from STL and OBJ."""

import struct

import numpy as np
import pytest
from conftest import box_mesh, prism_mesh

from solver.ship.hydrostatics import hydrostatics
from solver.ship.mesh_io import read_mesh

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


def write_stl_binary(path, v, t):
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(t)))
        for tri in t:
            f.write(struct.pack("<3f", 0, 0, 0) + v[tri].astype("<f4").tobytes() + b"\0\0")


def write_stl_ascii(path, v, t):
    lines = ["solid hull"]
    for tri in t:
        lines += ["facet normal 0 0 0", "outer loop"]
        lines += [f"vertex {x:.9g} {y:.9g} {z:.9g}" for x, y, z in v[tri]]
        lines += ["endloop", "endfacet"]
    path.write_text("\n".join(lines + ["endsolid hull"]))


def write_obj(path, v, t):
    path.write_text("\n".join([f"v {x} {y} {z}" for x, y, z in v] +
                              [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in t]))


@pytest.mark.parametrize("writer,suffix", [(write_stl_binary, ".stl"), (write_stl_ascii, ".stl"),
                                           (write_obj, ".obj")])
def test_user_mesh_loads_and_gives_its_own_volume(tmp_path, writer, suffix):
    # A hexagonal prism: its own volume, not the reference ship's.
    ang = np.linspace(0, 2 * np.pi, 7)[:-1]
    v, t = prism_mesh(np.column_stack([2 * np.cos(ang), 0.5 * np.sin(ang)]), 0.0, 1.0)
    path = tmp_path / f"hull{suffix}"
    writer(path, v, t)
    vertices, triangles = read_mesh(path)
    area = 0.5 * abs(np.sum(2 * np.cos(ang) * np.roll(0.5 * np.sin(ang), -1)
                            - np.roll(2 * np.cos(ang), -1) * 0.5 * np.sin(ang)))
    assert len(vertices) == 12 and len(triangles) == len(t)
    assert hydrostatics(vertices, triangles, 0.4).volume_m3 == pytest.approx(area * 0.4, rel=1e-6)


def test_unreadable_meshes_are_named(tmp_path):
    from solver.errors import CaseError
    with pytest.raises(CaseError, match="ship.hull_mesh: .*no such file"):
        read_mesh(tmp_path / "none.stl")
    (tmp_path / "hull.ply").write_text("ply")
    with pytest.raises(CaseError, match="allowed: .stl, .obj"):
        read_mesh(tmp_path / "hull.ply")
