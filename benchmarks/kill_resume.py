"""Kill and resume the quick study as the README says, and compare with a clean run.

    python benchmarks/kill_resume.py [--keep DIR]

Runs `snakemake --configfile configs/quick.yaml` twice in temporary folders. The first run
is started in its own process group and the whole group is SIGKILLed while a simulate job
runs; then, as the README's "After an interrupted run" says, `snakemake --unlock` and the
same command again. Its summary.nc must equal the clean run's: every data variable and
coordinate (NaN equal to NaN) and every attribute but the run-dependent `provenance_*`.
Exit code 1 on any difference. Takes a few minutes (the quick study twice, on the CPU).
"""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
STUDY = ROOT / "configs" / "quick.yaml"


def snakemake(workdir: Path, *args: str, study: Path | None = STUDY) -> list[str]:
    """The README's command, its outputs under `workdir` (`study` None: the default config)."""
    config = ["--configfile", str(study)] if study else []
    return [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile"), "--directory", str(workdir),
            *config, *args]


def run(workdir: Path, *args: str, study: Path | None = STUDY) -> subprocess.CompletedProcess:
    proc = subprocess.run(snakemake(workdir, *args, study=study), capture_output=True, text=True,
                          timeout=3600)
    shown = " ".join(["snakemake", *(["--configfile", study.name] if study else []), *args])
    print(f"  {shown}: exit {proc.returncode}", flush=True)
    return proc


def kill_during_simulate(workdir: Path) -> list[str]:
    """Start the study in its own process group, SIGKILL the group once a simulate job has
    started and not finished; the simulate jobs that were running."""
    log = open(workdir.parent / f"{workdir.name}-killed.log", "w")
    proc = subprocess.Popen(snakemake(workdir), stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
    results = workdir / "results" / "quick"
    while proc.poll() is None:
        running = [p.stem for p in (results / "logs" / "simulate").glob("*.log")
                   if not (results / p.stem / "run.nc").exists()]
        if running:
            time.sleep(1.0)   # well inside the job: its Warp kernels and ice.nc are loaded
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            log.close()
            return running
        time.sleep(0.2)
    raise RuntimeError(f"the study ended (exit {proc.returncode}) before a simulate job was seen")


def differences(a: xr.Dataset, b: xr.Dataset) -> list[str]:
    out = []
    for name in sorted(set(a.variables) | set(b.variables)):
        if name not in a.variables or name not in b.variables:
            out.append(f"{name}: in one summary only")
        elif not np.array_equal(a[name].values, b[name].values,
                                equal_nan=a[name].dtype.kind in "fc"):
            out.append(f"{name}: values differ")
        elif not _same_attrs(a[name].attrs, b[name].attrs):
            out.append(f"{name}: attributes differ")
    attrs = {k for k in set(a.attrs) | set(b.attrs) if not k.startswith("provenance_")}
    out += [f"attribute {k} differs" for k in sorted(attrs)
            if not _same_attrs({k: a.attrs.get(k)}, {k: b.attrs.get(k)})]
    return out


def _same_attrs(a: dict, b: dict) -> bool:
    """Equal attributes, array-valued ones (flag_values, say) element by element."""
    return a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--keep", type=Path, help="work in this folder and keep it (default: a temporary one)")
    args = ap.parse_args()
    base = args.keep or Path(tempfile.mkdtemp(prefix="kill-resume-"))
    base.mkdir(parents=True, exist_ok=True)
    killed, clean = base / "killed", base / "clean"
    for workdir in (killed, clean):   # each like the repository root, where the README's commands run
        workdir.mkdir()
        (workdir / "configs").symlink_to(ROOT / "configs")

    print(f"killed run in {killed}", flush=True)
    running = kill_during_simulate(killed)
    print(f"  SIGKILLed the process group while simulate ran for: {', '.join(running)}", flush=True)
    again = run(killed)
    locked = again.returncode != 0 and "LockException" in again.stdout + again.stderr
    print(f"  rerun without --unlock: {'stopped by the lock' if locked else 'not locked'}", flush=True)
    if run(killed, "--unlock", study=None).returncode != 0:   # as the README writes it
        return 1
    resumed = run(killed)
    if resumed.returncode != 0:
        print(resumed.stderr[-3000:])
        return 1

    print(f"clean run in {clean}", flush=True)
    if run(clean).returncode != 0:
        return 1
    with xr.open_dataset(killed / "results/quick/summary.nc") as a, \
            xr.open_dataset(clean / "results/quick/summary.nc") as b:
        diff = differences(a.load(), b.load())
    for line in diff:
        print(f"  {line}")
    print(f"summary.nc after kill and resume: {'differs' if diff else 'identical to the clean run'}")
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main())
