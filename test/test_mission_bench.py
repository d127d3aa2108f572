"""The mission speed benchmark on a very short run: it runs, and its CSV has every node."""
import csv
import re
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
    # the fixes' lateness in simulated seconds, whenever the bench's node started against the launch
    late = re.search(r"late by ([0-9.]+) s median, ([0-9.]+) s 95 %, ([0-9.]+) s max", done.stdout)
    assert late is None and "no fixes" in done.stdout or late and float(late.group(3)) < 5.0, done.stdout[-2000:]


def test_two_missions_at_once_give_the_throughput_beside_each_missions_figures(tmp_path):
    """--missions 2: two missions on masters of their own at once, each done, their simulated
    seconds over the common wall time printed and written as the throughput."""
    if shutil.which("roslaunch") is None:
        pytest.skip("no roslaunch")
    done = subprocess.run([sys.executable, str(SCRIPT), "--method", "greedy", "--target", "0.04", "--missions", "2",
                           "--out", str(tmp_path)], capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    rows = list(csv.DictReader(open(tmp_path / "mission_throughput.csv")))
    assert [(row["missions"], row["mission"], row["ended"]) for row in rows] == [("2", "0", "done"), ("2", "1", "done")]
    wall, sim = float(rows[0]["wall_seconds"]), float(rows[0]["sim_seconds"])
    assert sim > 10 and float(rows[0]["throughput"]) == pytest.approx(sim / wall, rel=0.01)
    assert all(float(row["real_time_factor"]) > 0 and float(row["cpu_per_sim_second"]) > 0 for row in rows)
    assert "sim s / wall s" in done.stdout


@pytest.mark.parametrize("arguments, says", [(["--missions", "0"], "each count must be at least 1"),
                                             (["--missions", "2", "--record"], "leave --record out")])
def test_a_bad_missions_count_is_refused_before_anything_starts(arguments, says):
    done = subprocess.run([sys.executable, str(SCRIPT), *arguments], capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and says in done.stderr, done.stderr
