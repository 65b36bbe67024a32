"""The flow at the floes, on the DEM's device: hull panels plus the slipstream.

Every `flow.update_interval_s` the owner calls `update` with the ship's pose and motion
and the propeller's thrust and advance speed; one kernel sets each floe's water velocity
(earth frame) from the panel sources (body frame, rotated by the heading) and the jet.
Floes farther than `cutoff_m` from midship get still water: the hull's disturbance decays
as a dipole, r^-3 (below 0.1 % of the speed beyond 1.5 Lpp). With `free_surface`, the same
update sets each floe's water surface (solver.flow.surface).
"""

from __future__ import annotations

import numpy as np
import warp as wp

from ..dem.bodies import per_field
from ..dem.constants import KERNEL_OPTIONS, choose_atomics
from .jet import far_wake
from .panels import HullPanels, PanelTree
from .surface import SurfaceModel
from .treecode import TreeArrays, set_strengths, tree_arrays, tree_velocity

wp.set_module_options(KERNEL_OPTIONS)


@wp.kernel
def floe_flow(x: wp.array(dtype=wp.vec3d), field: wp.array(dtype=wp.int32), tree: TreeArrays,
              ship_x: wp.array(dtype=wp.vec3d), ship_jet: wp.array(dtype=wp.vec3d),
              cutoff: wp.float64, prop_at: wp.vec3d, radius: wp.float64, spreading: wp.float64,
              frozen: wp.array(dtype=wp.int32), water_velocity: wp.array(dtype=wp.vec3d)):
    """Each floe's water velocity (m/s, earth frame) from its field's ship: at ship_x (m),
    ship_jet its heading, the jet's far-wake speed dv (m/s) and radius r_inf (m). A floe
    `frozen` (1) keeps its old one."""
    i = wp.tid()
    if frozen[i] == 1:
        return
    zero = wp.float64(0.0)
    f = field[i]
    heading = ship_jet[f][0]
    dv = ship_jet[f][1]
    r_inf = ship_jet[f][2]
    rel = x[i] - ship_x[f]
    c = wp.cos(heading)
    s = wp.sin(heading)
    # body frame (x forward, y to port), z measured from the waterline
    p = wp.vec3d(c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1], rel[2])
    vel = wp.vec3d(zero, zero, zero)
    if wp.length(wp.vec3d(p[0], p[1], zero)) < cutoff:
        # the hull's sources and their images, by the stackless tree walk of PanelTree
        vel = tree_velocity(tree, p, p, zero, f)
        if dv > zero:
            xb = prop_at[0] - p[0]                     # behind the disk
            if xb > -wp.float64(4.0) * radius:
                rr2 = (p[1] - prop_at[1]) * (p[1] - prop_at[1]) + (p[2] - prop_at[2]) * (p[2] - prop_at[2])
                b = r_inf + spreading * wp.max(xb, zero)
                axial = (wp.float64(0.5) * dv * (wp.float64(1.0) + xb / wp.sqrt(xb * xb + radius * radius))
                         * (r_inf / b))
                vel = vel - wp.vec3d(axial * wp.exp(-rr2 / (wp.float64(2.0) * b * b)), zero, zero)
    # back to the earth frame
    water_velocity[i] = wp.vec3d(c * vel[0] - s * vel[1], s * vel[0] + c * vel[1], vel[2])


class FlowModel:
    """The flow at the floes of `floes` (a DEM state: its n, device and positions x are
    read, its water_velocity written). `free_surface`: also the double-body water surface
    at each floe (needs the hull flow; `floe_radius_m`, the floes' circumradii, sets the
    slope's stencil, and the state's water_surface is written: solver.flow.surface)."""

    def __init__(self, floes, body_vertices, body_triangles, flow_cfg: dict, propeller_at_m,
                 propeller_radius_m: float, rho: float, lpp_m: float, free_surface: bool = False,
                 floe_radius_m=None, g_m_s2: float | None = None, field=None, n_fields: int = 1):
        choose_atomics()
        self.floes = floes
        # `field` (device int32 array, one index a floe, below n_fields; None: every floe in
        # field 0): the ice fields of a batched DEM, each with a ship of its own (`update`
        # takes one row a field)
        self.field = field
        self.n_fields = n_fields
        if field is None and n_fields != 1:
            raise ValueError(f"flow: {n_fields} fields need each floe's `field`")
        if field is not None and field.shape[0] and int(field.numpy().max()) >= n_fields:
            raise ValueError(f"flow: a floe's field is beyond n_fields ({n_fields})")
        self._ships = {}    # the update's device rows of the ships, kept (allocated once)
        self.cfg = flow_cfg
        self.panels = HullPanels(body_vertices, body_triangles) if flow_cfg["hull_flow"] else None
        self.tree = (PanelTree(self.panels.centres, cores_m=self.panels.cores_m)
                     if self.panels is not None else None)
        self.n_nodes = len(self.tree.start) if self.tree is not None else 0
        self.arrays = tree_arrays(self.tree, self.n_nodes, floes.device, self.n_fields)
        self.prop_at = np.asarray(propeller_at_m, float)
        self.radius = propeller_radius_m
        self.rho = rho
        self.cutoff = 1.5 * lpp_m
        self._none_frozen = None
        self.surface = None
        if free_surface:
            if self.tree is None:
                raise ValueError("free_surface needs the hull flow (flow.hull_flow)")
            self.surface = SurfaceModel(floes, self.arrays, body_vertices, floe_radius_m, self.cutoff,
                                        g_m_s2)

    def update(self, position, heading, u, v, r, thrust_n, advance_speed_m_s, frozen=None) -> None:
        """The water at the floes for the ship's pose and motion: position (3,) m, heading
        rad, u, v m/s, r rad/s, the propeller's thrust N and advance speed m/s; or one row
        a field of each (position (F, 3)). `frozen` (int32 device array, 1: skip): floes
        whose water is not read before the next update (held still by the far-field freeze
        until then: the owner freezes them on the same cadence, before this); their old
        values stay. None: every floe."""
        n, d = self.floes.n, self.floes.device
        if n == 0:
            return
        if frozen is None:
            if self._none_frozen is None or self._none_frozen.shape[0] != n:
                self._none_frozen = wp.zeros(n, dtype=wp.int32, device=d)
            frozen = self._none_frozen
        if self.field is None or self.field.shape[0] != n:
            if self.n_fields > 1:
                raise ValueError(f"flow update: {n} floes, but `field` has {self.field.shape[0]}")
            self.field = wp.zeros(n, dtype=wp.int32, device=d)
        ships = ship_rows(self.n_fields, position=position, heading=heading, u=u, v=v, r=r,
                          thrust=thrust_n, advance=advance_speed_m_s)
        if self.tree is not None:
            set_strengths(self.arrays, self.tree,
                          [self.panels.strengths(s["u"], s["v"], s["r"]) for s in ships])
        jets = [far_wake(s["thrust"], s["advance"], self.radius, self.rho) if self.cfg["slipstream"]
                else (0.0, self.radius) for s in ships]
        ship_x = self._ship_rows("x", wp.vec3d, [s["position"] for s in ships])
        ship_jet = self._ship_rows("jet", wp.vec3d,
                                   [(s["heading"], dv, r_inf) for s, (dv, r_inf) in zip(ships, jets)])
        wp.launch(floe_flow, dim=n, device=d, inputs=[
            self.floes.x, self.field, self.arrays, ship_x, ship_jet, wp.float64(self.cutoff),
            wp.vec3d(*map(float, self.prop_at)), wp.float64(self.radius),
            wp.float64(self.cfg["jet_spreading_rate"]), frozen, self.floes.water_velocity])
        if self.surface is not None:
            self.surface.update(ship_x, self._ship_rows("motion", wp.vec4d, [
                (s["heading"], s["u"], s["v"], s["r"]) for s in ships]), self.field, frozen)

    def _ship_rows(self, name: str, dtype, rows) -> wp.array:
        """The device array `name` of one row a field, set to `rows` (made at first use)."""
        if name not in self._ships:
            self._ships[name] = wp.zeros(self.n_fields, dtype=dtype, device=self.floes.device)
        self._ships[name].assign(np.asarray(rows, float))
        return self._ships[name]


def ship_rows(n_fields: int, **values) -> list[dict]:
    """One dict of the ship's values a field, from scalars (every field the same ship; a
    position of 3) or from one value a field (dem.bodies.per_field spreads them)."""
    rows = {k: per_field(v, 3 if k == "position" else 1, n_fields, f"flow update: {k}")
            for k, v in values.items()}
    return [{k: (rows[k][f] if k == "position" else float(rows[k][f, 0])) for k in rows}
            for f in range(n_fields)]
