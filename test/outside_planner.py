"""A planner from outside the package (docs/planners.md's example): the tests fly it offline, through
an entry point and in a short flown mission, as ``method:=outside_planner:SampledFacing``."""
import numpy as np

from dron_path.coverage.recommend import facing_poses
from dron_path.planning.optimization import CycleLoop, Proposal


class SampledFacing(CycleLoop):
    """Each cycle, face a random sample of unseen points from a standoff and take the pose that sees most."""

    defaults = {"samples": 64, "standoff": 2.5, "seed": 0}  # its planner: keys, read strictly

    def __init__(self, coverage, settings):
        super().__init__(coverage)
        self.settings = settings
        self.random = np.random.default_rng(settings["seed"])

    def propose(self):
        coverage = self.coverage
        unseen = np.flatnonzero(~coverage.seen & coverage.coverable)
        if unseen.size == 0:
            return None
        chosen = self.random.choice(unseen, size=min(self.settings["samples"], unseen.size), replace=False)
        poses = facing_poses(coverage.map.points[chosen], coverage.map.normals[chosen], coverage.map.bounds,
                             self.settings["standoff"])
        gains = coverage.new_points(poses)
        best = int(np.argmax(gains))
        return Proposal(pose=poses[best], start=poses[best], kind="sampled", evaluations=len(poses))
