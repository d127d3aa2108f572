"""Next-best-view planners against the thesis's best method, with the LP lower bound beside them.

    python -m dron_path.bench.planners [--maps square L H] [--jobs 2] [--occlusion off|on]
    python -m dron_path.bench.planners --scale [--points 10000 100000 1000000] [--cycles 20]

For each map: Powell (the thesis's best, §4.3's loop), ``greedy`` and ``setcover`` over one shared
candidate set (dron_path.coverage.candidates).  Prints cycles to 25/50/75/100 %, the path flown from the
start pose [m], planning time, the set-cover LP's lower bound on the poses any planner needs over
those candidates, and each planner's ratio to Powell's cycles and to the bound.  Writes
``planners.csv`` under ``--out``.  As the coverage bench, the thesis's sonar (seeing through walls)
unless ``--occlusion on``.  ``--scale`` measures the candidate set and greedy's cycles on the square
resampled to more points instead (dron_path.bench.planner_scale).
"""

import argparse
import csv
import os
import time
from concurrent.futures import ProcessPoolExecutor
from math import ceil
from pathlib import Path

import numpy as np

from dron_path.bench import planner_scale
from dron_path.coverage.candidates import CandidateGrid, CandidateSet
from dron_path.coverage.coverage import Coverage
from dron_path.planning.experiment import DEFAULT_CONFIG, THESIS_TABLES, load_config, make_method
from dron_path.planning.optimization import cycles_to_reach
from dron_path.planning.planners import GreedyPlanner, SetCoverPlanner
from dron_path.planning.tour import path_length
from dron_path.world.maps import load_map

LEVELS = (0.25, 0.5, 0.75, 1.0)
FIELDS = ("map", "method", "cycles", "coverage", *(f"cycles_to_{int(level * 100)}" for level in LEVELS), "path_m",
          "precompute_s", "plan_s", "cycle_ms_mean", "cycle_ms_max", "lp_bound", "solver")


def _result(map_name, method, coverage, cycles, precompute, plan_seconds, bound="", solver=""):
    poses = np.vstack([coverage.map.start_pose] + [cycle.pose for cycle in cycles])
    milliseconds = [1e3 * cycle.seconds for cycle in cycles] or [0.0]
    return dict(zip(FIELDS, (map_name, method, len(cycles), round(coverage.fraction, 6),
                             *cycles_to_reach([c.coverage for c in cycles], LEVELS), round(path_length(poses), 2),
                             round(precompute, 2), round(plan_seconds, 2), round(float(np.mean(milliseconds)), 2),
                             round(float(np.max(milliseconds)), 2), bound, solver)))


def bench_map(map_name, config_path, occlusion=False):
    """Powell, greedy and setcover on one map; a list of result rows."""
    config = load_config(config_path)
    config["sonar"]["occlusion"] = occlusion
    optimizer = config["optimizer"]
    max_cycles, target = optimizer["max_cycles"], optimizer["target"]
    coverage = Coverage.from_config(load_map(map_name), config)
    rows = []

    began = time.perf_counter()
    powell = make_method(coverage, "Powell", config)
    cycles = powell.run(max_cycles, target)
    rows.append(_result(map_name, "Powell", coverage, cycles, 0.0, time.perf_counter() - began))

    began = time.perf_counter()
    candidates = CandidateSet(coverage, CandidateGrid.from_dict(config["candidates"]))
    precompute = time.perf_counter() - began

    coverage.reset()
    cycles = GreedyPlanner(coverage, candidates).run(max_cycles, target)
    rows.append(_result(map_name, "greedy", coverage, cycles, precompute, sum(c.seconds for c in cycles)))

    coverage.reset()
    setcover = config["setcover"]
    planner = SetCoverPlanner(coverage, candidates, time_limit=setcover["time_limit"], yaw_weight=setcover["yaw_weight"],
                              mip_gap=setcover["mip_gap"])
    cycles = planner.run(max_cycles, target)
    rows.append(_result(map_name, "setcover", coverage, cycles, precompute, planner.plan.seconds,
                        round(planner.plan.lp_bound, 2), planner.plan.solver))
    for row in rows:
        row["candidates"] = len(candidates)
    return rows


def _ratio(numerator, denominator):
    return f"{numerator / denominator:.2f}" if numerator and denominator else "-"


def print_table(rows_by_map):
    header = (f"{'map':<7}{'method':<10}{'25%':>5}{'50%':>5}{'75%':>5}{'100%':>6}{'path m':>8}{'pre s':>7}"
              f"{'plan s':>8}{'ms/cycle':>10}{'vs Powell':>10}{'vs bound':>9}  solver")
    print(header)
    for map_name, rows in rows_by_map.items():
        powell = rows[0]["cycles_to_100"]
        bound = next(row["lp_bound"] for row in rows if row["method"] == "setcover")
        bound_poses = ceil(bound - 1e-6)
        for row in rows:
            reached = [row[f"cycles_to_{int(level * 100)}"] for level in LEVELS]
            cells = "".join(f"{'-' if r is None else r:>5}" for r in reached[:3]) + f"{'-' if reached[3] is None else reached[3]:>6}"
            print(f"{map_name:<7}{row['method']:<10}{cells}{row['path_m']:>8.1f}{row['precompute_s']:>7.1f}"
                  f"{row['plan_s']:>8.1f}{row['cycle_ms_mean']:>10.1f}{_ratio(reached[3], powell):>10}"
                  f"{_ratio(reached[3], bound_poses):>9}  {row['solver']}")
        print(f"{map_name:<7}{'LP bound':<10}{'':>15}{bound_poses:>6}   (LP optimum {bound}, "
              f"{rows[0]['candidates']} candidates)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--maps", nargs="+", default=list(THESIS_TABLES))
    parser.add_argument("--config", default=str(DEFAULT_CONFIG))
    parser.add_argument("--out", default="results/bench")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--occlusion", choices=("off", "on"), default="off",
                        help="off: the thesis's sonar, which sees through walls; on: as flown")
    parser.add_argument("--scale", action="store_true",
                        help="the candidate set and greedy's cycles on the square resampled to --points, occluded")
    parser.add_argument("--points", nargs="+", type=int, default=list(planner_scale.SIZES),
                        help="--scale: the sizes, in points (default: 10,000, 100,000 and 1,000,000)")
    parser.add_argument("--cycles", type=int, default=20, help="--scale: greedy's cycles timed at each size")
    args = parser.parse_args(argv)
    if args.scale:
        if min(args.points) < 1 or args.cycles < 1:
            parser.error("--points and --cycles must be at least 1")
        planner_scale.run(args.points, args.config, args.cycles, args.out)
        return
    began = time.perf_counter()
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        futures = {name: pool.submit(bench_map, name, args.config, args.occlusion == "on") for name in args.maps}
        rows_by_map = {name: future.result() for name, future in futures.items()}
    print("Planners against Powell, cycles to each share of the map (targets on the square map: setcover "
          "100 % in <= 56 cycles, <= 1.3 x the bound, path < 50 m)")
    print(f"sonar occlusion {args.occlusion}")
    print_table(rows_by_map)
    print(f"wall time {time.perf_counter() - began:.1f} s")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "planners.csv", "w", newline="") as stream:
        writer = csv.DictWriter(stream, FIELDS + ("candidates",))
        writer.writeheader()
        for rows in rows_by_map.values():
            writer.writerows(rows)


if __name__ == "__main__":
    main()
