"""The sweep's answer: the difference intervals (against hand computations with t quantiles
from a printed table), the neighbouring pairs of a sweep, and their place in summary.nc and
summary-differences.csv."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from solver.config import study_from_config
from solver.config.study import Study
from solver.post import (
    collect,
    paired_difference,
    t_quantile,
    welch_difference,
    write_metrics,
)
from solver.post.collect import _coverage_variables, case_label
from solver.post.sweep_differences import (
    TURN_HEADLINE,
    headline_metrics,
    neighbour_pairs,
    same_field,
)

from helpers import synthetic_runs as syn
from helpers.commands import ROOT

# Student t quantiles, as printed in any table (e.g. NIST/SEMATECH e-Handbook, table 1.3.6.7.2)
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571}
T80 = {2: 1.061, 3: 0.978, 4: 0.941}
TABLE_REL = 2e-4   # the table's 4 significant digits


def test_t_quantile_against_the_printed_table():
    for df, t in T975.items():
        assert t_quantile(0.975, df) == pytest.approx(t, rel=TABLE_REL)
    for df, t in T80.items():
        assert t_quantile(0.80, df) == pytest.approx(t, rel=6e-4)
    # not whole degrees of freedom (Welch): between its neighbours
    assert T975[4] < t_quantile(0.975, 3.5) < T975[3]


def test_paired_interval_by_hand():
    """d = b - a = (1, 2, 0.5): mean 7/6; squares of the deviations 1/36 + 25/36 + 16/36 =
    42/36, s^2 = 21/36, s = 0.763763; se = s / sqrt(3) = 0.440959; half = 4.303 x se =
    1.8974: (-0.731, 3.064), which holds 0: not resolved."""
    d = paired_difference([10.0, 12.0, 11.0], [11.0, 14.0, 11.5])
    assert d.paired and d.n == 3 and d.dof == 2
    assert d.mean == pytest.approx(7 / 6, rel=1e-12)
    assert d.min_resolvable == pytest.approx(1.8974, rel=TABLE_REL)
    assert d.low == pytest.approx(7 / 6 - 1.8974, rel=TABLE_REL)
    assert d.high == pytest.approx(7 / 6 + 1.8974, rel=TABLE_REL)
    assert not d.resolved


def test_paired_interval_resolved_and_its_power_80_detectable_difference():
    """d = (1.0, 1.2, 0.8, 1.0): mean 1, s^2 = 0.08 / 3, se = 0.0816497; half = 3.182 se =
    0.25981: (0.7402, 1.2598), resolved; 80 % power: (3.182 + 0.978) se = 0.33966."""
    d = paired_difference([5.0, 5.0, 5.0, 5.0], [6.0, 6.2, 5.8, 6.0])
    assert d.n == 4 and d.resolved
    assert d.mean == pytest.approx(1.0, rel=1e-12)
    assert d.min_resolvable == pytest.approx(0.25981, rel=TABLE_REL)
    assert d.low == pytest.approx(1.0 - 0.25981, rel=TABLE_REL)
    assert d.min_detectable_power80 == pytest.approx(0.33966, rel=4e-4)


def test_paired_uses_only_realizations_present_in_both():
    """(1, 2), (2, 3.5) pair; the third and fourth realizations each miss one case."""
    d = paired_difference([1.0, 2.0, np.nan, 4.0], [2.0, 3.5, 5.0, np.nan])
    # d = (1, 1.5): mean 1.25, s = 0.353553, se = 0.25, half = 12.706 x 0.25 = 3.1765
    assert d.n == 2 and d.mean == pytest.approx(1.25)
    assert d.min_resolvable == pytest.approx(3.1765, rel=TABLE_REL)


def test_one_realization_gives_no_interval():
    for d in (paired_difference([3.0], [4.0]), welch_difference([3.0], [4.0, 5.0])):
        assert d.mean == pytest.approx(1.0 if d.paired else 1.5)
        assert math.isnan(d.low) and math.isnan(d.high) and math.isnan(d.min_resolvable)
        assert math.isnan(d.min_detectable_power80) and not d.resolved and d.n == 1


def test_welch_interval_by_hand():
    """a = (1, 2, 3), b = (5, 6, 7): s^2 = 1 each, v = 1/3 each, se = sqrt(2/3) = 0.816497;
    Welch-Satterthwaite dof = (2/3)^2 / (2 (1/3)^2 / 2) = 4; half = 2.776 se = 2.2667:
    4 +- 2.2667, resolved."""
    d = welch_difference([1.0, 2.0, 3.0], [5.0, 6.0, 7.0])
    assert not d.paired and d.n == 3
    assert d.dof == pytest.approx(4.0, rel=1e-12)
    assert d.mean == pytest.approx(4.0)
    assert d.min_resolvable == pytest.approx(2.2667, rel=TABLE_REL)
    assert d.resolved and d.low == pytest.approx(4.0 - 2.2667, rel=TABLE_REL)


def test_welch_degrees_of_freedom_of_unequal_samples():
    """a = (10, 12, 14): v_a = 4/3; b = (15, 16, 17, 18): v_b = (5/3)/4 = 5/12; se^2 = 1.75;
    dof = 1.75^2 / ((4/3)^2 / 2 + (5/12)^2 / 3) = 3.0625 / 0.946759 = 3.23472."""
    d = welch_difference([10.0, 12.0, 14.0], [15.0, 16.0, 17.0, 18.0])
    assert d.mean == pytest.approx(4.5)
    assert d.dof == pytest.approx(3.23472, rel=1e-5)
    se = math.sqrt(1.75)
    assert T975[4] * se < d.min_resolvable < T975[3] * se
    assert d.n == 3


def test_neighbour_pairs_in_the_order_written_and_along_each_parameter():
    one = {f"c{v}": {"manoeuvre": {"rudder_angle_deg": v}} for v in (15, 25, 35)}
    pairs = neighbour_pairs("r", {"manoeuvre.rudder_angle_deg": [35, 15, 25]}, list(one), one)
    assert [(p.from_case, p.to_case) for p in pairs] == [("c35", "c15"), ("c15", "c25")]

    two = {f"{p}{q}": {"a": {"p": p}, "q": q} for p in (1, 2, 3) for q in ("x", "y")}
    pairs = neighbour_pairs("s", {"a.p": [1, 2, 3], "q": ["x", "y"]}, list(two), two)
    along_p = [(p.from_case, p.to_case) for p in pairs if p.parameter == "a.p"]
    along_q = [(p.from_case, p.to_case) for p in pairs if p.parameter == "q"]
    assert along_p == [("1x", "2x"), ("1y", "2y"), ("2x", "3x"), ("2y", "3y")]
    assert along_q == [("1x", "1y"), ("2x", "2y"), ("3x", "3y")]
    assert all(p.sweep == "s" for p in pairs)


def test_headline_metrics_by_manoeuvre_and_what_the_summary_has():
    turn, tow = {"manoeuvre": {"mode": "turn"}}, {"manoeuvre": {"mode": "tow"}}
    zigzag = {"manoeuvre": {"mode": "turn", "zigzag_deg": 10}}
    have = set(TURN_HEADLINE) - {"ice_yaw_moment_steady_mean_N_m"}
    assert headline_metrics([turn, turn], have) == [n for n in TURN_HEADLINE if n in have]
    assert headline_metrics([tow], have) == ["ice_resistance_mean_N"]
    assert headline_metrics([zigzag], {"zigzag_first_overshoot_deg", "advance_m"}) == [
        "zigzag_first_overshoot_deg"]


def test_fields_are_the_same_where_the_ice_sections_are():
    ice = {"shape": "square", "concentration": 0.4}
    assert same_field({"ice": ice}, {"ice": dict(reversed(ice.items()))})
    assert not same_field({"ice": ice}, {"ice": {**ice, "shape": "circle"}})
    assert not same_field({"ice": None}, {"ice": None})


def test_case_label_strips_the_realization_suffix():
    assert case_label("rudder-35deg-r0", 0) == "rudder-35deg"
    assert case_label("rudder-35deg-r2", 2) == "rudder-35deg"
    assert case_label("rudder-35deg", 0) == "rudder-35deg"
    assert case_label("V1-r1", 0) == "V1-r1"   # the suffix must be its own realization's


def test_coverage_flag_per_case():
    share = np.array([[1.0, 1.0], [1.0, 0.97], [np.nan, np.nan], [np.nan, np.nan]])
    first = {"a": {"ice": {}}, "b": {"ice": {}}, "c": {"ice": None}, "d": {"ice": {}}}
    out = _coverage_variables(share, first, list(first))
    assert list(out["ice_coverage_below_full"].values) == [0, 1, -1, -1]
    np.testing.assert_array_equal(out["ice_coverage_share_min"].values, [1.0, 0.97, np.nan, np.nan])
    absent = _coverage_variables(None, first, list(first))      # a metrics.nc without the share
    assert list(absent["ice_coverage_below_full"].values) == [-1] * 4


# ---------------------------------------------------------------- through collect
DIAMETERS = {15: [70.0, 71.0, 69.5], 35: [40.0, 41.5, 40.2]}   # realization k: one field for both
SPEEDS = {15: [0.70, 0.72, 0.69], 35: [0.60, 0.63, 0.61]}


def _ensemble_study(tmp_path):
    """The quick study's rudder (3 realizations, as `realizations: 3` expands them: ids
    `<id>-r<k>`) and shape sweeps (one each), with synthetic runs of known diameters."""
    config = yaml.safe_load((ROOT / "configs" / "quick.yaml").read_text())
    config["cases"] = {}
    config["sweeps"] = {"rudder": config["sweeps"]["rudder"],
                        "shape": {**config["sweeps"]["shape"],
                                  "parameters": {"ice.shape": ["square", "circle"]}}}
    single = study_from_config(config)
    cases, groups = {}, {}
    for name, ids in single.groups.items():
        for cid in ids:
            for k in range(3 if name == "rudder" else 1):
                rid = f"{cid}-r{k}" if name == "rudder" else cid
                cases[rid] = {**single.cases[cid], "id": rid, "realization": k}
                groups.setdefault(name, []).append(rid)
    paths = {}
    for cid, case in cases.items():
        angle, k = case["manoeuvre"]["rudder_angle_deg"], case["realization"]
        diameter, speed = (DIAMETERS[angle][k], SPEEDS[angle][k]) if cid.startswith("rudder") else \
            ({"square": 45.0, "circle": 44.0}[case["ice"]["shape"]], 0.7)
        run = syn.circle_turn(cid, diameter_m=diameter, speed_m_s=speed, dt=0.1, ice=case["ice"],
                              rudder_deg=float(angle), realization=k, ice_mean_N=50.0 + k, seed=k)
        run.to_netcdf(tmp_path / f"{cid}-run.nc")
        paths[cid] = write_metrics(tmp_path / f"{cid}-run.nc", None, tmp_path / f"{cid}-metrics.nc")
    study = Study(name="ens", realizations=3, cases=cases, groups=groups, config=single.config)
    swept = ["manoeuvre.rudder_angle_deg", "ice.shape"]
    return collect(paths, cases, swept, tmp_path / "summary.nc", tmp_path / "summary.csv", study=study)


def test_collect_writes_the_paired_differences_of_a_sweep(tmp_path):
    _ensemble_study(tmp_path)
    with xr.open_dataset(tmp_path / "summary.nc") as s:
        assert list(s.case.values) == ["rudder-15deg", "rudder-35deg", "shape-square", "shape-circle"]
        assert list(s.n_realizations.values) == [3, 3, 1, 1]
        assert list(s.case_id.values[0]) == ["rudder-15deg-r0", "rudder-15deg-r1", "rudder-15deg-r2"]
        assert list(s.case_group.values) == ["rudder", "rudder", "shape", "shape"]
        td = s.tactical_diameter_m.values
        rows = {(str(sw), str(m)): k for k, (sw, m) in enumerate(zip(s.sweep.values, s.metric.values))}
        k = rows[("rudder", "tactical_diameter_m")]
        assert s.parameter.values[k] == "manoeuvre.rudder_angle_deg"
        assert (s.from_value.values[k], s.to_value.values[k]) == ("15", "35")
        assert (s.from_case.values[k], s.to_case.values[k]) == ("rudder-15deg", "rudder-35deg")
        assert s.metric_units.values[k] == "m" and int(s.difference_paired[k]) == 1
        # by hand over the summary's own values: d_k, its mean and t(0.975, 2) s_d / sqrt(3)
        d = td[1] - td[0]
        half = T975[2] * np.std(d, ddof=1) / math.sqrt(3)
        assert float(s.difference_mean[k]) == pytest.approx(d.mean(), rel=1e-12)
        assert float(s.difference_min_resolvable[k]) == pytest.approx(half, rel=TABLE_REL)
        assert float(s.difference_ci95_high[k]) == pytest.approx(d.mean() + half, rel=TABLE_REL)
        assert int(s.difference_resolved[k]) == 1 and int(s.difference_n[k]) == 3
        # the synthetic diameters are exact to the 0.1 s sampling
        assert d.mean() == pytest.approx(np.mean(DIAMETERS[35]) - np.mean(DIAMETERS[15]), rel=1e-3)
        # different ice sections: unpaired, and one realization each gives no interval
        k = rows[("shape", "tactical_diameter_m")]
        assert int(s.difference_paired[k]) == 0 and int(s.difference_resolved[k]) == 0
        assert math.isnan(float(s.difference_ci95_low[k])) and int(s.difference_n[k]) == 1
        metrics = [str(m) for m, sw in zip(s.metric.values, s.sweep.values) if sw == "rudder"]
        assert metrics == [n for n in TURN_HEADLINE if n in s]
        shares = s.ice_coverage_share.values if "ice_coverage_share" in s else np.full((4, 3), np.nan)
        assert list(s.ice_coverage_below_full.values) == [
            -1 if not np.isfinite(shares[i]).any() else int(np.nanmin(shares[i]) < 1) for i in range(4)]
        table = pd.read_csv(tmp_path / "summary-differences.csv", keep_default_na=False, na_values=[""])
        assert len(table) == s.sizes["difference"]
        for name in ("difference_mean", "difference_ci95_low", "difference_min_resolvable",
                     "difference_min_detectable_power80", "difference_dof"):
            np.testing.assert_allclose(table[name].to_numpy(float), s[name].values, rtol=1e-9)
        for name in ("difference_paired", "difference_resolved", "difference_n"):
            assert list(table[name]) == [int(v) for v in s[name].values]
        assert list(table.to_value.astype(str)) == [str(v) for v in s.to_value.values]


def test_a_study_without_sweeps_has_an_empty_difference_table(tmp_path):
    config = yaml.safe_load((ROOT / "configs" / "quick.yaml").read_text())
    config["cases"], config["sweeps"] = {"V2": config["cases"]["V2"]}, {}
    study = study_from_config(config)
    syn.circle_turn("V2", diameter_m=37.0, speed_m_s=0.8, dt=0.1).to_netcdf(tmp_path / "V2-run.nc")
    paths = {"V2": write_metrics(tmp_path / "V2-run.nc", None, tmp_path / "V2-metrics.nc")}
    collect(paths, study.cases, [], tmp_path / "s.nc", tmp_path / "s.csv", study=study,
            out_differences_csv=tmp_path / "d.csv")
    with xr.open_dataset(tmp_path / "s.nc") as s:
        assert s.sizes["difference"] == 0
    table = pd.read_csv(tmp_path / "d.csv")
    assert len(table) == 0 and "difference_mean" in table.columns
