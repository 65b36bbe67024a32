"""Read and check a user's hull mesh: STL, OBJ, PLY or OFF (trimesh's readers), metres, body
frame (x forward from the aft perpendicular, y to port, z up from the keel).

A hull must be a closed, consistently wound triangle surface enclosing a volume: the
hydrostatics (solver.ship.hydrostatics) integrate over it by the divergence theorem, and
the DEM's mesh contact takes the inside from the winding. Each check that fails raises a
`CaseError` on `ship.hull_mesh` that says which one. glTF is left out: its axes are y up.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh
from trimesh import intersections

from ..errors import CaseError

SUFFIXES = (".stl", ".obj", ".ply", ".off")


def _load(path: Path) -> trimesh.Trimesh:
    """The file as one triangle mesh, unprocessed: trimesh's processing would drop non-finite
    vertices and the faces on them, and so hide a broken file."""
    kind = path.suffix.lower()[1:]
    try:
        mesh = trimesh.load(path, file_type=kind, force="mesh", process=False)
    except Exception as exc:   # trimesh's readers raise whatever their parsing meets
        reason = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise CaseError("ship.hull_mesh",
                        f"{path}: not a readable {kind.upper()} file ({reason})") from exc
    if not isinstance(mesh, trimesh.Trimesh) or not len(mesh.faces):
        raise CaseError("ship.hull_mesh", f"{path}: no triangles found in the "
                        f"{kind.upper()} file; a triangle mesh is required")
    vertices = np.asarray(mesh.vertices)
    if vertices.ndim != 2 or vertices.shape[1] != 3 or not np.isfinite(vertices).all():
        raise CaseError("ship.hull_mesh", f"{path}: a vertex is not three finite numbers; every "
                        "vertex must be x y z in metres")
    faces = np.asarray(mesh.faces)
    if faces.min() < 0 or faces.max() >= len(vertices):
        raise CaseError("ship.hull_mesh", f"{path}: a triangle refers to a vertex that does not "
                        f"exist; vertex numbers must lie within the file's {len(vertices)} vertices")
    return mesh


def read_mesh(path: str | Path) -> tuple[np.ndarray, np.ndarray]:
    """(vertices (n, 3) m, triangles (m, 3)) of a closed hull mesh, faces outward.

    Read with trimesh's `process=False`; the corners are then merged where they coincide
    (an STL stores every corner apart), and the mesh must have no zero-area triangle (none
    lower than trimesh.tol.merge, 1e-8 m), be watertight (every edge joins exactly two
    triangles), be consistently wound, and enclose a volume. An inside-out mesh (all faces
    inward, negative volume) is turned outward, as the DEM's set_mesh turns one."""
    path = Path(path)
    if not path.exists():
        raise CaseError("ship.hull_mesh", f"{path}: no such file")
    if path.suffix.lower() not in SUFFIXES:
        raise CaseError("ship.hull_mesh", f"{path}: unknown mesh format {path.suffix.lower()!r}; "
                        f"allowed: {', '.join(SUFFIXES)}")
    mesh = _load(path)
    mesh.merge_vertices(merge_tex=True, merge_norm=True)
    mesh.remove_unreferenced_vertices()
    flat = int((~mesh.nondegenerate_faces()).sum())
    if flat:
        raise CaseError("ship.hull_mesh", f"{path}: {flat} of {len(mesh.faces)} triangles have zero "
                        "area; every triangle must have an area (no degenerate faces)")
    if not mesh.is_watertight:
        _, count = np.unique(mesh.edges_sorted, axis=0, return_counts=True)
        raise CaseError("ship.hull_mesh", f"{path}: not closed ({(count == 1).sum()} edges border "
                        f"one triangle, {(count > 2).sum()} more than two); a watertight surface, "
                        "every edge joining exactly two triangles, is required")
    if not mesh.is_winding_consistent:
        raise CaseError("ship.hull_mesh", f"{path}: the triangles are not consistently wound (a face "
                        "is flipped); every face must run the same way round its outward normal")
    # V = sum (a . (b x c)) / 6 over the faces (divergence theorem; positive for outward faces)
    a, b, c = np.moveaxis(mesh.vertices[mesh.faces], 1, 0)
    volume_m3 = float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum()) / 6.0
    if abs(volume_m3) <= 1e-9 * float(np.prod(mesh.extents)):
        raise CaseError("ship.hull_mesh", f"{path}: encloses no volume ({volume_m3:.3g} m^3); "
                        "a closed hull with a positive volume is required")
    if volume_m3 < 0.0:
        mesh.invert()
    return np.array(mesh.vertices, float), np.array(mesh.faces, np.int32)


def check_waterline(vertices, triangles, draught_m: float, path) -> None:
    """The section at z = draught_m must be one or more closed loops: every end of its
    segments must meet another (even degree at every point of the section)."""
    mesh = trimesh.Trimesh(vertices, triangles, process=False)
    segments = intersections.mesh_plane(mesh, [0.0, 0.0, 1.0], [0.0, 0.0, draught_m])
    z_lo, z_hi = float(np.min(vertices[:, 2])), float(np.max(vertices[:, 2]))
    if not len(segments):
        raise CaseError("ship.hull_mesh", f"{path}: no waterline at the draught z = {draught_m:g} m "
                        f"(the hull spans z = {z_lo:g} to {z_hi:g} m); ship.draught_m must cut the hull")
    ends = np.round(segments.reshape(-1, 3) / trimesh.tol.merge).astype(np.int64)
    _, degree = np.unique(ends, axis=0, return_counts=True)
    loose = int((degree % 2).sum())
    if loose:
        raise CaseError("ship.hull_mesh", f"{path}: the waterline at z = {draught_m:g} m is not "
                        f"closed ({loose} loose ends); it must be one or more closed loops")
