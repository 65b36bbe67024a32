"""Per-case metrics (the `metrics.nc` file) from a run's time histories (`run.nc`).

Turning metrics follow IMO MSC.137(76) through `solver.manoeuvre_metrics.turning_metrics`
(advance, transfer, tactical and steady turning diameters, steady speed, times to 90 and
180 deg); the speed loss compares the steady speed with the matching open-water case's.
Loads are averaged over a window: for a tow from the case's `manoeuvre.averaging_start_s`
(default: the second half of the run) to the end, for a turn from the rudder execute to
the end.

Standard error of the mean ice resistance: batch means (e.g. Flyvbjerg & Petersen 1989,
J. Chem. Phys. 91, 461; Schmeiser 1982, Oper. Res. 30, 556). The window's samples are
cut into `n` contiguous batches of equal length (the remainder dropped from the window's
start); SEM = std(batch means, ddof=1) / sqrt(n). The choice of `n`: 20 batches when each
is at least `MIN_BATCH_OVER_TAU` (10) integrated autocorrelation times long, else as many
as keep them that long, but never fewer than 10 (Schmeiser's 10-30 range; fewer batches
make the SEM itself too uncertain). When even 10 batches are shorter than 10 correlation
times the SEM is still given, and the variable's attribute `batches_longer_than_10_tau`
is 0 so a reader knows it may be low. The integrated autocorrelation time is estimated
with Sokal's automatic window (window M: the smallest with M >= 5 tau(M)).

Full-scale values by Froude scaling with scale factor lambda (run attribute
`scale_factor`): lengths x lambda, speeds x sqrt(lambda), times x sqrt(lambda), forces x
lambda^3 (same water density at both scales, as the study's 49.147 N -> 1.263 MN).

IMO flags (`imo_*_ok`) are int8: 1 meets the criterion, 0 fails it, -1 not assessed (the
run does not reach the metric, e.g. a tow); see their `flag_values` / `flag_meanings`.

A zig-zag run (`manoeuvre.zigzag_deg` set) has the zig-zag metrics
(`solver.manoeuvre_metrics.zigzag_metrics`) and NaN turning metrics; a turn the reverse.
The zig-zag criteria are MSC.137(76) 5.3.3.3 with L/V at full scale (Lpp x lambda over the
approach speed x sqrt(lambda)): 10/10 first overshoot <= 10 deg (L/V < 10 s), 20 deg
(L/V >= 30 s), 5 + (L/V)/2 between; 10/10 second overshoot <= 25, 40, 17.5 + 0.75 L/V;
20/20 first overshoot <= 25 deg; -1 for other zig-zags. Windows named in the metric: the
steady turn (`*_steady_mean_*`) is the steady speed's, from `manoeuvre.steady_from_deg` of
heading change to the end; `track_length_60s_m` the first 60 s after the execute. Zone
forces are body x (forward) and y (to port) means over the load window. The coverage share:
solver.post.coverage.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import CaseError
from ..ice.field_file import read_case_ice
from ..io import read_netcdf, write_netcdf
from ..manoeuvre_metrics import imo_zigzag_limit_deg, speed_loss_pct, turning_metrics, zigzag_metrics
from ..provenance import provenance_attrs
from ..variables import (
    METRICS,  # name -> (units, long_name), the summary's columns in order
    ZONES,
)
from .coverage import coverage_window_s, ice_coverage_share

MIN_BATCHES, MAX_BATCHES = 10, 20
MIN_BATCH_OVER_TAU = 10.0
IMO_TACTICAL_OVER_LPP = 5.0   # MSC.137(76) 5.3.3.1: tactical diameter < 5 Lpp
IMO_ADVANCE_OVER_LPP = 4.5    # MSC.137(76) 5.3.3.1: advance < 4.5 Lpp

FLAGS = ("imo_tactical_diameter_ok", "imo_advance_ok", "imo_zigzag_10_first_overshoot_ok",
         "imo_zigzag_10_second_overshoot_ok", "imo_zigzag_20_first_overshoot_ok")
TRACK_TIME_S = 60.0


@dataclass(frozen=True)
class BatchMeans:
    mean: float
    sem: float
    n_batches: int
    batch_length: int        # samples per batch
    tau_int: float           # integrated autocorrelation time, samples
    batches_long_enough: bool  # each batch >= MIN_BATCH_OVER_TAU tau_int


def integrated_autocorrelation_time(x, c: float = 5.0) -> float:
    """tau_int = 1 + 2 sum_k rho(k) in samples (1 for white noise), Sokal's window M >= c tau.

    With it, var(mean of N samples) ~ var(x) tau_int / N.
    """
    x = np.asarray(x, float)
    n = len(x)
    x = x - x.mean()
    if n < 2 or not np.any(x):
        return 1.0
    f = np.fft.rfft(x, 2 * n)
    acf = np.fft.irfft(f * np.conj(f))[:n]
    rho = acf / acf[0]
    taus = 2.0 * np.cumsum(rho) - 1.0   # tau(M) = 1 + 2 sum_{k=1..M} rho(k)
    ok = np.arange(n) >= c * taus
    m = int(np.argmax(ok)) if ok.any() else n - 1
    return float(max(taus[m], 1.0))


def batch_means_sem(x, n_batches: int | None = None) -> BatchMeans:
    """Mean of `x` and its standard error by batch means (see the module docstring for the
    choice of the batch count; pass `n_batches` to force one)."""
    x = np.asarray(x, float)
    x = x[np.isfinite(x)]
    n = len(x)
    if n < 2 * MIN_BATCHES and n_batches is None:
        return BatchMeans(float(x.mean()) if n else math.nan, math.nan, 0, 0, math.nan, False)
    tau = integrated_autocorrelation_time(x)
    if n_batches is None:
        n_batches = int(np.clip(n // math.ceil(MIN_BATCH_OVER_TAU * tau), MIN_BATCHES, MAX_BATCHES))
    b = n // n_batches
    means = x[n - n_batches * b:].reshape(n_batches, b).mean(axis=1)
    sem = float(np.std(means, ddof=1) / math.sqrt(n_batches))
    return BatchMeans(float(x.mean()), sem, n_batches, b, tau, b >= MIN_BATCH_OVER_TAU * tau)


def _case_config(ds: xr.Dataset) -> dict:
    text = ds.attrs.get("case_config", "{}")
    return json.loads(text) if isinstance(text, str) and text else {}


def _series(run: xr.Dataset, name: str, window: np.ndarray) -> np.ndarray:
    if name not in run:
        return np.full(int(window.sum()), np.nan)
    return np.asarray(run[name].values, float)[window]


def _mean(x):
    return float(np.mean(x)) if len(x) and np.all(np.isfinite(x)) else math.nan


def _half_range(x):
    return float(0.5 * (np.max(x) - np.min(x))) if len(x) and np.all(np.isfinite(x)) else math.nan


def execute_time_s(run: xr.Dataset) -> float:
    """When the rudder starts: the run's `rudder_execute_s`, else the case's `rudder_start_s`."""
    if "rudder_execute_s" in run.attrs:
        return float(run.attrs["rudder_execute_s"])
    return float(_case_config(run).get("manoeuvre", {}).get("rudder_start_s", 13.0))


def averaging_window_s(run: xr.Dataset) -> tuple[float, float]:
    """(start, end) of the load averaging window, s (see the module docstring)."""
    t = np.asarray(run["time"].values, float)
    if run.attrs.get("mode") == "tow":
        start = _case_config(run).get("manoeuvre", {}).get("averaging_start_s")
        start = 0.5 * (t[0] + t[-1]) if start is None else float(start)
    else:
        start = execute_time_s(run)
    return start, float(t[-1])


def _turning(run: xr.Dataset):
    """The steady part runs from the case's `manoeuvre.steady_from_deg` of heading change
    (180 by default) to the end of the run."""
    t = np.asarray(run["time"].values, float)
    steady_from = _case_config(run).get("manoeuvre", {}).get("steady_from_deg", 360.0)
    return turning_metrics(t, run["x0"].values, run["y0"].values,
                           np.radians(np.asarray(run["heading"].values, float)),
                           run["speed"].values, execute_s=execute_time_s(run),
                           steady_from_deg=steady_from, steady_span_deg=3600.0)


def _flag(value: float, limit: float) -> int:
    return -1 if not math.isfinite(value) else int(value < limit)


def _flag_at_most(value: float, limit: float) -> int:
    return -1 if not (math.isfinite(value) and math.isfinite(limit)) else int(value <= limit)


def zigzag_deg(run: xr.Dataset) -> float | None:
    """The zig-zag's rudder and check angle (deg) of a zig-zag run, else None."""
    man = _case_config(run).get("manoeuvre", {})
    angle = man.get("zigzag_deg")
    return float(angle) if angle and run.attrs.get("mode", "turn") == "turn" else None


def _steady_turn_window(run: xr.Dataset, execute_s: float) -> np.ndarray:
    """Samples of the steady turn: after the execute, from `manoeuvre.steady_from_deg` of
    heading change (the same default and part as the steady speed, see `_turning`) to the
    end of the run; all False if fewer than 3 (as turning_metrics)."""
    t = np.asarray(run["time"].values, float)
    heading = np.asarray(run["heading"].values, float)
    steady_from = _case_config(run).get("manoeuvre", {}).get("steady_from_deg", 360.0)
    turned = np.abs(heading - np.interp(execute_s, t, heading))
    steady = (t >= execute_s) & (turned >= steady_from)
    return steady if steady.sum() >= 3 else np.zeros_like(steady)


def track_length_m(run: xr.Dataset, start_s: float, span_s: float) -> float:
    """Distance sailed along the track (midship x0, y0) from `start_s` for `span_s`: the
    polyline through the samples, its ends interpolated; NaN if the run ends earlier."""
    t = np.asarray(run["time"].values, float)
    end = start_s + span_s
    if t[-1] < end - 1e-9 or t[0] > start_s:
        return math.nan
    inner = (t > start_s) & (t < end)
    tt = np.concatenate([[start_s], t[inner], [end]])
    x = np.interp(tt, t, np.asarray(run["x0"].values, float))
    y = np.interp(tt, t, np.asarray(run["y0"].values, float))
    return float(np.sum(np.hypot(np.diff(x), np.diff(y))))


def _zone_means(run: xr.Dataset, window: np.ndarray) -> dict[str, float]:
    """Mean ice force per hull zone and body axis (x, y) over the window (NaN if absent)."""
    out = {}
    force = np.asarray(run["ice_force_zone"].values, float) if "ice_force_zone" in run else None
    # run.nc's zone coordinate, else solver.simulate's order (the same as ZONES)
    labels = [str(z) for z in run["zone"].values] if "zone" in run.coords else list(ZONES)
    for zone in ZONES:
        for k, axis in enumerate(("x", "y")):
            value = math.nan
            if force is not None and zone in labels:
                value = _mean(force[window, labels.index(zone), k])
            out[f"ice_force_{axis}_{zone}_mean_N"] = value
    return out


def case_metrics(run: xr.Dataset, openwater: xr.Dataset | None = None,
                 wall_time_s: float | None = None, ice: xr.Dataset | None = None) -> xr.Dataset:
    """The metrics.nc dataset of one run; `openwater` is the matching open-water run (same
    ship and manoeuvre, ice null) for the speed loss, or None (speed loss NaN); `ice` the
    case's ice.nc for the coverage share (None: NaN)."""
    t0 = time.perf_counter()
    lam = float(run.attrs["scale_factor"])
    lpp = float(run.attrs["lpp_m"])
    mode = run.attrs.get("mode", "turn")
    zigzag = zigzag_deg(run)
    execute_s = execute_time_s(run)
    values = dict.fromkeys(METRICS, math.nan)

    if mode == "turn" and zigzag is None:
        turn = _turning(run)
        values.update({k: getattr(turn, k) for k in (
            "advance_m", "transfer_m", "tactical_diameter_m", "steady_turning_diameter_m",
            "steady_speed_m_s", "time_to_90deg_s", "time_to_180deg_s")})
        if openwater is not None and openwater.attrs.get("mode", "turn") == "turn":
            reference = _turning(openwater).steady_speed_m_s
            if math.isfinite(reference) and reference > 0:
                values["speed_loss_pct"] = speed_loss_pct(values["steady_speed_m_s"], reference)
    for name in ("advance", "transfer", "tactical_diameter", "steady_turning_diameter"):
        values[f"{name}_over_lpp"] = values[f"{name}_m"] / lpp
    values["advance_full_scale_m"] = values["advance_m"] * lam
    values["tactical_diameter_full_scale_m"] = values["tactical_diameter_m"] * lam
    values["steady_speed_full_scale_m_s"] = values["steady_speed_m_s"] * math.sqrt(lam)

    start, end = averaging_window_s(run)
    t = np.asarray(run["time"].values, float)
    window = (t >= start - 1e-9) & (t <= end)
    ice_r = _series(run, "ice_resistance", window)
    bm = batch_means_sem(ice_r)
    values["ice_resistance_mean_N"] = bm.mean
    values["ice_resistance_peak_N"] = float(np.max(ice_r)) if len(ice_r) else math.nan
    values["ice_resistance_sem_N"] = bm.sem
    values["ice_resistance_mean_full_scale_N"] = bm.mean * lam**3
    values["ice_lateral_force_mean_N"] = _mean(_series(run, "ice_force_y", window))
    values["ice_yaw_moment_amplitude_N_m"] = _half_range(_series(run, "ice_yaw_moment", window))
    heave = _series(run, "heave", window)
    values["heave_amplitude_m"] = _half_range(heave)
    values["heave_mean_sinkage_m"] = 0.0 - _mean(heave)   # 0.0 -: no -0.0 for a still hull
    values["heave_oscillation_amplitude_m"] = math.sqrt(2.0) * float(np.std(heave)) \
        if len(heave) and np.all(np.isfinite(heave)) else math.nan
    values.update(_zone_means(run, window))
    if mode == "turn":
        values["track_length_60s_m"] = track_length_m(run, execute_s, TRACK_TIME_S)
    if mode == "turn" and zigzag is None:
        steady = _steady_turn_window(run, execute_s)
        values["ice_yaw_moment_steady_mean_N_m"] = _mean(_series(run, "ice_yaw_moment", steady))
        values["ice_lateral_force_steady_mean_N"] = _mean(_series(run, "ice_force_y", steady))
    lpp_over_speed_s = math.nan
    if zigzag is not None:
        zz = zigzag_metrics(t, run["heading"].values, execute_s, zigzag)
        values["zigzag_first_overshoot_deg"] = zz.first_overshoot_deg
        values["zigzag_second_overshoot_deg"] = zz.second_overshoot_deg
        values["zigzag_time_to_second_execute_s"] = zz.time_to_second_execute_s
        # MSC.137(76): L / V at full scale, V the approach (test) speed
        approach = float(np.interp(execute_s, t, np.asarray(run["speed"].values, float)))
        lpp_over_speed_s = lpp * lam / (approach * math.sqrt(lam)) if approach > 0 else math.nan
    case = _case_config(run)
    region_kind = None
    if isinstance(case.get("ice"), dict):
        region_kind = (case["ice"].get("region") or {}).get("kind")
    coverage_window = coverage_window_s(run, execute_s, zigzag is not None, (start, end))
    values["ice_coverage_share"], coverage_attrs = ice_coverage_share(
        run, ice if case.get("ice") is not None else None, region_kind, coverage_window)
    for name, var in (("rudder_force_x_mean_N", "rudder_force_x"),
                      ("rudder_force_y_mean_N", "rudder_force_y"),
                      ("thrust_mean_N", "thrust"), ("torque_mean_N_m", "torque")):
        values[name] = _mean(_series(run, var, window))

    data = {}
    for name, (units, long_name) in METRICS.items():
        if name in FLAGS:
            continue
        data[name] = xr.Variable((), np.float64(values[name]), {"units": units, "long_name": long_name})
    imo_criteria = (("imo_tactical_diameter_ok", "tactical_diameter_over_lpp", IMO_TACTICAL_OVER_LPP),
                    ("imo_advance_ok", "advance_over_lpp", IMO_ADVANCE_OVER_LPP))
    flag_attrs = {"flag_values": np.array([-1, 0, 1], np.int8),
                  "flag_meanings": "not_assessed fails_criterion meets_criterion"}
    for name, metric, limit in imo_criteria:
        units, long_name = METRICS[name]
        data[name] = xr.Variable((), np.int8(_flag(values[metric], limit)), {
            "units": units, "long_name": long_name, **flag_attrs})
    zigzag_criteria = (("imo_zigzag_10_first_overshoot_ok", "zigzag_first_overshoot_deg", 10.0, "first"),
                       ("imo_zigzag_10_second_overshoot_ok", "zigzag_second_overshoot_deg", 10.0, "second"),
                       ("imo_zigzag_20_first_overshoot_ok", "zigzag_first_overshoot_deg", 20.0, "first"))
    for name, metric, check, which in zigzag_criteria:
        units, long_name = METRICS[name]
        limit = imo_zigzag_limit_deg(check, which, lpp_over_speed_s) if zigzag == check else math.nan
        data[name] = xr.Variable((), np.int8(_flag_at_most(values[metric], limit)), {
            "units": units, "long_name": long_name, **flag_attrs, "limit_deg": limit,
            "lpp_over_speed_full_scale_s": lpp_over_speed_s})
    data["ice_coverage_share"].attrs.update(coverage_attrs)
    data["track_length_60s_m"].attrs["window_s"] = TRACK_TIME_S
    data["ice_resistance_sem_N"].attrs.update({
        "method": "batch means: std(batch means, ddof=1) / sqrt(n_batches)",
        "n_batches": int(bm.n_batches), "batch_length_s": float(bm.batch_length * _dt(t)),
        "integrated_autocorrelation_time_s": float(bm.tau_int * _dt(t)),
        "batches_longer_than_10_tau": int(bm.batches_long_enough)})
    ds = xr.Dataset({name: data[name] for name in METRICS})

    attrs = {
        "title": "manoeuvre and load metrics of one case",
        "Conventions": "CF-1.10",
        "case_id": run.attrs.get("case_id", case.get("id", "")),
        "reference_case": case.get("reference_case", "") or "",
        "realization": int(case.get("realization", 0)),
        "mode": mode,
        "scale_factor": lam,
        "lpp_m": lpp,
        "averaging_start_s": float(start),
        "averaging_end_s": float(end),
        "rudder_execute_s": execute_s,
        "zigzag_deg": math.nan if zigzag is None else zigzag,
        "open_water_case_id": "" if openwater is None else str(openwater.attrs.get("case_id", "")),
        "case_config": run.attrs.get("case_config", json.dumps(case, sort_keys=True)),
    }
    attrs.update({f"run_{k}": v for k, v in run.attrs.items() if k.startswith("provenance_")})
    elapsed = time.perf_counter() - t0 if wall_time_s is None else wall_time_s
    attrs.update(provenance_attrs("cpu (numpy)", elapsed))
    ds.attrs = attrs
    return ds


def _dt(t: np.ndarray) -> float:
    return float(np.median(np.diff(t))) if len(t) > 1 else math.nan


def read_run(path: str | Path, option: str) -> xr.Dataset:
    """The run.nc in `path`; a CaseError naming `option` and the file if it is unreadable or
    not a run (no time histories, or no case_config: an ice.nc, say)."""
    run = read_netcdf(path, option)
    if "case_config" not in run.attrs or "time" not in run.dims:
        made_by = " it is an ice.nc (the output of inject);" if "ice_config" in run.attrs else ""
        raise CaseError(option, f"{path} is not a run.nc (no time histories with case_config);{made_by} "
                                "give the case's run.nc (python -m solver simulate)")
    return run


def write_metrics(run_path: str | Path, openwater_path: str | Path | None,
                  out_path: str | Path, names: tuple[str, str, str] = ("run", "openwater", "ice"),
                  ice_path: str | Path | None = None, ice_required: bool = False) -> Path:
    """Read run.nc (and the open-water run.nc, if any, and the case's ice.nc), write
    metrics.nc atomically. Without an ice.nc the coverage share is NaN, or a CaseError if
    the case has ice and `ice_required` (the command line). `names`: what errors call the
    three inputs (the workflow's input names, or the CLI's arguments)."""
    t0 = time.perf_counter()
    run = read_run(run_path, names[0])
    openwater = None if openwater_path is None else read_run(openwater_path, names[1])
    ice = read_case_ice(ice_path, _case_config(run), names[2], required=ice_required,
                        purpose=", for ice_coverage_share")
    ds = case_metrics(run, openwater, ice=ice)
    ds.attrs["provenance_wall_time_s"] = round(time.perf_counter() - t0, 3)
    return write_netcdf(ds, out_path)


def matching_open_water(case_id: str, cases: dict[str, dict]) -> str | None:
    """The open-water twin of a case for its speed loss: a turn case with `ice: null` and the
    same ship, water and manoeuvre (the same realization preferred); None if there is none
    (or the case is a tow). An open-water case is its own twin (speed loss 0)."""
    case = cases[case_id]
    if case.get("manoeuvre", {}).get("mode", "turn") != "turn":
        return None
    keys = ("ship", "water", "manoeuvre")
    found = [cid for cid, other in cases.items() if other.get("ice") is None
             and all(_canon(other.get(k)) == _canon(case.get(k)) for k in keys)]
    if not found:
        return None
    same = [cid for cid in found if cases[cid].get("realization", 0) == case.get("realization", 0)]
    return case_id if case_id in found else (same or found)[0]


def _canon(value):
    return json.dumps(value, sort_keys=True)
