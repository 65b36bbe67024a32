"""How much work a case's run is, so that a study's jobs start longest first.

With two jobs on two cores, a study ends when its last job does; started in the order the
config lists them, the longest (the V1 channel) can start last and leave a core idle for a
quarter of an hour. The workflow gives each job this estimate as its Snakemake `priority`;
only the order matters.
"""

from __future__ import annotations

from .dem import calibration
from .ice.injector import check_ice

# Floes within this of the hull (m) are counted as the awake ones, on the long step.
NEAR_HULL_M = 1.0


def work_estimate(case: dict) -> float:
    """Floe-steps of a validated case's run. Two populations, after the stepper's two rates
    (dem.multirate, see solver/dem/calibration.split_interval):

    - the floes of the field over the hull's footprint grown by NEAR_HULL_M on every side
      (the rest mostly sleeps or is frozen) take every long step;
    - the floes touching the hull, those with their centres in a band one circumradius
      wide either side of the waterline's rectangle, take every short (contact) step too.

    Without multirate the short step is the only one. Open water: the ship's steps alone."""
    duration_s = case["manoeuvre"]["duration_s"]
    ship_step_s = case["dem"]["ship_step_s"]
    ice = case.get("ice")
    if ice is None:
        return duration_s / ship_step_s
    shape, region, _, _ = check_ice(ice)
    ship = case["ship"]
    length_m, beam_m, r_m = ship["lpp_m"], ship["beam_m"], shape.circumradius_m
    floes_per_m2 = ice["concentration"] / shape.area_m2
    near_m2 = (length_m + 2 * NEAR_HULL_M) * (beam_m + 2 * NEAR_HULL_M)
    band_m2 = (length_m + 2 * r_m) * (beam_m + 2 * r_m) - max(length_m - 2 * r_m, 0.0) * max(
        beam_m - 2 * r_m, 0.0)
    n_near = floes_per_m2 * min(region.area_m2, near_m2)
    n_touching = floes_per_m2 * min(region.area_m2, band_m2)
    heave = _heave_omega(case, shape)
    short_dt_s, ratio, _ = calibration.split_interval(
        ship_step_s, _contact_step_s(case, shape, heave), heave, case["dem"]["time_step_safety"],
        case["dem"]["multirate"])
    long_steps = duration_s / (short_dt_s * ratio)
    short_steps = duration_s / short_dt_s
    return n_near * long_steps + n_touching * (short_steps - long_steps)


def _heave_omega(case: dict, shape) -> float:
    """The floes' heave frequency with their added mass (rad/s)."""
    ice, water = case["ice"], case["water"]
    a33 = (calibration.heave_added_mass(water["density_kg_m3"], shape.area_m2)
           if water["floe_heave_added_mass"] else 0.0)
    return float(calibration.heave_omega(water["density_kg_m3"], ice["density_kg_m3"],
                                         ice["thickness_m"], a33 / shape.area_m2))


def _contact_step_s(case: dict, shape, heave_omega: float) -> float:
    """The DEM's contact step (s): dem.time_step_s, or time_step_safety over the highest of
    the contact and heave (heave_omega, rad/s) frequencies (solver/dem/calibration.time_step)."""
    if case["dem"]["time_step_s"]:
        return case["dem"]["time_step_s"]
    ice, contact = case["ice"], case["contact"]
    h = ice["thickness_m"]
    mass = ice["density_kg_m3"] * shape.area_m2 * h
    k_floe, k_body = calibration.normal_stiffnesses(
        contact["model"], contact["stiffness_from"], contact["normal_stiffness_N_m"],
        contact["youngs_modulus_MPa"] * 1e6, contact["poisson_ratio"], h)
    k = calibration.max_stiffness(contact["model"], k_floe, k_body, shape.circumradius_m, h)
    return calibration.time_step(mass, k, heave_omega, case["dem"]["time_step_safety"])
