"""The generated messages carry ardrone_autonomy's and action_controller's md5sums (no roscore)."""
import pytest

msg = pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")
import dron_path.srv as srv  # noqa: E402


def test_navdata_md5_is_ardrone_autonomys():
    assert msg.Navdata._md5sum == "e1169f766234363125ac62c9a3f87eeb"
    assert msg.Navdata._type == "dron_path/Navdata"


def test_camselect_md5_is_ardrone_autonomys():
    assert srv.CamSelect._md5sum == "bbeb5212f8ee1d6da7ff0d1169124280"
    assert srv.CamSelectRequest().channel == 0 and srv.CamSelectResponse().result is False


def test_follow_trajectory_action_has_the_error_codes():
    result = msg.MultiDofFollowJointTrajectoryResult
    codes = (result.SUCCESSFUL, result.INVALID_GOAL, result.INVALID_JOINTS, result.OLD_HEADER_TIMESTAMP,
             result.PATH_TOLERANCE_VIOLATED, result.GOAL_TOLERANCE_VIOLATED)
    assert codes == (0, -1, -2, -3, -4, -5)
    goal = msg.MultiDofFollowJointTrajectoryGoal()
    assert goal.trajectory._type == "trajectory_msgs/MultiDOFJointTrajectory"
    feedback = msg.MultiDofFollowJointTrajectoryFeedback()
    assert feedback.desired._type == "trajectory_msgs/MultiDOFJointTrajectoryPoint"


def test_toggle_filter_processing_has_robot_localizations_md5():
    """robot_localization/ToggleFilterProcessing is "bool on --- bool status": the same definition
    gives the same md5 whatever the package, so a client written for theirs calls ours."""
    genmsg = pytest.importorskip("genmsg")
    from genmsg import msg_loader

    context = msg_loader.MsgContext.create_default()
    spec = msg_loader.load_srv_from_string(context, "bool on\n---\nbool status\n",
                                           "robot_localization/ToggleFilterProcessing")
    assert srv.ToggleFilterProcessing._md5sum == genmsg.compute_md5(context, spec)
    assert srv.ToggleFilterProcessingRequest().on is False and srv.ToggleFilterProcessingResponse().status is False


@pytest.mark.parametrize("name, md5", [("FlightAnim", "b67c0059d7339761bcde13f61a58763f"),
                                       ("LedAnim", "0447d1620f8ba70a5b1fc2d89e406549"),
                                       ("RecordEnable", "29d58f387352c15c4e4f5763022ae875")])
def test_the_drivers_other_services_have_its_md5s(name, md5):
    """ardrone_autonomy's setflightanimation, setledanimation and setrecord: a client built against the
    driver's srv calls the simulated drone's."""
    assert getattr(srv, name)._md5sum == md5


def test_mission_event_kinds_are_the_cores():
    from dron_path.mission.events import KINDS

    assert [getattr(msg.MissionEvent, kind.upper()) for kind in KINDS] == list(KINDS)
