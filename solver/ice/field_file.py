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


def read_case_ice(path: str | Path | None, case: dict, option: str, *, required: bool = True,
                  override_flag: str | None = None, allow_other: bool = False,
                  purpose: str = "") -> xr.Dataset | None:
    """The case's ice field from `path` (given as `option`), checked to be one the injector
    makes of this case: None for an open-water case (no file is read) or where none is given
    and not `required`; a CaseError naming `option` if the case has ice and no file is given,
    if the file is not an ice field, or if it was made from another ice section or
    realization, unless `allow_other` (the caller's `override_flag` asked for it by name).
    `purpose`: what the file is for, told when it is missing."""
    if case.get("ice") is None or (path is None and not required):
        return None
    if not path:
        raise CaseError(option, f"case {case.get('id', '?')} has ice: give its ice.nc "
                                f"(python -m solver inject){purpose}")
    ice = read_ice_file(path, option)
    mismatch = ice_mismatch(ice, case)
    if mismatch and not allow_other:
        override = f", or {override_flag} to run this field anyway" if override_flag else ""
        raise CaseError(option, f"{path} was not made for case {case.get('id', '?')}: {mismatch}; give "
                                f"the case's own ice.nc (python -m solver inject){override}")
    return ice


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
