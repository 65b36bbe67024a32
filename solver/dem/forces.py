"""The floe DEM's force kernels: one thread per floe finds its floe pairs and evaluates each
pair once, by the lower floe (`floe_pairs`); then one thread per floe gathers every force
on its floe, stage by stage (weight, water, floe contacts, body contacts), in float64: in
one launch (`floe_forces`), or staged (Stepper.set_staged_forces), one launch a stage after
one thread per outline point has found its hold on the bodies (`floes_mesh_reach`,
`outline_holds`), with the same functions in the same order.

The gather needs no atomics on floe forces, which keeps runs deterministic; only the
reactions on rigid bodies are summed with atomics, which the module's deterministic mode
makes repeatable.
"""

import warp as wp

from .body_contact import (
    Bodies,
    Holds,
    Reactions,
    add_body_contacts,
    find_outline_hold,
    mesh_frame_centre,
    mesh_reach,
)
from .constants import F0, KERNEL_OPTIONS, SAMPLES
from .contact_law import ContactLaw
from .floe_arrays import (
    ContactHistory,
    Floe,
    Floes,
    Load,
    Loads,
    Selection,
    floe_at,
    forget_contacts,
    load_of,
    selected_floe,
    skipped,
    store_load,
)
from .floe_contact import PairStore, add_floe_contacts, find_floe_pairs
from .water import Water, add_water

wp.set_module_options(KERNEL_OPTIONS)


@wp.kernel
def floe_pairs(floes: Floes, selection: Selection, grid: wp.uint64, query_radius: float,
               law: ContactLaw, dt: wp.float64, old_history: ContactHistory, store: PairStore):
    """Each selected floe's neighbours within query_radius (m), and its contacts with the
    higher ones, into `store` (see floe_contact.find_floe_pairs)."""
    i = selected_floe(selection, wp.tid())
    if i < 0 or skipped(selection, i):
        return
    find_floe_pairs(i, floes, grid, query_radius, law, dt, old_history, store)


@wp.kernel
def floes_mesh_reach(floes: Floes, selection: Selection, bodies: Bodies, holds: Holds):
    """Whether the mesh may be within reach of each selected floe (see body_contact.Holds)."""
    i = selected_floe(selection, wp.tid())
    if i < 0 or skipped(selection, i):
        return
    floe = floe_at(floes, i)
    holds.mesh_near[i] = mesh_reach(i, floe, bodies, mesh_frame_centre(floe, bodies), holds)


@wp.kernel
def outline_holds(floes: Floes, selection: Selection, bodies: Bodies, holds: Holds):
    """Each selected floe's outline points' holds on the bodies, one thread a point (the
    launch is (floes, SAMPLES); see body_contact.Holds)."""
    slot, k = wp.tid()
    i = selected_floe(selection, slot)
    if i < 0 or skipped(selection, i):
        return
    find_outline_hold(i, k, floe_at(floes, i), bodies, holds)


@wp.func
def computed_floe(selection: Selection, tid: int, computed: wp.array(dtype=wp.int32),
                  loads: Loads, old_history: ContactHistory, new_history: ContactHistory) -> int:
    """Thread tid's floe, marked in `computed`, where this step computes its load; -1 past
    the list's end or where the floe is left out (see `skipped`): at rest in equilibrium,
    touching nothing, no force to compute (see `sleep`); or a free floe between its long
    steps (see `classify`): it touches nothing either. On the first skipped step its
    outputs and both contact histories are cleared (a later step must not read a stale
    spring); after that nothing is written."""
    i = selected_floe(selection, tid)
    if i < 0:
        return -1
    if skipped(selection, i):
        if computed[i] == 1:
            computed[i] = 0
            store_load(loads, i, Load())
            forget_contacts(new_history, i)
            forget_contacts(old_history, i)
        return -1
    computed[i] = 1
    return i


@wp.func
def weight_and_water(floe: Floe, external_force: wp.vec3d, water: Water, u_water: wp.vec3d,
                     surface: wp.vec3d) -> Load:
    """The floe's load before its contacts: its weight, the external force (N), the water's
    load (u_water at the floe, m/s; surface its surface plane, see water.add_column)."""
    load = Load()
    load.force = wp.vec3d(F0, F0, -floe.mass * water.g) + external_force
    return add_water(load, water, floe, u_water, surface)


@wp.kernel
def floe_forces(
    floes: Floes, water_velocity: wp.array(dtype=wp.vec3d), water_surface: wp.array(dtype=wp.vec3d),
    external_force: wp.array(dtype=wp.vec3d), selection: Selection, computed: wp.array(dtype=wp.int32),
    grid: wp.uint64, query_radius: float, law: ContactLaw, water: Water, dt: wp.float64,
    old_history: ContactHistory, new_history: ContactHistory, store: PairStore, bodies: Bodies,
    holds: Holds, loads: Loads, reactions: Reactions,
):
    """Each selected floe's load (`loads`) and its bodies' reactions, in one thread: its
    weight and the water's load (`weight_and_water`), its contacts with floes within
    query_radius (m) and with the bodies (the floe pairs from `store`, see `floe_pairs`; the
    outline points' holds from `holds`, see `outline_holds`); the contact springs from
    old_history into new_history. `computed` marks the floes computed at the last step.
    Staged, the three stages are launched one after another instead (`floe_water_stage`,
    `floe_contact_stage`, `body_contact_stage`)."""
    i = computed_floe(selection, wp.tid(), computed, loads, old_history, new_history)
    if i < 0:
        return
    floe = floe_at(floes, i)
    load = weight_and_water(floe, external_force[i], water, water_velocity[i], water_surface[i])
    load = add_floe_contacts(load, i, floes, grid, query_radius, law, dt, old_history,
                             new_history, store, selection)
    load = add_body_contacts(load, i, floe, bodies, holds, law, dt, old_history, new_history,
                             reactions)
    store_load(loads, i, load)


@wp.kernel
def floe_water_stage(
    floes: Floes, water_velocity: wp.array(dtype=wp.vec3d), water_surface: wp.array(dtype=wp.vec3d),
    external_force: wp.array(dtype=wp.vec3d), selection: Selection, computed: wp.array(dtype=wp.int32),
    water: Water, old_history: ContactHistory, new_history: ContactHistory, loads: Loads,
):
    """`floe_forces`' first stage: the skipped floes, and the others' weight and water."""
    i = computed_floe(selection, wp.tid(), computed, loads, old_history, new_history)
    if i < 0:
        return
    store_load(loads, i, weight_and_water(floe_at(floes, i), external_force[i], water,
                                          water_velocity[i], water_surface[i]))


@wp.kernel
def floe_contact_stage(floes: Floes, selection: Selection, grid: wp.uint64, query_radius: float,
                       law: ContactLaw, dt: wp.float64, old_history: ContactHistory,
                       new_history: ContactHistory, store: PairStore, loads: Loads):
    """`floe_forces`' second stage: the floe contacts added to the load so far."""
    i = selected_floe(selection, wp.tid())
    if i < 0 or skipped(selection, i):
        return
    store_load(loads, i, add_floe_contacts(load_of(loads, i), i, floes, grid, query_radius, law,
                                           dt, old_history, new_history, store, selection))


@wp.kernel
def body_contact_stage(floes: Floes, selection: Selection, law: ContactLaw, dt: wp.float64,
                       old_history: ContactHistory, new_history: ContactHistory, bodies: Bodies,
                       holds: Holds, loads: Loads, reactions: Reactions):
    """`floe_forces`' last stage: the body contacts added to the load so far."""
    i = selected_floe(selection, wp.tid())
    if i < 0 or skipped(selection, i):
        return
    store_load(loads, i, add_body_contacts(load_of(loads, i), i, floe_at(floes, i), bodies, holds,
                                           law, dt, old_history, new_history, reactions))


def eval_floe_forces(device, dim: int, floes: Floes, water_velocity: wp.array,
                     water_surface: wp.array, external_force: wp.array, selection: Selection,
                     computed: wp.array, grid: wp.HashGrid, query_radius: float, law: ContactLaw,
                     water: Water, dt: float, old_history: ContactHistory, new_history: ContactHistory,
                     store: PairStore, bodies: Bodies, holds: Holds, loads: Loads,
                     reactions: Reactions, shared_pairs: bool = True, staged: bool = False) -> None:
    """Launch `floe_pairs` (unless not shared_pairs: then every floe evaluates its pairs by
    itself, from a store left empty), the outline points' holds (where `holds.found`), then
    `floe_forces`, or where `staged` its three stages one launch each, over dim threads
    (every floe, or the listed ones of `selection`), with the neighbours in `grid` and the
    step dt (s)."""
    if shared_pairs:
        wp.launch(floe_pairs, dim=dim, device=device, inputs=[
            floes, selection, grid.id, query_radius, law, wp.float64(dt), old_history, store])
    if holds.found:
        wp.launch(floes_mesh_reach, dim=dim, device=device, inputs=[floes, selection, bodies, holds])
        wp.launch(outline_holds, dim=(dim, SAMPLES), device=device,
                  inputs=[floes, selection, bodies, holds])
    if not staged:
        wp.launch(floe_forces, dim=dim, device=device, inputs=[
            floes, water_velocity, water_surface, external_force, selection, computed, grid.id,
            query_radius, law, water, wp.float64(dt), old_history, new_history, store, bodies,
            holds, loads, reactions])
        return
    wp.launch(floe_water_stage, dim=dim, device=device, inputs=[
        floes, water_velocity, water_surface, external_force, selection, computed, water,
        old_history, new_history, loads])
    wp.launch(floe_contact_stage, dim=dim, device=device, inputs=[
        floes, selection, grid.id, query_radius, law, wp.float64(dt), old_history, new_history,
        store, loads])
    wp.launch(body_contact_stage, dim=dim, device=device, inputs=[
        floes, selection, law, wp.float64(dt), old_history, new_history, bodies, holds, loads,
        reactions])
