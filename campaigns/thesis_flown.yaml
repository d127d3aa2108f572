# The thesis's Tables 5.1-5.3 flown by the whole mission, the part that fits a 2-core machine
# (docs/campaigns.md): about 20 hours here, resumable; campaigns/thesis_flown_full.yaml is every cell.
#   make campaign CAMPAIGN=campaigns/thesis_flown.yaml
results: results/campaigns/thesis_flown
seed: 2020
groups:
  - name: square           # every method on the square, 3 replicates (3 seeds of the sensor noise)
    kind: flown
    maps: [square]
    methods: [Powell, COBYLA, Nelder-Mead, greedy, setcover]
    replicates: 3
    arguments: {max_cycles: 500}   # to 100 % or the thesis's 500-cycle cap
    timeout: 7200          # [s] of wall time: 500 cycles at up to 8.5 s each, and room
  - name: candidates       # the candidate planners on L and H, 3 replicates
    kind: flown
    maps: [L, H]
    methods: [greedy, setcover]
    replicates: 3
    arguments: {max_cycles: 500}
    timeout: 7200
  - name: scipy            # the L and H scipy cells once each, to the end
    kind: flown
    maps: [L, H]
    methods: [Powell, COBYLA, Nelder-Mead]
    replicates: 1
    arguments: {max_cycles: 500}
    timeout: 7200
