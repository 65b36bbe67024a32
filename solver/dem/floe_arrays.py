"""The per-floe device arrays the DEM's kernels share, grouped in Warp structs, and how the host
fills one.

A plural struct holds arrays with one entry per floe (`Floes`, `Loads`), its singular one floe's
values (`Floe`, `Load`), which is what the force stages pass along.
"""

from collections.abc import Mapping

import warp as wp

from .constants import F0, MAX_NEIGHBOURS, SAMPLES


@wp.struct
class Floes:
    """Pose, motion, shape and mass of every floe."""

    x: wp.array(dtype=wp.vec3d)            # centre, m
    q: wp.array(dtype=wp.quatd)            # orientation (x, y, z, w)
    v: wp.array(dtype=wp.vec3d)            # velocity, m/s
    w: wp.array(dtype=wp.vec3d)            # angular velocity, rad/s, world frame
    mass: wp.array(dtype=wp.float64)       # kg
    heave_added_mass: wp.array(dtype=wp.float64)   # a33, kg (model.heave_added_mass; 0: off)
    inertia: wp.array(dtype=wp.vec3d)      # principal moments, body frame, kg m^2
    n_sides: wp.array(dtype=wp.int32)      # 0: circle
    radius: wp.array(dtype=wp.float64)     # circumradius, m
    thickness: wp.array(dtype=wp.float64)  # m
    area: wp.array(dtype=wp.float64)       # of the footprint, m^2
    field: wp.array(dtype=wp.int32)        # which ice field (FloeModel.field): fields never meet


@wp.struct
class Floe:
    """One floe's entries of `Floes` (but the inertia and added mass), in the same units."""

    x: wp.vec3d
    q: wp.quatd
    v: wp.vec3d
    w: wp.vec3d
    mass: wp.float64
    n_sides: int
    radius: wp.float64
    thickness: wp.float64
    area: wp.float64
    field: int


@wp.func
def floe_at(floes: Floes, i: int) -> Floe:
    f = Floe()
    f.x = floes.x[i]
    f.q = floes.q[i]
    f.v = floes.v[i]
    f.w = floes.w[i]
    f.mass = floes.mass[i]
    f.n_sides = int(floes.n_sides[i])
    f.radius = floes.radius[i]
    f.thickness = floes.thickness[i]
    f.area = floes.area[i]
    f.field = floes.field[i]
    return f


@wp.struct
class Loads:
    """What the force kernel leaves for each floe: its load, and the books kept on it."""

    force: wp.array(dtype=wp.vec3d)             # N
    torque: wp.array(dtype=wp.vec3d)            # about the floe's centre, N m
    elastic_energy: wp.array(dtype=wp.float64)  # J: half of each floe pair's, all of a body contact's
    body_power: wp.array(dtype=wp.float64)      # contact forces . the bodies' velocity, W
    max_depth: wp.array(dtype=wp.float64)       # deepest geometric overlap, m (see Diagnostics.check)
    n_contacts: wp.array(dtype=wp.int32)
    # The dissipative parts (drag, damping, slip), for the energy books (see `integrate`).
    loss_force: wp.array(dtype=wp.vec3d)        # N
    loss_torque: wp.array(dtype=wp.vec3d)       # N m
    loss_body: wp.array(dtype=wp.float64)       # their power with the bodies' velocity, W


@wp.struct
class Load:
    """One floe's entries of `Loads`, summed stage by stage (a new one is all zero)."""

    force: wp.vec3d
    torque: wp.vec3d
    elastic_energy: wp.float64
    body_power: wp.float64
    max_depth: wp.float64
    n_contacts: int
    loss_force: wp.vec3d
    loss_torque: wp.vec3d
    loss_body: wp.float64


@wp.func
def load_of(loads: Loads, i: int) -> Load:
    """Floe i's Load as `store_load` left it."""
    load = Load()
    load.force = loads.force[i]
    load.torque = loads.torque[i]
    load.elastic_energy = loads.elastic_energy[i]
    load.body_power = loads.body_power[i]
    load.max_depth = loads.max_depth[i]
    load.n_contacts = loads.n_contacts[i]
    load.loss_force = loads.loss_force[i]
    load.loss_torque = loads.loss_torque[i]
    load.loss_body = loads.loss_body[i]
    return load


@wp.func
def store_load(loads: Loads, i: int, load: Load):
    loads.force[i] = load.force
    loads.torque[i] = load.torque
    loads.elastic_energy[i] = load.elastic_energy
    loads.body_power[i] = load.body_power
    loads.max_depth[i] = load.max_depth
    loads.n_contacts[i] = load.n_contacts
    loads.loss_force[i] = load.loss_force
    loads.loss_torque[i] = load.loss_torque
    loads.loss_body[i] = load.loss_body


@wp.struct
class ContactHistory:
    """The contacts one step leaves for the next, per floe: its tangential springs (the step
    reads the old history and writes the new; the two swap every step)."""

    nb_id: wp.array2d(dtype=wp.int32)      # the neighbour in each of MAX_NEIGHBOURS slots, -1: none
    nb_xi: wp.array2d(dtype=wp.vec3d)      # that pair's tangential spring, m
    nb_up: wp.array2d(dtype=wp.int32)      # its direction: floe_contact's UP_PLANE, UP_B_ABOVE, UP_A_ABOVE
    nb_d0: wp.array2d(dtype=wp.float64)    # its start-depth offset (see floe_contact), m
    bs_body: wp.array2d(dtype=wp.int32)    # the body each of SAMPLES outline points touches, -1: none
    bs_xi: wp.array2d(dtype=wp.vec3d)      # that contact's tangential spring, m
    ft_xi: wp.array(dtype=wp.vec3d)        # the feature-point contact's tangential spring, m
    ed_edge: wp.array(dtype=wp.int32)      # the floe edge of its edge contact (edge_contact), -1: none
    ed_xi: wp.array(dtype=wp.vec3d)        # that contact's tangential spring, m


@wp.func
def forget_contacts(history: ContactHistory, i: int):
    """Floe i remembers no contact (its springs are not read again until rewritten)."""
    for s in range(MAX_NEIGHBOURS):
        history.nb_id[i, s] = -1
    for k in range(SAMPLES):
        history.bs_body[i, k] = -1
    history.ft_xi[i] = wp.vec3d(F0, F0, F0)
    history.ed_edge[i] = -1


@wp.struct
class Selection:
    """Which floes a step's launch computes: the awake ones, and within a long step only those
    on the short step (see `culling`); over every floe, or over a listed few."""

    awake: wp.array(dtype=wp.int32)    # 0: asleep (or frozen)
    fine: wp.array(dtype=wp.int32)     # 1: on the short step
    fine_only: int                     # 1: a short step inside a long one
    ids: wp.array(dtype=wp.int32)      # the listed floes: their count, then their ids
    use_ids: int                       # 1: over the listed floes only


@wp.func
def selected_floe(selection: Selection, tid: int) -> int:
    """Thread tid's floe: tid, or in a launch over the list its tid-th (-1 past its end)."""
    if selection.use_ids == 1:
        if tid >= selection.ids[0]:
            return -1
        return selection.ids[tid + 1]
    return tid


@wp.func
def skipped(selection: Selection, i: int) -> bool:
    """Floe i is left out of this step: asleep, or a free floe between its long steps."""
    return selection.awake[i] == 0 or (selection.fine_only == 1 and selection.fine[i] == 0)


def struct_from(struct, source=None, **fields):
    """A `struct` (a @wp.struct type) filled field by field: from `fields`, else from the item
    (a dict of arrays) or attribute (an object holding them) of `source` of the same name."""
    unknown = set(fields) - set(struct.vars)
    if unknown:
        raise TypeError(f"{struct.key} has no field {sorted(unknown)}")
    out = struct()
    for name in struct.vars:
        if name in fields:
            value = fields[name]
        elif isinstance(source, Mapping):
            value = source[name]
        else:
            value = getattr(source, name)
        setattr(out, name, value)
    return out
