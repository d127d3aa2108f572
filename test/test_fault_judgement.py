"""The fault bench's judgement is absolute, and its repeats are summed up per fault (no roscore)."""
import pytest

fault_bench = pytest.importorskip("dron_path.ros.benches.fault_bench", reason="rospy is not importable")


def row(fault, largest, survived="yes"):
    return {"fault": fault, "survived": survived, "estimate_error_m": f"0.01/0.02/{largest}"}


def test_without_a_fault_free_run_the_fixed_bound_judges():
    """The issue's case: a spoof 1.93 m off was "survived: yes" because no none run was in the table."""
    rows = [row("spoofed landmark", 1.95), row("kill -9 qr_marker", 0.3)]
    assert fault_bench.judge_estimates(rows, bound=0.5) == 0.5
    assert rows[0]["survived"] == "no (estimate off 1.95 m, limit 0.50)" and rows[1]["survived"] == "yes"


def test_with_fault_free_runs_the_limit_is_also_relative_never_above_the_bound():
    rows = [row("none", 0.04), row("none", 0.06), row("bad imu", 0.2), row("bad navdata", 0.15)]
    assert fault_bench.judge_estimates(rows, bound=0.5) == pytest.approx(0.16)
    assert rows[2]["survived"].startswith("no (estimate off 0.20 m") and rows[3]["survived"] == "yes"
    assert fault_bench.judge_estimates([row("none", 0.4), row("bad imu", 0.6)], bound=0.5) == 0.5


def test_a_killed_node_is_held_to_the_bound_bad_data_to_the_fault_free_runs_too():
    rows = [row("none", 0.05), row("kill -9 ekf_localization", 0.3), row("kill -9 simulador_odometry", 3.38),
            row("bad imu", 0.3)]
    assert fault_bench.judge_estimates(rows, bound=0.5) == pytest.approx(0.15)
    assert rows[1]["survived"] == "yes"                                  # within 0.5 m
    assert rows[2]["survived"] == "no (estimate off 3.38 m, limit 0.50)"
    assert rows[3]["survived"] == "no (estimate off 0.30 m, limit 0.15)"


def test_a_bad_data_case_without_an_estimate_does_not_survive():
    rows = [{"fault": "bad landmarks", "survived": "yes", "estimate_error_m": "-/-/-"},
            {"fault": "kill -9 pybullet_bridge", "survived": "yes", "estimate_error_m": "-/-/-"}]
    fault_bench.judge_estimates(rows, bound=0.5)
    assert rows[0]["survived"].startswith("no (estimate off inf m") and rows[1]["survived"] == "yes"


def test_repeats_are_counted_per_fault_with_median_and_largest():
    rows = [row("link drop", 0.1), row("link drop", 0.3, "no"), row("link drop", 0.2), row("none", 0.05)]
    assert fault_bench.repeated(rows) == [("link drop", 2, 3, 0.2, 0.3), ("none", 1, 1, 0.05, 0.05)]


def test_a_table_with_bad_data_flies_its_fault_free_reference_enough_times():
    from dron_path.ros.benches.fault_bench import REFERENCE_RUNS, planned_runs

    assert planned_runs(["spoofed_landmark"], 1) == {"none": REFERENCE_RUNS, "spoofed_landmark": 1}
    assert list(planned_runs(["link_drop", "none", "bad_imu"], 5)) == ["link_drop", "none", "bad_imu"]
    assert planned_runs(["link_drop", "none", "bad_imu"], 5)["none"] == 5
    assert planned_runs(["ekf_localization", "link_drop"], 1) == {"ekf_localization": 1, "link_drop": 1}
