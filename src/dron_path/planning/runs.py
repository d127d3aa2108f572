"""Runs: consecutive poses of a tour flown as one trajectory, passed through without stopping.

With ``sensing: continuous`` every forward-sonar reading marks the map, so a pose need not be
stopped at: a tour's consecutive poses close together and turning little are one proposal, its
last pose stopped at and the others via poses passed at ``pass_speed`` (server_waypoint's via
points, docs/missions.md).  A flown stop costs 3-4 s of braking and settling; a pass costs none.
The sweep's stations and the set cover's poses are flown in runs (config/coverage.yaml's ``sweep``
and ``setcover`` sections each hold their own run keys).
"""

from dataclasses import dataclass
from math import radians

import numpy as np

from dron_path.angles import wrap_angle
from dron_path.planning.optimization import Proposal

TOLERANCE = 1e-6  # [m], [rad]: a step or turn this close to its limit is within it
KEYS = ("pass_speed", "run_gap", "run_turn", "run_length")  # a section's run keys (run_turn in degrees)


def run_ends(stations, gap, turn, length):
    """Where the runs of a tour of ``stations`` (K, 4) end: indices (R,), the last K - 1.  A run goes
    on while the next station is within ``gap`` [m] and ``turn`` [rad] of the one before and the
    run stays within ``length`` [m]."""
    if not len(stations):
        return np.empty(0, int)
    steps = np.linalg.norm(np.diff(stations[:, :3], axis=0), axis=1)
    turns = np.abs(wrap_angle(np.diff(stations[:, 3])))
    ends, run = [], 0.0
    # the limits are inclusive within TOLERANCE: grid poses sit exactly on them (a 90 deg turn
    # between 45 deg yaw sectors, 1.5 m as six 0.25 m steps), where the last bit must not decide
    for index, (step, bend) in enumerate(zip(steps, turns)):  # one pass over the tour's stations
        run += step
        if step > gap + TOLERANCE or bend > turn + TOLERANCE or run > length + TOLERANCE:
            ends.append(index)
            run = 0.0
    return np.array([*ends, len(stations) - 1])


@dataclass(frozen=True)
class RunSettings:
    """How a tour is cut into runs: ``gap`` [m] and ``turn`` [rad] between consecutive poses at
    most, ``length`` [m] a run at most, its via poses passed at ``pass_speed`` [m/s].  Each must be
    positive: ValueError names the key in config/coverage.yaml's ``section``."""

    pass_speed: float
    gap: float
    turn: float
    length: float
    section: str = "runs"

    def __post_init__(self):
        for key, value in zip(KEYS, (self.pass_speed, self.gap, self.turn, self.length)):
            if not value > 0:
                raise ValueError(f"{self.section}/{key} must be positive, got {value}")

    @classmethod
    def from_section(cls, section, values):
        """The run keys of config/coverage.yaml's ``section`` (``values``: that section's dict, its
        run_turn in degrees)."""
        return cls(float(values["pass_speed"]), float(values["run_gap"]), radians(values["run_turn"]),
                   float(values["run_length"]), section)

    def split(self, poses):
        """``poses`` (K, 4), a tour, cut into its runs: a list of index arrays into it, in order."""
        if not len(poses):
            return []
        return np.split(np.arange(len(poses)), run_ends(poses, self.gap, self.turn, self.length)[:-1] + 1)

    def proposal(self, poses, kind):
        """The Proposal flying ``poses`` (S, 4), a run: through all but the last, stopping there."""
        via = poses[:-1].copy() if len(poses) > 1 else None
        return Proposal(poses[-1].copy(), poses[0].copy(), kind, len(poses), via=via,
                        pass_speed=None if via is None else self.pass_speed)
