"""Which floes a step may skip: those asleep at rest (`sleep`), and the free floes that take
the long step of the water and buoyancy alone (`classify`)."""

import warp as wp

from .body_contact import Bodies, SurfaceGap, body_within, floe_near_mesh
from .constants import F0, KERNEL_OPTIONS
from .floe_arrays import Floes, Loads

wp.set_module_options(KERNEL_OPTIONS)


@wp.kernel
def sleep(
    floes: Floes, loads: Loads, water_velocity: wp.array(dtype=wp.vec3d),
    awake_old: wp.array(dtype=wp.int32), frozen: wp.array(dtype=wp.int32),
    grid: wp.uint64, reach: float, margin: wp.float64, rest_speed: wp.float64,
    rest_force: wp.float64, g: wp.float64, bodies: Bodies, awake: wp.array(dtype=wp.int32),
):
    """Culling: which floes to skip until the next check.

    A floe is stirred when the water moves at it, a moving body (the mesh, or a wall with a
    velocity) is within `margin` of touching it, or a moving neighbour (a point faster than
    rest_speed, or in contact) is within `margin` of touching it. It sleeps when it is not
    stirred, at rest (speed of any point below rest_speed), touches nothing, and its net
    force and moment are below rest_force m g (the floating equilibrium); otherwise it is
    awake. The margin covers how far anything can move between two checks, so no contact is
    missed; the only change to the result is that a sleeping floe's residual motion (below
    rest_speed) and residual force (below rest_force m g) are dropped. A frozen floe stays
    asleep whatever stirs it.
    """
    i = wp.tid()
    if frozen[i] == 1:     # held (Stepper.freeze, the far-field freeze): nothing wakes it
        awake[i] = 0
        return
    # the floe's own state first: one that moves, is loaded or touches is awake whatever
    # stirs it, and needs no look at its surroundings (most awake floes, in a pile)
    xi = floes.x[i]
    ri = floes.radius[i]
    still = wp.length(floes.v[i]) + wp.length(floes.w[i]) * ri < rest_speed
    weight = floes.mass[i] * g
    balanced = wp.length(loads.force[i]) < rest_force * weight and \
        wp.length(loads.torque[i]) < rest_force * weight * ri
    awake[i] = 1
    if not still or not balanced or loads.n_contacts[i] > 0:
        return
    if wp.length(water_velocity[i]) > rest_speed:
        return
    # only a moving wall can reach a floe at rest (a floe that moves is awake anyway)
    if body_within(xi, ri + floes.thickness[i] + margin, bodies, 1, bodies.has_mesh, floes.field[i]) == 1:
        return
    query = wp.hash_grid_query(grid, wp.vec3(float(xi[0]), float(xi[1]), float(xi[2])), reach,
                               floes.field[i])
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if j != i and awake_old[j] == 1:
            moving = (wp.length(floes.v[j]) + wp.length(floes.w[j]) * floes.radius[j] >= rest_speed
                      or loads.n_contacts[j] > 0)
            if moving and wp.length(floes.x[j] - xi) < ri + floes.radius[j] + margin:
                return         # stirred
    awake[i] = 0
    floes.v[i] = wp.vec3d(F0, F0, F0)
    floes.w[i] = wp.vec3d(F0, F0, F0)


def check_sleep(device, dim: int, floes: Floes, loads: Loads, water_velocity: wp.array,
                awake_old: wp.array, frozen: wp.array, grid: wp.HashGrid, reach: float,
                margin: float, rest_speed: float, rest_force: float, g: float, bodies: Bodies,
                awake: wp.array) -> None:
    """Launch `sleep` over dim floes: neighbours within reach (m) in `grid`, the margin (m),
    rest_speed (m/s) and rest_force (of the weight, with g in m/s^2)."""
    wp.launch(sleep, dim=dim, device=device, inputs=[
        floes, loads, water_velocity, awake_old, frozen, grid.id, reach, wp.float64(margin),
        wp.float64(rest_speed), wp.float64(rest_force), wp.float64(g), bodies, awake])


@wp.kernel
def classify(
    floes: Floes, loads: Loads, grid: wp.uint64, reach: float, margin: wp.float64,
    bodies: Bodies, awake: wp.array(dtype=wp.int32), fine: wp.array(dtype=wp.int32),
):
    """Multirate stepping (the idea of multiple-time-step DEM, e.g. Tuckerman, Berne &
    Martyna 1992, J. Chem. Phys. 97: 1990, applied by distance): a floe in contact, or
    within `margin` (what anything can travel in one coarse step) of another floe or a
    body, takes the short contact step; every other floe feels only water and buoyancy
    until the next check and takes the long step those allow. No contact can start
    between checks without both floes on the short step. A floe asleep is stepped at
    neither rate; it is put on the short step unclassified, so a check that wakes it
    later in the long step leaves it on the safe side."""
    i = wp.tid()
    if awake[i] == 0:
        fine[i] = 1
        return
    # the first reason found settles it (the cheapest looked at first)
    fine[i] = 1
    if loads.n_contacts[i] > 0:
        return
    xi = floes.x[i]
    ri = floes.radius[i]
    hi = floes.thickness[i]
    if body_within(xi, ri + hi + margin, bodies, 0, 0, 0) == 1:     # walls alone: any field
        return
    if bodies.has_mesh == 1:
        # near the hull's surface, not just inside its bounding box (as in floe_forces)
        f = floes.field[i]
        c_mesh = wp.quat_rotate_inv(bodies.mesh_orientation[f], xi - bodies.mesh_motion[3 * f])
        near, kept = floe_near_mesh(bodies, c_mesh, ri, hi, margin, SurfaceGap())
        if near == 1:
            return
    query = wp.hash_grid_query(grid, wp.vec3(float(xi[0]), float(xi[1]), float(xi[2])), reach,
                               floes.field[i])
    j = int(0)
    while wp.hash_grid_query_next(query, j):
        if j != i:
            dx = floes.x[j][0] - xi[0]
            dy = floes.x[j][1] - xi[1]
            gap = ri + floes.radius[j] + margin
            if dx * dx + dy * dy < gap * gap:
                return
    fine[i] = 0


def classify_rates(device, dim: int, floes: Floes, loads: Loads, grid: wp.HashGrid, reach: float,
                   margin: float, bodies: Bodies, awake: wp.array, fine: wp.array) -> None:
    """Launch `classify` over dim floes: neighbours within reach (m) in `grid`, the margin (m)."""
    wp.launch(classify, dim=dim, device=device, inputs=[
        floes, loads, grid.id, reach, wp.float64(margin), bodies, awake, fine])
