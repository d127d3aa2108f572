# The QR tracker's windowed search (config/visp_auto_tracker.yaml search_window) flown: set cover with
# continuous sensing on L and H at the mission's own pace, 3 replicates.  The seeds are the planners
# campaign's (the same campaign seed, maps and replicates), so each run pairs with that campaign's
# flown-real-time run, flown before the search with the whole-frame scan (docs/missions.md, "The
# tracker keeps up high up").  About 35 minutes here.
#   rosrun dron_path campaign campaigns/tracker_search.yaml --results docs/results/tracker_search --workers 1
results: results/campaigns/tracker_search
seed: 2026
groups:
  - name: flown-real-time
    kind: flown
    maps: [L, H]
    methods: [setcover]
    replicates: 3
    arguments: {max_cycles: 500, sensing: continuous, real_time_factor: 1}
    timeout: 3600
