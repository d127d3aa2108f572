"""``python -m dron_path.campaign.offline <run folder>``: one offline run of a campaign, the coverage
bench's loop (dron_path.bench.coverage.run_rows) under the run's configuration and perturbation;
writes the run folder's cycles.csv and figures.json.  A process of its own, so that runs on one
worker's threads share no interpreter lock and a killed worker takes its runs with it."""

import csv
import json
import sys
import time
from pathlib import Path

import scipy

from dron_path import settings
from dron_path.bench.coverage import CYCLE_FIELDS, LEVELS, rows_path, run_rows
from dron_path.coverage.reading import Reading
from dron_path.planning import registry
from dron_path.planning.optimization import cycles_to_reach
from dron_path.world.maps import load_map

LEVEL_KEYS = [f"cycles_to_{int(level * 100)}" for level in LEVELS]


def effective_config(run):
    """config/coverage.yaml under the run's overrides, its sonar model and its replicate's
    perturbation (replicate 0: none); an outside planner with a ``seed`` key gets the run's seed."""
    config = settings.merged(settings.defaults("coverage.yaml"), run["config"], f"{run['id']}: config")
    config["sonar"]["occlusion"] = run["sonar"] == "occluded"
    seed = None if run["replicate"] == 0 else run["seed"]
    config["perturbation"]["seed"] = seed
    defaults = registry.find(run["method"]).defaults or {}
    if seed is not None and "seed" in defaults:
        config["planner"] = dict(config.get("planner") or {}, seed=seed)
    return config


def figures(run, rows, points, config, seconds):
    """The run's figures (the table's columns) from its cycle rows."""
    coverages = [row["coverage"] for row in rows]
    reached = cycles_to_reach(coverages, LEVELS)
    return {"cycles": len(rows), "coverage": coverages[-1] if coverages else 0.0, "points": points,
            "path_m": round(rows_path(rows, load_map(run["map"]).start_pose), 2),
            "sim_seconds": float(rows[-1]["sim_time"]) if rows and rows[-1].get("sim_time") not in ("", None) else None,
            "sensing": config["sensing"]["mode"],
            "wall_seconds": round(seconds, 2), "max_cycles": config["optimizer"]["max_cycles"],
            "reading": Reading.from_dict(config["reading"]).label(), "scipy": scipy.__version__,
            **dict(zip(LEVEL_KEYS, reached))}


def execute(folder):
    """Run the run described by ``folder``/run.json; write cycles.csv and figures.json there."""
    folder = Path(folder)
    run = json.loads((folder / "run.json").read_text())["run"]
    config = effective_config(run)
    began = time.perf_counter()
    rows, points = run_rows(run["map"], run["method"], config, run["flight"])
    seconds = time.perf_counter() - began
    with open(folder / "cycles.csv", "w", newline="") as stream:
        writer = csv.DictWriter(stream, CYCLE_FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    (folder / "figures.json").write_text(json.dumps(figures(run, rows, points, config, seconds)))


if __name__ == "__main__":
    execute(sys.argv[1])
