"""The sweep's answer: how each headline metric changes between neighbouring values of a
swept parameter, with its 95 % interval (solver.post.intervals).

Neighbours: for each parameter of a sweep, consecutive values in the order written, the
sweep's other parameters held fixed (each combination of them gives its own pairs). A pair
a -> b is paired (common random numbers) when both cases have the same ice section, so that
realization k of both is the same field: d_k = b_k - a_k over the realizations present in
both; otherwise (different ice sections, or open water) Welch's unpaired interval.

Headline metrics, by the sweep's manoeuvre (those the summary holds, in this order):
turns TURN_HEADLINE; zig-zags (a case with `manoeuvre.zigzag_deg` set) ZIGZAG_HEADLINE;
tows TOW_HEADLINE.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

import numpy as np
import pandas as pd
import xarray as xr

from .intervals import Difference, paired_difference, welch_difference

TURN_HEADLINE = ("tactical_diameter_m", "advance_m", "steady_speed_m_s", "speed_loss_pct",
                 "ice_resistance_mean_N", "ice_yaw_moment_steady_mean_N_m")
ZIGZAG_HEADLINE = ("zigzag_first_overshoot_deg", "zigzag_second_overshoot_deg",
                   "zigzag_time_to_second_execute_s")
TOW_HEADLINE = ("ice_resistance_mean_N",)

# summary variable on `difference` -> (Difference field, long_name); units: the row's metric's
VARIABLES = {
    "difference_mean": ("mean", "mean(to) - mean(from) (paired: mean of the paired differences)"),
    "difference_ci95_low": ("low", "95 % interval of the difference, low end"),
    "difference_ci95_high": ("high", "95 % interval of the difference, high end"),
    "difference_min_resolvable": ("min_resolvable", "smallest difference resolved at this ensemble size: "
                                                    "the interval's half-width (95 % two-sided minimum "
                                                    "detectable difference, not power-based)"),
    "difference_min_detectable_power80": ("min_detectable_power80",
                                          "difference resolved with 80 % power at this ensemble size, "
                                          "(t(0.975, dof) + t(0.80, dof)) x standard error"),
}
INT_VARIABLES = {
    "difference_resolved": ("resolved", "1 where the 95 % interval excludes 0, else 0 (also where "
                                        "it is undefined: fewer than 2 values)"),
    "difference_paired": ("paired", "1: paired over common realizations (same ice section); "
                                    "0: Welch's unpaired interval"),
    "difference_n": ("n", "pairs used (paired), else the smaller case's number of realizations"),
}
COORDS = {
    "sweep": "the sweep",
    "parameter": "the swept parameter that changes (dotted name)",
    "from_value": "its value in the from case (as text)",
    "to_value": "its value in the to case (as text)",
    "from_case": "the from case (case label)",
    "to_case": "the to case (case label)",
    "metric": "the headline metric (summary variable)",
    "metric_units": "units of the metric and of every difference_* value of the row",
}
CSV_COLUMNS = [*COORDS, "difference_mean", "difference_ci95_low", "difference_ci95_high",
               "difference_paired", "difference_resolved", "difference_min_resolvable",
               "difference_min_detectable_power80", "difference_n", "difference_dof"]


@dataclass(frozen=True)
class Pair:
    sweep: str
    parameter: str
    from_value: object
    to_value: object
    from_case: str
    to_case: str


def lookup(case: dict, dotted: str):
    """The case's value at a dotted name, None where it has none."""
    node = case
    for key in dotted.split("."):
        if not isinstance(node, dict) or key not in node:
            return None
        node = node[key]
    return node


def value_text(value) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def neighbour_pairs(sweep: str, parameters: dict[str, list], labels: list[str],
                    cases: dict[str, dict]) -> list[Pair]:
    """Every neighbouring pair of the sweep (see the module docstring); `labels`: the sweep's
    case labels, `cases`: label -> case config."""
    point = {label: {p: lookup(cases[label], p) for p in parameters} for label in labels}
    pairs = []
    for dotted, values in parameters.items():
        for a_value, b_value in zip(values[:-1], values[1:]):
            for a in labels:
                if point[a][dotted] != a_value:
                    continue
                fixed = {p: v for p, v in point[a].items() if p != dotted}
                for b in labels:
                    if point[b][dotted] == b_value and \
                            all(point[b][p] == v for p, v in fixed.items()):
                        pairs.append(Pair(sweep, dotted, a_value, b_value, a, b))
                        break
    return pairs


def headline_metrics(cases: list[dict], available) -> list[str]:
    """The headline metrics of a sweep of `cases` that `available` holds (see the module
    docstring)."""
    manoeuvres = [c.get("manoeuvre") or {} for c in cases]
    if any(m.get("zigzag_deg") is not None for m in manoeuvres):
        names = ZIGZAG_HEADLINE
    elif manoeuvres and all(m.get("mode", "turn") == "tow" for m in manoeuvres):
        names = TOW_HEADLINE
    else:
        names = TURN_HEADLINE
    return [n for n in names if n in available]


def same_field(a: dict, b: dict) -> bool:
    """Both cases in ice with the same ice section: realization k is the same field."""
    return a.get("ice") is not None and json.dumps(a.get("ice"), sort_keys=True) == \
        json.dumps(b.get("ice"), sort_keys=True)


def difference(pair: Pair, cases: dict[str, dict], values: dict[str, np.ndarray]) -> Difference:
    """The pair's difference of one metric; `values`: label -> the metric by realization (the
    same realization order for every label, NaN where missing)."""
    a, b = values[pair.from_case], values[pair.to_case]
    if same_field(cases[pair.from_case], cases[pair.to_case]):
        return paired_difference(a, b)
    return welch_difference(a, b)


def sweep_differences(sweeps: dict[str, dict[str, list]], sweep_labels: dict[str, list[str]],
                      cases: dict[str, dict], metrics: dict[str, dict[str, np.ndarray]],
                      units: dict[str, str]) -> pd.DataFrame:
    """One row per (sweep, neighbouring pair, headline metric), columns CSV_COLUMNS.

    `sweeps`: name -> its parameters (dotted name -> values as written); `sweep_labels`: name
    -> its case labels; `cases`: label -> case config; `metrics`: metric -> label -> values by
    realization; `units`: metric -> units.
    """
    rows = []
    for name, parameters in sweeps.items():
        labels = sweep_labels.get(name, [])
        metric_names = headline_metrics([cases[label] for label in labels], metrics)
        for pair in neighbour_pairs(name, parameters, labels, cases):
            for metric in metric_names:
                d = difference(pair, cases, metrics[metric])
                rows.append({"sweep": name, "parameter": pair.parameter,
                             "from_value": value_text(pair.from_value),
                             "to_value": value_text(pair.to_value), "from_case": pair.from_case,
                             "to_case": pair.to_case, "metric": metric,
                             "metric_units": units.get(metric, ""),
                             **{var: getattr(d, field) for var, (field, _) in VARIABLES.items()},
                             **{var: int(getattr(d, field)) for var, (field, _) in INT_VARIABLES.items()},
                             "difference_dof": d.dof})
    return pd.DataFrame(rows, columns=CSV_COLUMNS)


def differences_dataset(table: pd.DataFrame) -> xr.Dataset:
    """The summary's variables on dimension `difference`, from sweep_differences' table."""
    dim = "difference"
    coords = {name: (dim, np.array(table[name].tolist(), dtype=object), {"long_name": text})
              for name, text in COORDS.items()}
    data = {}
    for var, (_, text) in VARIABLES.items():
        data[var] = xr.Variable(dim, table[var].to_numpy(float),
                                {"units": "see metric_units", "long_name": text})
    for var, (_, text) in INT_VARIABLES.items():
        attrs = {"units": "1", "long_name": text}
        if var != "difference_n":
            attrs.update(flag_values=np.array([0, 1], np.int8), flag_meanings="no yes")
        data[var] = xr.Variable(dim, table[var].to_numpy(np.int8 if var != "difference_n" else np.int32),
                                attrs)
    data["difference_dof"] = xr.Variable(dim, table["difference_dof"].to_numpy(float), {
        "units": "1", "long_name": "degrees of freedom of the t quantile (n - 1 paired, Welch-"
                                   "Satterthwaite unpaired; NaN: interval undefined)"})
    return xr.Dataset(data, coords=coords)


def differences_table(ds: xr.Dataset) -> pd.DataFrame:
    """summary-differences.csv from a summary Dataset (the same numbers as summary.nc)."""
    if "difference" not in ds.dims:
        return pd.DataFrame(columns=CSV_COLUMNS)
    return pd.DataFrame({name: ds[name].values for name in CSV_COLUMNS}, columns=CSV_COLUMNS)
