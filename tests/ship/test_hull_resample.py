"""A user's hull resampled onto the parametric panel layout (solver.ship.resample): the
parametric hull's own STL gives back its panels and their flow, a box its hand-computed
grid (port and starboard apart), and what cannot be resampled is refused in one line."""

import math

import numpy as np
import pytest
import trimesh
from trimesh import intersections

from solver.config import load_study
from solver.errors import CaseError
from solver.flow.panels import HullPanels, submerged_panels
from solver.ship.build import panel_mesh, parametric_hull_surface
from solver.ship.hull import waterline_levels

from helpers.meshes import box_mesh, write_stl_ascii, write_stl_binary

MOTION = (1.0, 0.3, 0.05)      # u (m/s), v (m/s), r (rad/s), as benchmarks/user_mesh.py
OFFSETS_M = (0.05, 0.2, 2.0)
PROBE_DEPTH_M = 0.02


@pytest.fixture(scope="module")
def case():
    return load_study("configs/quick.yaml").cases["rudder-35deg"]


def probes(vertices, triangles, z: float):
    """Points at z set off OFFSETS_M along the outward normals of the hull's section there,
    none nearer to the section than the smallest offset."""
    seg = intersections.mesh_plane(trimesh.Trimesh(vertices, triangles, process=False),
                                   [0.0, 0.0, 1.0], [0.0, 0.0, z])[:, :, :2]
    mid, along = seg.mean(axis=1), seg[:, 1] - seg[:, 0]
    normal = np.column_stack([along[:, 1], -along[:, 0]]) / np.linalg.norm(along, axis=1)[:, None]
    normal *= np.sign(((mid - mid.mean(axis=0)) * normal).sum(axis=1))[:, None]
    pts = np.vstack([mid + d * normal for d in OFFSETS_M])
    s = np.clip(((pts[:, None] - seg[:, 0]) * along).sum(-1) / (along * along).sum(-1), 0.0, 1.0)
    near = np.linalg.norm(pts[:, None] - (seg[:, 0] + s[..., None] * along), axis=-1).min(axis=1)
    pts = pts[near >= OFFSETS_M[0] - 1e-9]
    return np.column_stack([pts, np.full(len(pts), z)])


def test_the_parametric_hull_from_a_file_gives_its_panels_and_their_flow(case, tmp_path):
    """The quick study's panels (41 stations, 8 waterlines up to the draught) are every third
    station and fifth waterline of the fine 121 x 41 mesh, so the resampled grid must fall
    on the parametric grid to the binary STL's float32 rounding (1e-6 m) above the keel.
    The keel row's stations are spread over the exported keel, which ends one fine station
    (0.062 m) short of the parametric one: the fine grid's last forefoot facets lie in
    y = 0 and are dropped on export (parametric_hull_surface). The flow 0.05 m and more off
    the hull must then agree within 1 % of the local velocity (measured: 0.27 %)."""
    ship, n_length, n_girth = case["ship"], case["flow"]["panels_length"], case["flow"]["panels_girth"]
    v, t = parametric_hull_surface(case)
    path = tmp_path / "hull.stl"
    write_stl_binary(path, v, t)
    user_v, user_t = panel_mesh(dict(ship, hull_mesh=str(path)), 997.0, n_length, n_girth)
    par_v, par_t = panel_mesh(ship, 997.0, n_length, n_girth)
    n_u = n_length + 1
    rows = len(user_v) // (2 * n_u)
    user_grid = user_v.reshape(2, rows, n_u, 3)
    par_grid = par_v.reshape(2, -1, n_u, 3)[:, :rows]
    assert rows == 8 and par_grid[0, -1, 0, 2] == ship["draught_m"]
    assert np.abs(user_grid[:, 1:] - par_grid[:, 1:]).max() < 1e-6
    assert np.abs(user_grid[:, 0, :, 1:] - par_grid[:, 0, :, 1:]).max() < 1e-6
    fine_station_m = (par_grid[0, 0, -1, 0] - par_grid[0, 0, 0, 0]) / 120
    assert np.abs(user_grid[:, 0, :, 0] - par_grid[:, 0, :, 0]).max() < fine_station_m

    waterline = np.array([0.5 * ship["lpp_m"], 0.0, ship["draught_m"]])
    user, par = HullPanels(user_v - waterline, user_t), HullPanels(par_v - waterline, par_t)
    assert abs(len(user.areas) - len(par.areas)) <= 2     # the forefoot's zero-area panels
    pts = probes(v, t, ship["draught_m"] - PROBE_DEPTH_M) - waterline
    ref = par.velocity(pts, *MOTION)
    diff = np.linalg.norm(user.velocity(pts, *MOTION) - ref, axis=1)
    assert len(pts) > 300
    assert (diff / np.linalg.norm(ref, axis=1)).max() < 0.01


def test_a_box_off_the_centreline_gives_its_own_grid(case, tmp_path):
    """A box from y = -0.3 to 0.7 m: port and starboard keep their own half-breadths (no
    symmetry assumed), the ends are its flat ends, the keel row its centreline y = 0.2 m,
    and the panels' area is that of the box with the grid's chamfer at the keel, by hand."""
    length, y0, y1, depth, draught = 7.0, -0.3, 0.7, 0.8, 0.45
    path = tmp_path / "box.stl"
    write_stl_ascii(path, *box_mesh((0.0, y0, 0.0), (length, y1, depth)))
    n_length, n_girth = 20, 4
    v, t = panel_mesh(dict(case["ship"], hull_mesh=str(path), draught_m=draught), 997.0, n_length, n_girth)
    levels = waterline_levels(depth, draught, 2 * n_girth + 1)
    levels = levels[levels <= draught]
    grid = v.reshape(2, len(levels), n_length + 1, 3)
    assert np.allclose(grid[..., 0], np.linspace(0.0, length, n_length + 1), rtol=0, atol=1e-12)
    assert np.allclose(grid[..., 2], levels[:, None], rtol=0, atol=1e-12)
    assert np.allclose(grid[0, 1:, :, 1], y1, rtol=0, atol=1e-12)
    assert np.allclose(grid[1, 1:, :, 1], y0, rtol=0, atol=1e-12)
    assert np.allclose(grid[:, 0, :, 1], 0.5 * (y0 + y1), rtol=0, atol=1e-9)

    z1, half = levels[1], 0.5 * (y1 - y0)
    area = (2 * length * math.hypot(half, z1)                  # keel chamfers, port and starboard
            + 2 * length * (draught - z1)                      # sides
            + 2 * ((y1 - y0) * (draught - z1) + half * z1))    # both ends, with the chamfers' triangles
    waterline = np.array([0.0, 0.0, draught])
    assert submerged_panels(v - waterline, t)[2].sum() == pytest.approx(area, rel=1e-12)


@pytest.mark.parametrize("boxes,check", [
    ([((0.0, -0.8, 0.0), (7.0, -0.2, 0.8)), ((0.0, 0.2, 0.0), (7.0, 0.8, 0.8))],
     r"the waterline at z = 8e-07 m meets the station x = 0\.35 m 4 times; resampling"),   # twin hulls
    ([((0.0, -0.5, 0.0), (3.0, 0.5, 0.8)), ((4.0, -0.5, 0.0), (7.0, 0.5, 0.8))],
     r"the waterline at z = 8e-07 m meets the station x = 3\.15 m 0 times; resampling"),   # a gap along x
])
def test_what_cannot_be_resampled_is_refused_in_one_line(case, tmp_path, boxes, check):
    """Two closed boxes are a valid mesh (read_mesh takes them) but not one hull."""
    meshes = [box_mesh(lo, hi) for lo, hi in boxes]
    v = np.vstack([m[0] for m in meshes])
    t = np.vstack([meshes[0][1], meshes[1][1] + len(meshes[0][0])])
    path = tmp_path / "two.stl"
    write_stl_ascii(path, v, t)
    with pytest.raises(CaseError, match=check) as err:
        panel_mesh(dict(case["ship"], hull_mesh=str(path), draught_m=0.45), 997.0, 20, 4)
    assert err.value.path == "ship.hull_mesh" and "\n" not in str(err.value)


def test_an_open_mesh_is_refused_before_resampling(case, tmp_path):
    v, t = box_mesh((0.0, -0.5, 0.0), (7.0, 0.5, 0.8))
    path = tmp_path / "open.stl"
    write_stl_ascii(path, v, t[1:])
    with pytest.raises(CaseError, match="not closed") as err:
        panel_mesh(dict(case["ship"], hull_mesh=str(path)), 997.0, 20, 4)
    assert err.value.path == "ship.hull_mesh" and "\n" not in str(err.value)
