"""The thesis's chapter 5 experiment: methods x maps, cycles to 25/50/75/100 % (Tables 5.1-5.3).

    python -m dron_path.bench.coverage [--maps square L H] [--methods Powell COBYLA Nelder-Mead|all]
                                       [--occlusion off|on] [--flight none|ideal]
                                       [--sensing at_pose|continuous]

The sonar sees through walls here by default (``--occlusion off``: the thesis's model, so its
tables compare); ``on`` is what the package flies (walls and obstacles hide what is behind them).
``--flight none`` (the default) is the thesis's loop: each pose counts as planned.  ``ideal`` runs
the flown mission's cycle (dron_path.mission.flown: the cone shrunk by the flight margin, the
flight bounds, routes around the walls) with a drone that flies every route perfectly, so a flown
run's figures can be told apart into the envelope's share and the flight's; its drone keeps the
pace of config/coverage.yaml's ``ideal_flight``, so its table adds simulated seconds and the path.
``--sensing continuous`` marks the map from every forward-sonar reading of that flight, not only at
the poses reached (config/coverage.yaml ``sensing``).

Prints, per map, the Table 5.x layout with the thesis's figure beside each of ours, and writes
``cycles.csv`` (every cycle of every run), ``summary.csv``, one PNG of coverage against cycle per run
and one per method over all maps (the thesis's Figure 5.5, also in its layout: cycles against the
share seen), and each run's first eight poses from above (Figures 5.6-5.7) under ``--out``.
"""

import argparse
import csv
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np
import scipy

from dron_path.coverage.reading import PRESETS, Reading
from dron_path.mission.ideal_flight import fly_ideally
from dron_path.planning import registry
from dron_path.planning.experiment import (
    DEFAULT_CONFIG,
    TABLE_NUMBERS,
    THESIS_CAP,
    THESIS_TABLES,
    load_config,
    make_coverage,
    run_experiment,
)
from dron_path.planning.optimization import ALL_METHODS, THESIS_METHODS, cycles_to_reach
from dron_path.planning.tour import path_length
from dron_path.plots import coverage_plot, levels_plot, pose_sequence_plot
from dron_path.world.maps import load_map, map_label

LEVELS = (0.25, 0.5, 0.75, 1.0)
CYCLE_FIELDS = ("map", "method", "cycle", "start_kind", "start_x", "start_y", "start_z", "start_yaw",
                "x", "y", "z", "yaw", "new_points", "coverage", "evaluations", "seconds", "sim_time")


def _run(map_name, method, config_path, occlusion=False, flight="none", reading=None, sensing=None):
    """Worker: one run, returned as plain rows (picklable) with its wall time and path [m]."""
    began = time.perf_counter()
    config = load_config(config_path)
    config["sonar"]["occlusion"] = occlusion
    if reading:
        config["reading"]["preset"] = reading
    if sensing:
        config["sensing"]["mode"] = sensing
    rows, points = run_rows(map_name, method, config, flight)
    seconds = time.perf_counter() - began
    # the path once, here in the worker (a map of 640,000 points takes seconds to load again)
    return map_name, method, rows, points, seconds, rows_path(rows, load_map(map_name).start_pose)


def run_rows(map_name, method, config, flight="none"):
    """One run of ``method`` on ``map_name`` under ``config`` (config/coverage.yaml's sections): its
    cycles as rows of CYCLE_FIELDS, and the map's points.  ``flight``: none (the thesis's loop) or
    ideal (the flown cycle with a perfect drone; config's sensing says what marks the map).
    ValueError for continuous sensing without a flight: the thesis's loop has no readings between
    its poses."""
    if flight != "ideal" and config["sensing"]["mode"] != "at_pose":
        raise ValueError(f"sensing/mode: {config['sensing']['mode']} marks the readings of a flight, and the "
                         "thesis's loop (flight none) flies none: take flight ideal")
    if flight == "ideal":
        return _run_ideal_flight(map_name, method, config)
    optimization, cycles = run_experiment(map_name, method, config)
    rows = [dict(zip(CYCLE_FIELDS, (map_name, method, c.index, c.start_kind, *c.start.round(4), *c.pose.round(4),
                                    c.new_points, round(c.coverage, 6), c.evaluations, round(c.seconds, 4), "")))
            for c in cycles]
    return rows, len(optimization.coverage.map)


def _run_ideal_flight(map_name, method, config):
    """The flown cycle with an ideal drone: rows in CYCLE_FIELDS (each start is the pose the cycle
    before reached; a planner's evaluations are not counted) and the map's points."""
    coverage = make_coverage(map_name, config)
    stamps = [time.perf_counter()]
    optimizer = config["optimizer"]
    log = fly_ideally(coverage, method, config, optimizer["target"], optimizer["max_cycles"],
                      on_cycle=lambda _cycle: stamps.append(time.perf_counter()))
    starts = [coverage.map.start_pose] + [c.reached for c in log.cycles[:-1]]
    rows = [dict(zip(CYCLE_FIELDS, (map_name, method, c.cycle, c.kind, *np.round(start, 4), *np.round(c.reached, 4),
                                    c.new_points, round(c.coverage, 6), "", round(stamps[i + 1] - stamps[i], 4),
                                    round(c.sim_time, 3))))
            for i, (c, start) in enumerate(zip(log.cycles, starts))]
    return rows, len(coverage.map)


def _cycles_text(cycles, limit):
    return f">{limit}" if cycles is None else str(cycles)


def print_tables(results, maps, methods, max_cycles):
    """Print the Table 5.x layout: ours (thesis's) for every level and method."""
    for map_name in maps:
        points = next(r["points"] for r in results.values() if r["map"] == map_name)
        number = TABLE_NUMBERS.get(map_name, "")
        print(f"\nTable {number} - {map_name} map ({points} points): cycles to see each share of the map, ours (thesis)")
        print(f"{'seen [%]':>9}" + "".join(f"{m:>16}" for m in methods))
        for i, level in enumerate(LEVELS):
            cells = []
            for method in methods:
                cell = _cycles_text(results[(map_name, method)]["reached"][i], max_cycles)
                thesis = THESIS_TABLES.get(map_name, {}).get(method)
                cells.append(f"{cell} ({_cycles_text(thesis[i], THESIS_CAP)})" if thesis else cell)
            print(f"{int(level * 100):>9}" + "".join(f"{c:>16}" for c in cells))
        print(f"{'wall [s]':>9}" + "".join(f"{results[(map_name, m)]['seconds']:>16.1f}" for m in methods))
        if all(_flown(results[(map_name, m)]["rows"]) for m in methods):  # the ideal flight's own figures
            print(f"{'sim [s]':>9}" + "".join(f"{_sim_seconds(results[(map_name, m)]['rows']):>16.1f}" for m in methods))
            print(f"{'path [m]':>9}" + "".join(f"{results[(map_name, m)]['path']:>16.1f}"
                                             for m in methods))


def _flown(rows):
    return bool(rows) and rows[-1]["sim_time"] != ""


def _sim_seconds(rows):
    """The simulated seconds an ideal flight took to its last cycle (None for the thesis's loop)."""
    return float(rows[-1]["sim_time"]) if _flown(rows) else None


def rows_path(rows, start_pose):
    """[m] the path from ``start_pose`` through every cycle row's pose, as the tables give it (the
    bench and a campaign's offline runs alike)."""
    poses = np.array([[r["x"], r["y"], r["z"], r["yaw"]] for r in rows], dtype=float).reshape(-1, 4)
    return path_length(np.vstack([np.asarray(start_pose, dtype=float), poses]))


def write_outputs(results, out, maps, methods, sonar="thesis", flight="none", reading="ours", sensing="at_pose"):
    """cycles.csv, summary.csv and the PNGs under ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    with open(out / "cycles.csv", "w", newline="") as stream:
        writer = csv.DictWriter(stream, CYCLE_FIELDS)
        writer.writeheader()
        for map_name in maps:
            for method in methods:
                writer.writerows(results[(map_name, method)]["rows"])
    with open(out / "summary.csv", "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["map", "method", "sonar", "flight", "sensing", "reading", "scipy", "points", "cycles",
                         "coverage", "wall_seconds", "sim_seconds", "path_m"]
                        + [f"cycles_to_{int(level * 100)}" for level in LEVELS]
                        + [f"thesis_cycles_to_{int(level * 100)}" for level in LEVELS])
        for map_name in maps:
            for method in methods:
                r = results[(map_name, method)]
                thesis = THESIS_TABLES.get(map_name, {}).get(method, (None,) * 4)
                coverage = r["rows"][-1]["coverage"] if r["rows"] else 0
                sim_seconds = _sim_seconds(r["rows"])
                writer.writerow([map_name, method, sonar, flight, sensing, reading, scipy.__version__, r["points"],
                                 len(r["rows"]), coverage, round(r["seconds"], 2),
                                 "" if sim_seconds is None else round(sim_seconds, 1),
                                 round(r["path"], 2), *r["reached"], *thesis])

    def curve(rows, label):
        return label, [r["cycle"] for r in rows], [r["coverage"] for r in rows], "-"

    for (map_name, method), r in results.items():
        coverage_plot(out / f"coverage_{map_label(map_name)}_{method}.png", [curve(r["rows"], method)],
                      f"{method} on the {map_name} map")
    for method in methods:  # Figure 5.5: one method over every map, as coverage curves and the thesis's layout
        coverage_plot(out / f"figure_5_5_{method}.png",
                      [curve(results[(map_name, method)]["rows"], f"{map_name} map") for map_name in maps],
                      f"{method} on every map (thesis Figure 5.5)")
        levels_plot(out / f"figure_5_5_{method}_levels.png",
                    [(f"{map_name} map", results[(map_name, method)]["reached"], None, None) for map_name in maps],
                    f"{method}: cycles to each share of the map (thesis Figure 5.5's layout)")
    for (map_name, method), r in results.items():  # Figures 5.6-5.7: the first poses chosen
        rows = r["rows"][:8]
        pose_sequence_plot(out / f"figure_5_6_{map_label(map_name)}_{method}.png", load_map(map_name).walls,
                           [[row["x"], row["y"], row["z"], row["yaw"]] for row in rows], [row["coverage"] for row in rows],
                           f"{method}, {map_name}: the first poses\n(thesis Figures 5.6-5.7)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--maps", nargs="+", default=list(THESIS_TABLES), help="map names or files (default: the thesis's)")
    parser.add_argument("--methods", nargs="+", default=list(THESIS_METHODS),
                        help="registered planners (rosrun dron_path planners: scipy's methods, greedy, setcover, "
                             "an entry point's name) or module:Class, or 'all' for every scipy method")
    parser.add_argument("--config", default=str(DEFAULT_CONFIG), help="experiment parameters (YAML)")
    parser.add_argument("--out", default="results/bench", help="folder for the CSVs and PNGs")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs in parallel")
    parser.add_argument("--occlusion", choices=("off", "on"), default="off",
                        help="off: the thesis's sonar, which sees through walls (its tables compare); on: as flown")
    parser.add_argument("--flight", choices=("none", "ideal"), default="none",
                        help="none: the thesis's loop, poses counted as planned; ideal: the flown mission's "
                             "cycle (flight margin, bounds, routes) with a drone that flies every route perfectly")
    parser.add_argument("--sensing", choices=("at_pose", "continuous"), default=None,
                        help="what marks the map (config/coverage.yaml sensing/mode): at_pose, the thesis's, the cone "
                             "at each pose reached; continuous, every forward-sonar reading of the flight (with "
                             "--flight ideal)")
    parser.add_argument("--reading", choices=list(PRESETS), default=None,
                        help="how the thesis is read where it is open (config/coverage.yaml's reading: preset; "
                             "docs/reproduction.md): ours, thesis (the listing literally), thesis_figures")
    args = parser.parse_args(argv)
    methods = list(ALL_METHODS) if args.methods == ["all"] else args.methods
    for method in methods:
        try:
            registry.find(method)
        except ValueError as error:
            parser.error(str(error))
    config = load_config(args.config)
    max_cycles = config["optimizer"]["max_cycles"]
    sensing = args.sensing or config["sensing"]["mode"]
    if sensing != "at_pose" and args.flight != "ideal":
        parser.error(f"--sensing {sensing} marks the readings of a flight: take --flight ideal")

    from tqdm import tqdm

    began = time.perf_counter()
    results = {}
    runs = [(m, meth) for m in args.maps for meth in methods]
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool, \
            tqdm(total=len(runs), desc="coverage runs", unit="run") as bar:
        futures = [pool.submit(_run, m, meth, args.config, args.occlusion == "on", args.flight, args.reading,
                               args.sensing)
                   for m, meth in runs]
        for future in as_completed(futures):
            map_name, method, rows, points, seconds, path = future.result()
            results[(map_name, method)] = {"map": map_name, "rows": rows, "points": points, "seconds": seconds,
                                           "path": path,
                                           "reached": cycles_to_reach([r["coverage"] for r in rows], LEVELS)}
            bar.set_postfix_str(f"{map_name}/{method}: {len(rows)} cycles")
            bar.update()
    wall = time.perf_counter() - began
    reading = Reading.from_dict(dict(config["reading"], **({"preset": args.reading} if args.reading else {}))).label()
    print(f"\nreading {reading}, scipy {scipy.__version__}; sonar occlusion {args.occlusion}"
          + (" (the thesis's model)" if args.occlusion == "off" else "")
          + ("; the flown cycle with an ideal flight" if args.flight == "ideal" else "")
          + ("; sensing continuous" if sensing == "continuous" else ""))
    print_tables(results, args.maps, methods, max_cycles)
    out = Path(args.out)
    write_outputs(results, out, args.maps, methods, "occluded" if args.occlusion == "on" else "thesis", args.flight,
                  reading, sensing)
    print(f"\n{len(runs)} runs in {wall:.1f} s wall time with {args.jobs} job(s); CSVs and PNGs in {out}/")


if __name__ == "__main__":
    main()
