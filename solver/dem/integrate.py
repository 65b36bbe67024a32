"""Time integration on the device: the floes (symplectic Euler, Euler's equations in the body
frame) and the mesh body's pose, in float64."""

import warp as wp

from .body_contact import Bodies, Reactions, reaction_slot
from .constants import F0, HALF, KERNEL_OPTIONS
from .floe_arrays import Floes, Loads, Selection, selected_floe, skipped

wp.set_module_options(KERNEL_OPTIONS)


@wp.kernel
def integrate(
    floes: Floes, x32: wp.array(dtype=wp.vec3), fixed: wp.array(dtype=wp.int32),
    selection: Selection, coarse_ratio: wp.float64, loads: Loads, dt_fine: wp.float64,
    dissipation_step: wp.array(dtype=wp.float64),
):
    """Symplectic Euler: v += F/m dt (the vertical with m + a33, the heave added mass),
    x += v dt; Euler's equations in the body frame,
    I w_b' = tau_b - w_b x I w_b; q += dt/2 (w, 0) q, renormalised.

    Also the step's dissipated power, with the step's mean velocities: the dissipative
    forces' work -(F_l . (v_n + v_n+1)/2 + tau_l . (w_n + w_n+1)/2), plus F_l . v_body for
    contacts with moving bodies. Over a symplectic Euler step the kinetic energy (the
    added mass's 1/2 a33 v_z^2 with it) changes by F . v_mean dt exactly, so these books
    close to second order in dt (with v_n alone they drift at first order);
    `dissipation_step` is that power times the floe's step (J).

    Two rates (see `classify`): floes near a contact take the step dt_fine; free floes take
    coarse_ratio of them at once, on the first fine step of each coarse step, and are
    skipped on the others (fine_only = 1).
    """
    i = selected_floe(selection, wp.tid())
    if i < 0:
        return
    if skipped(selection, i):
        dissipation_step[i] = F0   # nothing moves (x32 stays as it is)
        return
    dt = dt_fine
    if selection.fine[i] == 0:
        dt = dt_fine * coarse_ratio
    v_old = floes.v[i]
    w_old = floes.w[i]
    if fixed[i] == 0 and selection.awake[i] == 1:
        f = loads.force[i]
        m = floes.mass[i]
        vi = v_old + wp.vec3d(f[0] * (dt / m), f[1] * (dt / m), f[2] * (dt / (m + floes.heave_added_mass[i])))
        xi = floes.x[i] + vi * dt
        qi = floes.q[i]
        wb = wp.quat_rotate_inv(qi, w_old)
        tb = wp.quat_rotate_inv(qi, loads.torque[i])
        I = floes.inertia[i]
        Iw = wp.vec3d(I[0] * wb[0], I[1] * wb[1], I[2] * wb[2])
        rhs = tb - wp.cross(wb, Iw)
        wb = wb + wp.vec3d(rhs[0] / I[0], rhs[1] / I[1], rhs[2] / I[2]) * dt
        wi = wp.quat_rotate(qi, wb)
        dq = wp.quatd(wi[0], wi[1], wi[2], F0) * qi
        qi = wp.normalize(wp.quatd(qi[0] + HALF * dt * dq[0], qi[1] + HALF * dt * dq[1],
                                   qi[2] + HALF * dt * dq[2], qi[3] + HALF * dt * dq[3]))
        floes.v[i] = vi
        floes.x[i] = xi
        floes.q[i] = qi
        floes.w[i] = wi
    xi = floes.x[i]
    x32[i] = wp.vec3(float(xi[0]), float(xi[1]), float(xi[2]))
    dissipation_step[i] = dt * (-(wp.dot(loads.loss_force[i], (v_old + floes.v[i]) * HALF)
                                  + wp.dot(loads.loss_torque[i], (w_old + floes.w[i]) * HALF))
                                + loads.loss_body[i])


def integrate_floes(device, dim: int, floes: Floes, x32: wp.array, fixed: wp.array,
                    selection: Selection, coarse_ratio: int, loads: Loads, dt_fine: float,
                    dissipation_step: wp.array) -> None:
    """Launch `integrate` over dim threads (every floe, or the listed ones of `selection`):
    one short step dt_fine (s), or coarse_ratio of them for the floes on the long step."""
    wp.launch(integrate, dim=dim, device=device, inputs=[
        floes, x32, fixed, selection, wp.float64(coarse_ratio), loads, wp.float64(dt_fine),
        dissipation_step])


@wp.kernel
def advance_mesh(bodies: Bodies, reactions: Reactions, wrench_sum: wp.array(dtype=wp.vec3d),
                 dt: wp.float64):
    """Move field f's mesh (one thread a field) on with its velocity over one step (the ship's
    owner sets the velocity every coupling interval) and add the step's load to its sums."""
    f = wp.tid()
    slot = reaction_slot(bodies, f, bodies.n_planes)
    wrench_sum[2 * f] = wrench_sum[2 * f] + reactions.body_force[slot]
    wrench_sum[2 * f + 1] = wrench_sum[2 * f + 1] + reactions.body_torque[slot]
    mesh_motion = bodies.mesh_motion
    mesh_motion[3 * f] = mesh_motion[3 * f] + mesh_motion[3 * f + 1] * dt
    om = mesh_motion[3 * f + 2]
    q = bodies.mesh_orientation[f]
    dq = wp.quatd(om[0], om[1], om[2], wp.float64(0.0)) * q
    q = wp.quatd(q[0] + HALF * dt * dq[0], q[1] + HALF * dt * dq[1], q[2] + HALF * dt * dq[2],
                 q[3] + HALF * dt * dq[3])
    bodies.mesh_orientation[f] = wp.normalize(q)


def advance_mesh_body(device, n_fields: int, bodies: Bodies, reactions: Reactions,
                      wrench_sum: wp.array, dt: float) -> None:
    """Launch `advance_mesh`: each of the n_fields meshes on by dt (s), its step's load (from
    `reactions`) added to wrench_sum (force N, torque N m; 2 f and 2 f + 1)."""
    wp.launch(advance_mesh, dim=n_fields, device=device,
              inputs=[bodies, reactions, wrench_sum, wp.float64(dt)])
