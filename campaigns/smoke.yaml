# A first campaign of a few minutes: 4 offline runs and 2 short flown ones (docs/campaigns.md).
#   make campaign CAMPAIGN=campaigns/smoke.yaml     (or: rosrun dron_path campaign campaigns/smoke.yaml)
results: results/campaigns/smoke   # where the runs go, relative to the current directory
seed: 2026                         # every run's seed derives from it, its map's and its replicate's
groups:
  - name: offline                  # the thesis's loop (§4.3), sonar seeing through walls as the thesis's
    kind: offline
    maps: [square]
    methods: [Powell, greedy]
    replicates: 2                  # replicate 0: the loop as is; 1: its seeded perturbation
    flight: none
    sonar: thesis
    config: {optimizer: {target: 0.5}}   # to half the map: seconds a run
  - name: flown                    # mission.launch, headless and flat out, on a master of its own
    kind: flown
    maps: [square]
    methods: [setcover]
    replicates: 2                  # two seeds of the sensor noise
    arguments: {target: 0.1}       # land at 10 %: about a minute of wall time each
    timeout: 600                   # [s] of wall time, then the run failed
