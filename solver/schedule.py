"""How much work a case's run is, so that a study's jobs start longest first.

With two jobs on two cores, a study ends when its last job does; started in the order the
config lists them, the longest (the stiff E floes, the V1 channel) can start last and
leave a core idle for a quarter of an hour. The workflow gives each job this estimate as
its Snakemake `priority`; only the order matters.
"""

from __future__ import annotations

from .dem import calibration
from .dem.model import heave_added_mass
from .ice.injector import check_ice

# Floes within this of the hull (m) are counted as the ones on the contact step.
NEAR_HULL_M = 1.0


def work_estimate(case: dict) -> float:
    """Floe-steps of a validated case's run on the contact step: the floes of the field that
    cover the hull's footprint grown by NEAR_HULL_M on every side (the rest of the field
    mostly sleeps or takes the long step) times the DEM steps of the whole duration (the
    contact step, time_step_safety over the highest of the contact and heave frequencies,
    at most half the coupling interval). Open water: the ship's steps alone."""
    duration_s = case["manoeuvre"]["duration_s"]
    ship_step_s = case["dem"]["ship_step_s"]
    ice = case.get("ice")
    if ice is None:
        return duration_s / ship_step_s
    shape, region, _, _ = check_ice(ice)
    ship = case["ship"]
    near_m2 = (ship["lpp_m"] + 2 * NEAR_HULL_M) * (ship["beam_m"] + 2 * NEAR_HULL_M)
    n_floes = ice["concentration"] * min(region.area_m2, near_m2) / shape.area_m2
    h = ice["thickness_m"]
    mass = ice["density_kg_m3"] * shape.area_m2 * h
    contact = case["contact"]
    k_floe, k_body = calibration.normal_stiffnesses(
        contact["model"], contact["stiffness_from"], contact["normal_stiffness_N_m"],
        contact["youngs_modulus_MPa"] * 1e6, contact["poisson_ratio"], h)
    k = calibration.max_stiffness(contact["model"], k_floe, k_body, shape.circumradius_m, h)
    water = case["water"]
    a33 = heave_added_mass(water["density_kg_m3"], shape.area_m2) if water["floe_heave_added_mass"] else 0.0
    heave = float(calibration.heave_omega(water["density_kg_m3"], ice["density_kg_m3"], h,
                                          a33 / shape.area_m2))
    dt = case["dem"]["time_step_s"] or calibration.time_step(
        mass, k, heave, case["dem"]["time_step_safety"])
    return n_floes * duration_s / min(dt, 0.5 * ship_step_s)
