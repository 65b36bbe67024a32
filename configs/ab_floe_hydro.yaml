# A/B of the floes' heave added mass and projected form-drag width (issue 17 item 4): the
# S square field and the R 35 deg turn of configs/paper.yaml with the new water physics
# (the schema's defaults) and the old (no added mass, form drag on 2 R), on three paired
# fields each (realization k of a case's -new and -old is one field: same ice section).
# The result: docs/validation.md#floe-added-mass-and-drag. Every key:
# solver/config/config.schema.yaml.
#
#   snakemake --cores 2 --configfile configs/ab_floe_hydro.yaml
#   python benchmarks/ab_paired_differences.py results/ab_floe_hydro/summary.nc

study: ab_floe_hydro
description: >
  The floes' heave added mass and projected form-drag width against the old water physics,
  on the S square field and the R 35 deg turn, three paired fields each.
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
  water: {floe_heave_added_mass: true, form_drag_width: projected}
  dem: {time_step_safety: 0.2, freeze_beyond_hull_m: 4.0}
  manoeuvre:
    mode: turn
    approach_speed_m_s: 1.22
    rudder_angle_deg: 35
    rudder_rate_deg_s: 7
    rudder_start_s: 13

cases:
  rudder-35deg-new:
    description: The R 35 deg turn, new water physics.
  rudder-35deg-old:
    description: The R 35 deg turn, old water physics.
    water: {floe_heave_added_mass: false, form_drag_width: circumradius}
  S-square-new:
    description: "S square field (configs/paper.yaml's shape sweep), new water physics."
    ice: &s_field
      side_m: null
      area_m2: 0.042
      thickness_m: 0.02
      concentration: 0.10
      region: {kind: field, x_min_m: -6.0, x_max_m: 58.0, y_min_m: -44.0, y_max_m: 6.0}
  S-square-old:
    description: "S square field, old water physics."
    ice: *s_field
    water: {floe_heave_added_mass: false, form_drag_width: circumradius}
