$schema: "https://json-schema.org/draft/2020-12/schema"
title: Study configuration
description: >
  A study: a base case, named single cases and sweeps, each case overriding the base.
  Units are in the key names (SI unless the name says otherwise). Defaults are filled
  from this schema. `$defs/case` is the schema of one case, as `python -m solver` reads it.
type: object
additionalProperties: false
required: [study, base]
properties:
  study:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_-]*$"
    description: Study name; outputs go to results/<study>/ and reports/<study>.html.
  description:
    type: string
  realizations:
    $ref: "#/$defs/realizations"
    default: 1
  batch_realizations:
    enum: [auto, always, never]
    default: auto
    description: >
      How the workflow runs a case's realizations: `always` as one simulate job stepping
      all their fields together (one batched DEM, one process; each run.nc bit for bit the
      realization run alone on the same device), `never` as one job each, `auto` batched
      where the simulate jobs run on a GPU and one job each on the CPU (where 2 cores run
      2 fields side by side). Not part of any case: it changes no result of a run that
      completes, but a batch stops whole where one of its realizations fails.
  base:
    $ref: "#/$defs/case"
    description: The complete default case; every other case overrides parts of it.
  cases:
    type: object
    description: >
      Named single cases, each a partial case (any keys of $defs/case) merged over the base,
      and beside them `realizations`, this case's own count (not merged into the case).
    propertyNames:
      pattern: "^[A-Za-z0-9][A-Za-z0-9_.+-]*$"
    additionalProperties:
      type: object
      properties:
        realizations:
          $ref: "#/$defs/realizations"
  sweeps:
    type: object
    description: >
      Sweeps: every combination (cartesian product) of the listed parameter values,
      merged over the base and the sweep's own overrides.
    propertyNames:
      pattern: "^[A-Za-z0-9][A-Za-z0-9_-]*$"
    additionalProperties:
      $ref: "#/$defs/sweep"

$defs:
  realizations:
    type: integer
    minimum: 1
    maximum: 1000
    description: >
      Ice fields per case: N > 1 makes N cases, <id>-r0 .. <id>-r<N-1>, of realization
      0 .. N-1 (N = 1 keeps the id). Realization k of cases with the same ice section is
      the same field. Open-water cases (ice null) have one. The study's value, unless a
      sweep's or named case's own is given.

  sweep:
    type: object
    additionalProperties: false
    required: [parameters]
    properties:
      description:
        type: string
      realizations:
        $ref: "#/$defs/realizations"
      overrides:
        type: object
        description: A partial case merged over the base for every point of this sweep.
      parameters:
        type: object
        minProperties: 1
        description: Dotted parameter path (e.g. ice.shape) -> list of values.
        propertyNames:
          pattern: "^[a-z_]+(\\.[A-Za-z0-9_]+)+$"
        additionalProperties:
          type: array
          minItems: 1
      id:
        type: string
        description: >
          Case id template, e.g. "shape-{ice.shape}"; default: the sweep name, then each
          value with the unit of its parameter name (rudder-25deg).
      reference_case:
        type: string
        description: Label template for the study's own case, e.g. "S-{ice.shape}".

  case:
    type: object
    additionalProperties: false
    required: [ice]
    properties:
      id:
        type: string
        pattern: "^[A-Za-z0-9][A-Za-z0-9_.+-]*$"
        description: Case id (set from the study's case and sweep names).
      description:
        type: string
      reference_case:
        type: string
        default: ""
        description: The published study's case this reproduces (V1, V2, S-circle, ...), or "".
      realization:
        type: integer
        minimum: 0
        default: 0
        description: >
          Index of the ice-field realization (seeds the injector); set from 0 to N-1 where
          the study's `realizations` N is over 1.
      ice:
        $ref: "#/$defs/ice"
      contact:
        $ref: "#/$defs/contact"
        default: {}
      ship:
        $ref: "#/$defs/ship"
        default: {}
      water:
        $ref: "#/$defs/water"
        default: {}
      dem:
        $ref: "#/$defs/dem"
        default: {}
      manoeuvre:
        $ref: "#/$defs/manoeuvre"
        default: {}
      flow:
        $ref: "#/$defs/flow"
        default: {}
      output:
        $ref: "#/$defs/output"
        default: {}

  flow:
    type: object
    description: The water flow felt by the floes (solver/flow); see docs/flow-model.md.
    additionalProperties: false
    default: {}
    properties:
      hull_flow:
        type: boolean
        default: true
        description: The flow the moving hull pushes aside (double-body source panels).
      slipstream:
        type: boolean
        default: true
        description: The propeller slipstream (actuator-disk momentum theory, spreading as a round jet).
      jet_spreading_rate:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.080
        description: d b / d x of the slipstream's Gaussian width (round turbulent jet, Pope 2000, ch. 5).
      panels_length:
        type: integer
        minimum: 8
        maximum: 200
        default: 80
        description: Hull panels along the length (the flow's resolution; tests/flow/test_flow.py).
      panels_girth:
        type: integer
        minimum: 2
        maximum: 50
        default: 10
        description: Hull panel rows in girth, from keel to deck, of the flow panels.
      update_interval_s:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.05
        description: >
          How often the flow at the floes is re-evaluated; rounded to a whole number of
          coupling intervals (dem.ship_step_s, which must not be longer).

  output:
    type: object
    description: What run.nc records.
    additionalProperties: false
    default: {}
    properties:
      interval_s:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.1
        description: >
          Time-history sampling interval (loads averaged over it); rounded to a whole number
          of coupling intervals (dem.ship_step_s, which must not be longer).
      snapshot_interval_s:
        type: number
        exclusiveMinimum: 0
        maximum: 10000
        default: 5.0
        description: >
          Interval of the floe-field snapshots; rounded to a whole number of coupling
          intervals (dem.ship_step_s, which must not be longer).
      progress_interval_s:
        type: number
        exclusiveMinimum: 0
        default: 30
        description: Wall-clock seconds between progress lines.

  ice:
    type: [object, "null"]
    description: The brash-ice field; null for open water.
    additionalProperties: false
    required: [shape, thickness_m, concentration, region]
    properties:
      shape:
        enum: [circle, square, triangle, polygon]
        description: Floe outline; polygon is a regular polygon with n_sides sides.
      n_sides:
        type: [integer, "null"]
        minimum: 3
        maximum: 12
        description: Sides of a regular polygon (shape polygon only; the DEM takes up to 12).
      side_m:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 100
        description: Edge length (squares, triangles, polygons). Give one of side_m, diameter_m, area_m2.
      diameter_m:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 100
        description: Diameter (circles).
      area_m2:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 10000
        description: Top area of one floe.
      thickness_m:
        type: number
        exclusiveMinimum: 0
        maximum: 20
      density_kg_m3:
        type: number
        minimum: 800
        maximum: 990
        default: 900
        description: >
          Ice density. Model ice is usually made to about 900 kg/m^3 (ITTC 7.5-02-04-02
          Test Methods for Model Ice Properties; the reference study does not state it).
      concentration:
        type: number
        minimum: 0.01
        maximum: 1
        description: Target cover, floes' top area / region area, as a fraction.
      orientation_deg:
        type: number
        minimum: -360
        maximum: 360
        default: 0
        description: Mean floe orientation (an edge faces +x at 0).
      orientation_spread_deg:
        type: number
        minimum: 0
        maximum: 360
        default: 360
        description: Full width of the uniform spread of orientations about the mean (0 = aligned).
      seed:
        type: integer
        minimum: 0
        default: 0
        description: Base seed; the field's seed is derived from the whole ice section and the realization.
      packing:
        type: object
        additionalProperties: false
        default: {}
        properties:
          method:
            enum: [auto, random, lattice]
            default: auto
            description: >
              random: random sequential addition (up to about 35-45 % by shape); lattice: an
              even lattice shaken by Monte Carlo moves (dense fields); auto: random where it
              can, else lattice.
          relax_sweeps:
            type: integer
            minimum: 0
            maximum: 10000
            default: 20
            description: Monte Carlo sweeps that shake a lattice (lattice only).
          jitter:
            type: number
            minimum: 0
            maximum: 1
            default: 0.5
            description: Largest trial shift of a Monte Carlo move, as a fraction of the lattice gap.
      region:
        type: object
        additionalProperties: false
        required: [kind]
        properties:
          kind:
            enum: [channel, field]
            description: >
              channel: a straight channel ahead of the ship (width_m, length_m, start_x_m,
              centre_y_m, 0 if not given, and walls, false if not given); field: a rectangle that holds the whole manoeuvre (x_min_m,
              x_max_m, y_min_m, y_max_m). Earth frame: x along the approach course, y to
              port, origin at the ship's start position.
          width_m: {type: number, exclusiveMinimum: 0, maximum: 10000}
          length_m: {type: number, exclusiveMinimum: 0, maximum: 100000}
          start_x_m: {type: number, minimum: -100000, maximum: 100000}
          centre_y_m: {type: number, minimum: -100000, maximum: 100000}
          walls:
            type: boolean
            description: >
              channel only: rigid walls along both edges, the edges of the level ice a
              channel is cut into (false or absent: open water beside the channel). The
              walls take the ice-hull friction.
          x_min_m: {type: number, minimum: -100000, maximum: 100000}
          x_max_m: {type: number, minimum: -100000, maximum: 100000}
          y_min_m: {type: number, minimum: -100000, maximum: 100000}
          y_max_m: {type: number, minimum: -100000, maximum: 100000}
      ice_free_patch:
        type: [object, "null"]
        description: Rectangle kept free of floes (around the ship's start); it counts as part of the region.
        default: null
        additionalProperties: false
        required: [x_min_m, x_max_m, y_min_m, y_max_m]
        properties:
          x_min_m: {type: number, minimum: -100000, maximum: 100000}
          x_max_m: {type: number, minimum: -100000, maximum: 100000}
          y_min_m: {type: number, minimum: -100000, maximum: 100000}
          y_max_m: {type: number, minimum: -100000, maximum: 100000}

  contact:
    type: object
    description: Contact law of floes with each other and with the hull (used by the DEM).
    additionalProperties: false
    default: {}
    properties:
      model:
        enum: [linear, hertz]
        default: linear
        description: linear spring-dashpot with Coulomb friction (the study's law) or Hertz-Mindlin.
      stiffness_from:
        enum: [spring, modulus]
        default: spring
        description: spring uses normal_stiffness_N_m; modulus derives it from E and Poisson's ratio.
      normal_stiffness_N_m:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+12
        default: 1000
      youngs_modulus_MPa:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        default: 290
      poisson_ratio:
        type: number
        minimum: 0
        maximum: 0.5
        default: 0.3
      friction_ice_hull:
        type: number
        minimum: 0
        maximum: 2
        default: 0.1
        description: Ice-hull Coulomb friction (0.1, the Finnish-Swedish Ice Class Rules value).
      friction_ice_ice:
        type: number
        minimum: 0
        maximum: 2
        default: 0.1
        description: >
          Ice-ice Coulomb friction. Not stated by the study; 0.1 is the kinetic value of
          ice on ice at sliding speeds above 1e-2 m/s (Lishman & Polojarvi 2015, POAC,
          "2D DEM of ice rubble: the effect of rate-dependent friction").
      restitution:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.3
        description: >
          Coefficient of restitution of normal impacts (1), which sets the contact damping.
          Not stated by the study; 0.3, a lossy impact, is this project's assumption.
      hull_edge_contact:
        type: boolean
        default: false
        description: >
          true adds edge-edge contact of the floes' outline edges with the hull mesh's sharp
          edges (a raked stem): a floe edge crossing the stem is pushed along the two edges'
          common normal, not through the floe's nearest face (docs/model.md); false, the
          floes' corners and the edges' sampled points only.

  ship:
    type: object
    description: The ship at model scale (defaults are the reference study's polar ship).
    additionalProperties: false
    default: {}
    properties:
      scale_factor:
        type: number
        minimum: 1
        maximum: 1000
        default: 29.508
        description: Geometric scale lambda (full scale / model).
      lpp_m: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 7.571}
      lwl_m: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 7.686}
      beam_m: {type: number, exclusiveMinimum: 0, maximum: 200, default: 1.093}
      draught_m: {type: number, exclusiveMinimum: 0, maximum: 50, default: 0.451}
      block_coefficient: {type: number, minimum: 0.3, maximum: 1, default: 0.85}
      mass_kg: {type: number, exclusiveMinimum: 0, default: 3210.40}
      centre_of_gravity_m:
        description: (x from the aft perpendicular, y, z from the keel).
        type: array
        items: {type: number}
        minItems: 3
        maxItems: 3
        default: [3.719, 0.0, 0.441]
      inertia_kg_m2:
        description: (Ixx, Iyy, Izz) about the centre of gravity.
        type: array
        items: {type: number, exclusiveMinimum: 0}
        minItems: 3
        maxItems: 3
        default: [613.84, 11501.81, 11501.81]
      propeller:
        type: object
        additionalProperties: false
        default: {}
        properties:
          hub_diameter_m: {type: number, exclusiveMinimum: 0, default: 0.037}
          diameter_m: {type: number, exclusiveMinimum: 0, default: 0.244}
          disk_thickness_m: {type: number, exclusiveMinimum: 0, default: 0.1}
          rps: {type: number, minimum: 0, maximum: 100, default: 8.5}
          blades: {type: integer, minimum: 2, maximum: 7, default: 4}
          area_ratio:
            type: number
            minimum: 0.3
            maximum: 1.05
            default: 0.55
            description: Expanded blade area ratio A_E/A_0 of the Wageningen B-series open-water model.
          pitch_ratio:
            type: number
            minimum: 0.5
            maximum: 1.4
            default: 0.718248
            description: >
              P/D of the Wageningen B-series model. Calibrated (python -m solver calibrate-ship):
              at 8.5 rev/s the ship holds 1.22 m/s straight ahead in open water (STUDY.md).
          x_from_ap_m:
            type: number
            default: 0.10
            description: Disk centre ahead of the aft perpendicular (assumed; lines not public).
          z_from_keel_m:
            type: number
            default: 0.142
            description: Disk centre above the keel (half a diameter plus 20 mm tip clearance).
      rudder:
        type: object
        additionalProperties: false
        default: {}
        properties:
          area_m2:
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 0.0519363
            description: >
              Movable rudder area; not published. DNV's guidance for a minimum rudder,
              (Lpp T / 100) (1 + 25 (B / Lpp)^2) of the default ship (1.52 % of Lpp T;
              solver.ship.estimate.dnv_rudder_area_m2, docs/validation.md#a-rudder-of-a-real-size).
          span_m:
            type: number
            exclusiveMinimum: 0
            maximum: 50
            default: 0.338
            description: >
              Rudder height H_R, 0.75 of the draught (as the KVLCC2 model's 0.345 m of 0.46 m);
              with the default area an aspect ratio H_R^2 / A_R of 2.2.
      x_vr:
        type: number
        minimum: -2
        maximum: 2
        default: -0.388874
        description: >
          The hull's surge coefficient X'_vr (drift-yaw coupling), which sets the speed loss
          in a turn. Calibrated with N'_r (python -m solver calibrate-ship) to the steady
          turning speed of V2, 0.841 m/s (the KVLCC2 value is 0.002).
      n_r:
        type: [number, "null"]
        minimum: -2
        maximum: 0
        default: -0.0748412
        description: >
          The hull's yaw damping N'_r (MMG non-dimensional). Calibrated with X'_vr (python -m
          solver calibrate-ship) to the open-water 35 deg tactical diameter of V2, 37.239 m;
          null: the Kijima et al. (1990) estimate from the main dimensions.
      hull_mesh:
        type: [string, "null"]
        default: null
        description: >
          A user's hull mesh (STL, OBJ, PLY or OFF; metres, x forward from the aft
          perpendicular, y to port, z up from the keel) in place of the parametric hull:
          closed, consistently wound, with a closed waterline at the draught, each waterline
          up to it one hull with one port and one starboard side at every station. The DEM
          meets it as it is; the flow panels resample it onto the parametric hull's layout.
      stem_angle_deg: {type: number, minimum: 15, maximum: 90, default: 60}
      waterline_angle_deg: {type: number, minimum: 10, maximum: 60, default: 30}
      vertical_damping_ratio:
        type: number
        minimum: 0
        maximum: 2
        default: 0.2
        description: Heave and pitch damping as a fraction of critical (assumed; see solver/ship/ship.py).
      hull_pressure:
        enum: [none, double_body]
        default: none
        description: >
          The hull's hydrodynamic sinkage and trim: none (heave and pitch feel only the ice
          and hydrostatics), or double_body (the steady zero-Froude double-body pressure on
          the flow panels, deep water, adds a vertical force and trim moment quadratic in
          u, v, r; solver.flow.hull_pressure, docs/model.md).
      mmg:
        type: object
        default: {}
        description: >
          MMG coefficients given explicitly (names as in solver.ship.mmg.MMGShip, e.g. y_v,
          n_r, t_p, kt: [k0, k1, k2]); they replace the estimates from the main dimensions
          and the calibration, so captive-model-test data can be used.
        additionalProperties:
          anyOf:
            - {type: number}
            - {type: array, items: {type: number}, minItems: 3, maxItems: 3}

  manoeuvre:
    type: object
    description: What the ship does.
    additionalProperties: false
    default: {}
    properties:
      mode:
        enum: [tow, turn]
        default: turn
        description: tow = prescribed constant speed on a straight line; turn = self-propelled with the steering schedule.
      tow_speed_m_s: {type: number, exclusiveMinimum: 0, maximum: 20, default: 0.474}
      approach_speed_m_s: {type: number, minimum: 0, maximum: 20, default: 1.22}
      rudder_angle_deg:
        type: number
        minimum: -35
        maximum: 35
        default: 35
        description: Held rudder angle; positive = starboard.
      rudder_rate_deg_s: {type: number, exclusiveMinimum: 0, maximum: 100, default: 7}
      rudder_start_s: {type: number, minimum: 0, maximum: 10000, default: 13}
      zigzag_deg:
        type: [number, "null"]
        minimum: 1
        maximum: 35
        default: null
        description: A zig-zag (rudder and check angle, e.g. 10 for 10/10) in place of the turn.
      duration_s:
        type: number
        exclusiveMinimum: 0
        maximum: 100000
        default: 400
        description: Longest simulated time; a turn stops earlier at stop_heading_change_deg.
      stop_heading_change_deg:
        type: number
        minimum: 90
        maximum: 3600
        default: 360
        description: A turn ends when its heading has changed this much.
      steady_from_deg:
        type: number
        minimum: 0
        maximum: 3600
        default: 180
        description: Heading change where the steady part of a turn (steady speed and diameter) starts; it runs to the end.
      averaging_start_s:
        type: number
        minimum: 0
        default: 12
        description: Tow mode - start of the window over which the ice resistance is averaged.
      heave_pitch:
        enum: [free, fixed]
        default: free
        description: Heave and pitch follow hydrostatics (free) or are held (fixed).

  water:
    type: object
    description: Water felt by the floes (buoyancy and drag).
    additionalProperties: false
    default: {}
    properties:
      density_kg_m3:
        type: number
        minimum: 900
        maximum: 1100
        default: 997
        description: Fresh tank water (the study's mass and displacement imply about 997 kg/m^3).
      form_drag:
        type: number
        minimum: 0
        maximum: 10
        default: 1.0
        description: >
          Form drag coefficient on a floe's submerged side area (the width of form_drag_width
          x submerged depth);
          order of a bluff plate normal to the flow (Hoerner 1965, Fluid-Dynamic Drag, ch. 3).
      skin_drag:
        type: number
        minimum: 0
        maximum: 1
        default: 0.0055
        description: Skin friction coefficient on the floe's bottom (the ice-water drag coefficient of McPhee 1980).
      heave_drag:
        type: number
        minimum: 0
        maximum: 10
        default: 1.0
        description: Drag coefficient of the bottom face moving up or down (a flat plate normal to the flow, Hoerner 1965).
      floe_heave_added_mass:
        type: boolean
        default: true
        description: >
          true: a floe heaves with its added mass a33 = (4/3) rho_w a_eq^3 (a_eq = sqrt(A / pi),
          the floating disc's high-frequency limit; no radiation damping); false: with its own
          mass alone (the old rule). See docs/model.md#floe-added-mass-and-drag.
      form_drag_width:
        type: string
        enum: [projected, circumradius]
        default: projected
        description: >
          The width the form drag acts on: projected, the outline's width across the relative
          flow (a square's side head-on, side x sqrt 2 corner first); circumradius, 2 R for
          every heading (the old rule, up to 41 % too wide on a square).
      free_surface:
        type: string
        enum: [flat, double_body]
        default: flat
        description: >
          The surface the floes float on: flat, z = 0 (the old rule); double_body, the hull
          flow's zero-Froude surface height zeta = (2 V_p . u - |u|^2) / (2 g) and its slope at
          each floe (needs flow.hull_flow). See docs/model.md#water-surface.

  dem:
    type: object
    description: Time stepping of the floe DEM.
    additionalProperties: false
    default: {}
    properties:
      time_step_s:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 1
        default: null
        description: >
          Explicit time step, at most ship_step_s; null = time_step_safety / omega_max
          (contact or heave frequency). The DEM takes an even number of steps per
          ship_step_s, so the step used is rounded down to ship_step_s / (an even number),
          at most half of ship_step_s.
      time_step_safety:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.1
        description: Fraction of 1 / omega_max used as the time step (stability limit 2).
      multirate:
        type: boolean
        default: true
        description: >
          Two time steps: floes in or near a contact take the contact step, free floes
          (water and buoyancy only, checked every long step with a margin no floe can
          cross) the long step of their heave frequency. What it saves: docs/performance.md.
      rest_speed_m_s:
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 0.001
        description: >
          Culling: a floe slower than this (any point of it), in water slower than this,
          touching nothing, near no body and in floating equilibrium, is held still until
          something moving comes within reach. Why 1 mm/s is small enough: docs/validation.md.
      freeze_behind_stern_m:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 10000
        default: null
        description: >
          Tow mode only: floes the stern has left more than this far behind (along the
          course) are frozen, held where they are and no longer stepped, for the rest of
          the run; floes ahead of them still meet them as fixed obstacles. null: none are
          frozen. The check that the resistance does not feel it: docs/validation.md.
      freeze_beyond_hull_m:
        type: [number, "null"]
        exclusiveMinimum: 0
        maximum: 10000
        default: null
        description: >
          Any mode: floes farther than this from the hull's waterline rectangle (Lpp by B
          about midship) are frozen, held where they are and no longer stepped; the hull
          coming back within this distance releases them (at rest; a contact or the water
          wakes them). Their drift is dropped. null: none are frozen. The check that the
          loads on the hull do not feel it: docs/validation.md.
      max_overlap_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 2.0
        description: >
          Stop the run when any contact overlap exceeds this many floe widths (twice the
          inradius). The study's soft 1000 N/m spring lets heavy floes jammed against the hull
          overlap it by most of their width (the law, not a blow-up); beyond two widths a floe
          has passed through. run.nc records the deepest overlap (max_overlap).
      ship_step_s:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.01
        description: >
          Coupling interval: the ship's equations are stepped (RK4) this often with the ice
          loads averaged over the DEM steps in between; the hull moves every DEM step. At
          most output.interval_s, output.snapshot_interval_s and flow.update_interval_s,
          which are counted in coupling intervals.
      device:
        enum: [auto, cpu, cuda]
        default: auto
        description: Warp device; auto = CUDA where there is a GPU, else the CPU.
