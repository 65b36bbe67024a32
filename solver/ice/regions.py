"""Ice regions in the earth-fixed frame.

Frame: x along the ship's approach course, y to port, z up, origin at the ship's
midship point on the waterline at t = 0 (the start position). Regions are axis-aligned
rectangles: a straight channel ahead of the ship (the V1 tow) or a field that holds the
whole turning manoeuvre (S, E, R). An optional ice-free rectangle (the patch around
the ship's start position) is kept clear of floes but counts as part of the region when
the concentration is computed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import CaseError

CHANNEL_KEYS = ("width_m", "length_m", "start_x_m", "centre_y_m", "walls")
OPTIONAL_KEYS = ("centre_y_m", "walls")
FIELD_KEYS = ("x_min_m", "x_max_m", "y_min_m", "y_max_m")


@dataclass(frozen=True)
class Rect:
    """Axis-aligned rectangle (m)."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    @property
    def width_x(self) -> float:
        return self.x_max - self.x_min

    @property
    def width_y(self) -> float:
        return self.y_max - self.y_min

    @property
    def area_m2(self) -> float:
        return self.width_x * self.width_y

    def outline(self) -> np.ndarray:
        """Counter-clockwise corners, shape (4, 2)."""
        return np.array([[self.x_min, self.y_min], [self.x_max, self.y_min],
                         [self.x_max, self.y_max], [self.x_min, self.y_max]])

    def intersection(self, other: Rect) -> Rect | None:
        r = Rect(max(self.x_min, other.x_min), min(self.x_max, other.x_max),
                 max(self.y_min, other.y_min), min(self.y_max, other.y_max))
        return r if r.x_max > r.x_min and r.y_max > r.y_min else None

    def contains_outline(self, outline: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """True where every vertex of outline (..., K, 2) lies inside, `margin` from the edges."""
        x, y = outline[..., 0], outline[..., 1]
        inside = ((x >= self.x_min + margin) & (x <= self.x_max - margin)
                  & (y >= self.y_min + margin) & (y <= self.y_max - margin))
        return inside.all(axis=-1)


def check_region(region: dict, path: str = "ice.region") -> None:
    """Each kind takes exactly its own keys; bounds must be ordered."""
    own, other = (CHANNEL_KEYS, FIELD_KEYS) if region["kind"] == "channel" else (FIELD_KEYS, CHANNEL_KEYS)
    for key in other:
        if key in region:
            raise CaseError(f"{path}.{key}", f"not a key of a {region['kind']} region; "
                            f"allowed keys: kind, {', '.join(own)}")
    for key in own:
        if key not in region and key not in OPTIONAL_KEYS:
            raise CaseError(path, f"missing required key {key!r} of a {region['kind']} region")
    if region["kind"] == "field":
        _check_bounds(region, path)


def _check_bounds(rect: dict, path: str) -> None:
    for lo, hi in (("x_min_m", "x_max_m"), ("y_min_m", "y_max_m")):
        if not rect[hi] > rect[lo]:
            raise CaseError(f"{path}.{hi}", f"{rect[hi]:g} must be greater than {lo} "
                            f"({rect[lo]:g}); allowed range {hi} > {rect[lo]:g}")


def check_patch(patch: dict | None, path: str = "ice.ice_free_patch") -> None:
    if patch is not None:
        _check_bounds(patch, path)


def region_rect(region: dict) -> Rect:
    """The rectangle of a validated `ice.region` config.

    channel: `width_m` wide, `length_m` long, from x = `start_x_m`, centred on y = `centre_y_m` (default 0);
    field: explicit bounds `x_min_m`, `x_max_m`, `y_min_m`, `y_max_m`.
    """
    if region["kind"] == "channel":
        half = 0.5 * region["width_m"]
        y0 = region.get("centre_y_m", 0.0)
        x0 = region["start_x_m"]
        return Rect(x0, x0 + region["length_m"], y0 - half, y0 + half)
    return Rect(region["x_min_m"], region["x_max_m"], region["y_min_m"], region["y_max_m"])


def patch_rect(patch: dict | None) -> Rect | None:
    """The ice-free rectangle of a validated `ice.ice_free_patch` config, or None."""
    if patch is None:
        return None
    return Rect(patch["x_min_m"], patch["x_max_m"], patch["y_min_m"], patch["y_max_m"])
