"""A node given a missing map, an unknown mode or a wrong parameter stops at start with exit code 1 and
the fault named; with no parameters at all it starts on config/*.yaml.

Each node runs as a real process against a private rosmaster on a free port.
"""
import os
import shutil
import subprocess
import time
from pathlib import Path

import pytest
import rosgraph

pytestmark = pytest.mark.system  # a master, a launch or a mission: the system tier (make test)
pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")
from dron_path.ros.launching import own_master  # noqa: E402

DEVEL_BIN = Path(__file__).resolve().parents[1] / "build" / "devel" / "lib" / "dron_path"


@pytest.fixture(scope="module")
def master():
    if shutil.which("rosmaster") is None:
        pytest.skip("no rosmaster")
    with own_master() as port:
        yield f"http://127.0.0.1:{port}"


MAP_NODES = ["pybullet_bridge", "points_acomulador", "optimizer", "server_waypoint", "world_to_odom", "qr_marker",
             "simulador_odometry",
             "flight_guard"]


@pytest.mark.parametrize("node", MAP_NODES)
def test_missing_map_stops_the_node_with_the_fault_named(master, node):
    env = dict(os.environ, ROS_MASTER_URI=master)
    done = subprocess.run([str(DEVEL_BIN / node), "_map:=/no/such/room.yaml", f"__name:={node}_bad_map"],
                          env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    assert "/no/such/room.yaml" in done.stdout + done.stderr


@pytest.mark.parametrize("node", MAP_NODES)
def test_a_malformed_map_stops_the_node_with_the_fault_named(master, node, tmp_path):
    bad = tmp_path / "bow_tie.yaml"  # walls that cross (test_malformed_maps.py has forty more)
    bad.write_text("height: 3\nrows: 5\nspacing: 0.5\nwalls:\n  - {from: [0, 0], to: [4, 4]}\n"
                   "  - {from: [4, 4], to: [4, 0]}\n  - {from: [4, 0], to: [0, 4]}\n  - {from: [0, 4], to: [0, 0]}\n")
    env = dict(os.environ, ROS_MASTER_URI=master)
    done = subprocess.run([str(DEVEL_BIN / node), f"_map:={bad}", f"__name:={node}_malformed_map"],
                          env=env, capture_output=True, text=True, timeout=60)
    output = done.stdout + done.stderr
    assert done.returncode == 1 and "bow_tie.yaml: walls[0] and walls[2] cross" in output, output[-2000:]
    assert "Traceback" not in output


@pytest.mark.parametrize("setting, named", [("_clock:=sundial", "~clock"), ("_camera_streams:=all", "~camera_streams")])
def test_bridge_refuses_unknown_modes_by_name(master, setting, named):
    env = dict(os.environ, ROS_MASTER_URI=master)
    name = f"pybullet_bridge_bad_{named[1:]}"  # one node name per case: private parameters stay on the master
    done = subprocess.run([str(DEVEL_BIN / "pybullet_bridge"), setting, f"__name:={name}"],
                          env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 1 and named in done.stdout + done.stderr


@pytest.mark.parametrize("node, ready", [("pybullet_bridge", "pybullet_bridge: map square"),
                                         ("server_waypoint", "server_waypoint: ready"),
                                         ("points_acomulador", "points_acomulador: map square"),
                                         ("world_to_odom", "world_to_odom: world -> odom")])
def test_plain_rosrun_starts_on_the_packages_config(master, node, ready):
    """No parameters at all (as `rosrun dron_path <node>`): config/*.yaml are the defaults."""
    env = dict(os.environ, ROS_MASTER_URI=master, PYTHONUNBUFFERED="1")  # its log lines as they come
    process = subprocess.Popen([str(DEVEL_BIN / node), f"__name:={node}_plain"], env=env, stdout=subprocess.PIPE,
                               stderr=subprocess.STDOUT, text=True)
    try:
        lines = []
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and process.poll() is None:
            line = process.stdout.readline()
            lines.append(line)
            if ready in line:
                break
        assert process.poll() is None and ready in "".join(lines), "".join(lines)[-3000:]
    finally:
        process.terminate()
        try:
            process.communicate(timeout=5)
        except subprocess.TimeoutExpired:  # rospy can deadlock in its own SIGTERM handler
            process.kill()
            process.communicate()


@pytest.mark.parametrize("node, setting, named", [
    ("server_waypoint", "_time_limt:=3", "server_waypoint: unknown parameter(s) time_limt"),
    ("server_waypoint", "_tolerances/position:=near", "tolerances/position must be a number"),
    ("optimizer", "_sonar/rnage:=3.0", "sonar: unknown parameter(s) rnage"),
    ("points_acomulador", "_recommend/dept:=3", "recommend: unknown parameter(s) dept"),
    ("simulador_odometry", "_noise/velocty:=0.1", "noise: unknown parameter(s) velocty"),
    ("qr_marker", "_sigma_at_1m:=big", "sigma_at_1m must be a number"),
    ("world_to_odom", "_wrld_frame:=room", "world_to_odom: unknown parameter(s) wrld_frame"),
    ("optimizer", "_target:=0.5", "optimizer: unknown parameter(s) target"),  # now ~optimizer/target
    ("qr_marker", "_attitude_source:=compass", "~attitude_source must be one of 'imu', 'code'"),
    ("ekf_localization", "_odom0_confg:=[true]", "~odom0_confg"),
    ("pybullet_bridge", "_firmware/takeoff_altitud:=1.0", "firmware: unknown parameter(s) takeoff_altitud"),
    ("pybullet_bridge", "_ardrone/control_vz_max:=fast", "ardrone/control_vz_max must be a number"),
    ("visp_auto_tracker", "_roi_margn:=1.0", "roi_margn (see config/visp_auto_tracker.yaml)"),
    ("visp_auto_tracker", "_search_window:=1.0", "~search_window must be 0 (the whole frame) or more than 1.5"),
    ("flight_guard", "_min_batery:=20", "flight_guard: unknown parameter(s) min_batery"),
    ("flight_guard", "_foreign_commands:=shoot", "foreign_commands must be one of 'land', 'yield'"),
])
def test_a_wrong_parameter_is_refused_by_name(master, node, setting, named):
    env = dict(os.environ, ROS_MASTER_URI=master)
    name = f"{node}_bad_{abs(hash(setting))}"  # one node name per case: private parameters stay on the master
    done = subprocess.run([str(DEVEL_BIN / node), setting, f"__name:={name}"], env=env, capture_output=True,
                          text=True, timeout=60)
    output = done.stdout + done.stderr
    assert done.returncode == 1 and named in output and "Traceback" not in output, output[-3000:]


def test_a_frozen_estimate_does_not_freeze_the_simulation(master):
    """The bridge waits for odometry/filtered when it is max_lead behind, but gives up after lead_wait:
    an estimate stuck at 1 s lets simulated time go on (with a warning)."""
    env = dict(os.environ, ROS_MASTER_URI=master, PYTHONUNBUFFERED="1")
    estimate = subprocess.Popen(["rostopic", "pub", "-l", "-r", "2", "/odometry/filtered", "nav_msgs/Odometry",
                                 "{header: {stamp: {secs: 1}, frame_id: world}}", "__name:=frozen_estimate"],
                                env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # the bridge paces itself only once it has heard an estimate: start it when the estimate is on
    # the master (latched, so the bridge gets it as it subscribes), or it may run 10 s before hearing it
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        publishers = rosgraph.Master("/frozen_estimate_probe", master_uri=master).getSystemState()[0]
        if any(topic == "/odometry/filtered" and "/frozen_estimate" in nodes for topic, nodes in publishers):
            break
        time.sleep(0.1)
    bridge = subprocess.Popen([str(DEVEL_BIN / "pybullet_bridge"), "_real_time_factor:=0", "_report_period:=5.0",
                               "__name:=pybullet_bridge_paced"], env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)
    try:
        lines, deadline = [], time.monotonic() + 90
        while time.monotonic() < deadline and bridge.poll() is None:
            lines.append(bridge.stdout.readline())
            if "sim time 5 s" in lines[-1]:  # 4 s past the frozen estimate, at the pace kept since
                break
        output = "".join(lines)
        assert "sim time 5 s" in output, output[-3000:]
        assert "not waiting for it, keeping the pace so far" in output, output[-3000:]
    finally:
        for process in (bridge, estimate):
            process.terminate()
            try:
                process.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                process.kill()
                process.communicate()


def test_without_ardrone_autonomy_the_driver_launch_says_what_to_install(master):
    env = dict(os.environ, ROS_MASTER_URI=master)
    done = subprocess.run([str(DEVEL_BIN / "driver_check")], env=env, capture_output=True, text=True, timeout=60)
    output = done.stdout + done.stderr
    assert done.returncode == 1 and "ardrone_autonomy is not installed" in output, output[-2000:]
    assert "github.com/AutonomyLab/ardrone_autonomy" in output and "Traceback" not in output


def test_the_driver_launch_gives_the_driver_our_limits():
    import yaml

    from dron_path.ardrone import driver_params
    from dron_path.settings import defaults

    done = subprocess.run(["roslaunch", "--dump-params", "dron_path", "ardrone_driver.launch"], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    params = yaml.safe_load(done.stdout)
    ours = {**driver_params(), **defaults("ardrone_driver.yaml")}
    for key in ("euler_angle_max", "control_vz_max", "control_yaw", "altitude_max", "navdata_demo", "video_channel",
                "realtime_navdata", "looprate"):
        assert params[f"/ardrone_driver/{key}"] == pytest.approx(ours[key]), key


def test_an_optimizer_that_cannot_start_leaves_its_reason_in_the_results_folder(master, tmp_path):
    """No folder passes for a mission: summary.csv says failed, and why."""
    env = dict(os.environ, ROS_MASTER_URI=master)
    done = subprocess.run([str(DEVEL_BIN / "optimizer"), "_optimizer/method:=foo", f"_results_dir:={tmp_path}",
                           "__name:=optimizer_bad_method"], env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    summary = (tmp_path / "summary.csv").read_text()
    assert "failed: optimizer: unknown method 'foo'" in summary and "square,foo," in summary, summary


@pytest.mark.parametrize("setting, named", [("_interface:=gazebo", "~interface")])
def test_bridge_refuses_an_unknown_interface_by_name(master, setting, named):
    env = dict(os.environ, ROS_MASTER_URI=master)
    done = subprocess.run([str(DEVEL_BIN / "pybullet_bridge"), setting, "__name:=pybullet_bridge_bad_interface"],
                          env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 1 and f"{named} must be one of 'tum_simulator', 'ardrone_autonomy'" in \
        done.stdout + done.stderr, (done.stdout + done.stderr)[-2000:]
