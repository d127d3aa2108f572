"""A campaign replicate's perturbation of the offline loop (docs/campaigns.md).

The §4.3 loop is deterministic: run twice, it gives the same cycles.  Its replicates differ by a
seeded perturbation small enough to change nothing a reader would call a setting, large enough for
the loop's chaos to show:

- scipy's methods start from the 20 poses of §4.3; each is moved ``start_shift`` (1 mm) in a
  seeded direction and turned ``start_turn`` (0.1 deg) a seeded way;
- greedy and setcover do not start from a pose: their candidate grid is moved, in x, y and yaw, by
  a seeded offset of up to ``grid_shift`` of its step;
- an outside planner with a ``seed`` key of its own gets the replicate's seed there.

``seed: null`` (replicate 0) is the unperturbed loop.
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from dron_path import settings


@dataclass(frozen=True)
class Perturbation:
    """config/coverage.yaml's ``perturbation``: the replicate's seed and how far it moves things."""

    seed: Optional[int]
    start_shift: float  # [m]
    start_turn: float   # [rad]
    grid_shift: float   # fraction of the grid's step, in [0, 1]

    def __post_init__(self):
        if self.seed is not None and (isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0):
            raise ValueError(f"perturbation: seed must be null or a whole number >= 0, got {self.seed!r}")
        if not (self.start_shift >= 0 and self.start_turn >= 0 and 0 <= self.grid_shift <= 1):
            raise ValueError(f"perturbation: start_shift and start_turn must be >= 0 and grid_shift in [0, 1], "
                             f"got {self}")

    @classmethod
    def from_dict(cls, values=None):
        """``values`` (any subset of config/coverage.yaml's ``perturbation``) over its defaults."""
        return cls(**settings.merged(settings.defaults("coverage.yaml")["perturbation"], values, "perturbation"))

    def _rng(self, stream):
        return np.random.default_rng([self.seed, stream])  # one stream per use: starts and grid apart

    def starts(self, poses):
        """The (n, 4) start poses, each moved and turned by the seeded amounts (a copy)."""
        poses = np.array(poses, dtype=float)
        if self.seed is None:
            return poses
        rng = self._rng(0)
        directions = rng.normal(size=(len(poses), 3))
        directions /= np.linalg.norm(directions, axis=1, keepdims=True)
        poses[:, :3] += self.start_shift * directions
        poses[:, 3] += self.start_turn * rng.choice((-1.0, 1.0), size=len(poses))
        return poses

    def grid_offset(self, spacing, yaw_steps):
        """(dx, dy, dyaw) [m, m, rad] to move a candidate grid of ``spacing`` [m] and ``yaw_steps`` by."""
        if self.seed is None:
            return (0.0, 0.0, 0.0)
        fractions = self._rng(1).uniform(0.0, self.grid_shift, size=3)
        return tuple(float(f) for f in fractions * (spacing, spacing, 2 * np.pi / yaw_steps))
