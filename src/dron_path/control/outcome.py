"""How a waypoint goal ended: one vocabulary for server_waypoint and the nodes that send it goals.

On the wire a goal ends with actionlib's state, the action result's error_code and a status text
whose first word is the outcome's code ("takeoff_failed: the drone did not take off within 60 s");
``dron_path.ros.waypoint`` maps between the two, so no client matches status prose.
"""

from enum import Enum


class GoalOutcome(Enum):
    """The end of one server_waypoint goal; the value is the code written in the status text."""

    SUCCEEDED = "succeeded"              # every pose reached
    INVALID_GOAL = "invalid_goal"        # empty, NaN, non-unit quaternion, unknown frame, outside the map, in an obstacle
    TIME_LIMIT = "time_limit"            # a pose not reached within the goal's time limit
    ODOMETRY_SILENT = "odometry_silent"  # no odometry for the server's odometry_timeout
    TAKEOFF_FAILED = "takeoff_failed"    # a landed drone did not take off
    PREEMPTED = "preempted"              # cancelled or replaced; the drone hovers where it is
    # seen by clients only
    TIMED_OUT = "timed_out"              # the client stopped waiting and cancelled the goal
    REJECTED = "rejected"                # the server refused the goal without running it
    LOST = "lost"                        # the server went away while the goal ran
    NO_ROUTE = "no_route"                # no route around the walls to the goal: nothing was sent

    @property
    def succeeded(self):
        return self is GoalOutcome.SUCCEEDED

    @classmethod
    def from_code(cls, code):
        """The outcome whose code is ``code``; None when there is none."""
        return _BY_CODE.get(code)


_BY_CODE = {outcome.value: outcome for outcome in GoalOutcome}
