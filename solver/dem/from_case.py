"""The DEM of a case: its device (`case_device`) and its floes from ice.nc (`dem_from_case`)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from .floe_dem import FloeDEM
from .model import ContactSettings, WaterSettings, check_device


def case_device(case: dict) -> str | None:
    """The Warp device of a validated case's `dem.device` (None for auto: the GPU where there
    is one); a CaseError if it asks for CUDA on a machine without a GPU."""
    given = case["dem"]["device"]
    device = {"auto": None, "cpu": "cpu", "cuda": "cuda:0"}[given]
    return device and check_device(device, "dem.device", given)


def dem_from_case(case: dict, ice: xr.Dataset | list[xr.Dataset], device: str | None = None, *,
                  cull: bool = False, mesh_moving: bool = False, zone_x_m: float = 0.0) -> FloeDEM:
    """The DEM of a validated case's floes (from its ice.nc), contact, water and dem settings,
    its steps splitting the coupling interval dem.ship_step_s.

    `ice`: one ice.nc Dataset, or a list of them (the realizations of a case): then one
    batched DEM, field k holding the floes of ice[k] after those of the fields before it.
    Floes start level and at rest, floating at their draft. `device`: None takes the case's
    `dem.device` (auto: CUDA where there is a GPU). cull, mesh_moving, zone_x_m: see
    Stepper and Bodies."""
    dem_cfg = case["dem"]
    if device is None:
        device = case_device(case)
    fields = ice if isinstance(ice, (list, tuple)) else [ice]
    counts = [f.sizes["floe"] for f in fields]

    def joined(name, dtype=float):
        return np.concatenate([f[name].values if n else np.zeros(0, dtype)
                               for f, n in zip(fields, counts)]).astype(dtype)

    density = case["ice"]["density_kg_m3"] if case.get("ice") else 900.0
    return FloeDEM(np.column_stack([joined("x"), joined("y")]), joined("orientation"),
                   joined("n_sides", int), joined("circumradius"), joined("thickness"), density,
                   contact=ContactSettings.from_case(case["contact"]),
                   water=WaterSettings(**case["water"]), device=device,
                   dt=dem_cfg["time_step_s"], dt_safety=dem_cfg["time_step_safety"],
                   rest_speed_m_s=dem_cfg["rest_speed_m_s"], interval_s=dem_cfg["ship_step_s"],
                   multirate=dem_cfg["multirate"], cull=cull, mesh_moving=mesh_moving,
                   zone_x_m=zone_x_m,
                   field=np.repeat(np.arange(len(fields)), counts) if len(fields) > 1 else None)
