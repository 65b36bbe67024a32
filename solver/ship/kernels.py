"""The ship's equations in Warp: the MMG loads and motion equations (solver.ship.mmg's
docstring gives them, after Yasukawa & Yoshimura 2015), heave and pitch on their springs
(solver.ship.ship's docstring), and one RK4 step, one thread per ship.

This is the one implementation of the ship model: a single ship is a batch of one, the
realizations of a case are stepped together in one launch, and the same kernel runs on
the CPU or a GPU. A thread computes its ship from its own inputs alone, so a ship's path
does not depend on the batch it is in. `mmg` and `ship` hold the parameters and call it.
"""

from __future__ import annotations

import numpy as np
import warp as wp

from ..dem.constants import KERNEL_OPTIONS

wp.set_module_options(KERNEL_OPTIONS)

vec6d = wp.types.vector(length=6, dtype=wp.float64)
vec10d = wp.types.vector(length=10, dtype=wp.float64)   # the state: ship.STATE's order

F0 = wp.constant(wp.float64(0.0))
F1 = wp.constant(wp.float64(1.0))
HALF = wp.constant(wp.float64(0.5))
PI = wp.constant(wp.float64(np.pi))
TINY = wp.constant(wp.float64(1.0e-9))   # below this speed (m/s) or advance ratio: at rest


@wp.struct
class Hull:
    """An MMGShip's particulars (SI) and coefficients (solver.ship.mmg.MMGShip), with its
    masses: m, m_x, m_y (kg), J_z, I_zG (kg m^2)."""

    rho: wp.float64
    lpp: wp.float64
    draught: wp.float64
    x_g: wp.float64
    dp: wp.float64
    rudder_area: wp.float64
    rudder_span: wp.float64
    mass: wp.float64
    m_x: wp.float64
    m_y: wp.float64
    j_z: wp.float64
    i_zg: wp.float64
    r0: wp.float64
    x_vv: wp.float64
    x_vr: wp.float64
    x_rr: wp.float64
    x_vvvv: wp.float64
    y_v: wp.float64
    y_r: wp.float64
    y_vvv: wp.float64
    y_vvr: wp.float64
    y_vrr: wp.float64
    y_rrr: wp.float64
    n_v: wp.float64
    n_r: wp.float64
    n_vvv: wp.float64
    n_vvr: wp.float64
    n_vrr: wp.float64
    n_rrr: wp.float64
    t_p: wp.float64
    w_p0: wp.float64
    kt: wp.vec3d           # K_T = k0 + k1 J + k2 J^2
    kq: wp.vec3d           # K_Q = q0 + q1 J + q2 J^2
    x_p: wp.float64
    c1: wp.float64
    c2_pos: wp.float64
    c2_neg: wp.float64
    t_r: wp.float64
    a_h: wp.float64
    x_h: wp.float64
    gamma_r_neg: wp.float64
    gamma_r_pos: wp.float64
    l_r: wp.float64
    epsilon: wp.float64
    kappa: wp.float64
    f_alpha: wp.float64
    x_r: wp.float64


@wp.struct
class Vertical:
    """Heave and pitch (solver.ship.ship.Ship.vertical_constants): free (1) or held (0);
    m, b, c of heave (kg, N s/m, N/m) and pitch (kg m^2, N m s, N m); the centre of
    flotation ahead of midship (m); the double-body lift and trim moment as quadratic forms
    of (u, v, r) (N, N m; solver.flow.hull_pressure), where `pressure` is 1."""

    free: int
    pressure: int
    m33: wp.float64
    b33: wp.float64
    c33: wp.float64
    m55: wp.float64
    b55: wp.float64
    c55: wp.float64
    x_flotation: wp.float64
    lift: wp.mat33d
    trim: wp.mat33d


@wp.struct
class Loads:
    """Every force of the MMG model at one state (MMG axes; N, N m): hull, propeller thrust
    T, torque Q, advance ratio J_P and speed u_P, rudder normal force F_N and its parts,
    the rudder inflow u_R, v_R, and the propeller's surge force X_P."""

    x_h: wp.float64
    y_h: wp.float64
    n_h: wp.float64
    thrust: wp.float64
    torque: wp.float64
    j_p: wp.float64
    u_p: wp.float64
    f_n: wp.float64
    x_r: wp.float64
    y_r: wp.float64
    n_r: wp.float64
    u_r: wp.float64
    v_r: wp.float64
    x_p: wp.float64


@wp.func
def quadratic(c: wp.vec3d, j: wp.float64) -> wp.float64:
    return c[0] + c[1] * j + c[2] * j * j


@wp.func
def mmg_loads(h: Hull, u: wp.float64, v_m: wp.float64, r: wp.float64, delta: wp.float64,
              n: wp.float64) -> Loads:
    """The hull, propeller and rudder forces (solver.ship.mmg's docstring); at rest
    (U < 1e-9 m/s) the bollard thrust alone."""
    f = Loads()
    rho = h.rho
    L = h.lpp
    dp2 = h.dp * h.dp
    U = wp.sqrt(u * u + v_m * v_m)
    if U < TINY:
        if n > F0:   # bollard: J = 0
            f.thrust = rho * n * n * dp2 * dp2 * quadratic(h.kt, F0)
            f.torque = rho * n * n * dp2 * dp2 * h.dp * quadratic(h.kq, F0)
            f.x_p = (F1 - h.t_p) * f.thrust
        return f
    vp = v_m / U
    rp = r * L / U
    vp2 = vp * vp
    rp2 = rp * rp
    beta = wp.atan2(-v_m, u)
    q = HALF * rho * L * h.draught * U * U
    # hull
    f.x_h = q * (-h.r0 + h.x_vv * vp2 + h.x_vr * vp * rp + h.x_rr * rp2 + h.x_vvvv * vp2 * vp2)
    f.y_h = q * (h.y_v * vp + h.y_r * rp + h.y_vvv * vp2 * vp + h.y_vvr * vp2 * rp
                 + h.y_vrr * vp * rp2 + h.y_rrr * rp2 * rp)
    f.n_h = q * L * (h.n_v * vp + h.n_r * rp + h.n_vvv * vp2 * vp + h.n_vvr * vp2 * rp
                     + h.n_vrr * vp * rp2 + h.n_rrr * rp2 * rp)
    # propeller: the wake changes in a turn with beta_P = beta - x'_P r'
    beta_p = beta - h.x_p * rp
    c2 = h.c2_neg
    if beta_p > F0:
        c2 = h.c2_pos
    one_minus_wp = (F1 - h.w_p0) * (F1 + (F1 - wp.exp(-h.c1 * wp.abs(beta_p))) * (c2 - F1))
    j = F0
    if n > F0:
        j = u * one_minus_wp / (n * h.dp)
    kt = quadratic(h.kt, j)
    if n > F0:
        f.thrust = rho * n * n * dp2 * dp2 * kt
        f.torque = rho * n * n * dp2 * dp2 * h.dp * quadratic(h.kq, j)
    f.x_p = (F1 - h.t_p) * f.thrust
    f.j_p = j
    f.u_p = u * one_minus_wp
    # rudder: inflow u_R (propeller-accelerated), v_R; effective angle alpha_R
    eta = h.dp / h.rudder_span
    u_r = h.epsilon * u * one_minus_wp
    if j > TINY and n > F0:
        load = wp.sqrt(F1 + wp.float64(8.0) * kt / (PI * j * j))
        swirl = F1 + h.kappa * (load - F1)
        u_r = u_r * wp.sqrt(eta * swirl * swirl + F1 - eta)
    beta_r = beta - h.l_r * rp
    gamma = h.gamma_r_neg
    if beta_r > F0:
        gamma = h.gamma_r_pos
    v_r = U * gamma * beta_r
    alpha_r = delta - wp.atan2(v_r, u_r)
    f.f_n = HALF * rho * h.rudder_area * (u_r * u_r + v_r * v_r) * h.f_alpha * wp.sin(alpha_r)
    f.u_r = u_r
    f.v_r = v_r
    f.x_r = -(F1 - h.t_r) * f.f_n * wp.sin(delta)
    f.y_r = -(F1 + h.a_h) * f.f_n * wp.cos(delta)
    f.n_r = -(h.x_r * L + h.a_h * h.x_h * L) * f.f_n * wp.cos(delta)
    return f


@wp.func
def mmg_accelerations(h: Hull, u: wp.float64, v_m: wp.float64, r: wp.float64, X: wp.float64,
                      Y: wp.float64, N: wp.float64) -> wp.vec3d:
    """(u', v_m', r') from the coupled motion equations (MMG axes)."""
    m = h.mass
    xg = h.x_g
    du = (X + (m + h.m_y) * v_m * r + xg * m * r * r) / (m + h.m_x)
    # [[m + m_y, x_G m], [x_G m, I_zG + x_G^2 m + J_z]] [v', r'] = [Y - (m + m_x) u r, N - x_G m u r]
    a11 = m + h.m_y
    a12 = xg * m
    a22 = h.i_zg + xg * xg * m + h.j_z
    b1 = Y - (m + h.m_x) * u * r
    b2 = N - xg * m * u * r
    det = a11 * a22 - a12 * a12
    return wp.vec3d(du, (b1 * a22 - a12 * b2) / det, (a11 * b2 - a12 * b1) / det)


@wp.func
def form(m: wp.mat33d, q: wp.vec3d) -> wp.float64:
    """q^T M q."""
    return wp.dot(q, m * q)


@wp.func
def derivatives(h: Hull, vt: Vertical, s: vec10d, delta: wp.float64, n: wp.float64,
                e: vec6d) -> vec10d:
    """d/dt of the state (body axes: y to port, yaw CCW; the MMG's axes have y to
    starboard, so v, r, Y and N change sign at its edge). e: the external loads (F_x, F_y,
    F_z, M_x, M_y, M_z), body axes, moments about midship on the waterline."""
    u = s[3]
    v = s[4]
    r = s[5]
    f = mmg_loads(h, u, -v, -r, delta, n)
    surge = f.x_h + f.x_p + f.x_r + e[0]
    sway = (f.y_h + f.y_r) - e[1]             # MMG axes: -(body sway force + F_y)
    yaw = (f.n_h + f.n_r) - e[5]
    acc = mmg_accelerations(h, u, -v, -r, surge, sway, yaw)
    c = wp.cos(s[2])
    sn = wp.sin(s[2])
    out = vec10d()
    out[0] = u * c - v * sn
    out[1] = u * sn + v * c
    out[2] = r
    out[3] = acc[0]
    out[4] = -acc[1]
    out[5] = -acc[2]
    if vt.free != 0:
        fz = e[2]
        my = e[4]
        if vt.pressure != 0:
            q = wp.vec3d(u, v, r)
            fz = fz + form(vt.lift, q)
            my = my + form(vt.trim, q)
        m_theta = my + vt.x_flotation * fz      # moved from midship to the flotation centre
        out[6] = s[7]
        out[7] = (fz - vt.b33 * s[7] - vt.c33 * s[6]) / vt.m33
        out[8] = s[9]
        out[9] = (m_theta - vt.b55 * s[9] - vt.c55 * s[8]) / vt.m55
    return out


@wp.kernel
def step_ships(h: Hull, vt: Vertical, states: wp.array(dtype=vec10d),
               delta: wp.array(dtype=wp.float64), n: wp.array(dtype=wp.float64),
               external: wp.array(dtype=vec6d), dt: wp.float64, out: wp.array(dtype=vec10d)):
    """One RK4 step of each ship, its rudder (rad) and propeller (rev/s) and the external
    loads held over it."""
    k = wp.tid()
    s = states[k]
    d = delta[k]
    rps = n[k]
    e = external[k]
    k1 = derivatives(h, vt, s, d, rps, e)
    k2 = derivatives(h, vt, s + HALF * dt * k1, d, rps, e)
    k3 = derivatives(h, vt, s + HALF * dt * k2, d, rps, e)
    k4 = derivatives(h, vt, s + dt * k3, d, rps, e)
    out[k] = s + dt / wp.float64(6.0) * (k1 + wp.float64(2.0) * k2 + wp.float64(2.0) * k3 + k4)


@wp.kernel
def eval_loads(h: Hull, u: wp.array(dtype=wp.float64), v_m: wp.array(dtype=wp.float64),
               r: wp.array(dtype=wp.float64), delta: wp.array(dtype=wp.float64),
               n: wp.array(dtype=wp.float64), out: wp.array(dtype=Loads)):
    """The MMG loads of each state (MMG axes)."""
    k = wp.tid()
    out[k] = mmg_loads(h, u[k], v_m[k], r[k], delta[k], n[k])


@wp.kernel
def eval_accelerations(h: Hull, u: wp.array(dtype=wp.float64), v_m: wp.array(dtype=wp.float64),
                       r: wp.array(dtype=wp.float64), X: wp.array(dtype=wp.float64),
                       Y: wp.array(dtype=wp.float64), N: wp.array(dtype=wp.float64),
                       out: wp.array(dtype=wp.vec3d)):
    k = wp.tid()
    out[k] = mmg_accelerations(h, u[k], v_m[k], r[k], X[k], Y[k], N[k])


# ---- the host's side: numpy in, numpy out

LOAD_NAMES = tuple(Loads.vars)


def hull_struct(ship) -> Hull:
    """The Hull of an MMGShip."""
    h = Hull()
    h.x_g = float(ship.x_g_m)
    for name in ("r0", "x_vv", "x_vr", "x_rr", "x_vvvv", "y_v", "y_r", "y_vvv", "y_vvr",
                 "y_vrr", "y_rrr", "n_v", "n_r", "n_vvv", "n_vvr", "n_vrr", "n_rrr", "t_p",
                 "w_p0", "x_p", "c1", "c2_pos", "c2_neg", "t_r", "a_h", "x_h", "gamma_r_neg",
                 "gamma_r_pos", "l_r", "epsilon", "kappa", "f_alpha", "x_r"):
        setattr(h, name, float(getattr(ship, name)))
    rho, L, d = ship.rho_kg_m3, ship.lpp_m, ship.draught_m
    h.rho, h.lpp, h.draught = rho, L, d
    h.dp, h.rudder_area, h.rudder_span = (ship.propeller_diameter_m, ship.rudder_area_m2,
                                          ship.rudder_span_m)
    h.mass = m = ship.mass_kg
    h.m_x = ship.mx * 0.5 * rho * L * L * d
    h.m_y = ship.my * 0.5 * rho * L * L * d
    h.j_z = ship.jz * 0.5 * rho * L ** 4 * d
    h.i_zg = m * (ship.radius_of_gyration_fraction * L) ** 2
    h.kt = wp.vec3d(*map(float, ship.kt))
    h.kq = wp.vec3d(*map(float, ship.kq))
    return h


def vertical_struct(free: bool, constants=None, x_flotation_m: float = 0.0,
                    lift=None, trim=None) -> Vertical:
    """The Vertical of a ship: constants (m33, b33, c33, m55, b55, c55) where free; lift
    and trim (3 x 3) where it has hull pressure."""
    vt = Vertical()
    vt.free = int(free)
    vt.pressure = int(lift is not None)
    m33, b33, c33, m55, b55, c55 = constants if constants is not None else (1.0, 0.0, 0.0) * 2
    vt.m33, vt.b33, vt.c33, vt.m55, vt.b55, vt.c55 = m33, b33, c33, m55, b55, c55
    vt.x_flotation = x_flotation_m
    zero = np.zeros((3, 3))
    vt.lift = wp.mat33d(np.asarray(lift if lift is not None else zero, float))
    vt.trim = wp.mat33d(np.asarray(trim if trim is not None else zero, float))
    return vt


def _elementwise(kernel, hull: Hull, args, dtype, device):
    """`kernel` over the broadcast of `args` (numbers or arrays): its output as numpy, flat,
    and the broadcast shape."""
    shape = np.broadcast_shapes(*(np.shape(a) for a in args))
    count = int(np.prod(shape))
    columns = [wp.array(np.broadcast_to(np.asarray(a, float), shape).ravel(), dtype=wp.float64,
                        device=device) for a in args]
    out = wp.empty(count, dtype=dtype, device=device)
    wp.launch(kernel, dim=count, device=device, inputs=[hull, *columns], outputs=[out])
    return out.numpy(), shape


def loads(hull: Hull, u, v_m, r, delta_rad, n_rps, device="cpu") -> dict:
    """The MMG loads (Loads' names) of each state: arrays of the inputs' broadcast shape,
    numbers where every input is one."""
    got, shape = _elementwise(eval_loads, hull, (u, v_m, r, delta_rad, n_rps), Loads, device)
    if shape == ():
        return {name: float(got[name][0]) for name in LOAD_NAMES}
    return {name: got[name].reshape(shape) for name in LOAD_NAMES}


def accelerations(hull: Hull, u, v_m, r, X, Y, N, device="cpu"):
    """u', v_m', r' of each state (MMG axes): arrays of the inputs' broadcast shape, numbers
    where every input is one."""
    got, shape = _elementwise(eval_accelerations, hull, (u, v_m, r, X, Y, N), wp.vec3d, device)
    if shape == ():
        return tuple(float(a) for a in got[0])
    return tuple(got[:, i].reshape(shape) for i in range(3))


class ShipStepper:
    """RK4 steps of a batch of ships of one Hull and Vertical on `device`. The batch's
    arrays and its recorded launch are kept between steps, and on the CPU the host writes
    and reads them in place: a step costs about one launch."""

    def __init__(self, hull: Hull, vertical: Vertical, device="cpu"):
        self.hull, self.vertical, self.device = hull, vertical, device
        self._batches: dict[tuple[int, float], tuple] = {}

    def _batch(self, count: int, dt: float):
        key = (count, dt)
        if key not in self._batches:
            d = self.device
            arrays = (wp.empty(count, dtype=vec10d, device=d), wp.empty(count, dtype=wp.float64, device=d),
                      wp.empty(count, dtype=wp.float64, device=d), wp.empty(count, dtype=vec6d, device=d),
                      wp.empty(count, dtype=vec10d, device=d))
            cmd = wp.launch(step_ships, dim=count, device=d, record_cmd=True,
                            inputs=[self.hull, self.vertical, *arrays[:4], wp.float64(dt)],
                            outputs=[arrays[4]])
            views = [a.numpy() for a in arrays] if wp.get_device(d).is_cpu else None
            self._batches[key] = arrays, cmd, views
        return self._batches[key]

    def step(self, states: np.ndarray, dt: float, delta_rad, n_rps, external) -> np.ndarray:
        """states (ships, 10) a step of dt (s) on; delta_rad, n_rps: per ship or one for
        all; external (ships, 6) or (6,)."""
        states = np.asarray(states, float)
        arrays, cmd, views = self._batch(states.shape[0], float(dt))
        values = (states, delta_rad, n_rps, external)
        if views is not None:      # the CPU: the arrays' own memory
            for view, value in zip(views, values):
                view[...] = value
            cmd.launch()
            return views[4].copy()
        count = states.shape[0]
        for array, value, shape in zip(arrays, values, ((count, 10), (count,), (count,), (count, 6))):
            array.assign(np.broadcast_to(np.asarray(value, float), shape))
        cmd.launch()
        return arrays[4].numpy()
