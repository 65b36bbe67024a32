"""The far field's cut-off, on the DEM's device: which floes the ship is far enough from to
hold still (see Stepper.freeze_far_field and the case's dem.freeze_* settings)."""

from __future__ import annotations

import warp as wp

from .constants import KERNEL_OPTIONS

wp.set_module_options(KERNEL_OPTIONS)


@wp.func
def set_frozen(i: int, far: int, frozen: wp.array(dtype=wp.int32), awake: wp.array(dtype=wp.int32),
               v: wp.array(dtype=wp.vec3d), w: wp.array(dtype=wp.vec3d)):
    """Floe i frozen or not: one newly frozen stops and sleeps; one let go stays asleep at
    rest until a sleep check finds it stirred."""
    zero = wp.float64(0.0)
    if far == 1 and frozen[i] == 0:
        awake[i] = 0
        v[i] = wp.vec3d(zero, zero, zero)
        w[i] = wp.vec3d(zero, zero, zero)
    frozen[i] = far


@wp.kernel
def freeze_far_field(
    x: wp.array(dtype=wp.vec3d), field: wp.array(dtype=wp.int32),
    ship: wp.array(dtype=wp.vec3d),           # per field: the hull's centre x, y (m) and heading
    half_length: wp.float64, half_beam: wp.float64,
    behind: wp.float64, beyond: wp.float64,   # negative: that rule is off
    frozen: wp.array(dtype=wp.int32), awake: wp.array(dtype=wp.int32),
    v: wp.array(dtype=wp.vec3d), w: wp.array(dtype=wp.vec3d),
):
    """Frozen = behind the stern of the floe's field's ship by more than `behind` along the
    course, or farther than `beyond` from its hull's waterline rectangle (2 half_length by
    2 half_beam about its centre); see set_frozen."""
    i = wp.tid()
    zero = wp.float64(0.0)
    centre = ship[field[i]]
    heading = centre[2]
    c = wp.cos(heading)
    s = wp.sin(heading)
    dx = x[i][0] - centre[0]
    dy = x[i][1] - centre[1]
    along = dx * c + dy * s
    across = -dx * s + dy * c
    far = int(0)
    if behind >= zero and along < -half_length - behind:
        far = 1
    if beyond >= zero:
        ga = wp.max(wp.abs(along) - half_length, zero)
        gb = wp.max(wp.abs(across) - half_beam, zero)
        if ga * ga + gb * gb > beyond * beyond:
            far = 1
    set_frozen(i, far, frozen, awake, v, w)


@wp.kernel
def apply_frozen(target: wp.array(dtype=wp.int32), frozen: wp.array(dtype=wp.int32),
                 awake: wp.array(dtype=wp.int32), v: wp.array(dtype=wp.vec3d),
                 w: wp.array(dtype=wp.vec3d)):
    """Frozen = `target` (Stepper.freeze and release, from a host mask)."""
    i = wp.tid()
    set_frozen(i, target[i], frozen, awake, v, w)
