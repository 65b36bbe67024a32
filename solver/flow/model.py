"""The flow at the floes, on the DEM's device: hull panels plus the slipstream.

Every `flow.update_interval_s` the owner calls `update` with the ship's pose and motion
and the propeller's thrust and advance speed; one kernel sets each floe's water velocity
(earth frame) from the panel sources (body frame, rotated by the heading) and the jet.
Floes farther than `cutoff_m` from midship get still water: the hull's disturbance decays
as a dipole, r^-3 (below 0.1 % of the speed beyond 1.5 Lpp).
"""

from __future__ import annotations

import numpy as np
import warp as wp

from ..dem.constants import KERNEL_OPTIONS
from .jet import far_wake
from .panels import HullPanels, PanelTree

wp.set_module_options(KERNEL_OPTIONS)

# Treecode opening criterion: a node is expanded where its size is below this fraction of
# the distance (velocity error below 0.6 % of the ship's speed at floe depth, tests/flow/test_flow.py).
OPENING = 0.4


@wp.func
def multipole(r: wp.vec3d, q: wp.float64, dip: wp.vec3d, sec: wp.mat33d) -> wp.vec3d:
    """A node's field at offset r from its centroid, to the quadrupole term
    (solver.flow.panels.multipole_velocity)."""
    rr = wp.length(r)
    r3 = rr * rr * rr
    r5 = r3 * rr * rr
    mr = sec * r
    tr = sec[0, 0] + sec[1, 1] + sec[2, 2]
    v = (r * (q / r3) - (dip / r3 - r * (wp.float64(3.0) * wp.dot(dip, r) / r5))
         - (mr * wp.float64(2.0) + r * tr) * (wp.float64(1.5) / r5)
         + r * (wp.float64(7.5) * wp.dot(r, mr) / (r5 * rr * rr)))
    return v / wp.float64(4.0 * 3.141592653589793)


@wp.kernel
def floe_flow(x: wp.array(dtype=wp.vec3d), points: wp.array(dtype=wp.vec3d),
              strengths: wp.array(dtype=wp.float64), cores: wp.array(dtype=wp.float64),
              core_max: wp.float64, n_nodes: int,
              node_centre: wp.array(dtype=wp.vec3d), node_size: wp.array(dtype=wp.float64),
              node_start: wp.array(dtype=wp.int32), node_end: wp.array(dtype=wp.int32),
              node_skip: wp.array(dtype=wp.int32), node_leaf: wp.array(dtype=wp.int32),
              node_q: wp.array(dtype=wp.float64), node_dip: wp.array(dtype=wp.vec3d),
              node_sec: wp.array(dtype=wp.mat33d), opening: wp.float64,
              ship_x: wp.vec3d, heading: wp.float64, cutoff: wp.float64,
              prop_at: wp.vec3d, dv: wp.float64, radius: wp.float64, r_inf: wp.float64,
              spreading: wp.float64, water_velocity: wp.array(dtype=wp.vec3d)):
    i = wp.tid()
    zero = wp.float64(0.0)
    rel = x[i] - ship_x
    c = wp.cos(heading)
    s = wp.sin(heading)
    # body frame (x forward, y to port), z measured from the waterline
    p = wp.vec3d(c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1], rel[2])
    vel = wp.vec3d(zero, zero, zero)
    if wp.length(wp.vec3d(p[0], p[1], zero)) < cutoff:
        # the hull's sources and their images, by the stackless tree walk of PanelTree
        k = int(0)
        while k < n_nodes:
            r = p - node_centre[k]
            if wp.length(r) * opening > wp.max(node_size[k], core_max):
                vel = vel + multipole(r, node_q[k], node_dip[k], node_sec[k])
                k = node_skip[k]
            elif node_leaf[k] == 1:
                for j in range(node_start[k], node_end[k]):
                    d = p - points[j]
                    rj = wp.max(wp.length(d), cores[j])   # a ball source (panels.py)
                    if rj > wp.float64(1e-9):
                        vel = vel + d * (strengths[j] / (wp.float64(4.0 * 3.141592653589793) * rj * rj * rj))
                k = node_skip[k]
            else:
                k = k + 1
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
    read, its water_velocity written)."""

    def __init__(self, floes, body_vertices, body_triangles, flow_cfg: dict, propeller_at_m,
                 propeller_radius_m: float, rho: float, lpp_m: float):
        self.floes = floes
        self.cfg = flow_cfg
        self.panels = HullPanels(body_vertices, body_triangles) if flow_cfg["hull_flow"] else None
        d = floes.device
        self.tree = (PanelTree(self.panels.centres, cores_m=self.panels.cores_m)
                     if self.panels is not None else None)
        self.n_nodes = len(self.tree.start) if self.tree is not None else 0
        tree = self.tree or PanelTree(np.zeros((1, 3)))
        self._points = wp.array(tree.points, dtype=wp.vec3d, device=d)
        self._strengths = wp.zeros(len(tree.points), dtype=wp.float64, device=d)
        self._cores = wp.array(tree.cores_m, dtype=wp.float64, device=d)
        self._core_max = tree.core_max_m
        self._node = dict(
            centre=wp.array(tree.centre, dtype=wp.vec3d, device=d),
            size=wp.array(tree.size, dtype=wp.float64, device=d),
            start=wp.array(tree.start, dtype=wp.int32, device=d),
            end=wp.array(tree.end, dtype=wp.int32, device=d),
            skip=wp.array(tree.skip, dtype=wp.int32, device=d),
            leaf=wp.array(tree.leaf.astype(np.int32), dtype=wp.int32, device=d))
        n = len(tree.start)
        self._q = wp.zeros(n, dtype=wp.float64, device=d)
        self._dip = wp.zeros(n, dtype=wp.vec3d, device=d)
        self._sec = wp.zeros(n, dtype=wp.mat33d, device=d)
        self.prop_at = np.asarray(propeller_at_m, float)
        self.radius = propeller_radius_m
        self.rho = rho
        self.cutoff = 1.5 * lpp_m

    def update(self, position, heading: float, u: float, v: float, r: float,
               thrust_n: float, advance_speed_m_s: float) -> None:
        if self.floes.n == 0:
            return
        if self.tree is not None:
            sigma = self.panels.strengths(u, v, r)
            q, dip, sec = self.tree.moments(sigma)
            self._strengths.assign(self.tree.sorted_strengths(sigma))
            self._q.assign(q)
            self._dip.assign(dip)
            self._sec.assign(sec)
        dv, r_inf = (far_wake(thrust_n, advance_speed_m_s, self.radius, self.rho)
                     if self.cfg["slipstream"] else (0.0, self.radius))
        wp.launch(floe_flow, dim=self.floes.n, device=self.floes.device, inputs=[
            self.floes.x, self._points, self._strengths, self._cores, wp.float64(self._core_max),
            self.n_nodes, self._node["centre"],
            self._node["size"], self._node["start"], self._node["end"], self._node["skip"],
            self._node["leaf"], self._q, self._dip, self._sec, wp.float64(OPENING),
            wp.vec3d(*map(float, position)), wp.float64(heading), wp.float64(self.cutoff),
            wp.vec3d(*map(float, self.prop_at)), wp.float64(dv), wp.float64(self.radius),
            wp.float64(r_inf), wp.float64(self.cfg["jet_spreading_rate"]),
            self.floes.water_velocity])
