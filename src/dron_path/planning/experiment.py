"""One run of the offline coverage experiment (chapter 5): a map, a method, the §4.3 loop.

A method is any planner the registry names (dron_path.planning.registry: scipy's methods, greedy,
setcover, an outside planner's module:Class or entry point); all of them run the same cycle loop.
"""


import yaml

from dron_path import settings
from dron_path.coverage.coverage import Coverage
from dron_path.planning import registry
from dron_path.resources import config_path
from dron_path.world.maps import load_map

THESIS_CAP = 500  # cycles the thesis's runs had
# Tables 5.1-5.3: cycles to reach 25/50/75/100 % (None: not reached in THESIS_CAP cycles).
THESIS_TABLES = {
    "square": {"Powell": (8, 28, 44, 169), "COBYLA": (18, 33, 68, 192), "Nelder-Mead": (17, 35, 61, 330)},
    "L": {"Powell": (8, 21, 36, 185), "COBYLA": (10, 33, 59, 185), "Nelder-Mead": (16, 41, 56, 315)},
    "H": {"Powell": (12, 29, 53, 199), "COBYLA": (17, 44, 86, 300), "Nelder-Mead": (22, 55, 112, None)},
}
TABLE_NUMBERS = {"square": "5.1", "L": "5.2", "H": "5.3"}

DEFAULT_CONFIG = config_path("coverage.yaml")


def load_config(path=DEFAULT_CONFIG):
    """The experiment's parameters: the YAML file at ``path`` (config/coverage.yaml's layout, any
    subset of it) over the package's config/coverage.yaml; ConfigError names an unknown or
    mistyped key."""
    with open(path) as stream:
        given = yaml.safe_load(stream) or {}
    return settings.merged(settings.defaults("coverage.yaml"), given, str(path))


def make_method(coverage, method, config):
    """The cycle loop running ``method`` over ``coverage`` (registry.make: a candidate planner's
    candidate set is computed here, seconds for a 10,000-point map); ValueError names what exists."""
    return registry.make(coverage, method, config)


def make_coverage(map_name, config):
    """A fresh Coverage of ``map_name`` with the sonar of ``config``."""
    return Coverage.from_config(load_map(map_name), config)


def make_optimization(map_name, method, config):
    """A fresh Coverage of ``map_name`` and the cycle loop running ``method`` over it."""
    return make_method(make_coverage(map_name, config), method, config)


def run_experiment(map_name, method, config, on_cycle=None):
    """Run one map x method to the configured target; returns (PoseOptimization, its Cycles)."""
    optimization = make_optimization(map_name, method, config)
    optimizer = config["optimizer"]
    cycles = optimization.run(max_cycles=optimizer["max_cycles"], target=optimizer["target"], on_cycle=on_cycle)
    return optimization, cycles
