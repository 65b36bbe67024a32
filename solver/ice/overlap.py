"""Exact overlap tests between floes, vectorised over many pairs (and, for the packer's few
pairs a trial, a scalar twin of the regular-polygon test).

Convex polygons use the separating axis theorem (Gottschalk, Lin & Manocha 1996, "OBBTree";
Ericson 2005, *Real-Time Collision Detection*, sec. 5.2.1): two convex polygons are disjoint
if and only if their projections on the normal of some edge of either polygon are
disjoint. The largest projection gap over those normals is a lower bound of the true
distance, so demanding a gap of at least `clearance_m` keeps every pair at least that far
apart. Circles are compared by the distance of their centres.
"""

from __future__ import annotations

import math

import numpy as np


def _edge_normals(poly: np.ndarray) -> np.ndarray:
    """Unit outward normals (..., K, 2) of the edges of counter-clockwise polygons (..., K, 2)."""
    edge = np.roll(poly, -1, axis=-2) - poly
    normal = np.stack((edge[..., 1], -edge[..., 0]), axis=-1)
    return normal / np.linalg.norm(normal, axis=-1, keepdims=True)


def polygons_overlap(a: np.ndarray, b: np.ndarray, clearance_m: float = 0.0) -> np.ndarray:
    """True where convex polygons a (..., Ka, 2) and b (..., Kb, 2) are closer than clearance_m.

    Both must be counter-clockwise; leading dimensions broadcast.
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    lead = np.broadcast_shapes(a.shape[:-2], b.shape[:-2])
    a = np.broadcast_to(a, lead + a.shape[-2:])
    b = np.broadcast_to(b, lead + b.shape[-2:])
    axes = np.concatenate((_edge_normals(a), _edge_normals(b)), axis=-2)  # (..., M, 2)
    proj_a = np.einsum("...kd,...md->...mk", a, axes)
    proj_b = np.einsum("...kd,...md->...mk", b, axes)
    gap = np.maximum(proj_b.min(-1) - proj_a.max(-1), proj_a.min(-1) - proj_b.max(-1))
    return ~(gap >= clearance_m).any(axis=-1)


def circles_overlap(ax, ay, ar, bx, by, br, clearance_m: float = 0.0) -> np.ndarray:
    """True where circles (ax, ay, ar) and (bx, by, br) are closer than clearance_m."""
    return np.hypot(np.subtract(ax, bx), np.subtract(ay, by)) < np.add(ar, br) + clearance_m


def circle_rect_overlap(x, y, r, rect, clearance_m: float = 0.0) -> np.ndarray:
    """True where circles of radius r centred at (x, y) come closer than clearance_m to rect."""
    dx = np.maximum.reduce([rect.x_min - np.asarray(x, float), np.zeros_like(x, float),
                            np.asarray(x, float) - rect.x_max])
    dy = np.maximum.reduce([rect.y_min - np.asarray(y, float), np.zeros_like(y, float),
                            np.asarray(y, float) - rect.y_max])
    return np.hypot(dx, dy) < r + clearance_m


def regular_polygons_overlap(dx, dy, theta_a, theta_b, n_sides: int, circumradius_m: float,
                             clearance_m: float = 0.0) -> np.ndarray:
    """Separating-axis test for pairs of equal regular n-gons, in closed form.

    Polygon a (orientation theta_a) sits at the origin, b (theta_b) at (dx, dy); vertices
    lie at theta + pi/n + 2 pi k/n, so edge normals point at theta + 2 pi k/n. Along a unit
    axis e a spans [-h_a(-e), h_a(e)] and b spans [d.e - h_b(-e), d.e + h_b(e)], with the
    support function h(e) = R cos(u), u the angle from e to the nearest vertex. Along a's
    own normals h_a = r_in = R cos(pi/n) and h_a(-e) = R for odd n (a vertex), r_in for even
    n; and b's support is the same for all n of a's normals, since they differ by whole
    periods 2 pi/n. So each pair needs four support values, and the gaps along the 2 n
    candidate axes follow. Returns True where the pair is closer than clearance_m; inputs
    broadcast to the pair shape.
    """
    dx, dy, theta_a, theta_b = np.broadcast_arrays(*(np.asarray(v, float)
                                                     for v in (dx, dy, theta_a, theta_b)))
    n, r = n_sides, circumradius_m
    period = 2.0 * np.pi / n
    r_in = r * np.cos(np.pi / n)
    h_back = r if n % 2 else r_in

    def support(angle_from_normal):
        w = np.mod(angle_from_normal - np.pi / n, period)
        return r * np.cos(np.minimum(w, period - w))

    rel = theta_a - theta_b
    hb_plus, hb_minus = support(rel), support(rel + np.pi)      # b along +-(a's normals)
    ha_plus, ha_minus = support(-rel), support(np.pi - rel)     # a along +-(b's normals)
    k = period * np.arange(n)
    alpha_a, alpha_b = theta_a[..., None] + k, theta_b[..., None] + k
    dn_a = dx[..., None] * np.cos(alpha_a) + dy[..., None] * np.sin(alpha_a)
    dn_b = dx[..., None] * np.cos(alpha_b) + dy[..., None] * np.sin(alpha_b)
    gap_a = np.maximum(dn_a - r_in - hb_minus[..., None], -dn_a - h_back - hb_plus[..., None])
    gap_b = np.maximum(dn_b - ha_plus[..., None] - h_back, -dn_b - ha_minus[..., None] - r_in)
    separated = (gap_a >= clearance_m).any(-1) | (gap_b >= clearance_m).any(-1)
    return ~separated


class RegularPolygonPair:
    """`regular_polygons_overlap` for one pair at a time, on Python floats.

    The packer tests a handful of pairs per trial, where numpy's per-call overhead costs far
    more than the arithmetic. This twin does the same operations in the same order, with the
    shape's constants computed once and each floe's edge normals (`axes`) kept with the floe,
    so its decisions are bit for bit those of the vectorised test, given that math.cos and
    math.sin round as numpy's float64 ones do (the C library's both, with the pinned numpy;
    tests/ice/test_geometry.py checks). It stops at the first separating axis.
    """

    def __init__(self, n_sides: int, circumradius_m: float, clearance_m: float = 0.0):
        n, r = n_sides, circumradius_m
        self.r, self.clearance_m = r, clearance_m
        self.period = 2.0 * np.pi / n
        self.half_step = np.pi / n
        self.r_in = float(r * np.cos(np.pi / n))
        self.h_back = r if n % 2 else self.r_in
        self.normal_angles = (self.period * np.arange(n)).tolist()

    def axes(self, theta: float) -> tuple[tuple[float, float], ...]:
        """(cos, sin) of the edge normals of a floe turned by theta."""
        angles = [theta + k for k in self.normal_angles]
        return tuple(zip(map(math.cos, angles), map(math.sin, angles)))

    def _support(self, angle_from_normal: float) -> float:
        period = self.period
        w = (angle_from_normal - self.half_step) % period  # Python's % rounds as np.mod
        return self.r * math.cos(min(w, period - w))

    def overlap(self, dx: float, dy: float, theta_a: float, axes_a, theta_b: float, axes_b) -> bool:
        """True where a (at the origin) and b (at dx, dy) are closer than the clearance."""
        c, r_in, h_back, support = self.clearance_m, self.r_in, self.h_back, self._support
        rel = theta_a - theta_b
        hb_plus, hb_minus = support(rel), support(rel + math.pi)
        for cos_k, sin_k in axes_a:
            dn = dx * cos_k + dy * sin_k
            if dn - r_in - hb_minus >= c or -dn - h_back - hb_plus >= c:
                return False
        ha_plus, ha_minus = support(-rel), support(math.pi - rel)
        for cos_k, sin_k in axes_b:
            dn = dx * cos_k + dy * sin_k
            if dn - ha_plus - h_back >= c or -dn - ha_minus - r_in >= c:
                return False
        return True
