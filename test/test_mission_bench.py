"""The mission speed benchmark on a very short run: it runs, and its CSV has every node."""
import csv
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.system  # a master, a launch or a mission: the system tier (make test)
pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "mission_bench"
NODES = {"pybullet_bridge", "visp_auto_tracker", "ekf_localization", "optimizer", "simulador_odometry",
         "server_waypoint", "flight_guard", "qr_marker", "points_acomulador", "world_to_odom", "rosmaster", "rosout",
         "roslaunch"}


def test_a_short_mission_bench_writes_every_nodes_cost(tmp_path):
    if shutil.which("roslaunch") is None:
        pytest.skip("no roslaunch")
    done = subprocess.run([sys.executable, str(SCRIPT), "--method", "greedy", "--target", "0.04", "--out",
                           str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    rows = {row["process"]: row for row in csv.DictReader(open(tmp_path / "mission_bench.csv"))}
    assert NODES <= set(rows), sorted(rows)
    total = rows["total"]
    assert float(total["sim_seconds"]) > 5 and float(total["wall_seconds"]) > 0
    assert float(total["cpu_seconds"]) > 0 and float(total["real_time_factor"]) > 0
    assert float(total["running_real_time_factor"]) >= float(total["real_time_factor"])  # start-up left out
    assert "real-time factor" in done.stdout and "EKF measurements dropped" in done.stdout
