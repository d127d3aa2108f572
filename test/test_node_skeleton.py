"""The node skeleton (dron_path.ros.node) without a master: which errors it reports at start, and
how its FATAL line names the node.  Its behaviour with a master: test_node_startup.py."""
import pytest

rospy = pytest.importorskip("rospy", reason="no ROS")

from dron_path import settings  # noqa: E402
from dron_path.mission.log import MissionRecordError  # noqa: E402
from dron_path.ros import node  # noqa: E402
from dron_path.sim.cameras import CalibrationError  # noqa: E402
from dron_path.world.maps import MapFileError  # noqa: E402


@pytest.mark.parametrize("error", [settings.ConfigError, MapFileError, MissionRecordError, CalibrationError,
                                   KeyError, LookupError])
def test_every_start_error_of_the_package_is_reported(error):
    assert issubclass(error, node.START_ERRORS)


def test_the_fatal_line_names_the_node_once(monkeypatch):
    lines = []
    monkeypatch.setattr(rospy, "logfatal", lambda form, *args: lines.append(form % args))
    for error in (ValueError("the map is gone"), settings.ConfigError("qr_marker: unknown parameter(s) sigma")):
        with pytest.raises(SystemExit) as stopped:
            node.fatal("qr_marker", error)
        assert stopped.value.code == 1
    assert lines == ["qr_marker: the map is gone", "qr_marker: unknown parameter(s) sigma"]


def test_a_node_is_built_with_its_parameters_read_strictly(monkeypatch):
    """run() hands the class what private_params read over the defaults, and spins a node without run()."""
    given = {"map": "L"}
    monkeypatch.setattr(rospy, "init_node", lambda name: None)
    monkeypatch.setattr(rospy, "get_param", lambda name, default=None: dict(given))
    monkeypatch.setattr(rospy, "spin", lambda: built.append("spun"))
    built = []

    class Marker:
        def __init__(self, config):
            built.append(config["map"])

    node.run("qr_marker", Marker, settings.Parameters("qr_marker", files=[("qr_marker.yaml", None)]))
    assert built == ["L", "spun"]
    given["mapp"] = "L"
    monkeypatch.setattr(rospy, "logfatal", lambda form, *args: built.append(form % args))
    with pytest.raises(SystemExit):
        node.run("qr_marker", Marker, settings.Parameters("qr_marker", files=[("qr_marker.yaml", None)]))
    assert built[-1].startswith("qr_marker: unknown parameter(s) mapp")


def test_a_node_that_runs_exits_with_its_status(monkeypatch):
    monkeypatch.setattr(rospy, "init_node", lambda name: None)

    class Done:
        def run(self):
            return 1

    with pytest.raises(SystemExit) as stopped:
        node.run("preflight", Done)
    assert stopped.value.code == 1
