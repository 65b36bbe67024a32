"""How large a sweep's ice field must be: the rectangle its manoeuvres cover in open water.

Each case of the sweep is run without ice (the ship equations only, a second or two each).
Its hull waterline, placed along the track as solver.post.coverage places it, is taken over
the window the coverage share is measured on (rudder execute to 360 deg of heading change;
a zig-zag to its end); the field is the bounding rectangle of all the cases' windows,
padded by the coverage margin (2 beams) and by an allowance for the paths in ice, which
differ from the open-water ones. In ice the reference study's turns are tighter (R 35 deg:
tactical diameter 31.8 m in ice, 37.2 m in open water), so the far sides of the open-water
rectangle bound them; the allowance covers drift and the near sides. The coverage share in
metrics.nc is the check that the field held the manoeuvre in ice.
"""

from __future__ import annotations

import copy
import io
import math
from dataclasses import dataclass

import numpy as np

from ..simulate import simulate_case
from .coverage import COVERAGE_MARGIN_BEAMS, coverage_window_s, hull_points_earth
from .metrics import execute_time_s

ALLOWANCE_M = 2.0   # beyond the margin, for the paths in ice; see the module docstring


@dataclass(frozen=True)
class Extent:
    x_min_m: float
    x_max_m: float
    y_min_m: float
    y_max_m: float

    def area_m2(self) -> float:
        return (self.x_max_m - self.x_min_m) * (self.y_max_m - self.y_min_m)

    def padded(self, pad_m: float) -> Extent:
        return Extent(self.x_min_m - pad_m, self.x_max_m + pad_m, self.y_min_m - pad_m, self.y_max_m + pad_m)

    def rounded_out(self, step_m: float = 1.0) -> Extent:
        return Extent(math.floor(self.x_min_m / step_m) * step_m, math.ceil(self.x_max_m / step_m) * step_m,
                      math.floor(self.y_min_m / step_m) * step_m, math.ceil(self.y_max_m / step_m) * step_m)


def open_water_extent(case: dict) -> tuple[Extent, float]:
    """The hull's bounding rectangle over the coverage window of the case run without ice,
    and its beam (m)."""
    dry = copy.deepcopy(case)
    dry["ice"] = None
    run = simulate_case(dry, None, progress_stream=io.StringIO())
    zigzag = bool(dry["manoeuvre"].get("zigzag_deg"))
    start, end = coverage_window_s(run, execute_time_s(run), zigzag, (0.0, 0.0))
    t = np.asarray(run["time"].values, float)
    window = (t >= start - 1e-9) & (t <= end + 1e-9)
    points = hull_points_earth(run)[window].reshape(-1, 2)
    lo, hi = points.min(axis=0), points.max(axis=0)
    return Extent(lo[0], hi[0], lo[1], hi[1]), float(run.attrs["beam_m"])


def sweep_extent(cases: list[dict], allowance_m: float = ALLOWANCE_M) -> tuple[Extent, Extent]:
    """(the union of the cases' open-water rectangles, that padded by the coverage margin and
    `allowance_m` and rounded out to whole metres): the field one sweep needs."""
    boxes, beams = zip(*(open_water_extent(c) for c in cases))
    union = Extent(min(b.x_min_m for b in boxes), max(b.x_max_m for b in boxes),
                   min(b.y_min_m for b in boxes), max(b.y_max_m for b in boxes))
    pad = COVERAGE_MARGIN_BEAMS * max(beams) + allowance_m
    return union, union.padded(pad).rounded_out()
