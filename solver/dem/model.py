"""The floe DEM on the host side: state arrays, bodies, time step, stepping, diagnostics."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import warp as wp

from . import calibration
from .body_contact import Reactions, body_arrays
from .constants import MAX_NEIGHBOURS, SAMPLES
from .contact_law import ContactLaw
from .culling import check_sleep, classify_rates
from .energy import eval_floe_energy
from .far_field import apply_frozen, freeze_far_field
from .floe_arrays import ContactHistory, Floes, Loads, Selection, struct_from
from .forces import eval_floe_forces
from .geometry import MAX_SIDES
from .integrate import advance_mesh_body, integrate_floes
from .water import Water

# Culling thresholds: a floe is at rest below this speed (m/s) and in equilibrium when its
# net force is below this fraction of its weight.
REST_SPEED_M_S = 1e-6
REST_FORCE_FRACTION = 1e-9
# Fastest a floe or body may move for the culling margin (m/s): a few times the study's
# 1.22 m/s approach speed.
CULL_SPEED_LIMIT_M_S = 5.0

GRAVITY = calibration.GRAVITY_M_S2


class DivergenceError(RuntimeError):
    """The run blew up (NaN, runaway energy or deep interpenetration)."""


@dataclass
class ContactSettings:
    """Contact constants in SI units (see `calibration` for the formulas)."""

    model: str = "linear"                 # linear | hertz
    stiffness_from: str = "spring"        # spring | modulus
    normal_stiffness_n_m: float = 1000.0
    youngs_modulus_pa: float = 290e6
    poisson_ratio: float = 0.3
    restitution: float = 0.3
    friction_ice_ice: float = 0.1
    friction_ice_body: float = 0.1

    @classmethod
    def from_case(cls, contact: dict) -> ContactSettings:
        return cls(model=contact["model"], stiffness_from=contact["stiffness_from"],
                   normal_stiffness_n_m=contact["normal_stiffness_N_m"],
                   youngs_modulus_pa=contact["youngs_modulus_MPa"] * 1e6,
                   poisson_ratio=contact["poisson_ratio"], restitution=contact["restitution"],
                   friction_ice_ice=contact["friction_ice_ice"],
                   friction_ice_body=contact["friction_ice_hull"])


@dataclass
class WaterSettings:
    density_kg_m3: float = 997.0
    form_drag: float = 1.0
    skin_drag: float = 0.0055
    heave_drag: float = 1.0

    @classmethod
    def from_case(cls, water: dict) -> WaterSettings:
        return cls(density_kg_m3=water["density_kg_m3"], form_drag=water["form_drag"],
                   skin_drag=water["skin_drag"], heave_drag=water["heave_drag"])


def prism_inertia(mass, n_sides, radius, thickness):
    """Principal moments (Ixx, Iyy, Izz) of regular prisms about their centroid.

    Polar moment of a regular n-gon of circumradius R: m R^2 (1 + 2 cos^2(pi/n)) / 6
    (m R^2 / 2 for a circle); Ixx = Iyy = Izz / 2 + m h^2 / 12.
    """
    mass, n_sides = np.asarray(mass, float), np.asarray(n_sides)
    c = np.where(n_sides == 0, 1.0, np.cos(np.pi / np.maximum(n_sides, 1)))
    izz = mass * np.asarray(radius) ** 2 * (1.0 + 2.0 * c * c) / 6.0
    ixx = 0.5 * izz + mass * np.asarray(thickness) ** 2 / 12.0
    return np.stack([ixx, ixx, izz], axis=-1)


def yaw_quaternion(yaw):
    """(x, y, z, w) quaternions of rotations by yaw about +z."""
    yaw = np.asarray(yaw, float)
    return np.stack([np.zeros_like(yaw), np.zeros_like(yaw), np.sin(0.5 * yaw),
                     np.cos(0.5 * yaw)], axis=-1)


def contact_law(c: ContactSettings, h_min_m: float) -> ContactLaw:
    """The kernels' contact constants from the settings (h_min_m: the thinnest floe)."""
    law = ContactLaw()
    law.hertz = 1 if c.model == "hertz" else 0
    law.k_floe, law.k_body = calibration.normal_stiffnesses(
        c.model, c.stiffness_from, c.normal_stiffness_n_m, c.youngs_modulus_pa, c.poisson_ratio,
        h_min_m)
    law.kt_ratio = calibration.tangential_ratio(c.poisson_ratio)
    law.damping = calibration.damping_factor(c.model, c.restitution)
    law.mu_floe = c.friction_ice_ice
    law.mu_body = c.friction_ice_body
    return law


def default_device() -> str:
    return "cuda:0" if wp.is_cuda_available() else "cpu"


class FloeDEM:
    """Floes as 6-DOF rigid prisms with buoyancy, drag and contacts, stepped on one device.

    Positions x (m), quaternions q (x, y, z, w), velocities v (m/s) and angular velocities
    w (rad/s, world frame). Floes float at draft h rho_i / rho_w when released level.
    """

    def __init__(self, x, yaw, n_sides, radius_m, thickness_m, density_kg_m3,
                 contact: ContactSettings | None = None, water: WaterSettings | None = None,
                 device: str | None = None, dt: float | None = None, dt_safety: float = 0.1,
                 z=None):
        self.device = device or default_device()
        self.contact = contact or ContactSettings()
        self.water = water or WaterSettings()
        n = len(x)
        x = np.asarray(x, float).reshape(n, -1)
        n_sides = np.asarray(n_sides, np.int32)
        if np.any((n_sides != 0) & ((n_sides < 3) | (n_sides > MAX_SIDES))):
            raise ValueError(f"n_sides: allowed 0 (circle) or 3 to {MAX_SIDES}")
        radius = np.broadcast_to(np.asarray(radius_m, float), n).copy()
        thick = np.broadcast_to(np.asarray(thickness_m, float), n).copy()
        rho_i = np.broadcast_to(np.asarray(density_kg_m3, float), n).copy()
        c = np.where(n_sides == 0, 0.0, np.cos(np.pi / np.maximum(n_sides, 1)))
        area = np.where(n_sides == 0, np.pi * radius ** 2,
                        0.5 * n_sides * radius ** 2 * np.sin(2 * np.pi / np.maximum(n_sides, 1)))
        mass = rho_i * area * thick
        if x.shape[1] == 2:
            draft = thick * rho_i / self.water.density_kg_m3
            zc = 0.5 * thick - draft if z is None else np.asarray(z, float)
            x = np.column_stack([x, zc * np.ones(n)])
        self.n = n
        self.radius_max = float(radius.max()) if n else 0.0
        self._np = dict(mass=mass, area=area, thickness=thick, radius=radius, n_sides=n_sides,
                        inradius=np.where(n_sides == 0, radius, radius * c))
        d = self.device
        f64 = wp.float64
        self.x = wp.array(x, dtype=wp.vec3d, device=d)
        self.q = wp.array(yaw_quaternion(yaw), dtype=wp.quatd, device=d)
        self.v = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.w = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.x32 = wp.array(x.astype(np.float32), dtype=wp.vec3, device=d)
        self.mass = wp.array(mass, dtype=f64, device=d)
        self.inertia = wp.array(prism_inertia(mass, n_sides, radius, thick), dtype=wp.vec3d, device=d)
        self.n_sides = wp.array(n_sides, dtype=wp.int32, device=d)
        self.radius = wp.array(radius, dtype=f64, device=d)
        self.thickness = wp.array(thick, dtype=f64, device=d)
        self.area = wp.array(area, dtype=f64, device=d)
        self.fixed = wp.zeros(n, dtype=wp.int32, device=d)
        self.frozen = wp.zeros(n, dtype=wp.int32, device=d)   # see `freeze`
        self.awake = wp.ones(n, dtype=wp.int32, device=d)
        self._awake_old = wp.ones(n, dtype=wp.int32, device=d)
        # multirate: 1 = near a contact, on the short step (all, until the first check)
        self.fine = wp.ones(n, dtype=wp.int32, device=d)
        self.coarse_ratio = 1      # short steps per long step (1: one rate)
        self._computed = wp.ones(n, dtype=wp.int32, device=d)  # forces computed last step
        self._no_ids = wp.zeros(1, dtype=wp.int32, device=d)
        self._ids = wp.zeros(65, dtype=wp.int32, device=d)   # the listed floes: count, ids
        self._short_graphs = {}
        # CPU: the short steps run over a host-made list of the floes on them (launch cost
        # grows with the launch's size there); GPU: over all floes, in a captured graph
        self.compact_short_steps = wp.get_device(d).is_cpu
        self.cull = False          # skip floes at rest (see kernels.sleep); off by default
        self.cull_interval = 10    # steps between sleep checks (step by step)
        self._sleep_gap = 0        # the longest captured graph (one check at each end)
        self.rest_speed_m_s = REST_SPEED_M_S  # below this a floe (and the water at it) is still
        self.rest_force_fraction = REST_FORCE_FRACTION  # of its weight: in equilibrium
        self._query_margin = 0.0   # widening of the neighbour query (stale grid in graphs)
        self._in_capture = False
        self.water_velocity = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.external_force = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.force = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.torque = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.elastic_energy = wp.zeros(n, dtype=f64, device=d)
        self.dissipation_step = wp.zeros(n, dtype=f64, device=d)
        self.loss_force = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.loss_torque = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.loss_body = wp.zeros(n, dtype=f64, device=d)
        self.body_power = wp.zeros(n, dtype=f64, device=d)
        self.max_depth = wp.zeros(n, dtype=f64, device=d)
        self.n_contacts = wp.zeros(n, dtype=wp.int32, device=d)
        self.kinetic = wp.zeros(n, dtype=f64, device=d)
        self.potential = wp.zeros(n, dtype=f64, device=d)
        self._hist = [self._history(n) for _ in range(2)]
        # Hash-grid buckets: one per cell of the field's extent (cells of 2 R_max), so
        # distant cells rarely share a bucket; capped at 2048 x 2048.
        cell = 2.0 * max(self.radius_max, 1e-3)
        extent = np.ptp(x[:, :2], axis=0) if n else np.zeros(2)
        dims = np.clip(np.ceil(extent / cell) + 2, 16, 2048).astype(int)
        self.grid = wp.HashGrid(int(dims[0]), int(dims[1]), 1, device=d)
        # bodies
        self.planes: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self._upload_planes()
        self.mesh = None
        # position, velocity, angular velocity; orientation (x, y, z, w): device arrays, so
        # a captured graph sees the pose the coupled ship model writes between launches
        self.mesh_motion = wp.zeros(3, dtype=wp.vec3d, device=d)
        self.mesh_orientation = wp.array([[0.0, 0.0, 0.0, 1.0]], dtype=wp.quatd, device=d)
        self._feature_grid = wp.HashGrid(16, 16, 16, device=d)
        self._feature_points = wp.zeros(1, dtype=wp.vec3, device=d)
        self._feature_grid.build(self._feature_points, 1.0)
        self.mesh_box = wp.zeros(2, dtype=wp.vec3d, device=d)  # body-frame bounding box
        self.body_force = wp.zeros(1, dtype=wp.vec3d, device=d)
        self.body_torque = wp.zeros(1, dtype=wp.vec3d, device=d)
        # running sums for the mesh body's owner (cleared by take_mesh_load)
        self.mesh_moving = False
        self.zone_x = 0.0
        self.zone_force = wp.zeros(6, dtype=wp.vec3d, device=d)
        self.mesh_contacts = wp.zeros(1, dtype=wp.int32, device=d)
        self.mesh_wrench_sum = wp.zeros(2, dtype=wp.vec3d, device=d)
        self._mesh_from = 0
        self._law = self._contact_law()
        self.dt = float(dt) if dt is not None else self.stable_dt(dt_safety)
        self.time = 0.0
        self.steps = 0
        # energy bookkeeping, accumulated on the host at each step's end
        self.dissipated_j = 0.0
        self.body_work_j = 0.0
        self.track_energy = False

    def _history(self, n):
        d = self.device
        return dict(nb_id=wp.full((n, MAX_NEIGHBOURS), -1, dtype=wp.int32, device=d),
                    nb_xi=wp.zeros((n, MAX_NEIGHBOURS), dtype=wp.vec3d, device=d),
                    nb_up=wp.zeros((n, MAX_NEIGHBOURS), dtype=wp.int32, device=d),
                    nb_d0=wp.zeros((n, MAX_NEIGHBOURS), dtype=wp.float64, device=d),
                    bs_body=wp.full((n, SAMPLES), -1, dtype=wp.int32, device=d),
                    bs_xi=wp.zeros((n, SAMPLES), dtype=wp.vec3d, device=d),
                    ft_xi=wp.zeros(n, dtype=wp.vec3d, device=d))

    # ---- contact constants and time step
    def _contact_law(self) -> ContactLaw:
        h_min = float(self._np["thickness"].min()) if self.n else 1.0
        return contact_law(self.contact, h_min)

    def contact_stiffness(self) -> float:
        """The largest normal stiffness (N/m) a contact can have (Hertz: at 5 % of h)."""
        h_max = float(self._np["thickness"].max()) if self.n else 1.0
        return calibration.max_stiffness(self.contact.model, self._law.k_floe, self._law.k_body,
                                         self.radius_max, h_max)

    def heave_omega(self) -> np.ndarray:
        """Each floe's heave frequency sqrt(rho_w g / (rho_i h)) (rad/s)."""
        rho_i = self._np["mass"] / (self._np["area"] * self._np["thickness"])
        return calibration.heave_omega(self.water.density_kg_m3, rho_i, self._np["thickness"])

    def set_rest_speed(self, speed_m_s: float) -> None:
        """Culling thresholds from one speed: at rest below it, and in equilibrium below the
        heave spring's force at the swing a floe at that speed reaches, m omega_h v_rest
        (the slowest-heaving floe's omega_h, so no floe sleeps sooner than that)."""
        self.rest_speed_m_s = float(speed_m_s)
        omega = float(self.heave_omega().min()) if self.n else 0.0
        self.rest_force_fraction = omega * self.rest_speed_m_s / GRAVITY

    def substeps(self, interval_s: float, safety: float, multirate: bool = True) -> int:
        """Split a coupling interval into steps: an even number of long steps no longer than
        safety / omega_heave (water and buoyancy alone), each split into `coarse_ratio`
        short steps no longer than the contact step `self.dt`. Sets `dt` (the short step)
        and `coarse_ratio`; returns the short steps per interval."""
        n_fine = max(2, math.ceil(interval_s / self.dt - 1e-9))
        n_fine += n_fine % 2
        self._drop_graphs()        # the step and the rates are baked into the graphs
        if not multirate or self.n == 0:
            self.coarse_ratio, self.dt = 1, interval_s / n_fine
            return n_fine
        n_coarse = max(2, math.ceil(interval_s * float(self.heave_omega().max()) / safety - 1e-9))
        n_coarse += n_coarse % 2
        n_coarse = min(n_coarse, n_fine)   # never shorter than the contact step (a given dt stays)
        ratio = max(1, math.ceil(n_fine / n_coarse))
        self.coarse_ratio = ratio
        self.dt = interval_s / (n_coarse * ratio)
        return n_coarse * ratio

    def stable_dt(self, safety: float = 0.1) -> float:
        if self.n == 0:
            return 1e-3
        heave = float(self.heave_omega().max())
        return calibration.time_step(float(self._np["mass"].min()), self.contact_stiffness(),
                                     heave, safety)

    # ---- bodies
    def add_plane(self, point, normal, velocity=(0.0, 0.0, 0.0)) -> int:
        """A rigid half-space; floes stay on the side `normal` points to. Returns its id."""
        normal = np.asarray(normal, float)
        self.planes.append((np.asarray(point, float), normal / np.linalg.norm(normal),
                            np.asarray(velocity, float)))
        self._upload_planes()
        return len(self.planes) - 1

    def move_planes(self, dt: float) -> None:
        """Advance moving walls by their velocity (in place: the step's reactions stay)."""
        self.planes = [(p + v * dt, nrm, v) for p, nrm, v in self.planes]
        self._plane_point.assign(np.array([p for p, _, _ in self.planes]))

    def _drop_graphs(self) -> None:
        """Forget captured graphs: they hold the step, the rates and the arrays of when
        they were made."""
        self._short_graphs = {}
        self._graph_request = None

    def _upload_planes(self):
        self._drop_graphs()        # new arrays: graphs made before hold the old ones
        d = self.device
        pts = np.array([p for p, _, _ in self.planes] or [[0.0, 0.0, 0.0]])
        nrm = np.array([n for _, n, _ in self.planes] or [[0.0, 0.0, 1.0]])
        vel = np.array([v for _, _, v in self.planes] or [[0.0, 0.0, 0.0]])
        self._plane_point = wp.array(pts, dtype=wp.vec3d, device=d)
        self._plane_normal = wp.array(nrm, dtype=wp.vec3d, device=d)
        self._plane_velocity = wp.array(vel, dtype=wp.vec3d, device=d)
        self._alloc_body_wrench()

    def _alloc_body_wrench(self):
        n_bodies = len(self.planes) + (1 if getattr(self, "mesh", None) is not None else 0)
        self.body_force = wp.zeros(max(n_bodies, 1), dtype=wp.vec3d, device=self.device)
        self.body_torque = wp.zeros(max(n_bodies, 1), dtype=wp.vec3d, device=self.device)

    @property
    def mesh_body_id(self) -> int:
        return len(self.planes)

    def set_mesh(self, vertices, triangles, feature_angle_deg: float = 30.0,
                 feature_spacing_m: float | None = None) -> int:
        """A rigid body given as a closed, outward-oriented triangle mesh (body frame, m).

        Its sharp edges (dihedral angle above `feature_angle_deg`) are sampled every
        `feature_spacing_m` (a quarter of the smallest floe's inradius by default) for
        the edge-against-floe contacts that vertex queries miss. Returns the body id.
        """
        vertices = np.asarray(vertices, float)
        triangles = np.asarray(triangles, np.int32)
        if mesh_volume(vertices, triangles) < 0.0:  # inside-out: turn every face
            triangles = triangles[:, ::-1].copy()
        self._mesh_points = wp.array(vertices.astype(np.float32), dtype=wp.vec3, device=self.device)
        self._mesh_tris = wp.array(triangles.ravel(), dtype=wp.int32, device=self.device)
        self.mesh = wp.Mesh(points=self._mesh_points, indices=self._mesh_tris)
        spacing = feature_spacing_m or 0.25 * float(self._np["inradius"].min())
        feats = sharp_edge_points(vertices, triangles, feature_angle_deg, spacing)
        self._feature_points = wp.array(feats.astype(np.float32) if len(feats) else
                                        np.zeros((1, 3), np.float32) + 1e9, dtype=wp.vec3,
                                        device=self.device)
        self._feature_grid.build(self._feature_points, float(max(2 * self.radius_max, spacing)))
        self.n_features = len(feats)
        self.mesh_box = wp.array(np.array([vertices.min(0), vertices.max(0)]), dtype=wp.vec3d,
                                 device=self.device)
        self._alloc_body_wrench()
        self._drop_graphs()
        return self.mesh_body_id

    def set_mesh_pose(self, position, quat_xyzw, velocity=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0)):
        """Pose and motion of the mesh body (world frame, m, m/s, rad/s); the DEM does not
        move it: its owner (the ship model) sets it every step."""
        self.mesh_motion.assign(np.array([position, velocity, omega], float))
        self.mesh_orientation.assign(np.asarray([quat_xyzw], float))

    def take_mesh_load(self) -> dict:
        """The mesh body's load averaged over the steps since the last call (world frame:
        force N, torque N m about the mesh origin, zone forces (6, 3) N, contacts per step),
        and the sums cleared."""
        steps = self.steps - self._mesh_from
        n = max(steps, 1)
        wrench = self.mesh_wrench_sum.numpy() / n
        out = {"force": wrench[0], "torque": wrench[1], "zone_force": self.zone_force.numpy() / n,
               "contacts": float(self.mesh_contacts.numpy()[0]) / n, "steps": steps}
        self.mesh_wrench_sum.zero_()
        self.zone_force.zero_()
        self.mesh_contacts.zero_()
        self._mesh_from = self.steps
        return out

    def freeze(self, mask: np.ndarray) -> int:
        """Hold the floes of `mask` still where they are for the rest of the run: they are
        no longer stepped and nothing wakes them, while floes that reach them still meet
        them as fixed obstacles (a cut-off of the simulated domain: see
        dem.freeze_behind_stern_m and dem.freeze_beyond_hull_m), until `release`d. Returns
        how many floes are frozen in all."""
        return self._set_frozen(self.frozen.numpy().astype(bool) | np.asarray(mask, bool))

    def release(self, mask: np.ndarray) -> int:
        """Let the frozen floes of `mask` go: they stay asleep, at rest, until the next sleep
        check finds them stirred (the way a floe at rest is woken). Returns how many floes
        are still frozen."""
        return self._set_frozen(self.frozen.numpy().astype(bool) & ~np.asarray(mask, bool))

    def _set_frozen(self, target: np.ndarray) -> int:
        if self.n:
            wp.launch(apply_frozen, dim=self.n, device=self.device, inputs=[
                wp.array(target.astype(np.int32), dtype=wp.int32, device=self.device),
                self.frozen, self.awake, self.v, self.w])
        return self.n_frozen()

    def freeze_far_field(self, centre_xy, heading_rad: float, half_length_m: float,
                         half_beam_m: float, behind_m: float | None,
                         beyond_m: float | None) -> None:
        """On the device, without a copy to the host (a GPU run would wait for it): frozen
        exactly the floes more than `behind_m` behind the stern along the course, or
        farther than `beyond_m` from the hull's waterline rectangle (half_length_m by
        half_beam_m about centre_xy); the others are released. None: that rule is off."""
        if self.n == 0:
            return
        wp.launch(freeze_far_field, dim=self.n, device=self.device, inputs=[
            self.x, wp.vec2d(*map(float, centre_xy)), wp.float64(heading_rad),
            wp.float64(half_length_m), wp.float64(half_beam_m),
            wp.float64(-1.0 if behind_m is None else behind_m),
            wp.float64(-1.0 if beyond_m is None else beyond_m),
            self.frozen, self.awake, self.v, self.w])

    def n_frozen(self) -> int:
        return int(self.frozen.numpy().sum())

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
        moving = any(np.any(v) for _, _, v in self.planes)
        if moving or self.track_energy:
            return self.step(n_steps)
        graph_steps += graph_steps % 2
        m = self.coarse_ratio
        if m > 1:
            graph_steps = max(m, graph_steps - graph_steps % m)
            if graph_steps % 2:
                graph_steps *= 2
        while (self.steps % 2 or self.steps % m) and n_steps > 0:
            self._step_once()
            n_steps -= 1
        if m > 1 and self.compact_short_steps:
            return self._run_compacted(n_steps)
        if getattr(self, "_graph_request", None) != graph_steps:
            self._capture(graph_steps)
        per_graph = self._graph_len
        for _ in range(n_steps // per_graph):
            if self._grid_outside_graph:
                self.grid.build(self.x32, float(2.0 * self.radius_max))
            # a sleep check where the graph passes a multiple of cull_interval, as step by
            # step does (not every graph: a short graph's checks cost more than its steps)
            check = (self.steps + per_graph) // self.cull_interval > self.steps // self.cull_interval
            wp.capture_launch(self._graphs[check])
            self.steps += per_graph
            self.time += per_graph * self.dt
        self.step(n_steps % per_graph)

    def _run_compacted(self, n_steps: int) -> None:
        """Multirate without CUDA graphs (the CPU's way): each long step's first short step
        runs over every floe; the classification then lists the awake floes on the short
        step, and the other short steps run over that list alone, on the grid of the long
        step's start (the query widened by what a floe can travel in one long step), by
        replaying a CPU graph of them (Python's cost per launch is more than the work of a
        few dozen floes). The list is a device array, its length first, so one graph per
        parity of the long step's start serves every list."""
        m = self.coarse_ratio
        for _ in range(n_steps // m):
            self._step_once()
            ids = np.flatnonzero((self.fine.numpy() == 1) & (self.awake.numpy() == 1))
            # room for twice the list; shrunk when it falls to a quarter (every listed
            # launch runs over the whole capacity, most of its threads returning at once)
            if len(ids) + 1 > self._ids.shape[0] or 4 * (len(ids) + 1) < self._ids.shape[0] - 64:
                self._ids = wp.zeros(2 * len(ids) + 65, dtype=wp.int32, device=self.device)
                self._short_graphs = {}
            listed = np.zeros(self._ids.shape[0], np.int32)
            listed[0] = len(ids)
            listed[1:len(ids) + 1] = ids
            self._ids.assign(listed)
            parity = self.steps % 2
            if parity not in self._short_graphs:
                self._short_graphs[parity] = self._capture_short_steps(parity)
            wp.capture_launch(self._short_graphs[parity])
            for _ in range(m - 1):
                self.time += self.dt
                self.steps += 1
        self.step(n_steps % m)

    def _capture_short_steps(self, parity: int):
        """A CPU graph of a long step's m - 1 listed short steps, the first of them of
        `parity` (the contact histories alternate by the step's parity)."""
        widen = CULL_SPEED_LIMIT_M_S * self.dt * self.coarse_ratio
        capacity = self._ids.shape[0] - 1
        with wp.ScopedCapture(device=self.device) as capture:
            for s in range(self.coarse_ratio - 1):
                self.body_force.zero_()
                self.body_torque.zero_()
                self._step_launches((parity + s) % 2, True, capacity, self._ids, 1,
                                    float(2.0 * self.radius_max + widen))
        return capture.graph

    def _step_launches(self, parity: int, fine_only: bool, dim: int, id_list, use_ids: int,
                       query_radius: float) -> None:
        """Launch one step's kernels: the floes' forces, the mesh's advance, the floes'
        integration (over `id_list`, its length first, with use_ids)."""
        old, new = self._hist[parity], self._hist[1 - parity]
        dt, m = self.dt, self.coarse_ratio
        floes, loads, reactions = (struct_from(Floes, self), struct_from(Loads, self),
                                   struct_from(Reactions, self))
        bodies = body_arrays(len(self.planes), self._plane_point, self._plane_normal, self._plane_velocity,
                             self.mesh, self.mesh_motion, self.mesh_orientation, self.mesh_box,
                             self._feature_grid, self._feature_points)
        selection = struct_from(Selection, self, fine_only=1 if fine_only else 0, ids=id_list,
                                use_ids=use_ids)
        eval_floe_forces(self.device, dim, floes, self.water_velocity, self.external_force, selection,
                         self._computed, self.grid, query_radius, self._law, self._water_struct(), dt,
                         struct_from(ContactHistory, old), struct_from(ContactHistory, new), bodies, loads,
                         reactions)
        if self.mesh is not None:
            advance_mesh_body(self.device, bodies, reactions, self.mesh_wrench_sum,
                              dt if self.mesh_moving else 0.0)
        integrate_floes(self.device, dim, floes, self.x32, self.fixed, selection, m, loads, dt,
                        self.dissipation_step)

    def _capture(self, graph_steps: int) -> None:
        """Record `graph_steps` steps in a CUDA graph. Where the hash grid's rebuild cannot be
        captured, it is rebuilt before each graph launch instead, the graph is shortened so
        that nothing moving at CULL_SPEED_LIMIT_M_S travels more than R_max / 4 within it,
        and the neighbour query is widened by twice that."""
        self.grid.build(self.x32, float(2.0 * self.radius_max))  # allocate before capture
        steps0, time0 = self.steps, self.time
        for outside in (False, True):
            length = graph_steps
            if outside:
                fit = int(0.25 * self.radius_max / (CULL_SPEED_LIMIT_M_S * self.dt))
                unit = 2 * self.coarse_ratio // math.gcd(2, self.coarse_ratio)  # even, whole long steps
                length = max(unit, min(graph_steps, fit - fit % unit))
            self._grid_outside_graph = outside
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
                self.steps, self.time = steps0, time0  # capture records, it does not run
        graphs.setdefault(True, graphs[False])
        self._graphs, self._graph_len, self._graph_request = graphs, length, graph_steps
        self._query_margin = 0.0  # the widened query is baked into the graph only

    def _step_once(self, sleep_check: bool | None = None, fine_only: bool | None = None):
        dt = self.dt
        m = self.coarse_ratio
        if fine_only is None:
            fine_only = self.steps % m != 0
        if sleep_check is None:   # step by step: every cull_interval steps, on a long step's start
            if m > 1:   # on a long step's start, every cull_interval steps or so
                self._sleep_gap = max(self._sleep_gap, m)
                every = max(1, self.cull_interval // m)
                sleep_check = self.cull and not fine_only and (self.steps // m) % every == every - 1
            else:
                sleep_check = self.cull and (self.steps + 1) % self.cull_interval == 0
        if self.n and not self._capturing_outside():
            self.grid.build(self.x32, float(2.0 * self.radius_max))
        if m > 1 and not fine_only:
            margin = 2.0 * CULL_SPEED_LIMIT_M_S * dt * m  # both sides moving, one long step
            classify_rates(self.device, self.n, struct_from(Floes, self), struct_from(Loads, self), self.grid,
                           float(2.0 * self.radius_max + margin + self._query_margin), margin,
                           body_arrays(len(self.planes), self._plane_point, self._plane_normal,
                                       self._plane_velocity, self.mesh, self.mesh_motion,
                                       self.mesh_orientation, self.mesh_box, self._feature_grid,
                                       self._feature_points), self.awake, self.fine)
        self.body_force.zero_()
        self.body_torque.zero_()
        self._step_launches(self.steps % 2, fine_only, self.n, self._no_ids, 0,
                            float(2.0 * self.radius_max + self._query_margin))
        if sleep_check:
            self._update_sleep()
        if self.track_energy:
            self.dissipated_j += float(self.dissipation_step.numpy().sum())
            self.body_work_j += float(self.body_power.numpy().sum()) * dt
        if any(np.any(v) for _, _, v in self.planes):
            self.move_planes(dt)
        self.time += dt
        self.steps += 1

    def _capturing_outside(self) -> bool:
        return bool(getattr(self, "_grid_outside_graph", False)) and self._in_capture

    def cull_margin_m(self) -> float:
        """How far anything can move between two sleep checks (at CULL_SPEED_LIMIT_M_S):
        at most a graph's length plus the step-by-step interval, where the two mix."""
        return CULL_SPEED_LIMIT_M_S * self.dt * (self.cull_interval + self._sleep_gap)

    def _update_sleep(self):
        wp.copy(self._awake_old, self.awake)
        margin = self.cull_margin_m()
        check_sleep(self.device, self.n, struct_from(Floes, self), struct_from(Loads, self),
                    self.water_velocity, self._awake_old, self.frozen, self.grid,
                    float(2.0 * self.radius_max + margin), margin, self.rest_speed_m_s,
                    self.rest_force_fraction, GRAVITY,
                    body_arrays(len(self.planes), self._plane_point, self._plane_normal,
                                self._plane_velocity, self.mesh, self.mesh_motion, self.mesh_orientation,
                                self.mesh_box, self._feature_grid, self._feature_points), self.awake)

    def _water_struct(self) -> Water:
        s = Water()
        s.rho = self.water.density_kg_m3
        s.g = GRAVITY
        s.c_form = self.water.form_drag
        s.c_skin = self.water.skin_drag
        s.c_vert = self.water.heave_drag
        return s

    # ---- read-out
    def energies(self) -> dict[str, float]:
        eval_floe_energy(self.device, self.n, struct_from(Floes, self), self._water_struct(), self.kinetic,
                         self.potential)
        return {"kinetic_j": float(self.kinetic.numpy().sum()),
                "potential_j": float(self.potential.numpy().sum()),
                "elastic_j": float(self.elastic_energy.numpy().sum()),
                "dissipated_j": self.dissipated_j, "body_work_j": self.body_work_j}

    def state(self) -> dict[str, np.ndarray]:
        return {"x": self.x.numpy(), "q": self.q.numpy(), "v": self.v.numpy(),
                "w": self.w.numpy()}

    def check(self, max_depth_fraction: float = 1.0, speed_limit_m_s: float = 10.0) -> None:
        """Stop with a clear message on NaN, runaway energy (a floe point faster than
        `speed_limit_m_s`, ten times the study's ship speeds) or deep interpenetration."""
        x, v, w = self.x.numpy(), self.v.numpy(), self.w.numpy()
        bad = np.flatnonzero(~np.isfinite(x).all(1) | ~np.isfinite(v).all(1))
        if len(bad):
            raise DivergenceError(f"floe {bad[0]}: position or velocity is not finite at "
                                  f"t = {self.time:.6g} s (time step {self.dt:.3g} s)")
        speed = np.linalg.norm(v, axis=1) + np.linalg.norm(w, axis=1) * self._np["radius"]
        if self.n and speed.max() > speed_limit_m_s:
            k = int(np.argmax(speed))
            raise DivergenceError(f"floe {k}: runaway energy, moving at {speed[k]:.3g} m/s at "
                                  f"t = {self.time:.6g} s (time step {self.dt:.3g} s); "
                                  "reduce the time step")
        # Overlap against the floe's width (twice its inradius): a soft spring at ship speed
        # (the study's 1000 N/m on a 0.4 m floe at 1.22 m/s) overlaps deeply, v sqrt(m/K)
        # = 10 cm and more when floes are jammed ahead of the hull, which is the law; an
        # overlap as deep as the floe is wide means it is passing through.
        size = 2.0 * self._np["inradius"]
        depth = self.max_depth.numpy() / size
        worst = int(np.argmax(depth)) if self.n else 0
        if self.n and depth[worst] > max_depth_fraction:
            raise DivergenceError(f"floe {worst}: interpenetration {depth[worst]:.0%} of its "
                                  f"width at t = {self.time:.6g} s (time step "
                                  f"{self.dt:.3g} s); reduce the time step")


def sharp_edge_points(vertices: np.ndarray, triangles: np.ndarray, angle_deg: float,
                      spacing: float) -> np.ndarray:
    """Points every `spacing` along mesh edges whose faces meet at more than `angle_deg`."""
    v = vertices[triangles]
    normals = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    normals /= np.where(length > 0, length, 1.0)            # degenerate faces: zero normal
    edges: dict[tuple[int, int], list[int]] = {}
    for t, tri in enumerate(triangles):
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            edges.setdefault((min(a, b), max(a, b)), []).append(t)
    cos_limit = math.cos(math.radians(angle_deg))
    points = []
    for (a, b), faces in edges.items():
        if len(faces) == 2 and np.dot(normals[faces[0]], normals[faces[1]]) > cos_limit:
            continue
        pa, pb = vertices[a], vertices[b]
        k = max(int(math.ceil(np.linalg.norm(pb - pa) / spacing)), 1)
        for s in np.linspace(0.0, 1.0, k + 1):
            points.append(pa + s * (pb - pa))
    if not points:
        return np.zeros((0, 3))
    return np.unique(np.round(np.array(points), 12), axis=0)


def mesh_volume(vertices: np.ndarray, triangles: np.ndarray) -> float:
    """Signed volume of a closed triangle mesh (positive when its faces point outward)."""
    v = vertices[triangles]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)
