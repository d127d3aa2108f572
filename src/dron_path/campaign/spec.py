"""A campaign file (docs/campaigns.md), read strictly: every problem refused before anything runs,
naming the key and the reason.

    results: results/campaigns/smoke   # where the runs go (relative: to the current directory)
    seed: 2026                         # every run's seed derives from it
    mission_cores: 2.3                 # cores one flown mission takes (scripts/mission_bench)
    groups:
      - name: offline                  # a run's id starts with its group's name
        kind: offline                  # offline: the coverage bench's loop; flown: mission.launch
        maps: [square, L]
        methods: [Powell, greedy]      # any registered planner (rosrun dron_path planners)
        replicates: 2
        flight: none                   # offline: none (the thesis's loop) or ideal (the flown cycle, flown ideally)
        sonar: thesis                  # offline: thesis (sees through walls) or occluded (as flown)
        config: {optimizer: {max_cycles: 60}}   # over config/coverage.yaml
      - name: flown
        kind: flown
        maps: [square]
        methods: [setcover]
        replicates: 2
        arguments: {target: 0.1}       # mission.launch's arguments, checked as mission.launch checks them
        timeout: 900                   # [s] of wall time a flown run may take
"""

import difflib
import hashlib
import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass, field
from pathlib import Path
from typing import Optional

import yaml

from dron_path import settings
from dron_path.mission import arguments as mission_arguments
from dron_path.planning import registry
from dron_path.resources import share_dir
from dron_path.world.maps import MapFileError, load_map, map_label

KINDS = ("offline", "flown")
FLIGHTS = ("none", "ideal")
SONARS = ("thesis", "occluded")
TOP_KEYS = {"results": str, "seed": int, "mission_cores": float, "groups": list}
GROUP_KEYS = {"name": str, "kind": str, "maps": list, "methods": list, "replicates": int, "flight": str,
              "sonar": str, "config": dict, "arguments": dict, "timeout": float}
OFFLINE_ONLY, FLOWN_ONLY = ("flight", "sonar", "config"), ("arguments", "timeout")
# mission.launch's arguments a campaign sets itself, per run
OWNED_ARGUMENTS = ("map", "method", "results_dir", "resume", "seed")
DEFAULT_MISSION_CORES = 2.3  # 0.91 CPU s per simulated s at a real-time factor of 2.54 (docs/speed.md)
DEFAULT_TIMEOUT = 3600.0     # [s] of wall time for a flown run


class CampaignError(ValueError):
    """A campaign file that cannot run; the message names the file, the key and the reason."""


@dataclass(frozen=True)
class Run:
    """One run of a campaign: what it is, its seed, and where its results go."""

    id: str
    group: str
    kind: str
    map: str
    method: str
    replicate: int
    seed: int
    flight: str = "none"
    sonar: str = "thesis"
    config: dict = field(default_factory=dict)
    arguments: dict = field(default_factory=dict)
    timeout: float = DEFAULT_TIMEOUT

    def as_dict(self):
        return {name: getattr(self, name) for name in self.__dataclass_fields__}


@dataclass(frozen=True)
class Campaign:
    path: Path
    results: Path
    seed: int
    mission_cores: float
    runs: tuple

    @property
    def flown(self):
        return [run for run in self.runs if run.kind == "flown"]


def run_seed(campaign_seed, map_name, replicate):
    """A run's seed: the campaign's, the map's (its name, or its file's stem: the same wherever the
    file lies) and the replicate's, hashed (the same for every method of one map and replicate, so
    methods meet the same noise and the same perturbation)."""
    digest = hashlib.sha256(f"{campaign_seed}/{map_name}/{replicate}".encode()).digest()
    return int.from_bytes(digest[:4], "big") & 0x7FFFFFFF


def mission_launch_arguments():
    """The names of mission.launch's <arg>s."""
    tree = ElementTree.parse(share_dir() / "launch" / "mission.launch")
    return [arg.get("name") for arg in tree.getroot().iter("arg") if arg.get("default") is not None]


def _unknown(where, keys, known):
    for key in keys:
        if key not in known:
            close = difflib.get_close_matches(str(key), list(known), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; known: {', '.join(known)}"
            raise CampaignError(f"{where}: unknown key {key!r}{hint}")


KIND_NAMES = {int: "a whole number", float: "a number", str: "a string", list: "a list", dict: "a mapping"}


def _typed(where, value, kind):
    if kind is float and isinstance(value, int) and not isinstance(value, bool):
        return float(value)
    if not isinstance(value, kind) or isinstance(value, bool):
        hint = " (YAML reads a bare yes, no, on or off as true or false: quote it)" if isinstance(value, bool) else ""
        raise CampaignError(f"{where} must be {KIND_NAMES[kind]}, got {value!r}{hint}")
    return value


def _names(where, value):
    if isinstance(value, str):
        value = [value]
    if not value or not all(isinstance(v, str) and v for v in value):
        raise CampaignError(f"{where} must be a name or a non-empty list of names, got {value!r}")
    return list(value)


def _group(where, group, index, campaign_seed):
    if not isinstance(group, dict):
        raise CampaignError(f"{where} must be a mapping, got {group!r}")
    _unknown(where, group, list(GROUP_KEYS))
    group = {key: _typed(f"{where}/{key}", value, GROUP_KEYS[key]) if key not in ("maps", "methods") else value
             for key, value in group.items()}
    kind = group.get("kind")
    if kind not in KINDS:
        raise CampaignError(f"{where}/kind must be one of {', '.join(KINDS)}, got {kind!r}")
    for key in FLOWN_ONLY if kind == "offline" else OFFLINE_ONLY:
        if key in group:
            raise CampaignError(f"{where}/{key}: a {kind} group has no {key} (only a "
                                f"{'flown' if kind == 'offline' else 'offline'} one does)")
    name = group.get("name", f"{kind}{index}")
    if not name.replace("_", "").replace("-", "").isalnum():
        raise CampaignError(f"{where}/name must be letters, digits, - and _, got {name!r}")
    maps = _names(f"{where}/maps", group.get("maps"))
    for map_name in maps:
        try:
            load_map(map_name)
        except MapFileError as error:
            raise CampaignError(f"{where}/maps: {error}") from None
    methods = _names(f"{where}/methods", group.get("methods"))
    for method in methods:
        try:
            registry.find(method)
        except ValueError as error:
            raise CampaignError(f"{where}/methods: {error}") from None
    replicates = group.get("replicates", 1)
    if replicates < 1:
        raise CampaignError(f"{where}/replicates must be at least 1, got {replicates}")
    common = {}
    if kind == "offline":
        common["flight"] = group.get("flight", "none")
        common["sonar"] = group.get("sonar", "thesis")
        for key, allowed in (("flight", FLIGHTS), ("sonar", SONARS)):
            if common[key] not in allowed:
                raise CampaignError(f"{where}/{key} must be one of {', '.join(allowed)}, got {common[key]!r}")
        common["config"] = group.get("config", {})
        try:
            merged = settings.merged(settings.defaults("coverage.yaml"), common["config"], f"{where}/config")
        except settings.ConfigError as error:
            raise CampaignError(str(error)) from None
        if merged["sensing"]["mode"] != "at_pose" and common["flight"] != "ideal":
            raise CampaignError(f"{where}/config/sensing/mode: {merged['sensing']['mode']} marks the readings of a "
                                "flight, and flight none flies none: set flight: ideal")
        if "perturbation" in common["config"] and "seed" in (common["config"]["perturbation"] or {}):
            raise CampaignError(f"{where}/config/perturbation/seed: the campaign sets each replicate's seed itself")
    else:
        given = {str(key): "" if value is None else str(value).lower() if isinstance(value, bool) else str(value)
                 for key, value in group.get("arguments", {}).items()}
        _unknown(f"{where}/arguments", given, [a for a in mission_launch_arguments() if a not in OWNED_ARGUMENTS])
        problems = mission_arguments.problems(given)
        if problems:
            raise CampaignError(f"{where}/arguments: {problems[0]}")
        common["arguments"] = given
        common["timeout"] = group.get("timeout", DEFAULT_TIMEOUT)
        if common["timeout"] <= 0:
            raise CampaignError(f"{where}/timeout must be positive [s], got {common['timeout']}")
    tag = "" if kind == "flown" else f"{common['flight']}-{common['sonar']}-"
    return [Run(id=f"{name}-{tag}{map_label(map_name)}-{method.replace(':', '.')}-r{replicate:02d}", group=name, kind=kind,
                map=map_name, method=method, replicate=replicate,
                seed=run_seed(campaign_seed, map_label(map_name), replicate), **common)
            for map_name in maps for method in methods for replicate in range(replicates)]


def load(path, results: Optional[str] = None):
    """The Campaign of the file at ``path`` (``results`` overrides its results folder); CampaignError
    names the key and the reason of the first problem."""
    path = Path(path)
    try:
        with open(path) as stream:
            document = yaml.safe_load(stream)
    except (OSError, yaml.YAMLError) as error:
        raise CampaignError(f"{path}: cannot read the campaign: {error}") from None
    if not isinstance(document, dict):
        raise CampaignError(f"{path}: a campaign is a mapping with results, seed and groups")
    _unknown(str(path), document, list(TOP_KEYS))
    for key in ("results", "groups"):
        if key not in document:
            raise CampaignError(f"{path}: {key} is missing")
    values = {key: _typed(f"{path}: {key}", value, TOP_KEYS[key]) for key, value in document.items()}
    seed = values.get("seed", 0)
    if not 0 <= seed < 2 ** 31:
        raise CampaignError(f"{path}: seed must be from 0 to 2147483647, got {seed}")
    mission_cores = values.get("mission_cores", DEFAULT_MISSION_CORES)
    if mission_cores <= 0:
        raise CampaignError(f"{path}: mission_cores must be positive, got {mission_cores}")
    if not values["groups"]:
        raise CampaignError(f"{path}: groups is empty: nothing to run")
    runs = []
    for index, group in enumerate(values["groups"], 1):
        runs += _group(f"{path}: groups[{index}]", group, index, seed)
    seen = set()
    for run in runs:
        if run.id in seen:
            raise CampaignError(f"{path}: two runs are both {run.id!r}: give their groups different names")
        seen.add(run.id)
    return Campaign(path, Path(results or values["results"]), seed, mission_cores, tuple(runs))
