# Published figures of the reference study, compared with this model in the report.
# Model scale (scale factor 29.508) unless marked full scale.
source:
  title: >-
    An investigation of ice resistance and turning ability for polar ships in brash ice
    areas using CFD-DEM integrated approach
  method: STAR-CCM+ RANS/VOF CFD coupled one-way to DEM (rigid, unbreakable floes); HSVA ice-tank data
  transcribed_from: the project brief's STUDY.md, "Published results to calibrate against"
scale_factor: 29.508

# Each comparison: the study's case (matched to our case by `reference_case`), the metric of
# metrics.nc it is compared with, and the published values. `primary: true` marks the value
# the error is judged against; the others are shown for context.
comparisons:
  - reference_case: V1
    quantity: mean ice resistance, channel tow at 0.474 m/s
    metric: ice_resistance_mean_N
    unit: N
    values:
      - {label: HSVA model test, value: 42.414, primary: true}
      - {label: study's CFD-DEM, value: 42.836}
      - {label: "FSICR brash-channel formula (1.263 MN full scale, H_M = 1.452 m)", value: 49.147}
  - reference_case: V2
    quantity: tactical diameter, 35 deg open-water turn
    metric: tactical_diameter_m
    unit: m
    values:
      - {label: "study's CFD-DEM (base grid)", value: 37.239, primary: true}
      - {label: "study's CFD-DEM, coarser grid", value: 38.651}
      - {label: "study's CFD-DEM, finer grid", value: 38.126}
  - reference_case: V2
    quantity: steady speed in the 35 deg open-water turn
    metric: steady_speed_m_s
    unit: m/s
    values:
      - {label: study's CFD-DEM, value: 0.841, primary: true}
  - reference_case: R-35
    quantity: mean propeller disk axial force (thrust), 35 deg turn in brash ice
    metric: thrust_mean_N
    unit: N
    values:
      - {label: study's CFD-DEM (virtual disk), value: 65.191, primary: true}
  - reference_case: R-35
    quantity: mean propeller disk torque, 35 deg turn in brash ice
    metric: torque_mean_N_m
    unit: N m
    values:
      - {label: study's CFD-DEM (virtual disk), value: 1.761, primary: true}

# Floe counts the study gives for its fields (STUDY.md: "about 7 540 floes" for R; none for S
# and E). The report says where a case's field holds more, and why.
floe_counts:
  - {reference_cases: [R-15, R-25, R-35], n_floes: 7540, label: "about 7 540 floes"}
