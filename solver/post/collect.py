"""The study summary: every case's metrics in one Dataset (`summary.nc`) and one tidy table
(`summary.csv`).

Layout (summary.nc):

* dimensions `case` and `realization` (always present, size >= 1). Cases that differ only
  in their `id` and `realization` are realizations of one case: they share one `case`
  entry, labelled by the id of the member with the lowest realization, and sit at the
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

summary.csv: one row per (case, realization) member, columns `case`, `realization`,
`case_id`, `reference_case`, the swept parameters (the `__` names, as on summary.nc), then
each metric under its unit-named metrics.nc name.
"""

from __future__ import annotations

import json
import math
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
from .metrics import FLAGS, METRICS

# summary variable -> (units, long_name) of the FSICR comparison values, each on `case`
FSICR = {
    "fsicr_channel_resistance_N": ("N", "FSICR brash-channel resistance R_CH of this hull, "
                                        "Froude-scaled to the model (R_CH / lambda^3)"),
    "fsicr_channel_resistance_full_scale_N": ("N", "FSICR brash-channel resistance R_CH of this hull, "
                                                   "full scale"),
    "fsicr_alpha_deg": ("deg", "FSICR input alpha: waterline angle at B/4"),
    "fsicr_phi2_deg": ("deg", "FSICR input phi2: bow rake at B/4"),
    "fsicr_brash_thickness_full_scale_m": ("m", "FSICR input H_M: brash thickness in mid channel, "
                                                "full scale"),
}


def t_quantile(p: float, df: int) -> float:
    """Quantile of Student's t distribution (no SciPy): bisection on the CDF, the CDF by
    Simpson's rule on the density; good to ~1e-6 for df >= 1, p in (0.5, 0.9999)."""
    if df < 1:
        return math.nan
    logc = math.lgamma((df + 1) / 2) - math.lgamma(df / 2) - 0.5 * math.log(df * math.pi)

    def cdf(x):
        # integrate in u = atan(s) so that heavy tails (df = 1) are smooth
        u = np.linspace(0.0, math.atan(x), 2001)
        s = np.tan(u)
        f = np.exp(logc - (df + 1) / 2 * np.log1p(s * s / df)) / np.cos(u) ** 2
        h = u[1] - u[0]
        return 0.5 + h / 3 * (f[0] + f[-1] + 4 * f[1:-1:2].sum() + 2 * f[2:-1:2].sum())

    lo, hi = 0.0, 1.0
    while cdf(hi) < p:
        hi *= 2.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if cdf(mid) < p else (lo, mid)
    return 0.5 * (lo + hi)


def ensemble_statistics(values) -> tuple[float, float, float, int]:
    """(mean, low, high, n) of the 95 % Student t interval over the finite values."""
    x = np.asarray(values, float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n == 0:
        return math.nan, math.nan, math.nan, 0
    mean = float(x.mean())
    if n == 1:
        return mean, math.nan, math.nan, 1
    half = t_quantile(0.975, n - 1) * float(x.std(ddof=1)) / math.sqrt(n)
    return mean, mean - half, mean + half, n


def _lookup(case: dict, dotted: str):
    node = case
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            return None
        node = node[key]
    return node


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
    # label each group by its lowest realization's id
    return {members[min(members)]: dict(sorted(members.items())) for members in groups.values()}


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


def _case_groups(labels: list[str], groups: dict[str, list[str]]) -> dict[str, list[str]]:
    """The summary's case labels in each part of the study (Study.groups, whose case ids are
    unique), in study order; a part that holds none is left out."""
    known = set(labels)
    held = {name: [cid for cid in ids if cid in known] for name, ids in groups.items()}
    return {name: ids for name, ids in held.items() if ids}


def _study_variables(labels: list[str], first: dict[str, dict], study: Study) -> tuple[dict, dict, dict]:
    """What the report shows of the study (see the module docstring): coordinates, FSICR
    variables and attributes. `first`: each label's case (its lowest realization's)."""
    groups, sweeps = _case_groups(labels, study.groups), study.config.get("sweeps") or {}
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
    if any(isinstance(v, str) for v in values):
        return np.array(["" if v is None else str(v) for v in values], dtype=object)
    return np.array([np.nan if v is None else float(v) for v in values])


def collect(metrics_paths: dict[str, str | Path], cases: dict[str, dict], swept: list[str],
            out_nc: str | Path, out_csv: str | Path, study: Study | None = None) -> xr.Dataset:
    """Gather metrics.nc files into summary.nc and summary.csv; returns the summary.

    `study`, the Study the cases come from, adds its parts, the FSICR values of its hulls,
    and its name, description and config (see the module docstring); cases made by hand
    come without one.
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
                if cid == label:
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
        "case": ("case", np.array(labels, dtype=object), {"long_name": "case id (lowest realization's)"}),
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
        study_coords, study_data, study_attrs = _study_variables(labels, first, study)
        coords.update(study_coords)
        data.update(study_data)
    for dotted in swept:
        col = _param_column([_lookup(first[lab], dotted) for lab in labels])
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
    ds.attrs = {"title": "study summary: metrics of every case", "Conventions": "CF-1.10",
                "swept_parameters": json.dumps(list(swept)),
                "realizations": json.dumps(reals)}
    ds.attrs.update(study_attrs)
    ds.attrs.update(provenance_attrs("cpu (numpy)", time.perf_counter() - t0))

    write_netcdf(ds, out_nc)
    table = summary_table(ds, swept)
    out_csv = Path(out_csv)
    out_csv.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_csv.with_name(f".{out_csv.name}.tmp")
    table.to_csv(tmp, index=False, float_format="%.10g")
    tmp.replace(out_csv)
    return ds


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
