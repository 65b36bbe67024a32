"""The floe DEM's step on a real pile: the floes of a V1 tow's snapshot (a study's run.nc),
every `wp.launch` timed, with each floe pair evaluated once (the DEM's way) and by each of
its floes (Stepper.shared_pairs False, the evaluation before 99ca91b) in the same run.

    python benchmarks/pile_step.py results/paper/V1-r0/run.nc [--time 25] [--device cpu]

The floes within 10 m (along the channel) of the hull's centre at that time are put in a
DEM of their own, still in the positions the tow left them in (the 2-D snapshot: level,
at their draft), at random velocities of up to 5 cm/s, without the hull or the walls,
stepped step by step at V1's 2.5 ms. The jam's contacts are the tow's, which is what
dominates V1's time (docs/performance.md).
"""

import argparse
import collections
import json
import time

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split
import numpy as np
import warp as wp
import xarray as xr

from solver.dem import FloeDEM

wp.config.quiet = True


def pile_dem(run: xr.Dataset, t_s: float, device: str, shared: bool) -> FloeDEM:
    k = int(np.argmin(abs(run.snapshot_time.values - t_s)))
    x0 = float(run.x0.sel(time=float(run.snapshot_time[k]), method="nearest"))
    fx, fy, yaw = (run[v].values[k] for v in ("floe_x", "floe_y", "floe_orientation"))
    keep = np.isfinite(fx) & (abs(fx - x0) < 10.0)
    ice = json.loads(run.attrs["case_config"])["ice"]
    side, n = ice["side_m"], int(keep.sum())
    dem = FloeDEM(np.column_stack([fx[keep], fy[keep]]), yaw[keep], np.full(n, 4), side / np.sqrt(2),
                  ice["thickness_m"], ice["density_kg_m3"], device=device, dt=float(run.attrs["time_step_s"]))
    dem.stepper.shared_pairs = shared
    v = np.zeros((n, 3))
    v[:, :2] = np.random.default_rng(1).uniform(-0.05, 0.05, (n, 2))
    dem.state.v.assign(v)
    return dem


def timed_steps(dem: FloeDEM, steps: int) -> tuple[float, dict[str, float]]:
    """Seconds a step, and per kernel, over `steps` steps after 20 untimed ones."""
    dem.stepper.step(20)
    wp.synchronize_device(dem.model.device)
    per_kernel = collections.defaultdict(float)
    launch = wp.launch

    def timed_launch(kernel, *args, **kwargs):
        start = time.perf_counter()
        out = launch(kernel, *args, **kwargs)
        wp.synchronize_device(dem.model.device)
        per_kernel[kernel.key] += time.perf_counter() - start
        return out

    wp.launch = timed_launch   # the DEM's modules look wp.launch up at each call
    try:
        start = time.perf_counter()
        dem.stepper.step(steps)
        wp.synchronize_device(dem.model.device)
        total = time.perf_counter() - start
    finally:
        wp.launch = launch
    return total / steps, {k: v / steps for k, v in per_kernel.items()}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_nc", help="a V1 tow's run.nc")
    ap.add_argument("--time", type=float, default=25.0, help="snapshot time (s)")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--steps", type=int, default=60)
    args = ap.parse_args()
    run = xr.open_dataset(args.run_nc)
    print(f"{'evaluation':<22} {'floes':>6} {'contacts/floe':>13} {'ms/step':>8} "
          f"{'us/floe-step':>12}  per kernel (ms)")
    for shared in (True, False):
        dem = pile_dem(run, args.time, args.device, shared)
        step_s, kernels = timed_steps(dem, args.steps)
        n = dem.model.n
        contacts = dem.state.n_contacts.numpy().sum() / n
        name = "each pair once" if shared else "each pair by each floe"
        split = ", ".join(f"{k} {v * 1e3:.2f}" for k, v in kernels.items())
        print(f"{name:<22} {n:>6} {contacts:>13.2f} {step_s * 1e3:>8.2f} {step_s / n * 1e6:>12.3f}  {split}")


if __name__ == "__main__":
    main()
