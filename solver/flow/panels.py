"""The flow a moving hull pushes aside: a double-body source-panel method.

Hess & Smith (1964), "Calculation of non-lifting potential flow about arbitrary
three-dimensional bodies", J. Ship Res. 8(2): the disturbance potential of a body moving
in still water is that of sources of density sigma_j on its surface panels, with
d phi / d n = V_body . n on the surface. The free surface is a rigid lid (the double-body
approximation, valid at low Froude number: Fn = 0.14 here), so every panel has its mirror
image above the waterline. Each panel acts as a point source of strength sigma_j A_j at its
centroid; its own normal velocity is the flat panel's sigma_i / 2. Collocation at the
centroids gives the linear system

    sigma_i / 2 + sum_{j != i} sigma_j A_j K(x_i, x_j) . n_i + sum_j sigma_j A_j K(x_i, x_j') . n_i
        = V_body(x_i) . n_i,
    K(x, y) = (x - y) / (4 pi |x - y|^3),

solved once per hull for the three unit motions of the body frame (surge u, sway v, yaw r:
V_body = (1, 0, 0), (0, 1, 0), (-y, x, 0)); any in-plane motion superposes them.
Body frame: x forward, y to port, z up, origin at midship on the waterline (z = 0).

Off the body, a point source's field grows as 1 / d^2 near its centroid, which a flat
panel's does not (it stays of order sigma). Where floes are pressed against the hull, the
flow is evaluated with each source spread uniformly over a ball of the panel's equal-area
disk radius, rho_j = sqrt(A_j / pi): outside the ball the field is the point source's
(Gauss), inside it falls linearly to zero, at most sigma_j / 4. Then the flow 1 mm off the
reference hull stays below 3.5 times the ship's speed (point sources: 1 800 times; see
tests/flow/test_flow.py); from a panel's size outwards nothing changes.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

# Solved hulls are kept here (as Warp keeps its kernels), keyed by the panels themselves:
# every case of a study has the same hull, and the solve costs ~15 s on one thread.
CACHE_DIR = Path(os.environ.get("BRASH_TURN_CACHE",
                                Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
                                / "brash-turn"))


def subdivide(corners: np.ndarray, max_edge_m: float) -> np.ndarray:
    """Split triangles (n, 3, 3) into four at their edge midpoints until no edge is longer
    than max_edge_m, so that each panel is small against its distance to its neighbours'
    centroids (the point-source approximation needs that)."""
    out = []
    todo = corners
    while len(todo):
        edges = np.linalg.norm(todo - np.roll(todo, -1, axis=1), axis=-1).max(axis=1)
        small = edges <= max_edge_m
        out.append(todo[small])
        big = todo[~small]
        a, b, c = big[:, 0], big[:, 1], big[:, 2]
        ab, bc, ca = 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a)
        todo = np.concatenate([np.stack(t, axis=1) for t in
                               ((a, ab, ca), (ab, b, bc), (ca, bc, c), (ab, bc, ca))])
    return np.concatenate(out)


def submerged_panels(vertices, triangles, max_edge_m: float | None = None):
    """Centroids, outward unit normals and areas of the triangles below the waterline."""
    p = np.asarray(vertices, float)[np.asarray(triangles)]
    if max_edge_m:
        p = subdivide(p, max_edge_m)
    c = p.mean(axis=1)
    cross = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    area = 0.5 * np.linalg.norm(cross, axis=1)
    keep = (c[:, 2] < -1e-9) & (area > 1e-12)
    return c[keep], cross[keep] / (2.0 * area[keep, None]), area[keep]


def source_velocity(points, centres, strengths, double_body: bool = True, cores_m=None):
    """Velocity (..., 3) at points of sources `strengths` (m^3/s) at `centres`, and their
    images in z = 0: point sources, or balls of radii `cores_m` (see the module's note)."""
    pts = np.asarray(points, float)
    out = np.zeros(pts.shape)
    mirrors = [centres] + ([centres * np.array([1.0, 1.0, -1.0])] if double_body else [])
    for c in mirrors:
        out += np.einsum("...n,...nk->...k", strengths, d_over_r3(pts[..., None, :] - c, cores_m))
    return out


def source_cores(areas) -> np.ndarray:
    """The ball radius of each panel's source, rho = sqrt(A / pi) (m), the panel's
    equal-area disk (module note)."""
    return np.sqrt(np.asarray(areas, float) / np.pi)


class HullPanels:
    """Unit solutions of the double-body problem for one hull."""

    def __init__(self, vertices, triangles, double_body: bool = True, max_edge_m=None):
        self.centres, self.normals, self.areas = submerged_panels(vertices, triangles, max_edge_m)
        self.cores_m = source_cores(self.areas)
        self.double_body = double_body
        key = hashlib.sha256(b"hull-panels-v2" + bytes([double_body]) + self.centres.tobytes()
                             + self.normals.tobytes() + self.areas.tobytes()).hexdigest()[:32]
        cached = CACHE_DIR / f"panels-{key}.npy"
        try:
            self.unit_strengths = np.load(cached)
        except (OSError, ValueError):
            self.unit_strengths = self._solve()
            try:
                CACHE_DIR.mkdir(parents=True, exist_ok=True)
                tmp = cached.with_suffix(f".{os.getpid()}.tmp")
                with open(tmp, "wb") as f:
                    np.save(f, self.unit_strengths)
                os.replace(tmp, cached)             # whole or not at all
            except OSError:
                pass                                # no cache: solved again next time

    def _solve(self) -> np.ndarray:
        """Point-source strengths (panels, 3), m^3/s per unit u, v, r (module docstring)."""
        c, n, a = self.centres, self.normals, self.areas
        infl = np.einsum("ijk,ik->ij", d_over_r3(c[:, None, :] - c[None, :, :]), n) * a[None, :]
        if self.double_body:
            ci = c * np.array([1.0, 1.0, -1.0])
            di = c[:, None, :] - ci[None, :, :]
            infl += np.einsum("ijk,ik->ij", d_over_r3(di), n) * a[None, :]
        infl[np.diag_indices_from(infl)] += 0.5
        rhs = np.column_stack([n[:, 0], n[:, 1], -c[:, 1] * n[:, 0] + c[:, 0] * n[:, 1]])
        # One BLAS thread, whatever the process set before: LAPACK's threaded LU rounds
        # differently with the thread count, and the cache shares the result.
        with threadpool_limits(limits=1, user_api="blas"):
            sigma = np.linalg.solve(infl, rhs)         # (panels, 3): per unit u, v, r
        return sigma * a[:, None]

    def strengths(self, u: float, v: float, r: float) -> np.ndarray:
        return self.unit_strengths @ np.array([u, v, r])

    def velocity(self, points, u: float, v: float, r: float) -> np.ndarray:
        """Disturbance velocity (body frame) at points (body frame) for body motion u, v, r."""
        return source_velocity(points, self.centres, self.strengths(u, v, r), self.double_body,
                               self.cores_m)


class PanelTree:
    """The panels (and their images) in a tree for a treecode (Barnes & Hut 1986, Nature
    324: 446): a point far from a node (farther than its size / `opening`) gets the node's
    multipole expansion about its centroid, monopole to quadrupole, in place of a sum
    over its sources; nearer nodes are opened, and leaves are summed source by source.
    The truncation error falls as (size / distance)^3 of the node's own field.

    Nodes come from recursive bisection of the source points along their longest extent
    (at most `leaf` sources in a leaf), stored in depth-first pre-order: node i's subtree
    is nodes i .. skip[i] - 1, its sources the range [start[i], end[i]) of the sorted
    sources, so a kernel walks the tree without a stack. With `cores_m` the sources are
    balls (module note); a node's expansion is then used only beyond its size and the
    largest core (outside every ball, where the ball's field is the point source's)."""

    def __init__(self, centres: np.ndarray, double_body: bool = True, leaf: int = 16,
                 cores_m=None):
        pts = np.asarray(centres, float)
        src = np.arange(len(pts))
        if double_body:
            pts = np.vstack([pts, pts * np.array([1.0, 1.0, -1.0])])
            src = np.concatenate([src, src])
        order, start, end, skip = [], [], [], []

        def build(idx):
            node = len(start)
            start.append(len(order))
            end.append(0)
            skip.append(0)
            if len(idx) <= leaf:
                order.extend(idx)
            else:
                p = pts[idx]
                cut = np.argsort(p[:, int(np.argmax(np.ptp(p, axis=0)))], kind="stable")
                build(idx[cut[:len(idx) // 2]])
                build(idx[cut[len(idx) // 2:]])
            end[node] = len(order)
            skip[node] = len(start)

        build(np.arange(len(pts)))
        self.order = np.array(order)
        self.source = src[self.order]            # the panel each sorted source takes its strength from
        self.points = pts[self.order]
        cores = np.zeros(len(centres)) if cores_m is None else np.asarray(cores_m, float)
        self.cores_m = cores[self.source]
        self.core_max_m = float(cores.max()) if len(cores) else 0.0
        self.start, self.end, self.skip = (np.array(v, np.int32) for v in (start, end, skip))
        self.leaf = self.skip == np.arange(len(start)) + 1   # no children
        # node centroids and sizes (largest distance of a source from the centroid)
        c1 = np.vstack([np.zeros(3), np.cumsum(self.points, axis=0)])
        count = (self.end - self.start)[:, None]
        self.centre = (c1[self.end] - c1[self.start]) / count
        self.size = np.array([np.linalg.norm(self.points[a:b] - c, axis=1).max()
                              for a, b, c in zip(self.start, self.end, self.centre)])

    def sorted_strengths(self, strengths: np.ndarray) -> np.ndarray:
        return np.asarray(strengths, float)[self.source]

    def moments(self, strengths: np.ndarray):
        """Each node's monopole Q = sum s, dipole D = sum s d and second moment
        M = sum s d d^T (d from the node's centroid), by prefix sums over the sorted sources."""
        s = self.sorted_strengths(strengths)
        p = self.points
        pre = lambda a: np.concatenate([np.zeros((1,) + a.shape[1:]), np.cumsum(a, axis=0)])  # noqa: E731
        s0, s1, s2 = pre(s), pre(s[:, None] * p), pre(s[:, None, None] * p[:, :, None] * p[:, None, :])
        q = s0[self.end] - s0[self.start]
        p1 = s1[self.end] - s1[self.start]
        p2 = s2[self.end] - s2[self.start]
        c = self.centre
        dip = p1 - c * q[:, None]
        sec = (p2 - c[:, :, None] * p1[:, None, :] - p1[:, :, None] * c[:, None, :]
               + q[:, None, None] * c[:, :, None] * c[:, None, :])
        return q, dip, sec

    def velocity(self, points, strengths, opening: float = 0.5) -> np.ndarray:
        """The treecode's velocity at points (..., 3) (numpy; the kernel in model.py is the
        same walk), for tests."""
        pts = np.asarray(points, float).reshape(-1, 3)
        q, dip, sec = self.moments(strengths)
        s = self.sorted_strengths(strengths)
        out = np.zeros_like(pts)
        for k, x in enumerate(pts):
            i = 0
            while i < len(self.start):
                r = x - self.centre[i]
                if np.linalg.norm(r) * opening > max(self.size[i], self.core_max_m):
                    out[k] += multipole_velocity(r, q[i], dip[i], sec[i])
                    i = self.skip[i]
                elif self.leaf[i]:
                    a, b = self.start[i], self.end[i]
                    out[k] += s[a:b] @ d_over_r3(x - self.points[a:b], self.cores_m[a:b])
                    i = self.skip[i]
                else:
                    i += 1
        return out.reshape(np.shape(points))


def multipole_velocity(r: np.ndarray, q, dip, sec) -> np.ndarray:
    """Velocity at offset r (..., 3) from a group's centroid of its sources, to the
    quadrupole term: the Taylor series of K(r - d) = (r - d) / (4 pi |r - d|^3) in d,
    4 pi v = Q r / r^3 - (D / r^3 - 3 r (D.r) / r^5)
             - (3 / 2) (2 M r + tr(M) r) / r^5 + (15 / 2) r (r.M.r) / r^7."""
    rr = np.linalg.norm(r, axis=-1)[..., None]
    dr = np.einsum("...k,k->...", r, dip)[..., None]
    mr = np.einsum("kl,...l->...k", sec, r)
    rmr = np.einsum("...k,...k->...", r, mr)[..., None]
    v = (q * r / rr ** 3 - (dip / rr ** 3 - 3.0 * r * dr / rr ** 5)
         - 1.5 * (2.0 * mr + np.trace(sec) * r) / rr ** 5 + 7.5 * r * rmr / rr ** 7)
    return v / (4.0 * np.pi)


def d_over_r3(d, cores_m=None):
    """K(d) = d / (4 pi |d|^3), zero at d = 0; with `cores_m`, |d| is taken no smaller than
    the core (the field of a uniform ball of that radius)."""
    r = np.linalg.norm(d, axis=-1)
    if cores_m is not None:
        r = np.maximum(r, cores_m)
    r3 = r ** 3
    return d / (4.0 * np.pi * np.where(r3 > 0, r3, np.inf)[..., None])
