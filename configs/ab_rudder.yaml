# A/B of the ship's calibration (issue 17, item 5): the rule-sized rudder with N'_r and X'_vr
# fitted to V2 (the schema's defaults) against the previous calibration (a rudder of 1/220
# of L T fitted with X'_vr, N'_r Kijima's), on S-square and the R 35 deg turn, 3 paired
# fields each. What it gave: docs/validation.md#a-rudder-of-a-real-size. Every key:
# solver/config/config.schema.yaml.
#
#   snakemake --cores 2 --configfile configs/ab_rudder.yaml

study: ab_rudder
description: >
  The ship's open-water calibration, previous (small rudder) against current (DNV's
  minimum rudder), on S-square and R 35 deg, 3 paired fields.
realizations: 3

# The paper study's base case (YAML anchors do not cross files): the R field, turning at
# 35 deg. Keep it equal to configs/paper.yaml's.
base:
  ice:
    shape: square
    side_m: 0.4
    thickness_m: 0.0492
    concentration: 0.40
    orientation_spread_deg: 360
    region: {kind: field, x_min_m: -6.0, x_max_m: 70.0, y_min_m: -60.0, y_max_m: 6.0}
    ice_free_patch: {x_min_m: -4.5, x_max_m: 4.5, y_min_m: -1.0, y_max_m: 1.0}
  contact:
    model: linear
    stiffness_from: spring
    normal_stiffness_N_m: 1000
    youngs_modulus_MPa: 290
    poisson_ratio: 0.3
    friction_ice_hull: 0.1
  ship: {}
  dem: {time_step_safety: 0.2, freeze_beyond_hull_m: 4.0}
  manoeuvre:
    mode: turn
    approach_speed_m_s: 1.22
    rudder_angle_deg: 35
    rudder_rate_deg_s: 7
    rudder_start_s: 13

# Each sweep goes from the previous calibration to the current one, so a difference is
# current - previous, paired over the 3 fields. A sweep parameter is one dotted key, so each
# calibration is given whole as the MMG coefficients it sets (ship.mmg replaces what
# ship.rudder, ship.n_r and ship.x_vr would give): the rudder area, Fujii's lift slope of
# its aspect ratio (span 0.338 m), N'_r and X'_vr, as solver.ship.build makes them from
# each calibration's ship section (full float precision: the current one is the schema's
# defaults bit for bit).
sweeps:
  r35_calibration:
    description: "R 35 deg: previous calibration -> rule-sized rudder."
    id: "rudder-35deg-rudder-{ship.mmg.rudder_area_m2}m2"
    parameters:
      ship.mmg:
        # rudder 0.0155255 m2, ship.n_r null (Kijima's), ship.x_vr -0.308879
        - &previous {rudder_area_m2: 0.0155255, f_alpha: 4.694548449779664,
                     n_r: -0.050140904121125804, x_vr: -0.308879}
        # the schema's defaults: rudder 0.0519363 m2 (DNV), ship.n_r -0.0748412, ship.x_vr -0.388874
        - &current {rudder_area_m2: 0.0519363, f_alpha: 3.030349089201059, n_r: -0.0748412,
                    x_vr: -0.388874}
  square_calibration:
    description: "S-square: previous calibration -> rule-sized rudder."
    id: "shape-square-rudder-{ship.mmg.rudder_area_m2}m2"
    overrides:                  # configs/paper.yaml's shape sweep, square floes
      ice:
        shape: square
        side_m: null
        area_m2: 0.042
        thickness_m: 0.02
        concentration: 0.10
        region: {kind: field, x_min_m: -6.0, x_max_m: 58.0, y_min_m: -44.0, y_max_m: 6.0}
    parameters:
      ship.mmg: [*previous, *current]
