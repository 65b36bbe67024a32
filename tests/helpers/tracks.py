"""Synthetic run.nc datasets from a given track (the metrics tests' analytic cases): a
straight run at constant speed, a heading history for a zig-zag, and a matching ice.nc
of one rectangle. Built on synthetic_runs' dataset writer, so the format is the same."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from solver.ice.injector import field_seed

from helpers import synthetic_runs as syn

FIELD_ICE = {"shape": "square", "side_m": 0.4, "thickness_m": 0.02, "concentration": 0.1}


def run_from_track(t, x0, y0, heading_deg, speed, *, case_id="track", mode="turn", ice=None,
                   loads=None, execute_s=13.0, **manoeuvre) -> xr.Dataset:
    """A run.nc of the given track; loads (name -> series) default to zero ice loads."""
    t = np.asarray(t, float)
    n = len(t)
    loads = {"ice_resistance": np.zeros(n), **(loads or {})}
    case = syn.case_config(case_id, mode, ice=ice, rudder_start_s=execute_s, **manoeuvre)
    yaw = np.gradient(np.asarray(heading_deg, float), t)
    return syn._run_dataset(t, np.asarray(x0, float), np.asarray(y0, float),
                            np.asarray(heading_deg, float), np.asarray(speed, float) * np.ones(n),
                            yaw, np.zeros(n), loads, case)


def straight_run(*, speed_m_s=0.5, duration_s=53.0, dt=0.1, execute_s=13.0, ice=None,
                 mode="turn", **manoeuvre) -> xr.Dataset:
    """Along +x from the origin at constant speed, heading 0 throughout."""
    t = np.arange(int(round(duration_s / dt)) + 1) * dt
    n = len(t)
    return run_from_track(t, speed_m_s * t, np.zeros(n), np.zeros(n), speed_m_s, ice=ice, mode=mode,
                          execute_s=execute_s, **manoeuvre)


def rectangle_ice(case: dict, x_range, y_range) -> xr.Dataset:
    """An ice.nc of the case's ice section over the rectangle, as read_ice_file wants it."""
    ds = syn.ice_field(x_range=x_range, y_range=y_range, clear=((0, 0), (0, 0)), case_id=case["id"])
    ds.attrs["ice_config"] = json.dumps(case["ice"], sort_keys=True)
    ds.attrs["realization"] = int(case.get("realization", 0))
    ds.attrs["seed"] = field_seed(case["ice"], ds.attrs["realization"])
    return ds


def field_ice(x_range, y_range) -> dict:
    """A case's ice section with a field region over the rectangle."""
    return {**FIELD_ICE, "region": {"kind": "field", "x_min_m": x_range[0], "x_max_m": x_range[1],
                                    "y_min_m": y_range[0], "y_max_m": y_range[1]}}


def case_of(run: xr.Dataset) -> dict:
    return json.loads(run.attrs["case_config"])
