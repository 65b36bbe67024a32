"""The coupled turning solver: the ship (solver.ship) and the floe DEM (solver.dem) in one
time loop, recorded into run.nc (docs/data-format.md).

`build` makes the ship, the DEM and the flow of a case, a `Recorder` keeps what run.nc
holds, and `simulate_case` loops. Every coupling interval dt_s (`dem.ship_step_s`, n DEM
steps):
 1. the hull mesh gets the ship's pose and velocity; the DEM moves it on every step;
 2. every `flow.update_interval_s`, the far field frozen (`dem.freeze_*`), then the water
    velocity at the floes (solver.flow);
 3. n DEM steps (a captured graph where possible);
 4. the ice load on the hull, averaged over those steps, turned into body axes;
 5. one RK4 step of the ship with that load held (a loose, explicit coupling: the ship
    feels the ice with a lag of one interval, a fraction of its own response time).
"""

from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .dem import FloeDEM, dem_from_case
from .flow import FlowModel
from .io import write_netcdf
from .provenance import provenance_attrs
from .ship.build import flow_panel_mesh, ship_from_case
from .ship.manoeuvre import Manoeuvre, step_ships
from .ship.ship import Ship, ShipState
from .variables import RUN_SERIES as SERIES  # name: (units, long_name)
from .variables import ZONES


def quat_matrix(q) -> np.ndarray:
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


class Progress:
    """One line every `interval_s` of wall time: simulated time, real-time factor, ETA."""

    def __init__(self, case_id: str, end_s: float, interval_s: float, stream=sys.stderr):
        self.case_id, self.end_s, self.interval_s, self.stream = case_id, end_s, interval_s, stream
        self.start = self.last = time.perf_counter()

    def __call__(self, t: float, force: bool = False) -> None:
        now = time.perf_counter()
        if not force and now - self.last < self.interval_s:
            return
        self.last = now
        wall = now - self.start
        rtf = t / wall if wall > 0 else math.inf
        eta = (self.end_s - t) / rtf if rtf > 0 else math.inf
        print(f"[{self.case_id}] t = {t:7.1f} s of at most {self.end_s:.0f} s, real-time factor "
              f"{rtf:.2f}, ETA {eta / 60:.1f} min", file=self.stream, flush=True)


@dataclass
class CoupledRun:
    """A case made ready for the loop (see `build`), or the realizations of one case made
    ready together (`build_batch`): the ship, a manoeuvre a field, the coupling interval
    (s), the floe DEM (one field a realization; None without floes) and the flow at the
    floes (None without floes, or without hull flow and slipstream), each field's floes in
    the DEM, the far-field freeze's distances (m; None: that rule is off) and the cadences
    in coupling intervals: samples, floe snapshots, flow updates."""

    ship: Ship
    manoeuvres: list[Manoeuvre]
    ship_step_s: float
    dem: FloeDEM | None
    flow: FlowModel | None
    floes: list[slice]
    freeze_behind_m: float | None
    freeze_beyond_m: float | None
    sample_every: int
    snapshot_every: int
    flow_every: int

    @property
    def device_name(self) -> str:
        return self.dem.model.device if self.dem is not None else "cpu (no floes: ship equations only)"


# What may differ between the cases of one batch: a case's realizations differ in these alone
REALIZATION_KEYS = ("id", "realization")


def check_batch(cases: list[dict]) -> None:
    """The cases of a batch must be one case's realizations (the same case but for
    REALIZATION_KEYS), each with ice: a ValueError otherwise."""
    def shared(case):
        return json.dumps({k: v for k, v in case.items() if k not in REALIZATION_KEYS}, sort_keys=True)

    if not cases:
        raise ValueError("a batch needs one case or more")
    if len(cases) > 1:
        if any(shared(c) != shared(cases[0]) for c in cases[1:]):
            raise ValueError("a batch holds the realizations of one case: the cases differ in "
                             f"more than {', '.join(REALIZATION_KEYS)}")
        if cases[0].get("ice") is None:
            raise ValueError("a batch of several cases needs ice (open water has one realization)")


def _check_same_floes(ices) -> None:
    """A batched DEM shares one time step and one neighbour grid (cells of the largest floe):
    the realizations' floes must come in the same sizes, as a case's fields do."""
    if any(i.sizes.get("floe", 0) == 0 for i in ices):
        raise ValueError("a realization's field has no floes: run them one by one")
    sizes = [np.unique(np.column_stack([i.n_sides.values, i.circumradius.values,
                                        i.thickness.values]), axis=0) for i in ices]
    if any(not np.array_equal(s, sizes[0]) for s in sizes[1:]):
        raise ValueError("the realizations' floes differ in size: run them one by one")


def build(case: dict, ice: xr.Dataset | None, device: str | None = None) -> CoupledRun:
    """The ship, manoeuvre, DEM (floes, channel walls, the hull mesh), flow and freeze of a
    validated case and its ice.nc."""
    return build_batch([case], [ice], device)


def build_batch(cases: list[dict], ices: list, device: str | None = None) -> CoupledRun:
    """`build` of the realizations of one case (check_batch), their ice fields in one
    batched DEM, a hull each."""
    check_batch(cases)
    case = cases[0]
    ship = ship_from_case(case)
    mans = [Manoeuvre(c) for c in cases]
    dt_s = case["dem"]["ship_step_s"]
    dem = None
    flow = None
    has_ice = (case.get("ice") is not None and all(i is not None for i in ices)
               and sum(i.sizes.get("floe", 0) for i in ices) > 0)
    counts = [i.sizes.get("floe", 0) if has_ice else 0 for i in ices]
    if has_ice:
        if len(ices) > 1:
            _check_same_floes(ices)
        # its steps split each interval into an even number (the captured graph alternates
        # two contact buffers) of whole long steps; floes at rest, away from the hull and
        # the flow, are skipped
        dem = dem_from_case(case, list(ices), device=device, cull=True, mesh_moving=True,
                            zone_x_m=ship.lpp_m / 6.0)
        region = case["ice"]["region"]
        if region["kind"] == "channel" and region.get("walls"):
            # the channel's edges: fixed walls (normals into the channel), in every field
            half, y0 = 0.5 * region["width_m"], region.get("centre_y_m", 0.0)
            dem.bodies.add_plane((0.0, y0 - half, 0.0), (0.0, 1.0, 0.0))
            dem.bodies.add_plane((0.0, y0 + half, 0.0), (0.0, -1.0, 0.0))
        dem.bodies.set_mesh(*ship.mesh)
        cfg = case["ship"]
        prop_at = (cfg["propeller"]["x_from_ap_m"] - 0.5 * cfg["lpp_m"], 0.0,
                   cfg["propeller"]["z_from_keel_m"] - cfg["draught_m"])
        if case["flow"]["hull_flow"] or case["flow"]["slipstream"]:
            pv, pt = flow_panel_mesh(case, ship.rho_kg_m3)
            flow = FlowModel(dem.state, pv, pt, case["flow"], prop_at,
                             0.5 * cfg["propeller"]["diameter_m"], ship.rho_kg_m3, ship.lpp_m,
                             free_surface=case["water"]["free_surface"] == "double_body",
                             floe_radius_m=dem.model.radius, field=dem.model.field,
                             n_fields=dem.model.n_fields)
    ends = np.cumsum(counts)
    return CoupledRun(
        ship, mans, dt_s, dem, flow, [slice(int(e - n), int(e)) for e, n in zip(ends, counts)],
        freeze_behind_m=case["dem"]["freeze_behind_stern_m"] if dem is not None else None,
        freeze_beyond_m=case["dem"]["freeze_beyond_hull_m"] if dem is not None else None,
        sample_every=max(1, int(round(case["output"]["interval_s"] / dt_s))),
        snapshot_every=max(1, int(round(case["output"]["snapshot_interval_s"] / dt_s))),
        flow_every=max(1, int(round(case["flow"]["update_interval_s"] / dt_s))))


def _no_loads() -> dict:
    return {"ice": np.zeros(6), "zone": np.zeros((6, 3)), "hull_contacts": 0.0, "n": 0}


def floe_stats(dem: FloeDEM, floes: list[slice]) -> list[dict]:
    """Each field's floe read-outs for a sample: contacts, kinetic energy (J), the deepest
    overlap (m), floes awake and frozen (each array read from the device once), and the
    dissipation books (J; the model's, kept only where the stepper tracks energy, which
    simulate's DEM does not: 0)."""
    st = dem.state
    contacts, awake, frozen = st.n_contacts.numpy(), st.awake.numpy(), st.frozen.numpy()
    depth = st.max_depth.numpy()
    e = dem.diagnostics.energies()
    kinetic = dem.diagnostics.kinetic.numpy()
    return [dict(floe_contacts=float(contacts[f].sum()), floe_kinetic_energy=float(kinetic[f].sum()),
                 contact_dissipation=e["dissipated_j"],
                 max_overlap=float(depth[f].max()) if f.stop > f.start else 0.0,
                 floes_awake=float(awake[f].sum()), floes_frozen=float(frozen[f].sum()))
            for f in floes]


class Recorder:
    """run.nc's contents as the loop makes them, for field `field` of the run: the SERIES
    at every sample (the ice loads and hull contacts averaged over the coupling intervals
    since the one before), the ice force by hull zone (body axes, N) and the floes'
    snapshots (x, y m; yaw rad)."""

    def __init__(self, run: CoupledRun, field: int = 0):
        self.run, self.field = run, field
        self.manoeuvre = run.manoeuvres[field]
        self.floes = run.floes[field]
        self.series = {k: [] for k in ("time", *SERIES)}
        self.zone_force = []
        self.snapshots = []
        self.snapshot_time = []
        self.since_sample = _no_loads()   # the loads summed over the intervals since the last sample

    def add_hull_load(self, zone_force_body, contacts: float) -> None:
        self.since_sample["zone"] += zone_force_body
        self.since_sample["hull_contacts"] += contacts

    def add_interval(self, ice_wrench) -> None:
        """One coupling interval with the ice wrench (body axes: N, N m about midship)."""
        self.since_sample["ice"] += ice_wrench
        self.since_sample["n"] += 1

    def sample(self, t: float, ship_state: np.ndarray, floes: dict | None) -> None:
        """A sample at t of the ship's state and its field's `floe_stats` (None: no floes)."""
        ship, man = self.run.ship, self.manoeuvre
        st = ShipState.from_array(ship_state)
        loads = ship.loads(st, man.rudder_deg, ship.rps if man.propelled else 0.0)
        n = max(self.since_sample["n"], 1)
        ice_mean = self.since_sample["ice"] / n
        self.series["time"].append(t)
        vals = dict(
            x0=st.x0, y0=st.y0, heading=math.degrees(st.heading), heave=st.heave, roll=0.0,
            pitch=math.degrees(st.pitch), surge_velocity=st.u, sway_velocity=st.v,
            yaw_rate=math.degrees(st.r), speed=math.hypot(st.u, st.v),
            drift_angle=math.degrees(math.atan2(-st.v, st.u)) if st.u or st.v else 0.0,
            rudder_angle=man.rudder_deg, ice_resistance=-ice_mean[0], ice_force_y=ice_mean[1],
            ice_force_z=ice_mean[2], ice_yaw_moment=ice_mean[5],
            rudder_force_x=loads["rudder_force_x"], rudder_force_y=loads["rudder_force_y"],
            rudder_force_z=0.0, thrust=loads["thrust"], torque=loads["torque"],
            hull_contacts=self.since_sample["hull_contacts"] / n, floe_contacts=0.0,
            floe_kinetic_energy=0.0, contact_dissipation=0.0, max_overlap=0.0, floes_awake=0.0,
            floes_frozen=0.0)
        if floes is not None:
            vals.update(floes)
        for name in SERIES:
            self.series[name].append(vals[name])
        self.zone_force.append(self.since_sample["zone"] / n)
        self.since_sample = _no_loads()

    def snapshot(self, t: float) -> None:
        if self.run.dem is None:
            return
        x = self.run.dem.state.x.numpy()[self.floes]
        q = self.run.dem.state.q.numpy()[self.floes]
        yaw = 2.0 * np.arctan2(q[:, 2], q[:, 3])
        self.snapshots.append((x[:, 0].copy(), x[:, 1].copy(), yaw))
        self.snapshot_time.append(t)

    def dataset(self, case: dict) -> xr.Dataset:
        """run.nc's Dataset (docs/data-format.md), provenance aside."""
        ship, dem, snaps = self.run.ship, self.run.dem, self.snapshots
        data = {name: ("time", np.array(self.series[name], float), {"units": u, "long_name": ln})
                for name, (u, ln) in SERIES.items()}
        data["ice_force_zone"] = (("time", "zone", "axis"), np.array(self.zone_force, float),
                                  {"units": "N", "long_name": "ice force by hull zone, body axes"})
        if snaps:
            data["floe_x"] = (("snapshot_time", "floe"), np.array([s[0] for s in snaps]),
                              {"units": "m", "long_name": "floe centre x, earth frame"})
            data["floe_y"] = (("snapshot_time", "floe"), np.array([s[1] for s in snaps]),
                              {"units": "m", "long_name": "floe centre y, earth frame"})
            data["floe_orientation"] = (("snapshot_time", "floe"), np.array([s[2] for s in snaps]),
                                        {"units": "rad", "long_name": "floe yaw"})
        outline = _waterline(ship)
        data["hull_outline_x"] = ("hull_point", outline[:, 0],
                                  {"units": "m", "long_name": "waterline outline x, body frame"})
        data["hull_outline_y"] = ("hull_point", outline[:, 1],
                                  {"units": "m", "long_name": "waterline outline y, body frame"})
        coords = {"time": ("time", np.array(self.series["time"]),
                           {"units": "s", "long_name": "simulated time"}),
                  "zone": ("zone", list(ZONES)), "axis": ("axis", ["x", "y", "z"])}
        if snaps:
            coords["snapshot_time"] = ("snapshot_time", np.array(self.snapshot_time),
                                       {"units": "s", "long_name": "snapshot time"})
        ds = xr.Dataset(data, coords=coords)
        dt_s = self.run.ship_step_s
        ds.attrs.update(
            case_config=json.dumps(case, sort_keys=True), case_id=case["id"],
            mode=case["manoeuvre"]["mode"],
            time_step_s=float(dem.stepper.dt) if dem is not None else dt_s,
            ship_step_s=dt_s, rudder_execute_s=float(case["manoeuvre"]["rudder_start_s"]),
            lpp_m=float(ship.lpp_m), beam_m=float(ship.mmg.beam_m),
            scale_factor=float(case["ship"]["scale_factor"]),
            water_density_kg_m3=float(ship.rho_kg_m3),
            n_floes=self.floes.stop - self.floes.start if dem is not None else 0)
        return ds


def _ice_interval(run: CoupledRun, states: np.ndarray, k: int, rudders: np.ndarray):
    """One coupling interval of the floes (interval k) with each field's ship at its state
    (a row of `states`, rudder deg in `rudders`): the hull meshes put at the ships' poses,
    the far-field freeze and then the flow updated on their cadence, the DEM's steps.
    Returns each field's ice wrench (F, 6) and zone forces (F, 6, 3) in body axes and hull
    contacts per step (F,)."""
    ship, man, dem, flow = run.ship, run.manoeuvres[0], run.dem, run.flow
    ships = [ShipState.from_array(s) for s in states]
    heading, u, v, r = states[:, 2], states[:, 3], states[:, 4], states[:, 5]
    poses = [ship.pose(st) for st in ships]
    rots = [quat_matrix(quat) for _, quat in poses]
    vel, omega = [], []
    for st, rot in zip(ships, rots):
        c, s = math.cos(st.heading), math.sin(st.heading)
        vel.append((st.u * c - st.v * s, st.u * s + st.v * c,
                    st.heave_rate + st.pitch_rate * ship.x_flotation_m))
        omega.append(rot @ np.array([0.0, st.pitch_rate, 0.0]) + np.array([0.0, 0.0, st.r]))
    dem.bodies.set_mesh_poses([p for p, _ in poses], [q for _, q in poses], vel, omega)
    freezes = run.freeze_behind_m is not None or run.freeze_beyond_m is not None
    if freezes and k % run.flow_every == 0:
        # the far wake (along the course) or the far field (from the hull's waterline
        # rectangle): held still, and let go when the hull comes back
        dem.stepper.freeze_far_field(states[:, :2], heading, 0.5 * ship.lpp_m,
                                     0.5 * ship.mmg.beam_m, run.freeze_behind_m, run.freeze_beyond_m)
    if flow is not None and k % run.flow_every == 0:
        # after the freeze, on its cadence: the floes frozen now stay so until the next
        # update, and their water is not read (the flow skips them; let go, they get it)
        loads = ship.loads(states, rudders, ship.rps if man.propelled else 0.0)
        thrust = loads["thrust"] if man.propelled else np.zeros(len(ships))
        flow.update([p for p, _ in poses], heading, u, v, r, thrust, loads["advance_speed"],
                    dem.state.frozen if freezes else None)
    n_sub = dem.stepper.steps_per_interval
    dem.stepper.run(n_sub, graph_steps=n_sub)
    load = dem.bodies.take_mesh_loads(dem.state.steps)
    wrench = np.array([np.concatenate([rot.T @ f, rot.T @ m])
                       for rot, f, m in zip(rots, load["force"], load["torque"])])
    zones = np.array([[rot.T @ z for z in zf] for rot, zf in zip(rots, load["zone_force"])])
    return wrench, zones, load["contacts"]


def simulate_case(case: dict, ice: xr.Dataset | None, out_path=None, device: str | None = None,
                  progress_stream=sys.stderr) -> xr.Dataset:
    """Run a validated case (with its ice.nc, or None in open water) to its manoeuvre's end;
    returns run.nc's Dataset, written to `out_path` where given."""
    return simulate_batch([case], [ice], [out_path], device, progress_stream)[0]


def simulate_batch(cases: list[dict], ices: list, out_paths=None, device: str | None = None,
                   progress_stream=sys.stderr) -> list[xr.Dataset]:
    """Run the realizations of one case together (check_batch): their ice fields as one
    batched DEM, one launch stepping every field with its own hull, and the ships stepped
    together. Realization k's run.nc is bit for bit the one `simulate_case` gives it alone
    on the same device. A field whose manoeuvre has ended records no more; the batch runs
    until the last one ends. Returns the Datasets, written to `out_paths` where given."""
    wall0 = time.perf_counter()
    run = build_batch(cases, ices, device)
    mans, dem, ship = run.manoeuvres, run.dem, run.ship
    recs = [Recorder(run, f) for f in range(len(cases))]
    label = cases[0]["id"] if len(cases) == 1 else f"{cases[0]['id']} .. {cases[-1]['id']}"
    progress = Progress(label, max(m.duration_s for m in mans),
                        cases[0]["output"]["progress_interval_s"], progress_stream)
    # at their steady sinkage, if they have one
    states = np.array([ship.settle(m.initial_state()) for m in mans])
    wrench = np.zeros((len(cases), 6))
    rudders = np.zeros(len(cases))
    t, k = 0.0, 0
    stats = floe_stats(dem, run.floes) if dem is not None else [None] * len(cases)
    for rec, state, floes in zip(recs, states, stats):
        rec.sample(t, state, floes)
        rec.snapshot(t)
    ended = [m.finished(t, s) for m, s in zip(mans, states)]
    ends = [t] * len(cases)
    while not all(ended):
        going = [f for f, e in enumerate(ended) if not e]
        if dem is not None:
            wrench, zone_force, contacts = _ice_interval(run, states, k, rudders)
            for f in going:
                recs[f].add_hull_load(zone_force[f], contacts[f])
        for f in going:
            recs[f].add_interval(wrench[f])
        stepped, stepped_rudders = step_ships(ship, mans, t, states, run.ship_step_s, wrench)
        for f in going:     # an ended ship stays where it ended
            states[f], rudders[f] = stepped[f], stepped_rudders[f]
        k += 1
        t = k * run.ship_step_s
        if k % run.sample_every == 0:
            stats = floe_stats(dem, run.floes) if dem is not None else stats
            for f in going:
                recs[f].sample(t, states[f], stats[f])
            if dem is not None:
                dem.diagnostics.check(dem.stepper.dt,
                                      max_depth_fraction=cases[0]["dem"]["max_overlap_fraction"],
                                      fields=[(run.floes[f], cases[f]["id"]) for f in going]
                                      if len(cases) > 1 else None)
        if k % run.snapshot_every == 0:
            for f in going:
                recs[f].snapshot(t)
        ending = [f for f in going if mans[f].finished(t, states[f])]
        if dem is not None and any(recs[f].since_sample["n"] for f in ending):
            stats = floe_stats(dem, run.floes)     # for their last samples, read once
        for f in ending:
            ended[f], ends[f] = True, t
            if recs[f].since_sample["n"]:
                recs[f].sample(t, states[f], stats[f])
            # its hull held still where it ended, so its floes come to rest (and sleep)
            # while the batch runs on; nothing of that field is recorded or checked
            states[f, 3:6] = 0.0
            states[f, 7] = states[f, 9] = 0.0
        progress(t)
    progress(t, force=True)
    wall = time.perf_counter() - wall0
    out = []
    for f, (case, rec) in enumerate(zip(cases, recs)):
        ds = rec.dataset(case)
        ds.attrs.update(provenance_attrs(run.device_name, wall))
        ds.attrs["provenance_real_time_factor"] = float(ends[f] / wall) if wall > 0 else math.nan
        if len(cases) > 1:
            ds.attrs["provenance_batch"] = json.dumps([c["id"] for c in cases])
        path = out_paths[f] if out_paths is not None else None
        if path is not None:
            write_netcdf(ds, path)
        out.append(ds)
    return out


def _waterline(ship) -> np.ndarray:
    """The hull's waterline outline (body frame), from the mesh vertices near z = 0."""
    v, _ = ship.mesh
    near = v[np.abs(v[:, 2]) < 1e-6]
    if len(near) < 3:
        near = v[np.argsort(np.abs(v[:, 2]))[:200]]
    port = near[near[:, 1] >= 0]
    port = port[np.argsort(port[:, 0])]
    stbd = port[::-1] * np.array([1.0, -1.0, 1.0])
    ring = np.vstack([port, stbd, port[:1]])
    return ring[:, :2]

