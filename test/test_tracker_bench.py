"""The QR tracker's benchmark on a few frames: both searches run on the same frames and the table
has a row of each per height, with a pose in most frames."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.system  # a master and two tracker nodes: the system tier (make test)
pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "tracker_bench"
ROW = re.compile(r"^\| ([0-9.]+) \| (whole frame|windows) \(([0-9.]+)\) \| ([0-9.]+) \| ([0-9.]+) \| ([0-9.]+) \| "
                 r"(\d+) of (\d+) \|$")


def test_both_searches_run_frame_for_frame_and_find_the_codes():
    done = subprocess.run([sys.executable, str(SCRIPT), "--frames", "12", "--heights", "0.9", "1.4"],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    rows = [ROW.match(line).groups() for line in done.stdout.splitlines() if ROW.match(line)]
    assert [(height, search) for height, search, *_ in rows] == [
        ("0.9", "whole frame"), ("0.9", "windows"), ("1.4", "whole frame"), ("1.4", "windows")], done.stdout
    assert [float(window) for _, _, window, *_ in rows] == [0.0, 2.5, 0.0, 2.5]
    for height, search, _, cpu, median, p95, with_pose, frames in rows:
        assert int(frames) == 12 and float(cpu) > 0 and float(p95) >= float(median) > 0
        # the first frames of the windowed search look for the code's size; both read L's codes
        # at these heights in most frames
        assert int(with_pose) >= 8, (height, search, with_pose)


def test_a_bad_frame_count_is_refused_before_anything_starts():
    done = subprocess.run([sys.executable, str(SCRIPT), "--frames", "0"], capture_output=True, text=True, timeout=60)
    assert done.returncode != 0 and "--frames must be at least 1" in done.stderr, done.stderr[-2000:]
