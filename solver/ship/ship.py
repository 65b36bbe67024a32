"""The ship as a rigid body: MMG surge, sway and yaw; heave and pitch on hydrostatic springs.

Frames (docs/data-format.md): earth x along the approach, y to port, z up; body x forward,
y to port, z up, origin at midship on the design waterline. The MMG model (solver.ship.mmg)
works in its own axes (y to starboard, yaw to starboard); this class converts at its edge.

In-plane motion: the MMG equations with external (ice) forces X_E = F_x, Y_E = -F_y,
N_E = -M_z added. Vertical motion, decoupled linear oscillators about the rest flotation:

    (m + A_33) zeta''  + B_33 zeta'  + rho g A_WP zeta       = F_z
    (I_yy + A_55) theta'' + B_55 theta' + rho g V GM_L theta = M_theta

zeta the heave of the centre of flotation (up), theta the pitch (bow down, i.e. positive
about body +y), M_theta the external moment about the transverse axis through the centre
of flotation; with `ship.hull_pressure: double_body`, F_z and M_theta also hold the steady
double-body lift and trim moment of the hull's own motion (solver.flow.hull_pressure), the
hydrodynamic sinkage and trim. Added masses by strip theory with the semicircle value per unit length,
a_33(x) = rho pi b(x)^2 / 8 ~ rho pi B b(x) / 8 (b the local waterline breadth), so
A_33 = rho pi B A_WP / 8 and A_55 = rho pi B I_L / 8; damping B = 2 zeta_d sqrt(C (m + A))
with the damping ratio zeta_d of the case (an assumption: radiation damping of a full hull
at these frequencies is of order 0.1-0.3 of critical). Roll is restrained (held level):
with the study's KG the transverse GM is near zero (see solver.ship.hull), and the study's
turning runs do not report roll.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..constants import GRAVITY_M_S2
from . import kernels
from .hydrostatics import Hydrostatics
from .mmg import MMGShip, loads

STATE = ("x0", "y0", "heading", "u", "v", "r", "heave", "heave_rate", "pitch", "pitch_rate")


@dataclass
class ShipState:
    """Earth position (m), heading (rad, CCW), body velocities u (fwd), v (port) (m/s),
    yaw rate r (rad/s, CCW), heave of the centre of flotation (m, up), pitch (rad, bow down)."""

    x0: float = 0.0
    y0: float = 0.0
    heading: float = 0.0
    u: float = 0.0
    v: float = 0.0
    r: float = 0.0
    heave: float = 0.0
    heave_rate: float = 0.0
    pitch: float = 0.0
    pitch_rate: float = 0.0

    def array(self) -> np.ndarray:
        return np.array(dataclasses.astuple(self), float)

    @classmethod
    def from_array(cls, a) -> ShipState:
        return cls(*map(float, a))


@dataclass
class Ship:
    mmg: MMGShip
    hydro: Hydrostatics
    lpp_m: float
    mass_kg: float
    pitch_inertia_kg_m2: float
    rps: float
    vertical_damping_ratio: float = 0.2
    rho_kg_m3: float = 997.0
    vertical_free: bool = True
    kg_m: float = 0.441
    mesh: tuple[np.ndarray, np.ndarray] | None = None   # body frame (midship, waterline)
    # the double-body lift and trim moment about midship on the waterline, as the quadratic
    # forms vertical_n and trim_n_m of (u, v, r) (and .loads(u, v, r) -> (F_z, M_y)):
    # solver.flow.hull_pressure.HullPressure; None: hydrostatics only. Set before the first
    # step: the kernel's `stepper` takes it, and the constants, then.
    hull_pressure: object | None = None

    # --- vertical constants
    @property
    def x_flotation_m(self) -> float:
        """Centre of flotation, body frame (ahead of midship)."""
        return self.hydro.centre_of_flotation_x_m - 0.5 * self.lpp_m

    def vertical_constants(self):
        rho, h, beam = self.rho_kg_m3, self.hydro, self.mmg.beam_m
        a33 = rho * math.pi * beam * h.waterplane_area_m2 / 8.0
        a55 = rho * math.pi * beam * h.waterplane_inertia_longitudinal_m4 / 8.0
        c33 = rho * GRAVITY_M_S2 * h.waterplane_area_m2
        kg = self.kg_m
        c55 = rho * GRAVITY_M_S2 * h.volume_m3 * h.gm_longitudinal_m(kg)
        m33, m55 = self.mass_kg + a33, self.pitch_inertia_kg_m2 + a55
        b33 = 2.0 * self.vertical_damping_ratio * math.sqrt(c33 * m33)
        b55 = 2.0 * self.vertical_damping_ratio * math.sqrt(c55 * m55)
        return m33, b33, c33, m55, b55, c55

    # --- loads and motion: solver.ship.kernels (the one implementation; RK4 on the CPU,
    # every ship of a batch in one launch)
    def loads(self, s, rudder_deg, rps: float | None = None) -> dict:
        """MMG loads at the state (a ShipState or state array), or at each of an array of
        states, in body axes (y to port, moments CCW)."""
        a = s.array() if isinstance(s, ShipState) else np.asarray(s, float)
        n = self.rps if rps is None else rps
        f = loads(self.mmg, a[..., 3], -a[..., 4], -a[..., 5], np.radians(rudder_deg), n)
        return {
            "thrust": f["thrust"], "torque": f["torque"], "advance_speed": f["u_p"],
            "rudder_force_x": f["x_r"], "rudder_force_y": -f["y_r"], "rudder_force_z": 0.0 * f["x_r"],
            "rudder_normal_force": f["f_n"],
            "surge_force": f["x_h"] + f["x_p"] + f["x_r"],
            "sway_force": -(f["y_h"] + f["y_r"]), "yaw_moment": -(f["n_h"] + f["n_r"]),
        }

    def __post_init__(self):
        self.vertical_constants_cached = self.vertical_constants()

    @cached_property
    def stepper(self) -> kernels.ShipStepper:
        """The RK4 kernel's host side for this ship (made at first use)."""
        hp = self.hull_pressure
        vertical = kernels.vertical_struct(
            self.vertical_free, self.vertical_constants_cached, self.x_flotation_m,
            hp.vertical_n if hp is not None else None, hp.trim_n_m if hp is not None else None)
        return kernels.ShipStepper(self.mmg.hull, vertical)

    def settle(self, s: np.ndarray) -> np.ndarray:
        """The state with heave and pitch at rest under the hull pressure of its motion (the
        steady sinkage and trim of a prescribed approach); unchanged without hull pressure."""
        if self.hull_pressure is None or not self.vertical_free:
            return s
        st = ShipState.from_array(s)
        fz, my = self.hull_pressure.loads(st.u, st.v, st.r)
        _, _, c33, _, _, c55 = self.vertical_constants_cached
        out = np.array(s, float)
        out[6], out[8] = fz / c33, (my + self.x_flotation_m * fz) / c55
        out[7] = out[9] = 0.0
        return out

    def step(self, s: np.ndarray, dt: float, rudder_deg, external, rps=None) -> np.ndarray:
        """One RK4 step of the state (10,), or of each of the states (ships, 10), with the
        rudder (deg; one, or one a ship) and the external loads (F_x, F_y, F_z, M_x, M_y,
        M_z; body axes, moments about midship on the waterline; (6,) or (ships, 6)) held
        over it."""
        s = np.asarray(s, float)
        n = self.rps if rps is None else rps
        new = self.stepper.step(np.atleast_2d(s), dt, np.radians(rudder_deg), n, external)
        return new.reshape(s.shape)

    # --- pose of the hull mesh
    def midship_heave_m(self, s: ShipState) -> float:
        """Rise of the midship point: the flotation centre's heave less the pitch lever."""
        return s.heave + s.pitch * self.x_flotation_m

    def pose(self, s: ShipState):
        """(position, quaternion xyzw) of the body frame in the earth frame: yaw about z,
        then pitch (bow down) about the body's y axis."""
        cy, sy = math.cos(0.5 * s.heading), math.sin(0.5 * s.heading)
        cp, sp = math.cos(0.5 * s.pitch), math.sin(0.5 * s.pitch)
        # q = q_yaw * q_pitch, q_yaw = (0, 0, sy, cy), q_pitch = (0, sp, 0, cp)
        q = (-sy * sp, cy * sp, sy * cp, cy * cp)
        return (s.x0, s.y0, self.midship_heave_m(s)), q
