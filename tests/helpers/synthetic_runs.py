"""Synthetic run.nc and ice.nc datasets with analytic answers, in the format of
docs/data-format.md, for the post-processing and report tests.

* `circle_turn`: along +x at constant speed until the rudder execute, then a perfect
  circle to starboard (heading decreasing) of a given diameter at the same speed; ice loads
  a constant plus a sinusoid plus (optionally) white noise of known sigma from the execute on.
* `tow`: straight along +x at constant speed, ice resistance constant + sinusoid + noise.
* `ice_field`: square or circular floes on a jittered lattice over a rectangle.

Nothing here runs the solver; the numbers are made up but exact.
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from solver.provenance import provenance_attrs

LPP, BEAM, SCALE = 7.571, 1.093, 29.508
ZONES = ["bow_port", "bow_starboard", "midship_port", "midship_starboard", "stern_port",
         "stern_starboard"]


def _v(dims, data, units, long_name):
    return xr.Variable(dims, np.asarray(data), {"units": units, "long_name": long_name})


def hull_outline(lpp=LPP, beam=BEAM, n=60):
    """A closed waterline: parallel midbody, a rounded bow and a fuller stern (body frame)."""
    s = np.linspace(-1.0, 1.0, n)
    x = 0.5 * lpp * s
    half = 0.5 * beam * np.where(s > 0.3, np.sqrt(np.clip(1 - ((s - 0.3) / 0.7) ** 2, 0, 1)),
                                 np.where(s < -0.6,
                                          np.sqrt(np.clip(1 - ((s + 0.6) / 0.4) ** 2, 0.15, 1)), 1.0))
    xs = np.concatenate([x, x[::-1], x[:1]])
    ys = np.concatenate([half, -half[::-1], half[:1]])
    return xs, ys


def case_config(case_id, mode="turn", ice=None, reference_case="", realization=0, **manoeuvre):
    """A case dict of the shape solver.config makes (only the keys the post-processing reads)."""
    man = {"mode": mode, "rudder_angle_deg": 35.0, "rudder_rate_deg_s": 7.0,
           "rudder_start_s": 13.0, "approach_speed_m_s": 1.22, "tow_speed_m_s": 0.474}
    man.update(manoeuvre)
    return {"id": case_id, "reference_case": reference_case, "realization": realization,
            "ice": ice, "ship": {}, "water": {"density_kg_m3": 997.0}, "contact": {},
            "manoeuvre": man}


def _run_dataset(t, x0, y0, heading_deg, speed, yaw_rate_deg_s, rudder_deg, loads, case,
                 snapshots=None, wall_time_s=1.0):
    n = len(t)
    zero = np.zeros(n)
    zone = np.zeros((n, len(ZONES), 3))
    # a third of the resistance on each bow side, the rest spread aft (sum = total)
    for k, share in enumerate((0.35, 0.35, 0.1, 0.1, 0.05, 0.05)):
        zone[:, k, 0] = -share * loads["ice_resistance"]
    hx, hy = hull_outline()
    data = {
        "x0": _v("time", x0, "m", "midship x, earth frame"),
        "y0": _v("time", y0, "m", "midship y, earth frame"),
        "heading": _v("time", heading_deg, "deg", "heading, counter-clockwise from earth +x, unwrapped"),
        "heave": _v("time", loads.get("heave", zero), "m", "heave of the centre of gravity, up positive"),
        "roll": _v("time", zero, "deg", "heel, starboard down positive"),
        "pitch": _v("time", zero, "deg", "trim, bow down positive"),
        "surge_velocity": _v("time", speed, "m/s", "surge velocity u (body x)"),
        "sway_velocity": _v("time", zero, "m/s", "sway velocity v (body y, to port)"),
        "yaw_rate": _v("time", yaw_rate_deg_s, "deg/s", "yaw rate, counter-clockwise positive"),
        "speed": _v("time", speed, "m/s", "resultant speed"),
        "drift_angle": _v("time", zero, "deg", "drift angle atan2(-v, u)"),
        "rudder_angle": _v("time", rudder_deg, "deg", "rudder angle, positive to starboard"),
        "ice_resistance": _v("time", loads["ice_resistance"], "N",
                             "ice resistance (minus ice force along body x)"),
        "ice_force_y": _v("time", loads.get("ice_force_y", zero), "N", "ice force along body y (to port)"),
        "ice_force_z": _v("time", zero, "N", "ice force along body z (up)"),
        "ice_yaw_moment": _v("time", loads.get("ice_yaw_moment", zero), "N m",
                             "ice yaw moment about midship, CCW positive"),
        "ice_force_zone": _v(("time", "zone", "axis"), zone, "N", "ice force by hull zone, body axes"),
        "rudder_force_x": _v("time", loads.get("rudder_force_x", zero), "N", "rudder force, body x"),
        "rudder_force_y": _v("time", loads.get("rudder_force_y", zero), "N", "rudder force, body y"),
        "rudder_force_z": _v("time", zero, "N", "rudder force, body z"),
        "thrust": _v("time", loads.get("thrust", np.full(n, 65.0)), "N", "propeller disk thrust"),
        "torque": _v("time", loads.get("torque", np.full(n, 1.76)), "N m", "propeller disk torque"),
        "hull_contacts": _v("time", np.zeros(n, np.int32), "1", "active floe-hull contacts"),
        "floe_contacts": _v("time", np.zeros(n, np.int32), "1", "active floe-floe contacts"),
        "floe_kinetic_energy": _v("time", zero, "J", "floe kinetic energy"),
        "contact_dissipation": _v("time", zero, "J", "contact dissipation, cumulative"),
        "hull_outline_x": _v("hull_point", hx, "m", "waterline outline x, body frame, closed"),
        "hull_outline_y": _v("hull_point", hy, "m", "waterline outline y, body frame, closed"),
    }
    coords = {"time": ("time", t, {"units": "s", "long_name": "time"})}
    if snapshots is not None:
        st, fx, fy, fo = snapshots
        coords["snapshot_time"] = ("snapshot_time", st, {"units": "s", "long_name": "snapshot time"})
        data["floe_x"] = _v(("snapshot_time", "floe"), fx, "m", "floe centre x")
        data["floe_y"] = _v(("snapshot_time", "floe"), fy, "m", "floe centre y")
        data["floe_orientation"] = _v(("snapshot_time", "floe"), fo, "rad", "floe orientation")
    attrs = {"case_config": json.dumps(case, sort_keys=True), "case_id": case["id"],
             "mode": case["manoeuvre"]["mode"], "time_step_s": 1e-3,
             "lpp_m": LPP, "beam_m": BEAM, "scale_factor": SCALE, "water_density_kg_m3": 997.0}
    if case["manoeuvre"]["mode"] == "turn":
        attrs["rudder_execute_s"] = float(case["manoeuvre"]["rudder_start_s"])
    attrs.update(provenance_attrs("synthetic", wall_time_s))
    return xr.Dataset(data, coords=coords, attrs=attrs)


def circle_turn(case_id="turn", *, diameter_m=37.239, speed_m_s=0.841, execute_s=13.0,
                turn_deg=560.0, dt=0.01, rudder_deg=35.0, ice=None, ice_mean_N=0.0,
                ice_amp_N=0.0, ice_period_s=5.0, noise_N=0.0, heave_amp_m=0.0, seed=0,
                thrust_N=65.191, torque_N_m=1.761, reference_case="", realization=0,
                floes: xr.Dataset | None = None, wall_time_s=1.0) -> xr.Dataset:
    """Approach along +x, then a starboard circle of `diameter_m`; both at `speed_m_s`."""
    r = 0.5 * diameter_m
    omega = speed_m_s / r
    t_end = execute_s + math.radians(turn_deg) / omega
    t = np.arange(int(round(t_end / dt)) + 1) * dt
    phi = np.clip(t - execute_s, 0.0, None) * omega
    x = np.where(t < execute_s, speed_m_s * t, speed_m_s * execute_s + r * np.sin(phi))
    y = np.where(t < execute_s, 0.0, -r * (1.0 - np.cos(phi)))
    heading = -np.degrees(phi)
    yaw = np.where(t < execute_s, 0.0, -math.degrees(omega))
    speed = np.full_like(t, speed_m_s)
    rudder = np.clip((t - execute_s) * 7.0, 0.0, rudder_deg)
    rng = np.random.default_rng(seed)
    on = (t >= execute_s).astype(float)
    wave = np.sin(2 * math.pi * t / ice_period_s)
    loads = {
        "ice_resistance": on * (ice_mean_N + ice_amp_N * wave + noise_N * rng.standard_normal(len(t))),
        "ice_force_y": on * 0.2 * ice_mean_N * np.cos(2 * math.pi * t / ice_period_s),
        "ice_yaw_moment": on * 2.0 * ice_amp_N * wave,
        "heave": heave_amp_m * np.sin(2 * math.pi * t / 7.0),
        "rudder_force_x": -0.1 * rudder,
        "rudder_force_y": -1.2 * rudder,
        "thrust": np.full_like(t, thrust_N),
        "torque": np.full_like(t, torque_N_m),
    }
    case = case_config(case_id, "turn", ice=ice, reference_case=reference_case,
                       realization=realization, rudder_angle_deg=rudder_deg, rudder_start_s=execute_s)
    return _run_dataset(t, x, y, heading, speed, yaw, rudder, loads, case,
                        _snapshots(floes, t), wall_time_s)


def tow(case_id="tow", *, speed_m_s=0.474, duration_s=40.0, dt=0.01, mean_N=42.0, amp_N=5.0,
        period_s=2.0, noise_N=0.0, averaging_start_s: float | None = 10.0, seed=0, ice=None,
        reference_case="", floes: xr.Dataset | None = None, transient_N=0.0) -> xr.Dataset:
    """Straight tow; resistance = mean + amp sin(2 pi t / period) + noise, plus a start-up
    `transient_N` before `averaging_start_s` (which the window must leave out)."""
    t = np.arange(int(round(duration_s / dt)) + 1) * dt
    rng = np.random.default_rng(seed)
    start = 0.5 * duration_s if averaging_start_s is None else averaging_start_s
    resistance = mean_N + amp_N * np.sin(2 * math.pi * t / period_s) \
        + noise_N * rng.standard_normal(len(t)) + np.where(t < start, transient_N, 0.0)
    extra = {} if averaging_start_s is None else {"averaging_start_s": averaging_start_s}
    case = case_config(case_id, "tow", ice=ice, reference_case=reference_case,
                       tow_speed_m_s=speed_m_s, **extra)
    n = len(t)
    loads = {"ice_resistance": resistance, "thrust": np.zeros(n), "torque": np.zeros(n)}
    return _run_dataset(t, speed_m_s * t, np.zeros(n), np.zeros(n), np.full(n, speed_m_s),
                        np.zeros(n), np.zeros(n), loads, case, _snapshots(floes, t))


def _snapshots(floes, t, every_s=20.0):
    if floes is None or floes.sizes.get("floe", 0) == 0:
        return None
    st = np.arange(0.0, t[-1] + 1e-9, every_s)
    drift = (st / max(t[-1], 1.0))[:, None]
    fx = floes.x.values[None, :] + 0.3 * drift
    fy = floes.y.values[None, :] - 0.2 * drift
    fo = floes.orientation.values[None, :] + 0.5 * drift
    return st, fx, fy, fo


def ice_field(*, shape="square", size_m=0.4, concentration=0.1, x_range=(-6.0, 45.0),
              y_range=(-42.0, 6.0), thickness_m=0.02, seed=1, case_id="ice",
              clear=((-4.5, 4.5), (-1.0, 1.0))) -> xr.Dataset:
    """An ice.nc: floes on a jittered square lattice of the spacing that gives the cover."""
    rng = np.random.default_rng(seed)
    area = {"square": size_m**2, "triangle": math.sqrt(3) / 4 * size_m**2}.get(shape, math.pi * size_m**2 / 4)
    pitch = math.sqrt(area / concentration)
    gx = np.arange(x_range[0] + pitch / 2, x_range[1], pitch)
    gy = np.arange(y_range[0] + pitch / 2, y_range[1], pitch)
    x, y = (a.ravel() for a in np.meshgrid(gx, gy))
    jitter = max(0.5 * (pitch - 1.5 * size_m), 0.0)
    x = x + rng.uniform(-jitter, jitter, len(x))
    y = y + rng.uniform(-jitter, jitter, len(y))
    (cx0, cx1), (cy0, cy1) = clear
    keep = ~((x > cx0) & (x < cx1) & (y > cy0) & (y < cy1))
    x, y = x[keep], y[keep]
    n = len(x)
    theta = rng.uniform(0, 2 * math.pi, n)
    if shape == "square":
        k, rc = 4, size_m / math.sqrt(2)
        ang = np.pi / 4 + np.arange(k) * np.pi / 2
    elif shape == "triangle":
        k, rc = 3, size_m / math.sqrt(3)
        ang = np.pi / 2 + np.arange(k) * 2 * np.pi / 3
    else:
        k, rc = 64, size_m / 2
        ang = np.arange(k) * 2 * np.pi / k
    ox = x[:, None] + rc * np.cos(ang[None, :] + theta[:, None])
    oy = y[:, None] + rc * np.sin(ang[None, :] + theta[:, None])
    rx = [x_range[0], x_range[1], x_range[1], x_range[0], x_range[0]]
    ry = [y_range[0], y_range[0], y_range[1], y_range[1], y_range[0]]
    data = {
        "x": _v("floe", x, "m", "floe centre x"), "y": _v("floe", y, "m", "floe centre y"),
        "orientation": _v("floe", theta, "rad", "floe orientation"),
        "thickness": _v("floe", np.full(n, thickness_m), "m", "floe thickness"),
        "top_area": _v("floe", np.full(n, area), "m2", "floe top area"),
        "mass": _v("floe", np.full(n, area * thickness_m * 900.0), "kg", "floe mass"),
        "circumradius": _v("floe", np.full(n, rc), "m", "circumradius"),
        "n_sides": _v("floe", np.full(n, {"square": 4, "triangle": 3}.get(shape, 0), np.int32), "1",
                      "number of sides"),
        "shape": _v("floe", np.array([shape] * n, dtype=object), "1", "floe shape"),
        "outline_x": _v(("floe", "vertex"), ox, "m", "outline vertex x"),
        "outline_y": _v(("floe", "vertex"), oy, "m", "outline vertex y"),
        "region_outline_x": _v("region_vertex", rx, "m", "region outline x"),
        "region_outline_y": _v("region_vertex", ry, "m", "region outline y"),
    }
    attrs = {"title": "brash ice field (synthetic)", "case_id": case_id, "n_floes": n,
             "floe_shape": shape, "ice_config": json.dumps({"shape": shape, "size_m": size_m})}
    attrs.update(provenance_attrs("synthetic", 0.1))
    return xr.Dataset(data, attrs=attrs)


def floe_size_m(ice: dict) -> float:
    """Side (square, triangle) or diameter (circle) of a case's floes, from whichever key it gives."""
    shape = ice["shape"]
    if ice.get("area_m2"):
        a = ice["area_m2"]
        return {"square": math.sqrt(a), "triangle": math.sqrt(4 * a / math.sqrt(3))}.get(
            shape, math.sqrt(4 * a / math.pi))
    return ice.get("side_m") or ice.get("diameter_m") or 0.4


def _extent(ice: dict) -> dict:
    region = ice["region"]
    if region["kind"] == "channel":
        x0, w = region.get("start_x_m", 4.0), region["width_m"]
        return {"x_range": (x0, x0 + region["length_m"]), "y_range": (-w / 2, w / 2)}
    return {}


def write_study(root, study_config: dict, dt: float = 0.1):
    """Synthetic outputs of a whole study, through the real metrics and collect functions:
    results/<case>/{ice,run,metrics}.nc and summary.nc/.csv under `root`. Turn diameters and
    speeds are made to vary plausibly with rudder angle and ice cover; tows are V1-like.
    Returns (summary_nc, case_files, cases, swept)."""
    from pathlib import Path

    from solver.config import study_from_config
    from solver.io import write_netcdf
    from solver.post import collect, matching_open_water, write_metrics

    root = Path(root)
    study = study_from_config(study_config)
    files = {}
    for k, (cid, case) in enumerate(study.cases.items()):
        d = root / "results" / study.name / cid
        ice = case["ice"]
        floes = None
        if ice is not None:
            floes = ice_field(shape=ice["shape"] if ice["shape"] != "polygon" else "circle",
                              size_m=floe_size_m(ice), concentration=ice["concentration"],
                              thickness_m=ice["thickness_m"], seed=k, case_id=cid, **_extent(ice))
            floes.attrs["ice_config"] = json.dumps(ice, sort_keys=True)
            write_netcdf(floes, d / "ice.nc")
        man = case["manoeuvre"]
        conc = 0.0 if ice is None else ice["concentration"]
        if man["mode"] == "tow":
            run = tow(cid, speed_m_s=man["tow_speed_m_s"], duration_s=40.0, dt=dt, mean_N=43.0,
                      amp_N=4.0, period_s=1.7, noise_N=6.0, averaging_start_s=None, seed=k,
                      ice=ice, reference_case=case.get("reference_case", ""), floes=floes,
                      transient_N=-20.0)
        else:
            angle = man["rudder_angle_deg"]
            spread = 1 + 0.02 * (k % 3) * (ice is not None)   # cases of a sweep apart
            run = circle_turn(cid, diameter_m=37.239 * (35.0 / angle) ** 0.8 * (1 + 0.4 * conc) * spread,
                              speed_m_s=0.841 * (1 - 0.6 * conc) / spread, execute_s=man["rudder_start_s"],
                              dt=dt, rudder_deg=angle, ice=ice, ice_mean_N=200 * conc,
                              ice_amp_N=30 * conc, noise_N=40 * conc, heave_amp_m=0.002 + 0.02 * conc,
                              thrust_N=65.0 + 10 * conc, seed=k,
                              reference_case=case.get("reference_case", ""),
                              floes=floes, wall_time_s=5.0 + k)
        write_netcdf(run, d / "run.nc")
        files[cid] = {"run": d / "run.nc", "ice": d / "ice.nc" if ice is not None else None,
                      "metrics": d / "metrics.nc"}
    for cid in study.cases:
        ow = matching_open_water(cid, study.cases)
        write_metrics(files[cid]["run"], files[ow]["run"] if ow else None, files[cid]["metrics"])
    swept = list(dict.fromkeys(p for sw in (study_config.get("sweeps") or {}).values()
                               for p in sw["parameters"]))
    summary = root / "results" / study.name / "summary.nc"
    collect({c: f["metrics"] for c, f in files.items()}, study.cases, swept, summary,
            summary.with_suffix(".csv"), study=study)
    return summary, files, study.cases, swept
