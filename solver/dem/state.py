"""What a floe DEM run changes: the floes' motion, flags, loads and contact histories, the
clock and the energy books (Newton's `State`)."""

from __future__ import annotations

import numpy as np
import warp as wp

from .constants import MAX_NEIGHBOURS, SAMPLES
from .floe_arrays import ContactHistory, Floes, Loads, struct_from


def yaw_quaternion(yaw):
    """(x, y, z, w) quaternions of rotations by yaw about +z."""
    yaw = np.asarray(yaw, float)
    return np.stack([np.zeros_like(yaw), np.zeros_like(yaw), np.sin(0.5 * yaw),
                     np.cos(0.5 * yaw)], axis=-1)


def contact_history(n: int, device: str) -> dict[str, wp.array]:
    """One buffer of the contact histories (the steps alternate two): per floe, its
    neighbours' ids, tangential springs, contact directions (in the plane or vertical) and
    start depths; its body samples' bodies and springs; its sharp-edge contact's spring; its
    edge-edge contact's floe edge and spring."""
    return dict(nb_id=wp.full((n, MAX_NEIGHBOURS), -1, dtype=wp.int32, device=device),
                nb_xi=wp.zeros((n, MAX_NEIGHBOURS), dtype=wp.vec3d, device=device),
                nb_up=wp.zeros((n, MAX_NEIGHBOURS), dtype=wp.int32, device=device),
                nb_d0=wp.zeros((n, MAX_NEIGHBOURS), dtype=wp.float64, device=device),
                bs_body=wp.full((n, SAMPLES), -1, dtype=wp.int32, device=device),
                bs_xi=wp.zeros((n, SAMPLES), dtype=wp.vec3d, device=device),
                ft_xi=wp.zeros(n, dtype=wp.vec3d, device=device),
                ed_edge=wp.full(n, -1, dtype=wp.int32, device=device),
                ed_xi=wp.zeros(n, dtype=wp.vec3d, device=device))


class FloeState:
    """The floes of `model` at x_m ((n, 2) or (n, 3), m; with two columns they float level
    at their draft, or at centroid height z_m) and yaw_rad, at rest; those of the mask
    `fixed` held still.

    Positions x (m, and x32 their float32 copy for the hash grid), quaternions q (x, y, z,
    w), velocities v (m/s), angular velocities w (rad/s, world frame); flags per floe (1 =
    yes): fixed (held by the caller), frozen (held in the far field), awake (stepped), fine
    (on the short step), computed (forces computed last step); the water velocity at each
    floe (m/s, set by the flow model), its water surface plane (zeta m and its slope
    d zeta/dx, d zeta/dy, earth frame; set by the flow model where water.free_surface is
    double_body, else zero) and an external force (N); each step's outputs
    (force N, torque N m, elastic energy J, dissipation J, the loss forces, the body power W,
    the deepest overlap m, the contact count); time (s) and steps; dissipated_j and
    body_work_j, accumulated where the stepper tracks energy.
    """

    def __init__(self, model, x_m, yaw_rad, z_m=None, fixed=None):
        self.device = d = model.device
        self.n = n = model.n
        x = np.asarray(x_m, float).reshape(n, -1)
        if x.shape[1] == 2:
            zc = model.floating_z() if z_m is None else np.asarray(z_m, float)
            x = np.column_stack([x, zc * np.ones(n)])
        f64 = wp.float64
        self.x = wp.array(x, dtype=wp.vec3d, device=d)
        self.q = wp.array(yaw_quaternion(yaw_rad), dtype=wp.quatd, device=d)
        self.v = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.w = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.x32 = wp.array(x.astype(np.float32), dtype=wp.vec3, device=d)
        self.fixed = (wp.zeros(n, dtype=wp.int32, device=d) if fixed is None else
                      wp.array(np.asarray(fixed, np.int32), dtype=wp.int32, device=d))
        self.frozen = wp.zeros(n, dtype=wp.int32, device=d)
        self.awake = wp.ones(n, dtype=wp.int32, device=d)
        self.fine = wp.ones(n, dtype=wp.int32, device=d)   # all, until the first classification
        self.computed = wp.ones(n, dtype=wp.int32, device=d)
        self.water_velocity = wp.zeros(n, dtype=wp.vec3d, device=d)
        self.water_surface = wp.zeros(n, dtype=wp.vec3d, device=d)   # zeta m, d zeta/dx, d zeta/dy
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
        self.history = [contact_history(n, d) for _ in range(2)]
        self.time = 0.0
        self.steps = 0
        self.dissipated_j = 0.0
        self.body_work_j = 0.0

    def kernel_views(self, model) -> tuple[Floes, Loads, list[ContactHistory]]:
        """The floes (with `model`'s static arrays), their loads and the two contact
        histories as the kernels take them (see floe_arrays): the arrays themselves, so one
        view serves the whole run."""
        floes = struct_from(Floes, None, x=self.x, q=self.q, v=self.v, w=self.w, mass=model.mass,
                            heave_added_mass=model.heave_added_mass, inertia=model.inertia,
                            n_sides=model.n_sides, radius=model.radius, thickness=model.thickness,
                            area=model.area, field=model.field)
        return (floes, struct_from(Loads, self),
                [struct_from(ContactHistory, h) for h in self.history])

    def arrays(self) -> dict[str, np.ndarray]:
        """Host copies of x, q, v and w."""
        return {"x": self.x.numpy(), "q": self.q.numpy(), "v": self.v.numpy(),
                "w": self.w.numpy()}

    def n_frozen(self) -> int:
        return int(self.frozen.numpy().sum())
