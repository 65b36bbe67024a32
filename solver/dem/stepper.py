"""Stepping a floe DEM: the time steps, captured graphs, the multirate lists, the sleep
checks and the far-field freeze, moving a state of a model among its bodies."""

from __future__ import annotations

import math

import numpy as np
import warp as wp

from ..constants import GRAVITY_M_S2
from .bodies import per_field
from .body_contact import hold_store
from .calibration import split_interval
from .culling import check_sleep, classify_rates
from .far_field import apply_frozen, freeze_far_field
from .floe_arrays import Selection, struct_from
from .floe_contact import pair_store
from .forces import eval_floe_forces
from .integrate import advance_mesh_body, integrate_floes

# Fastest a floe or body may move for the culling margin (m/s): a few times the study's
# 1.22 m/s approach speed.
CULL_SPEED_LIMIT_M_S = 5.0


class Stepper:
    """Advances `state` (of `model`, among `bodies`) on the model's device.

    The short step `dt` (s) is `dt_s`, or `dt_safety` over the highest contact or heave
    frequency (model.stable_dt); given a coupling interval `interval_s`, the interval is
    split into `steps_per_interval` steps (see `split_interval`), `coarse_ratio` short
    steps per long step where `multirate`. `cull`: floes at rest are skipped, checked every
    `cull_interval` steps (see culling.sleep). `track_energy`: the dissipation and the work
    of the bodies are added to the state's books every step (the host then joins every
    step, so `run` steps one by one).
    """

    def __init__(self, model, state, bodies, dt_s: float | None = None, dt_safety: float = 0.1,
                 interval_s: float | None = None, multirate: bool = True, cull: bool = False,
                 cull_interval: int = 10, track_energy: bool = False):
        self.model, self.state, self.bodies = model, state, bodies
        self.device = d = model.device
        n = model.n
        self.cull = cull
        self.cull_interval = cull_interval
        self.track_energy = track_energy
        # CPU: the short steps run over a host-made list of the floes on them (launch cost
        # grows with the launch's size there); GPU: over all floes, in a captured graph
        self.compact_short_steps = wp.get_device(d).is_cpu
        # GPU: the short steps inside a long one query the grid of the long step's start,
        # widened by what a floe can travel in one long step, as the CPU's listed short steps
        # do: a rebuild per short step costs more than the step's own work. (The CPU's
        # step-by-step short steps keep their rebuild, so its runs stay as they were.)
        self.short_steps_reuse_grid = not self.compact_short_steps
        # Hash-grid buckets: one per cell of the field's extent (cells of 2 R_max), so
        # distant cells rarely share a bucket; capped at 2048 x 2048.
        cell = 2.0 * max(model.radius_max, 1e-3)
        extent = np.ptp(state.x.numpy()[:, :2], axis=0) if n else np.zeros(2)
        dims = np.clip(np.ceil(extent / cell) + 2, 16, 2048).astype(int)
        self.grid = wp.HashGrid(int(dims[0]), int(dims[1]), 1, device=d)
        self._awake_old = wp.ones(n, dtype=wp.int32, device=d)
        self._no_ids = wp.zeros(1, dtype=wp.int32, device=d)
        self._ids = wp.zeros(65, dtype=wp.int32, device=d)   # the listed floes: count, ids
        self._ships = None     # the far-field freeze's ships (centre x, y, heading) per field
        # the kernels' views of the floes, their loads and histories (the same arrays all run)
        self._floes, self._loads, self._histories = state.kernel_views(model)
        self._pairs = pair_store(n, d)   # each step's floe pairs (scratch, see floe_contact)
        # a floe's mesh queries kept for its next steps (see set_kept_mesh_queries)
        self.keep_mesh_queries = True
        # One launch, each floe's thread computing all of its load; staged (set_staged_forces)
        # is the GPU's candidate, for a short step waits for its slowest floe's chain of work:
        # off until it is measured faster there (docs/performance.md, "Staged forces")
        self.set_staged_forces(False)
        # False: each floe evaluates all its pairs itself (twice the work, the same result
        # bit for bit; the check of the shared evaluation). Set before the first step.
        self.shared_pairs = True
        # which floes a launch over all of them computes: on a long step's start, or on a
        # short step inside one (fine_only); built once, not at every step
        self._all_floes = {fine_only: struct_from(Selection, state, fine_only=int(fine_only),
                                                  ids=self._no_ids, use_ids=0)
                           for fine_only in (False, True)}
        self._sleep_gap = 0        # the longest captured graph (one check at each end)
        self._query_margin = 0.0   # widening of the neighbour query (stale grid in graphs)
        self._in_capture = False
        # captured graphs: with and without a sleep check at the end, of _graph_len steps,
        # made for a `run` of _graph_request graph steps (None: none made); the listed short
        # steps' graphs by parity; the bodies' revision they hold the arrays of
        self.grid_outside_graph = False   # the graphs need the grid rebuilt before each launch
        self._graphs: dict[bool, object] = {}
        self._graph_len = 0
        self._graph_request: int | None = None
        self._short_graphs: dict[int, object] = {}
        self._long_graphs: dict[tuple, object] = {}   # the CPU's long steps' first short steps
        self._graphs_revision = bodies.revision
        self.dt = float(dt_s) if dt_s is not None else model.stable_dt(dt_safety)
        self.coarse_ratio = 1      # short steps per long step (1: one rate)
        self.steps_per_interval: int | None = None
        if interval_s is not None:
            multirate = multirate and n > 0
            heave = float(model.heave_omega().max()) if multirate else 0.0
            self.dt, self.coarse_ratio, self.steps_per_interval = split_interval(
                interval_s, self.dt, heave, dt_safety, multirate)

    def set_staged_forces(self, staged: bool) -> None:
        """The force kernel's stages launched one after another, the outline points' holds on
        the bodies found one thread a point (see forces, body_contact.Holds), or all of a
        floe's load in its own thread: the same functions in the same order, bit for bit the
        same loads. Before the first step (graphs hold the launches)."""
        self.staged_forces = staged
        self._holds = hold_store(self.model.n, self.device, found=staged,
                                 keep=self.keep_mesh_queries)

    def set_kept_mesh_queries(self, keep: bool) -> None:
        """Each floe's last mesh queries (at its centre and outline points) kept to answer its
        next ones while it moves too little to change the answer (see
        body_contact.kept_answer), or every query made anew: the check of the kept ones, bit
        for bit the same loads. Before the first step."""
        self.keep_mesh_queries = keep
        self.set_staged_forces(self.staged_forces)

    # ---- stepping
    def step(self, n_steps: int = 1) -> None:
        """Advance n_steps, one launch sequence at a time (the host may act in between)."""
        for _ in range(n_steps):
            self._step_once()

    def run(self, n_steps: int, graph_steps: int = 50) -> None:
        """Advance n_steps by replaying a captured graph of `graph_steps` steps (kept even,
        as the contact history alternates between two buffers), so Python stays out of the
        loop: CUDA graphs on the GPU, Warp's CPU graph replay on the CPU. Falls back to
        `step` with moving planes or energy tracking (both need the host every step)."""
        if self.bodies.planes_moving or self.track_energy:
            return self.step(n_steps)
        st = self.state
        graph_steps += graph_steps % 2
        m = self.coarse_ratio
        if m > 1:
            graph_steps = max(m, graph_steps - graph_steps % m)
            if graph_steps % 2:
                graph_steps *= 2
        while (st.steps % 2 or st.steps % m) and n_steps > 0:
            self._step_once()
            n_steps -= 1
        if self._graphs_revision != self.bodies.revision:
            # new body arrays: graphs made before hold the old ones
            self._short_graphs, self._long_graphs, self._graph_request = {}, {}, None
            self._graphs_revision = self.bodies.revision
        if m > 1 and self.compact_short_steps:
            return self._run_compacted(n_steps)
        if self._graph_request != graph_steps:
            self._capture(graph_steps)
        per_graph = self._graph_len
        for _ in range(n_steps // per_graph):
            if self.grid_outside_graph:
                self._build_grid()
            # a sleep check where the graph passes a multiple of cull_interval, as step by
            # step does (not every graph: a short graph's checks cost more than its steps)
            check = (st.steps + per_graph) // self.cull_interval > st.steps // self.cull_interval
            wp.capture_launch(self._graphs[check])
            st.steps += per_graph
            st.time += per_graph * self.dt
        self.step(n_steps % per_graph)

    def _run_compacted(self, n_steps: int) -> None:
        """Multirate without CUDA graphs (the CPU's way): each long step's first short step
        runs over every floe; the classification then lists the awake floes on the short
        step, and the other short steps run over that list alone, on the grid of the long
        step's start (the query widened by what a floe can travel in one long step), by
        replaying a CPU graph of them (Python's cost per launch is more than the work of a
        few dozen floes). The list is a device array, its length first, so one graph per
        parity of the long step's start serves every list. The first short step is replayed
        from a graph too (`_long_step_replayed`)."""
        st = self.state
        m = self.coarse_ratio
        for _ in range(n_steps // m):
            self._long_step_replayed()
            ids = np.flatnonzero((st.fine.numpy() == 1) & (st.awake.numpy() == 1))
            # room for twice the list; shrunk when it falls to a quarter (every listed
            # launch runs over the whole capacity, most of its threads returning at once)
            if len(ids) + 1 > self._ids.shape[0] or 4 * (len(ids) + 1) < self._ids.shape[0] - 64:
                self._ids = wp.zeros(2 * len(ids) + 65, dtype=wp.int32, device=self.device)
                self._short_graphs = {}
            listed = np.zeros(self._ids.shape[0], np.int32)
            listed[0] = len(ids)
            listed[1:len(ids) + 1] = ids
            self._ids.assign(listed)
            parity = st.steps % 2
            if parity not in self._short_graphs:
                self._short_graphs[parity] = self._capture_short_steps(parity)
            wp.capture_launch(self._short_graphs[parity])
            for _ in range(m - 1):
                st.time += self.dt
                st.steps += 1
        self.step(n_steps % m)

    def _long_step_replayed(self) -> None:
        """`_step_once` on a long step's start, its launches replayed from a CPU graph (one
        per parity and sleep check, and per query radius, sleep margin and body arrays it
        holds): the same kernels in the same order, one Python call for a dozen launches.
        The hash grid is rebuilt before the replay, outside the graph."""
        st = self.state
        sleep_check = self._long_step_sleep_check()
        key = (st.steps % 2, sleep_check, self._query_margin, self.cull_margin_m())
        if self.model.n:
            self._build_grid()
        if key not in self._long_graphs:
            with wp.ScopedCapture(device=self.device) as capture:
                self._step_once_launches(st.steps % 2, False, False, sleep_check)
            self._long_graphs[key] = capture.graph
        wp.capture_launch(self._long_graphs[key])
        st.time += self.dt
        st.steps += 1

    def _long_step_travel_m(self) -> float:
        """How far a floe moves in one long step at CULL_SPEED_LIMIT_M_S: the widening of a
        short step's query on the grid of its long step's start (m)."""
        return CULL_SPEED_LIMIT_M_S * self.dt * self.coarse_ratio

    def _capture_short_steps(self, parity: int):
        """A CPU graph of a long step's m - 1 listed short steps, the first of them of
        `parity` (the contact histories alternate by the step's parity)."""
        widen = self._long_step_travel_m()
        capacity = self._ids.shape[0] - 1
        listed = struct_from(Selection, self.state, fine_only=1, ids=self._ids, use_ids=1)
        with wp.ScopedCapture(device=self.device) as capture:
            for s in range(self.coarse_ratio - 1):
                self.bodies.body_force.zero_()
                self.bodies.body_torque.zero_()
                self._step_launches((parity + s) % 2, listed, capacity,
                                    float(2.0 * self.model.radius_max + widen))
        return capture.graph

    def _build_grid(self) -> None:
        """The floes' hash grid (cells of 2 R_max), grouped by ice field where the model has
        several (a field's queries then visit its own floes alone, in the order they would
        alone: Warp sorts by cell and group, keeping the floes' order within a group)."""
        md = self.model
        groups = md.field if md.n_fields > 1 else None
        self.grid.build(self.state.x32, float(2.0 * md.radius_max), groups=groups)

    def _step_launches(self, parity: int, selection: Selection, dim: int,
                       query_radius: float) -> None:
        """Launch one step's kernels over dim threads: the forces of the floes `selection`
        names, the mesh's advance, their integration."""
        md, st, bd = self.model, self.state, self.bodies
        old, new = self._histories[parity], self._histories[1 - parity]
        eval_floe_forces(self.device, dim, self._floes, st.water_velocity, st.water_surface,
                         st.external_force, selection, st.computed, self.grid, query_radius,
                         md.law, md.water_law, self.dt, old, new, self._pairs, bd.arrays, self._holds,
                         self._loads, bd.reactions, self.shared_pairs, self.staged_forces)
        if bd.mesh is not None:
            advance_mesh_body(self.device, md.n_fields, bd.arrays, bd.reactions, bd.mesh_wrench_sum,
                              self.dt if bd.mesh_moving else 0.0)
        integrate_floes(self.device, dim, self._floes, st.x32, st.fixed, selection,
                        self.coarse_ratio, self._loads, self.dt, st.dissipation_step)

    def _capture(self, graph_steps: int) -> None:
        """Record `graph_steps` steps in a CUDA graph. Where the hash grid's rebuild cannot be
        captured, it is rebuilt before each graph launch instead, the graph is shortened so
        that nothing moving at CULL_SPEED_LIMIT_M_S travels more than R_max / 4 within it,
        and the neighbour query is widened by twice that."""
        st, radius_max = self.state, self.model.radius_max
        self._build_grid()  # allocate before capture
        steps0, time0 = st.steps, st.time
        for outside in (False, True):
            length = graph_steps
            if outside:
                fit = int(0.25 * radius_max / (CULL_SPEED_LIMIT_M_S * self.dt))
                unit = 2 * self.coarse_ratio // math.gcd(2, self.coarse_ratio)  # even, whole long steps
                length = max(unit, min(graph_steps, fit - fit % unit))
            self.grid_outside_graph = outside
            self._query_margin = 2.0 * CULL_SPEED_LIMIT_M_S * length * self.dt if outside else 0.0
            self._sleep_gap = max(self._sleep_gap, length)  # before capture: the margin uses it
            try:
                self._in_capture = True
                graphs = {}
                # two graphs, with and without a sleep check at the end (`run` picks; a
                # step-count test would be recorded once and then never, or always, fire)
                for check in ((True, False) if self.cull else (False,)):
                    with wp.ScopedCapture(device=self.device) as capture:
                        m = self.coarse_ratio
                        for s in range(length):
                            self._step_once(sleep_check=check and s == length - m,
                                            fine_only=s % m != 0)
                    graphs[check] = capture.graph
                break
            except Exception:  # noqa: BLE001 - the grid rebuild cannot be captured here
                if outside:
                    raise
            finally:
                self._in_capture = False
                st.steps, st.time = steps0, time0  # capture records, it does not run
        graphs.setdefault(True, graphs[False])
        self._graphs, self._graph_len, self._graph_request = graphs, length, graph_steps
        self._query_margin = 0.0  # the widened query is baked into the graph only

    def _step_once(self, sleep_check: bool | None = None, fine_only: bool | None = None):
        md, st, bd = self.model, self.state, self.bodies
        dt = self.dt
        m = self.coarse_ratio
        if fine_only is None:
            fine_only = st.steps % m != 0
        if sleep_check is None:   # step by step: every cull_interval steps, on a long step's start
            if m > 1:   # on a long step's start, every cull_interval steps or so
                sleep_check = self._long_step_sleep_check() and not fine_only
            else:
                sleep_check = self.cull and (st.steps + 1) % self.cull_interval == 0
        reuse_grid = m > 1 and fine_only and self.short_steps_reuse_grid
        if md.n and not reuse_grid and not (self.grid_outside_graph and self._in_capture):
            self._build_grid()
        self._step_once_launches(st.steps % 2, fine_only, reuse_grid, sleep_check)
        if self.track_energy:
            st.dissipated_j += float(st.dissipation_step.numpy().sum())
            st.body_work_j += float(st.body_power.numpy().sum()) * dt
        if bd.planes_moving:
            bd.move_planes(dt)
        st.time += dt
        st.steps += 1

    def _long_step_sleep_check(self) -> bool:
        """Whether the long step starting at this step ends with a sleep check (every
        cull_interval short steps or so); the sleep margin then covers one long step."""
        m = self.coarse_ratio
        self._sleep_gap = max(self._sleep_gap, m)
        every = max(1, self.cull_interval // m)
        return self.cull and (self.state.steps // m) % every == every - 1

    def _step_once_launches(self, parity: int, fine_only: bool, reuse_grid: bool,
                            sleep_check: bool) -> None:
        """A step's launches after the grid's rebuild: on a long step's start the rates'
        classification, then the step's (`_step_launches`) and the sleep check."""
        md, bd, m = self.model, self.bodies, self.coarse_ratio
        if m > 1 and not fine_only:
            margin = 2.0 * CULL_SPEED_LIMIT_M_S * self.dt * m  # both sides moving, one long step
            classify_rates(self.device, md.n, self._floes, self._loads, self.grid,
                           float(2.0 * md.radius_max + margin + self._query_margin), margin,
                           bd.arrays, self.state.awake, self.state.fine)
        bd.body_force.zero_()
        bd.body_torque.zero_()
        widen = self._long_step_travel_m() if reuse_grid else 0.0
        self._step_launches(parity, self._all_floes[fine_only], md.n,
                            float(2.0 * md.radius_max + self._query_margin + widen))
        if sleep_check:
            self._update_sleep()

    # ---- sleep
    def cull_margin_m(self) -> float:
        """How far anything can move between two sleep checks (at CULL_SPEED_LIMIT_M_S):
        at most a graph's length plus the step-by-step interval, where the two mix."""
        return CULL_SPEED_LIMIT_M_S * self.dt * (self.cull_interval + self._sleep_gap)

    def _update_sleep(self):
        md, st, bd = self.model, self.state, self.bodies
        wp.copy(self._awake_old, st.awake)
        margin = self.cull_margin_m()
        check_sleep(self.device, md.n, self._floes, self._loads, st.water_velocity,
                    self._awake_old, st.frozen, self.grid, float(2.0 * md.radius_max + margin),
                    margin, md.rest_speed_m_s, md.rest_force_fraction, GRAVITY_M_S2, bd.arrays,
                    st.awake)

    # ---- freeze
    def freeze(self, mask: np.ndarray) -> int:
        """Hold the floes of `mask` still where they are for the rest of the run: they are
        no longer stepped and nothing wakes them, while floes that reach them still meet
        them as fixed obstacles (a cut-off of the simulated domain: see
        dem.freeze_behind_stern_m and dem.freeze_beyond_hull_m), until `release`d. Returns
        how many floes are frozen in all."""
        return self._set_frozen(self.state.frozen.numpy().astype(bool) | np.asarray(mask, bool))

    def release(self, mask: np.ndarray) -> int:
        """Let the frozen floes of `mask` go: they stay asleep, at rest, until the next sleep
        check finds them stirred (the way a floe at rest is woken). Returns how many floes
        are still frozen."""
        return self._set_frozen(self.state.frozen.numpy().astype(bool) & ~np.asarray(mask, bool))

    def _set_frozen(self, target: np.ndarray) -> int:
        st = self.state
        if st.n:
            wp.launch(apply_frozen, dim=st.n, device=self.device, inputs=[
                wp.array(target.astype(np.int32), dtype=wp.int32, device=self.device),
                st.frozen, st.awake, st.v, st.w])
        return st.n_frozen()

    def freeze_far_field(self, centre_xy, heading_rad, half_length_m: float,
                         half_beam_m: float, behind_m: float | None,
                         beyond_m: float | None) -> None:
        """On the device, without a copy to the host (a GPU run would wait for it): frozen
        exactly the floes more than `behind_m` behind the stern along the course, or
        farther than `beyond_m` from the hull's waterline rectangle (half_length_m by
        half_beam_m about centre_xy); the others are released. None: that rule is off.
        centre_xy (2,) and heading_rad: one ship for every field; (F, 2) and (F,): each
        field's own."""
        st = self.state
        if st.n == 0:
            return
        nf = self.model.n_fields
        ships = np.column_stack([per_field(centre_xy, 2, nf, "far-field freeze: ships"),
                                 per_field(heading_rad, 1, nf, "far-field freeze: ships")])
        if self._ships is None:
            self._ships = wp.zeros(len(ships), dtype=wp.vec3d, device=self.device)
        self._ships.assign(ships)
        wp.launch(freeze_far_field, dim=st.n, device=self.device, inputs=[
            st.x, self.model.field, self._ships,
            wp.float64(half_length_m), wp.float64(half_beam_m),
            wp.float64(-1.0 if behind_m is None else behind_m),
            wp.float64(-1.0 if beyond_m is None else beyond_m),
            st.frozen, st.awake, st.v, st.w])
