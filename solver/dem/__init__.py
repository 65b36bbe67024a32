"""The floe DEM (Warp): rigid prism floes with buoyancy, drag and contacts.

`FloeDEM` holds and steps the floes; `dem_from_case` builds one from a case and its ice.nc.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .model import ContactSettings, DivergenceError, FloeDEM, WaterSettings, default_device, sharp_edge_points

__all__ = ["ContactSettings", "DivergenceError", "FloeDEM", "WaterSettings", "default_device",
           "dem_from_case", "sharp_edge_points"]


def dem_from_case(case: dict, ice: xr.Dataset, device: str | None = None) -> FloeDEM:
    """The DEM of a validated case's floes (from its ice.nc), contact, water and dem settings.

    Floes start level and at rest, floating at their draft. `device`: None takes the case's
    `dem.device` (auto: CUDA where there is a GPU)."""
    dem_cfg = case["dem"]
    if device is None and dem_cfg["device"] != "auto":
        device = "cuda:0" if dem_cfg["device"] == "cuda" else "cpu"
    n_floes = ice.sizes["floe"]
    density = case["ice"]["density_kg_m3"] if case.get("ice") else 900.0
    dem = FloeDEM(np.column_stack([ice.x.values, ice.y.values]) if n_floes else np.zeros((0, 2)),
                   ice.orientation.values, ice.n_sides.values if n_floes else np.zeros(0, int),
                   ice.circumradius.values, ice.thickness.values, density,
                   contact=ContactSettings.from_case(case["contact"]),
                   water=WaterSettings.from_case(case["water"]), device=device,
                   dt=dem_cfg["time_step_s"], dt_safety=dem_cfg["time_step_safety"])
    dem.set_rest_speed(dem_cfg["rest_speed_m_s"])
    return dem
