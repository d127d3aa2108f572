"""The whole mission.launch, run as `make mission` runs it, to a small target: coverage rises, the
drone lands, the mission ends by itself and leaves its bag, CSVs and plot, and the bag renders in
rviz (on Xvfb) to a picture showing the coverage (real nodes, own master)."""
import csv
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from dron_path.ardrone import DroneState
from dron_path.mission.events import read_events

pytestmark = pytest.mark.system  # a master, a launch or a mission: the system tier (make test)
pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")
rosbag = pytest.importorskip("rosbag")

from dron_path.ros.launching import free_port, master_env, process_tree  # noqa: E402


def own_master():
    """(roslaunch command start, env) for a roslaunch with a master of its own on a free port."""
    if shutil.which("roslaunch") is None:
        pytest.skip("no roslaunch")
    port = free_port()
    return ["roslaunch", "-p", str(port)], master_env(port)


def listening_addresses(pids):
    """{pid: the local IP addresses (hex, as /proc/net/tcp* writes them) its TCP sockets listen on}."""
    owner = {}
    for pid in pids:
        for fd in Path(f"/proc/{pid}/fd").glob("*"):
            try:
                target = os.readlink(fd)
            except OSError:
                continue
            if target.startswith("socket:["):
                owner[target[8:-1]] = pid
    addresses = {}
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            fields = line.split()
            if fields[3] == "0A" and fields[9] in owner:  # 0A: LISTEN
                addresses.setdefault(owner[fields[9]], set()).add(fields[1].split(":")[0])
    return addresses


LOOPBACK = {"0100007F", "00000000000000000000000001000000"}  # 127.0.0.1 and ::1 in /proc/net's hex


def roslaunch(*args, timeout, python_path=None):
    """Run roslaunch with ``args`` against a master of its own (``python_path`` before the nodes'
    PYTHONPATH); returns (completed process, env)."""
    command, env = own_master()
    if python_path is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(python_path), env.get("PYTHONPATH", "")])
    launch = subprocess.Popen([*command, *args], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, start_new_session=True)
    try:
        stdout, stderr = launch.communicate(timeout=timeout)
    finally:
        if launch.poll() is None:  # timed out: end the launch and every node it started
            os.killpg(launch.pid, signal.SIGKILL)
            launch.communicate()
    done = subprocess.CompletedProcess(launch.args, launch.returncode, stdout, stderr)
    failed = "\n".join(line for line in done.stdout.splitlines() if "FAIL" in line or "ERROR" in line)
    assert "optimizer: done" in done.stdout, failed + "\n...\n" + done.stdout[-3000:] + done.stderr[-2000:]
    return done, env


def assert_tabulates(folder, out):
    """mission_table over one flown record: the mission is in the Markdown, with its map's picture."""
    script = Path(__file__).resolve().parents[1] / "scripts" / "mission_table"
    done = subprocess.run([sys.executable, str(script), str(folder), "--out", str(out)], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stdout[-2000:] + done.stderr[-2000:]
    tables = (out / "tables.md").read_text()
    assert f"({folder.name})" in tables and "Table 5.1, square map" in tables, tables
    assert (out / "coverage_square.png").stat().st_size > 0 and (out / "tables.csv").exists()


def test_short_mission_covers_lands_and_records(tmp_path):
    _, env = roslaunch("dron_path", "mission.launch", "method:=greedy", "target:=0.08", "real_time_factor:=0",
                       f"results_dir:={tmp_path}", timeout=420)
    summary = next(csv.DictReader(open(tmp_path / "summary.csv")))
    assert float(summary["coverage"]) >= 0.08 and int(summary["cycles"]) >= 2
    # what produced it, for the tables
    assert (summary["sonar"], summary["drone"], float(summary["target"])) == ("occluded", "simulated", 0.08)
    assert summary["commit"] and float(summary["min_height"]) > 0
    rows = list(csv.DictReader(open(tmp_path / "cycles.csv")))
    assert all(row["truth_x"] != "nan" for row in rows)
    assert (tmp_path / "coverage.png").stat().st_size > 0
    # what the mission decided, as data: flight_guard's modes and the optimizer's end, in events.csv
    events = read_events(tmp_path)
    assert (events[-1].source, events[-1].kind) == ("optimizer", "done"), events
    assert ("flight_guard", "guarded", "nominal") in {(e.source, e.kind, e.subject) for e in events}, events
    bag = rosbag.Bag(str(tmp_path / "mission.bag"))
    topics = set(bag.get_type_and_topic_info().topics)
    for topic in ("/odometry/filtered", "/ground_truth/state", "/ardrone/navdata", "/points_acomulador/coverage",
                  "/optimizer/poses", "/tf", "/landmark_odom"):
        assert topic in topics, f"{topic} not in the bag: {sorted(topics)}"
    assert "/clock" not in topics              # rosbag play --clock makes it from the bag's sim-time stamps
    assert bag.get_end_time() < 1e6            # ... which they are
    states = [message.state for _, message, _ in bag.read_messages(topics=["/ardrone/navdata"])]
    assert DroneState.HOVERING in states or DroneState.FLYING in states  # it flew ...
    assert states[-1] == DroneState.LANDED                               # ... and the bag ends landed

    # the rviz picture of the mission's end, rendered headless from the bag, shows the coverage
    script = Path(__file__).resolve().parents[1] / "scripts" / "render_mission"
    rendered = subprocess.run([sys.executable, str(script), str(tmp_path / "mission.bag"), "--rate", "50"],
                              env=env, capture_output=True, text=True, timeout=120)
    assert rendered.returncode == 0, rendered.stderr[-2000:]
    pixels = np.asarray(Image.open(tmp_path / "mission.png").convert("RGB")).astype(int)
    red = (pixels[..., 0] > 150) & (pixels[..., 1] < 80) & (pixels[..., 2] < 80)
    green = (pixels[..., 1] > 120) & (pixels[..., 0] < 80) & (pixels[..., 2] < 80)
    assert red.sum() > 1000 and green.sum() > 100  # unseen walls red, the seen patches green

    # the EKF's settings replayed on this mission's sensors: every setting measured, in finite figures
    script = Path(__file__).resolve().parents[1] / "scripts" / "ekf_replay"
    replayed = subprocess.run([sys.executable, str(script), str(tmp_path / "mission.bag"), "--settings", "none",
                               "both"], env=env, capture_output=True, text=True, timeout=300)
    assert replayed.returncode == 0, replayed.stdout[-2000:] + replayed.stderr[-2000:]
    rows = [line.split() for line in replayed.stdout.splitlines() if line.strip().startswith(("none", "both"))]
    assert [row[0] for row in rows] == ["none", "both"] and all(np.isfinite(float(v)) for row in rows for v in row[1:])


def callerid(header):
    """The publishing node of a bag connection's header (bytes in the bag's index, str as read)."""
    node = header["callerid"]
    return node.decode() if isinstance(node, bytes) else node


def test_mission_without_simulator_runs_against_a_driver_in_real_time(tmp_path):
    """sim:=false: nothing of the mission needs /clock or ground truth; the simulated drone, started
    apart as hardware (wall clock, no /ground_truth/state), is flown, mapped and landed."""
    launch = Path(__file__).resolve().parent / "real_driver_mission.launch"
    done, _ = roslaunch(str(launch), f"results_dir:={tmp_path}", "target:=0.05", timeout=420)
    summary = next(csv.DictReader(open(tmp_path / "summary.csv")))
    assert float(summary["coverage"]) >= 0.05 and summary["drone"] == "real"
    rows = list(csv.DictReader(open(tmp_path / "cycles.csv")))
    assert rows and all(row["truth_x"] == "nan" for row in rows)  # no ground truth on a real drone
    # stamps are wall-clock time, not simulated seconds since start
    assert all(float(row["sim_time"]) > 1e9 for row in rows)
    bag = rosbag.Bag(str(tmp_path / "mission.bag"))
    topics = set(bag.get_type_and_topic_info().topics)
    assert "/ground_truth/state" not in topics and "/clock" not in topics
    assert "/odometry/filtered" in topics and "/landmark_odom" in topics
    states = [message.state for _, message, _ in bag.read_messages(topics=["/ardrone/navdata"])]
    assert states[-1] == DroneState.LANDED
    # beside the driver's odometry and odom frame: one publisher per topic, one parent per frame, all along
    publishers = {}
    for connection in bag._get_connections():
        publishers.setdefault(connection.topic, set()).add(callerid(connection.header))
    assert publishers["/ardrone/odometry"] == {"/pybullet_bridge"}
    assert publishers["/simulador_odometry/odometry"] == {"/simulador_odometry"}
    shared = {topic: nodes for topic, nodes in publishers.items() if len(nodes) > 1 and topic not in ("/tf", "/tf_static")}
    assert not shared, shared
    parents = {}
    for _, message, _, header in bag.read_messages(topics=["/tf", "/tf_static"], return_connection_header=True):
        for transform in message.transforms:
            parents.setdefault(transform.child_frame_id, set()).add((transform.header.frame_id, callerid(header)))
    assert parents["ardrone_base_link"] == {("odom", "/pybullet_bridge")}, parents
    assert parents["odom"] == {("odom_start", "/ekf_localization")}, parents
    assert parents["odom_start"] == {("world", "/world_to_odom")}, parents
    assert all(len(sent) == 1 for sent in parents.values()), parents
    assert_tabulates(tmp_path, tmp_path / "table")  # a record flown against a driver is tabulated too


def test_stopped_mission_keeps_its_record(tmp_path):
    """Ctrl-C during the flight: the cycles flown so far, the summary and the plot are written."""
    command, env = own_master()
    mission = subprocess.Popen([*command, "dron_path", "mission.launch", "method:=greedy",
                                "real_time_factor:=0", "record:=false", f"results_dir:={tmp_path}"],
                               env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               start_new_session=True)
    try:
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline and mission.poll() is None:
            cycles = tmp_path / "cycles.csv"
            if cycles.exists() and len(cycles.read_text().splitlines()) >= 3:  # header + 2 cycles
                break
            time.sleep(1.0)
        assert mission.poll() is None, "the mission ended before it was stopped"
        # a closed graph: the master and the Python nodes listen on loopback only (roscpp's XML-RPC
        # server binds every interface whatever ROS_IP says: docs/missions.md, "The ROS graph")
        addresses = listening_addresses(process_tree(mission.pid))
        python = {pid: found for pid, found in addresses.items()
                  if "python" in Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")[0].decode()}
        assert len(python) >= 8 and all(found <= LOOPBACK for found in python.values()), python
        mission.send_signal(signal.SIGINT)
        output, _ = mission.communicate(timeout=60)
    finally:
        if mission.poll() is None:  # failed before the stop: end the launch and every node it started
            os.killpg(mission.pid, signal.SIGKILL)
            mission.wait()
    assert "optimizer: stopped" in output, output[-3000:]
    assert "Traceback" not in output, output[output.index("Traceback") - 500:][:3000]  # clean shutdown
    summary = next(csv.DictReader(open(tmp_path / "summary.csv")))
    assert int(summary["cycles"]) >= 2 and 0 < float(summary["coverage"]) < 1
    assert (tmp_path / "coverage.png").stat().st_size > 0


def test_a_drone_placed_with_initialpose_flies_from_there(tmp_path):
    """The drone stands elsewhere than the map's start pose, facing another way; /initialpose moves
    odom there and the mission flies from it: the estimate follows the ground truth.  The planner is
    one from outside the package (test/outside_planner.py, on the nodes' PYTHONPATH), as a
    researcher's own would be (docs/planners.md)."""
    launch = Path(__file__).resolve().parent / "placed_mission.launch"
    roslaunch(str(launch), f"results_dir:={tmp_path}", "method:=outside_planner:SampledFacing", timeout=300,
              python_path=Path(__file__).resolve().parent)
    summary = next(csv.DictReader(open(tmp_path / "summary.csv")))
    assert summary["method"] == "outside_planner:SampledFacing"
    assert float(summary["coverage"]) >= 0.03 and summary["ended"] == "done", summary
    assert float(summary["estimate_error_max_m"]) < 0.5, summary  # unplaced: the heading 90 deg off
    first = next(csv.DictReader(open(tmp_path / "cycles.csv")))
    assert abs(float(first["reached_x"]) - float(first["truth_x"])) < 0.3, first


@pytest.mark.parametrize("argument, says", [
    ("method:=foo", "mission.launch: method:=foo: unknown method 'foo'"),
    ("map:=nonexistent", "mission.launch: map:=nonexistent: nonexistent: no such map file (shipped maps:"),
    ("target:=1.5", "mission.launch: target:=1.5: the coverage fraction to land at, in (0, 1]"),
    ("max_cycles:=-1", "mission.launch: max_cycles:=-1: a whole number of cycles, at least 1")])
def test_a_wrong_argument_stops_the_mission_before_anything_starts(tmp_path, argument, says):
    """As make mission runs it: the launch exits non-zero within seconds with the argument's line,
    no node started, and the results folder says failed instead of holding an empty bag."""
    command, env = own_master()
    began = time.monotonic()
    done = subprocess.run([*command, "dron_path", "mission.launch", argument, f"results_dir:={tmp_path}"], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and says in done.stderr, done.stdout[-2000:] + done.stderr[-2000:]
    assert time.monotonic() - began < 60 and "process[" not in done.stdout  # no node was started
    script = Path(__file__).resolve().parents[1] / "scripts" / "mission_result"
    result = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True, text=True, timeout=60)
    assert result.returncode == 1 and "failed: the mission never started" in result.stdout, result.stdout
    assert not list(tmp_path.glob("*.bag*"))
