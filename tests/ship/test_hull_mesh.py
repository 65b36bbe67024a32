"""A user's hull mesh: read from STL, OBJ and PLY to the parametric hull's volume, each broken
kind refused in one line naming its check, and resampled for the flow panels."""

import copy

import numpy as np
import pytest

from solver.config import load_study
from solver.errors import CaseError
from solver.flow.panels import submerged_panels
from solver.ship.build import (
    hull_mesh,
    panel_mesh,
    parametric_hull_surface,
    parametric_panel_count,
    ship_from_case,
)
from solver.ship.hydrostatics import hydrostatics
from solver.ship.mesh_io import read_mesh

from helpers.meshes import box_mesh, prism_mesh, write_obj, write_ply, write_stl_ascii, write_stl_binary

L, B, D, T = 7.0, 1.2, 0.8, 0.45


@pytest.fixture(scope="module")
def quick():
    return load_study("configs/quick.yaml")


@pytest.fixture(scope="module")
def hull_surface(quick):
    return parametric_hull_surface(quick.cases["rudder-35deg"])


def with_mesh(case: dict, path, **ship) -> dict:
    case = copy.deepcopy(case)
    case["ship"].update(hull_mesh=str(path), **ship)
    return case


def refused(path, check: str) -> str:
    """read_mesh's one-line CaseError on ship.hull_mesh that names `check`."""
    with pytest.raises(CaseError, match=check) as err:
        read_mesh(path)
    message = str(err.value)
    assert err.value.path == "ship.hull_mesh" and str(path) in message and "\n" not in message
    return message


@pytest.mark.parametrize("writer,suffix", [(write_stl_ascii, ".stl"), (write_obj, ".obj"),
                                           (write_ply, ".ply")])
def test_the_parametric_hull_from_a_file_has_its_volume(quick, hull_surface, tmp_path, writer, suffix):
    case = quick.cases["rudder-35deg"]
    path = tmp_path / f"hull{suffix}"
    writer(path, *hull_surface)
    parametric = ship_from_case(case).hydro
    user = ship_from_case(with_mesh(case, path)).hydro
    assert user.volume_m3 == pytest.approx(parametric.volume_m3, rel=1e-9)
    v, t = read_mesh(path)
    assert len(t) == len(hull_surface[1])


@pytest.mark.parametrize("writer,suffix", [(write_stl_binary, ".stl"), (write_stl_ascii, ".stl"),
                                           (write_obj, ".obj"), (write_ply, ".ply")])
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


def test_an_inside_out_mesh_is_turned_outward(quick, hull_surface, tmp_path):
    """All faces inward (negative volume): turned, as the DEM's set_mesh turns one."""
    v, t = box_mesh((0.0, -B / 2, 0.0), (L, B / 2, D))
    path = tmp_path / "inside-out-box.obj"
    write_obj(path, v, t[:, ::-1])
    assert hydrostatics(*read_mesh(path), T).volume_m3 == pytest.approx(L * B * T, rel=1e-12)
    case = quick.cases["rudder-35deg"]
    path = tmp_path / "inside-out-hull.stl"
    write_stl_ascii(path, hull_surface[0], hull_surface[1][:, ::-1])
    parametric = ship_from_case(case).hydro
    user = ship_from_case(with_mesh(case, path)).hydro
    assert user.volume_m3 == pytest.approx(parametric.volume_m3, rel=1e-9)
    assert user.waterplane_area_m2 == pytest.approx(parametric.waterplane_area_m2, rel=1e-9)


def test_missing_and_unknown_files_are_named(tmp_path):
    refused(tmp_path / "none.stl", "no such file")
    (tmp_path / "hull.xyz").write_text("0 0 0\n")
    refused(tmp_path / "hull.xyz", r"unknown mesh format '.xyz'; allowed: .stl, .obj, .ply, .off")


def test_not_a_mesh_file_at_all(tmp_path):
    (tmp_path / "notes.stl").write_text("hello, this is not a mesh\n")
    refused(tmp_path / "notes.stl", "no triangles found in the STL file; a triangle mesh is required")
    (tmp_path / "hull.ply").write_text("ply")
    refused(tmp_path / "hull.ply", r"not a readable PLY file \(")
    (tmp_path / "hull.obj").write_text("\n".join(f"v {x} {y} {z}" for x, y, z in np.eye(3)))
    refused(tmp_path / "hull.obj", "no triangles found")


@pytest.mark.parametrize("line,check", [
    ("v 7.0 abc 0.0", r"not a readable OBJ file \("),     # a word for a number
    ("v 7.0 -0.5", "a vertex is not three finite numbers"),
    ("v nan -0.5 0.0", "a vertex is not three finite numbers"),
])
def test_a_bad_obj_vertex_line(tmp_path, line, check):
    v, t = box_mesh((0.0, -0.5, 0.0), (7.0, 0.5, 0.8))
    path = tmp_path / "hull.obj"
    write_obj(path, v, t)
    path.write_text(path.read_text().replace("v 7.0 -0.5 0.0", line, 1))
    refused(path, check)


def test_a_face_on_a_missing_vertex(tmp_path):
    v, t = box_mesh((0.0, -0.5, 0.0), (7.0, 0.5, 0.8))
    path = tmp_path / "hull.obj"
    write_obj(path, v, np.vstack([t, [[0, 1, 98]]]))
    refused(path, r"not a readable OBJ file \(index 98")
    path = tmp_path / "hull.ply"
    write_ply(path, v, np.vstack([t, [[0, 1, 98]]]))
    refused(path, "a triangle refers to a vertex that does not exist")


def test_an_open_mesh(tmp_path):
    """One triangle missing (the issue's ZeroDivisionError)."""
    v, t = box_mesh((0.0, -B / 2, 0.0), (L, B / 2, D))
    path = tmp_path / "open.stl"
    write_stl_ascii(path, v, t[1:])
    refused(path, r"not closed \(3 edges border one triangle, 0 more than two\); a watertight surface")


def test_degenerate_faces(tmp_path):
    """A flat box (the issue's "degenerate box"): its sides have no area."""
    v, t = box_mesh((0.0, -B / 2, 0.0), (L, B / 2, 0.0))
    path = tmp_path / "flat.obj"
    write_obj(path, v, t)
    refused(path, "8 of 12 triangles have zero area; every triangle must have an area")


def test_a_flipped_face(tmp_path):
    v, t = box_mesh((0.0, -B / 2, 0.0), (L, B / 2, D))
    t = t.copy()
    t[3] = t[3, ::-1]
    path = tmp_path / "flipped.ply"
    write_ply(path, v, t)
    refused(path, "not consistently wound")


def test_zero_volume(tmp_path):
    """A double-sided triangle: closed and consistently wound, but it encloses nothing."""
    v = np.array([[0.0, 0.0, 0.0], [L, 0.0, 0.0], [L, 0.0, D]])
    t = np.array([[0, 1, 2], [0, 2, 1]])
    path = tmp_path / "sheet.stl"
    write_stl_ascii(path, v, t)
    refused(path, "encloses no volume")


def test_no_waterline_at_the_draught(quick, tmp_path):
    v, t = box_mesh((0.0, -B / 2, 0.0), (L, B / 2, D))
    path = tmp_path / "box.stl"
    write_stl_ascii(path, v, t)
    for draught in (1.0, D):
        with pytest.raises(CaseError, match=rf"ship.hull_mesh: {path}: no waterline at the draught "
                           rf"z = {draught:g} m \(the hull spans z = 0 to 0.8 m\)"):
            ship_from_case(with_mesh(quick.cases["rudder-35deg"], path, lpp_m=L, beam_m=B,
                                     draught_m=draught))


def test_the_parametric_panel_count(quick):
    for study, case_id in ((quick, "rudder-35deg"), (load_study("configs/paper.yaml"), "rudder-35deg-r0")):
        case = study.cases[case_id]
        n_length, n_girth = case["flow"]["panels_length"], case["flow"]["panels_girth"]
        _, t = panel_mesh(case["ship"], case["water"]["density_kg_m3"], n_length, n_girth)
        assert len(t) == parametric_panel_count(n_length, n_girth)


def test_a_fine_user_mesh_is_resampled_for_the_panels_only(quick, hull_surface, tmp_path):
    """The panels get the parametric count (up to the forefoot), below the waterline; the DEM's contact
    mesh stays the file's."""
    case = quick.cases["rudder-35deg"]
    path = tmp_path / "hull.stl"
    write_stl_ascii(path, *hull_surface)
    ship = with_mesh(case, path)["ship"]
    n_length, n_girth = case["flow"]["panels_length"], case["flow"]["panels_girth"]
    waterline = np.array([0.5 * ship["lpp_m"], 0.0, ship["draught_m"]])
    pv, pt = panel_mesh(ship, 997.0, n_length, n_girth)
    assert len(hull_surface[1]) > 10 * parametric_panel_count(n_length, n_girth)
    assert pv[pt][..., 2].max() <= ship["draught_m"] + 1e-9
    qv, qt = panel_mesh(case["ship"], 997.0, n_length, n_girth)
    user, parametric = (len(submerged_panels(v - waterline, t)[2]) for v, t in ((pv, pt), (qv, qt)))
    assert abs(user - parametric) <= 2
    v, t = hull_mesh(ship, 997.0)
    assert len(t) == len(hull_surface[1])
