# Every flown cell of the thesis's Tables 5.1-5.3, 3 replicates each: 45 missions, for machines with
# more cores or a Dask cluster (docs/campaigns.md says how long it takes and how it scales).
#   rosrun dron_path campaign campaigns/thesis_flown_full.yaml --scheduler tls://<host>:8786 ...
results: results/campaigns/thesis_flown_full
seed: 2020
groups:
  - name: flown
    kind: flown
    maps: [square, L, H]
    methods: [Powell, COBYLA, Nelder-Mead, greedy, setcover]
    replicates: 3
    arguments: {max_cycles: 500}
    timeout: 7200
