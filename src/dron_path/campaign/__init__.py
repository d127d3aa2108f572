"""Experiment campaigns (docs/campaigns.md): maps x methods x replicates, offline and flown, on a Dask
cluster, resumable, tabulated with their spread.  spec reads a campaign file, runs does one run,
store keeps their state, engine schedules them, table aggregates them."""
