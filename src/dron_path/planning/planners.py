"""Next-best-view planners over a CandidateSet, beside the thesis's optimizers: greedy and set cover.

Both are dron_path.planning.optimization.CycleLoops like PoseOptimization, so the bench and the optimizer
node treat every method alike.  ``greedy`` takes, each cycle, the
candidate that sees the most unseen points (lazy evaluation: gains only shrink as points get seen,
so a stale gain is an upper bound).  ``setcover`` plans the whole covering set up front (the LP
relaxation with HiGHS, then an integer solution on the LP's support, greedy as the fallback), orders
it as a short tour, and flies it; anything left unseen afterwards is finished greedily.
"""

import heapq
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, linprog, milp

from dron_path import settings
from dron_path.planning.cover_reduction import reduce_cover
from dron_path.planning.optimization import CycleLoop, Proposal
from dron_path.planning.tour import tour_order

# A flown view lands within the flight tolerance of its candidate, not on it, and marks from the
# estimate: one that saw less than planned may see the rest when flown again.  So once every
# candidate that still gains has been taken, they are offered again, each at most this many times
# in all (then the points only they see are left, and a mission always ends).  Offline, a taken
# candidate's points are all seen, so nothing is offered twice.
MAX_TRIES = 3


class LazyGreedy:
    """The candidate seeing the most unseen points, under a ``seen`` mask that only ever grows."""

    def __init__(self, candidates, seen, max_tries=MAX_TRIES):
        self.candidates = candidates
        self.max_tries = int(max_tries)
        self.tries = np.zeros(len(candidates), dtype=int)
        self._fill(seen)

    def _fill(self, seen):
        gains = self.candidates.gains(seen)
        self.heap = [(-int(g), i) for i, g in enumerate(gains) if g > 0 and self.tries[i] < self.max_tries]
        heapq.heapify(self.heap)

    def pick(self, seen):
        """(index, gain, gains recomputed) of the best candidate now, or (None, 0, n) if none gains.

        Ties go to the lowest index, as ``np.argmax`` of the full gains would.  When every gaining
        candidate has been taken, those tried fewer than ``max_tries`` times are offered again.
        """
        recomputed = 0
        for refill in (False, True):
            if refill:
                self._fill(seen)
            while self.heap:
                bound, index = self.heap[0]
                gain = int(np.count_nonzero(~seen[self.candidates.sees(index)]))
                recomputed += 1
                if gain == -bound:
                    heapq.heappop(self.heap)
                    self.tries[index] += 1
                    return index, gain, recomputed
                heapq.heapreplace(self.heap, (-gain, index)) if gain > 0 else heapq.heappop(self.heap)
        return None, 0, recomputed


class GreedyFinish:
    """Greedy over a candidate set once a plan is flown: whatever the plan left (poses not reached
    exactly, points only other views see) is finished a candidate at a time (setcover, sweep)."""

    def __init__(self):
        self.greedy = None

    def propose(self, candidates, seen, here=None):
        """The Proposal of the candidate seeing the most of ``seen``'s unseen points, or None
        (``here``, where the plan ended, is CoverFinish's: one best candidate needs none)."""
        if self.greedy is None:
            self.greedy = LazyGreedy(candidates, seen)
        index, _, recomputed = self.greedy.pick(seen)
        if index is None:
            return None
        pose = candidates.poses[index].copy()
        return Proposal(pose, pose, "greedy", recomputed)


def tour_runs(candidates, indices, here, yaw_weight, runs=None):
    """The candidates ``indices`` in tour order from ``here`` (4,), cut into runs (a RunSettings) or
    one pose each (None): a list of index arrays, in flying order."""
    tour = np.asarray(indices, dtype=int)[tour_order(here, candidates.poses[indices], yaw_weight)]
    if runs is None:
        return [tour[i:i + 1] for i in range(len(tour))]
    return [tour[run] for run in runs.split(candidates.poses[tour])]


def next_run(queue, candidates, seen, runs, kind, tries=None):
    """The Proposal of ``queue``'s next run (popped; tour_runs' list), its poses whose view is all
    seen left out (in a run, seen by the passes before it), or None once the queue is spent.
    ``tries`` (P,) ints, when given, counts each candidate proposed."""
    while queue:
        run = queue.pop(0)
        run = run[[bool(np.any(~seen[candidates.sees(index)])) for index in run]]
        if len(run):
            if tries is not None:
                tries[run] += 1
            poses = candidates.poses[run]
            return Proposal(poses[0].copy(), poses[0].copy(), kind, 0) if runs is None else runs.proposal(poses, kind)
    return None


class CoverFinish:
    """What a plan left, finished as a set cover flown as a tour (the sweep, setcover in runs): the
    fewest candidates seeing every point still unseen (``plan_set_cover``: greedy's cover its
    incumbent), in tour order from where the plan ended, pose by pose or with ``runs`` (a
    RunSettings: continuous sensing) in runs, planned again whenever it is flown and something is
    still unseen.  Measured against GreedyFinish's one best candidate at a time, which jumps across
    the room for the next few points, on the flown H: docs/planners.md.

    As GreedyFinish's, a candidate is proposed at most MAX_TRIES times in all: flown, a pose is
    reached within the goal's tolerance, not exactly, and a point on the edge of its view (the 45 deg
    incidence, a wall's shadow) may stay unseen however often it is flown again.  Such a pose is
    then left out of the plans, and once no other candidate sees the points only it was to see,
    the finish ends (a flown square once re-planned one pose 27 times for its last 4 points)."""

    def __init__(self, time_limit, yaw_weight, mip_gap=None, runs=None, max_tries=MAX_TRIES):
        self.time_limit, self.yaw_weight = float(time_limit), float(yaw_weight)
        self.mip_gap = _setcover_default("mip_gap", mip_gap)
        self.runs = runs
        self.max_tries = int(max_tries)
        self.queue = []
        self.tries = None  # (P,) how often each candidate was proposed

    def propose(self, candidates, seen, here):
        """The Proposal of the next pose (or run) of the cover of ``seen``'s unseen points (planned
        from ``here`` (4,) when the last cover is flown), or None when no candidate tried fewer than
        ``max_tries`` times sees any of them."""
        if self.tries is None:
            self.tries = np.zeros(len(candidates), dtype=int)
        for _ in range(2):  # the queue, else one new plan (whose every pose sees something unseen)
            proposal = next_run(self.queue, candidates, seen, self.runs, "finish", self.tries)
            if proposal is not None:
                return proposal
            spent = self.tries >= self.max_tries
            usable = candidates.without(spent) if spent.any() else candidates
            plan = plan_set_cover(usable, seen, self.time_limit, self.mip_gap)
            self.queue = tour_runs(candidates, plan.indices, here, self.yaw_weight, self.runs)
        return None


class GreedyPlanner(CycleLoop):
    """Each cycle flies to the candidate that sees the most unseen points."""

    method = "greedy"

    def __init__(self, coverage, candidates):
        super().__init__(coverage)
        self.candidates = candidates
        self.greedy = LazyGreedy(candidates, coverage.seen)

    def propose(self):
        index, _, recomputed = self.greedy.pick(self.coverage.seen)
        if index is None:
            return None
        pose = self.candidates.poses[index].copy()
        return Proposal(pose, pose, "greedy", recomputed)


@dataclass
class CoverPlan:
    """A set cover of the unseen coverable points: candidate indices, LP bound, how it was found."""

    indices: np.ndarray
    lp_bound: float
    solver: str
    seconds: float


def _unseen_program(candidates, seen):
    """The unseen coverable points and their dominance-reduced set-cover program (None if none)."""
    points = np.flatnonzero(~seen & candidates.coverable)
    return points, (reduce_cover(candidates.visibility[:, points]) if len(points) else None)


def _lp(reduced, candidates):
    """The LP relaxation of a ReducedCover: its optimum and the solution over every candidate."""
    result = linprog(np.ones(len(reduced.columns)), A_ub=-reduced.matrix, b_ub=-np.ones(len(reduced.rows)),
                     bounds=(0, 1), method="highs")
    if result.status != 0:
        raise RuntimeError(f"set-cover LP failed: {result.message}")
    x = np.zeros(len(candidates))
    x[reduced.columns] = result.x
    return float(result.fun), x


def set_cover_lp(candidates, seen):
    """The LP relaxation's optimum and solution over the candidates, for the unseen coverable points.

    min sum x  s.t.  every such point is seen by candidates of total weight >= 1,  0 <= x <= 1.
    Its optimum is a lower bound on the number of candidate poses any planner needs.  Solved on
    the dominance-reduced program (dron_path.planning.cover_reduction), whose optimum it is too.
    """
    points, reduced = _unseen_program(candidates, seen)
    if reduced is None:
        return 0.0, np.zeros(len(candidates))
    return _lp(reduced, candidates)


def _setcover_default(key, value):
    """``value``, or config/coverage.yaml's ``setcover/<key>`` when it is None."""
    return float(settings.defaults("coverage.yaml")["setcover"][key] if value is None else value)


def plan_set_cover(candidates, seen, time_limit=None, mip_gap=None):
    """A small set of candidates seeing every unseen coverable point (CoverPlan).

    The greedy cover, pruned of poses the others make redundant, is the incumbent.  The program is
    reduced by dominance (dron_path.planning.cover_reduction: any cover of what is left covers every
    point), its LP solved, and the integer program run on the LP's support until its solution is
    within ``mip_gap`` of its own bound or ``time_limit`` [s] has passed; its cover (pruned too) is
    taken only when it is smaller.  So the plan is never worse than greedy's, whatever the time
    limit and the machine's load.  Both default to config/coverage.yaml's ``setcover``.
    """
    began = time.perf_counter()
    time_limit, mip_gap = _setcover_default("time_limit", time_limit), _setcover_default("mip_gap", mip_gap)
    points, reduced = _unseen_program(candidates, seen)
    if reduced is None:
        return CoverPlan(np.zeros(0, dtype=int), 0.0, "none", time.perf_counter() - began)
    chosen, solver = prune_redundant(candidates, greedy_cover(candidates, seen), points), "greedy"
    bound, x = _lp(reduced, candidates)
    on_support = x[reduced.columns] > 1e-9
    support = reduced.columns[on_support]
    remaining = max(time_limit - (time.perf_counter() - began), 1.0)
    result = milp(np.ones(len(support)), constraints=LinearConstraint(reduced.matrix[:, on_support], lb=1.0),
                  integrality=np.ones(len(support)), bounds=Bounds(0, 1),
                  options={"time_limit": remaining, "disp": False, "mip_rel_gap": float(mip_gap)})
    if result.x is not None:
        found = prune_redundant(candidates, support[np.flatnonzero(result.x > 0.5)], points)
        if len(found) < len(chosen):
            chosen, solver = found, "milp" if result.status == 0 else "milp (time limit)"
    return CoverPlan(chosen, bound, solver, time.perf_counter() - began)


def prune_redundant(candidates, chosen, points):
    """``chosen`` without the poses whose every point among ``points`` another chosen pose sees too
    (the least-seeing tried first); the order of the rest is kept."""
    chosen = np.asarray(chosen, dtype=int)
    if len(chosen) == 0:
        return chosen
    sees = candidates.visibility[chosen][:, points].tocsr()
    counts = np.asarray(sees.sum(axis=0)).ravel()
    keep = np.ones(len(chosen), dtype=bool)
    for row in np.argsort(np.diff(sees.indptr), kind="stable"):
        mine = sees.indices[sees.indptr[row]:sees.indptr[row + 1]]
        if np.all(counts[mine] >= 2):
            keep[row] = False
            counts[mine] -= 1
    return chosen[keep]


def greedy_cover(candidates, seen):
    """The greedy set cover of the unseen coverable points: candidate indices in pick order."""
    seen = seen.copy()
    greedy = LazyGreedy(candidates, seen)
    chosen = []
    while True:
        index, _, _ = greedy.pick(seen)
        if index is None:
            return np.array(chosen, dtype=int)
        chosen.append(index)
        seen[candidates.sees(index)] = True


class SetCoverPlanner(CycleLoop):
    """Plans a set cover up front, orders it as a tour from ``start``, flies it pose by pose, or
    with ``runs`` (a RunSettings: sensing continuous) in runs passed through without stopping."""

    method = "setcover"

    def __init__(self, coverage, candidates, start=None, time_limit=None, yaw_weight=None, mip_gap=None,
                 runs=None):
        # defaults: config/coverage.yaml's setcover section
        setcover = settings.defaults("coverage.yaml")["setcover"]
        time_limit = setcover["time_limit"] if time_limit is None else time_limit
        yaw_weight = setcover["yaw_weight"] if yaw_weight is None else yaw_weight
        self.mip_gap = _setcover_default("mip_gap", mip_gap)
        super().__init__(coverage)
        self.candidates = candidates
        self.start = coverage.map.start_pose if start is None else np.asarray(start, float)
        self.time_limit = float(time_limit)
        self.yaw_weight = float(yaw_weight)
        self.runs = runs
        self.plan = None
        self.queue = []  # tour_runs' list: runs of candidate indices (one index each without runs)
        # in runs the passes leave the edges of views unseen all over the room: what the plan left is
        # covered again as a tour from where it ended, in runs too, not one best candidate at a time
        self.finish = GreedyFinish() if runs is None else \
            CoverFinish(self.time_limit, self.yaw_weight, self.mip_gap, runs)
        self.here = self.start

    def propose(self):
        if self.plan is None:
            self.plan = plan_set_cover(self.candidates, self.coverage.seen, self.time_limit, self.mip_gap)
            self.queue = tour_runs(self.candidates, self.plan.indices, self.start, self.yaw_weight, self.runs)
        proposal = next_run(self.queue, self.candidates, self.coverage.seen, self.runs, "setcover")
        if proposal is None:  # the plan is flown; whatever it left (poses not reached exactly) is finished
            proposal = self.finish.propose(self.candidates, self.coverage.seen, self.here)
        if proposal is not None:
            self.here = proposal.pose.copy()
        return proposal
