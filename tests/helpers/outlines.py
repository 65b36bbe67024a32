"""Independent geometry checks of an ice.nc's floe outlines with shapely (not the injector's
own overlap code)."""

from __future__ import annotations

import numpy as np
import shapely
import xarray as xr


def floe_polygons(ds: xr.Dataset) -> np.ndarray:
    """shapely polygons from the file's outline_x/outline_y (NaN padding dropped)."""
    polys = []
    for xs, ys in zip(ds.outline_x.values, ds.outline_y.values):
        keep = ~np.isnan(xs)
        polys.append(shapely.Polygon(np.column_stack((xs[keep], ys[keep]))))
    return np.array(polys, dtype=object)


def region_polygon(ds: xr.Dataset) -> shapely.Polygon:
    return shapely.Polygon(np.column_stack((ds.region_outline_x, ds.region_outline_y)))


def overlapping_pairs(polys: np.ndarray) -> list[tuple[int, int, float]]:
    """Pairs of distinct floes whose outlines share area (or touch), with the shared area."""
    tree = shapely.STRtree(polys)
    left, right = tree.query(polys, predicate="intersects")
    pairs = [(i, j) for i, j in zip(left, right) if i < j]
    return [(i, j, shapely.intersection(polys[i], polys[j]).area) for i, j in pairs]


def outline_concentration(ds: xr.Dataset) -> float:
    """Cover recomputed from the outlines clipped to the region, over the region's area.

    Circles' outlines are inscribed 64-gons, 0.16 % smaller than the circles: that
    understates a circle field's cover by at most 0.0016 c.
    """
    region = region_polygon(ds)
    polys = floe_polygons(ds)
    return float(shapely.area(shapely.intersection(polys, region)).sum() / region.area)
