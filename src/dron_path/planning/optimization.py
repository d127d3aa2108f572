"""The optimizer's cycle (§3.7, §4.3): scipy.optimize.minimize picks the pose leaving fewest points unseen.

Each cycle minimizes, from a start pose, the number of points that would stay unseen if the drone
looked from the pose; the pose found is then looked from and its points marked seen.  Start poses are
the thesis's 16 "cardinal" and 4 centre poses in turn; after a cycle that gained (almost) nothing,
the next cycle starts from recommend_pose (§4.4.4) instead, which the thesis found every method
needs to finish a map (§6).  The objective is a step function, so derivative-based methods see a
zero gradient: they are offered for comparison, as the thesis tried them (§3.7).
"""

import time
import warnings
from dataclasses import dataclass
from math import pi

import numpy as np
import scipy
from scipy.optimize import OptimizeWarning, approx_fprime, minimize

from dron_path import settings
from dron_path.coverage.coverage import PoseInObstacle
from dron_path.coverage.neighbours import point_spacing
from dron_path.coverage.reading import Reading

THESIS_METHODS = ("Powell", "COBYLA", "Nelder-Mead")
ALL_METHODS = THESIS_METHODS + ("CG", "BFGS", "Newton-CG", "L-BFGS-B", "TNC", "SLSQP", "trust-constr",
                                "dogleg", "trust-ncg", "trust-exact", "trust-krylov")
_NEEDS_HESSIAN = {"dogleg", "trust-ncg", "trust-exact", "trust-krylov"}
_TAKES_BOUNDS = {"Powell", "Nelder-Mead", "L-BFGS-B", "TNC", "SLSQP", "trust-constr"}
if tuple(int(p) for p in scipy.__version__.split(".")[:2]) >= (1, 11):
    _TAKES_BOUNDS.add("COBYLA")
# The methods that follow a gradient: on the step function of unseen points, scipy's default
# finite-difference step (about 1.5e-8) moves no cone boundary across a point, so every gradient
# is zero; they get a step that can (``diff_step``, §6.2's density conjecture).
DERIVATIVE_BASED = ("CG", "BFGS", "Newton-CG", "L-BFGS-B", "TNC", "SLSQP", "trust-constr", "dogleg", "trust-ncg",
                    "trust-exact", "trust-krylov")


# §4.3's listing, its numbers as written (x_range, y_range, z_range, angles, then x0-x3): the room
# the listing was written for, 5 x 5 x 3 m, whatever the map (reading/start_poses: listing)
LISTING_START_POSES = np.array(
    [[x, y, z, yaw] for x, y, yaws in ((2, 2, (3 * pi / 2, pi)), (3, 2, (3 * pi / 2, 0.0)), (2, 3, (pi / 2, pi)),
                                       (3, 3, (pi / 2, 0.0))) for z in (1, 2) for yaw in yaws]
    + [[3.0, 2.5, 1.5, 0.0], [2.5, 3.0, 1.5, pi * 0.5], [2.0, 2.5, 1.5, pi * 1.0], [2.5, 2.0, 1.5, pi * 1.5]],
    dtype=float)


def thesis_start_poses(bounds):
    """The 20 start poses of §4.3, centred on the middle of ``bounds`` (the thesis's 5 x 5 x 3 room).

    16 poses at the centre +-0.5 m, at 1/3 and 2/3 of the height, each facing one of the two walls
    its quadrant looks at, then 4 poses at half height 0.5 m out from the centre facing outwards.
    """
    (x_lo, x_hi), (y_lo, y_hi), (z_lo, z_hi) = bounds[0], bounds[1], bounds[2]
    cx, cy = (x_lo + x_hi) / 2, (y_lo + y_hi) / 2
    xs, ys = (cx - 0.5, cx + 0.5), (cy - 0.5, cy + 0.5)
    zs = (z_lo + (z_hi - z_lo) / 3, z_lo + 2 * (z_hi - z_lo) / 3)
    quadrants = [(xs[0], ys[0], (3 * pi / 2, pi)), (xs[1], ys[0], (3 * pi / 2, 0.0)),
                 (xs[0], ys[1], (pi / 2, pi)), (xs[1], ys[1], (pi / 2, 0.0))]
    poses = [[x, y, z, yaw] for x, y, yaws in quadrants for z in zs for yaw in yaws]
    mid = (z_lo + z_hi) / 2
    poses += [[cx + 0.5, cy, mid, 0.0], [cx, cy + 0.5, mid, pi / 2],
              [cx - 0.5, cy, mid, pi], [cx, cy - 0.5, mid, 3 * pi / 2]]
    return np.array(poses)


@dataclass(frozen=True)
class Proposal:
    """A method's choice for the next cycle."""

    pose: np.ndarray  # x, y, z [m], yaw [rad]: where to look from
    start: np.ndarray  # where the method started from (the pose itself for the candidate planners)
    kind: str  # how it was chosen: cardinal, recommended, greedy, setcover
    evaluations: int  # objective evaluations (or gains recomputed) it cost
    via: np.ndarray = None  # (K, 4) poses flown through on the way, without stopping (a sweep's run)
    pass_speed: float = None  # [m/s] the speed they are passed at (given with via)


@dataclass
class Cycle:
    """One optimizer cycle: where it started, the pose it chose and what that pose saw."""

    index: int  # 1-based cycle number
    start: np.ndarray
    start_kind: str  # "cardinal" or "recommended"
    pose: np.ndarray
    new_points: int
    coverage: float  # fraction of the map seen after this cycle
    evaluations: int  # objective evaluations spent by the method
    seconds: float  # wall time of the cycle


class CycleLoop:
    """§4.3's loop shared by every method: ``propose`` a pose, look from it, ``observe`` the gain.

    ``step`` runs one offline cycle (the drone reaches the proposed pose exactly); the optimizer
    node instead flies to the proposal and marks what the sonar saw from the pose actually reached.
    Subclasses implement ``propose`` (returning a Proposal, or None when nothing is left to gain)
    and may override ``observe``.
    """

    def __init__(self, coverage):
        self.coverage = coverage
        self.cycles = []

    def propose(self):
        raise NotImplementedError

    def observe(self, new_points):
        """The drone saw ``new_points`` new points from the pose it reached."""

    def step(self):
        """One cycle: propose, look from the pose found; returns the Cycle (None if nothing is left)."""
        began = time.perf_counter()
        proposal = self.propose()
        if proposal is None:
            return None
        try:
            new = len(self.coverage.mark(proposal.pose))
        except PoseInObstacle:
            new = 0  # no pose the method evaluated fits: this cycle sees nothing
        self.observe(new)
        cycle = Cycle(len(self.cycles) + 1, proposal.start, proposal.kind, proposal.pose, new, self.coverage.fraction,
                      proposal.evaluations, time.perf_counter() - began)
        self.cycles.append(cycle)
        return cycle

    def run(self, max_cycles=500, target=1.0, on_cycle=None):
        """Cycle until ``target`` coverage or ``max_cycles`` (thesis 500); returns the list of Cycles."""
        while len(self.cycles) < max_cycles and self.coverage.fraction < target:
            cycle = self.step()
            if cycle is None:
                break
            if on_cycle is not None:
                on_cycle(cycle)
        return self.cycles


class PoseOptimization(CycleLoop):
    """Runs §4.3's loop for one scipy ``method`` over a Coverage.

    maxiter: the method's iteration cap (thesis 4000); margin: a cycle gaining less than this fraction
    of the map counts as stalled and makes the next cycle start from recommend_pose (method, maxiter
    and margin default to config/coverage.yaml's optimizer section).  ``reading``
    (dron_path.coverage.reading.Reading, default ours) decides the bounds, the pose applied and the
    recommendation's trigger; the start poses are the caller's (the registry reads them).
    """

    def __init__(self, coverage, method=None, maxiter=None, margin=None, start_poses=None, reading=None,
                 diff_step=None):
        # defaults: config/coverage.yaml's optimizer section
        optimizer = settings.defaults("coverage.yaml")["optimizer"]
        method = optimizer["method"] if method is None else method
        maxiter = optimizer["maxiter"] if maxiter is None else maxiter
        margin = optimizer["margin"] if margin is None else margin
        if method not in ALL_METHODS:
            raise ValueError(f"unknown method {method!r}; choose from {', '.join(ALL_METHODS)}")
        if maxiter < 1:
            raise ValueError(f"maxiter must be at least 1, got {maxiter}")
        super().__init__(coverage)
        self.method = method
        self.maxiter = int(maxiter)
        self.margin = float(margin)
        self.reading = Reading.from_dict() if reading is None else reading
        self._stalled_cycles = 0   # in a row, for recommend_trigger stalled_cycles
        self._failed_attempts = 0  # evaluations seeing nothing new since the last recommended start
        # finite-difference steps [m, m, m, rad] of the derivative-based methods: the map's point
        # spacing (or diff_step), and the angle one spacing subtends at the cone's range
        self.diff_steps = None
        if method in DERIVATIVE_BASED:
            step = point_spacing(coverage.map.points) if diff_step is None else float(diff_step)
            if not step > 0:
                raise ValueError(f"diff_step must be positive, got {step}")
            self.diff_steps = np.array([step, step, step, step / coverage.cone.range])
        self.start_poses = thesis_start_poses(coverage.map.bounds) if start_poses is None else np.asarray(start_poses, float)
        self._next_cardinal = 0
        self._stalled = False
        self.view_failures = np.zeros(len(coverage.seen), dtype=int)  # per point: recommended views that saw nothing
        self._recommended_point = None
        self._evaluations = 0
        self._best = (np.inf, None)

    def _evaluated(self, pose):
        """The pose as evaluated: clipped into the bounds, or as proposed (reading/bounds: ignored)."""
        return self.coverage.clip(pose) if self.reading.bounds == "enforced" else np.array(pose, dtype=float)

    def objective(self, pose):
        """Points that would remain unseen after looking from ``pose`` (clipped into the bounds unless
        the reading ignores them); a pose where the drone does not fit (in or too near an obstacle)
        sees nothing."""
        self._evaluations += 1
        pose = self._evaluated(pose)
        fits = self.coverage.fits(pose)
        new = self.coverage.new_points(pose) if fits else 0
        value = float(self.coverage.unseen_count - new)
        if new == 0:
            self._failed_attempts += 1
        if value < self._best[0] and fits:
            self._best = (value, pose)
        return value

    def _minimize_options(self):
        bounds = self.coverage.map.bounds
        # TNC counts function evaluations (its maxiter is deprecated); the rest count iterations
        cap = "maxfun" if self.method == "TNC" else "maxiter"
        kwargs = {"method": self.method, "options": {cap: self.maxiter}}
        if self.reading.bounds == "ignored":
            pass  # as the thesis's scipy did with them (reading/bounds)
        elif self.method in _TAKES_BOUNDS:
            kwargs["bounds"] = [tuple(b) for b in bounds]
        elif self.method == "COBYLA":  # scipy < 1.11: bounds as inequality constraints
            kwargs["constraints"] = [{"type": "ineq", "fun": lambda x: np.concatenate([x - bounds[:, 0], bounds[:, 1] - x])}]
        if self.method in DERIVATIVE_BASED:
            kwargs["jac"] = lambda x: approx_fprime(x, self.objective, self.diff_steps)
        if self.method in _NEEDS_HESSIAN:
            kwargs["hess"] = lambda x: approx_fprime(x, kwargs["jac"], self.diff_steps)
        return kwargs

    def next_start(self):
        """(start pose, kind): recommend_pose after a stalled cycle, else the next cardinal pose."""
        self._recommended_point = None
        if self._stalled:
            view = self.coverage.recommend_view(self.view_failures)
            if view is not None:
                self._recommended_point, recommended = view
                self._stalled, self._stalled_cycles, self._failed_attempts = False, 0, 0
                return recommended, "recommended"
        start = self.start_poses[self._next_cardinal % len(self.start_poses)]
        self._next_cardinal += 1
        return start.copy(), "cardinal"

    def plan(self, start):
        """Run the method from ``start``; returns (the pose to apply, evaluations).

        By default the best evaluated pose, not the method's final iterate: on a step function some
        methods end on a worse plateau than one they visited, and §3.7 keeps "the variation of x0
        that reached the lowest value".  reading/pose_applied: result applies minimize's x.
        """
        self._evaluations = 0
        self._best = (np.inf, self._evaluated(start))
        with warnings.catch_warnings():
            # a step function trips scipy's line-search and precision warnings every cycle
            warnings.simplefilter("ignore", (RuntimeWarning, OptimizeWarning, UserWarning))
            result = minimize(self.objective, start, **self._minimize_options())
        if self.reading.pose_applied == "result":
            return self._evaluated(result.x), self._evaluations
        return self._best[1], self._evaluations

    def propose(self):
        """The method's best pose from the next start, as a Proposal."""
        start, kind = self.next_start()
        pose, evaluations = self.plan(start)
        return Proposal(pose, start, kind, evaluations)

    def observe(self, new_points):
        """Whether the next start is recommend_pose (reading/recommend_trigger: N cycles in a row
        gaining less than ``margin`` of the map, or N evaluations that saw nothing new since the last
        recommended start); a recommended cycle that saw nothing (flown, not reached exactly)
        counts against its point."""
        stalled = new_points < self.margin * len(self.coverage.seen)
        self._stalled_cycles = self._stalled_cycles + 1 if stalled else 0
        if self.reading.recommend_trigger == "stalled_cycles":
            self._stalled = self._stalled_cycles >= self.reading.recommend_after
        else:
            self._stalled = self._failed_attempts >= self.reading.recommend_after
        if new_points == 0 and self._recommended_point is not None:
            self.view_failures[self._recommended_point] += 1


def cycles_to_reach(coverages, levels=(0.25, 0.5, 0.75, 1.0)):
    """For each level, the first 1-based cycle whose coverage reaches it, or None if none does.

    ``coverages[i]`` is the fraction of the map seen after cycle i + 1.
    """
    return [next((i + 1 for i, c in enumerate(coverages) if c >= level - 1e-12), None) for level in levels]
