# Which planner should I use: every built-in planner on every map, the office included, with the
# spread over 10 replicates, in the flown cycle flown ideally (occluded sonar, flight margins,
# routes around the walls) and, once each, flown.  Add an outside planner's name to methods.
#   make campaign CAMPAIGN=campaigns/planners.yaml
results: results/campaigns/planners
seed: 2026
groups:
  - name: ideal
    kind: offline
    maps: [square, L, H, office]
    methods: [Powell, COBYLA, Nelder-Mead, greedy, setcover]
    replicates: 10
    flight: ideal
    sonar: occluded
  - name: flown
    kind: flown
    maps: [square, L, H, office]
    methods: [greedy, setcover]
    replicates: 1
    arguments: {max_cycles: 500}
    timeout: 7200
