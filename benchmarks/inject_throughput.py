"""Injector timing: the paper's fields, and the cost of random placement versus cover.

    python benchmarks/inject_throughput.py            # paper fields + RSA cost table
    python benchmarks/inject_throughput.py --fields   # paper fields only

The second table backs `RANDOM_COVER_LIMIT` in solver/ice/injector.py: tries per floe
of random sequential addition as the cover rises, per shape (one seed, 30 m x 30 m field).
"""

import argparse
import math
import time
from pathlib import Path

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split
import numpy as np

from solver.config import complete_case, load_study
from solver.ice import inject
from solver.ice.injector import CLEARANCE_FRACTION, floe_shape
from solver.ice.packing import FloeSet, PackingError, place_random
from solver.ice.regions import region_rect

ROOT = Path(__file__).resolve().parents[1]
PAPER_CASES = ("V1-r0", "shape-circle-r0", "shape-square-r0", "shape-triangle-r0", "modulus-33.889MPa-r0",
               "rudder-35deg-r0")


def paper_fields() -> None:
    cases = load_study(ROOT / "configs" / "paper.yaml").cases
    print(f"{'case':<20} {'method':<8} {'floes':>6} {'cover':>7} {'time_s':>7} {'floes/s':>8}")
    for case_id in PAPER_CASES:
        ice = cases[case_id]["ice"]
        start = time.perf_counter()
        field = inject(ice)
        wall = time.perf_counter() - start
        print(f"{case_id:<20} {field.packing['method']:<8} {field.n_floes:>6} "
              f"{field.achieved_concentration:>7.4f} {wall:>7.2f} {field.n_floes / wall:>8.0f}")


def random_cost() -> None:
    shapes = {"circle": {"diameter_m": 0.3}, "square": {"side_m": 0.3},
              "triangle": {"side_m": 0.4}, "polygon": {"n_sides": 6, "side_m": 0.15}}
    covers = (0.10, 0.20, 0.30, 0.35, 0.40, 0.45, 0.50)
    print("\nrandom sequential addition: tries per floe (30 m x 30 m, seed 0; - = jammed or over budget)")
    print(f"{'shape':<10}" + "".join(f"{c:>8.2f}" for c in covers))
    for kind, size in shapes.items():
        row = f"{kind:<10}"
        for cover in covers:
            ice = complete_case({"ice": {"shape": kind, **size, "thickness_m": 0.05,
                                         "concentration": cover, "packing": {"method": "lattice"},
                                         "region": {"kind": "field", "x_min_m": 0, "x_max_m": 30,
                                                    "y_min_m": 0, "y_max_m": 30}}})["ice"]
            row += f"{_rsa_tries(ice):>8}"
        print(row)


def _rsa_tries(ice: dict) -> str:
    """Random sequential addition run directly (past the injector's limit check)."""
    shape, region = floe_shape(ice), region_rect(ice["region"])
    n = round(ice["concentration"] * region.area_m2 / shape.area_m2)
    floes = FloeSet(shape, region, None, CLEARANCE_FRACTION * shape.circumradius_m, n)
    try:
        tries = place_random(floes, n, np.random.default_rng(0), 0.0, 2 * math.pi,
                             max_tries_per_floe=200)
    except PackingError:
        return "-"
    return f"{tries / n:.1f}"


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fields", action="store_true", help="paper fields only")
    args = parser.parse_args()
    paper_fields()
    if not args.fields:
        random_cost()
