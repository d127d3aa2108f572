"""The server_waypoint action's end states and GoalOutcome, mapped both ways in one place.

The action (action_controller's MultiDofFollowJointTrajectory, md5-identical) carries actionlib's
terminal state and the result's error_code; the status text starts with the outcome's code and a
colon, then the reason in words.  Clients read the code; a text without one (another server) falls
back on the state and error_code.
"""

from actionlib_msgs.msg import GoalStatus

from dron_path.control.outcome import GoalOutcome
from dron_path.msg import MultiDofFollowJointTrajectoryResult as Result

# outcome -> (the SimpleActionServer method that ends the goal, the result's error_code)
_SERVER = {
    GoalOutcome.SUCCEEDED: ("set_succeeded", Result.SUCCESSFUL),
    GoalOutcome.INVALID_GOAL: ("set_aborted", Result.INVALID_GOAL),
    GoalOutcome.TIME_LIMIT: ("set_aborted", Result.GOAL_TOLERANCE_VIOLATED),
    GoalOutcome.ODOMETRY_SILENT: ("set_aborted", Result.PATH_TOLERANCE_VIOLATED),
    GoalOutcome.TAKEOFF_FAILED: ("set_aborted", Result.PATH_TOLERANCE_VIOLATED),
    GoalOutcome.PREEMPTED: ("set_preempted", Result.SUCCESSFUL),
}
_ABORTED = {Result.INVALID_GOAL: GoalOutcome.INVALID_GOAL, Result.GOAL_TOLERANCE_VIOLATED: GoalOutcome.TIME_LIMIT,
            Result.PATH_TOLERANCE_VIOLATED: GoalOutcome.ODOMETRY_SILENT}
_STATES = {GoalStatus.SUCCEEDED: GoalOutcome.SUCCEEDED, GoalStatus.PREEMPTED: GoalOutcome.PREEMPTED,
           GoalStatus.RECALLED: GoalOutcome.PREEMPTED, GoalStatus.REJECTED: GoalOutcome.REJECTED,
           GoalStatus.LOST: GoalOutcome.LOST}


def end_goal(server, outcome, reason):
    """End the active goal of a SimpleActionServer with ``outcome``; returns the status text sent."""
    method, error_code = _SERVER[outcome]
    text = status_text(outcome, reason)
    getattr(server, method)(Result(error_code=error_code), text)
    return text


def status_text(outcome, reason):
    """The status text of an outcome: its code, a colon, the reason."""
    return f"{outcome.value}: {reason}"


def outcome_of(state, error_code, text):
    """(GoalOutcome, reason) of an ended goal from its state, error_code and status text."""
    code, _, reason = (text or "").partition(": ")
    outcome = GoalOutcome.from_code(code)
    if outcome is None:
        reason = text or ""
        outcome = _ABORTED.get(error_code, GoalOutcome.LOST) if state == GoalStatus.ABORTED else _STATES.get(state, GoalOutcome.LOST)
    return outcome, reason
