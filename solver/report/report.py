"""The study report: one self-contained HTML file (figures as base64 PNG, inline CSS, no
external URL), from summary.nc, the per-case files and the published figures.

    render_report(summary_nc, case_files, out_html, published_yaml)

`case_files`: case id -> {"run": run.nc, "ice": ice.nc or None, "metrics": metrics.nc}, for
every case id of the summary (each realization's own id); `published_yaml`: the reference
study's figures (data/reference/published.yaml). It only formats: what it shows of the
study (its name, description, parts and config, each case's open-water twin, the FSICR
value) is what `solver.post.collect` put in summary.nc; the case files give the figures
and the provenance of each run. Its templates, CSS and draft text are package data beside
this module.
"""

from __future__ import annotations

import base64
import datetime as _dt
import html
import json
import math
import os
import platform
import re
from pathlib import Path

import jinja2
import numpy as np
import xarray as xr
import yaml
from markupsafe import Markup

from ..provenance import git_revision, versions
from . import figures

HERE = Path(__file__).resolve().parent
NAMED_CASES = "The study's single cases (validation: V1 channel tow, V2 open-water turn)."

# (metrics.nc name, label, unit, decimals) of the per-sweep tables, in order.
TABLE = [
    ("tactical_diameter_m", "tactical diameter", "m", 2),
    ("tactical_diameter_over_lpp", "tactical diameter / Lpp", "1", 3),
    ("advance_m", "advance", "m", 2),
    ("transfer_m", "transfer", "m", 2),
    ("steady_turning_diameter_m", "steady turning diameter", "m", 2),
    ("steady_speed_m_s", "steady speed", "m/s", 3),
    ("speed_loss_pct", "speed loss against open water", "%", 1),
    ("time_to_90deg_s", "time to 90 deg", "s", 1),
    ("time_to_180deg_s", "time to 180 deg", "s", 1),
    ("tactical_diameter_full_scale_m", "tactical diameter, full scale", "m", 1),
    ("steady_speed_full_scale_m_s", "steady speed, full scale", "m/s", 2),
    ("ice_resistance_mean_N", "mean ice resistance ± SEM", "N", 2),
    ("ice_resistance_peak_N", "peak ice resistance", "N", 2),
    ("ice_resistance_mean_full_scale_N", "mean ice resistance, full scale", "N", 2),
    ("ice_lateral_force_mean_N", "mean lateral ice force (to port)", "N", 2),
    ("ice_yaw_moment_amplitude_N_m", "ice yaw moment amplitude", "N m", 2),
    ("heave_amplitude_m", "heave amplitude", "m", 4),
    ("rudder_force_x_mean_N", "mean rudder force, body x", "N", 2),
    ("rudder_force_y_mean_N", "mean rudder force, body y", "N", 2),
    ("thrust_mean_N", "mean thrust", "N", 2),
    ("torque_mean_N_m", "mean torque", "N m", 3),
    ("imo_tactical_diameter_ok", "IMO: tactical diameter < 5 Lpp", "", 0),
    ("imo_advance_ok", "IMO: advance < 4.5 Lpp", "", 0),
]
DECIMALS = {name: d for name, _, _, d in TABLE}
FLAGS = ("imo_tactical_diameter_ok", "imo_advance_ok")
NO_DELTA = ("speed_loss_pct",)


# ---------------------------------------------------------------- number formatting
def fmt(value, unit: str = "", decimals: int | None = None) -> str:
    """A number for a table: NaN as an em dash, forces of 1e5 N and up in MN/kN, else
    `decimals` fixed decimals, or 4 significant digits."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        return str(value)
    if not math.isfinite(v):
        return "—"
    if unit == "N" and abs(v) >= 1e5:
        return f"{v / 1e6:,.3f} MN" if abs(v) >= 1e6 else f"{v / 1e3:,.1f} kN"
    if decimals is None:
        decimals = 0 if v == 0 else int(min(max(3 - math.floor(math.log10(abs(v))), 0), 6))
    text = f"{v:,.{decimals}f}"
    # a small negative value rounds to "-0.00": the sign says nothing there
    return text[1:] if text.startswith("-") and not text.strip("-0.,") else text


def fmt_uncertain(value, error, unit: str, decimals: int) -> str:
    """value ± error, the error to 2 significant digits and the value to as many decimals
    (at least `decimals`, at most 2 more)."""
    if not (math.isfinite(value) and math.isfinite(error)) or unit == "N" and abs(value) >= 1e5:
        return fmt(value, unit, decimals)
    d = decimals if error == 0 else 1 - math.floor(math.log10(abs(error)))
    d = int(min(max(d, decimals), decimals + 2))
    return f"{value:,.{d}f} ± {error:,.{d}f}"


def fmt_flag(value) -> str:
    v = int(value) if np.isfinite(float(value)) else -1
    return {1: "yes", 0: "no"}.get(v, "—")


def fmt_pct(value) -> str:
    return "—" if not math.isfinite(value) else f"{value:+.1f} %"


# ---------------------------------------------------------------- data
def _load(path):
    if path is None or not Path(path).exists():
        return None
    return xr.load_dataset(path)


class Summary:
    """summary.nc, read once: per case label the value (ensemble mean where realizations > 1)
    and its uncertainty."""

    def __init__(self, ds: xr.Dataset):
        self.ds = ds
        self.labels = [str(c) for c in ds["case"].values]
        self.multi = ds.sizes.get("realization", 1) > 1

    def index(self, label):
        return self.labels.index(label)

    def members(self, label) -> list[str]:
        ids = self.ds["case_id"].values[self.index(label)]
        return [str(i) for i in np.atleast_1d(ids) if str(i)]

    def value(self, label, name) -> float:
        i = self.index(label)
        if self.multi and f"{name}_ensemble_mean" in self.ds:
            return float(self.ds[f"{name}_ensemble_mean"].values[i])
        v = np.asarray(self.ds[name].values[i], float).ravel()
        v = v[np.isfinite(v)]
        return float(v[0]) if len(v) else math.nan

    def spread(self, label, name) -> float:
        """Half-width of the 95 % interval over realizations, or NaN."""
        i = self.index(label)
        if self.multi and f"{name}_ci95_high" in self.ds:
            return 0.5 * float(self.ds[f"{name}_ci95_high"].values[i] - self.ds[f"{name}_ci95_low"].values[i])
        return math.nan

    def members_values(self, label, name) -> np.ndarray:
        """The metric of each realization of the case (NaN where missing)."""
        return np.asarray(self.ds[name].values[self.index(label)], float).ravel()

    def interval(self, label, name) -> tuple[float, float, float]:
        """(mean, low, high) over realizations as collect wrote them; one realization: its
        value and NaN."""
        i = self.index(label)
        if self.multi and f"{name}_ci95_low" in self.ds:
            return (self.value(label, name), float(self.ds[f"{name}_ci95_low"].values[i]),
                    float(self.ds[f"{name}_ci95_high"].values[i]))
        return self.value(label, name), math.nan, math.nan

    def coverage(self, label) -> tuple[int, float]:
        """(ice_coverage_below_full flag, lowest share); (-1, NaN) where not recorded."""
        if "ice_coverage_below_full" not in self.ds:
            return -1, math.nan
        i = self.index(label)
        return (int(self.ds["ice_coverage_below_full"].values[i]),
                float(self.ds["ice_coverage_share_min"].values[i]))

    def differences(self, sweep: str) -> list[dict]:
        """The entries of dimension `difference` of one sweep, as collect wrote them."""
        if "difference" not in self.ds.dims:
            return []
        names = [n for n in self.ds.variables if self.ds[n].dims == ("difference",)]
        return [{n: self.ds[n].values[k] for n in names}
                for k in range(self.ds.sizes["difference"]) if str(self.ds["sweep"].values[k]) == sweep]

    def flag(self, label, name) -> int:
        v = np.asarray(self.ds[name].values[self.index(label)]).ravel()
        v = v[v >= 0]
        return int(v.min()) if len(v) else -1

    def coord(self, label, name, default=""):
        if name not in self.ds.coords:
            return default
        return self.ds[name].values[self.index(label)]

    def groups(self) -> list[dict]:
        """The report's sections, {"name", "title", "description", "parameters", "cases"}: the
        study's parts as collect recorded them (the named cases, then each sweep, with the
        case labels each holds), then any case in none of them (all, for a summary collected
        without its study)."""
        ds, out = self.ds, []
        names = [str(name) for name in ds["group"].values] if "group" in ds.coords else []
        for k, name in enumerate(names):
            named = name == "cases"
            out.append({"name": name, "title": "Named cases" if named else f"Sweep: {name}",
                        "description": NAMED_CASES if named else str(ds["group_description"].values[k]),
                        "parameters": json.loads(ds["group_parameters"].values[k]),
                        "cases": [label for label in self.labels if self.coord(label, "case_group") == name]})
        rest = [label for label in self.labels if not self.coord(label, "case_group")]
        if rest:
            out.append({"name": "other", "title": "Other cases", "description": "",
                        "parameters": [], "cases": rest})
        return out


def _cell(summary: Summary, label: str, name: str, unit: str, sem: float | None = None) -> str:
    """The value (ensemble mean) ± the 95 % interval's half-width over realizations, or ±
    `sem` (the batch-means standard error) for one realization."""
    if name in FLAGS:
        return fmt_flag(summary.flag(label, name))
    value, decimals = summary.value(label, name), DECIMALS.get(name)
    spread = summary.spread(label, name)
    if math.isfinite(spread):
        return fmt_uncertain(value, spread, unit, decimals or 0)
    if sem is not None and math.isfinite(sem):
        return fmt_uncertain(value, sem, unit, decimals or 0)
    return fmt(value, unit, decimals)


# ---------------------------------------------------------------- sections
def _overview(summary: Summary, group_of: dict[str, str]) -> dict:
    headers = ["case", "study case", "mode", "section", "tactical diameter (m)",
               "tactical diameter / Lpp", "steady speed (m/s)", "speed loss (%)",
               "mean ice resistance (N)", "mean thrust (N)", "IMO tactical diameter", "IMO advance",
               "hull in ice (share of the manoeuvre)"]
    rows = []
    for label in summary.labels:
        sem = summary.value(label, "ice_resistance_sem_N")
        rows.append([label, summary.coord(label, "reference_case") or "—", summary.coord(label, "mode"),
                     group_of.get(label, ""),
                     _cell(summary, label, "tactical_diameter_m", "m"),
                     _cell(summary, label, "tactical_diameter_over_lpp", "1"),
                     _cell(summary, label, "steady_speed_m_s", "m/s"),
                     _cell(summary, label, "speed_loss_pct", "%"),
                     _cell(summary, label, "ice_resistance_mean_N", "N", sem),
                     _cell(summary, label, "thrust_mean_N", "N"),
                     fmt_flag(summary.flag(label, "imo_tactical_diameter_ok")),
                     fmt_flag(summary.flag(label, "imo_advance_ok")),
                     _coverage_cell(summary, label)])
    return {"headers": headers, "rows": rows}


def _coverage_cell(summary: Summary, label: str) -> str:
    flag, share = summary.coverage(label)
    if flag == 1:
        return f"⚠ {100 * share:.1f} %"
    return "100 %" if flag == 0 else "—"


def coverage_warnings(summary: Summary, labels: list[str]) -> list[str]:
    """One warning per case whose hull left the ice (collect's ice_coverage_below_full)."""
    out = []
    for label in labels:
        flag, share = summary.coverage(label)
        if flag == 1:
            out.append(f"{label}: the hull (with its margin) was inside the ice for {100 * share:.1f} % "
                       "of the manoeuvre only (lowest over its realizations); its metrics measure the "
                       "field's edge as well as the floes.")
    return out


def _fsicr_value(summary: Summary, label: str) -> dict | None:
    """This project's own FSICR R_CH for the case's ship, as collect put it in the summary,
    as a comparison value beside the published ones; None where the summary has none."""
    if label not in summary.labels or "fsicr_channel_resistance_N" not in summary.ds:
        return None
    note = str(summary.coord(label, "fsicr_note"))
    if note:
        return {"label": f"FSICR formula, this hull: not computed ({note})", "value": math.nan}
    full, alpha, phi2, h_m = (summary.value(label, f"fsicr_{name}") for name in (
        "channel_resistance_full_scale_N", "alpha_deg", "phi2_deg", "brash_thickness_full_scale_m"))
    return {"label": f"FSICR formula, this hull ({fmt(full, 'N')} full scale; alpha {alpha:.0f} deg, "
                     f"phi2 {phi2:.0f} deg, H_M {h_m:.3f} m; docs/fsicr.md)",
            "value": summary.value(label, "fsicr_channel_resistance_N"), "decimals": 2}


def _validation(summary: Summary, reference: dict) -> list[dict]:
    rows = []
    refs = {str(summary.coord(label, "reference_case")): label for label in summary.labels}
    for comp in reference.get("comparisons", []):
        label = refs.get(comp["reference_case"])
        unit = comp.get("unit", "")
        values = list(comp["values"])
        if label is None:
            model, case, value = "not run in this study", f"({comp['reference_case']})", math.nan
        else:
            value = summary.value(label, comp["metric"])
            sem = (summary.value(label, "ice_resistance_sem_N") if comp["metric"] == "ice_resistance_mean_N"
                   else None)
            model = f"{_cell(summary, label, comp['metric'], unit, sem)} {unit}"
            case = label if label == comp["reference_case"] else f"{label} ({comp['reference_case']})"
            if comp["reference_case"] == "V1" and comp["metric"] == "ice_resistance_mean_N":
                own = _fsicr_value(summary, label)
                values += [own] if own else []
        for k, pub in enumerate(values):
            err = 100.0 * (value - pub["value"]) / pub["value"] if math.isfinite(value) else math.nan
            decimals = pub.get("decimals", _decimals_of(pub["value"]))
            rows.append({"quantity": comp["quantity"] if k == 0 else "", "case": case if k == 0 else "",
                         "model": model if k == 0 else "", "label": pub["label"],
                         "published": f"{fmt(pub['value'], unit, decimals)} {unit}",
                         "error": fmt_pct(err), "primary": bool(pub.get("primary"))})
    return rows


def _decimals_of(value: float) -> int:
    """As many decimals as the published figure was given with."""
    text = repr(float(value))
    return len(text.split(".")[1]) if "." in text and "e" not in text else 0


def _group_table(summary: Summary, labels: list[str]) -> tuple[dict, list[str]]:
    twins, no_twin = {}, []
    for label in labels:
        ow = str(summary.coord(label, "open_water_twin"))
        if ow and ow != label and ow in summary.labels:
            twins[label] = ow
        elif not int(summary.coord(label, "open_water", 0)):
            no_twin.append(label)
    rows = []
    for name, text, unit, _ in TABLE:
        if name not in summary.ds:
            continue
        cells = []
        for label in labels:
            sem = summary.value(label, "ice_resistance_sem_N") if name == "ice_resistance_mean_N" else None
            cell = html.escape(_cell(summary, label, name, unit, sem))
            if name in FLAGS:
                css = {"yes": "ok", "no": "fail"}.get(cell, "na")
                cell = f'<span class="{css}">{cell}</span>'
            ref = twins.get(label)
            if ref and name not in FLAGS and name not in NO_DELTA and not name.startswith("ice_"):
                a, b = summary.value(label, name), summary.value(ref, name)
                if math.isfinite(a) and math.isfinite(b) and abs(b) > 1e-12:
                    cell += f'<span class="delta">({100 * (a - b) / abs(b):+.1f} %)</span>'
            cells.append(Markup(cell))
        rows.append({"label": text, "unit": unit, "cells": cells})
    headers = [f"{label}" + (f" (vs {twins[label]})" if label in twins else "") for label in labels]
    return {"headers": headers, "rows": rows}, no_twin


# short titles of the headline metrics in the sweep figures and difference tables
HEADLINE_TITLES = {
    "tactical_diameter_m": "tactical diameter", "advance_m": "advance", "steady_speed_m_s": "steady speed",
    "speed_loss_pct": "speed loss against open water", "ice_resistance_mean_N": "mean ice resistance",
    "ice_yaw_moment_steady_mean_N_m": "mean ice yaw moment, steady turn",
    "zigzag_first_overshoot_deg": "first overshoot angle",
    "zigzag_second_overshoot_deg": "second overshoot angle",
    "zigzag_time_to_second_execute_s": "time to the second execute",
}


def _title(summary: Summary, metric: str) -> str:
    return HEADLINE_TITLES.get(metric) or str(summary.ds[metric].attrs.get("long_name", metric))


def _published_points(reference: dict, metric: str, refcase: str) -> list[tuple[float, str]]:
    return [(float(v["value"]), v["label"]) for comp in reference.get("comparisons", [])
            if comp["metric"] == metric and comp["reference_case"] == refcase for v in comp["values"]]


def _sweep_figures(group: dict, summary: Summary, reference: dict) -> list[dict]:
    """Per swept parameter, one grid: a panel per headline metric (those collect compared
    for this sweep) against the parameter; the other parameters, if any, as series."""
    metrics = list(dict.fromkeys(str(r["metric"]) for r in summary.differences(group["name"])))
    labels, figs = group["cases"], []
    for dotted in group["parameters"]:
        coord = dotted.replace(".", "__")
        others = [p.replace(".", "__") for p in group["parameters"] if p != dotted]
        values = list(dict.fromkeys(summary.coord(label, coord) for label in labels))
        numeric = all(isinstance(v, (int, float, np.number)) and not isinstance(v, bool) for v in values)
        x_of = {v: float(v) if numeric else float(k) for k, v in enumerate(values)}
        unit = summary.ds[coord].attrs.get("units", "") if coord in summary.ds.coords else ""
        panels = []
        for metric in metrics:
            series: dict[str, dict] = {}
            published = []
            for label in labels:
                key = ", ".join(f"{o.replace('__', '.')} = {summary.coord(label, o)}" for o in others)
                entry = series.setdefault(key, {"label": key, "points": [], "means": []})
                x = x_of[summary.coord(label, coord)]
                entry["points"].append((x, summary.members_values(label, metric)))
                entry["means"].append((x, *summary.interval(label, metric)))
                refcase = str(summary.coord(label, "reference_case"))
                published += [(x, v, lab) for v, lab in _published_points(reference, metric, refcase)]
            m_unit = summary.ds[metric].attrs.get("units", "")
            panels.append({"title": _title(summary, metric),
                           "ylabel": f"{_title(summary, metric)} ({m_unit})",
                           "xlabel": dotted + (f" ({unit})" if unit else ""),
                           "ticks": None if numeric else [(x_of[v], str(v)) for v in values],
                           "series": list(series.values()), "published": published})
        if panels:
            figs.append({"src": _data_uri(figures.sweep_panels(panels)),
                         "alt": f"headline metrics against {dotted}, {group['title']}",
                         "caption": f"Headline metrics against {dotted}. Small dots: each realization "
                                    "(ice field); squares: their mean with its 95 % t-interval (no bar: "
                                    "one realization); open diamonds: the reference study's published "
                                    "value, where the project has one (data/reference/published.yaml)."})
    return figs


def _difference_rows(summary: Summary, sweep: str) -> list[dict]:
    rows = []
    for r in summary.differences(sweep):
        unit = str(r["metric_units"])
        n, paired = int(r["difference_n"]), bool(int(r["difference_paired"]))
        defined = math.isfinite(float(r["difference_ci95_low"]))
        interval = (f"{fmt(r['difference_ci95_low'], unit)} to {fmt(r['difference_ci95_high'], unit)}"
                    if defined else "undefined (n = 1)" if n == 1 else "— (no values)" if n == 0 else "—")
        rows.append({"parameter": str(r["parameter"]),
                     "change": f"{r['from_value']} → {r['to_value']}",
                     "metric": _title(summary, str(r["metric"])), "unit": unit,
                     "difference": fmt(r["difference_mean"], unit), "interval": interval,
                     "paired": "paired" if paired else "unpaired (Welch)",
                     "resolved": "yes" if int(r["difference_resolved"]) else "no",
                     "min_resolvable": fmt(r["difference_min_resolvable"], unit),
                     "power80": fmt(r["difference_min_detectable_power80"], unit), "n": n})
    return rows


def _floe_notes(summary: Summary, labels: list[str], ice_cache, reference: dict) -> list[str]:
    """Where a case's field holds more floes than the reference study's count for it, say so
    and why (data/reference/published.yaml `floe_counts`)."""
    counts = {case: item for item in reference.get("floe_counts", []) for case in item["reference_cases"]}
    notes = []
    for label in labels:
        item = counts.get(str(summary.coord(label, "reference_case")))
        members = summary.members(label)
        ice = ice_cache.get(members[0]) if members else None
        if item is None or ice is None:
            continue
        n = int(ice.attrs.get("n_floes", ice.sizes.get("floe", 0)))
        if n > item["n_floes"]:
            area = ice.attrs.get("region_area_m2")
            where = f" over {float(area):,.0f} m²" if area is not None else ""
            notes.append(f"{label}: its field holds {n:,} floes{where}, more than the reference study's "
                         f"{item['label']}: the field was enlarged to hold the whole manoeuvre with 2 beams "
                         "of ice beyond the hull.")
    return notes


def _data_uri(png: bytes) -> str:
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


def _group_figures(group, summary: Summary, runs_cache, ice_cache) -> list[dict]:
    labels = group["cases"]
    runs = {label: [runs_cache[m] for m in summary.members(label) if runs_cache.get(m) is not None]
            for label in labels}
    runs = {k: v for k, v in runs.items() if v}
    if not runs:
        return []
    iced = [(label, m) for label in labels for m in summary.members(label)[:1]
            if ice_cache.get(m) is not None and ice_cache[m].sizes.get("floe", 0) > 0]
    ice = ice_run = None
    note = "no ice (open water)"
    if iced:
        ice_label, ice_id = iced[0]
        ice, ice_run = ice_cache[ice_id], runs_cache.get(ice_id)
    png, when = figures.trajectories(runs, ice, ice_run)
    if ice is not None:
        n = ice.sizes["floe"]
        note = f"behind: the ice field of {ice_label} ({n:,} floes, light grey) {when}"
    figs = [{"src": _data_uri(png), "alt": f"trajectories, {group['title']}",
             "caption": f"Midship tracks in the earth frame with the waterline drawn at equal "
                        f"time intervals; dots: rudder execute; {note}."}]
    fields = {json.dumps(ice_cache[m].attrs.get("ice_config", ""), sort_keys=True)
              + str(ice_cache[m].sizes.get("floe")) for _, m in iced}
    if len(fields) > 1:
        items = [(label, runs_cache[m], ice_cache[m]) for label, m in iced if runs_cache.get(m) is not None]
        figs.append({"src": _data_uri(figures.trajectory_panels(items)),
                     "alt": f"trajectories in each case's own ice field, {group['title']}",
                     "caption": "Each case in its own ice field (floes at the run's last snapshot, "
                                "or as injected where the run has none)."})
    open_water = frozenset(label for label in runs if int(summary.coord(label, "open_water", 0)))
    figs.append({"src": _data_uri(figures.histories(runs, open_water)),
                 "alt": f"time histories, {group['title']}",
                 "caption": "Time histories; dotted: rudder execute. Heading counter-clockwise "
                            "from earth +x (a starboard turn decreases it); rudder angle positive "
                            "to starboard; lateral ice force and rudder force along body y (to "
                            "port); ice yaw moment counter-clockwise positive; heave of the centre "
                            "of gravity, up positive."
                            + ("" if len(open_water) == len(runs) else
                               f" Ice loads (open-water cases left out): the light band is the signal "
                               f"as recorded, the line its {figures.SMOOTH_S:g} s moving average.")})
    return figs


def _provenance(summary: Summary, runs_cache) -> dict:
    rows, total, run_versions = [], 0.0, {}
    batches_counted = set()   # a batch's runs share its wall time: counted once
    for label in summary.labels:
        for cid in summary.members(label):
            run = runs_cache.get(cid)
            if run is None:
                rows.append([cid, "—", "—", "—", "—", "—", "—"])
                continue
            a = run.attrs
            wall = float(a.get("provenance_wall_time_s", math.nan))
            batch = a.get("provenance_batch")
            if math.isfinite(wall) and (batch is None or batch not in batches_counted):
                total += wall
            if batch is not None:
                batches_counted.add(batch)
            rev = str(a.get("provenance_git_revision", "—"))
            rows.append([cid, a.get("provenance_device", "—"), fmt(wall, decimals=1),
                         f"{float(a.get('time_step_s', math.nan)):.3g}",
                         str(a.get("provenance_created_utc", "—")).replace("T", " ").replace("+00:00", ""),
                         rev[:12] + ("-dirty" if rev.endswith("-dirty") else ""),
                         a.get("provenance_host", "—")])
            try:
                for k, v in json.loads(a.get("provenance_versions", "{}")).items():
                    run_versions.setdefault(k, set()).add(v)
            except json.JSONDecodeError:
                pass
    mine = versions()
    names = sorted(set(run_versions) | set(mine), key=str.lower)
    vrows = [[n, ", ".join(sorted(run_versions.get(n, {"—"}))), mine.get(n, "—")] for n in names]
    mixed = [n for n, v in run_versions.items() if len(v) > 1]
    note = ("All runs used the same package versions." if not mixed else
            "Runs used different versions of: " + ", ".join(sorted(mixed)) + ".")
    config = json.loads(summary.ds.attrs.get("study_config", "{}"))
    text = yaml.safe_dump(config, sort_keys=False, allow_unicode=True)
    return {"runs": rows, "total_wall": fmt(total, decimals=1) if rows else "",
            "versions": vrows, "versions_note": note, "report_git": git_revision(),
            "report_host": platform.node(), "config_yaml": text,
            "config_lines": text.count("\n")}


def _rel(path, base: Path) -> str | None:
    if not path:
        return None
    try:
        return Path(os.path.relpath(Path(path).resolve(), base.resolve())).as_posix()
    except ValueError:  # another drive (Windows): keep it as given
        return Path(path).as_posix()


def _anchor(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")


# ---------------------------------------------------------------- entry point
def render_report(summary_nc, case_files: dict[str, dict], out_html, published_yaml) -> Path:
    """Write the study report to `out_html` (atomically) and return its path."""
    out_html = Path(out_html)
    with xr.open_dataset(summary_nc) as ds:
        summary = Summary(ds.load())
    runs_cache = {cid: _load(f.get("run")) for cid, f in case_files.items()}
    ice_cache = {cid: _load(f.get("ice")) for cid, f in case_files.items()}
    reference = yaml.safe_load(Path(published_yaml).read_text())

    groups = summary.groups()
    group_of = {label: g["title"].replace("Sweep: ", "") for g in groups for label in g["cases"]}
    sections = []
    for g in groups:
        table, no_twin = _group_table(summary, g["cases"])
        anchor = f"group-{_anchor(g['name'])}"
        sweep = g["name"] not in ("cases", "other")
        sections.append({**g, "anchor": anchor, "table": table, "no_twin": no_twin,
                         "sweep_figures": _sweep_figures(g, summary, reference) if sweep else [],
                         "differences": _difference_rows(summary, g["name"]) if sweep else [],
                         "warnings": coverage_warnings(summary, g["cases"]),
                         "floe_notes": _floe_notes(summary, g["cases"], ice_cache, reference),
                         "figures": _group_figures(g, summary, runs_cache, ice_cache)})

    toc = [{"anchor": "overview", "title": "Overview", "children": []},
           {"anchor": "validation", "title": "Comparison with the published study", "children": []}]
    toc += [{"anchor": s["anchor"], "title": s["title"],
             "children": ([{"anchor": f"{s['anchor']}-answer", "title": "The sweep's answer"}]
                          if s["sweep_figures"] or s["differences"] else [])
             + [{"anchor": f"{s['anchor']}-metrics", "title": "Metrics"}]} for s in sections]
    switches = _physics_switches(runs_cache)
    toc += [{"anchor": "model-limits", "title": "The model and what it leaves out",
             "children": [{"anchor": "model-switches", "title": "The physics switches in this study"}]
             if switches else []},
            {"anchor": "provenance", "title": "Provenance", "children": [
                {"anchor": "provenance-runs", "title": "Runs"},
                {"anchor": "provenance-versions", "title": "Software"},
                {"anchor": "provenance-config", "title": "Study configuration"}]},
            {"anchor": "files", "title": "Data files", "children": []}]

    base = out_html.parent
    files = []
    for label in summary.labels:
        for cid in summary.members(label):
            f = case_files.get(cid, {})
            files.append({"case": cid, "links": [_rel(f.get("ice"), base), _rel(f.get("run"), base),
                                                  _rel(f.get("metrics"), base)]})
    scale = next((r.attrs["scale_factor"] for r in runs_cache.values()
                  if r is not None and "scale_factor" in r.attrs), reference.get("scale_factor", ""))

    env = jinja2.Environment(loader=jinja2.FileSystemLoader(HERE / "templates"),
                             autoescape=jinja2.select_autoescape(["html", "j2"]),
                             trim_blocks=True, lstrip_blocks=True)
    study = summary.ds.attrs.get("study", "")
    page = env.get_template("report.html.j2").render(
        title=f"Turning through brash ice — study “{study}”",
        study=study,
        description=summary.ds.attrs.get("study_description", "").strip(),
        generated_utc=_dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M UTC"),
        n_cases=len(summary.labels), n_realizations=summary.ds.sizes.get("realization", 1),
        scale_factor=scale, css=(HERE / "style.css").read_text(), toc=toc,
        overview=_overview(summary, group_of), validation=_validation(summary, reference),
        coverage_warnings=coverage_warnings(summary, summary.labels),
        reference={"source_title": " ".join(reference["source"]["title"].split()),
                   "source_method": reference["source"].get("method", ""),
                   "transcribed_from": reference["source"].get("transcribed_from", "")},
        groups=sections, model_limits=Markup(_model_limits()),
        physics_switches=switches,
        provenance=_provenance(summary, runs_cache), files=files,
        summary_link=_rel(summary_nc, base))
    out_html.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_html.with_name(f".{out_html.name}.tmp-{os.getpid()}")
    try:
        tmp.write_text(page, encoding="utf-8")
        os.replace(tmp, out_html)
    finally:
        tmp.unlink(missing_ok=True)
    return out_html


# The physics choices behind issue 17's items: each key's value in this study's ice cases,
# with the schema's own description of it (the single source of what a value means).
PHYSICS_SWITCHES = ("contact.hull_edge_contact", "water.free_surface", "ship.hull_pressure",
                    "water.floe_heave_added_mass", "water.form_drag_width")


def _physics_switches(runs_cache) -> list[dict]:
    """One row per physics switch: its value(s) over the study's ice runs (case ids by value
    where they differ) and what the schema says it does."""
    # the schema file as data (the report imports no upstream package: tests/test_layering.py)
    defs = yaml.safe_load((HERE.parent / "config" / "config.schema.yaml").read_text())["$defs"]
    configs = {}
    for cid, run in runs_cache.items():
        if run is None:
            continue
        case = json.loads(run.attrs.get("case_config", "{}"))
        if case.get("ice"):
            configs[cid] = case
    rows = []
    for key in PHYSICS_SWITCHES:
        section, name = key.split(".")
        node = defs[section]["properties"][name]
        by_value = {}      # the value as the config spells it: the ice cases that use it
        for cid, case in sorted(configs.items()):
            value = (case.get(section) or {}).get(name, node.get("default"))
            by_value.setdefault(_as_yaml(value), []).append(cid)
        if len(by_value) == 1:
            used = [f"{v} (every ice case)" for v in by_value]
        else:
            used = [f"{v}: {', '.join(c)}" for v, c in by_value.items()]
        rows.append({"key": key, "used": used, "default": _as_yaml(node.get("default")),
                     "description": " ".join(str(node.get("description", "")).split())})
    return rows if configs else []


def _as_yaml(value) -> str:
    """A scalar as a YAML config spells it: true, not True; flat, not 'flat'."""
    return yaml.safe_dump(value).removesuffix("...\n").strip()


def _model_limits() -> str:
    text = (HERE / "model_limits.html").read_text(encoding="utf-8")
    return re.sub(r"<!--.*?-->", "", text, flags=re.S).strip()
