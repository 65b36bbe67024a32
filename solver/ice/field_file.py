"""Reading an ice.nc back: is the file an ice field (what dataset.py writes), and was it
made from this case's ice section and realization."""

from __future__ import annotations

import json
from pathlib import Path

import xarray as xr

from ..errors import CaseError
from ..io import read_netcdf
from .injector import field_seed

# What the DEM reads of every ice.nc (dataset.py writes them for open water too) ...
FLOE_VARIABLES = ("x", "y", "orientation", "thickness", "top_area", "mass", "circumradius")
# ... and of a field with floes; the attributes say what made the file.
SHAPE_VARIABLES = ("n_sides",)
ATTRIBUTES = ("ice_config", "realization", "n_floes")
UNSET = object()   # a key on one side only


def read_ice_file(path: str | Path, option: str) -> xr.Dataset:
    """The ice field in `path`; a CaseError naming `option` and the file if it is unreadable
    or not an ice field (a run.nc, say)."""
    ds = read_netcdf(path, option)
    if "case_config" in ds.attrs and "time" in ds.dims:
        raise CaseError(option, f"{path} is a run.nc (the output of simulate), not an ice field; "
                                "give the case's ice.nc (python -m solver inject)")
    missing = [a for a in ATTRIBUTES if a not in ds.attrs]
    missing += [v for v in FLOE_VARIABLES if v not in ds.variables]
    if ds.attrs.get("n_floes", 0):
        missing += [v for v in SHAPE_VARIABLES if v not in ds.variables]
    if missing:
        raise CaseError(option, f"{path} is not an ice field (no {', '.join(missing)}); "
                                "give the case's ice.nc (python -m solver inject)")
    return ds


def ice_mismatch(ds: xr.Dataset, case: dict) -> str | None:
    """How the ice field `ds` differs from what the injector makes of the validated `case`:
    its ice section (attribute `ice_config`), realization and seed; None if it does not."""
    made_from = json.loads(ds.attrs["ice_config"])
    wanted = json.loads(json.dumps(case.get("ice"), sort_keys=True))   # the file's JSON types
    realization = int(case.get("realization", 0))
    if made_from != wanted:
        if made_from is None or wanted is None:
            return f"{_section(made_from)} in the file, {_section(wanted)} in the case"
        keys = sorted(set(_flat(made_from)) | set(_flat(wanted)))
        file_keys, case_keys = _flat(made_from), _flat(wanted)
        return "; ".join(f"ice.{k}: {_text(file_keys.get(k, UNSET))} in the file, "
                         f"{_text(case_keys.get(k, UNSET))} in the case"
                         for k in keys if file_keys.get(k, UNSET) != case_keys.get(k, UNSET))
    if int(ds.attrs["realization"]) != realization:
        return f"realization {int(ds.attrs['realization'])} in the file, {realization} in the case"
    if wanted is not None and int(ds.attrs.get("seed", -1)) != field_seed(case["ice"], realization):
        return (f"seed {int(ds.attrs.get('seed', -1))} in the file, {field_seed(case['ice'], realization)} "
                "from the case (made by another version of the injector?)")
    return None


def _flat(section: dict, prefix: str = "") -> dict:
    """Nested keys as dotted paths: {"region": {"kind": "field"}} -> {"region.kind": "field"}."""
    out = {}
    for key, value in section.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def _section(ice) -> str:
    return "open water (ice: null)" if ice is None else "an ice section"


def _text(value) -> str:
    if value is UNSET:
        return "unset"
    return json.dumps(value)
