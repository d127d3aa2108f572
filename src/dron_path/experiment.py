"""One run of the offline coverage experiment (chapter 5): a map, a method, the §4.3 loop."""

from pathlib import Path

import yaml

from dron_path.coverage import Coverage
from dron_path.maps import load_map
from dron_path.optimization import PoseOptimization

DEFAULT_CONFIG = Path(__file__).resolve().parents[2] / "config" / "coverage.yaml"


def load_config(path=DEFAULT_CONFIG):
    """The experiment's parameters (config/coverage.yaml layout) as a dict of sections."""
    with open(path) as stream:
        config = yaml.safe_load(stream) or {}
    for section in ("sonar", "optimizer", "recommend"):
        if not isinstance(config.get(section, {}), dict):
            raise ValueError(f"{path}: {section} must be a mapping")
        config.setdefault(section, {})
    return config


def make_optimization(map_name, method, config):
    """A fresh Coverage of ``map_name`` and the PoseOptimization running ``method`` over it."""
    coverage = Coverage.from_config(load_map(map_name), config)
    optimizer = config["optimizer"]
    return PoseOptimization(coverage, method, maxiter=int(optimizer.get("maxiter", 4000)),
                            margin=float(optimizer.get("margin", 1e-4)))


def run_experiment(map_name, method, config, on_cycle=None):
    """Run one map x method to the configured target; returns (PoseOptimization, its Cycles)."""
    optimization = make_optimization(map_name, method, config)
    optimizer = config["optimizer"]
    cycles = optimization.run(max_cycles=int(optimizer.get("max_cycles", 500)),
                              target=float(optimizer.get("target", 1.0)), on_cycle=on_cycle)
    return optimization, cycles
