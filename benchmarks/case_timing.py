"""Wall time and real-time factor of whole cases: inject + simulate, one after the other.

    python benchmarks/case_timing.py configs/paper.yaml V1 rudder-35deg-r0 --device cuda:0 \
        --out timing.json [--duration 60]

Writes each case's run.nc beside the JSON and prints, per case: floes, simulated time,
wall time of the simulation, real-time factor, and the headline metrics.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split

from solver.config import load_study
from solver.ice import inject_case
from solver.post.metrics import case_metrics
from solver.simulate import simulate_case


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("study")
    ap.add_argument("cases", nargs="+")
    ap.add_argument("--device", default=None)
    ap.add_argument("--out", default="timing.json")
    ap.add_argument("--duration", type=float, default=None, help="cap the simulated time (s)")
    ap.add_argument("--set", action="append", default=[], metavar="DOTTED=VALUE",
                    help="override a case value, e.g. ice.region.width_m=2.6")
    args = ap.parse_args()
    study = load_study(args.study)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    results = {}
    for cid in args.cases:
        case = study.cases[cid]
        if args.duration:
            case["manoeuvre"]["duration_s"] = min(case["manoeuvre"]["duration_s"], args.duration)
        for item in args.set:
            key, value = item.split("=", 1)
            node = case
            *path, last = key.split(".")
            for part in path:
                node = node[part]
            node[last] = json.loads(value)
        t0 = time.perf_counter()
        ice = inject_case(case, out.parent / f"{cid}-ice.nc") if case.get("ice") else None
        t_inject = time.perf_counter() - t0
        run = simulate_case(case, ice, out.parent / f"{cid}-run.nc", device=args.device)
        m = case_metrics(run)
        keep = ("tactical_diameter_m", "advance_m", "steady_speed_m_s", "ice_resistance_mean_N",
                "ice_resistance_sem_N", "thrust_mean_N", "torque_mean_N_m", "heave_amplitude_m")
        results[cid] = {"n_floes": int(run.attrs["n_floes"]), "inject_s": round(t_inject, 2),
                        "simulated_s": float(run.time[-1]),
                        "simulate_wall_s": run.attrs["provenance_wall_time_s"],
                        "real_time_factor": run.attrs["provenance_real_time_factor"],
                        "time_step_s": run.attrs["time_step_s"],
                        "device": run.attrs["provenance_device"],
                        **{k: float(m[k]) for k in keep if k in m}}
        print(cid, json.dumps(results[cid]), flush=True)
        out.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
