"""A user's fine hull mesh against the parametric hull: floe water velocities and run time.

    python benchmarks/user_mesh.py --out /tmp/user-mesh [--study configs/quick.yaml] \
        [--case rudder-35deg] [--duration 1]

The parametric hull's own fine mesh (HullForm's default 121 x 41 grid, about 20 000
triangles) is written as a binary STL, as a user would export it (solver.ship.build's
parametric_hull_surface, written by trimesh), and given to the case as `ship.hull_mesh`;
panel_mesh resamples it onto the parametric panel layout (solver.ship.resample).

Velocities: the hull's disturbance flow (solver.flow.panels.HullPanels, every source
summed) for a surge, sway and yaw motion (u, v, r) = (1 m/s, 0.3 m/s, 0.05 rad/s) at probe
points 0.02 m below the waterline, set off 0.05 to 2 m from the hull's section there along
its outward normals (points nearer than 0.05 m to the section dropped). The difference
from the parametric panels is given per offset, relative to u and to the parametric
velocity at the point, and so is that of the parametric hull with 1.5 times its panels: a
resolution's own spread, against which the user mesh's difference is to be read.

Run time: the case's simulation (case_timing.py, one process each, the panel cache empty
so that each solves its panels) with the parametric hull and with the STL, alternated
`--repeat` times after one uncounted parametric run that warms Warp's kernel cache; the
medians are compared.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import solver  # noqa: F401  (first: one BLAS thread, see solver/__init__.py)

# isort: split
import numpy as np
from trimesh import Trimesh, intersections

from solver.config import load_study
from solver.flow.panels import HullPanels
from solver.ship.build import panel_mesh, parametric_hull_surface

ROOT = Path(__file__).resolve().parents[1]

OFFSETS_M = (0.05, 0.1, 0.2, 0.5, 1.0, 2.0)
PROBE_DEPTH_M = 0.02
MOTION = (1.0, 0.3, 0.05)       # u (m/s), v (m/s), r (rad/s), as tests/flow/test_flow.py


def probe_points(vertices, triangles, draught_m: float):
    """Probes (hull frame) and their offsets (m) from the section at the probe depth."""
    segments = intersections.mesh_plane(Trimesh(vertices, triangles, process=False), [0.0, 0.0, 1.0],
                                        [0.0, 0.0, draught_m - PROBE_DEPTH_M])[:, :, :2]
    mid = segments.mean(axis=1)
    along = segments[:, 1] - segments[:, 0]
    normal = np.column_stack([along[:, 1], -along[:, 0]]) / np.linalg.norm(along, axis=1)[:, None]
    centre = 0.5 * (vertices[:, :2].min(axis=0) + vertices[:, :2].max(axis=0))
    normal *= np.sign(((mid - centre) * normal).sum(axis=1))[:, None]    # outward
    points = np.vstack([mid + d * normal for d in OFFSETS_M])
    offset = np.repeat(OFFSETS_M, len(mid))
    a, ab = segments[:, 0], segments[:, 1] - segments[:, 0]
    s = np.clip(((points[:, None] - a) * ab).sum(-1) / (ab * ab).sum(-1), 0.0, 1.0)
    distance = np.linalg.norm(points[:, None] - (a + s[..., None] * ab), axis=-1).min(axis=1)
    keep = distance >= OFFSETS_M[0] - 1e-9
    z = np.full(keep.sum(), draught_m - PROBE_DEPTH_M)
    return np.column_stack([points[keep], z]), offset[keep]


def velocities(ship_cfg: dict, rho: float, n_length: int, n_girth: int, points):
    """The panels' velocity at the points, their count and their longest edge (m)."""
    v, t = panel_mesh(ship_cfg, rho, n_length, n_girth)
    waterline = np.array([0.5 * ship_cfg["lpp_m"], 0.0, ship_cfg["draught_m"]])
    panels = HullPanels(v - waterline, t)
    corners = v[t][v[t][:, :, 2].mean(axis=1) < ship_cfg["draught_m"]]
    edge_m = float(np.linalg.norm(corners - np.roll(corners, -1, axis=1), axis=-1).max())
    return panels.velocity(points - waterline, *MOTION), (len(panels.areas), edge_m)


def compare(name: str, got, ref, offset, panels: tuple[int, float]) -> dict:
    diff = np.linalg.norm(got - ref, axis=1)
    of_u = diff / MOTION[0]
    of_local = diff / np.linalg.norm(ref, axis=1)
    n_panels, edge_m = panels
    row = {"panels": n_panels, "longest_edge_m": edge_m, "max_of_u": of_u.max(), "mean_of_u": of_u.mean(),
           "max_of_local": of_local.max(), "mean_of_local": of_local.mean(),
           "by_offset_m": {f"{d:g}": {"max_of_u": of_u[offset == d].max(),
                                      "mean_of_u": of_u[offset == d].mean(),
                                      "max_of_local": of_local[offset == d].max()}
                           for d in OFFSETS_M}}
    print(f"{name}: {n_panels} panels (longest edge {edge_m:.2f} m); "
          f"|dv| / u max {row['max_of_u']:.4f} mean {row['mean_of_u']:.5f}; "
          f"|dv| / |v| max {row['max_of_local']:.4f} mean {row['mean_of_local']:.5f}")
    for d, band in row["by_offset_m"].items():
        print(f"    {d:>4} m off: |dv| / u max {band['max_of_u']:.4f} mean {band['mean_of_u']:.5f}, "
              f"|dv| / |v| max {band['max_of_local']:.4f}")
    return row


def timed_run(study: str, case_id: str, duration_s: float, out: Path, sets: list[str]) -> float:
    """Simulation wall time (s) of the case in its own process, with an empty panel cache."""
    with tempfile.TemporaryDirectory() as cache:
        cmd = [sys.executable, str(ROOT / "benchmarks" / "case_timing.py"), study, case_id,
               "--duration", str(duration_s), "--out", str(out)]
        for item in sets:
            cmd += ["--set", item]
        env = dict(os.environ, BRASH_TURN_CACHE=cache, PYTHONPATH=str(ROOT))
        subprocess.run(cmd, check=True, env=env, cwd=ROOT, stdout=subprocess.DEVNULL)
    return json.loads(out.read_text())[case_id]["simulate_wall_s"]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", required=True, help="folder for the STL, the runs and results.json")
    ap.add_argument("--study", default="configs/quick.yaml")
    ap.add_argument("--case", default="rudder-35deg")
    ap.add_argument("--duration", type=float, default=1.0, help="simulated time of the timed runs (s)")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs of each hull")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    case = load_study(ROOT / args.study).cases[args.case]
    ship, rho = case["ship"], case["water"]["density_kg_m3"]
    n_length, n_girth = case["flow"]["panels_length"], case["flow"]["panels_girth"]

    v, t = parametric_hull_surface(case)
    stl = out / "parametric-hull.stl"
    Trimesh(v, t, process=False).export(stl, file_type="stl")    # binary STL
    print(f"{stl}: {len(t)} triangles")
    points, offset = probe_points(v, t, ship["draught_m"])
    print(f"{len(points)} probes, {PROBE_DEPTH_M} m below the waterline, {OFFSETS_M[0]} to "
          f"{OFFSETS_M[-1]} m off the hull")
    ref, (n_ref, edge_ref) = velocities(ship, rho, n_length, n_girth, points)
    print(f"parametric panels ({n_length} x {n_girth}): {n_ref} panels (longest edge {edge_ref:.2f} m)")
    user, user_panels = velocities(dict(ship, hull_mesh=str(stl)), rho, n_length, n_girth, points)
    finer, finer_panels = velocities(ship, rho, round(1.5 * n_length), round(1.5 * n_girth), points)
    results = {"stl_triangles": len(t), "probes": len(points),
               "user_mesh": compare("user STL, resampled", user, ref, offset, user_panels),
               "parametric_1.5x": compare("parametric, 1.5 x the panels", finer, ref, offset, finer_panels)}

    timing = out / "timing.json"
    timed_run(args.study, args.case, args.duration, timing, [])        # warms Warp's kernel cache
    runs = {"parametric": [], "user_mesh": []}
    for _ in range(args.repeat):                                        # alternated: same load
        runs["parametric"].append(timed_run(args.study, args.case, args.duration, timing, []))
        runs["user_mesh"].append(timed_run(args.study, args.case, args.duration, timing,
                                           [f"ship.hull_mesh={json.dumps(str(stl))}"]))
    results.update({f"{k}_wall_s": v for k, v in runs.items()})
    parametric_s, user_s = (float(np.median(v)) for v in runs.values())
    print(f"{args.case}, {args.duration:g} s simulated, median of {args.repeat}: parametric hull "
          f"{parametric_s:.2f} s, user STL {user_s:.2f} s ({user_s / parametric_s:.2f} x); "
          f"runs {runs}")
    (out / "results.json").write_text(json.dumps(results, indent=1, default=float))


if __name__ == "__main__":
    main()
