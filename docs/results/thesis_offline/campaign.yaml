# The thesis's Tables 5.1-5.3 offline, with their spread (docs/campaigns.md, docs/reproduction.md):
# Powell, COBYLA, Nelder-Mead, greedy and setcover on the three maps, 10 replicates each; then the
# same with the ideal flight (the flown cycle, sonar occluded as flown, with a perfect drone).
#   make campaign CAMPAIGN=campaigns/thesis_offline.yaml
results: results/campaigns/thesis_offline
seed: 2020                 # the thesis's year; every run's seed derives from it
groups:
  - name: thesis           # the §4.3 loop as the thesis ran it: poses counted as planned
    kind: offline
    maps: [square, L, H]
    methods: [Powell, COBYLA, Nelder-Mead, greedy, setcover]
    replicates: 10         # replicate 0: the loop itself; 1-9: seeded perturbations (1 mm, 0.1 deg; a grid offset)
    flight: none
    sonar: thesis          # sees through walls, as the thesis's model
  - name: ideal            # the flown mission's cycle, flown perfectly: the flown tables' envelope
    kind: offline
    maps: [square, L, H]
    methods: [Powell, COBYLA, Nelder-Mead, greedy, setcover]
    replicates: 10
    flight: ideal
    sonar: occluded
