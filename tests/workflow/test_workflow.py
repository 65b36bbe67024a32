"""The workflow through the `snakemake` command line on the quick study."""

import xarray as xr
import yaml

from solver.config import load_study

from helpers.commands import ROOT, run_snakemake

QUICK = ROOT / "configs" / "quick.yaml"


def jobs_planned(proc) -> dict[str, list[str]]:
    """rule -> case ids of the jobs a dry run lists."""
    jobs, rule = {}, None
    for line in proc.stdout.splitlines():
        line = line.strip()
        if line.startswith("rule ") and line.endswith(":"):
            rule = line[5:-1]
        elif line.startswith("wildcards:") and rule:
            wildcards = dict(kv.split("=") for kv in line[10:].replace(" ", "").split(","))
            jobs.setdefault(rule, []).append(wildcards.get("case", wildcards.get("study")))
    return jobs


def test_quick_study_writes_every_field_with_logs(quick_study):
    cases = load_study(QUICK).cases
    for case in cases:
        ds = xr.load_dataset(quick_study / f"results/quick/{case}/ice.nc")
        assert ds.attrs["case_id"] == case
        assert (quick_study / f"results/quick/logs/inject/{case}.log").read_text().strip()
        assert (quick_study / f"results/quick/benchmarks/inject/{case}.tsv").exists()
        for stage in ("run", "metrics"):
            assert (quick_study / f"results/quick/{case}/{stage}.nc").exists()
        assert (quick_study / f"results/quick/logs/simulate/{case}.log").read_text().strip()
        assert (quick_study / f"results/quick/benchmarks/simulate/{case}.tsv").exists()
    assert (quick_study / "reports/quick.html").stat().st_size > 10_000
    # Cases differing only in the rudder share one field.
    a = xr.load_dataset(quick_study / "results/quick/rudder-15deg/ice.nc")
    b = xr.load_dataset(quick_study / "results/quick/rudder-35deg/ice.nc")
    xr.testing.assert_equal(a, b)


def test_nothing_to_do_after_a_run_and_edits_rerun_only_what_they_touch(quick_study, tmp_path):
    proc = run_snakemake(quick_study, QUICK, "--dry-run")
    assert proc.returncode == 0 and "Nothing to be done" in proc.stdout + proc.stderr
    config = yaml.safe_load(QUICK.read_text())
    config["sweeps"]["shape"]["overrides"]["ice"]["concentration"] = 0.12  # S only
    config["sweeps"]["rudder"]["parameters"]["manoeuvre.rudder_angle_deg"] = [15, 25, 35]
    edited = tmp_path / "quick.yaml"
    edited.write_text(yaml.safe_dump(config))
    proc = run_snakemake(quick_study, edited, "--dry-run")
    assert proc.returncode == 0, proc.stderr
    jobs = jobs_planned(proc)
    changed = ["rudder-25deg", "shape-circle", "shape-square", "shape-triangle"]
    assert sorted(jobs["inject"]) == changed
    assert sorted(jobs["simulate"]) == changed
    assert sorted(jobs["metrics"]) == changed
    assert jobs["collect"] == ["quick"] and jobs["report"] == ["quick"]


def test_bad_config_stops_before_any_job(tmp_path):
    config = yaml.safe_load(QUICK.read_text())
    config["cases"]["V1"]["ice"]["thickness_m"] = 0
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(config))
    proc = run_snakemake(tmp_path / "work", bad)
    assert proc.returncode != 0
    assert "error: config: cases.V1.ice.thickness_m: 0 is out of range; allowed range " \
           "0 < thickness_m <= 20" in proc.stderr
    assert not (tmp_path / "work" / "results").exists()


def test_impossible_case_is_refused_before_any_job(tmp_path):
    """The cheap feasibility bounds (solver.ice.injector.check_ice) run in the workflow's
    config parsing: a concentration above the whole floes of the densest lattice stops `snakemake -n` too."""
    config = yaml.safe_load(QUICK.read_text())
    config["cases"]["V1"]["ice"]["concentration"] = 1.0  # beyond the densest square lattice
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(config))
    work = tmp_path / "work"
    for extra in (["--dry-run"], []):
        proc = run_snakemake(work, bad, *extra)
        assert proc.returncode != 0
        errors = [line for line in proc.stderr.splitlines() if line.startswith("error: ")]
        assert errors == ["error: config: cases.V1.ice.concentration: 1 is above what lattice "
                          "packing of squares can reach here (whole floes of the densest lattice "
                          "in the region, less the ice-free patch); allowed range 0.01 to "
                          "0.9769"], proc.stderr
        assert not (work / "results").exists()


def test_summary_has_every_case_with_units_and_parameters(quick_study):
    """summary.nc: one entry per case (x realization), every metric with units, the swept
    parameters as coordinates; summary.csv: one row per case with unit-named columns."""
    import pandas as pd

    cases = load_study(QUICK).cases
    ds = xr.load_dataset(quick_study / "results/quick/summary.nc")
    assert ds.sizes["case"] == len(cases) and ds.sizes["realization"] == 1
    assert sorted(ds.case.values.tolist()) == sorted(cases)
    for name, var in ds.data_vars.items():
        assert var.attrs.get("units"), name
        # the cases' values, or the sweeps' differences (solver.post.sweep_differences)
        assert var.dims[:1] == (("difference",) if name.startswith("difference_") else ("case",)), name
    for coord in ("ice__shape", "contact__youngs_modulus_MPa", "manoeuvre__rudder_angle_deg",
                  "reference_case"):
        assert coord in ds.coords
    assert ds.tactical_diameter_m.attrs["units"] == "m"
    table = pd.read_csv(quick_study / "results/quick/summary.csv")
    assert len(table) == len(cases)
    for column in ("case", "reference_case", "tactical_diameter_m", "steady_speed_m_s",
                   "speed_loss_pct", "ice_resistance_mean_N", "heave_amplitude_m"):
        assert column in table.columns
    v1 = ds.sel(case="V1").isel(realization=0)
    assert float(v1.ice_resistance_mean_N) > 0           # the tow meets the channel's floes
    v2 = ds.sel(case="V2").isel(realization=0)
    assert float(v2.ice_resistance_mean_N) == 0.0        # open water: no ice load at all
