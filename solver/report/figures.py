"""The report's figures (matplotlib, Agg), each returned as PNG bytes.

Every axis says its quantity and unit; every figure with more than one case has a legend.
"""

from __future__ import annotations

import io
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

COLORS = plt.rcParams["axes.prop_cycle"].by_key()["color"]
DPI = 100
plt.rcParams.update({"font.size": 10, "axes.grid": True, "grid.alpha": 0.3,
                     "axes.spines.top": False, "axes.spines.right": False,
                     "legend.frameon": False, "figure.dpi": DPI})

# (run.nc variable, axis label, smoothed?) in the order of the time-history panels
HISTORIES = [
    ("speed", "speed (m/s)", False),
    ("heading", "heading (deg)", False),
    ("rudder_angle", "rudder angle (deg)", False),
    ("ice_resistance", "ice resistance (N)", True),
    ("ice_force_y", "lateral ice force (N)", True),
    ("ice_yaw_moment", "ice yaw moment (N m)", True),
    ("heave", "heave (m)", False),
    ("rudder_force_y", "rudder force y (N)", False),
    ("thrust", "thrust (N)", False),
    ("torque", "torque (N m)", False),
]
SMOOTH_S = 2.0


def png(fig, tight: bool = True) -> bytes:
    """PNG bytes of `fig` (closed after); `tight` crops the margins (one more draw)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, bbox_inches="tight" if tight else None)
    plt.close(fig)
    return buf.getvalue()


def _floe_polygons(ice: xr.Dataset, run: xr.Dataset | None, snapshot: str = "last"):
    """Floe outlines (list of (k, 2) arrays) at the run's first or last snapshot, or as
    injected when the run has no snapshots; and a text saying which."""
    ox, oy = ice["outline_x"].values, ice["outline_y"].values
    cx, cy = ice["x"].values, ice["y"].values
    th = ice["orientation"].values
    when = "as injected (ice.nc)"
    nx, ny, nth = cx, cy, th
    if run is not None and "floe_x" in run and run.sizes.get("snapshot_time", 0) > 0 \
            and run.sizes.get("floe", 0) == len(cx):
        k = -1 if snapshot == "last" else 0
        nx, ny = run["floe_x"].values[k], run["floe_y"].values[k]
        nth = run["floe_orientation"].values[k]
        when = f"at t = {float(run['snapshot_time'].values[k]):.0f} s ({snapshot} snapshot)"
    d = nth - th
    c, s = np.cos(d)[:, None], np.sin(d)[:, None]
    rx, ry = ox - cx[:, None], oy - cy[:, None]
    px = nx[:, None] + c * rx - s * ry
    py = ny[:, None] + s * rx + c * ry
    polys = []
    for xs, ys in zip(px, py):
        keep = np.isfinite(xs) & np.isfinite(ys)
        polys.append(np.column_stack((xs[keep], ys[keep])))
    return polys, when


def _hull_at(run: xr.Dataset, i: int):
    hx, hy = run["hull_outline_x"].values, run["hull_outline_y"].values
    psi = math.radians(float(run["heading"].values[i]))
    x0, y0 = float(run["x0"].values[i]), float(run["y0"].values[i])
    return (x0 + math.cos(psi) * hx - math.sin(psi) * hy,
            y0 + math.sin(psi) * hx + math.cos(psi) * hy)


def _draw_track(ax, run: xr.Dataset, color, label, n_outlines=9):
    x, y = run["x0"].values, run["y0"].values
    ax.plot(x, y, color=color, lw=1.6, label=label, zorder=3)
    if "hull_outline_x" in run:
        # equal time steps, over the first full circle only (later turns retrace it)
        turned = np.abs(run["heading"].values - run["heading"].values[0])
        last = int(np.argmax(turned >= 360.0)) if np.any(turned >= 360.0) else len(x) - 1
        for i in np.linspace(0, last, n_outlines).round().astype(int):
            hx, hy = _hull_at(run, i)
            ax.fill(hx, hy, facecolor=color, alpha=0.3, edgecolor=color, lw=0.9, zorder=4)
    ex = run.attrs.get("rudder_execute_s")
    if ex is not None and run.attrs.get("mode") == "turn":
        i = int(np.searchsorted(run["time"].values, float(ex)))
        if i < run.sizes["time"]:
            ax.plot(x[i], y[i], marker="o", ms=5, color=color, mec="white", zorder=5)


def _draw_ice(ax, ice, run):
    polys, when = _floe_polygons(ice, run)
    if polys:
        ax.add_collection(PolyCollection(polys, facecolor="0.85", edgecolor="0.6", lw=0.3, zorder=1))
    if "region_outline_x" in ice:
        ax.plot(ice["region_outline_x"].values, ice["region_outline_y"].values, color="0.6",
                lw=0.8, ls="--", zorder=2)
    return when


def trajectories(runs: dict[str, list[xr.Dataset]], ice: xr.Dataset | None,
                 ice_run: xr.Dataset | None, title: str = "") -> tuple[bytes, str]:
    """All cases' tracks on one plan view, the ship's waterline every ~1/8 of each run, the
    field of `ice` drawn behind (at `ice_run`'s last snapshot). Returns (png, ice note)."""
    fig, ax = plt.subplots(figsize=(10, 7.5))
    note = ""
    if ice is not None and ice.sizes.get("floe", 0) > 0:
        note = _draw_ice(ax, ice, ice_run)
    for k, (label, members) in enumerate(runs.items()):
        for j, run in enumerate(members):
            _draw_track(ax, run, COLORS[k % len(COLORS)], label if j == 0 else None)
    _frame_plan(ax, runs)
    ax.set_xlabel("x, earth frame, along the approach course (m)")
    ax.set_ylabel("y, earth frame, to port (m)")
    if title:
        ax.set_title(title)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=9, title="case")
    return png(fig), note


def _frame_plan(ax, runs):
    xs = np.concatenate([r["x0"].values for m in runs.values() for r in m])
    ys = np.concatenate([r["y0"].values for m in runs.values() for r in m])
    pad = 6.0
    ax.set_xlim(xs.min() - pad, xs.max() + pad)
    ax.set_ylim(ys.min() - pad, ys.max() + pad)
    ax.set_aspect("equal", adjustable="box")


def trajectory_panels(items: list[tuple[str, xr.Dataset, xr.Dataset | None]]) -> bytes:
    """One plan view per case with its own ice field at its last snapshot."""
    n = len(items)
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 4.0 * rows), squeeze=False)
    for k, (label, run, ice) in enumerate(items):
        ax = axes.flat[k]
        when = ""
        if ice is not None and ice.sizes.get("floe", 0) > 0:
            when = _draw_ice(ax, ice, run)
        _draw_track(ax, run, COLORS[k % len(COLORS)], label, n_outlines=7)
        _frame_plan(ax, {label: [run]})
        ax.set_title(f"{label}\nice {when}" if when else label, fontsize=9)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.subplots_adjust(left=0.06, right=0.99, bottom=0.08, top=0.9, wspace=0.28, hspace=0.35)
    return png(fig)


def _moving_average(t, x, span_s):
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    w = max(int(round(span_s / dt)), 1)
    if w <= 1 or len(x) < w:
        return x
    kernel = np.ones(w) / w
    out = np.convolve(x, kernel, mode="same")
    edge = w // 2
    out[:edge] = np.nan
    out[len(out) - edge:] = np.nan
    return out


def histories(runs: dict[str, list[xr.Dataset]], open_water: frozenset[str] = frozenset()) -> bytes:
    """Time histories (two columns of panels); ice loads as recorded (thin) and their
    moving average over SMOOTH_S (thick). The cases in `open_water` have no ice: they are
    left out of the ice panels, which are left out when every case is open water."""
    iced = [label for label in runs if label not in open_water]
    panels = [h for h in HISTORIES if iced or not h[0].startswith("ice_")]
    rows = math.ceil(len(panels) / 2)
    fig, axes = plt.subplots(rows, 2, figsize=(12, 2.3 * rows), sharex=True, squeeze=False)
    for p, (name, ylabel, smooth) in enumerate(panels):
        ax = axes.flat[p]
        for k, (label, members) in enumerate(runs.items()):
            color = COLORS[k % len(COLORS)]
            if name.startswith("ice_") and label in open_water:
                continue
            for j, run in enumerate(members):
                if name not in run:
                    continue
                t, v = run["time"].values, np.asarray(run[name].values, float)
                lab = label if (j == 0 and p == 0) else None   # panel 0 (speed) has every case
                if smooth:
                    _envelope(ax, t, v, color)
                    ts, vs = _thin(t, _moving_average(t, v, SMOOTH_S))
                    ax.plot(ts, vs, color=color, lw=1.5, label=lab)
                else:
                    ax.plot(*_thin(t, v), color=color, lw=1.3, label=lab)
        ex = _first_execute(runs)
        if ex is not None:
            ax.axvline(ex, color="0.4", ls=":", lw=1)
        ax.set_ylabel(ylabel, fontsize=9)
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    for col in range(2):
        # the lowest panel drawn in each column carries the time axis
        ax = [a for a in axes[:, col] if a.get_visible()][-1]
        ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_xlabel("time (s)")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=min(len(labels), 6),
               bbox_to_anchor=(0.5, 1.0), fontsize=9)
    fig.subplots_adjust(left=0.07, right=0.99, bottom=0.06, top=0.95, hspace=0.12, wspace=0.2)
    return png(fig, tight=False)


MAX_POINTS = 1600


def _thin(t, v):
    """Every k-th sample, so that a line has at most MAX_POINTS (finer than the pixels)."""
    k = max(len(t) // MAX_POINTS, 1)
    return t[::k], v[::k]


def _envelope(ax, t, v, color):
    """A signal as recorded, drawn as its min-max band over short buckets (what a thin line
    of every sample would cover at this resolution, at a fraction of the cost)."""
    n = len(t)
    if n <= MAX_POINTS:
        ax.plot(t, v, color=color, lw=0.5, alpha=0.35)
        return
    k = n // (MAX_POINTS // 2)
    m = (n // k) * k
    tb = t[:m].reshape(-1, k).mean(axis=1)
    vb = v[:m].reshape(-1, k)
    ax.fill_between(tb, vb.min(axis=1), vb.max(axis=1), color=color, alpha=0.25, lw=0)


def _first_execute(runs):
    for members in runs.values():
        for run in members:
            if run.attrs.get("mode") == "turn" and "rudder_execute_s" in run.attrs:
                return float(run.attrs["rudder_execute_s"])
    return None


def sweep_panels(panels: list[dict], ncols: int = 3) -> bytes:
    """A grid of one panel per headline metric against a swept parameter. Each panel:
    {"title", "xlabel", "ylabel", "ticks": [(x, text)] or None (numeric axis), "series":
    [{"label", "points": [(x, values by realization)], "means": [(x, mean, low, high)]}],
    "published": [(x, value, label)]}. Realizations are small dots (jittered sideways on a
    categorical axis), the mean a larger marker with its 95 % interval as an error bar
    (none where the interval is NaN), published values open diamonds."""
    n = len(panels)
    cols = min(n, ncols)
    rows = math.ceil(n / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.3 * cols, 3.4 * rows), squeeze=False)
    for p, panel in enumerate(panels):
        ax = axes.flat[p]
        ticks = panel.get("ticks")
        nser = len(panel["series"])
        for k, series in enumerate(panel["series"]):
            color = COLORS[k % len(COLORS)]
            # series side by side on a categorical axis, so their bars do not hide each other
            shift = 0.12 * (k - (nser - 1) / 2) if ticks else 0.0
            for x, values in series["points"]:
                v = np.asarray(values, float)
                v = v[np.isfinite(v)]
                off = np.linspace(-0.05, 0.05, len(v)) if ticks and len(v) > 1 else np.zeros(len(v))
                ax.plot(x + shift + off, v, ls="none", marker="o", ms=3.5, color=color, alpha=0.45)
            xs = np.array([m[0] for m in series["means"]], float) + shift
            mean = np.array([m[1] for m in series["means"]], float)
            low = np.array([m[2] for m in series["means"]], float)
            high = np.array([m[3] for m in series["means"]], float)
            yerr = np.vstack([mean - low, high - mean])
            yerr = np.where(np.isfinite(yerr), yerr, 0.0)
            ax.errorbar(xs, mean, yerr=yerr, color=color, marker="s", ms=5.5, lw=1.2, capsize=4,
                        label=series["label"] or None)
        for x, value, label in panel.get("published", []):
            ax.plot(x, value, ls="none", marker="D", ms=7, mfc="none", mec="black", mew=1.3,
                    label=f"published: {label}")
        if ticks:
            ax.set_xticks([x for x, _ in ticks], [t for _, t in ticks])
            ax.set_xlim(min(x for x, _ in ticks) - 0.5, max(x for x, _ in ticks) + 0.5)
        else:
            # the whole sweep on the axis, also where a metric is missing at its ends
            xs = [x for series in panel["series"] for x, _ in series["points"]]
            pad = 0.08 * (max(xs) - min(xs)) or 0.5
            ax.set_xlim(min(xs) - pad, max(xs) + pad)
        if not any(np.isfinite(np.asarray(v, float)).any() for series in panel["series"]
                   for _, v in series["points"]):
            ax.text(0.5, 0.5, "not reached in these runs", transform=ax.transAxes, ha="center",
                    va="center", color="0.4", fontsize=9)
            ax.set_yticks([])
        ax.set_title(panel["title"], fontsize=10)
        ax.set_xlabel(panel["xlabel"], fontsize=9)
        ax.set_ylabel(panel["ylabel"], fontsize=9)
        if any(s["label"] for s in panel["series"]) or panel.get("published"):
            ax.legend(fontsize=7.5, loc="best")
    for ax in list(axes.flat)[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    return png(fig)
