"""The floes' energies on the device, for the diagnostics' energy books: kinetic, and the
potential of gravity and buoyancy."""

import warp as wp

from .constants import HALF, KERNEL_OPTIONS
from .floe_arrays import Floes
from .water import Water, area_point, area_rule, area_rule_next, buoyancy_potential

wp.set_module_options(KERNEL_OPTIONS)


@wp.kernel
def floe_energy(floes: Floes, water: Water, kinetic: wp.array(dtype=wp.float64),
                potential: wp.array(dtype=wp.float64)):
    """Kinetic energy, the water's 1/2 a33 v_z^2 of the heave added mass with it, and the
    potential of gravity and buoyancy: m g z plus, per column,
    rho_w g A_k G(z_bottom). Exact for level floes; for tilted ones the buoyancy acts at
    the centre of each column's submerged part, whose extra moment this potential omits
    (second order in the tilt)."""
    i = wp.tid()
    x = floes.x[i]
    q = floes.q[i]
    v = floes.v[i]
    h = floes.thickness[i]
    wb = wp.quat_rotate_inv(q, floes.w[i])
    I = floes.inertia[i]
    mass = floes.mass[i]
    kinetic[i] = HALF * mass * wp.dot(v, v) + HALF * floes.heave_added_mass[i] * v[2] * v[2] + HALF * (
        I[0] * wb[0] * wb[0] + I[1] * wb[1] * wb[1] + I[2] * wb[2] * wb[2])
    pe = mass * water.g * x[2]
    rule = area_rule(int(floes.n_sides[i]), floes.radius[i])   # the water load's (see `water`)
    for k in range(rule.count):
        p = area_point(rule, k)
        bottom = x + wp.quat_rotate(q, wp.vec3d(p[0], p[1], -HALF * h))
        pe = pe + water.rho * water.g * p[2] * floes.area[i] * buoyancy_potential(bottom[2], h)
        rule = area_rule_next(rule, k)
    potential[i] = pe


def eval_floe_energy(device, dim: int, floes: Floes, water: Water, kinetic: wp.array,
                     potential: wp.array) -> None:
    """Launch `floe_energy` over dim floes: each one's kinetic and potential energy (J)."""
    wp.launch(floe_energy, dim=dim, device=device, inputs=[floes, water, kinetic, potential])
