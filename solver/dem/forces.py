"""The floe DEM's force kernels: one thread per floe finds its floe pairs and evaluates each
pair once, by the lower floe (`floe_pairs`); then one thread per floe gathers every force
on its floe, stage by stage (weight, water, floe contacts, body contacts), in float64.

The gather needs no atomics on floe forces, which keeps runs deterministic; only the
reactions on rigid bodies are summed with atomics, which the module's deterministic mode
makes repeatable.
"""

import warp as wp

from .body_contact import Bodies, Reactions, add_body_contacts
from .constants import F0, KERNEL_OPTIONS
from .contact_law import ContactLaw
from .floe_arrays import (
    ContactHistory,
    Floes,
    Load,
    Loads,
    Selection,
    floe_at,
    forget_contacts,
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
def floe_forces(
    floes: Floes, water_velocity: wp.array(dtype=wp.vec3d), water_surface: wp.array(dtype=wp.vec3d),
    external_force: wp.array(dtype=wp.vec3d), selection: Selection, computed: wp.array(dtype=wp.int32),
    grid: wp.uint64, query_radius: float, law: ContactLaw, water: Water, dt: wp.float64,
    old_history: ContactHistory, new_history: ContactHistory, store: PairStore, bodies: Bodies,
    loads: Loads, reactions: Reactions,
):
    """Each selected floe's load (`loads`) and its bodies' reactions: its weight, the external
    force (N), the water's load (water_velocity at the floe, m/s; water_surface its surface
    plane, see water.add_column), its contacts with floes within query_radius (m) and
    with the bodies (the floe pairs from `store`, see `floe_pairs`); the contact springs
    from old_history into new_history. `computed` marks the floes computed at the last step."""
    i = selected_floe(selection, wp.tid())
    if i < 0:
        return
    if skipped(selection, i):
        # At rest in equilibrium, touching nothing: no force to compute (see `sleep`); or a
        # free floe between its long steps (see `classify`): it touches nothing either.
        # On the first skipped step its outputs and both contact histories are cleared
        # (a later step must not read a stale spring); after that nothing is written.
        if computed[i] == 1:
            computed[i] = 0
            store_load(loads, i, Load())
            forget_contacts(new_history, i)
            forget_contacts(old_history, i)
        return
    computed[i] = 1
    floe = floe_at(floes, i)
    load = Load()
    load.force = wp.vec3d(F0, F0, -floe.mass * water.g) + external_force[i]
    load = add_water(load, water, floe, water_velocity[i], water_surface[i])
    load = add_floe_contacts(load, i, floes, grid, query_radius, law, dt, old_history,
                             new_history, store, selection)
    load = add_body_contacts(load, i, floe, bodies, law, dt, old_history, new_history, reactions)
    store_load(loads, i, load)


def eval_floe_forces(device, dim: int, floes: Floes, water_velocity: wp.array,
                     water_surface: wp.array, external_force: wp.array, selection: Selection,
                     computed: wp.array, grid: wp.HashGrid, query_radius: float, law: ContactLaw,
                     water: Water, dt: float, old_history: ContactHistory, new_history: ContactHistory,
                     store: PairStore, bodies: Bodies, loads: Loads, reactions: Reactions,
                     shared_pairs: bool = True) -> None:
    """Launch `floe_pairs` (unless not shared_pairs: then every floe evaluates its pairs by
    itself, from a store left empty), then `floe_forces`, over dim threads (every floe, or
    the listed ones of `selection`), with the neighbours in `grid` and the step dt (s)."""
    if shared_pairs:
        wp.launch(floe_pairs, dim=dim, device=device, inputs=[
            floes, selection, grid.id, query_radius, law, wp.float64(dt), old_history, store])
    wp.launch(floe_forces, dim=dim, device=device, inputs=[
        floes, water_velocity, water_surface, external_force, selection, computed, grid.id,
        query_radius, law, water, wp.float64(dt), old_history, new_history, store, bodies, loads,
        reactions])
