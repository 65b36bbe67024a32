"""Shared helpers: cases built through the real config path, independent geometry checks
with shapely (not the injector's own overlap code), and hull meshes with their file writers."""

from __future__ import annotations

import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import shapely
import xarray as xr

from solver.config import complete_case, merge

ROOT = Path(__file__).resolve().parents[1]

FIELD = {"kind": "field", "x_min_m": -6.0, "x_max_m": 6.0, "y_min_m": -5.0, "y_max_m": 5.0}
PATCH = {"x_min_m": -4.5, "x_max_m": 4.5, "y_min_m": -1.0, "y_max_m": 1.0}
CHANNEL = {"kind": "channel", "width_m": 1.0, "length_m": 3.0, "start_x_m": 4.0}


def make_case(**ice) -> dict:
    """A full, validated case whose ice section is the given keys over a 10 % square field."""
    base = {"shape": "square", "side_m": 0.4, "thickness_m": 0.05, "concentration": 0.1,
            "region": FIELD, "ice_free_patch": PATCH}
    return complete_case({"id": "test", "ice": merge(base, ice)})


def floe_polygons(ds: xr.Dataset) -> np.ndarray:
    """shapely polygons from the file's outline_x/outline_y (NaN padding dropped)."""
    polys = []
    for xs, ys in zip(ds.outline_x.values, ds.outline_y.values):
        keep = ~np.isnan(xs)
        polys.append(shapely.Polygon(np.column_stack((xs[keep], ys[keep]))))
    return np.array(polys, dtype=object)


def region_polygon(ds: xr.Dataset) -> shapely.Polygon:
    return shapely.Polygon(np.column_stack((ds.region_outline_x, ds.region_outline_y)))


def overlapping_pairs(polys: np.ndarray) -> list[tuple[int, int, float]]:
    """Pairs of distinct floes whose outlines share area (or touch), with the shared area."""
    tree = shapely.STRtree(polys)
    left, right = tree.query(polys, predicate="intersects")
    pairs = [(i, j) for i, j in zip(left, right) if i < j]
    return [(i, j, shapely.intersection(polys[i], polys[j]).area) for i, j in pairs]


def outline_concentration(ds: xr.Dataset) -> float:
    """Cover recomputed from the outlines clipped to the region, over the region's area.

    Circles' outlines are inscribed 64-gons, 0.16 % smaller than the circles: that
    understates a circle field's cover by at most 0.0016 c.
    """
    region = region_polygon(ds)
    polys = floe_polygons(ds)
    return float(shapely.area(shapely.intersection(polys, region)).sum() / region.area)


def run_solver(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "solver", *args], capture_output=True,
                          text=True, cwd=cwd or ROOT, timeout=600)


@pytest.fixture(scope="session")
def paper_fields(tmp_path_factory) -> dict[str, xr.Dataset]:
    """The paper config's V1 channel, the three S shapes and the R field, made once through
    the command line (as a user would)."""
    out = tmp_path_factory.mktemp("paper-fields")
    fields = {}
    for case in ("V1", "shape-circle", "shape-square", "shape-triangle", "rudder-35deg"):
        path = out / f"{case}.nc"
        proc = run_solver("inject", "--study", "configs/paper.yaml", "--case", case,
                          "-o", str(path))
        assert proc.returncode == 0, proc.stderr
        fields[case] = xr.load_dataset(path)
    return fields


def run_snakemake(workdir: Path, configfile: Path, *args: str) -> subprocess.CompletedProcess:
    """The workflow through its command line, outputs under `workdir`."""
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory",
           str(workdir), "--configfile", str(configfile), "--cores", "2", *args]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=1800)


@pytest.fixture(scope="session")
def quick_study(tmp_path_factory) -> Path:
    """One run of the quick study, shared by every test that needs its outputs."""
    workdir = tmp_path_factory.mktemp("quick-study")
    proc = run_snakemake(workdir, ROOT / "configs" / "quick.yaml")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return workdir


def prism_mesh(polygon_xy, z0, z1):
    """Closed, outward-oriented mesh of a vertical prism over a counter-clockwise convex polygon."""
    p = np.asarray(polygon_xy, float)
    k = len(p)
    v = np.vstack([np.column_stack([p, np.full(k, z0)]), np.column_stack([p, np.full(k, z1)])])
    tris = [[0, j + 1, j] for j in range(1, k - 1)]               # bottom, facing -z
    tris += [[k, k + j, k + j + 1] for j in range(1, k - 1)]      # top, facing +z
    for j in range(k):
        a, b = j, (j + 1) % k
        tris += [[a, b, k + b], [a, k + b, k + a]]                # sides, facing out
    return v, np.array(tris)


def box_mesh(lo, hi):
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    return prism_mesh([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], z0, z1)


def parametric_hull_surface(case: dict) -> tuple[np.ndarray, np.ndarray]:
    """The case's parametric hull mesh as a user would export it: a closed surface with
    shared corners. The solver's own mesh keeps port and starboard apart, so where the two
    sides meet (keel and stem, y = 0) it has zero-area seam triangles and, at the forefoot,
    a pair of coincident triangles facing each other; neither holds volume, and a user's
    file has neither, so both are dropped."""
    import trimesh
    from trimesh import grouping

    from solver.ship.build import hull_mesh

    v, t = hull_mesh(case["ship"], case["water"]["density_kg_m3"])
    mesh = trimesh.Trimesh(v, t, process=False)
    mesh.merge_vertices()
    mesh.update_faces(mesh.nondegenerate_faces())
    keep = np.ones(len(mesh.faces), bool)
    keep[np.ravel(grouping.group_rows(np.sort(mesh.faces, axis=1), require_count=2))] = False
    mesh.update_faces(keep)
    mesh.remove_unreferenced_vertices()
    return np.array(mesh.vertices), np.array(mesh.faces)


def write_stl_binary(path, v, t):
    with open(path, "wb") as f:
        f.write(b"\0" * 80 + struct.pack("<I", len(t)))
        for tri in t:
            f.write(struct.pack("<3f", 0, 0, 0) + v[tri].astype("<f4").tobytes() + b"\0\0")


def write_stl_ascii(path, v, t):
    lines = ["solid hull"]
    for tri in t:
        lines += ["facet normal 0 0 0", "outer loop"]
        lines += [f"vertex {x!r} {y!r} {z!r}" for x, y, z in v[tri].tolist()]
        lines += ["endloop", "endfacet"]
    path.write_text("\n".join(lines + ["endsolid hull"]))


def write_obj(path, v, t):
    path.write_text("\n".join([f"v {x!r} {y!r} {z!r}" for x, y, z in v.tolist()] +
                              [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in t]))


def write_ply(path, v, t):
    header = ["ply", "format ascii 1.0", f"element vertex {len(v)}", "property double x",
              "property double y", "property double z", f"element face {len(t)}",
              "property list uchar int vertex_indices", "end_header"]
    path.write_text("\n".join(header + [f"{x!r} {y!r} {z!r}" for x, y, z in v.tolist()]
                              + [f"3 {a} {b} {c}" for a, b, c in t]) + "\n")
