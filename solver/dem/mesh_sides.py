"""A body mesh as the DEM queries it, and whether its inside and outside are sound.

Warp's signed query (`wp.mesh_query_point_sign_normal`) takes a point's side from the
angle-weighted normal of the faces nearest to it, which gives the true side for a closed,
2-manifold mesh (Baerentzen & Aanaes 2005, IEEE TVCG 11: 243). It skips sliver faces. Two
defects make the side a coin toss off the surface:

- a fin: two faces on the same three corners, back to back (a grid hull's stem and keel
  seams meeting in the symmetry plane make one at the forefoot), whose normals cancel;
- any other edge that does not join exactly two faces in opposite directions, once
  coincident corners are merged and slivers left out, or a razor edge whose two faces
  are back to back.

Fins enclose no volume, so they are left out of the queried mesh. Where the rest is sound,
a point can change sides only across the surface, which the kept mesh queries rest on
(body_contact.kept_answer).
"""

from __future__ import annotations

import numpy as np

SLIVER_RATIO = 1.0e-6      # Warp's: |e0 x e1| / (|e0|^2 + |e1|^2 + |e2|^2) below it: skipped
RAZOR_COS = -0.999         # two faces of an edge whose normals are more opposed: a razor edge


def queried_mesh(vertices: np.ndarray, triangles: np.ndarray) -> tuple[np.ndarray, bool]:
    """The triangles to query (fins and faces shrunk to a point left out: Warp's sliver test
    would divide zero by zero on those; a face on two distinct corners it skips), and
    whether the queried mesh's sides are sound (see the module's doc)."""
    corner, welded = np.unique(np.asarray(vertices, float) + 0.0, axis=0, return_inverse=True)
    tri = welded.reshape(-1)[np.asarray(triangles).reshape(-1)].reshape(-1, 3)
    distinct = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    point = (tri[:, 0] == tri[:, 1]) & (tri[:, 1] == tri[:, 2])
    keep = ~point & ~_fins(tri, distinct)
    sound = _closed_and_unfolded(corner, tri[keep & distinct & ~_slivers(corner, tri)])
    return np.asarray(triangles)[keep], sound


def _fins(tri: np.ndarray, distinct: np.ndarray) -> np.ndarray:
    """Faces whose three corners another face shares in the opposite order, as many one
    way as the other (a fin); more of one way is left for the soundness check to find."""
    key = np.sort(tri, axis=1)
    # the orientation: +1 where the corners run as in their sorted order, up to rotation
    rot = np.roll(key, 1, axis=1)
    same = ((tri == key).all(1) | (tri == rot).all(1) | (tri == np.roll(key, 2, axis=1)).all(1))
    sign = np.where(same, 1, -1)
    n = int(key.max()) + 1 if len(key) else 1
    code = (key[:, 0].astype(np.int64) * n + key[:, 1]) * n + key[:, 2]
    _, group, count = np.unique(code, return_inverse=True, return_counts=True)
    group = group.reshape(-1)
    signed = np.bincount(group, weights=np.where(distinct, sign, 0))
    return distinct & (count[group] > 1) & (signed[group] == 0)


def _slivers(corner: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """The faces Warp's signed query skips (its sliver test, in single precision)."""
    p, q, r = (corner[tri[:, k]].astype(np.float32) for k in range(3))
    e0, e1, e2 = q - p, r - p, r - q
    area2 = np.linalg.norm(np.cross(e0, e1), axis=1)
    scale = (e0 * e0).sum(1) + (e1 * e1).sum(1) + (e2 * e2).sum(1)
    return area2 / scale < SLIVER_RATIO


def _closed_and_unfolded(corner: np.ndarray, tri: np.ndarray) -> bool:
    """Every edge joins exactly two faces, in opposite directions, whose normals are not
    back to back."""
    if len(tri) == 0:
        return False
    a = tri.reshape(-1)
    b = np.roll(tri, -1, axis=1).reshape(-1)
    face = np.repeat(np.arange(len(tri)), 3)
    n = int(tri.max()) + 1
    if len(np.unique(a.astype(np.int64) * n + b)) != len(a):
        return False                          # an edge run twice the same way
    order = np.lexsort((b, a))
    reverse = np.lexsort((a, b))
    if not (np.array_equal(a[order], b[reverse]) and np.array_equal(b[order], a[reverse])):
        return False                          # an edge without its opposite
    v = corner[tri]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return bool(((n[face[order]] * n[face[reverse]]).sum(1) > RAZOR_COS).all())
