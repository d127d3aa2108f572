"""Four of the fault benchmark's cases on the real mission.launch (the rest run in make bench): a
killed EKF comes back where the drone is, the simulator's death ends the mission with its reason,
a killed optimizer's record is resumed, a code that lies through qr_marker is held back.  Each ends
in a defined state with its record intact."""
import shutil

import pytest

pytestmark = pytest.mark.system  # a master, a launch or a mission: the system tier (make test)
pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")

from dron_path.mission.log import read_record  # noqa: E402
from dron_path.ros.benches.fault_bench import judge_estimates, run_case  # noqa: E402


@pytest.fixture(autouse=True)
def needs_roslaunch():
    if shutil.which("roslaunch") is None:
        pytest.skip("no roslaunch")


def test_a_killed_ekf_respawns_placed_at_the_last_estimate(tmp_path):
    row = run_case("ekf_localization", at=25.0, out=tmp_path, timeout=400)
    assert row["survived"] == "yes" and row["record_intact"].startswith("yes"), row
    assert "respawned" in row["what_happened"] and "EKF placed at the last estimate" in row["what_happened"], row


def test_the_simulators_death_ends_the_mission_with_its_reason(tmp_path):
    row = run_case("pybullet_bridge", at=25.0, out=tmp_path, timeout=400)
    assert row["ended"].startswith("stopped: simulated time stood still"), row
    assert row["record_intact"] == "yes", row


def test_a_killed_optimizers_mission_is_resumed_from_its_record(tmp_path):
    """The sweep with continuous sensing (make bench's case resumes setcover's, at_pose): killed
    once its first run is recorded, the resumed mission goes on from the record's readings' seen set."""
    row = run_case("optimizer", at=25.0, out=tmp_path, timeout=400,
                   mission_args=["method:=sweep", "sensing:=continuous", "target:=0.6"])
    assert row["survived"] == "yes" and row["record_intact"].startswith("yes"), row
    assert "(interrupted); resumed" in row["what_happened"], row  # the killed run's summary says so
    record = read_record(row["folder"])
    cycles = record.cycles
    assert [c.cycle for c in cycles] == list(range(1, len(cycles) + 1))
    assert record.sensing == "continuous" and sum(len(r) for r in record.readings.values()) > 10 * len(cycles)
    coverage = [c.coverage for c in cycles]
    # the resumed cycles start from the record's seen set, not from nothing: coverage never falls
    assert coverage[0] > 0.2 and all(b >= a for a, b in zip(coverage, coverage[1:])), coverage
    assert coverage[-1] >= 0.6


def test_a_code_lying_through_qr_marker_is_held_back_and_the_estimate_stays(tmp_path):
    """A sustained, consistent lie from the right publisher: 3 s at 50 Hz of a code 2 m off; the
    jump gate holds it until a second code agrees, which none does, so the estimate stays within
    the bench's absolute bound."""
    row = run_case("lying_code", at=25.0, out=tmp_path, timeout=400)
    judge_estimates([row], bound=0.5)
    assert row["survived"] == "yes" and row["ended"] == "done", row
