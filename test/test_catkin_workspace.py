"""The package in a user's catkin workspace: cloned into src/, built with catkin_make (devel and
install) by Debian's /usr/bin/python3 as a ROS user's workspace is; the simulator launched from the
install space, a short mission from the devel space.  The pip-only dependencies come from the venv
that `install-python-deps` made (here: the one `make` made, named by DRON_PATH_VENV)."""
import csv
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from dron_path.resources import share_dir

pytestmark = pytest.mark.system  # a master, a launch or a mission: the system tier (make test)
pytest.importorskip("rospy", reason="no ROS")
from dron_path.ros.launching import free_port  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
# a ROS user's shell: Debian's tools first, no venv, no devel space of ours
USER_PATH = "/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin"


def user_env(**extra):
    keep = ("HOME", "LANG", "TERM")
    env = {key: os.environ[key] for key in keep if key in os.environ}
    return dict(env, PATH=USER_PATH, ROS_IP="127.0.0.1", DRON_PATH_VENV=str(Path(sys.prefix)), **extra)


def bash(command, cwd, timeout, env):
    done = subprocess.run(["bash", "-c", command], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert done.returncode == 0, f"{command}\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    return done


@pytest.fixture(scope="module")
def workspace(tmp_path_factory):
    if shutil.which("catkin_make", path=USER_PATH) is None or not (Path(sys.prefix) / "bin" / "python").exists():
        pytest.skip("no catkin_make, or not run from the package's venv")
    ws = tmp_path_factory.mktemp("catkin_ws")
    package = ws / "src" / "dron_path"
    package.mkdir(parents=True)
    listing = ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"]  # the working tree's files
    tracked = subprocess.run(listing, cwd=ROOT, capture_output=True, check=True).stdout
    for name in tracked.decode().split("\0"):
        if name and (ROOT / name).is_file():
            (package / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, package / name)
    bash("catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=OFF -j2 > build.log 2>&1 "
         "&& catkin_make install -j2 >> build.log 2>&1 || { tail -n 40 build.log; exit 1; }", ws, 900, user_env())
    return ws


def launch(ws, space, arguments, until, timeout):
    """roslaunch from ``space`` (devel or install) on a master of its own; returns its output once a
    line contains ``until`` (the launch is then stopped), failing after ``timeout`` s."""
    port = free_port()
    env = user_env(ROS_MASTER_URI=f"http://127.0.0.1:{port}", PYTHONUNBUFFERED="1")
    command = f"source {ws / space / 'setup.bash'} && exec roslaunch -p {port} {arguments}"
    process = subprocess.Popen(["bash", "-c", command], env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                               text=True, start_new_session=True)
    lines = []
    try:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and process.poll() is None:
            line = process.stdout.readline()
            lines.append(line)
            if until in line:
                return "".join(lines)
        pytest.fail(f"no {until!r} within {timeout} s:\n" + "".join(lines)[-4000:])
    finally:
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGINT)
        try:
            process.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.communicate()


def test_the_simulator_runs_from_the_install_space(workspace):
    output = launch(workspace, "install", "dron_path simulator.launch real_time_factor:=0",
                    "pybullet_bridge: sim time 60 s", timeout=240)
    assert "map square, 144 QR codes" in output
    assert str(workspace / "install") in share_dir_of(workspace, "install")


def share_dir_of(ws, space):
    done = bash(f"source {ws / space / 'setup.bash'} && /usr/bin/python3 -c "
                "'from dron_path.resources import share_dir; print(share_dir())'", ws, 60, user_env())
    return done.stdout.strip()


def test_a_short_mission_flies_from_the_devel_space(workspace, tmp_path):
    output = launch(workspace, "devel", f"dron_path mission.launch method:=greedy target:=0.05 record:=false "
                    f"real_time_factor:=0 results_dir:={tmp_path}", "optimizer: results in", timeout=480)
    assert "optimizer: done" in output
    summary = next(csv.DictReader(open(tmp_path / "summary.csv")))
    assert float(summary["coverage"]) >= 0.05
    assert share_dir_of(workspace, "devel") == str(workspace / "src" / "dron_path")


def test_share_dir_of_this_tree_is_the_source():
    assert share_dir() == ROOT
