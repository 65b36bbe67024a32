"""Bit-for-bit check of a refactor: run three short cases and compare their run.nc data with
a reference directory made by the same script on the code before the change.

    python benchmarks/bitwise_check.py --out /tmp/ref            # before the change
    python benchmarks/bitwise_check.py --out /tmp/new --compare /tmp/ref

The cases: rudder-35deg-r0 of configs/paper.yaml over 25 s (the R field, the hull flow, the
far-field freeze), modulus-203.335MPa-r0 over 3 s (stiff contacts: the multirate path), and
the V1 tow of configs/quick.yaml with its channel's walls and the freeze behind the stern.
Every data variable and coordinate must be identical (NaN equal to NaN), and so must every
attribute but the run-dependent `provenance_*`. Exit code 1 on any difference.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split
import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
CASES = {  # name: (study, case id, duration cap s, overrides)
    "rudder-35deg-25s": ("configs/paper.yaml", "rudder-35deg-r0", 25.0, {}),
    "modulus-203MPa-3s": ("configs/paper.yaml", "modulus-203.335MPa-r0", 3.0, {}),
    "quick-V1-walls-freeze": ("configs/quick.yaml", "V1", None,
                              {"ice.region.walls": True, "dem.freeze_behind_stern_m": 0.0}),
}


def run_one(name: str, out: Path, device: str | None) -> None:
    from solver.config import load_study
    from solver.ice import inject_case
    from solver.simulate import simulate_case

    study, cid, duration, overrides = CASES[name]
    case = load_study(ROOT / study).cases[cid]
    if duration:
        case["manoeuvre"]["duration_s"] = min(case["manoeuvre"]["duration_s"], duration)
    for key, value in overrides.items():
        node = case
        *path, last = key.split(".")
        for part in path:
            node = node[part]
        node[last] = value
    t0 = time.perf_counter()
    ice = inject_case(case, out / f"{name}-ice.nc")
    simulate_case(case, ice, out / f"{name}-run.nc", device=device, progress_stream=sys.stdout)
    print(f"{name}: {time.perf_counter() - t0:.1f} s", flush=True)


def differences(a: xr.Dataset, b: xr.Dataset) -> list[str]:
    out = []
    for name in sorted(set(a.variables) | set(b.variables)):
        if name not in a.variables or name not in b.variables:
            out.append(f"{name}: only in one file")
            continue
        va, vb = a[name].values, b[name].values
        if va.shape != vb.shape:
            out.append(f"{name}: shape {va.shape} against {vb.shape}")
        elif va.dtype.kind in "fc":
            if not np.array_equal(va, vb, equal_nan=True):
                diff = np.nanmax(np.abs(va - vb))
                out.append(f"{name}: differs (largest {diff:.3g})")
        elif not np.array_equal(va, vb):
            out.append(f"{name}: differs")
    keys = {k for k in set(a.attrs) | set(b.attrs) if not k.startswith("provenance_")}
    out += [f"attribute {k}: differs" for k in sorted(keys) if a.attrs.get(k) != b.attrs.get(k)]
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True, help="directory for the run.nc files")
    ap.add_argument("--compare", type=Path, help="reference directory to compare with")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--jobs", type=int, default=2, help="cases run side by side")
    ap.add_argument("--only", action="append", choices=sorted(CASES), help="run these alone")
    ap.add_argument("--case", choices=sorted(CASES), help=argparse.SUPPRESS)  # one worker
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    if args.case:
        run_one(args.case, args.out, args.device)
        return 0
    names = args.only or sorted(CASES, key=lambda n: CASES[n][2] is None)
    running: list[subprocess.Popen] = []
    failed = False
    for name in names:
        while len(running) >= args.jobs:
            failed |= running.pop(0).wait() != 0
        running.append(subprocess.Popen([sys.executable, __file__, "--out", str(args.out),
                                         "--device", args.device, "--case", name]))
    for proc in running:
        failed |= proc.wait() != 0
    if failed:
        print("a case failed", file=sys.stderr)
        return 1
    if args.compare is None:
        return 0
    report = {}
    for name in names:
        with xr.open_dataset(args.out / f"{name}-run.nc") as a, \
                xr.open_dataset(args.compare / f"{name}-run.nc") as b:
            report[name] = differences(a.load(), b.load())
    print(json.dumps(report, indent=1))
    same = not any(report.values())
    print("bit for bit: " + ("identical" if same else "DIFFERENT"))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
