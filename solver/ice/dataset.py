"""The ice field as an xarray Dataset (the `ice.nc` file), CF-style units on everything."""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from .injector import IceField

FRAME = ("earth-fixed: x along the ship's approach course, y to port, z up; origin at the "
         "ship's midship point on the waterline at t = 0")


def _var(dims, data, units, long_name, **extra):
    return xr.Variable(dims, data, {"units": units, "long_name": long_name, **extra})


def ice_dataset(field: IceField, case: dict, provenance: dict) -> xr.Dataset:
    """Per-floe state and outline, the region and patch outlines, and the field's attributes.

    The file records what made it: the case id, the realization and the ice section (JSON
    in attribute `ice_config`), not the rest of the case: cases that differ only in the ship,
    contact or manoeuvre get the same field and the same `ice_config`.
    `provenance` holds the `provenance_*` attributes.
    """
    n, shape = field.n_floes, field.shape
    outline = shape.outline(field.x_m, field.y_m, field.theta_rad).reshape(n, -1, 2)
    area = np.full(n, shape.area_m2)
    data = {
        "x": _var("floe", field.x_m, "m", "floe centre x"),
        "y": _var("floe", field.y_m, "m", "floe centre y"),
        "orientation": _var("floe", field.theta_rad, "rad",
                            "floe orientation, counter-clockwise from +x (an edge normal on +x at 0)"),
        "thickness": _var("floe", np.full(n, field.thickness_m), "m", "floe thickness"),
        "top_area": _var("floe", area, "m2", "floe top area"),
        "mass": _var("floe", area * field.thickness_m * field.density_kg_m3, "kg", "floe mass"),
        "circumradius": _var("floe", np.full(n, shape.circumradius_m), "m",
                             "circumradius (the exact radius for circles)"),
        "n_sides": _var("floe", np.full(n, shape.n_sides, dtype=np.int32), "1",
                        "number of sides (0 for a circle)"),
        "shape": _var("floe", np.array([shape.kind] * n, dtype=object), "1", "floe shape"),
        "outline_x": _var(("floe", "vertex"), outline[..., 0], "m",
                          "outline vertex x, counter-clockwise, NaN-padded"
                          + ("; circles: inscribed polygon" if shape.is_circle else "")),
        "outline_y": _var(("floe", "vertex"), outline[..., 1], "m",
                          "outline vertex y, counter-clockwise, NaN-padded"),
        "region_outline_x": _var("region_vertex", field.region.outline()[:, 0], "m", "region outline x"),
        "region_outline_y": _var("region_vertex", field.region.outline()[:, 1], "m", "region outline y"),
    }
    if field.patch is not None:
        data["patch_outline_x"] = _var("patch_vertex", field.patch.outline()[:, 0], "m",
                                       "ice-free patch outline x")
        data["patch_outline_y"] = _var("patch_vertex", field.patch.outline()[:, 1], "m",
                                       "ice-free patch outline y")
    ice = case["ice"]
    attrs = {
        "title": "brash ice field",
        "Conventions": "CF-1.10",
        "frame": FRAME,
        "case_id": case.get("id", ""),
        "realization": int(case.get("realization", 0)),
        "seed": int(field.seed),
        "floe_shape": shape.kind,
        "floe_n_sides": int(shape.n_sides),
        "floe_area_m2": shape.area_m2,
        "floe_circumradius_m": shape.circumradius_m,
        "floe_thickness_m": field.thickness_m,
        "ice_density_kg_m3": field.density_kg_m3,
        "n_floes": int(n),
        "region_kind": ice["region"]["kind"],
        "region_area_m2": field.region.area_m2,
        "ice_free_patch_area_m2": 0.0 if field.patch is None else field.patch.area_m2,
        "target_concentration": float(field.target_concentration),
        "achieved_concentration": float(field.achieved_concentration),
        "orientation_deg": float(ice["orientation_deg"]),
        "orientation_spread_deg": float(ice["orientation_spread_deg"]),
        "orientation_circular_std_deg": _circular_std_deg(field.theta_rad, shape.rotational_period_rad),
    }
    attrs.update({f"packing_{k}": (v if not isinstance(v, bool) else int(v))
                  for k, v in field.packing.items()})
    attrs["ice_config"] = json.dumps(ice, sort_keys=True)
    attrs.update(provenance)
    return xr.Dataset(data, attrs=attrs)


def _circular_std_deg(theta: np.ndarray, period: float) -> float:
    """Circular standard deviation of orientations taken modulo the shape's symmetry period."""
    if len(theta) == 0:
        return 0.0
    z = np.exp(1j * theta * (2.0 * math.pi / period)).mean()
    r = min(abs(z), 1.0)
    if r <= 0:
        return float("inf")
    return float(math.degrees(math.sqrt(-2.0 * math.log(r)) * period / (2.0 * math.pi)))


def open_water_dataset(case: dict, provenance: dict) -> xr.Dataset:
    """An ice.nc with no floes, for open-water cases (`ice: null`)."""
    data = {name: _var("floe", np.empty(0), units, long_name) for name, units, long_name in (
        ("x", "m", "floe centre x"), ("y", "m", "floe centre y"),
        ("orientation", "rad", "floe orientation"), ("thickness", "m", "floe thickness"),
        ("top_area", "m2", "floe top area"), ("mass", "kg", "floe mass"),
        ("circumradius", "m", "circumradius"))}
    attrs = {"title": "brash ice field (open water: no floes)", "Conventions": "CF-1.10",
             "frame": FRAME, "case_id": case.get("id", ""),
             "realization": int(case.get("realization", 0)), "n_floes": 0,
             "region_kind": "none", "region_area_m2": 0.0, "target_concentration": 0.0,
             "achieved_concentration": 0.0, "ice_config": "null"}
    attrs.update(provenance)
    return xr.Dataset(data, attrs=attrs)
