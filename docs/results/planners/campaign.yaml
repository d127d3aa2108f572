# Which planner should I use: every built-in planner on every map, the office included, with the
# spread over 10 replicates, in the flown cycle flown ideally (occluded sonar, flight margins,
# routes around the walls), marking at each pose (the thesis's) and all along the flight
# (sensing: continuous); and flown: once each marking at the poses, 3 times each all along the flight,
# flat out and at real time.  Add an outside planner's name to methods.
#   make campaign CAMPAIGN=campaigns/planners.yaml
# Flown runs start first (5-20 minutes each here, one at a time on two cores), the ideal flights
# fill the cores left (seconds to minutes a run; the scipy methods in the office run to the 500-cycle
# cap): `--groups ideal ideal-continuous` runs the offline comparison alone.
results: results/campaigns/planners
seed: 2026
groups:
  - name: ideal
    kind: offline
    maps: [square, L, H, office]
    methods: [Powell, COBYLA, Nelder-Mead, greedy, setcover, sweep]
    replicates: 10
    flight: ideal
    sonar: occluded
  - name: ideal-continuous
    kind: offline
    maps: [square, L, H, office]
    methods: [Powell, COBYLA, Nelder-Mead, greedy, setcover, sweep]
    replicates: 10
    flight: ideal
    sonar: occluded
    config: {sensing: {mode: continuous}}
  - name: flown
    kind: flown
    maps: [square, L, H, office]
    methods: [greedy, setcover]
    replicates: 1
    arguments: {max_cycles: 500}
    timeout: 7200
  - name: flown-continuous
    kind: flown
    maps: [square, L, H, office]
    methods: [setcover, sweep]
    replicates: 3
    arguments: {max_cycles: 500, sensing: continuous, real_time_factor: 0}
    timeout: 7200
  # The mission's own pace (mission.launch's default, and a real drone's).  The QR tracker works in
  # wall time: flat out the bottom camera's frames come 2.5 times as fast and, above 2 m where zbar
  # takes longest, the tracker falls behind and the estimate drifts between fixes (flown-continuous's
  # L and H); at real time what is measured is the planner and the sensing, not the machine's speed.
  - name: flown-real-time
    kind: flown
    maps: [square, L, H, office]
    methods: [setcover]
    replicates: 3
    arguments: {max_cycles: 500, sensing: continuous, real_time_factor: 1}
    timeout: 3600
