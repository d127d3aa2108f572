"""Planners by name (docs/planners.md): what ``method:=`` names, the same in mission.launch, the
coverage bench and the ideal flight.

The built-ins register here, in code (a catkin devel space has no package metadata): every scipy
method of the thesis's loop (§4.3) and the greedy, setcover and sweep planners.  An outside planner comes in
by ``module:Class`` (importable from the node's PYTHONPATH), or by name through an entry point of
the group ``dron_path.planners`` of a package installed with pip.  It is a CycleLoop subclass
built as ``Class(coverage, settings)``: ``coverage`` the Coverage to plan over (its map's bounds the
flight envelope, its seen set the mission's), ``settings`` its ``planner:`` section of the
configuration read strictly against the class's ``defaults`` mapping.  Each cycle its ``propose()``
returns a Proposal (the pose to look from) or None when nothing is left to gain, and ``observe(new)``
hears how many new points the pose reached saw.  The §6.2 factory the thesis asks for.
"""

import importlib
import inspect
from collections.abc import Mapping
from dataclasses import dataclass, replace
from importlib import metadata

from dron_path import settings
from dron_path.coverage.candidates import CandidateGrid, CandidateSet
from dron_path.coverage.reading import Reading
from dron_path.planning.optimization import (
    ALL_METHODS,
    LISTING_START_POSES,
    CycleLoop,
    PoseOptimization,
    thesis_start_poses,
)
from dron_path.planning.perturbation import Perturbation
from dron_path.planning.planners import GreedyPlanner, SetCoverPlanner
from dron_path.planning.runs import RunSettings
from dron_path.planning.sweep import SweepPlanner, SweepSettings

ENTRY_POINTS = "dron_path.planners"
OUTSIDE_SECTION = "planner"  # the configuration section an outside planner reads (its own keys)


@dataclass(frozen=True)
class Registration:
    """A planner as ``method:=`` names it: how to build it, and the configuration it reads."""

    name: str
    build: object  # build(coverage, config) -> CycleLoop; config: config/coverage.yaml's sections
    reads: Mapping  # {section: the keys of it that it reads, or None for all} of the configuration
    summary: str
    origin: str  # built-in, the entry point's distribution, or the module:Class it was loaded from
    defaults: Mapping = None  # an outside planner's ``planner:`` keys and their defaults


def _perturbation(config):
    return Perturbation.from_dict(config.get("perturbation"))


def _scipy(method):
    def build(coverage, config):
        optimizer = config["optimizer"]
        reading = Reading.from_dict(config.get("reading"))
        starts = LISTING_START_POSES if reading.start_poses == "listing" else thesis_start_poses(coverage.map.bounds)
        return PoseOptimization(coverage, method, maxiter=optimizer["maxiter"], margin=optimizer["margin"],
                                start_poses=_perturbation(config).starts(starts), reading=reading,
                                diff_step=optimizer["diff_step"])
    return Registration(method, build, {"optimizer": ("maxiter", "margin", "diff_step"), "reading": None,
                                        "perturbation": None},
                        f"scipy.optimize.minimize({method!r}) from the thesis's cardinal starts, recommend_pose after "
                        "a stalled cycle (§4.3)", "built-in")


def _candidates(coverage, config):
    grid = CandidateGrid.from_dict(config["candidates"])
    grid = replace(grid, offset=_perturbation(config).grid_offset(grid.spacing, grid.yaw_steps))
    return CandidateSet(coverage, grid)


def _greedy(coverage, config):
    return GreedyPlanner(coverage, _candidates(coverage, config))


def _continuous(config):
    return config.get("sensing", {}).get("mode") == "continuous"


def _setcover(coverage, config):
    setcover = config["setcover"]
    runs = RunSettings.from_section("setcover", setcover) if setcover["runs"] and _continuous(config) else None
    return SetCoverPlanner(coverage, _candidates(coverage, config), time_limit=setcover["time_limit"],
                           yaw_weight=setcover["yaw_weight"], mip_gap=setcover["mip_gap"], runs=runs)


def _sweep(coverage, config):
    return SweepPlanner(coverage, lambda: _candidates(coverage, config), SweepSettings.from_dict(config["sweep"]),
                        yaw_weight=config["setcover"]["yaw_weight"], clearance=config["candidates"]["clearance"],
                        runs=_continuous(config),
                        time_limit=config["setcover"]["time_limit"], mip_gap=config["setcover"]["mip_gap"])


BUILT_IN = {registration.name: registration for registration in (
    *(_scipy(method) for method in ALL_METHODS),
    Registration("greedy", _greedy, {"candidates": None, "perturbation": None}, "the candidate pose that sees the "
                 "most unseen points, each cycle", "built-in"),
    Registration("setcover", _setcover, {"candidates": None, "setcover": None, "sensing": ("mode",),
                                         "perturbation": None}, "the fewest candidate poses that see every point "
                 "(an integer program), flown as a short tour (in runs with sensing: continuous)", "built-in"),
    Registration("sweep", _sweep, {"sweep": None, "candidates": None, "setcover": ("yaw_weight", "time_limit", "mip_gap"),
                                   "sensing": ("mode",), "perturbation": None},
                 "rings facing the surfaces at overlapping heights, swept by the forward sonar between the "
                 "stops (sensing: continuous); a set cover of what is left finishes", "built-in"),
)}


def outside(cls, name, origin):
    """The Registration of an outside planner class; ValueError when it does not keep the protocol."""
    if not (inspect.isclass(cls) and issubclass(cls, CycleLoop)):
        raise ValueError(f"planner {name!r} ({origin}) must be a dron_path.planning.optimization.CycleLoop "
                         f"subclass, got {cls!r}")
    defaults = getattr(cls, "defaults", {})
    if not isinstance(defaults, Mapping):
        raise ValueError(f"planner {name!r} ({origin}): its defaults must be a mapping, got {defaults!r}")

    def build(coverage, config):
        given = config.get(OUTSIDE_SECTION) or {}
        return cls(coverage, settings.merged(dict(defaults), given, f"{OUTSIDE_SECTION} ({name})"))
    summary = (inspect.getdoc(cls) or "").split("\n")[0]
    return Registration(name, build, {OUTSIDE_SECTION: None} if defaults else {}, summary, origin, dict(defaults))


def _entry_points():
    """{name: entry point} of the installed packages' dron_path.planners."""
    return {point.name: point for point in metadata.entry_points(group=ENTRY_POINTS)}


def registered():
    """{name: Registration} of the built-ins and every entry point's planner (loaded)."""
    found = dict(BUILT_IN)
    for name, point in _entry_points().items():
        if name not in found:
            found[name] = _load_entry_point(name, point)
    return found


def _load_entry_point(name, point):
    try:
        cls = point.load()
    except Exception as error:  # an outside package: whatever it raises is named with it
        raise ValueError(f"planner {name!r}: its entry point {point.value!r} does not load: {error}") from None
    return outside(cls, name, f"entry point {point.value}")


def find(method):
    """The Registration ``method`` names: a built-in, ``module:Class``, or an entry point's name;
    ValueError saying what exists otherwise."""
    if method in BUILT_IN:
        return BUILT_IN[method]
    if isinstance(method, str) and ":" in method:
        module_name, _, class_name = method.partition(":")
        try:
            cls = getattr(importlib.import_module(module_name), class_name)
        except (ImportError, AttributeError) as error:
            raise ValueError(f"planner {method!r} cannot be loaded: {error}") from None
        return outside(cls, method, method)
    points = _entry_points()
    if method in points:
        return _load_entry_point(method, points[method])
    raise ValueError(f"unknown method {method!r}; choose from {', '.join([*BUILT_IN, *points])}, "
                     "or name a planner class as module:Class (docs/planners.md)")


def make(coverage, method, config):
    """The cycle loop running ``method`` over ``coverage`` with ``config`` (config/coverage.yaml's
    sections, and ``planner:`` for an outside planner); ValueError for an unknown method or a
    ``planner:`` key its class does not have."""
    return find(method).build(coverage, config)
