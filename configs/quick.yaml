# A tiny study of the same shape as paper.yaml (named cases plus shape, modulus and rudder
# sweeps), small enough for the tests: fields of a few hundred floes. Not physics: use
# paper.yaml for answers. Every key: solver/config/config.schema.yaml; how a study is
# built: README.md#writing-a-study
#
#   snakemake --cores 2 --configfile configs/quick.yaml

study: quick
description: Tiny version of the reference study, for tests and trying things out.
realizations: 1

base:
  ice:
    shape: square
    side_m: 0.4
    thickness_m: 0.0492
    concentration: 0.40
    orientation_spread_deg: 360
    region: {kind: field, x_min_m: -5.0, x_max_m: 15.0, y_min_m: -4.0, y_max_m: 2.0}  # 120 m2 ahead of the ship: 300 floes
    ice_free_patch: {x_min_m: -4.5, x_max_m: 4.5, y_min_m: -1.0, y_max_m: 1.0}
  contact:
    normal_stiffness_N_m: 1000
    friction_ice_hull: 0.1
  manoeuvre:
    mode: turn
    rudder_angle_deg: 35
    rudder_start_s: 3           # short runs: a smoke test of every stage, not a turning circle
    duration_s: 12
  output: {interval_s: 0.2, snapshot_interval_s: 5}
  flow: {panels_length: 40, panels_girth: 4}   # coarse flow panels: fast set-up

cases:
  V1:
    reference_case: V1
    ice:
      side_m: 0.067778
      thickness_m: 0.049207
      concentration: 0.6522
      orientation_spread_deg: 0
      packing: {method: lattice, relax_sweeps: 2, jitter: 0.5}
      region: {kind: channel, width_m: 2.0, length_m: 1.5, start_x_m: 4.0}  # 3 m2: 426 floes
      ice_free_patch: null
    manoeuvre: {mode: tow, tow_speed_m_s: 0.474, duration_s: 4, averaging_start_s: 1.5}
  V2:
    reference_case: V2
    ice: null

sweeps:
  shape:
    reference_case: "S-{ice.shape}"
    overrides:
      ice: {side_m: null, area_m2: 0.042, thickness_m: 0.02, concentration: 0.10}
    parameters:
      ice.shape: [circle, square, triangle]
  modulus:
    reference_case: "E-{contact.youngs_modulus_MPa}"
    overrides:
      manoeuvre: {duration_s: 1.0, rudder_start_s: 0.3}   # stiff contacts, short steps: a smoke test
      ice: {shape: circle, side_m: null, diameter_m: 0.2314, thickness_m: 0.02, concentration: 0.10}
      contact: {stiffness_from: modulus}
    parameters:
      contact.youngs_modulus_MPa: [33.889, 203.335]
  rudder:
    reference_case: "R-{manoeuvre.rudder_angle_deg}"
    parameters:
      manoeuvre.rudder_angle_deg: [15, 35]
