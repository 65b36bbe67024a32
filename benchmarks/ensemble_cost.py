"""The cost of a case's realizations stepped together (solver.simulate.simulate_batch):
wall time of a batch of 1, 4 and 8 fields, and per realization.

    python benchmarks/ensemble_cost.py configs/paper.yaml rudder-35deg --device cuda:0 \
        --counts 1 4 8 --duration 30 [--check] [--out ensemble.json]

Realization k is the study's own field k (injected once, kept in --fields). The batches run
one after another on the device, after a warm-up run that fills Warp's kernel cache.
--check also runs each realization of the largest batch alone and compares run.nc bit for
bit (what tests/coupling/test_batch.py checks on a small case).
"""

from __future__ import annotations

import argparse
import copy
import json
import os
import time
from pathlib import Path

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split
import numpy as np
import xarray as xr

from solver.config import load_study
from solver.ice import inject_case
from solver.simulate import simulate_batch, simulate_case


def realization_cases(study, base_id: str, n: int, duration_s: float | None) -> list[dict]:
    cases = []
    for k in range(n):
        case = copy.deepcopy(study.cases[f"{base_id}-r0"])
        case["id"], case["realization"] = f"{base_id}-r{k}", k
        if duration_s:
            case["manoeuvre"]["duration_s"] = min(case["manoeuvre"]["duration_s"], duration_s)
        cases.append(case)
    return cases


def same(a: xr.Dataset, b: xr.Dataset) -> bool:
    return all(np.array_equal(a[v].values, b[v].values, equal_nan=a[v].dtype.kind == "f")
               for v in a.variables)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("study")
    ap.add_argument("case", help="a case of several realizations, its id before -r<k>")
    ap.add_argument("--device", default=None)
    ap.add_argument("--counts", type=int, nargs="+", default=[1, 4, 8])
    ap.add_argument("--duration", type=float, default=None, help="cap the simulated time (s)")
    ap.add_argument("--fields", default="ensemble-fields", help="folder of the ice fields")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--out", default=None, help="JSON of the figures")
    args = ap.parse_args()
    study = load_study(args.study)
    folder = Path(args.fields)
    folder.mkdir(parents=True, exist_ok=True)
    cases = realization_cases(study, args.case, max(args.counts), args.duration)
    ices = []
    for case in cases:
        path = folder / f"{case['id']}.nc"
        ices.append(xr.load_dataset(path) if path.exists() else inject_case(copy.deepcopy(case), path))
    quiet = open(os.devnull, "w")
    warm = [copy.deepcopy(c) for c in cases[:2]]
    for c in warm:
        c["manoeuvre"]["duration_s"] = 0.1
    simulate_batch(warm, ices[:2], device=args.device, progress_stream=quiet)
    figures = {"case": args.case, "device": None, "duration_s": args.duration, "batches": []}
    for n in args.counts:
        t0 = time.perf_counter()
        runs = simulate_batch(cases[:n], ices[:n], device=args.device, progress_stream=quiet)
        wall = time.perf_counter() - t0
        simulated = max(float(r.time[-1]) for r in runs)
        figures["device"] = runs[0].attrs["provenance_device"]
        figures["batches"].append({"realizations": n, "wall_s": wall, "per_realization_s": wall / n,
                                   "simulated_s": simulated,
                                   "floes": int(sum(r.attrs["n_floes"] for r in runs))})
        print(f"{n} realizations ({figures['batches'][-1]['floes']} floes): {wall:.1f} s for "
              f"{simulated:.1f} s simulated, {wall / n:.1f} s a realization", flush=True)
        if args.check and n == max(args.counts):
            alone = [simulate_case(c, i, device=args.device, progress_stream=quiet)
                     for c, i in zip(cases[:n], ices[:n])]
            figures["bit_for_bit"] = [same(a, b) for a, b in zip(alone, runs)]
            print(f"bit for bit against alone: {figures['bit_for_bit']}", flush=True)
    print(f"device: {figures['device']}")
    if args.out:
        Path(args.out).write_text(json.dumps(figures, indent=1))


if __name__ == "__main__":
    main()
