"""Packing methods that place non-overlapping floes of one shape in a region.

* `place_random` — random sequential addition (RSA; Feder 1980, J. Theor. Biol. 87, 237):
  uniform random centres and orientations, each kept only if it overlaps nothing placed
  before. Truly random fields, but it jams near 50 % cover (disks 54.7 %, randomly
  oriented squares about 52 %), and the number of tries explodes well before that.
* `lattice_sites` + `relax` — an even lattice of the shape's own tiling (square grid for
  squares, the alternating up/down tiling for triangles, hexagonal for circles and other
  polygons), spaced to the target cover, then shaken by hard-particle Monte Carlo moves
  (Metropolis et al. 1953, the hard-disk case): each trial move shifts a floe by up to
  `step` in x and y and redraws its orientation within the spread, and is accepted only if
  the floe stays in the region, out of the ice-free patch and clear of its neighbours.
  Reaches any cover the tiling allows (squares and triangles up to 100 %, circles 90.7 %).

Every placement and every accepted move passes the same exact overlap test
(`FloeSet.admissible`), so no method can produce overlapping floes.
"""

from __future__ import annotations

import math
from array import array
from dataclasses import dataclass

import numpy as np

from .overlap import RegularPolygonPair, circle_rect_overlap, polygons_overlap
from .regions import Rect
from .shapes import FloeShape


class PackingError(RuntimeError):
    """A packing method could not place the requested floes."""


class FloeSet:
    """Floes of one shape placed in a region, with a uniform cell grid for neighbour look-up.

    The cell size is the largest centre distance at which two floes can touch (2 R plus the
    clearance), so a floe's possible contacts all lie in the 3 x 3 cells around it.
    `admissible` sees only a handful of neighbours a call, too few for numpy to pay, so it
    works on Python floats: the centres and orientations live in compact `array`s (which
    `x`, `y` and `theta` view as numpy arrays), each floe's edge normals in a list.
    """

    def __init__(self, shape: FloeShape, region: Rect, patch: Rect | None,
                 clearance_m: float, capacity: int):
        self.shape, self.region, self.patch = shape, region, patch
        self.clearance_m = clearance_m
        self._x, self._y, self._theta = (array("d", bytes(8 * capacity)) for _ in range(3))
        self.x, self.y, self.theta = (np.frombuffer(a) for a in (self._x, self._y, self._theta))
        self._axes: list = [None] * capacity
        self.n = 0
        self.cell_m = 2.0 * shape.circumradius_m + clearance_m
        # Cell (i, j) has key i * stride + j: wide enough that the 3 x 3 blocks around
        # points of the region (j = -1 .. ny + 1) never alias.
        self._stride = math.floor(region.width_y / self.cell_m) + 4
        self._cells: dict[int, list[int]] = {}
        self._pair = (None if shape.is_circle else
                      RegularPolygonPair(shape.n_sides, shape.circumradius_m, clearance_m))
        self._last_axes: tuple = (None, None)  # (theta, axes) of the last pair-tested trial
        self._r, self._r_in = shape.circumradius_m, shape.inradius_m
        # Squared centre distances: below the first the inscribed circles overlap, from the
        # second on the circumscribed ones are clear.
        self._touch2 = (2.0 * self._r_in + clearance_m) ** 2
        self._reach2 = (2.0 * self._r + clearance_m) ** 2

    def _key(self, x: float, y: float) -> int:
        i = math.floor((x - self.region.x_min) / self.cell_m)
        j = math.floor((y - self.region.y_min) / self.cell_m)
        return i * self._stride + j

    def _edge_axes(self, theta: float):
        """Edge normals of a floe turned by theta; the last trial's are reused on its move."""
        if self._pair is None:
            return None
        last_theta, axes = self._last_axes
        return axes if theta == last_theta else self._pair.axes(theta)

    def neighbours(self, x: float, y: float) -> list[list[int]]:
        """The non-empty cells (lists of floe indices) of the 3 x 3 block around (x, y)."""
        k, s = self._key(x, y), self._stride
        keys = (k - s - 1, k - s, k - s + 1, k - 1, k, k + 1, k + s - 1, k + s, k + s + 1)
        return [cell for cell in map(self._cells.get, keys) if cell]

    def admissible(self, x: float, y: float, theta: float, exclude: int = -1) -> bool:
        """Inside the region, clear of the patch and of every other floe (by the clearance).

        Cheap bounds first: the inscribed circle (radius r_in) lies inside the floe and the
        circumscribed one (R) around it, so only pairs whose centres are between 2 r_in and
        2 R apart need the exact separating-axis test (`RegularPolygonPair`, the scalar twin
        of `regular_polygons_overlap`).
        """
        shape, c, reg = self.shape, self.clearance_m, self.region
        r, r_in = self._r, self._r_in
        margin = min(x - reg.x_min, reg.x_max - x, y - reg.y_min, reg.y_max - y)
        if margin < r_in:
            return False
        if margin < r and not reg.contains_outline(shape.outline(x, y, theta)):
            return False
        if self.patch is not None:
            p = self.patch
            dist = math.hypot(max(p.x_min - x, 0.0, x - p.x_max), max(p.y_min - y, 0.0, y - p.y_max))
            if dist < r_in + c:
                return False
            if dist < r + c and polygons_overlap(shape.outline(x, y, theta), p.outline(), c):
                return False
        xs, ys, touch2, reach2 = self._x, self._y, self._touch2, self._reach2
        band = []
        for cell in self.neighbours(x, y):
            for k in cell:
                dx, dy = xs[k] - x, ys[k] - y
                d2 = dx * dx + dy * dy
                if d2 < reach2 and k != exclude:
                    if d2 < touch2:
                        return False
                    band.append((dx, dy, k))
        if not band or self._pair is None:
            return True
        overlap, thetas, axes_of = self._pair.overlap, self._theta, self._axes
        axes = self._edge_axes(theta)
        self._last_axes = (theta, axes)
        for dx, dy, k in band:
            if overlap(dx, dy, theta, axes, thetas[k], axes_of[k]):
                return False
        return True

    def add(self, x: float, y: float, theta: float) -> None:
        i = self.n
        self._set(i, x, y, theta)
        self._cells.setdefault(self._key(x, y), []).append(i)
        self.n += 1

    def move(self, i: int, x: float, y: float, theta: float) -> None:
        old, new = self._key(self._x[i], self._y[i]), self._key(x, y)
        if old != new:
            self._cells[old].remove(i)
            self._cells.setdefault(new, []).append(i)
        self._set(i, x, y, theta)

    def _set(self, i: int, x: float, y: float, theta: float) -> None:
        self._x[i], self._y[i], self._theta[i] = x, y, theta
        self._axes[i] = self._edge_axes(float(theta))

    def centre(self, i: int) -> tuple[float, float]:
        """Floe i's centre, as Python floats."""
        return self._x[i], self._y[i]

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.x[: self.n].copy(), self.y[: self.n].copy(), self.theta[: self.n].copy()


def place_random(floes: FloeSet, n_target: int, rng: np.random.Generator,
                 theta_mean: float, spread_rad: float, max_tries_per_floe: int = 200) -> int:
    """Random sequential addition up to `n_target` floes; returns the number of tries.

    Raises PackingError when the tries run out (the field is jammed or nearly so).
    """
    reg, r_in = floes.region, floes.shape.inradius_m
    budget = max_tries_per_floe * max(n_target, 1)
    tries = 0
    while floes.n < n_target:
        if tries >= budget:
            raise PackingError(f"random placement jammed at {floes.n} of {n_target} floes "
                               f"after {tries} tries")
        batch = 4096
        xs = rng.uniform(reg.x_min + r_in, reg.x_max - r_in, batch)
        ys = rng.uniform(reg.y_min + r_in, reg.y_max - r_in, batch)
        ts = theta_mean + rng.uniform(-0.5, 0.5, batch) * spread_rad
        for x, y, t in zip(xs.tolist(), ys.tolist(), ts.tolist()):
            tries += 1
            if floes.admissible(x, y, t):
                floes.add(x, y, t)
                if floes.n == n_target:
                    break
    return tries


@dataclass(frozen=True)
class Lattice:
    """A periodic tiling at touching spacing: lattice vectors and a basis of (dx, dy, dtheta).

    `neighbour_m` is the distance between the centres of touching neighbours; scaling all
    positions by f > 1 opens a gap of (f - 1) * neighbour_m between them.
    """

    a1: tuple[float, float]
    a2: tuple[float, float]
    basis: tuple[tuple[float, float, float], ...]
    neighbour_m: float

    def cover(self, floe_area_m2: float) -> float:
        """Fraction of the plane the touching tiling covers: n_basis a / |a1 x a2|."""
        cell = abs(self.a1[0] * self.a2[1] - self.a1[1] * self.a2[0])
        return len(self.basis) * floe_area_m2 / cell


def shape_lattice(shape: FloeShape) -> Lattice:
    """The tiling used for each shape (positions for orientation 0)."""
    r = shape.circumradius_m
    if shape.n_sides == 4:
        s = shape.side_m
        return Lattice((s, 0.0), (0.0, s), ((0.0, 0.0, 0.0),), s)
    if shape.n_sides == 3:
        # Strips of alternating left- and right-pointing triangles sharing edges:
        # the right-pointing one is the left-pointing one turned by 60 deg.
        a = shape.side_m
        return Lattice((0.0, a), (1.5 * r, 0.5 * a),
                       ((0.0, 0.0, 0.0), (-0.5 * r, 0.5 * a, math.pi / 3.0)), r)
    # Hexagonal packing of the circumscribed circles (circles, and polygons of 5+ sides).
    d = 2.0 * r
    return Lattice((d, 0.0), (0.5 * d, 0.5 * math.sqrt(3.0) * d), ((0.0, 0.0, 0.0),), d)


def lattice_sites(floes: FloeSet, lattice: Lattice, scale: float, theta0: float,
                  offset: tuple[float, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centres and orientations of the lattice sites, scaled by `scale` and turned by theta0,
    whose floe lies wholly in the region and clear of the patch."""
    reg = floes.region
    c, s = math.cos(theta0), math.sin(theta0)
    a1 = np.array([c * lattice.a1[0] - s * lattice.a1[1], s * lattice.a1[0] + c * lattice.a1[1]])
    a2 = np.array([c * lattice.a2[0] - s * lattice.a2[1], s * lattice.a2[0] + c * lattice.a2[1]])
    a1, a2 = scale * a1, scale * a2
    # Integer ranges covering the region's bounding box in lattice coordinates.
    corners = reg.outline() - np.array([reg.x_min, reg.y_min])
    inv = np.linalg.inv(np.column_stack((a1, a2)))
    ij = corners @ inv.T
    lo, hi = np.floor(ij.min(0)) - 2, np.ceil(ij.max(0)) + 2
    ii, jj = np.meshgrid(np.arange(lo[0], hi[0] + 1), np.arange(lo[1], hi[1] + 1), indexing="ij")
    base = ii.ravel()[:, None] * a1 + jj.ravel()[:, None] * a2
    xs, ys, ts = [], [], []
    for dx, dy, dt in lattice.basis:
        d = scale * np.array([c * dx - s * dy, s * dx + c * dy])
        p = base + d + np.array([reg.x_min + offset[0], reg.y_min + offset[1]])
        xs.append(p[:, 0])
        ys.append(p[:, 1])
        ts.append(np.full(len(p), theta0 + dt))
    x, y, t = np.concatenate(xs), np.concatenate(ys), np.concatenate(ts)
    keep = _inside_and_clear(floes, x, y, t)
    order = np.lexsort((x[keep], y[keep]))
    return x[keep][order], y[keep][order], t[keep][order]


def _inside_and_clear(floes: FloeSet, x, y, theta) -> np.ndarray:
    shape, reg, patch, c = floes.shape, floes.region, floes.patch, floes.clearance_m
    r = shape.circumradius_m
    if shape.is_circle:
        ok = (x >= reg.x_min + r) & (x <= reg.x_max - r) & (y >= reg.y_min + r) & (y <= reg.y_max - r)
        if patch is not None:
            ok &= ~circle_rect_overlap(x, y, r, patch, c)
        return ok
    outline = shape.outline(x, y, theta)
    ok = reg.contains_outline(outline)
    if patch is not None:
        # The exact test only for the sites near the patch: a floe whose centre is more
        # than 2 R + c beyond the patch's box along x or y is separated along that patch
        # edge's normal by more than c (its vertices lie within R of the centre), which is
        # one of the test's axes, so the test passes it anyway (R of slack for rounding).
        near = ok & ~_beyond_box(x, y, 2.0 * r + c, patch)
        ok[near] = ~polygons_overlap(outline[near], patch.outline()[None], c)
    return ok


def _beyond_box(x, y, gap_m: float, rect: Rect) -> np.ndarray:
    """True where (x, y) lies more than gap_m outside rect along x or along y."""
    return ((x < rect.x_min - gap_m) | (x > rect.x_max + gap_m)
            | (y < rect.y_min - gap_m) | (y > rect.y_max + gap_m))


def relax(floes: FloeSet, sweeps: int, step_m: float, rng: np.random.Generator,
          theta_home: np.ndarray, spread_rad: float) -> float:
    """Hard-particle Monte Carlo: `sweeps` passes over the floes in random order.

    Each trial shifts a floe by U(-step, step) in x and y and gives it the orientation
    theta_home + U(-spread/2, spread/2); it is kept only if admissible. Returns the
    fraction of trials accepted.
    """
    if sweeps == 0 or floes.n == 0:
        return 0.0
    accepted = 0
    home = theta_home.tolist()
    for _ in range(sweeps):
        order = rng.permutation(floes.n).tolist()
        dx, dy = rng.uniform(-step_m, step_m, (2, floes.n)).tolist()
        dt = (rng.uniform(-0.5, 0.5, floes.n) * spread_rad).tolist()
        for k, i in enumerate(order):
            x0, y0 = floes.centre(i)
            x, y = x0 + dx[k], y0 + dy[k]
            t = home[i] + dt[k]
            if floes.admissible(x, y, t, exclude=i):
                floes.move(i, x, y, t)
                accepted += 1
    return accepted / (sweeps * floes.n)
