"""Where a CUDA step's time goes, for large lattice fields: the hash-grid build, one step
launched from Python, and one step replayed from a captured graph.

    python benchmarks/profile_gpu_steps.py
    BRASH_TURN_DETERMINISTIC=0 python benchmarks/profile_gpu_steps.py   # cost of determinism
"""

import sys
import time
from pathlib import Path

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split
import numpy as np
import warp as wp

sys.path.insert(0, str(Path(__file__).resolve().parent))
from dem_throughput import lattice_dem  # noqa: E402

from solver.dem.constants import DETERMINISTIC  # noqa: E402

wp.config.quiet = True


def main() -> None:
    if not wp.is_cuda_available():
        sys.exit("needs a CUDA device")
    for n in (100_000, 1_000_000):
        dem = lattice_dem(n, "cuda:0")
        v = np.zeros((n, 3))
        v[:, :2] = np.random.default_rng(1).uniform(-0.2, 0.2, (n, 2))
        dem.state.v.assign(v)
        stepper = dem.stepper
        stepper.step(5)
        wp.synchronize()
        start = time.perf_counter()
        for _ in range(20):
            stepper.grid.build(dem.state.x32, float(2 * dem.model.radius_max))
        wp.synchronize()
        t_grid = (time.perf_counter() - start) / 20
        start = time.perf_counter()
        stepper.step(20)
        wp.synchronize()
        t_step = (time.perf_counter() - start) / 20
        stepper.run(100)
        wp.synchronize()
        start = time.perf_counter()
        stepper.run(200)
        wp.synchronize()
        t_run = (time.perf_counter() - start) / 200
        print(f"n={n} deterministic={DETERMINISTIC} grid build {t_grid * 1e3:.3f} ms, "
              f"step {t_step * 1e3:.3f} ms, graph step {t_run * 1e3:.3f} ms = {n / t_run:.3e} "
              f"floe-steps/s (grid outside graph: {stepper.grid_outside_graph})", flush=True)


if __name__ == "__main__":
    main()
