"""GoalOutcome to and from the waypoint action's state, error_code and status text (dron_path.ros.waypoint)."""
import pytest

pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")

from actionlib_msgs.msg import GoalStatus  # noqa: E402

from dron_path.control.outcome import GoalOutcome  # noqa: E402
from dron_path.msg import MultiDofFollowJointTrajectoryResult as Result  # noqa: E402
from dron_path.ros.waypoint import end_goal, outcome_of  # noqa: E402

STATE = {"set_succeeded": GoalStatus.SUCCEEDED, "set_aborted": GoalStatus.ABORTED, "set_preempted": GoalStatus.PREEMPTED}


class RecordingServer:
    """Stands in for a SimpleActionServer: records how the goal was ended."""

    def __getattr__(self, method):
        def end(result, text):
            self.ended = (STATE[method], result.error_code, text)
        return end


@pytest.mark.parametrize("outcome", [GoalOutcome.SUCCEEDED, GoalOutcome.INVALID_GOAL, GoalOutcome.TIME_LIMIT,
                                     GoalOutcome.ODOMETRY_SILENT, GoalOutcome.TAKEOFF_FAILED, GoalOutcome.PREEMPTED])
def test_every_server_outcome_survives_the_wire(outcome):
    server = RecordingServer()
    end_goal(server, outcome, "because: reasons")
    assert outcome_of(*server.ended) == (outcome, "because: reasons")


def test_a_failed_takeoff_and_silent_odometry_share_an_error_code_but_not_an_outcome():
    takeoff, silent = RecordingServer(), RecordingServer()
    end_goal(takeoff, GoalOutcome.TAKEOFF_FAILED, "no")
    end_goal(silent, GoalOutcome.ODOMETRY_SILENT, "no")
    assert takeoff.ended[:2] == silent.ended[:2] == (GoalStatus.ABORTED, Result.PATH_TOLERANCE_VIOLATED)
    assert outcome_of(*takeoff.ended)[0] != outcome_of(*silent.ended)[0]


@pytest.mark.parametrize("state, code, expected", [
    (GoalStatus.SUCCEEDED, Result.SUCCESSFUL, GoalOutcome.SUCCEEDED),
    (GoalStatus.ABORTED, Result.GOAL_TOLERANCE_VIOLATED, GoalOutcome.TIME_LIMIT),
    (GoalStatus.ABORTED, Result.INVALID_GOAL, GoalOutcome.INVALID_GOAL),
    (GoalStatus.REJECTED, None, GoalOutcome.REJECTED),
    (GoalStatus.RECALLED, None, GoalOutcome.PREEMPTED),
    (GoalStatus.LOST, None, GoalOutcome.LOST),
])
def test_a_status_text_without_a_code_falls_back_on_state_and_error_code(state, code, expected):
    assert outcome_of(state, code, "some other server's words") == (expected, "some other server's words")
