"""A node given a missing map or an unknown mode stops at start with exit code 1 and the fault named.

Each node runs as a real process against a private rosmaster on a free port.
"""
import os
import shutil
import socket
import subprocess
import time
from pathlib import Path

import pytest

pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")
DEVEL_BIN = Path(__file__).resolve().parents[1] / "build" / "devel" / "lib" / "dron_path"


def free_port():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.fixture(scope="module")
def master():
    if shutil.which("rosmaster") is None:
        pytest.skip("no rosmaster")
    port = free_port()
    process = subprocess.Popen(["rosmaster", "--core", "-p", str(port)], stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    uri = f"http://127.0.0.1:{port}"
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        with socket.socket() as probe:
            if probe.connect_ex(("127.0.0.1", port)) == 0:
                break
        time.sleep(0.1)
    yield uri
    process.terminate()
    process.wait(10)


@pytest.mark.parametrize("node", ["pybullet_bridge", "points_acomulador"])
def test_missing_map_stops_the_node_with_the_fault_named(master, node):
    env = dict(os.environ, ROS_MASTER_URI=master)
    done = subprocess.run([str(DEVEL_BIN / node), "_map:=/no/such/room.yaml", f"__name:={node}_bad_map"],
                          env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    assert "/no/such/room.yaml" in done.stdout + done.stderr


@pytest.mark.parametrize("setting, named", [("_clock:=sundial", "~clock"), ("_camera_streams:=all", "~camera_streams")])
def test_bridge_refuses_unknown_modes_by_name(master, setting, named):
    env = dict(os.environ, ROS_MASTER_URI=master)
    name = f"pybullet_bridge_bad_{named[1:]}"  # one node name per case: private parameters stay on the master
    done = subprocess.run([str(DEVEL_BIN / "pybullet_bridge"), setting, f"__name:={name}"],
                          env=env, capture_output=True, text=True, timeout=60)
    assert done.returncode == 1 and named in done.stdout + done.stderr
