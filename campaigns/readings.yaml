# Each reading of the thesis (config/coverage.yaml reading:, docs/reproduction.md "Readings") measured
# on Tables 5.1-5.3: one switch at a time, and all together (thesis, thesis_figures), 10 replicates.
#   make campaign CAMPAIGN=campaigns/readings.yaml
# The engine runs the groups in file order; the group reading yaw in degrees goes last: there a
# recommended pose (its yaw in radians, read in degrees) never sees its point and every cycle
# recommends (5-30 s a run here since the patch sizes are kept between recommendations; 12 minutes before).
results: results/campaigns/readings
seed: 2020
groups:
  - {name: ours, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10}
  - {name: bounds-ignored, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10,
     config: {reading: {bounds: ignored}}}
  - {name: pose-result, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10,
     config: {reading: {pose_applied: result}}}
  - {name: recommend-500-attempts, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead],
     replicates: 10, config: {reading: {recommend_trigger: failed_attempts, recommend_after: 500}}}
  - {name: cone-strict, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10,
     config: {reading: {cone_limit: strict}}}
  - {name: range-strict, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10,
     config: {reading: {range_limit: strict}}}
  - {name: incidence-strict, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10,
     config: {reading: {incidence_limit: strict}}}
  - {name: starts-listing, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10,
     config: {reading: {start_poses: listing}}}
  - {name: thesis-figures, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10,
     config: {reading: {preset: thesis_figures}}}
  - {name: thesis, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10,
     config: {reading: {preset: thesis}}}
  - {name: yaw-degrees, kind: offline, maps: [square, L, H], methods: [Powell, COBYLA, Nelder-Mead], replicates: 10,
     config: {reading: {yaw_units: degrees}}}
