"""The hull's source panels on the device: `PanelTree` (solver.flow.panels) as one struct, and
the stackless tree walk that sums their velocity at a point (the same walk as
PanelTree.velocity, for the kernels of model.py and surface.py)."""

from __future__ import annotations

import numpy as np
import warp as wp

from ..dem.constants import KERNEL_OPTIONS
from .panels import PanelTree

wp.set_module_options(KERNEL_OPTIONS)

# Treecode opening criterion: a node is expanded where its size is below this fraction of
# the distance (velocity error below 0.6 % of the ship's speed at floe depth, tests/flow/test_flow.py).
OPENING = 0.4


@wp.struct
class TreeArrays:
    """A PanelTree's sorted sources (m, m^3/s, core radii m) and nodes (centroids m, sizes m,
    source ranges, pre-order skips, leaf flags, monopole, dipole and second moments). The
    strengths and moments are one set per ice field (each field's ship moves on its own):
    field f's at f n_points + j and f n_stride + k."""

    points: wp.array(dtype=wp.vec3d)
    n_points: int
    strengths: wp.array(dtype=wp.float64)
    cores: wp.array(dtype=wp.float64)
    core_max: wp.float64
    n_nodes: int                # nodes walked (0: no tree)
    n_stride: int               # nodes stored per field
    centre: wp.array(dtype=wp.vec3d)
    size: wp.array(dtype=wp.float64)
    start: wp.array(dtype=wp.int32)
    end: wp.array(dtype=wp.int32)
    skip: wp.array(dtype=wp.int32)
    leaf: wp.array(dtype=wp.int32)
    q: wp.array(dtype=wp.float64)
    dip: wp.array(dtype=wp.vec3d)
    sec: wp.array(dtype=wp.mat33d)
    opening: wp.float64


def tree_arrays(tree: PanelTree | None, n_nodes: int, device, n_fields: int = 1) -> TreeArrays:
    """The device copy of `tree` (None: an empty one of n_nodes 0), with strengths and
    moments for n_fields ships, zero until `set_strengths`."""
    t = tree or PanelTree(np.zeros((1, 3)))
    a = TreeArrays()
    a.points = wp.array(t.points, dtype=wp.vec3d, device=device)
    a.n_points = len(t.points)
    a.strengths = wp.zeros(n_fields * len(t.points), dtype=wp.float64, device=device)
    a.cores = wp.array(t.cores_m, dtype=wp.float64, device=device)
    a.core_max = wp.float64(t.core_max_m)
    a.n_nodes = n_nodes
    a.centre = wp.array(t.centre, dtype=wp.vec3d, device=device)
    a.size = wp.array(t.size, dtype=wp.float64, device=device)
    a.start = wp.array(t.start, dtype=wp.int32, device=device)
    a.end = wp.array(t.end, dtype=wp.int32, device=device)
    a.skip = wp.array(t.skip, dtype=wp.int32, device=device)
    a.leaf = wp.array(t.leaf.astype(np.int32), dtype=wp.int32, device=device)
    n = len(t.start)
    a.n_stride = n
    a.q = wp.zeros(n_fields * n, dtype=wp.float64, device=device)
    a.dip = wp.zeros(n_fields * n, dtype=wp.vec3d, device=device)
    a.sec = wp.zeros(n_fields * n, dtype=wp.mat33d, device=device)
    a.opening = wp.float64(OPENING)
    return a


def set_strengths(arrays: TreeArrays, tree: PanelTree, sigma: np.ndarray) -> None:
    """Load the panels' strengths sigma (m^3/s; one row a field, or one set for one field)
    and the nodes' moments onto the device."""
    rows = np.atleast_2d(np.asarray(sigma, float))
    moments = [tree.moments(row) for row in rows]
    arrays.strengths.assign(np.concatenate([tree.sorted_strengths(row) for row in rows]))
    for k, name in enumerate(("q", "dip", "sec")):
        getattr(arrays, name).assign(np.concatenate([m[k] for m in moments]))


@wp.func
def multipole(r: wp.vec3d, q: wp.float64, dip: wp.vec3d, sec: wp.mat33d) -> wp.vec3d:
    """A node's field at offset r from its centroid, to the quadrupole term
    (solver.flow.panels.multipole_velocity)."""
    rr = wp.length(r)
    r3 = rr * rr * rr
    r5 = r3 * rr * rr
    mr = sec * r
    tr = sec[0, 0] + sec[1, 1] + sec[2, 2]
    v = (r * (q / r3) - (dip / r3 - r * (wp.float64(3.0) * wp.dot(dip, r) / r5))
         - (mr * wp.float64(2.0) + r * tr) * (wp.float64(1.5) / r5)
         + r * (wp.float64(7.5) * wp.dot(r, mr) / (r5 * rr * rr)))
    return v / wp.float64(4.0 * 3.141592653589793)


@wp.func
def tree_velocity(tree: TreeArrays, p: wp.vec3d, near: wp.vec3d, reach: wp.float64,
                  field: int) -> wp.vec3d:
    """Field `field`'s sources' and their images' velocity (body frame, m/s) at p (body frame, m), by the
    stackless walk of PanelTree: far nodes by their expansion, near leaves source by source
    (ball sources, panels.py). Which nodes are far is decided for every point within
    `reach` (m) of `near` (p itself and 0 for the walk of PanelTree.velocity), so that points
    close together sum the same expansions and sources: their differences are then those
    of one smooth field (solver.flow.surface's slope)."""
    zero = wp.float64(0.0)
    vel = wp.vec3d(zero, zero, zero)
    node0 = field * tree.n_stride
    source0 = field * tree.n_points
    k = int(0)
    while k < tree.n_nodes:
        r = p - tree.centre[k]
        if (wp.length(near - tree.centre[k]) - reach) * tree.opening > wp.max(tree.size[k], tree.core_max):
            vel = vel + multipole(r, tree.q[node0 + k], tree.dip[node0 + k], tree.sec[node0 + k])
            k = tree.skip[k]
        elif tree.leaf[k] == 1:
            for j in range(tree.start[k], tree.end[k]):
                d = p - tree.points[j]
                rj = wp.max(wp.length(d), tree.cores[j])   # a ball source (panels.py)
                if rj > wp.float64(1e-9):
                    vel = vel + d * (tree.strengths[source0 + j]
                                     / (wp.float64(4.0 * 3.141592653589793) * rj * rj * rj))
            k = tree.skip[k]
        else:
            k = k + 1
    return vel
