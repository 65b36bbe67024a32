"""CPU time per Warp kernel of a case over a window of its run, every launch timed.

    python benchmarks/kernel_times.py configs/paper.yaml V1-r0 --warm 25 --measure 2

The case runs as in the study (its ice injected anew), to `warm` s untimed, then `measure`
s with each `wp.launch` and hash-grid build timed (synchronised). Captured graphs cannot
be timed launch by launch, so in the window the multirate short steps are launched one by
one over the listed floes instead of replayed (the listing as Stepper._run_compacted
makes it): launch costs, about 15 us a launch on the CPU, count more than in a real run.
Prints the window's wall time and, per kernel, seconds, calls, us a call and threads a call.
"""

import argparse
import collections
import tempfile
import time
from pathlib import Path

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split
import numpy as np
import warp as wp

from solver import simulate as sim
from solver.config import load_study
from solver.dem import stepper as stepper_module
from solver.dem.floe_arrays import Selection, struct_from
from solver.ice import inject_case

wp.config.quiet = True
TIMES = collections.defaultdict(lambda: [0.0, 0, 0])   # seconds, calls, threads
ON = {"timing": False}


def timed(name, threads, call):
    if not ON["timing"]:
        return call()
    start = time.perf_counter()
    out = call()
    wp.synchronize()
    entry = TIMES[name]
    entry[0] += time.perf_counter() - start
    entry[1] += 1
    entry[2] += threads
    return out


def run_listed_one_by_one(self, n_steps):
    """Stepper._run_compacted, its listed short steps launched one by one (not replayed)."""
    st, m = self.state, self.coarse_ratio
    for _ in range(n_steps // m):
        self._step_once()
        ids = np.flatnonzero((st.fine.numpy() == 1) & (st.awake.numpy() == 1))
        if len(ids) + 1 > self._ids.shape[0] or 4 * (len(ids) + 1) < self._ids.shape[0] - 64:
            self._ids = wp.zeros(2 * len(ids) + 65, dtype=wp.int32, device=self.device)
        listed = np.zeros(self._ids.shape[0], np.int32)
        listed[0] = len(ids)
        listed[1:len(ids) + 1] = ids
        self._ids.assign(listed)
        selection = struct_from(Selection, self.state, fine_only=1, ids=self._ids, use_ids=1)
        radius = float(2.0 * self.model.radius_max + self._long_step_travel_m())
        parity = st.steps % 2      # the first short step's (the histories alternate by step)
        for s in range(m - 1):
            self.bodies.body_force.zero_()
            self.bodies.body_torque.zero_()
            self._step_launches((parity + s) % 2, selection, self._ids.shape[0] - 1, radius)
            st.time += self.dt
            st.steps += 1
    self.step(n_steps % m)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study")
    ap.add_argument("case")
    ap.add_argument("--warm", type=float, default=10.0, help="untimed simulated seconds")
    ap.add_argument("--measure", type=float, default=2.0, help="timed simulated seconds")
    args = ap.parse_args()
    case = load_study(args.study).cases[args.case]
    man = case["manoeuvre"]
    man["duration_s"] = args.warm + args.measure
    if man.get("averaging_start_s", 0.0) >= man["duration_s"]:
        man["averaging_start_s"] = 0.5 * man["duration_s"]
    tmp = tempfile.TemporaryDirectory()
    ice = inject_case(case, Path(tmp.name) / "ice.nc")

    launch, build, interval = wp.launch, wp.HashGrid.build, sim._ice_interval
    wp.launch = lambda kernel, dim, *a, **k: timed(kernel.key, int(np.prod(dim)),
                                                     lambda: launch(kernel, dim, *a, **k))
    wp.HashGrid.build = lambda grid, *a, **k: timed("HashGrid.build", 0, lambda: build(grid, *a, **k))
    stepper_module.Stepper._run_compacted = run_listed_one_by_one
    start = {}

    def timed_interval(run, state, k, rudder):
        if not ON["timing"] and k * run.ship_step_s >= args.warm:
            ON["timing"] = True
            start["wall"] = time.perf_counter()
        return interval(run, state, k, rudder)

    sim._ice_interval = timed_interval
    with open("/dev/null", "w") as quiet:
        sim.simulate_case(case, ice, None, device="cpu", progress_stream=quiet)
    wall = time.perf_counter() - start["wall"]
    tmp.cleanup()
    total = sum(v[0] for v in TIMES.values())
    print(f"{args.case}: {args.measure} s measured from {args.warm} s, wall {wall:.2f} s, "
          f"timed launches {total:.2f} s")
    for name, (seconds, calls, threads) in sorted(TIMES.items(), key=lambda kv: -kv[1][0]):
        print(f"  {name[:40]:40s} {seconds:8.3f} s {calls:7d} calls {1e6 * seconds / calls:9.1f} us/call "
              f"{threads / calls:9.1f} threads/call")


if __name__ == "__main__":
    main()
