"""Post-processing (solver.post): metrics against analytic trajectories and loads, the
batch-means standard error against known noise, the summary's layout."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from solver.config import load_study, study_from_config
from solver.post import (
    batch_means_sem,
    case_metrics,
    collect,
    ensemble_statistics,
    integrated_autocorrelation_time,
    matching_open_water,
    t_quantile,
    write_metrics,
)
from solver.post.metrics import METRICS

from helpers import synthetic_runs as syn
from helpers.commands import ROOT

D, U, LAM = 37.239, 0.841, 29.508

# metrics.nc, as docs/data-format.md lists it (written out here, not taken from the code)
DOCUMENTED = {
    "advance_m": "m", "transfer_m": "m", "tactical_diameter_m": "m",
    "steady_turning_diameter_m": "m", "steady_speed_m_s": "m/s", "time_to_90deg_s": "s",
    "time_to_180deg_s": "s", "speed_loss_pct": "%", "advance_over_lpp": "1",
    "transfer_over_lpp": "1", "tactical_diameter_over_lpp": "1",
    "steady_turning_diameter_over_lpp": "1", "advance_full_scale_m": "m",
    "tactical_diameter_full_scale_m": "m", "steady_speed_full_scale_m_s": "m/s",
    "ice_resistance_mean_full_scale_N": "N", "imo_tactical_diameter_ok": "1",
    "imo_advance_ok": "1", "ice_resistance_mean_N": "N", "ice_resistance_peak_N": "N",
    "ice_resistance_sem_N": "N", "ice_lateral_force_mean_N": "N",
    "ice_yaw_moment_amplitude_N_m": "N m", "heave_amplitude_m": "m",
    "heave_mean_sinkage_m": "m", "heave_oscillation_amplitude_m": "m",
    "rudder_force_x_mean_N": "N", "rudder_force_y_mean_N": "N", "thrust_mean_N": "N",
    "torque_mean_N_m": "N m", "ice_yaw_moment_steady_mean_N_m": "N m",
    "ice_lateral_force_steady_mean_N": "N",
    **{f"ice_force_{axis}_{zone}_{side}_mean_N": "N" for zone in ("bow", "midship", "stern")
       for side in ("port", "starboard") for axis in ("x", "y")},
    "track_length_60s_m": "m", "ice_coverage_share": "1", "zigzag_first_overshoot_deg": "deg",
    "zigzag_second_overshoot_deg": "deg", "zigzag_time_to_second_execute_s": "s",
    "imo_zigzag_10_first_overshoot_ok": "1", "imo_zigzag_10_second_overshoot_ok": "1",
    "imo_zigzag_20_first_overshoot_ok": "1",
}


@pytest.fixture(scope="module")
def circle():
    """A 35 deg-like turn sampled every 0.01 s, in ice of known loads."""
    return syn.circle_turn("S-test", diameter_m=D, speed_m_s=U, dt=0.01, ice={"shape": "square"},
                           ice_mean_N=20.0, ice_amp_N=3.0, ice_period_s=5.0, heave_amp_m=0.01,
                           thrust_N=65.191, torque_N_m=1.761)


@pytest.fixture(scope="module")
def circle_metrics(circle):
    openwater = syn.circle_turn("OW", diameter_m=D, speed_m_s=1.0, dt=0.01)
    return case_metrics(circle, openwater)


def test_circle_gives_the_exact_turning_metrics(circle_metrics):
    """A straight approach then a perfect circle: IMO metrics to 1e-6 relative (linear
    interpolation between 0.01 s samples at crossings where the curve is flat)."""
    m = {k: float(v) for k, v in circle_metrics.data_vars.items()}
    r, omega = D / 2, U / (D / 2)
    assert m["tactical_diameter_m"] == pytest.approx(D, rel=1e-6)
    assert m["advance_m"] == pytest.approx(r, rel=1e-6)
    assert m["transfer_m"] == pytest.approx(r, rel=1e-6)
    assert m["steady_turning_diameter_m"] == pytest.approx(D, rel=1e-9)
    assert m["steady_speed_m_s"] == pytest.approx(U, rel=1e-12)
    assert m["time_to_90deg_s"] == pytest.approx(0.5 * math.pi / omega, rel=1e-6)
    assert m["time_to_180deg_s"] == pytest.approx(math.pi / omega, rel=1e-6)
    assert m["tactical_diameter_over_lpp"] == pytest.approx(D / syn.LPP, rel=1e-6)
    assert m["advance_over_lpp"] == pytest.approx(r / syn.LPP, rel=1e-6)


def test_froude_scaling(circle_metrics):
    """Lengths x lambda, speeds x sqrt(lambda), forces x lambda^3 (exact arithmetic)."""
    m = {k: float(v) for k, v in circle_metrics.data_vars.items()}
    assert m["tactical_diameter_full_scale_m"] == pytest.approx(m["tactical_diameter_m"] * LAM, rel=1e-12)
    assert m["advance_full_scale_m"] == pytest.approx(m["advance_m"] * LAM, rel=1e-12)
    assert m["steady_speed_full_scale_m_s"] == pytest.approx(U * math.sqrt(LAM), rel=1e-12)
    assert m["ice_resistance_mean_full_scale_N"] == pytest.approx(m["ice_resistance_mean_N"] * LAM**3,
                                                                 rel=1e-12)


def test_full_scale_force_matches_the_studys_fsicr_figure():
    """STUDY.md: the FSICR 49.147 N is about 1.263 MN at full scale (to its 4 digits)."""
    m = case_metrics(syn.tow(mean_N=49.147, amp_N=0.0), None)
    assert float(m.ice_resistance_mean_full_scale_N) / 1e6 == pytest.approx(1.263, abs=5e-4)


def test_speed_loss_against_open_water(circle_metrics, circle):
    assert float(circle_metrics.speed_loss_pct) == pytest.approx(100 * (1 - U / 1.0), rel=1e-9)
    assert math.isnan(float(case_metrics(circle, None).speed_loss_pct))
    assert circle_metrics.attrs["open_water_case_id"] == "OW"


def test_loads_over_the_window_from_the_execute(circle_metrics, circle):
    """Ice loads are zero before the execute and mean + amp sin after: the window (execute
    to end) gives them; amplitudes are half the peak-to-peak (samples hit the peaks)."""
    m = {k: float(v) for k, v in circle_metrics.data_vars.items()}
    t = circle.time.values
    w = t >= 13.0
    assert m["ice_resistance_mean_N"] == pytest.approx(circle.ice_resistance.values[w].mean(), rel=1e-12)
    # a sinusoid's mean over a window T is within amp P / (pi T) of zero (partial period)
    assert m["ice_resistance_mean_N"] == pytest.approx(20.0, abs=3.0 * 5.0 / (math.pi * (t[-1] - 13.0)))
    assert m["ice_resistance_peak_N"] == pytest.approx(23.0, rel=1e-9)
    assert m["ice_yaw_moment_amplitude_N_m"] == pytest.approx(6.0, rel=1e-9)
    assert m["heave_amplitude_m"] == pytest.approx(0.01, rel=1e-9)
    assert m["thrust_mean_N"] == pytest.approx(65.191, rel=1e-12)
    assert m["torque_mean_N_m"] == pytest.approx(1.761, rel=1e-12)
    assert m["rudder_force_y_mean_N"] == pytest.approx(circle.rudder_force_y.values[w].mean(), rel=1e-12)
    assert m["ice_lateral_force_mean_N"] == pytest.approx(circle.ice_force_y.values[w].mean(), rel=1e-12)
    assert circle_metrics.attrs["averaging_start_s"] == 13.0


def test_tow_averages_from_averaging_start_and_has_no_turning_metrics():
    """A start-up transient of +100 N before averaging_start_s must not enter the mean;
    over 15 whole periods of the sinusoid the mean is the constant (1e-9 relative)."""
    run = syn.tow(mean_N=42.0, amp_N=5.0, period_s=2.0, averaging_start_s=10.0,
                  duration_s=40.0, transient_N=100.0)
    m = case_metrics(run, None)
    assert float(m.ice_resistance_mean_N) == pytest.approx(42.0, rel=1e-9)
    assert float(m.ice_resistance_peak_N) == pytest.approx(47.0, rel=1e-9)
    assert m.attrs["averaging_start_s"] == 10.0 and m.attrs["mode"] == "tow"
    for name in ("advance_m", "transfer_m", "tactical_diameter_m", "steady_turning_diameter_m",
                 "steady_speed_m_s", "time_to_90deg_s", "time_to_180deg_s", "speed_loss_pct",
                 "tactical_diameter_over_lpp", "tactical_diameter_full_scale_m"):
        assert math.isnan(float(m[name])), name
    assert int(m.imo_tactical_diameter_ok) == -1 and int(m.imo_advance_ok) == -1


def test_tow_window_defaults_to_the_second_half():
    run = syn.tow(mean_N=42.0, amp_N=5.0, period_s=2.0, averaging_start_s=None, duration_s=40.0,
                  transient_N=100.0)
    m = case_metrics(run, None)
    assert m.attrs["averaging_start_s"] == pytest.approx(20.0)
    assert float(m.ice_resistance_mean_N) == pytest.approx(42.0, rel=1e-9)


def test_imo_flags_are_int_and_follow_the_criteria(circle_metrics):
    """Tactical diameter < 5 Lpp, advance < 4.5 Lpp; a circle's advance is its radius."""
    assert circle_metrics.imo_tactical_diameter_ok.dtype.kind == "i"
    assert int(circle_metrics.imo_tactical_diameter_ok) == 1     # 37.2 m < 5 x 7.571 m
    assert int(circle_metrics.imo_advance_ok) == 1
    six = case_metrics(syn.circle_turn(diameter_m=6 * syn.LPP, speed_m_s=U, dt=0.05), None)
    assert (int(six.imo_tactical_diameter_ok), int(six.imo_advance_ok)) == (0, 1)  # advance 3 Lpp
    ten = case_metrics(syn.circle_turn(diameter_m=10 * syn.LPP, speed_m_s=U, dt=0.05), None)
    assert (int(ten.imo_tactical_diameter_ok), int(ten.imo_advance_ok)) == (0, 0)  # advance 5 Lpp


def test_every_variable_is_documented_with_units_and_long_name(circle_metrics):
    assert set(circle_metrics.data_vars) == set(DOCUMENTED)
    assert list(METRICS) == list(DOCUMENTED)   # the summary's column order is the doc's
    for name, var in circle_metrics.data_vars.items():
        assert var.dims == (), name
        assert var.attrs["units"] == DOCUMENTED[name], name
        assert var.attrs.get("long_name"), name
    attrs = circle_metrics.attrs
    assert attrs["case_id"] == "S-test"
    assert json.loads(attrs["case_config"])["id"] == "S-test"
    assert attrs["run_provenance_device"] == "synthetic"
    assert "run_provenance_git_revision" in attrs and "run_provenance_wall_time_s" in attrs
    assert attrs["provenance_device"].startswith("cpu")
    assert "provenance_versions" in attrs


def test_write_metrics_round_trip(tmp_path, circle):
    run_path, ow_path = tmp_path / "run.nc", tmp_path / "ow.nc"
    circle.to_netcdf(run_path)
    syn.circle_turn("OW", diameter_m=D, speed_m_s=1.0, dt=0.05).to_netcdf(ow_path)
    out = write_metrics(run_path, ow_path, tmp_path / "m" / "metrics.nc")
    with xr.open_dataset(out) as m:
        assert float(m.tactical_diameter_m) == pytest.approx(D, rel=1e-6)
        assert float(m.speed_loss_pct) == pytest.approx(15.9, rel=1e-6)
        assert m.imo_advance_ok.dtype.kind == "i" and int(m.imo_advance_ok) == 1
        assert m.attrs["provenance_wall_time_s"] >= 0
    assert not list((tmp_path / "m").glob(".*tmp*"))


# ---------------------------------------------------------------- batch means
def test_batch_means_sem_of_white_noise():
    """White noise sigma = 1, N = 4000: SEM = 1/sqrt(N). One estimate from 20 batches
    scatters by 1/sqrt(2 x 19) = 16 %; averaged over 400 series (fixed seed) by 0.8 %, so
    +-5 % is > 5 standard deviations (plus the c4 bias, -1.3 %). The spread of the 400
    sample means themselves must agree with the SEM to +-15 % (3.5 % expected scatter)."""
    rng = np.random.default_rng(20240611)
    n, reps = 4000, 400
    x = rng.standard_normal((reps, n))
    est = [batch_means_sem(row) for row in x]
    sems = np.array([e.sem for e in est])
    assert all(e.n_batches == 20 for e in est)
    assert sems.mean() * math.sqrt(n) == pytest.approx(1.0, abs=0.05)
    assert np.all((sems * math.sqrt(n) > 0.4) & (sems * math.sqrt(n) < 1.8))
    assert x.mean(axis=1).std(ddof=1) / sems.mean() == pytest.approx(1.0, abs=0.15)


def test_batch_means_sem_of_correlated_noise():
    """AR(1), phi = 0.9: tau_int = (1 + phi)/(1 - phi) = 19 samples, true SEM =
    sigma_x sqrt(tau_int / N). Batch means get it within -15 %/+10 % on average over 100
    series (bias ~ -tau/batch length ~ -2 %, scatter 1.6 %); the naive std/sqrt(N) is 4.4x
    too small. tau_int estimated within 15 %."""
    rng = np.random.default_rng(7)
    phi, n, reps = 0.9, 20000, 100
    e = rng.standard_normal((reps, n))
    x = np.empty_like(e)
    x[:, 0] = e[:, 0] / math.sqrt(1 - phi**2)
    for i in range(1, n):
        x[:, i] = phi * x[:, i - 1] + e[:, i]
    sigma_x = 1 / math.sqrt(1 - phi**2)
    tau = (1 + phi) / (1 - phi)
    true = sigma_x * math.sqrt(tau / n)
    est = [batch_means_sem(row) for row in x]
    ratio = np.mean([b.sem for b in est]) / true
    assert 0.85 < ratio < 1.10
    assert all(b.batches_long_enough for b in est)
    naive = np.mean(x.std(axis=1, ddof=1) / math.sqrt(n)) / true
    assert naive < 0.3
    taus = [integrated_autocorrelation_time(row) for row in x[:20]]
    assert np.mean(taus) == pytest.approx(tau, rel=0.15)


def test_sem_attributes_say_how_it_was_made(circle_metrics):
    a = circle_metrics.ice_resistance_sem_N.attrs
    assert 10 <= a["n_batches"] <= 20
    assert a["batch_length_s"] > 0 and a["integrated_autocorrelation_time_s"] > 0
    assert "batch means" in a["method"]


# ---------------------------------------------------------------- ensemble statistics
@pytest.mark.parametrize("df, q", [(1, 12.7062), (2, 4.3027), (4, 2.7764), (9, 2.2622),
                                   (29, 2.0452), (100, 1.9840)])
def test_t_quantile_against_tables(df, q):
    assert t_quantile(0.975, df) == pytest.approx(q, rel=2e-4)


def test_ensemble_statistics():
    mean, lo, hi, n = ensemble_statistics([1.0, 2.0, 3.0, np.nan])
    assert (mean, n) == (2.0, 3)
    assert hi - mean == pytest.approx(4.3027 * 1.0 / math.sqrt(3), rel=2e-4)
    assert mean - lo == pytest.approx(hi - mean)


# ---------------------------------------------------------------- collect
def _study_files(tmp_path, runs):
    cases, paths = {}, {}
    for run in runs:
        cid = run.attrs["case_id"]
        cases[cid] = json.loads(run.attrs["case_config"])
        run.to_netcdf(tmp_path / f"{cid}-run.nc")
    for cid in cases:
        ow = matching_open_water(cid, cases)
        paths[cid] = write_metrics(tmp_path / f"{cid}-run.nc",
                                   tmp_path / f"{ow}-run.nc" if ow else None,
                                   tmp_path / f"{cid}-metrics.nc")
    return cases, paths


def test_a_section_swept_whole_is_a_text_coordinate():
    """configs/ab_rudder.yaml sweeps ship.mmg, a mapping: its coordinate is each value's JSON
    (keys sorted, so equal mappings give equal text), '' where a case has none."""
    from solver.post.collect import _param_column

    col = _param_column([{"x_vr": -0.3, "n_r": -0.05}, None, {"n_r": -0.07, "x_vr": -0.4}])
    assert col.dtype == object
    assert list(col) == ['{"n_r": -0.05, "x_vr": -0.3}', "", '{"n_r": -0.07, "x_vr": -0.4}']
    assert json.loads(col[0]) == {"x_vr": -0.3, "n_r": -0.05}
    assert list(_param_column([15, None, 35.0])[[0, 2]]) == [15.0, 35.0]   # numbers stay numbers


def test_collect_writes_summary_and_tidy_csv(tmp_path):
    ice = {"shape": "square", "concentration": 0.4}
    runs = [syn.circle_turn("V2", diameter_m=D, speed_m_s=U, dt=0.1, reference_case="V2"),
            syn.circle_turn("R-35", diameter_m=40.0, speed_m_s=0.7, dt=0.1, ice=ice,
                            ice_mean_N=50.0, reference_case="R-35"),
            syn.circle_turn("R-15", diameter_m=70.0, speed_m_s=0.7, dt=0.1, ice=ice,
                            rudder_deg=15.0, ice_mean_N=50.0, reference_case="R-15"),
            syn.tow("V1", dt=0.05, ice={"shape": "square"}, reference_case="V1")]
    cases, paths = _study_files(tmp_path, runs)
    swept = ["manoeuvre.rudder_angle_deg", "ice.shape"]
    ds = collect(paths, cases, swept, tmp_path / "summary.nc", tmp_path / "summary.csv")
    with xr.open_dataset(tmp_path / "summary.nc") as s:
        assert dict(s.sizes) == {"case": 4, "realization": 1}
        assert list(s.case.values) == ["V2", "R-35", "R-15", "V1"]
        assert list(s.reference_case.values) == ["V2", "R-35", "R-15", "V1"]
        assert list(s.manoeuvre__rudder_angle_deg.values) == [35.0, 35.0, 15.0, 35.0]
        assert list(s.ice__shape.values) == ["", "square", "square", "square"]
        for name, unit in DOCUMENTED.items():
            assert s[name].dims == ("case", "realization")
            assert s[name].attrs["units"] == unit
        sl = s.speed_loss_pct.values[:, 0]
        assert sl[0] == pytest.approx(0.0, abs=1e-9)
        assert sl[1] == pytest.approx(100 * (1 - 0.7 / U), rel=1e-9)
        assert math.isnan(sl[2]) and math.isnan(sl[3])   # no 15 deg open water; a tow
        assert s.imo_advance_ok.values[3, 0] == -1
    table = pd.read_csv(tmp_path / "summary.csv", keep_default_na=False, na_values=[""])
    assert list(table.columns) == ["case", "realization", "case_id", "reference_case",
                                   "manoeuvre__rudder_angle_deg", "ice__shape", *DOCUMENTED]
    assert len(table) == 4
    assert table.tactical_diameter_m.iloc[0] == pytest.approx(D, rel=1e-5)   # 0.1 s samples
    assert table.imo_tactical_diameter_ok.dtype.kind == "i"
    assert ds.attrs["provenance_device"].startswith("cpu")


def test_collect_groups_realizations_and_gives_ensemble_statistics(tmp_path):
    ice = {"shape": "square", "concentration": 0.4}
    diameters = [40.0, 41.0, 42.5]
    runs = [syn.circle_turn(f"R-35.r{k}" if k else "R-35", diameter_m=d, speed_m_s=0.7, dt=0.1,
                            ice=ice, realization=k, reference_case="R-35")
            for k, d in enumerate(diameters)]
    runs.append(syn.circle_turn("V2", diameter_m=D, speed_m_s=U, dt=0.1, reference_case="V2"))
    cases, paths = _study_files(tmp_path, runs)
    collect(paths, cases, ["manoeuvre.rudder_angle_deg"], tmp_path / "s.nc", tmp_path / "s.csv")
    with xr.open_dataset(tmp_path / "s.nc") as s:
        assert list(s.case.values) == ["R-35", "V2"]
        assert list(s.realization.values) == [0, 1, 2]
        assert list(s.case_id.values[0]) == ["R-35", "R-35.r1", "R-35.r2"]
        assert list(s.case_id.values[1]) == ["V2", "", ""]
        assert list(s.n_realizations.values) == [3, 1]
        td = s.tactical_diameter_m.values
        assert np.isnan(td[1, 1:]).all()
        mean, lo, hi, _ = ensemble_statistics(td[0])
        assert float(s.tactical_diameter_m_ensemble_mean[0]) == pytest.approx(np.mean(diameters), rel=1e-6)
        assert float(s.tactical_diameter_m_ci95_high[0]) == pytest.approx(hi, rel=1e-12)
        half = 4.3027 * np.std(diameters, ddof=1) / math.sqrt(3)
        assert float(s.tactical_diameter_m_ci95_high[0] - s.tactical_diameter_m_ensemble_mean[0]) \
            == pytest.approx(half, rel=1e-3)
        assert s.tactical_diameter_m_ci95_low.attrs["units"] == "m"
    table = pd.read_csv(tmp_path / "s.csv", keep_default_na=False, na_values=[""])
    assert list(zip(table.case, table.realization)) == [("R-35", 0), ("R-35", 1), ("R-35", 2), ("V2", 0)]


def test_collect_records_what_the_report_shows(tmp_path):
    """Each case's open-water twin; and given the study, its parts, the FSICR value of each
    hull, and the study's name, description and config (none of those without it)."""
    from solver.ship.fsicr import model_scale_resistance_n

    config = yaml.safe_load((ROOT / "configs" / "quick.yaml").read_text())
    config["sweeps"]["shape"]["description"] = "Floe shape at equal floe area."
    summary_nc, files, cases, swept = syn.write_study(tmp_path, config)
    study = study_from_config(config)
    with xr.open_dataset(summary_nc) as s:
        assert list(s.group.values) == ["cases", "shape", "modulus", "rudder"]
        assert list(s.group_description.values) == ["", "Floe shape at equal floe area.", "", ""]
        assert json.loads(s.group_parameters.values[1]) == ["ice.shape"]
        assert dict(zip(s.case.values, s.case_group.values)) == {
            cid: name for name, ids in study.groups.items() for cid in ids}
        twins = dict(zip(s.case.values, s.open_water_twin.values))
        assert twins["rudder-35deg"] == "V2" and twins["shape-circle"] == "V2"
        assert twins["rudder-15deg"] == "" and twins["V1"] == ""
        v1, v2 = list(s.case.values).index("V1"), list(s.case.values).index("V2")
        fsicr = model_scale_resistance_n(cases["V1"])
        assert float(s.fsicr_channel_resistance_N[v1]) == pytest.approx(fsicr.model_scale_n, rel=1e-12)
        assert float(s.fsicr_channel_resistance_full_scale_N[v1]) == pytest.approx(fsicr.full_scale_n,
                                                                                 rel=1e-12)
        assert float(s.fsicr_brash_thickness_full_scale_m[v1]) == pytest.approx(0.049207 * LAM)
        assert s.fsicr_note.values[v1] == "" and "no ice" in s.fsicr_note.values[v2]
        assert math.isnan(float(s.fsicr_channel_resistance_N[v2]))
        for name in ("fsicr_channel_resistance_N", "fsicr_alpha_deg", "fsicr_brash_thickness_full_scale_m"):
            assert s[name].dims == ("case",) and s[name].attrs["units"] and s[name].attrs["long_name"]
        assert s.attrs["study"] == "quick" and s.attrs["study_description"] == config["description"]
        assert json.loads(s.attrs["study_config"]) == study.config
    bare = collect({c: f["metrics"] for c, f in files.items()}, cases, swept, tmp_path / "bare.nc",
                   tmp_path / "bare.csv")
    assert "group" not in bare.sizes and "case_group" not in bare.coords
    assert "fsicr_channel_resistance_N" not in bare and "study_config" not in bare.attrs
    assert list(bare.open_water_twin.values) == list(twins.values())


def test_matching_open_water_on_the_quick_study():
    cases = load_study(ROOT / "configs" / "quick.yaml").cases
    assert matching_open_water("rudder-35deg", cases) == "V2"
    assert matching_open_water("shape-circle", cases) == "V2"
    assert matching_open_water("rudder-15deg", cases) is None   # no 15 deg open-water case
    assert matching_open_water("V1", cases) is None             # a tow
    assert matching_open_water("V2", cases) == "V2"
