"""`snakemake --config realizations=N`: the study-level count from the command line, merged over
the study config, makes one job and one folder per realization."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from solver.config import load_study

from helpers.commands import ROOT, run_snakemake

QUICK = ROOT / "configs" / "quick.yaml"


def planned(proc, rule: str) -> list[str]:
    """The case ids of a dry run's jobs of `rule`."""
    ids, current = [], None
    for line in proc.stdout.splitlines():
        line = line.strip()
        if line.startswith("rule ") and line.endswith(":"):
            current = line[5:-1]
        elif line.startswith("wildcards:") and current == rule:
            ids.append(dict(kv.split("=") for kv in line[10:].replace(" ", "").split(","))["case"])
    return sorted(ids)


def test_command_line_realizations_plan_two_jobs_per_ice_case(tmp_path):
    proc = run_snakemake(tmp_path, QUICK, "--dry-run", "--config", "realizations=2",
                         "batch_realizations=never")   # a job a field on any machine
    assert proc.returncode == 0, proc.stderr
    single = load_study(QUICK).cases
    expected = sorted(cid if case["ice"] is None else f"{cid}-r{k}"
                      for cid, case in single.items() for k in ((0,) if case["ice"] is None else (0, 1)))
    assert "V2" in expected and "V1-r1" in expected and "rudder-35deg-r1" in expected
    for rule in ("inject", "simulate", "metrics"):
        assert planned(proc, rule) == expected


def test_command_line_realizations_without_a_configfile_override_the_paper_study(tmp_path):
    """No --configfile: the default study is read, and --config merged over it (V1 keeps its
    own count of two)."""
    cmd = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory",
           str(tmp_path), "--cores", "2", "--dry-run", "--config", "realizations=2"]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    ids = planned(proc, "inject")
    assert [c for c in ids if c.startswith("V1")] == ["V1-r0", "V1-r1"] and "V2" in ids
    assert [c for c in ids if c.startswith("rudder-35deg")] == ["rudder-35deg-r0", "rudder-35deg-r1"]
    # V1 on its own 2 fields, V2, two open-water turns and two zig-zags; 11 ice sweep cases x 2
    assert len(ids) == 7 + 11 * 2


def ens_config(tmp_path) -> Path:
    """A two-turn quick study (R 15 and 35 deg, and V2) of 4 s turns, as a file."""
    config = yaml.safe_load(QUICK.read_text())
    config["study"] = "ens"
    config["cases"] = {"V2": config["cases"]["V2"]}
    config["sweeps"] = {"rudder": config["sweeps"]["rudder"]}
    config["base"]["manoeuvre"].update(duration_s=4, rudder_start_s=1)   # a smoke test: 4 s
    study_file = tmp_path / "ens.yaml"
    study_file.write_text(yaml.safe_dump(config))
    return study_file


@pytest.fixture(scope="module")
def ens_run(tmp_path_factory):
    """That study with realizations=2 on the command line, run to summary.nc a job a
    realization (as on the CPU): its results folder."""
    tmp = tmp_path_factory.mktemp("ens")
    work = tmp / "work"
    proc = run_snakemake(work, ens_config(tmp), "results/ens/summary.nc", "--config",
                         "realizations=2", "batch_realizations=never")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return work / "results" / "ens"


@pytest.mark.slow
def test_two_realizations_give_two_fields_and_a_realization_dimension(ens_run):
    """Two fields per ice case, the same field at one realization across the rudder sweep,
    and a summary with a `realization` dimension of 2."""
    results = ens_run
    assert sorted(p.name for p in results.iterdir() if (p / "ice.nc").exists()) == \
        ["V2", "rudder-15deg-r0", "rudder-15deg-r1", "rudder-35deg-r0", "rudder-35deg-r1"]

    def floes(cid):
        ds = xr.load_dataset(results / cid / "ice.nc")
        assert ds.attrs["case_id"] == cid
        return ds.attrs["realization"], np.stack([ds.x.values, ds.y.values])

    for angle in (15, 35):
        (k0, a), (k1, b) = floes(f"rudder-{angle}deg-r0"), floes(f"rudder-{angle}deg-r1")
        assert (k0, k1) == (0, 1) and a.shape[1] > 100
        n = min(a.shape[1], b.shape[1])
        assert np.mean(np.hypot(*(a[:, :n] - b[:, :n])) > 1e-3) > 0.9   # two fields
    for k in (0, 1):   # common random numbers: one field at realization k
        np.testing.assert_array_equal(floes(f"rudder-15deg-r{k}")[1], floes(f"rudder-35deg-r{k}")[1])

    summary = xr.load_dataset(results / "summary.nc")
    assert summary.sizes["realization"] == 2 and summary.sizes["case"] == 3
    members = {tuple(str(v) for v in row) for row in summary["case_id"].values}
    assert members == {("V2", ""), ("rudder-15deg-r0", "rudder-15deg-r1"),
                       ("rudder-35deg-r0", "rudder-35deg-r1")}


def test_batch_realizations_plans_one_job_per_case_of_several_fields(tmp_path):
    """batch_realizations=always: a simulate job for each ensemble, writing its
    realizations' run.nc; open water (one field) keeps its own job."""
    proc = run_snakemake(tmp_path, QUICK, "--dry-run", "--config", "realizations=2",
                         "batch_realizations=always")
    assert proc.returncode == 0, proc.stderr
    assert planned(proc, "simulate") == ["V2"]
    batches = sorted({line.strip()[5:-1] for line in proc.stdout.splitlines()
                      if line.strip().startswith("rule simulate_batch_")})
    assert "simulate_batch_rudder_35deg" in batches and "simulate_batch_V1" in batches
    assert len(batches) == len(load_study(QUICK).cases) - 1      # every ice case, V2 aside
    assert planned(proc, "metrics") == planned(proc, "inject")   # every realization's metrics


@pytest.mark.slow
def test_a_batched_study_gives_each_realization_its_run_alone(ens_run, tmp_path):
    """The same study with batch_realizations=always: each run.nc is bit for bit the one of
    the job-a-realization run (on the same CPU), and so is the summary."""
    work = tmp_path / "work"
    proc = run_snakemake(work, ens_config(tmp_path), "results/ens/summary.nc", "--config",
                         "realizations=2", "batch_realizations=always")
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "simulate_batch_rudder_35deg" in proc.stderr
    batched = work / "results" / "ens"
    for cid in ("rudder-15deg-r0", "rudder-15deg-r1", "rudder-35deg-r0", "rudder-35deg-r1"):
        a, b = xr.load_dataset(ens_run / cid / "run.nc"), xr.load_dataset(batched / cid / "run.nc")
        for ds in (a, b):   # what differs between two runs: their wall time, batch, revision
            ds.attrs = {k: v for k, v in ds.attrs.items() if not k.startswith("provenance_")}
        xr.testing.assert_identical(a, b)
        assert cid in xr.open_dataset(batched / cid / "run.nc").attrs["provenance_batch"]
    assert (batched / "summary.csv").read_text() == (ens_run / "summary.csv").read_text()
