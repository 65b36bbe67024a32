"""A user's hull mesh resampled onto the parametric hull's flow-panel layout.

The parametric panels (HullForm.mesh on a coarse grid, solver.ship.hull) are a grid of
waterlines by stations: waterlines cosine-spaced from the keel to the deck plus the
draught (waterline_levels), and on each waterline points at equal fractions of its own
length, from its aft end (the transom) to its fore end (the raked stem, so the stations
follow the rake). A user's closed mesh is cut at the same waterlines, up to the draught
(the panels keep only what lies below it), and each cut is sampled at the same fractions
of its length, port (largest y) and starboard (smallest y) apart; grid_mesh joins the
points as it joins the parametric ones. The panels then have the parametric hull's
count, shape and order, and the parametric hull exported as a fine mesh gives back its
own panels up to the fine facets' chord error (tests/ship/test_hull_resample.py).

- Ends: the first and last stations lie on the cut's aft and fore ends, with the
  half-breadths there: those of a transom or a blunt bow, or the tip's y where the end
  is pointed (the parametric stem's y = 0).
- Keel: the parametric sections close to y = 0 at the keel; the first waterline is the
  centreline (mid-breadth) of the cut just above the keel, at the keel's height.
- Port and starboard are not assumed symmetric. Assumed, and refused otherwise with a
  CaseError on ship.hull_mesh: each cut up to the draught meets every station between its
  ends exactly twice (one port and one starboard side: one hull, no waterline that folds
  back along x).
"""

from __future__ import annotations

import numpy as np
import trimesh
from trimesh import intersections

from ..errors import CaseError
from .hull import grid_mesh, waterline_levels

KEEL_CUT = 1e-6       # the keel's cut this fraction of the hull's height above its lowest point
END_TOLERANCE = 1e-6  # points within this fraction of the cut's length of an end lie on it


def resampled_panel_mesh(vertices, triangles, draught_m: float, n_length: int, n_girth: int,
                         path) -> tuple[np.ndarray, np.ndarray]:
    """The parametric panel layout (n_length + 1 stations, the waterlines of 2 n_girth + 1
    levels from the keel to the mesh's top that lie up to the draught) on a closed hull
    mesh (hull frame, m); closed by a lid at the draught, which the panels drop."""
    mesh = trimesh.Trimesh(vertices, triangles, process=False)
    z_keel, z_top = float(np.min(vertices[:, 2])), float(np.max(vertices[:, 2]))
    levels = z_keel + waterline_levels(z_top - z_keel, draught_m - z_keel, 2 * n_girth + 1)
    levels = levels[levels <= draught_m]
    fractions = np.linspace(0.0, 1.0, n_length + 1)
    port, stbd = (np.empty((len(levels), len(fractions), 3)) for _ in range(2))
    for j, z in enumerate(levels):
        cut = z if j else z + KEEL_CUT * (z_top - z_keel)
        segments = intersections.mesh_plane(mesh, [0.0, 0.0, 1.0], [0.0, 0.0, cut])[:, :, :2]
        if not len(segments):
            raise CaseError("ship.hull_mesh", f"{path}: no waterline at z = {cut:.4g} m to resample "
                            "onto the flow panels; the hull must be cut by every waterline up to the draught")
        x_lo, x_hi = float(segments[..., 0].min()), float(segments[..., 0].max())
        x = x_lo + fractions * (x_hi - x_lo)
        x[-1] = x_hi
        y_port, y_stbd = _sides(segments, x, float(cut), path)
        if j == 0:
            y_port = y_stbd = 0.5 * (y_port + y_stbd)
        port[j] = np.column_stack([x, y_port, np.full_like(x, z)])
        stbd[j] = np.column_stack([x, y_stbd, np.full_like(x, z)])
    return grid_mesh(port, stbd)


def _sides(segments: np.ndarray, x: np.ndarray, z: float, path) -> tuple[np.ndarray, np.ndarray]:
    """Port and starboard y (m) of a waterline cut (segments (n, 2, 2): ends, x y) at the
    stations x, whose first and last are the cut's ends."""
    xa, ya, xb, yb = segments[:, 0, 0], segments[:, 0, 1], segments[:, 1, 0], segments[:, 1, 1]
    inner = x[1:-1, None]
    # half-open: a segment ending on a station counts on one side of it only
    crosses = (xa < inner) != (xb < inner)
    count = crosses.sum(axis=1)
    if (count != 2).any():
        k = int(np.argmax(count != 2))
        raise CaseError("ship.hull_mesh", f"{path}: the waterline at z = {z:.4g} m meets the station "
                        f"x = {inner[k, 0]:.4g} m {count[k]} times; resampling onto the flow panels needs "
                        "each waterline up to the draught to have one port and one starboard side at "
                        "every station (one hull, no waterline folding back along x)")
    t = (inner - xa) / np.where(crosses, xb - xa, 1.0)
    y = ya + t * (yb - ya)
    port = np.where(crosses, y, -np.inf).max(axis=1)
    stbd = np.where(crosses, y, np.inf).min(axis=1)
    ends = segments.reshape(-1, 2)
    tol = END_TOLERANCE * (x[-1] - x[0])
    aft, fore = ends[ends[:, 0] <= x[0] + tol, 1], ends[ends[:, 0] >= x[-1] - tol, 1]
    return (np.concatenate([[aft.max()], port, [fore.max()]]),
            np.concatenate([[aft.min()], stbd, [fore.min()]]))
