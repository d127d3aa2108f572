# How a campaign scales with its workers (docs/campaigns.md, "Measured"): the same runs with 1 and
# with 2 workers (or 1 and 2 missions at once), each into a results folder of its own:
#   rosrun dron_path campaign campaigns/scaling.yaml --workers 1 --results results/campaigns/scaling-1
#   rosrun dron_path campaign campaigns/scaling.yaml --workers 2 --results results/campaigns/scaling-2
#   (flown: --workers 2 --flown-at-once 1 and --flown-at-once 2)
results: results/campaigns/scaling
seed: 2026
groups:
  - name: offline          # 8 runs of one cell, seconds each: the wall time is the runs' own
    kind: offline
    maps: [square]
    methods: [COBYLA, Powell]
    replicates: 4
  - name: flown            # 2 short missions: simulated mission-seconds per wall second
    kind: flown
    maps: [square]
    methods: [setcover]
    replicates: 2
    arguments: {target: 0.15}
    timeout: 900
