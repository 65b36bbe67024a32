"""The study summary: every case's metrics in one Dataset (`summary.nc`) and one tidy table
(`summary.csv`).

Layout (summary.nc):

* dimensions `case` and `realization` (always present, size >= 1). Cases that differ only
  in their `id` and `realization` are realizations of one case: they share one `case`
  entry, labelled by the id of the member with the lowest realization without its
  `-r<realization>` suffix (`rudder-35deg-r0` -> `rudder-35deg`), and sit at the
  index of their realization on `realization` (coordinate: the realization numbers found).
  `case_id` (case, realization) names each member's own id ("" where a realization is
  missing, its metrics NaN, flags -1);
* every metric of metrics.nc as a variable (case, realization), with its units;
* coordinates on `case`: `reference_case`, `mode`, `open_water` (1 for ice null),
  `open_water_twin` (the id of the open-water run its metrics.nc measured the speed loss
  against, "" for none), and each swept parameter with dots replaced by `__`
  (`manoeuvre__rudder_angle_deg`), the case's own value for every case (NaN or "" where the
  case does not have it, e.g. `ice.shape` of an open-water case);
* given the study the cases come from (solver.config.Study), what the report shows of it:
  - its parts, on dimension `group` in study order ("cases" for the named cases, then each
    sweep by its name; a part that holds no case of the summary is left out), with
    `group_description` and `group_parameters` (the swept dotted names, as JSON), and on
    `case` the coordinate `case_group`, the part each case belongs to ("" for none);
  - the Finnish-Swedish rule's brash-channel resistance of each case's hull
    (`solver.ship.fsicr.model_scale_resistance_n`: ice class IA, H_M the floe thickness at
    full scale), on `case`: `fsicr_channel_resistance_N` (Froude-scaled to the model),
    `fsicr_channel_resistance_full_scale_N` and the inputs it is checked by,
    `fsicr_alpha_deg`, `fsicr_phi2_deg`, `fsicr_brash_thickness_full_scale_m`; NaN, with
    the reason in the coordinate `fsicr_note`, where it cannot be had (open water, a mesh
    hull);
  - attributes `study` (the name), `study_description` and `study_config` (the config as
    written, JSON);
* when there is more than one realization, the ensemble statistics over realizations for
  each float metric: `<metric>_ensemble_mean`, `<metric>_ci95_low`, `<metric>_ci95_high`
  (Student t interval, mean +- t(0.975, n-1) s / sqrt(n) over the n finite values);
  `n_realizations` (case) counts each case's members.

* on `case`, the ice coverage of the manoeuvre: `ice_coverage_share_min` (the lowest
  `ice_coverage_share` over the realizations) and `ice_coverage_below_full` (int8: 1 where
  it is below 1, 0 where every realization stayed in the ice, -1 not assessed: open water,
  or metrics.nc without the share);
* given the study, its sweeps' answer (solver.post.sweep_differences): on dimension
  `difference`, one entry per sweep, neighbouring pair and headline metric, coordinates
  `sweep`, `parameter`, `from_value`, `to_value`, `from_case`, `to_case`, `metric`,
  `metric_units`, variables `difference_mean`, `difference_ci95_low`, `difference_ci95_high`,
  `difference_min_resolvable`, `difference_min_detectable_power80`, `difference_resolved`,
  `difference_paired` (int8), `difference_n`, `difference_dof`; the same table as
  summary-differences.csv.

summary.csv: one row per (case, realization) member, columns `case`, `realization`,
`case_id`, `reference_case`, the swept parameters (the `__` names, as on summary.nc), then
each metric under its unit-named metrics.nc name.
"""

from __future__ import annotations

import json
import math
import re
import time
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from ..config import Study
from ..errors import CaseError
from ..io import write_netcdf
from ..provenance import provenance_attrs
from ..ship.fsicr import model_scale_resistance_n
from ..variables import METRICS
from ..variables import SUMMARY_FSICR as FSICR  # the FSICR comparison values, each on `case`
from .intervals import ensemble_statistics
from .metrics import FLAGS
from .sweep_differences import differences_dataset, differences_table, lookup, sweep_differences


def _group_key(case: dict) -> str:
    return json.dumps({k: v for k, v in case.items() if k not in ("id", "realization")},
                      sort_keys=True)


def group_realizations(case_ids, cases: dict[str, dict]) -> dict[str, dict[int, str]]:
    """Case label -> {realization: case id}; see the module docstring."""
    groups: dict[str, dict[int, str]] = {}
    keys: dict[str, str] = {}
    for cid in case_ids:
        key = _group_key(cases[cid])
        real = int(cases[cid].get("realization", 0))
        label = keys.get(key)
        if label is None or real in groups[label]:
            # a new case (or two cases alike but for the id at one realization: keep apart)
            label = cid
            keys.setdefault(key, label)
            groups[label] = {}
        groups[label][real] = cid
    out: dict[str, dict[int, str]] = {}
    for members in groups.values():
        lowest = members[min(members)]
        label = case_label(lowest, min(members))
        out[label if label not in out and label not in cases else lowest] = dict(sorted(members.items()))
    return out


def case_label(case_id: str, realization: int) -> str:
    """The id without its realization suffix `-r<realization>` (rudder-35deg-r0 -> rudder-35deg)."""
    return re.sub(rf"-r{int(realization)}$", "", case_id)


def _fsicr_values(case: dict) -> tuple[dict[str, float], str]:
    """The FSICR variables of one case (see FSICR) and "", or NaNs and why they cannot be had."""
    try:
        r = model_scale_resistance_n(case)
    except CaseError as err:
        return dict.fromkeys(FSICR, math.nan), str(err)
    return {"fsicr_channel_resistance_N": r.model_scale_n,
            "fsicr_channel_resistance_full_scale_N": r.full_scale_n,
            "fsicr_alpha_deg": r.inputs["alpha_deg"], "fsicr_phi2_deg": r.inputs["phi2_deg"],
            "fsicr_brash_thickness_full_scale_m": r.inputs["brash_thickness_m"]}, ""


def _case_groups(label_of: dict[str, str], groups: dict[str, list[str]]) -> dict[str, list[str]]:
    """The summary's case labels in each part of the study (Study.groups: case ids, each
    realization's own), in study order; a part that holds none is left out.
    `label_of`: case id -> its case label."""
    held = {name: list(dict.fromkeys(label_of[cid] for cid in ids if cid in label_of))
            for name, ids in groups.items()}
    return {name: ids for name, ids in held.items() if ids}


def _study_variables(labels: list[str], first: dict[str, dict], study: Study,
                     label_of: dict[str, str]) -> tuple[dict, dict, dict]:
    """What the report shows of the study (see the module docstring): coordinates, FSICR
    variables and attributes. `first`: each label's case (its lowest realization's)."""
    groups, sweeps = _case_groups(label_of, study.groups), study.config.get("sweeps") or {}
    group_of = {label: name for name, held in groups.items() for label in held}
    names = list(groups)
    fsicr = [_fsicr_values(first[lab]) for lab in labels]
    coords = {
        "group": ("group", np.array(names, dtype=object),
                  {"long_name": "part of the study: 'cases' (the named cases) or a sweep's name"}),
        "group_description": ("group", np.array([sweeps.get(n, {}).get("description", "") for n in names],
                                                dtype=object),
                              {"long_name": "the sweep's description"}),
        "group_parameters": ("group", np.array([json.dumps(list(sweeps.get(n, {}).get("parameters", {})))
                                                for n in names], dtype=object),
                             {"long_name": "the sweep's swept parameters (dotted names, JSON list)"}),
        "case_group": ("case", np.array([group_of.get(label, "") for label in labels], dtype=object),
                       {"long_name": "the part of the study the case belongs to ('' for none)"}),
        "fsicr_note": ("case", np.array([note for _, note in fsicr], dtype=object),
                       {"long_name": "why the FSICR values are NaN ('' where computed)"}),
    }
    data = {name: xr.Variable("case", np.array([values[name] for values, _ in fsicr]),
                              {"units": units, "long_name": long_name})
            for name, (units, long_name) in FSICR.items()}
    attrs = {"study": study.name, "study_description": study.config.get("description") or "",
             "study_config": json.dumps(study.config)}
    return coords, data, attrs


def _param_column(values: list):
    """A swept parameter's values as a coordinate: numbers, else text; a section swept whole
    (a mapping, e.g. ship.mmg) as its JSON."""
    if any(isinstance(v, (dict, list)) for v in values):
        return np.array(["" if v is None else json.dumps(v, sort_keys=True) for v in values], dtype=object)
    if any(isinstance(v, str) for v in values):
        return np.array(["" if v is None else str(v) for v in values], dtype=object)
    return np.array([np.nan if v is None else float(v) for v in values])


def collect(metrics_paths: dict[str, str | Path], cases: dict[str, dict], swept: list[str],
            out_nc: str | Path, out_csv: str | Path, study: Study | None = None,
            out_differences_csv: str | Path | None = None) -> xr.Dataset:
    """Gather metrics.nc files into summary.nc, summary.csv and the sweeps' differences
    (`out_differences_csv`, by default summary-differences.csv beside `out_csv`); returns the
    summary.

    `study`, the Study the cases come from, adds its parts, the FSICR values of its hulls,
    its name, description and config, and its sweeps' differences (see the module
    docstring); cases made by hand come without one.
    """
    t0 = time.perf_counter()
    ids = [cid for cid in cases if cid in metrics_paths] + \
          [cid for cid in metrics_paths if cid not in cases]
    missing = [cid for cid in ids if cid not in cases]
    if missing:
        raise KeyError(f"metrics given for cases not in `cases`: {missing}")
    groups = group_realizations(ids, cases)
    labels = list(groups)
    reals = sorted({r for members in groups.values() for r in members})
    ri = {r: i for i, r in enumerate(reals)}
    nc, nr = len(labels), len(reals)

    arrays = {name: np.full((nc, nr), np.nan) for name in METRICS if name not in FLAGS}
    arrays.update({name: np.full((nc, nr), -1, np.int8) for name in FLAGS})
    member_ids = np.full((nc, nr), "", dtype=object)
    twins = np.full(nc, "", dtype=object)
    var_attrs: dict[str, dict] = {}
    for i, label in enumerate(labels):
        for real, cid in groups[label].items():
            member_ids[i, ri[real]] = cid
            with xr.open_dataset(metrics_paths[cid]) as m:
                if real == min(groups[label]):
                    twins[i] = str(m.attrs.get("open_water_case_id", ""))
                for name in METRICS:
                    if name in m:
                        arrays[name][i, ri[real]] = m[name].values
                        var_attrs.setdefault(name, {k: v for k, v in m[name].attrs.items()
                                                    if k in ("units", "long_name", "flag_values",
                                                             "flag_meanings")})

    first = {label: cases[groups[label][min(groups[label])]] for label in labels}
    data = {}
    for name in METRICS:
        units, long_name = METRICS[name]
        attrs = {"units": units, "long_name": long_name, **var_attrs.get(name, {})}
        data[name] = xr.Variable(("case", "realization"), arrays[name], attrs)
    coords = {
        "case": ("case", np.array(labels, dtype=object),
                 {"long_name": "case label: the lowest realization's id without its -r<k> suffix"}),
        "realization": ("realization", np.array(reals, np.int32),
                        {"units": "1", "long_name": "ice-field realization index"}),
        "case_id": (("case", "realization"), member_ids, {"long_name": "id of each realization's case"}),
        "reference_case": ("case", np.array([first[lab].get("reference_case", "") or "" for lab in labels],
                                            dtype=object),
                           {"long_name": "the published study's case this reproduces"}),
        "mode": ("case", np.array([(first[lab].get("manoeuvre") or {}).get("mode", "turn") for lab in labels],
                                  dtype=object),
                 {"long_name": "manoeuvre mode (tow or turn)"}),
        "open_water": ("case", np.array([int(first[lab].get("ice") is None) for lab in labels], np.int8),
                       {"units": "1", "long_name": "1 for open water (ice null)"}),
        "open_water_twin": ("case", twins, {"long_name": "id of the open-water run the speed loss is "
                                                         "measured against ('' for none)"}),
    }
    study_attrs = {}
    if study is not None:
        label_of = {cid: label for label, members in groups.items() for cid in members.values()}
        study_coords, study_data, study_attrs = _study_variables(labels, first, study, label_of)
        coords.update(study_coords)
        data.update(study_data)
    for dotted in swept:
        col = _param_column([lookup(first[lab], dotted) for lab in labels])
        name = dotted.replace(".", "__")
        unit = _unit_of(dotted)
        coords[name] = ("case", col, {"long_name": f"swept parameter {dotted}",
                                      **({"units": unit} if unit else {})})
    ds = xr.Dataset(data, coords=coords)
    ds["n_realizations"] = xr.Variable("case", np.array([len(groups[lab]) for lab in labels], np.int32),
                                       {"units": "1", "long_name": "realizations of the case"})
    if nr > 1:
        for name in METRICS:
            if name in FLAGS:
                continue
            stats = np.array([ensemble_statistics(arrays[name][i])[:3] for i in range(nc)])
            units, long_name = METRICS[name]
            for k, (suffix, what) in enumerate((("ensemble_mean", "mean over realizations"),
                                                ("ci95_low", "95 % t-interval low end"),
                                                ("ci95_high", "95 % t-interval high end"))):
                ds[f"{name}_{suffix}"] = xr.Variable("case", stats[:, k], {
                    "units": units, "long_name": f"{long_name}: {what}"})
    ds.update(_coverage_variables(arrays.get("ice_coverage_share"), first, labels))
    if study is not None:
        ds = ds.merge(_differences(study, groups, first, labels, arrays, ri))
    ds.attrs = {"title": "study summary: metrics of every case", "Conventions": "CF-1.10",
                "swept_parameters": json.dumps(list(swept)),
                "realizations": json.dumps(reals)}
    ds.attrs.update(study_attrs)
    ds.attrs.update(provenance_attrs("cpu (numpy)", time.perf_counter() - t0))

    write_netcdf(ds, out_nc)
    out_csv = Path(out_csv)
    _write_csv(summary_table(ds, swept), out_csv)
    _write_csv(differences_table(ds), out_csv.with_name(f"{out_csv.stem}-differences.csv")
               if out_differences_csv is None else Path(out_differences_csv))
    return ds


def _write_csv(table: pd.DataFrame, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp")
    table.to_csv(tmp, index=False, float_format="%.10g")
    tmp.replace(path)


def _coverage_variables(share: np.ndarray | None, first: dict[str, dict], labels: list[str]) -> dict:
    """Each case's lowest `ice_coverage_share` over its realizations, and the flag of a case
    whose hull left the ice (share below 1) in any realization (-1: not assessed, open water
    or no share recorded)."""
    lowest = np.full(len(labels), np.nan)
    if share is not None:
        for i, label in enumerate(labels):
            finite = share[i][np.isfinite(share[i])]
            if first[label].get("ice") is not None and len(finite):
                lowest[i] = finite.min()
    flag = np.where(np.isfinite(lowest), (lowest < 1.0).astype(np.int8), np.int8(-1)).astype(np.int8)
    return {
        "ice_coverage_share_min": xr.Variable("case", lowest, {
            "units": "1", "long_name": "lowest ice_coverage_share over the case's realizations "
                                       "(NaN: open water or not recorded)"}),
        "ice_coverage_below_full": xr.Variable("case", flag, {
            "units": "1", "long_name": "the hull was out of the ice (with the margin) for part of the "
                                       "manoeuvre in some realization: ice_coverage_share < 1",
            "flag_values": np.array([-1, 0, 1], np.int8),
            "flag_meanings": "not_assessed full_coverage below_full_coverage"}),
    }


def _differences(study: Study, groups: dict[str, dict[int, str]], first: dict[str, dict],
                 labels: list[str], arrays: dict[str, np.ndarray], ri: dict[int, int]) -> xr.Dataset:
    """The sweeps' neighbouring differences (solver.post.sweep_differences) on `difference`."""
    label_of = {cid: label for label, members in groups.items() for cid in members.values()}
    held = _case_groups(label_of, study.groups)
    sweeps = {name: dict(sweep["parameters"]) for name, sweep in (study.config.get("sweeps") or {}).items()
              if name in held}
    index = {label: i for i, label in enumerate(labels)}
    metrics = {name: {label: arrays[name][index[label]] for label in labels}
               for name in arrays if name not in FLAGS}
    table = sweep_differences(sweeps, held, first, metrics, {n: METRICS[n][0] for n in metrics})
    return differences_dataset(table)


def summary_table(ds: xr.Dataset, swept: list[str]) -> pd.DataFrame:
    """The tidy table of summary.csv from a summary Dataset."""
    rows = []
    for i, label in enumerate(ds["case"].values):
        for j, real in enumerate(ds["realization"].values):
            cid = ds["case_id"].values[i, j]
            if not cid:
                continue
            row = {"case": label, "realization": int(real), "case_id": cid,
                   "reference_case": ds["reference_case"].values[i]}
            for dotted in swept:
                row[dotted.replace(".", "__")] = ds[dotted.replace(".", "__")].values[i]
            for name in METRICS:
                value = ds[name].values[i, j]
                row[name] = int(value) if name in FLAGS else float(value)
            rows.append(row)
    columns = ["case", "realization", "case_id", "reference_case",
               *[d.replace(".", "__") for d in swept], *METRICS]
    return pd.DataFrame(rows, columns=columns)


_UNITS = (("_kg_m3", "kg m-3"), ("_N_m", "N m"), ("_m_s", "m/s"), ("_deg_s", "deg/s"),
          ("_MPa", "MPa"), ("_deg", "deg"), ("_m2", "m2"), ("_Pa", "Pa"), ("_m", "m"),
          ("_s", "s"), ("_N", "N"))


def _unit_of(dotted: str) -> str:
    name = dotted.rsplit(".", 1)[-1]
    return next((u for s, u in _UNITS if name.endswith(s)), "")
