"""How much of a manoeuvre the hull spent in ice: metrics.nc's `ice_coverage_share`.

The hull's waterline (run.nc `hull_outline_*`, body frame) is placed at each sample by the
midship position and heading (`x0`, `y0`, `heading`), as the report draws it. A sample is
covered when every waterline point lies inside the ice region (ice.nc `region_outline_*`)
at least `COVERAGE_MARGIN_BEAMS` beams from its edges: inside the region eroded by a disc
of that radius, which for the axis-aligned rectangles of solver.ice.regions is the
rectangle shrunk by the margin on every side (exact), and for any simple polygon the
points inside it whose distance to every edge is at least the margin.

A tow in a channel (region kind `channel`) only needs ice ahead: a sample is covered when
the region reaches at least the margin beyond the bow along the heading; the channel's
width is not checked (its walls or the fitted width hold the floes).

Windows: a turn or zig-zag from the rudder execute to the end of the metrics window (the
first 360 deg of heading change, or the run's end if it stops short; a zig-zag to the run's
end); a tow over its load averaging window. Open water: NaN.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

COVERAGE_MARGIN_BEAMS = 2.0
TURN_WINDOW_DEG = 360.0


def hull_points_earth(run: xr.Dataset) -> np.ndarray:
    """The waterline points at every sample, earth frame: shape (time, hull_point, 2)."""
    hx = np.asarray(run["hull_outline_x"].values, float)
    hy = np.asarray(run["hull_outline_y"].values, float)
    psi = np.radians(np.asarray(run["heading"].values, float))[:, None]
    x0 = np.asarray(run["x0"].values, float)[:, None]
    y0 = np.asarray(run["y0"].values, float)[:, None]
    c, s = np.cos(psi), np.sin(psi)
    return np.stack([x0 + c * hx - s * hy, y0 + s * hx + c * hy], axis=-1)


def _edges(polygon: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Start and end points of the polygon's edges (closed or not), each shape (E, 2)."""
    p = np.asarray(polygon, float)
    if np.allclose(p[0], p[-1]):
        p = p[:-1]
    return p, np.roll(p, -1, axis=0)


def inside_with_margin(points: np.ndarray, polygon: np.ndarray, margin_m: float) -> np.ndarray:
    """True where a point (..., 2) lies inside the simple polygon (even-odd rule) and at
    least `margin_m` from each of its edges."""
    a, b = _edges(polygon)
    px, py = points[..., 0][..., None], points[..., 1][..., None]
    ax, ay, bx, by = a[:, 0], a[:, 1], b[:, 0], b[:, 1]
    # even-odd: edges straddling the point's y, crossed to the right of it
    straddle = (ay > py) != (by > py)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = ax + (py - ay) * (bx - ax) / (by - ay)
    inside = (np.sum(straddle & (px < x_cross), axis=-1) % 2) == 1
    # distance to each edge segment
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    u = np.clip(((px - ax) * dx + (py - ay) * dy) / np.where(length2 > 0, length2, 1.0), 0.0, 1.0)
    distance = np.hypot(px - (ax + u * dx), py - (ay + u * dy)).min(axis=-1)
    return inside & (distance >= margin_m)


def ahead_with_margin(run: xr.Dataset, polygon: np.ndarray, margin_m: float) -> np.ndarray:
    """True at samples where the region reaches at least `margin_m` beyond the bow, along
    the heading (the bow: the waterline point furthest ahead)."""
    psi = np.radians(np.asarray(run["heading"].values, float))
    e = np.stack([np.cos(psi), np.sin(psi)], axis=-1)                       # (time, 2)
    bow = np.einsum("tkd,td->tk", hull_points_earth(run), e).max(axis=1)
    reach = (np.asarray(polygon, float) @ e.T).max(axis=0)                  # region's furthest point
    return reach - bow >= margin_m


def coverage_window_s(run: xr.Dataset, execute_s: float, zigzag: bool,
                      averaging: tuple[float, float]) -> tuple[float, float]:
    """(start, end) of the window the share is taken over (see the module docstring)."""
    t = np.asarray(run["time"].values, float)
    if run.attrs.get("mode") == "tow":
        return averaging
    if zigzag:
        return execute_s, float(t[-1])
    heading = np.asarray(run["heading"].values, float)
    turned = np.abs(heading - np.interp(execute_s, t, heading))
    after = (t >= execute_s) & (turned >= TURN_WINDOW_DEG)
    if not after.any():
        return execute_s, float(t[-1])
    i = int(np.argmax(after))
    if i == 0 or turned[i - 1] >= TURN_WINDOW_DEG:
        return execute_s, float(t[i])
    f = (TURN_WINDOW_DEG - turned[i - 1]) / (turned[i] - turned[i - 1])
    return execute_s, float(t[i - 1] + f * (t[i] - t[i - 1]))


def ice_coverage_share(run: xr.Dataset, ice: xr.Dataset | None, region_kind: str | None,
                       window_s: tuple[float, float]) -> tuple[float, dict]:
    """The share of the window's samples at which the hull is covered (see the module
    docstring) and the attributes that say how it was taken. NaN in open water (no region)
    or where the window holds no sample."""
    beam = float(run.attrs["beam_m"])
    margin = COVERAGE_MARGIN_BEAMS * beam
    start, end = window_s
    chan = run.attrs.get("mode") == "tow" and region_kind == "channel"
    attrs = {"margin_beams": COVERAGE_MARGIN_BEAMS, "margin_m": margin, "beam_m": beam,
             "window_start_s": float(start), "window_end_s": float(end),
             "test": ("the region reaches the margin ahead of the bow (width not checked)" if chan
                      else "every hull waterline point inside the region, the margin from its edges")}
    if ice is None or region_kind in (None, "none") or "region_outline_x" not in ice:
        attrs["n_samples"] = 0
        return math.nan, attrs
    polygon = np.stack([ice["region_outline_x"].values, ice["region_outline_y"].values], axis=-1)
    t = np.asarray(run["time"].values, float)
    window = (t >= start - 1e-9) & (t <= end + 1e-9)
    attrs["n_samples"] = int(window.sum())
    if not window.any():
        return math.nan, attrs
    if chan:
        covered = ahead_with_margin(run, polygon, margin)
    else:
        covered = inside_with_margin(hull_points_earth(run), polygon, margin).all(axis=-1)
    return float(covered[window].mean()), attrs
