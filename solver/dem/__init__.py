"""The floe DEM (Warp): rigid prism floes with buoyancy, drag and contacts.

Split as Newton splits a simulation: `FloeModel` (static floe properties, contact law,
water), `FloeState` (what changes), `Bodies` (walls, the hull mesh), `Stepper` (time steps,
graphs, multirate, sleep, freeze) and `Diagnostics` (energies, checks); `FloeDEM` wires one
of each, and `dem_from_case` builds one from a case and its ice.nc.

Its names load on first use (PEP 562 `__getattr__`): the workflow's parse, and so every job
on a cluster, needs only `calibration`'s formulas (solver.schedule), and Warp's import
alone takes a second.
"""

from __future__ import annotations

import importlib

# name -> the submodule that defines it
_HOMES = {
    "Bodies": "bodies", "mesh_volume": "bodies", "sharp_edge_points": "bodies",
    "Diagnostics": "diagnostics", "DivergenceError": "diagnostics", "FloeDEM": "floe_dem",
    "ContactSettings": "model", "FloeModel": "model", "WaterSettings": "model",
    "check_device": "model", "default_device": "model", "FloeState": "state",
    "Stepper": "stepper", "case_device": "from_case", "dem_from_case": "from_case",
}
__all__ = sorted(_HOMES)


def __getattr__(name: str):
    if name in _HOMES:
        return getattr(importlib.import_module(f".{_HOMES[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
