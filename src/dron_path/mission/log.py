"""The record of a flown mission: one row per cycle, a summary, a CSV and a coverage plot.

Rows hold the pose planned, the pose reached (the estimate the map was marked from), the ground
truth when known, the points new, the coverage and the simulated time; the summary gives cycles
to 25/50/75/100 %, sim and wall time (both from the start to the last cycle), the path flown, and
how far the estimate was from the ground truth at the cycles' ends, and how the mission ended
("interrupted" until it ends: what a killed mission's record says).  ``read_cycles`` reads a
record back, so a mission can resume where another stopped.
"""

import csv
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Optional

import numpy as np

from dron_path.localization.error_stats import position_errors
from dron_path.planning.optimization import cycles_to_reach
from dron_path.planning.tour import path_length
from dron_path.plots import coverage_plot
from dron_path.world.maps import load_map

LEVELS = (0.25, 0.5, 0.75, 1.0)
# What produced a run, recorded in its summary so that tables compare like with like: the sonar
# model (occluded, or the thesis's, which sees through walls), what marked the map (at_pose or
# continuous sensing), the coverage target, the flight margins the planner keeps, the simulator (or
# the real drone), the package's commit, the reading of the thesis (dron_path.coverage.reading) and
# scipy's version (its methods change between versions).
SETTINGS = ("sonar", "sensing", "target", "wall_clearance", "min_height", "drone", "commit", "reading", "scipy")


@dataclass
class MissionCycle:
    cycle: int
    kind: str           # how the method chose the pose (cardinal, recommended, greedy, setcover)
    outcome: str        # the waypoint goal's end: succeeded, aborted (and why), ...
    planned: np.ndarray  # x, y, z [m], yaw [rad]
    reached: np.ndarray  # the estimate the map was marked from
    truth: np.ndarray    # ground truth, or NaN without a simulator
    new_points: int
    coverage: float
    sim_time: float      # [s] at the end of the cycle


@dataclass
class MissionLog:
    map_name: str
    method: str
    start_pose: np.ndarray
    cycles: list = field(default_factory=list)
    wall_start: float = field(default_factory=time.monotonic)
    sim_start: float = 0.0
    wall_end: Optional[float] = None  # monotonic time of the last cycle's end
    ended: str = "interrupted"        # done, or stopped and why; interrupted while the mission runs
    wall_before: float = 0.0          # [s] wall time of the cycles resumed from an earlier record
    points: Optional[int] = None      # the map's points, and those some pose can see (coverage counts
    coverable_points: Optional[int] = None  # these: the rest are behind obstacles or too close to them)
    settings: dict = field(default_factory=dict)  # what produced the run (SETTINGS), for the tables
    readings: dict = field(default_factory=dict)  # cycle -> (S, 4) poses its forward-sonar readings marked
                                                  # from (continuous sensing; readings.csv)
    readings_marked: Optional[int] = None   # flown, continuous: the readings paired with an estimate ...
    readings_dropped: Optional[int] = None  # ... and those none came within stamp_tolerance of (never marked)
    readings_truth: dict = field(default_factory=dict)  # cycle -> (S, 4) the ground truth at the readings'
                                                        # stamps (readings_truth.csv), when simulated
    coverage_truth: Optional[float] = None  # the share the sonar saw from where the drone truly was
                                            # (None without a simulator)

    def add(self, cycle, readings=None, readings_truth=None):
        """Log a MissionCycle, and with continuous sensing the (S, 4) readings it marked from (and
        the ground truth at their stamps, when there is one)."""
        self.cycles.append(cycle)
        if readings is not None:
            self.readings[cycle.cycle] = np.asarray(readings, float).reshape(-1, 4)
        if readings_truth is not None:
            self.readings_truth[cycle.cycle] = np.asarray(readings_truth, float).reshape(-1, 4)
        self.wall_end = time.monotonic()

    def summary(self):
        """The mission's figures as a flat dict."""
        coverages = [c.coverage for c in self.cycles]
        reached = [c.reached for c in self.cycles if np.all(np.isfinite(c.reached))]  # NaN: nothing marked
        truth = [c.truth for c in self.cycles if np.all(np.isfinite(c.truth))]
        sim_seconds = (self.cycles[-1].sim_time - self.sim_start) if self.cycles else 0.0
        # both to the last cycle, so a stopped mission's real-time factor is not diluted by the stop
        wall_seconds = self.wall_before + ((self.wall_end - self.wall_start) if self.wall_end is not None else 0.0)
        figures = {"map": self.map_name, "method": self.method, "ended": self.ended, "cycles": len(self.cycles),
                   "coverage": coverages[-1] if coverages else 0.0,
                   "points": self.points, "coverable_points": self.coverable_points,
                   "sim_seconds": round(sim_seconds, 1), "wall_seconds": round(wall_seconds, 1),
                   "real_time_factor": round(sim_seconds / wall_seconds, 2) if wall_seconds > 0 else 0.0,
                   "path_m": round(path_length(np.vstack([self.start_pose] + reached)), 2) if reached else 0.0,
                   "path_truth_m": round(path_length(np.vstack([self.start_pose] + truth)), 2) if truth else None,
                   "coverage_truth": None if self.coverage_truth is None else round(self.coverage_truth, 6),
                   "failed_goals": sum(c.outcome != "succeeded" for c in self.cycles),
                   "readings_marked": self.readings_marked, "readings_dropped": self.readings_dropped}
        figures.update(self._estimate_errors())
        figures.update(self._reading_errors())
        for level, reached_at in zip(LEVELS, cycles_to_reach(coverages, LEVELS)):
            figures[f"cycles_to_{int(level * 100)}"] = reached_at
        figures.update({key: self.settings.get(key) for key in SETTINGS})
        return figures

    def _estimate_errors(self):
        """Median, 95th percentile and max [m] of the estimate's distance from the ground truth at the
        cycles' ends (None without a simulator): how well the localization held over the mission."""
        pairs = [(c.reached[:3], c.truth[:3]) for c in self.cycles
                 if np.all(np.isfinite(c.truth)) and np.all(np.isfinite(c.reached))]
        if not pairs:
            return {"estimate_error_median_m": None, "estimate_error_p95_m": None, "estimate_error_max_m": None}
        errors = position_errors(*map(np.array, zip(*pairs)))
        return {"estimate_error_median_m": round(float(np.median(errors)), 3),
                "estimate_error_p95_m": round(float(np.percentile(errors, 95)), 3),
                "estimate_error_max_m": round(float(errors.max()), 3)}

    def _reading_errors(self):
        """p95 and max [m] of the estimate's distance from the ground truth at the forward sonar's
        readings (continuous sensing, simulated; else None): the poses the map was marked from along
        the passes, where the estimate errs more than at the stops the cycles end at.  Row k of a
        cycle's readings and of their truth are one reading (ReadingPoses pairs them together)."""
        pairs = [(self.readings[n][:, :3], self.readings_truth[n][:, :3]) for n in self.readings
                 if n in self.readings_truth and len(self.readings[n]) == len(self.readings_truth[n])]
        marked = np.vstack([marked for marked, _ in pairs]) if pairs else np.empty((0, 3))
        truth = np.vstack([truth for _, truth in pairs]) if pairs else np.empty((0, 3))
        known = np.all(np.isfinite(truth), axis=1)  # a reading no ground truth came near: NaN
        if not np.any(known):
            return {"reading_error_p95_m": None, "reading_error_max_m": None}
        errors = position_errors(marked[known], truth[known])
        return {"reading_error_p95_m": round(float(np.percentile(errors, 95)), 3),
                "reading_error_max_m": round(float(errors.max()), 3)}

    def resume(self, record):
        """Take over an earlier Record's cycles, wall and simulated time: the cycle count and the
        summary's figures go on from them (the clock logged must go on from the last cycle's)."""
        self.cycles = list(record.cycles)
        self.readings = dict(record.readings)
        self.readings_truth = dict(record.readings_truth)
        self.wall_before = record.wall_seconds
        self.sim_start = (self.cycles[-1].sim_time - record.sim_seconds) if self.cycles else 0.0

    def write(self, folder, plot=True):
        """cycles.csv, summary.csv and (with ``plot``) coverage.png under ``folder``; returns the folder.

        Cheap without the plot, so a mission can rewrite its record every cycle and lose nothing
        when it is stopped."""
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        with open(folder / "cycles.csv", "w", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(CYCLE_COLUMNS)
            for c in self.cycles:
                # reached at full precision (a float's repr reads back exactly): a resumed mission marks
                # the map again from these poses and must see the very points seen, boundary ones too
                writer.writerow([c.cycle, c.kind, c.outcome, *np.round(c.planned, 4), *(float(v) for v in c.reached),
                                 *np.round(c.truth, 4), c.new_points, round(c.coverage, 6), round(c.sim_time, 3)])
        if self.settings.get("sensing") == "continuous":  # what a resumed mission marks again
            with open(folder / "readings.csv", "w", newline="") as stream:
                writer = csv.writer(stream)
                writer.writerow(READING_COLUMNS)
                for number, poses in self.readings.items():
                    writer.writerows([number, *(float(v) for v in pose)] for pose in poses)
        if self.readings_truth:  # the truth the coverage_truth is re-marked from on a resume
            with open(folder / "readings_truth.csv", "w", newline="") as stream:
                writer = csv.writer(stream)
                writer.writerow(READING_COLUMNS)
                for number, poses in self.readings_truth.items():
                    writer.writerows([number, *np.round(pose, 4)] for pose in poses)
        summary = self.summary()
        with open(folder / "summary.csv", "w", newline="") as stream:
            writer = csv.writer(stream)
            writer.writerow(list(summary))
            writer.writerow(list(summary.values()))
        if plot:
            self._plot(folder / "coverage.png")
        return folder

    def _plot(self, path):
        coverage_plot(path, [(self.method, [c.cycle for c in self.cycles], [c.coverage for c in self.cycles], "-")],
                      f"{self.method} on the {self.map_name} map, flown")


CYCLE_COLUMNS = ["cycle", "kind", "outcome", "planned_x", "planned_y", "planned_z", "planned_yaw", "reached_x",
                 "reached_y", "reached_z", "reached_yaw", "truth_x", "truth_y", "truth_z", "truth_yaw", "new_points",
                 "coverage", "sim_time"]

READING_COLUMNS = ["cycle", "x", "y", "z", "yaw"]


class MissionRecordError(ValueError):
    """A mission record that cannot be resumed from, with the file and the fault named."""


@dataclass
class Record:
    """A mission's record read back: its cycles and the wall and simulated seconds they took."""

    cycles: list
    wall_seconds: float
    sim_seconds: float
    sensing: str = "at_pose"                       # what marked its map
    readings: dict = field(default_factory=dict)   # cycle -> (S, 4): continuous sensing's readings
    readings_truth: dict = field(default_factory=dict)  # ... and the ground truth at their stamps (simulated)


def write_failed(folder, map_name, method, reason):
    """summary.csv of a mission that never flew: ``ended`` says ``failed: <reason>``, so no folder
    without a record passes for a mission."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    with open(folder / "summary.csv", "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["map", "method", "ended", "cycles", "coverage"])
        writer.writerow([map_name, method, f"failed: {reason}", 0, 0.0])
    return folder


def conclude(folder):
    """(done, one line) of a results folder after its launch: done only when its summary says the
    mission ended done.  A folder the mission never wrote to gets a summary saying so (failed: ...)."""
    path = Path(folder) / "summary.csv"
    if not path.exists():
        reason = "the mission never started (the launch's output says why)"
        write_failed(folder, "", "", reason)
        return False, f"{folder}: failed: {reason}"
    with open(path, newline="") as stream:
        summary = next(csv.DictReader(stream), {})
    ended = summary.get("ended", "")
    return ended == "done", (f"{folder}: {ended or 'no ending'}, coverage {summary.get('coverage', '?')} in "
                             f"{summary.get('cycles', '?')} cycles")


def _record_rows(path, header, unreadable):
    """The rows of a record's CSV at ``path`` whose first row is ``header``; MissionRecordError
    saying ``unreadable`` when it cannot be read, or that it is not such a file."""
    try:
        with open(path, newline="") as stream:
            rows = list(csv.reader(stream))
    except OSError as error:
        raise MissionRecordError(f"{path}: {unreadable} ({error.strerror})") from None
    if not rows or rows[0] != header:
        raise MissionRecordError(f"{path}: not a mission's {path.name} (its header is not {','.join(header)})")
    return rows


def read_record(folder):
    """The Record of ``folder`` (cycles.csv, and summary.csv's times: zero without one);
    MissionRecordError naming the file and row when it cannot be read."""
    path = Path(folder) / "cycles.csv"
    rows = _record_rows(path, CYCLE_COLUMNS, "cannot read the mission's record")
    cycles = []
    for number, row in enumerate(rows[1:], start=2):
        try:
            if len(row) != len(CYCLE_COLUMNS):
                raise ValueError(f"{len(row)} columns, not {len(CYCLE_COLUMNS)}")
            values = np.array(row[3:15], dtype=float)
            cycle = MissionCycle(int(row[0]), row[1], row[2], values[0:4], values[4:8], values[8:12], int(row[15]),
                                 float(row[16]), float(row[17]))
        except ValueError as error:
            raise MissionRecordError(f"{path}, line {number}: {error}") from None
        if cycle.cycle != len(cycles) + 1:
            raise MissionRecordError(f"{path}, line {number}: cycle {cycle.cycle} follows cycle {len(cycles)}")
        cycles.append(cycle)
    wall_seconds = sim_seconds = 0.0
    sensing = "at_pose"
    summary = Path(folder) / "summary.csv"
    if summary.exists():
        try:
            with open(summary, newline="") as stream:
                header, values = list(csv.reader(stream))[:2]
            figures = dict(zip(header, values))
            wall_seconds, sim_seconds = float(figures["wall_seconds"]), float(figures["sim_seconds"])
        except (OSError, ValueError, KeyError):
            raise MissionRecordError(f"{summary}: no wall_seconds and sim_seconds to resume from") from None
        sensing = figures.get("sensing") or "at_pose"  # a record from before continuous sensing: at_pose
    readings = _read_readings(Path(folder) / "readings.csv", len(cycles)) if sensing == "continuous" else {}
    truth = Path(folder) / "readings_truth.csv"
    readings_truth = _read_readings(truth, len(cycles)) if sensing == "continuous" and truth.exists() else {}
    return Record(cycles, wall_seconds, sim_seconds, sensing, readings, readings_truth)


def _read_readings(path, cycles):
    """readings.csv's poses per cycle; MissionRecordError naming the file and line when it cannot be read."""
    rows = _record_rows(path, READING_COLUMNS, "a continuous-sensing record needs its readings")
    readings = {}
    for number, row in enumerate(rows[1:], start=2):
        try:
            if len(row) != len(READING_COLUMNS):
                raise ValueError(f"{len(row)} columns, not {len(READING_COLUMNS)}")
            cycle, pose = int(row[0]), np.array(row[1:], dtype=float)
            if not 1 <= cycle <= cycles:
                raise ValueError(f"cycle {cycle} is not one of the record's {cycles}")
        except ValueError as error:
            raise MissionRecordError(f"{path}, line {number}: {error}") from None
        readings.setdefault(cycle, []).append(pose)
    return {cycle: np.array(poses) for cycle, poses in readings.items()}


def resume_pose(folder, start_pose):
    """Where a mission resumed from ``folder`` starts: the last pose reached there (x, y, yaw), on
    the floor at ``start_pose``'s height; ``start_pose`` when no cycle reached one."""
    for cycle in reversed(read_record(folder).cycles):
        if np.all(np.isfinite(cycle.reached)):
            x, y, _, yaw = cycle.reached
            return np.array([x, y, start_pose[2], yaw])
    return np.asarray(start_pose, dtype=float)


def start_map(name, resume=""):
    """The map ``name`` (world.maps.load_map), its start_pose moved to ``resume_pose`` when a mission
    resumes from the results folder ``resume``: where the simulator puts the drone and odom begins."""
    coverage_map = load_map(name)
    if not resume:
        return coverage_map
    return replace(coverage_map, start_pose=resume_pose(resume, coverage_map.start_pose))
