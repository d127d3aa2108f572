"""The sweep planner (``method:=sweep``): rings along the surfaces, facing them, flown so that the
forward sonar sweeps the walls between the stops (``sensing: continuous``).

A station stands ``standoff`` off a surface column along its normal, facing it, at one of the ring
heights; the heights are spaced so that the bands the cone sweeps on a surface overlap (a band is
``2 * standoff * tan(half_angle)`` tall, ``overlap`` of it shared with the next ring's).  Stations lie
``spacing`` apart along each ring: a cell grid over the stations keeps one per cell and heading.
A station must be inside the flight bounds, ``clearance`` clear of every wall and obstacle, and see its
own column's point at its height (the occluded cone); each column takes the furthest standoff that
fits (a pillar near a wall, the H's door take closer ones).  Every station of every ring is flown
in one short tour (``dron_path.planning.tour``: nearest neighbour and 2-opt, turns costed).  With
``sensing: continuous`` the tour is flown in runs: consecutive stations close together (``run_gap``,
``run_turn``, up to ``run_length``) are one proposal, its last station the pose and the others via
poses passed at ``pass_speed`` without stopping, so the cone sweeps the wall in one flight.
Whatever the sweep leaves unseen (the bands' edges a flight misses, points only another view sees)
is finished over the candidate set by a set cover of it flown as a tour from the sweep's end
(``CoverFinish``), so the planner reaches every coverable point.  With ``sensing: at_pose``
only the stations mark, and the sweep is a plan of stops like any other.
"""

from dataclasses import dataclass
from math import radians

import numpy as np

from dron_path import settings
from dron_path.coverage.sonar import sonar_cone_visible_pairs
from dron_path.planning.optimization import CycleLoop
from dron_path.planning.planners import CoverFinish
from dron_path.planning.runs import RunSettings
from dron_path.planning.tour import tour_order

YAW_SECTORS = 16  # headings a station cell tells apart: one station per cell and heading
_SWEEP = settings.defaults("coverage.yaml")["sweep"]


@dataclass(frozen=True)
class SweepSettings:
    """config/coverage.yaml's ``sweep`` section, validated (run_turn in degrees there, radians here)."""

    standoffs: tuple = tuple(_SWEEP["standoffs"])
    spacing: float = _SWEEP["spacing"]
    overlap: float = _SWEEP["overlap"]
    pass_speed: float = _SWEEP["pass_speed"]
    run_gap: float = _SWEEP["run_gap"]
    run_turn: float = radians(_SWEEP["run_turn"])
    run_length: float = _SWEEP["run_length"]

    def __post_init__(self):
        standoffs = tuple(float(s) for s in self.standoffs)
        if not standoffs or any(s <= 0 for s in standoffs):
            raise ValueError(f"sweep/standoffs must be positive distances [m], got {list(self.standoffs)}")
        object.__setattr__(self, "standoffs", standoffs)
        if not self.spacing > 0:
            raise ValueError(f"sweep/spacing must be positive [m], got {self.spacing}")
        if not 0 <= self.overlap < 1:
            raise ValueError(f"sweep/overlap must be in [0, 1), got {self.overlap}")
        self.runs  # building the RunSettings validates the run keys, as setcover's are

    @property
    def runs(self):
        """The RunSettings its tour is cut into runs by (sensing: continuous)."""
        return RunSettings(self.pass_speed, self.run_gap, self.run_turn, self.run_length, "sweep")

    @classmethod
    def from_dict(cls, values=None):
        values = dict(values or {})
        if "run_turn" in values:
            values["run_turn"] = radians(values["run_turn"])
        return cls(**values)


def ring_heights(point_z, bounds_z, band_half, overlap):
    """Heights [m] of the rings sweeping surfaces from ``point_z``'s lowest to highest point, each
    band ``2 * band_half`` tall sharing ``overlap`` of it with the next, clipped into ``bounds_z``."""
    low, high = float(np.min(point_z)), float(np.max(point_z))
    step = 2 * band_half * (1 - overlap)
    first, last = low + band_half * (1 - overlap), high - band_half * (1 - overlap)
    count = max(1, int(np.ceil((last - first) / step - 1e-9)) + 1)
    heights = first + step * np.arange(count)
    return np.unique(np.clip(heights, bounds_z[0], bounds_z[1]))


def sweep_rings(coverage, sweep=SweepSettings(), clearance=0.3):
    """The rings of stations (a list of (K, 4) arrays, bottom up, unordered within a ring) sweeping
    ``coverage``'s surfaces under its cone and bounds.

    Each surface column takes the furthest standoff whose station fits at the bounds' middle height
    (a further station sweeps a taller band); each standoff's columns get their own ring heights,
    and a station that does not fit at a height (over a low obstacle, say) is left out there."""
    cmap, cone = coverage.map, coverage.cone
    bounds = cmap.bounds
    # the surface columns: the map's points grouped by (x, y) and horizontal normal
    columns, column_of = np.unique(np.round(np.column_stack([cmap.points[:, :2], cmap.normals[:, :2]]), 6), axis=0,
                                   return_inverse=True)
    column_of = column_of.ravel()
    normal = columns[:, 2:4] / np.maximum(np.hypot(columns[:, 2], columns[:, 3]), 1e-12)[:, None]
    facing = np.arctan2(-normal[:, 1], -normal[:, 0])
    flat = np.hypot(columns[:, 2], columns[:, 3]) > 0.5  # faces a horizontal sonar meets

    def stations(todo, standoff, height):
        """(K, 4) the stations of columns ``todo`` at ``standoff`` and ``height``, and which fit."""
        order = np.lexsort((np.abs(cmap.points[:, 2] - height), column_of))
        nearest = order[np.r_[True, np.diff(column_of[order]) != 0]]  # each column's point nearest the height
        pose = np.column_stack([columns[todo, :2] + standoff * normal[todo], np.full(len(todo), height), facing[todo]])
        fits = np.all((pose[:, :3] >= bounds[:3, 0]) & (pose[:, :3] <= bounds[:3, 1]), axis=1)
        fits &= cmap.surfaces.is_free(pose[:, :3], clearance)
        target = nearest[todo[fits]]
        fits[fits] = sonar_cone_visible_pairs(cmap.points[target], cmap.normals[target], pose[fits], cone,
                                              coverage.surfaces)
        return pose, fits

    middle = 0.5 * (bounds[2, 0] + bounds[2, 1])
    todo = np.flatnonzero(flat)
    rings = []
    for standoff in sorted(sweep.standoffs, reverse=True):
        if not len(todo):
            break
        _, fits = stations(todo, standoff, middle)
        mine, todo = todo[fits], todo[~fits]
        if not len(mine):
            continue
        reach = min(standoff, cone.range * np.cos(cone.half_angle))
        for height in ring_heights(cmap.points[:, 2], bounds[2], reach * np.tan(cone.half_angle), sweep.overlap):
            pose, fits = stations(mine, standoff, height)
            if fits.any():
                rings.append(_thin(pose[fits], sweep.spacing))
    return sorted(rings, key=lambda ring: ring[0, 2])  # bottom up (stable: further standoffs first)


def _thin(stations, spacing):
    """One station per ``spacing`` cell and heading sector (the first in cell order)."""
    cells = np.floor(stations[:, :2] / spacing).astype(int)
    sector = np.floor(np.mod(stations[:, 3], 2 * np.pi) / (2 * np.pi / YAW_SECTORS)).astype(int) % YAW_SECTORS
    _, keep = np.unique(np.column_stack([cells, sector]), axis=0, return_index=True)
    return stations[np.sort(keep)]


class SweepPlanner(CycleLoop):
    """Rings facing the surfaces at overlapping heights, flown station by station in one tour (the
    forward sonar sweeps between them with continuous sensing); a set cover of what is left finishes."""

    method = "sweep"

    def __init__(self, coverage, candidates, sweep=SweepSettings(), start=None, yaw_weight=None, clearance=0.3,
                 runs=False, time_limit=None, mip_gap=None):
        """``candidates``: the CandidateSet to finish over, or a callable making it when first needed
        (seconds for a room: a sweep that sees everything needs none); ``runs``: propose the tour's
        runs (continuous sensing), not its stations one by one; ``yaw_weight``, ``time_limit`` and
        ``mip_gap``: the tour's and the finishing cover's (config/coverage.yaml's setcover section by default)."""
        super().__init__(coverage)
        setcover = settings.defaults("coverage.yaml")["setcover"]
        yaw_weight = setcover["yaw_weight"] if yaw_weight is None else yaw_weight
        self._candidates = candidates
        self.finish = CoverFinish(setcover["time_limit"] if time_limit is None else time_limit, yaw_weight, mip_gap)
        here = coverage.map.start_pose if start is None else np.asarray(start, float)
        self.here = here  # where the last proposal ends: the finishing tour starts there
        rings = sweep_rings(coverage, sweep, clearance)
        stations = np.vstack(rings) if rings else np.empty((0, 4))
        # one tour over every ring's stations: measured against flying the rings one after the other
        # bottom up, it flies the ideal flight's square in 177 s instead of 228, the office in 566
        # instead of 942 (a face swept up and down before the next, not the room ringed at each height)
        self.stations = stations[tour_order(here, stations, yaw_weight)]
        self.sweep = sweep
        # the queue holds runs: (S, 4) stations each, flown through to the last
        self.queue = [self.stations[run] for run in sweep.runs.split(self.stations)] if runs \
            else [station[None] for station in self.stations]

    @property
    def candidates(self):
        if callable(self._candidates):
            self._candidates = self._candidates()
        return self._candidates

    def propose(self):
        while self.queue:
            run = self.queue.pop(0)
            # a station whose view is all seen is passed over (in a run too: the run flies straight
            # between its neighbours): the sweep that saw it went by already
            fresh = np.flatnonzero([self.coverage.new_points(pose) > 0 for pose in run])
            if len(fresh):
                run = run[fresh]
                self.here = run[-1].copy()
                return self.sweep.runs.proposal(run, "sweep")
        proposal = self.finish.propose(self.candidates, self.coverage.seen, self.here)
        if proposal is not None:
            self.here = proposal.pose.copy()
        return proposal
