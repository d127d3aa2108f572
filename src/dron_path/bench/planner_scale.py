"""The candidate planners at scale: the square resampled to more points, the sonar occluded.

    python -m dron_path.bench.planners --scale [--points 10000 100000 1000000] [--cycles 20]

For each size, in a process of its own (so that each size's peak memory is its own): the square's
walls sampled at the thesis's proportions (50 rows of 0.1 m columns at 10,000 points, both
scaled by the square root of the size's ratio to that), the candidate set (dron_path.coverage.
candidates: what greedy and setcover share, precomputed once per map), then greedy's first
``cycles`` cycles, each its pick and the marking of what the pose sees.  Prints points,
candidates, visible pairs, the precompute [s], greedy's milliseconds per cycle (mean, max) and the
peak resident memory [GB]; writes ``planner_scale.csv`` under ``--out``.
"""

import csv
import resource
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from math import sqrt
from pathlib import Path

import numpy as np
import yaml

from dron_path.coverage.candidates import CandidateGrid, CandidateSet
from dron_path.coverage.coverage import Coverage
from dron_path.planning.experiment import load_config
from dron_path.planning.planners import GreedyPlanner
from dron_path.world.maps import PACKAGE_MAPS, load_map

SIZES = (10_000, 100_000, 1_000_000)
FIELDS = ("points", "candidates", "visible_pairs", "map_s", "precompute_s", "cycles", "cycle_ms_mean",
          "cycle_ms_max", "peak_gb")


def resampled_square(points, folder):
    """The square map with its walls sampled to about ``points`` points (a YAML in ``folder``)."""
    spec = yaml.safe_load((PACKAGE_MAPS / "square.yaml").read_text())
    factor = sqrt(points / (len(spec["walls"]) * 5.0 / spec["spacing"] * spec["rows"]))
    spec["rows"] = max(1, round(spec["rows"] * factor))
    spec["spacing"] = spec["spacing"] / factor
    spec["name"] = f"square_{points}"
    path = Path(folder) / f"square_{points}.yaml"
    path.write_text(yaml.safe_dump(spec))
    return path


def measure(points, config_path, cycles):
    """One size's row (FIELDS), measured in this process."""
    config = load_config(config_path)
    config["sonar"]["occlusion"] = True
    with tempfile.TemporaryDirectory() as folder:
        began = time.perf_counter()
        room = load_map(resampled_square(points, folder))
        map_seconds = time.perf_counter() - began
    coverage = Coverage.from_config(room, config)
    began = time.perf_counter()
    candidates = CandidateSet(coverage, CandidateGrid.from_dict(config["candidates"]))
    precompute = time.perf_counter() - began
    flown = GreedyPlanner(coverage, candidates).run(cycles, 1.0)
    milliseconds = [1e3 * cycle.seconds for cycle in flown] or [0.0]
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024 ** 2  # kB -> GB
    return dict(zip(FIELDS, (len(room), len(candidates), int(candidates.visibility.nnz), round(map_seconds, 2),
                             round(precompute, 2), len(flown), round(float(np.mean(milliseconds)), 2),
                             round(float(np.max(milliseconds)), 2), round(peak, 2))))


def run(sizes, config_path, cycles, out):
    """Every size, one process each in turn; prints the table and writes planner_scale.csv."""
    rows = []
    print(f"{'points':>10}{'candidates':>12}{'pairs':>13}{'map s':>8}{'pre s':>8}{'ms/cycle':>10}{'max ms':>8}"
          f"{'peak GB':>9}")
    for size in sizes:
        with ProcessPoolExecutor(max_workers=1) as pool:  # a fresh process: its peak memory is this size's
            row = pool.submit(measure, int(size), config_path, cycles).result()
        rows.append(row)
        print(f"{row['points']:>10,}{row['candidates']:>12,}{row['visible_pairs']:>13,}{row['map_s']:>8.1f}"
              f"{row['precompute_s']:>8.1f}{row['cycle_ms_mean']:>10.1f}{row['cycle_ms_max']:>8.1f}"
              f"{row['peak_gb']:>9.2f}", flush=True)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "planner_scale.csv", "w", newline="") as stream:
        writer = csv.DictWriter(stream, FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    return rows
