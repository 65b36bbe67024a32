"""MMG manoeuvring model for surge, sway and yaw (Yasukawa & Yoshimura 2015, "Introduction
of MMG standard method for ship maneuvering predictions", J. Mar. Sci. Technol. 20, 37-52).

Axes and signs as in the MMG standard: body axes at midship, x forward, y to starboard,
z down; r > 0 turns to starboard; rudder delta > 0 to starboard (it turns the ship to
starboard). Motion equations (midship-fixed, centre of gravity at x_G):

    (m + m_x) u' - (m + m_y) v_m r - x_G m r^2 = X_H + X_R + X_P + X_E
    (m + m_y) v_m' + (m + m_x) u r + x_G m r'  = Y_H + Y_R + Y_E
    (I_zG + x_G^2 m + J_z) r' + x_G m (v_m' + u r) = N_H + N_R + N_E

with the external (ice) forces X_E, Y_E, N_E entering through one argument. Hull forces
(U = sqrt(u^2 + v_m^2), v' = v_m / U, r' = r L / U):

    X_H = 1/2 rho L d U^2 (-R'_0 + X'_vv v'^2 + X'_vr v' r' + X'_rr r'^2 + X'_vvvv v'^4)
    Y_H = 1/2 rho L d U^2 (Y'_v v' + Y'_r r' + Y'_vvv v'^3 + Y'_vvr v'^2 r' + Y'_vrr v' r'^2 + Y'_rrr r'^3)
    N_H = 1/2 rho L^2 d U^2 (N'_v v' + ... + N'_rrr r'^3)

Propeller: X_P = (1 - t_P) rho n^2 D_P^4 K_T(J_P), J_P = u (1 - w_P) / (n D_P),
K_T = k0 + k1 J + k2 J^2, with the wake changing in a turn as
1 - w_P = (1 - w_P0) (1 + (1 - exp(-C1 |beta_P|)) (C2 - 1)), beta_P = beta - x'_P r'
(C1, C2 as in the public implementations of the standard method; to be checked against
the paper, see docs/research-notes.md).

Rudder: F_N = 1/2 rho A_R U_R^2 f_alpha sin(alpha_R), alpha_R = delta - atan(v_R / u_R),
u_R = epsilon u (1 - w_P) sqrt(eta (1 + kappa (sqrt(1 + 8 K_T / (pi J_P^2)) - 1))^2 + 1 - eta),
v_R = U gamma_R beta_R, beta_R = beta - l'_R r', beta = atan(-v_m / u);
X_R = -(1 - t_R) F_N sin(delta), Y_R = -(1 + a_H) F_N cos(delta),
N_R = -(x_R + a_H x_H) F_N cos(delta).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import kernels


@dataclass
class MMGShip:
    """Particulars (SI) and non-dimensional coefficients of one ship."""

    lpp_m: float
    beam_m: float
    draught_m: float
    displacement_m3: float
    x_g_m: float                       # centre of gravity ahead of midship
    propeller_diameter_m: float
    rudder_area_m2: float
    rudder_span_m: float
    rho_kg_m3: float = 1025.0
    # hull
    r0: float = 0.0
    x_vv: float = 0.0
    x_vr: float = 0.0
    x_rr: float = 0.0
    x_vvvv: float = 0.0
    y_v: float = 0.0
    y_r: float = 0.0
    y_vvv: float = 0.0
    y_vvr: float = 0.0
    y_vrr: float = 0.0
    y_rrr: float = 0.0
    n_v: float = 0.0
    n_r: float = 0.0
    n_vvv: float = 0.0
    n_vvr: float = 0.0
    n_vrr: float = 0.0
    n_rrr: float = 0.0
    # added masses and inertia (m'_x, m'_y over 1/2 rho L^2 d; J'_z over 1/2 rho L^4 d)
    mx: float = 0.0
    my: float = 0.0
    jz: float = 0.0
    radius_of_gyration_fraction: float = 0.25   # I_zG = m (k L)^2
    # propeller
    t_p: float = 0.2
    w_p0: float = 0.4
    kt: tuple[float, float, float] = (0.3, -0.3, -0.1)
    kq: tuple[float, float, float] = (0.035, -0.03, -0.01)   # K_Q = q0 + q1 J + q2 J^2
    x_p: float = -0.48
    c1: float = 2.0
    c2_pos: float = 1.6
    c2_neg: float = 1.1
    # rudder
    t_r: float = 0.387
    a_h: float = 0.312
    x_h: float = -0.464
    gamma_r_neg: float = 0.395
    gamma_r_pos: float = 0.640
    l_r: float = -0.710
    epsilon: float = 1.09
    kappa: float = 0.50
    f_alpha: float = 2.747
    x_r: float = -0.5

    @cached_property
    def hull(self) -> kernels.Hull:
        """The particulars as the kernels take them (made at first use: a ship is not changed
        after, only replaced, as dataclasses.replace does)."""
        return kernels.hull_struct(self)

    @property
    def mass_kg(self) -> float:
        return self.rho_kg_m3 * self.displacement_m3

    def thrust_coefficient(self, j):
        k0, k1, k2 = self.kt
        return k0 + k1 * j + k2 * j * j

    def torque_coefficient(self, j):
        q0, q1, q2 = self.kq
        return q0 + q1 * j + q2 * j * j


def loads(ship: MMGShip, u, v_m, r, delta_rad, n_rps) -> dict:
    """Every force of the model at one state or at each of several (MMG axes; N, N m): hull
    X_H, Y_H, N_H; propeller thrust T, torque Q, advance ratio J_P, advance speed
    u_P = u (1 - w_P); rudder normal force F_N, its parts X_R, Y_R, N_R, and the rudder
    inflow u_R, v_R. Numbers for numbers, arrays of the inputs' broadcast shape for arrays;
    computed by solver.ship.kernels (the one implementation)."""
    return kernels.loads(ship.hull, u, v_m, r, delta_rad, n_rps)


def forces(ship: MMGShip, u, v_m, r, delta_rad, n_rps):
    """(X, Y, N) of hull + propeller + rudder, and the propeller thrust (N)."""
    f = loads(ship, u, v_m, r, delta_rad, n_rps)
    return (f["x_h"] + f["x_p"] + f["x_r"], f["y_h"] + f["y_r"], f["n_h"] + f["n_r"],
            f["thrust"])


def accelerations(ship: MMGShip, u, v_m, r, X, Y, N):
    """Solve the coupled motion equations for (u', v_m', r') (solver.ship.kernels)."""
    return kernels.accelerations(ship.hull, u, v_m, r, X, Y, N)


def simulate(ship: MMGShip, duration_s: float, dt: float, u0: float, n_rps: float,
             rudder_deg, external=None):
    """RK4 in time (solver.ship.kernels, in-plane: heave and pitch held), the rudder and
    the external loads held over each step. `rudder_deg(t, state) -> delta (deg)`;
    `external(t, state) -> (X, Y, N)`, both at the step's start.

    Returns a dict of arrays: t, x0, y0 (earth, MMG axes: x0 north-like along the approach,
    y0 to starboard), psi (rad, positive to starboard), u, v_m, r, delta_deg, thrust.
    """
    steps = int(round(duration_s / dt))
    stepper = kernels.ShipStepper(ship.hull, kernels.vertical_struct(False))
    path = np.empty((steps + 1, 6))
    delta_deg = np.empty(steps + 1)
    state = np.array([0.0, 0.0, 0.0, u0, 0.0, 0.0])   # x0, y0, psi, u, v_m, r
    body = np.zeros((1, 10))
    mirror = np.array([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])   # MMG axes <-> body axes (y to port)
    for k in range(steps + 1):
        t = k * dt
        path[k], delta_deg[k] = state, rudder_deg(t, state)
        if k == steps:
            break
        ex, ey, en = external(t, state) if external is not None else (0.0, 0.0, 0.0)
        body[0, :6] = state * mirror
        body = stepper.step(body, dt, math.radians(delta_deg[k]),
                            n_rps, (ex, -ey, 0.0, 0.0, 0.0, -en))
        state = body[0, :6] * mirror
    thrust = loads(ship, path[:, 3], path[:, 4], path[:, 5], np.radians(delta_deg), n_rps)["thrust"]
    out = {name: path[:, i] for i, name in enumerate(("x0", "y0", "psi", "u", "v_m", "r"))}
    out.update(t=np.arange(steps + 1) * dt, delta_deg=delta_deg, thrust=thrust)
    return out


def kvlcc2_l7() -> MMGShip:
    """The KVLCC2 model (L7, 1/45.7) of the MMG standard method, as given in public
    implementations of it (ShipMMG/ShipMMG.jl src/data.jl, nikpau/mmgdynamics); see
    docs/research-notes.md. Fresh water as in the tank tests is not assumed: rho 1025."""
    return MMGShip(lpp_m=7.0, beam_m=1.27, draught_m=0.46, displacement_m3=3.27, x_g_m=0.25,
                   propeller_diameter_m=0.216, rudder_area_m2=0.0539, rudder_span_m=0.345,
                   r0=0.022, x_vv=-0.040, x_vr=0.002, x_rr=0.011, x_vvvv=0.771,
                   y_v=-0.315, y_r=0.083, y_vvv=-1.607, y_vvr=0.379, y_vrr=-0.391, y_rrr=0.008,
                   n_v=-0.137, n_r=-0.049, n_vvv=-0.030, n_vvr=-0.294, n_vrr=0.055, n_rrr=-0.013,
                   mx=0.022, my=0.223, jz=0.011, t_p=0.220, w_p0=0.40,
                   kt=(0.2931, -0.2753, -0.1385), x_p=-0.48, t_r=0.387, a_h=0.312, x_h=-0.464,
                   gamma_r_neg=0.395, gamma_r_pos=0.640, l_r=-0.710, epsilon=1.09, kappa=0.50,
                   f_alpha=2.747, x_r=-0.5)
