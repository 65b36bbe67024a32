"""The study through a real SLURM cluster: profiles/slurm, the SLURM executor plugin,
sbatch, and jobs run by slurmd on a single-node cluster started on this machine
(tests/helpers/slurm_cluster.py). Where that cluster cannot be started, the cluster tests are
skipped with the reason, except under CI (CI=true), where they fail."""

from __future__ import annotations

import importlib.util
import os
import re
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr
import yaml

from solver.config import load_study

from helpers.commands import ROOT
from helpers.slurm_cluster import ClusterUnavailable, SlurmCluster, in_ci, running_daemons

QUICK = ROOT / "configs" / "quick.yaml"
PROFILE = ROOT / "profiles" / "slurm"
SETTINGS = ("BRASH_SLURM_PARTITION", "BRASH_SLURM_ACCOUNT", "BRASH_SLURM_GPU",
            "BRASH_SLURM_GPU_PARTITION")
# What the test cluster needs on top of the profile: no accounting database, so job
# status from squeue (MinJobAge is well over 3 x the first check's 2 s) and no account.
TEST_CLUSTER_ARGS = ("--slurm-status-command", "squeue",
                     "--slurm-init-seconds-before-status-checks", "2",
                     "--slurm-no-account", "--slurm-keep-successful-logs")
RUN_TIMEOUT_S = 900                 # a hang, not a slow machine: the study takes minutes
RULES = "\n".join(p.read_text() for p in [ROOT / "Snakefile",
                                           *(ROOT / "workflow" / "rules").glob("*.smk")])
HAS_SIMULATE = re.search(r"^rule\s+simulate\s*:", RULES, re.M) is not None
HAS_COLLECT = re.search(r"^rule\s+collect\s*:", RULES, re.M) is not None
HAS_PLUGIN = importlib.util.find_spec("snakemake_executor_plugin_slurm") is not None


def unavailable(reason: str):
    """Skip, or fail under CI, where the cluster test must run."""
    if in_ci():
        pytest.fail(f"CI=true: the SLURM test cannot run: {reason}", pytrace=False)
    pytest.skip(reason)


@pytest.fixture(scope="session")
def slurm_cluster(tmp_path_factory):
    """One cluster for every test here; stopped at the end, also after a failure, and
    then nothing of SLURM or munge may be left running."""
    if not HAS_PLUGIN:
        unavailable("snakemake-executor-plugin-slurm is not installed (test extras)")
    cluster = SlurmCluster(tmp_path_factory.mktemp("slurm-cluster"))
    try:
        cluster.start()
    except ClusterUnavailable as err:
        cluster.stop()
        unavailable(f"no SLURM test cluster on this machine: {err}")
    except BaseException:
        cluster.stop()
        raise
    try:
        yield cluster
    finally:
        cluster.stop()
        if cluster.started:
            left = running_daemons()
            assert not left, f"left running after the SLURM tests: {left}"


def clean_env(**settings: str) -> dict[str, str]:
    """This environment without SLURM's or the profile's variables, plus `settings`."""
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("SLURM_", "SBATCH_", "SRUN_", "SNAKEMAKE_SLURM"))
           and k not in SETTINGS}
    return env | settings


def snakemake(workdir: Path, *args: str, env: dict | None = None,
              snakefile: Path = ROOT / "Snakefile",
              timeout: float = RUN_TIMEOUT_S) -> subprocess.CompletedProcess:
    """`snakemake` through the SLURM profile, outputs under `workdir`. On a timeout the
    whole process group is killed (on SIGTERM Snakemake would wait for its jobs)."""
    workdir.mkdir(parents=True, exist_ok=True)
    cmd = [sys.executable, "-m", "snakemake", "-s", str(snakefile), "--directory",
           str(workdir), "--workflow-profile", str(PROFILE), *args]
    proc = subprocess.Popen(cmd, cwd=workdir, env=env or clean_env(), text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                            start_new_session=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, _ = proc.communicate()
        pytest.fail(f"snakemake ran over {timeout} s and was killed:\n{out[-4000:]}")
    except BaseException:                                # Ctrl-C, SIGTERM: no orphan
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        raise
    return subprocess.CompletedProcess(cmd, proc.returncode, out, "")


def submitted(out: str) -> dict[str, str]:
    """SLURM job id -> Snakemake job id, from the plugin's 'Job N has been submitted with
    SLURM jobid M' lines."""
    return {m[1]: m[0] for m in
            re.findall(r"Job (\d+) has been submitted with SLURM jobid (\d+)", out)}


def run_id(out: str) -> str:
    match = re.search(r"SLURM run ID: (\S+)", out)
    assert match, out[-3000:]
    return match[1]


def minutes(limit: str) -> int:
    """SLURM's time limit ('10:00', '1:00:00', '1-00:00:00') in minutes."""
    days, _, hms = limit.rpartition("-")
    parts = [int(p) for p in hms.split(":")]
    h, m, s = ([0] * (3 - len(parts)) + parts)
    return int(days or 0) * 1440 + h * 60 + m + (s > 0)


def profile_resources() -> dict[str, dict]:
    """What the profile asks for each rule, as the tests run it (no settings)."""
    import yte

    saved = {k: os.environ.pop(k) for k in SETTINGS if k in os.environ}
    try:
        profile = yte.process_yaml((PROFILE / "config.yaml").read_text(),
                                   require_use_yte=True)
    finally:
        os.environ.update(saved)
    default = profile["default-resources"]
    rules = set(profile["set-resources"]) | set(profile["set-threads"])
    return {"*": {"mem_mb": default["mem_mb"], "runtime": default["runtime"], "cpus": 1}} | {
        r: {"mem_mb": profile["set-resources"].get(r, {}).get("mem_mb", default["mem_mb"]),
            "runtime": profile["set-resources"].get(r, {}).get("runtime", default["runtime"]),
            "cpus": profile["set-threads"].get(r, 1)} for r in rules}


def rule_of(comment: str) -> str:
    """The plugin's job comment: 'rule_<rule>' or 'rule_<rule>_wildcards_<values>'."""
    return re.sub(r"_wildcards_.*$", "", comment).removeprefix("rule_")


def netcdf_files(results: Path) -> dict[str, Path]:
    return {str(p.relative_to(results)): p for p in sorted(results.rglob("*.nc"))}


# Attributes that differ between identical runs: provenance (time, host, wall time and
# real-time factor; also as metrics.nc's run_provenance_*).
RUN_DEPENDENT = re.compile(r"(^|_)provenance_")


def without_provenance(ds: xr.Dataset) -> xr.Dataset:
    ds = ds.copy()
    ds.attrs = {k: v for k, v in ds.attrs.items() if not RUN_DEPENDENT.search(k)}
    for var in ds.variables.values():
        var.attrs = {k: v for k, v in var.attrs.items() if not RUN_DEPENDENT.search(k)}
    return ds


def assert_same_netcdf(expected: Path, actual: Path) -> list[str]:
    """Both results/ trees hold the same NetCDF files (ice.nc, run.nc, ..., summary.nc:
    whatever the workflow made), identical in dimensions, coordinates, data variables and
    attributes, the run-dependent attributes aside. Returns the names."""
    want, got = netcdf_files(expected), netcdf_files(actual)
    assert want, f"no NetCDF file under {expected}"
    assert sorted(got) == sorted(want)
    for name in want:
        with xr.open_dataset(want[name]) as a, xr.open_dataset(got[name]) as b:
            try:
                xr.testing.assert_identical(without_provenance(b.load()),
                                            without_provenance(a.load()))
            except AssertionError as err:
                raise AssertionError(f"{name} differs between the runs: {err}") from None
    return list(want)


def assert_jobs_ran_on_slurm(cluster: SlurmCluster, out: str,
                             failed: frozenset[str] = frozenset()) -> dict[str, dict]:
    """Every job Snakemake submitted is in SLURM's own records: run by slurmd on the node,
    under this run's name, COMPLETED (FAILED for the jobs whose plugin comment, e.g.
    'rule_simulate_wildcards_quick_V1', is in `failed`), with the profile's time limit,
    memory and CPUs. Returns squeue's rows by job id."""
    jobs, name = submitted(out), run_id(out)
    assert jobs, f"no job went through sbatch:\n{out[-3000:]}"
    records = {r["JobId"]: r for r in cluster.records() if r.get("Name") == name}
    assert sorted(records, key=int) == sorted(jobs, key=int), (records.keys(), jobs)
    queue = {q["id"]: q for q in cluster.queue() if q["name"] == name}
    assert sorted(queue, key=int) == sorted(jobs, key=int)
    wanted = profile_resources()
    for job_id, q in queue.items():
        rule = rule_of(q["comment"])
        state = "FAILED" if q["comment"] in failed else "COMPLETED"
        assert records[job_id]["JobState"] == state, (q, records[job_id])
        assert q["state"] == state and records[job_id]["NodeList"] == "localhost", q
        want = wanted.get(rule, wanted["*"])
        assert minutes(q["time_limit"]) == want["runtime"], (rule, q)
        assert q["memory"] == f"{want['mem_mb']}M", (rule, q)
        assert int(q["cpus"]) == want["cpus"], (rule, q)
    assert failed <= {q["comment"] for q in queue.values()}, (failed, queue)
    return queue


def dry_run_resources(tmp_path: Path, **settings: str) -> dict[str, dict[str, str]]:
    """rule -> the resources a dry run through the profile lists for its first job."""
    proc = snakemake(tmp_path, "--configfile", str(QUICK), "--dry-run", "--forceall",
                     env=clean_env(**settings))
    assert proc.returncode == 0, proc.stdout[-3000:]
    resources = {}
    for rule, res in re.findall(r"^rule (\w+):\n(?:    .*\n)*?    resources: (.*)$",
                                proc.stdout, re.M):
        resources.setdefault(rule, dict(kv.split("=", 1) for kv in res.split(", ")))
    assert "inject" in resources, proc.stdout[-3000:]
    return resources


@pytest.mark.slow
def test_profile_takes_partition_account_and_gpu_from_the_environment(tmp_path):
    """What a user fills in reaches every job; the GPU only the solver's (a dry run: no
    cluster needed)."""
    if not HAS_PLUGIN:
        unavailable("snakemake-executor-plugin-slurm is not installed (test extras)")
    plain = dry_run_resources(tmp_path)
    for rule, res in plain.items():
        assert "slurm_partition" not in res and "slurm_account" not in res, (rule, res)
        assert "gres" not in res and res.get("gpu", "0") == "0", (rule, res)
    assert (plain["inject"]["mem_mb"], plain["inject"]["runtime"]) == ("2000", "10")
    if "simulate" in plain:
        assert (plain["simulate"]["mem_mb"], plain["simulate"]["runtime"]) == ("4000", "60")

    # Names that YAML or Python would turn into something else unquoted ('all' is a
    # builtin, 0123 a number) must reach sbatch as written.
    filled = dry_run_resources(tmp_path, BRASH_SLURM_PARTITION="all",
                               BRASH_SLURM_ACCOUNT="0123", BRASH_SLURM_GPU="gpu:a100:1",
                               BRASH_SLURM_GPU_PARTITION="max")
    assert filled.keys() == plain.keys()
    for rule, res in filled.items():
        solver = rule in ("warm_kernels", "simulate")
        assert res["slurm_partition"] == ("max" if solver else "all"), (rule, res)
        assert res["slurm_account"] == "0123", (rule, res)
        assert res.get("gres") == ("gpu:a100:1" if solver else None), (rule, res)


@pytest.mark.slow
def test_quick_study_through_slurm_equals_the_local_run(slurm_cluster, quick_study, tmp_path):
    """The quick study through sbatch and slurmd, every job in SLURM's records as the
    profile asked for it, and every NetCDF file (summary.nc included) identical to the
    local run's (tests/conftest.py's quick_study), the run-dependent attributes aside."""
    work = tmp_path / "work"
    proc = snakemake(work, "--configfile", str(QUICK), *TEST_CLUSTER_ARGS)
    assert proc.returncode == 0, proc.stdout[-5000:] + "\n" + slurm_cluster.log_tails()
    queue = assert_jobs_ran_on_slurm(slurm_cluster, proc.stdout)
    assert all(q["gres"] == "N/A" for q in queue.values()), queue   # no GPU unless asked
    cases = load_study(QUICK).cases
    injected = sorted(q["comment"] for q in queue.values() if rule_of(q["comment"]) == "inject")
    assert injected == sorted(f"rule_inject_wildcards_quick_{c}" for c in cases)
    compared = assert_same_netcdf(quick_study / "results", work / "results")
    assert {f"quick/{c}/ice.nc" for c in cases} <= set(compared)
    assert "quick/summary.nc" in compared or not HAS_COLLECT


@pytest.mark.slow
def test_gpu_setting_gives_the_solver_jobs_a_gpu(slurm_cluster, tmp_path):
    """BRASH_SLURM_GPU (and _GPU_PARTITION) reach sbatch for `warm_kernels` and
    `simulate` only, and their job steps see the GPU (the test cluster's pretend one).
    A stand-in workflow with the workflow's rule names and simulate's `gpu=1`, so it
    takes seconds, not a study."""
    snakefile = tmp_path / "Snakefile"
    rules = {"inject": "", "warm_kernels": "", "simulate": "    resources: gpu=1\n"}
    snakefile.write_text(
        f"rule all:\n    input: {', '.join(repr(f'{r}.txt') for r in rules)}\n\n" + "".join(
            f'rule {r}:\n    output: "{r}.txt"\n{extra}'
            f'    shell: "echo ${{{{CUDA_VISIBLE_DEVICES-none}}}} > {{output}}"\n\n'
            for r, extra in rules.items()))
    env = clean_env(BRASH_SLURM_GPU="gpu:1", BRASH_SLURM_GPU_PARTITION="gpu")
    env.pop("CUDA_VISIBLE_DEVICES", None)       # what a job sees comes from SLURM alone
    work = tmp_path / "work"
    proc = snakemake(work, *TEST_CLUSTER_ARGS, env=env, snakefile=snakefile)
    assert proc.returncode == 0, proc.stdout[-5000:] + "\n" + slurm_cluster.log_tails()
    queue = assert_jobs_ran_on_slurm(slurm_cluster, proc.stdout)
    by_rule = {rule_of(q["comment"]): q for q in queue.values()}
    for rule in ("warm_kernels", "simulate"):
        assert by_rule[rule]["gres"].endswith("gpu:1"), by_rule   # e.g. gres:gpu:1
        assert by_rule[rule]["partition"] == "gpu", by_rule
        assert (work / f"{rule}.txt").read_text().strip() == "0"
    assert by_rule["inject"]["gres"] == "N/A" and by_rule["inject"]["partition"] == "debug"
    assert (work / "inject.txt").read_text().strip() == "none"


def quick_with_failing_case(name: str, case: dict, tmp_path: Path) -> Path:
    """A copy of the quick config with one more case, `name`. The sweeps and V1 are left
    out (V1's run is among the quick study's longest): failing is about one job among
    others, V2's here, not about the study."""
    config = yaml.safe_load(QUICK.read_text())
    config["cases"] = {"V2": config["cases"]["V2"], name: case}
    config["sweeps"] = {}
    path = tmp_path / "quick.yaml"
    path.write_text(yaml.safe_dump(config, sort_keys=False))
    return path


def shown_log(out: str, log: str) -> str:
    """The text of `log` as Snakemake shows a failed job's log (show-failed-logs):
    'Logfile <log>:', a line of '=', the log, a line of '='."""
    match = re.search(rf"^Logfile {re.escape(log)}:\n=+\n(.*?)^=+$", out, re.M | re.S)
    return match[1] if match else ""


def assert_failed_job_reported(proc, rule: str, log: str, error: str) -> None:
    """Snakemake reports the `rule` job with log `log` as failed and shows that log,
    which holds `error` (a regex)."""
    out = proc.stdout
    assert proc.returncode != 0, out[-5000:]
    blocks = re.findall(rf"^Error in rule {rule}:\n((?:    .*\n)+)", out, re.M)
    assert any(f"log: {log}" in b and "external_jobid:" in b for b in blocks), \
        f"no failed SLURM job of rule {rule} with log {log}:\n{out[-5000:]}"
    assert re.search(error, shown_log(out, log)), out[-5000:]
    assert "At least one job did not complete successfully" in out


@pytest.mark.slow
@pytest.mark.skipif(not HAS_SIMULATE, reason="the workflow has no `simulate` rule yet "
                    "(no `rule simulate` in workflow/rules/*.smk)")
def test_diverging_case_fails_its_job_and_the_others_finish(slurm_cluster, tmp_path):
    """The solver's divergence check stops a case whose time step is far above the
    stable one: its `simulate` job fails, and with --keep-going the other case's jobs
    finish. The DEM step must fit the coupling interval, and that the intervals it counts,
    so those go up too."""
    config = quick_with_failing_case(
        "unstable", {"dem": {"time_step_s": 0.5, "ship_step_s": 0.5}, "output": {"interval_s": 0.5},
                     "flow": {"update_interval_s": 0.5}}, tmp_path)
    work = tmp_path / "work"
    proc = snakemake(work, "--configfile", str(config), "--keep-going", *TEST_CLUSTER_ARGS)
    divergence = "not finite|runaway energy|interpenetration"
    assert_failed_job_reported(proc, "simulate", "results/quick/logs/simulate/unstable.log",
                               divergence)
    log = (work / "results/quick/logs/simulate/unstable.log").read_text()
    assert re.search(rf"error: case unstable: floe \d+: ({divergence})", log), log[-3000:]
    assert not (work / "results/quick/unstable/run.nc").exists()
    assert (work / "results/quick/V2/run.nc").exists()      # --keep-going: the rest finish
    assert (work / "results/quick/V2/metrics.nc").exists()
    assert_jobs_ran_on_slurm(slurm_cluster, proc.stdout,
                             failed=frozenset({"rule_simulate_wildcards_quick_unstable"}))
