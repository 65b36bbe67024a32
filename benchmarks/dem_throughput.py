"""Floe DEM throughput in floe-steps per second.

    python benchmarks/dem_throughput.py                 # V1 and R fields on every device
    python benchmarks/dem_throughput.py --large         # also 1e5 and 1e6 floes (CUDA only)
                                                        # and Warp's own DEM example beside them

Fields: the paper's V1 channel (6 247 squares of 67.8 mm at 65.22 %) and R field (7 560
squares of 0.4 m at 40 %), from the injector, with every floe given a random velocity of
up to 0.2 m/s so that contacts happen; large fields are lattices of 0.4 m squares at 40 %.
Each run is timed after a warm-up (kernel load, graph capture). With --large, Warp's shipped
example (warp/examples/core/example_dem.py, imported and run unmodified: 65 536 particles,
64 substeps a frame, one hash-grid build a frame) is timed the same way, in particle-steps
per second, as the yardstick for the floe DEM's kernels on the same card.
"""

import argparse
import time
from pathlib import Path

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split
import numpy as np
import warp as wp

from solver.config import load_study
from solver.dem import FloeDEM
from solver.ice import inject

ROOT = Path(__file__).resolve().parents[1]
wp.config.quiet = True


def dem_from_field(ice: dict, device: str) -> FloeDEM:
    field = inject(ice)
    return FloeDEM(np.column_stack([field.x_m, field.y_m]), field.theta_rad,
                   np.full(field.n_floes, field.shape.n_sides), field.shape.circumradius_m,
                   field.thickness_m, field.density_kg_m3, device=device)


def lattice_dem(n: int, device: str) -> FloeDEM:
    side = 0.4
    pitch = side / np.sqrt(0.40)
    k = int(np.ceil(np.sqrt(n)))
    ij = np.stack(np.meshgrid(np.arange(k), np.arange(k)), -1).reshape(-1, 2)[:n]
    yaw = np.random.default_rng(0).uniform(-0.3, 0.3, n)
    return FloeDEM(ij * pitch, yaw, np.full(n, 4), side / np.sqrt(2), 0.0492, 900.0, device=device)


def measure(dem: FloeDEM, steps: int) -> float:
    rng = np.random.default_rng(1)
    n = dem.model.n
    v = np.zeros((n, 3))
    v[:, :2] = rng.uniform(-0.2, 0.2, (n, 2))
    dem.state.v.assign(v)
    dem.stepper.run(100)  # warm-up: load, capture
    wp.synchronize_device(dem.model.device)
    start = time.perf_counter()
    dem.stepper.run(steps)
    wp.synchronize_device(dem.model.device)
    return n * steps / (time.perf_counter() - start)


def warp_example_dem_rate(device: str, frames: int = 50) -> tuple[int, float, float]:
    """Particles, substep (s) and particle-steps per second of Warp's own DEM example,
    unmodified."""
    from warp.examples.core import example_dem

    wp.ScopedTimer.enabled = False  # the example times every frame; we time 50 at once
    with wp.ScopedDevice(device):
        example = example_dem.Example(stage_path=None)
        for _ in range(5):  # warm-up: module load, first replays
            example.step()
        wp.synchronize_device(device)
        start = time.perf_counter()
        for _ in range(frames):
            example.step()
        wp.synchronize_device(device)
        n = len(example.x)
        return n, example.sim_dt, n * example.sim_substeps * frames / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--large", action="store_true", help="add 1e5 and 1e6 floes on CUDA")
    parser.add_argument("--steps", type=int, default=0, help="timed steps (default by size)")
    parser.add_argument("--device", choices=["all", "cpu", "cuda"], default="all",
                        help="devices to measure (default: every one present)")
    args = parser.parse_args()
    cases = load_study(ROOT / "configs" / "paper.yaml").cases
    devices = ["cpu"] + (["cuda:0"] if wp.is_cuda_available() else [])
    devices = [d for d in devices if args.device == "all" or d.startswith(args.device)]
    print(f"{'field':<22} {'device':<8} {'floes':>8} {'dt_s':>9} {'floe-steps/s':>14}")
    for device in devices:
        for name, case in (("V1 channel", "V1-r0"), ("R field 40 %", "rudder-35deg-r0")):
            dem = dem_from_field(cases[case]["ice"], device)
            steps = args.steps or (300 if device == "cpu" else 5000)
            rate = measure(dem, steps)
            print(f"{name:<22} {device:<8} {dem.model.n:>8} {dem.stepper.dt:>9.2e} {rate:>14.3e}",
                  flush=True)
        if args.large and device.startswith("cuda"):
            for n in (100_000, 1_000_000):
                dem = lattice_dem(n, device)
                rate = measure(dem, args.steps or (2000 if n < 500_000 else 500))
                print(f"{f'lattice {n:.0e}':<22} {device:<8} {dem.model.n:>8} {dem.stepper.dt:>9.2e} "
                      f"{rate:>14.3e}", flush=True)
            n, dt, rate = warp_example_dem_rate(device)
            print(f"{'Warp example_dem':<22} {device:<8} {n:>8} {dt:>9.2e} {rate:>14.3e}", flush=True)


if __name__ == "__main__":
    main()
