# The reference study (see shared STUDY.md): a polar transport ship (model scale 1:29.508)
# turning through brash ice, after "An investigation of ice resistance and turning ability
# for polar ships in brash ice areas using CFD-DEM integrated approach" (STAR-CCM+ CFD-DEM,
# HSVA ice-tank data). Cases V1, V2, S, E and R; units are in the key names (SI, model scale).
#
# Earth frame: x along the approach course, y to port, z up; origin at the ship's midship
# point on the waterline at t = 0. A starboard turn (positive rudder) goes towards -y.
#
# Run it:   snakemake --cores 2            (this is the default config)
# One case: python -m solver cases configs/paper.yaml --show V1 > v1.yaml
#           python -m solver inject v1.yaml -o v1-ice.nc

study: paper
description: >
  Reference study: V1 channel tow, V2 open-water turn, S floe-shape sweep, E modulus sweep,
  R rudder sweep, each at model scale.
realizations: 1

# The base case is the R field (square floes 0.4 m, 40 %), turning at 35 deg. Every case
# below overrides parts of it.
base:
  ice:
    shape: square
    side_m: 0.4                 # 11.8 m full scale
    thickness_m: 0.0492         # 1.452 m full scale
    concentration: 0.40
    orientation_spread_deg: 360  # brash: floes turned at random
    # The field holds the whole 35 deg turn: the ship starts at x = 0, runs ~16 m on the
    # approach (13 s at 1.22 m/s), then turns to starboard on a circle of tactical diameter
    # ~37 m (V2), so the path spans x ~ -4..45 m and y ~ +1..-42 m with the hull's half
    # length around it. 56 m x 54 m = 3024 m2 holds 3024 * 0.40 / 0.16 = 7560 floes of
    # 0.4 m at 40 %, the study's "about 7 540 floes" (which implies 3016 m2). Wider turns
    # (15 and 25 deg rudder) may run out of this field before 180 deg of heading; the
    # study's floe count does not allow a larger field.
    region:
      kind: field
      x_min_m: -6.0
      x_max_m: 50.0
      y_min_m: -48.0
      y_max_m: 6.0
    # Kept clear around the hull at the start (Lpp 7.571 m, B 1.093 m, midship at 0).
    ice_free_patch: {x_min_m: -4.5, x_max_m: 4.5, y_min_m: -1.0, y_max_m: 1.0}
  # Contact parameters are stated only for V1; S and R use V1's (the study states none).
  contact:
    model: linear
    stiffness_from: spring
    normal_stiffness_N_m: 1000
    youngs_modulus_MPa: 290
    poisson_ratio: 0.3
    friction_ice_hull: 0.1      # Finnish-Swedish Ice Class Rules value
  ship: {}                      # the reference ship: the schema's defaults (STUDY.md)
  # The DEM step: 0.2 / omega_max, 0.1 of the stability limit 2 / omega_max and about 11
  # steps per contact. The two half-step cases below check it (at 0.1 before this
  # study's runs, V1 and the R 35 deg turn moved by 0.6 % and 1.6 % at half the step);
  # so did E 203.3 MPa, the stiffest: tactical diameter 37.214 m and steady speed 0.8346
  # m/s at 0.2, 37.21 m and 0.834 m/s at 0.1 (and 37.220 m, 0.8350 m/s at 0.4). Twice
  # the step is too long for V1: at 0.4 (5 ms) its plateau fell 8.6 %, 37.81 +- 0.23 N
  # against 41.38 +- 0.20 N at 0.2 (CPU; 38.0 against 40.8 N on an H100).
  #
  # The far field frozen: floes more than 4 m (about half a hull length) from the hull's
  # waterline rectangle are held still and no longer stepped, and let go when the hull
  # comes back within 4 m. A turn's wake keeps drifting at about 1 cm/s and never comes
  # to rest; in the R 35 deg turn the floes stepped grew from 1 200 at 30 s to 3 700 at
  # the end, 2 600 of them more than 4 m from the hull. Frozen, the R 35 deg turn ran in
  # 120 s instead of 456 s (CPU) and gave tactical diameter 31.78 m, steady speed 0.522
  # m/s and ice resistance 34.9 +- 3.6 N; the same code unfrozen on the same CPU gave
  # 31.84 m, 0.523 m/s and 34.9 +- 3.2 N in 520 s (-0.2 % frozen; other unfrozen runs:
  # 31.11 m before the sleep-check change, 32.17 m on an H100; three ice fields frozen
  # spread by 2 %, 31.12 to 32.34 m).
  dem: {time_step_safety: 0.2, freeze_beyond_hull_m: 4.0}
  manoeuvre:
    mode: turn
    approach_speed_m_s: 1.22    # prescribed until the rudder starts, then self-propelled
    rudder_angle_deg: 35
    rudder_rate_deg_s: 7
    rudder_start_s: 13

cases:
  V1: &V1
    reference_case: V1
    description: Towed straight through a brash channel at constant speed (HSVA test).
    ice:
      shape: square
      side_m: 0.067778
      thickness_m: 0.049207
      concentration: 0.6522
      # "Neatly spread": an aligned lattice, lightly jittered (two Monte Carlo sweeps).
      orientation_spread_deg: 0
      packing: {method: lattice, relax_sweeps: 2, jitter: 0.5}
      # The channel's width and walls are not stated: the one thing (with at most one
      # ice-water coefficient) STUDY.md lets us fit to the HSVA resistance, 42.414 N.
      # Mean resistance, +- its batch-means standard error, by width (CPU runs of
      # benchmarks/case_timing.py --set ice.region.width_m=W --set ice.region.walls=B):
      #   2.2 m, no walls: 16.6 +- 0.23 N (floes escape sideways; the hull flow helps them)
      #   1.8 m, walls:    stopped at 41 s (floes jammed between hull and wall blew up)
      #   2.2 m, walls:    168 +- 10.2 N
      #   2.8 m, walls:    87.5 +- 3.9 N
      #   3.4 m, walls:    56.1 +- 2.1 N
      # (those over 17-42 s of a 20 m channel, before floes could raft; the next with
      # rafting and the hull flow's sources smoothed near the hull)
      #   3.8 m, walls:    36.3 +- 1.24 N over 17-42 s (half the step: 36.1 +- 1.09 N)
      # Those windows were not steady. Towed for 100 s through a 48 m channel, the
      # resistance keeps rising while brash piles up ahead of the bow between the walls,
      # and levels off only from about 60 s (bow 30 m in). 10 s means from 17 s on:
      #   3.65 m: 34.6 40.3 43.7 46.2 47.6 49.2 49.2 48.7 N (17-100 s: 44.9 +- 1.58 N)
      #   3.7 m:  34.4 38.8 41.5 44.2 46.3 47.7 48.0 48.5 N (17-100 s: 43.7 +- 1.56 N)
      # Over the plateau, 60-100 s: 48.42 +- 0.39 N at 3.65 m and 47.58 +- 0.31 N at
      # 3.7 m, 14 % and 12 % above HSVA, -17 N per m of width (+-10 N/m from the errors);
      # over 17-47 s the same runs give 39.0 and 37.7 N against 36.3 N at 3.8 m, -18 N/m.
      # On that slope 42.4 N falls near 4.0 m; 3.95 m is the width run here. A study run
      # towed 110 s gave 41.38 +- 0.20 N over 60-110 s (-2.4 % against HSVA; 10 s means
      # 40.9 40.8 41.7 41.9 41.6 N from 60 s) and 41.82 +- 0.25 N at half the step
      # (+1.1 %); over 60-90 s the same runs give 41.13 +- 0.25 and 41.44 +- 0.33 N (the
      # 90 s tow of the fresh-clone study run of c8f166e: -3.0 % and +0.7 % at half the
      # step), and an H100 40.33 +- 0.28 N (-4.9 %; another rounding, another jam).
      # Plateau by width (H100 runs of the 110 s tow, means of the 10 s means over
      # 57-107 s): 3.85 m 43.98 N, 3.95 m 40.78 N, 4.05 m 39.62 N, -22 N per m of width.
      # The channel: 53 m ahead of the bow (at x = 3.79 m at t = 0) holds the pile that
      # the bow pushes 4-8 m ahead of it; the tow lasts 90 s at 0.474 m/s and is averaged
      # over the plateau, 60-90 s (14 m of channel, 2 hull lengths, standard error 0.6 %).
      region: {kind: channel, width_m: 3.95, length_m: 53.0, start_x_m: 4.0, walls: true}
      ice_free_patch: null
    manoeuvre: {mode: tow, tow_speed_m_s: 0.474, duration_s: 90, averaging_start_s: 60}
    # The wake behind the stern drifts back into the track between the walls at a few
    # mm/s and never comes to rest; stepping all of it made a run's cost grow with the
    # square of its length. Floes 3 m (0.4 Lpp) behind the stern are frozen instead: at
    # 3.8 m over 17-42 s that gave 36.44 +- 1.09 N against 36.28 +- 1.24 N unfrozen, a
    # difference of 0.4 %, an eighth of a standard error. The base case's freeze beyond
    # 4 m of the hull is off here: the pile ahead of the bow reaches 8 m.
    dem: {freeze_behind_stern_m: 3.0, freeze_beyond_hull_m: null}
  V2:
    reference_case: V2
    description: 35 deg turning circle in open water.
    ice: null
  # Time-step convergence (the study's grid study, here the DEM step): V1 and the R 35 deg
  # turn again at half the step. The summary's resistance and tactical diameter of these
  # against V1 and rudder-35deg are the check. V1's step is 2.5 ms at time_step_safety
  # 0.2 and 1.25 ms at 0.1. The R field's is 5 ms at both 0.2 and 0.1 (its heave sets it,
  # capped at half the 10 ms coupling interval), so its half is time_step_safety 0.05,
  # 2.5 ms. The fresh-clone study run of c8f166e: tactical diameter 31.78 m at 5 ms and
  # 31.83 m at 2.5 ms (+0.17 %); V1 41.13 +- 0.25 N and 41.44 +- 0.33 N (+0.7 %).
  V1-half-step:
    <<: *V1
    reference_case: ""
    description: V1 at half the DEM time step (convergence check).
    dem: {freeze_behind_stern_m: 3.0, freeze_beyond_hull_m: null, time_step_safety: 0.1}
  rudder-35deg-half-step:
    description: The R 35 deg turn at half the DEM time step (convergence check).
    dem: {time_step_safety: 0.05}

sweeps:
  openwater:
    description: Open-water turns at 15 and 25 deg, the baselines of the R sweep's speed loss.
    overrides: {ice: null}
    parameters:
      manoeuvre.rudder_angle_deg: [15, 25]
  shape:
    description: "S: floe shape at 10 % cover, 0.02 m thick, 0.042 m2 per floe."
    reference_case: "S-{ice.shape}"
    overrides:
      ice: {side_m: null, area_m2: 0.042, thickness_m: 0.02, concentration: 0.10}
    parameters:
      ice.shape: [circle, square, triangle]
  modulus:
    description: "E: Young's modulus (model-scale values for 1, 4, 6 GPa); stiffness from E."
    reference_case: "E-{contact.youngs_modulus_MPa}"
    overrides:
      ice: {shape: circle, side_m: null, diameter_m: 0.2314, thickness_m: 0.02, concentration: 0.10}
      contact: {stiffness_from: modulus}
    parameters:
      contact.youngs_modulus_MPa: [33.889, 133.556, 203.335]
  rudder:
    description: "R: rudder angle in the 40 % field of 0.4 m square floes."
    reference_case: "R-{manoeuvre.rudder_angle_deg}"
    parameters:
      manoeuvre.rudder_angle_deg: [15, 25, 35]
