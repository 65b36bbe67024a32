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
from ..io import read_netcdf, write_netcdf
from ..manoeuvre_metrics import speed_loss_pct, turning_metrics
from ..provenance import provenance_attrs

MIN_BATCHES, MAX_BATCHES = 10, 20
MIN_BATCH_OVER_TAU = 10.0
IMO_TACTICAL_OVER_LPP = 5.0   # MSC.137(76) 5.3.3.1: tactical diameter < 5 Lpp
IMO_ADVANCE_OVER_LPP = 4.5    # MSC.137(76) 5.3.3.1: advance < 4.5 Lpp

# name -> (units, long_name), in the order of docs/data-format.md (the summary's columns).
METRICS: dict[str, tuple[str, str]] = {
    "advance_m": ("m", "advance at 90 deg heading change (IMO MSC.137(76))"),
    "transfer_m": ("m", "transfer at 90 deg heading change"),
    "tactical_diameter_m": ("m", "tactical diameter (transfer at 180 deg heading change)"),
    "steady_turning_diameter_m": ("m", "steady turning diameter, 2 U / |r| past 360 deg of turn"),
    "steady_speed_m_s": ("m/s", "steady speed in the turn, past 360 deg of turn"),
    "time_to_90deg_s": ("s", "time from rudder execute to 90 deg heading change"),
    "time_to_180deg_s": ("s", "time from rudder execute to 180 deg heading change"),
    "speed_loss_pct": ("%", "loss of steady turning speed against the matching open-water case"),
    "advance_over_lpp": ("1", "advance over Lpp"),
    "transfer_over_lpp": ("1", "transfer over Lpp"),
    "tactical_diameter_over_lpp": ("1", "tactical diameter over Lpp"),
    "steady_turning_diameter_over_lpp": ("1", "steady turning diameter over Lpp"),
    "advance_full_scale_m": ("m", "advance at full scale (Froude scaling, x lambda)"),
    "tactical_diameter_full_scale_m": ("m", "tactical diameter at full scale (x lambda)"),
    "steady_speed_full_scale_m_s": ("m/s", "steady turning speed at full scale (x sqrt(lambda))"),
    "ice_resistance_mean_full_scale_N": ("N", "mean ice resistance at full scale (x lambda^3)"),
    "imo_tactical_diameter_ok": ("1", "IMO criterion tactical diameter < 5 Lpp met"),
    "imo_advance_ok": ("1", "IMO criterion advance < 4.5 Lpp met"),
    "ice_resistance_mean_N": ("N", "mean ice resistance over the averaging window"),
    "ice_resistance_peak_N": ("N", "peak ice resistance over the averaging window"),
    "ice_resistance_sem_N": ("N", "standard error of the mean ice resistance (batch means)"),
    "ice_lateral_force_mean_N": ("N", "mean lateral ice force (body y, to port) over the window"),
    "ice_yaw_moment_amplitude_N_m": ("N m", "ice yaw moment amplitude, half its peak-to-peak range over the "
                                     "window"),
    "heave_amplitude_m": ("m", "heave amplitude, half its peak-to-peak range over the window"),
    "rudder_force_x_mean_N": ("N", "mean rudder force along body x over the window"),
    "rudder_force_y_mean_N": ("N", "mean rudder force along body y (to port) over the window"),
    "thrust_mean_N": ("N", "mean propeller disk thrust over the window"),
    "torque_mean_N_m": ("N m", "mean propeller disk torque over the window"),
}
FLAGS = ("imo_tactical_diameter_ok", "imo_advance_ok")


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


def case_metrics(run: xr.Dataset, openwater: xr.Dataset | None = None,
                 wall_time_s: float | None = None) -> xr.Dataset:
    """The metrics.nc dataset of one run; `openwater` is the matching open-water run (same
    ship and manoeuvre, ice null) for the speed loss, or None (speed loss NaN)."""
    t0 = time.perf_counter()
    lam = float(run.attrs["scale_factor"])
    lpp = float(run.attrs["lpp_m"])
    mode = run.attrs.get("mode", "turn")
    values = dict.fromkeys(METRICS, math.nan)

    if mode == "turn":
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
    values["heave_amplitude_m"] = _half_range(_series(run, "heave", window))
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
    for name, metric, limit in imo_criteria:
        units, long_name = METRICS[name]
        data[name] = xr.Variable((), np.int8(_flag(values[metric], limit)), {
            "units": units, "long_name": long_name, "flag_values": np.array([-1, 0, 1], np.int8),
            "flag_meanings": "not_assessed fails_criterion meets_criterion"})
    data["ice_resistance_sem_N"].attrs.update({
        "method": "batch means: std(batch means, ddof=1) / sqrt(n_batches)",
        "n_batches": int(bm.n_batches), "batch_length_s": float(bm.batch_length * _dt(t)),
        "integrated_autocorrelation_time_s": float(bm.tau_int * _dt(t)),
        "batches_longer_than_10_tau": int(bm.batches_long_enough)})
    ds = xr.Dataset({name: data[name] for name in METRICS})

    case = _case_config(run)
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
        "rudder_execute_s": execute_time_s(run),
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
                  out_path: str | Path, names: tuple[str, str] = ("run", "openwater")) -> Path:
    """Read run.nc (and the open-water run.nc, if any), write metrics.nc atomically. `names`:
    what errors call the two inputs (the workflow's input names, or the CLI's arguments)."""
    t0 = time.perf_counter()
    run = read_run(run_path, names[0])
    openwater = None if openwater_path is None else read_run(openwater_path, names[1])
    ds = case_metrics(run, openwater)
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
