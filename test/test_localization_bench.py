"""The localization bench measures: a short tour flown, samples taken and finite errors printed
(real nodes, own master)."""
import math
import re
import subprocess

import pytest

pytestmark = pytest.mark.system  # a master, a launch or a mission: the system tier (make test)
pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")
from dron_path.ros.launching import free_port, master_env  # noqa: E402


def test_a_short_tour_is_measured_in_samples_and_finite_errors():
    port = free_port()
    done = subprocess.run(["roslaunch", "-p", str(port), "dron_path", "localization_bench.launch", "duration:=25",
                           "real_time_factor:=0"], env=master_env(port), capture_output=True, text=True, timeout=300)
    output = done.stdout + done.stderr
    samples = re.search(r"(\d+) samples over 25 s of flight", output)
    assert samples and int(samples.group(1)) > 100, output[-3000:]  # 10 Hz for most of 25 s
    errors = re.findall(r"(fused|dead_reckoning)\s+RMS ([0-9.naif]+) m\s+max ([0-9.naif]+) m", output)
    assert {name for name, _, _ in errors} == {"fused", "dead_reckoning"}, output[-3000:]
    assert all(math.isfinite(float(rms)) and math.isfinite(float(largest)) for _, rms, largest in errors), errors
    assert "measured nothing" not in output
