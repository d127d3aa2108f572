"""qr_marker's geometry (dron_path.localization.landmarks) against a simulated view of a code."""
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from dron_path.localization.landmarks import (
    OBJECT_IN_WORLD,
    MapCodes,
    PayloadPairing,
    attitude_from_code,
    base_position,
    position_variance,
)
from dron_path.world.maps import load_map
from dron_path.world.qr_markers import parse_payload

MOUNT_ROTATION = Rotation.from_euler("xyz", [np.pi, 0.0, np.pi / 2]).as_matrix()  # ardrone_base_bottomcam
MOUNT_TRANSLATION = np.array([0.0, -0.02, 0.0])


def code_in_camera(base, attitude, code_world):
    """The pose (R_co, t_co) a perfect tracker reports for a floor code."""
    camera_rotation = attitude @ MOUNT_ROTATION
    camera_position = base + attitude @ MOUNT_TRANSLATION
    t_co = camera_rotation.T @ (code_world - camera_position)
    R_co = camera_rotation.T @ OBJECT_IN_WORLD
    return R_co, t_co


@pytest.mark.parametrize("rpy", [(0, 0, 0), (0.05, -0.08, 1.2), (0.0, 0.1, -2.5)])
def test_position_and_attitude_are_recovered(rpy):
    attitude = Rotation.from_euler("xyz", rpy).as_matrix()
    base = np.array([2.3, 1.7, 1.4])
    code = np.array([2.25, 1.85, 0.0])
    R_co, t_co = code_in_camera(base, attitude, code)
    assert t_co[2] > 0                                          # the code is in front of the camera
    np.testing.assert_allclose(attitude_from_code(R_co, MOUNT_ROTATION), attitude, atol=1e-12)
    np.testing.assert_allclose(base_position(code, t_co, MOUNT_ROTATION, MOUNT_TRANSLATION, attitude), base, atol=1e-12)


def test_variance_grows_with_distance():
    assert position_variance(2.0) == pytest.approx(4 * position_variance(1.0))
    assert position_variance(0.0) > 0


def test_a_payload_must_name_one_of_the_maps_codes():
    square = load_map("square")
    codes = MapCodes([marker.position for marker in square.qr_markers], 0.05, square.name)
    for marker in square.qr_markers:
        codes.check(parse_payload(marker.payload))  # every printed payload of the map passes
    first = np.array(square.qr_markers[0].position, float)
    codes.check(first + [0.03, -0.03, 0.0])  # within the tolerance: rounding, a hand-made map
    with pytest.raises(ValueError, match="map square has none"):
        codes.check(first + [0.2, 0.0, 0.0])  # between the codes: a spoofed or foreign code
    with pytest.raises(ValueError, match="has no codes"):
        MapCodes([], 0.05, "bare").check(first)


def test_the_jump_gate_holds_a_far_fix_until_a_second_code_agrees():
    from dron_path.localization.landmarks import JumpGate

    gate = JumpGate(base=0.5, drift_speed=0.05, agree=0.3)
    here, code_a, code_b = np.array([1.0, 1.0, 1.0]), (1.2, 1.2, 0.0), (1.6, 1.2, 0.0)
    assert gate.check(0.0, code_a, here, None) == (True, "")        # no estimate yet: taken
    assert gate.check(1.0, code_a, here + [0.1, 0, 0], here)[0]      # within base
    lie = here + [2.0, 0.0, 0.0]
    for t in np.arange(2.0, 5.0, 0.02):                              # one code lying consistently, 50 Hz for 3 s
        taken, why = gate.check(t, code_a, lie, here)
        assert not taken and "held back until a second code agrees" in why
    assert gate.check(5.0, code_b, here + [0.05, 0, 0], here)[0]     # a true code: taken, the lie forgotten
    assert not gate.check(5.1, code_a, lie, here)[0]


def test_a_drifted_estimate_is_set_right_by_two_codes_that_agree():
    from dron_path.localization.landmarks import JumpGate

    gate = JumpGate(base=0.5, drift_speed=0.05, agree=0.3)
    drifted, truth = np.array([1.0, 1.0, 1.0]), np.array([2.5, 1.0, 1.0])
    gate.check(0.0, (1.0, 1.0, 0.0), drifted, drifted)
    assert not gate.check(1.0, (2.4, 1.2, 0.0), truth, drifted)[0]                    # the first far fix: held
    taken, why = gate.check(2.0, (2.8, 1.2, 0.0), truth + [0.1, 0, 0], drifted)      # a second code agrees
    assert taken and "vouched for by a second code" in why
    assert gate.allowed(12.0) == pytest.approx(0.5 + 0.05 * 10.0)                     # drift allowance grows


def test_two_codes_seen_while_flying_agree_on_the_estimates_error():
    """The drone flies 1 m between the two codes' fixes; its estimate, 0.74 m off after a link drop,
    moves with it: the two codes agree on the error, not on the position."""
    from dron_path.localization.landmarks import JumpGate

    gate = JumpGate(base=0.5, drift_speed=0.05, agree=0.3)
    gate.check(2.9, (0.0, 0.0, 0.0), np.zeros(3), np.zeros(3))
    drift = np.array([0.74, 0.0, 0.0])
    truth_1, truth_2 = np.array([1.0, 0.0, 1.0]), np.array([2.0, 0.0, 1.0])
    assert not gate.check(3.0, (1.2, 0.0, 0.0), truth_1, truth_1 + drift)[0]
    taken, why = gate.check(3.5, (2.0, 0.0, 0.0), truth_2 + [0.05, 0, 0], truth_2 + drift)
    assert taken and "vouched for" in why
    lie = JumpGate(base=0.5, drift_speed=0.05, agree=0.3)                            # a lie 2 m ahead is not
    lie.check(2.9, (0.0, 0.0, 0.0), np.zeros(3), np.zeros(3))                        # vouched for by a drift
    assert not lie.check(3.0, (1.2, 0.0, 0.0), truth_1 + [2.0, 0, 0], truth_1)[0]   # the other way
    assert not lie.check(3.5, (2.0, 0.0, 0.0), truth_2 - drift, truth_2)[0]


def test_the_jump_gate_refuses_senseless_settings():
    from dron_path.localization.landmarks import JumpGate

    with pytest.raises(ValueError, match="must be positive"):
        JumpGate(base=0.0, drift_speed=0.05, agree=0.3)
    off = JumpGate(base=float("inf"), drift_speed=0.0, agree=0.3)  # .inf: no gate
    off.check(0.0, (0, 0, 0), (0, 0, 0), (0, 0, 0))
    assert off.check(9.0, (0, 0, 0), (9e9, 0, 0), (0, 0, 0))[0]


def test_a_filter_that_knows_it_drifted_takes_the_one_code_it_sees():
    """A corner code seen alone after the dead-reckoning restarted: 3 m off, but the filter's own
    std has grown to 2 m, so the fix is within its 3 sigmas; the same fix beside a well-fixed
    estimate (std 0.05 m) is held back, as a lie would be."""
    from dron_path.localization.landmarks import JumpGate

    gate = JumpGate(base=0.5, drift_speed=0.05, agree=0.3, filter_sigmas=3.0)
    gate.check(10.0, (1.0, 1.0, 0.0), np.zeros(3), np.zeros(3))
    corner, drifted = (0.25, 0.25, 0.0), np.array([3.0, 0.0, 1.0])
    assert not gate.check(20.0, corner, np.array([0.0, 0.0, 1.0]), drifted, spread=0.05)[0]
    assert gate.allowed(20.1, 2.0) == pytest.approx(0.5 + 0.05 * 10.1 + 6.0)
    assert gate.check(20.1, corner, np.array([0.0, 0.0, 1.0]), drifted, spread=2.0)[0]
    with pytest.raises(ValueError, match="filter_sigmas -1"):
        JumpGate(base=0.5, drift_speed=0.05, agree=0.3, filter_sigmas=-1)


def test_a_dead_reckoning_outage_lets_the_first_code_after_it_set_the_estimate_right():
    """simulador_odometry killed for 5 s: the filter ran 3 m off on its last velocity.  The first
    code after the outage (and during it) is taken alone; the allowance ends with that fix, and the
    dead-reckoning's normal 5 ms gaps widen nothing."""
    from dron_path.localization.landmarks import JumpGate

    gate = JumpGate(base=0.5, drift_speed=0.05, agree=0.3, blind_speed=2.0, blind_after=0.5)
    code, truth, drifted = (1.0, 1.0, 0.0), np.array([1.0, 1.0, 1.0]), np.array([4.0, 1.0, 1.0])
    for step in range(201):  # a second of dead-reckoning every 5 ms, up to 10 s: no outage
        gate.dead_reckoning(9.0 + step * 0.005)
    assert gate.check(10.0, code, truth, truth)[0]
    assert gate.allowed(10.0) == pytest.approx(0.5)
    assert not gate.check(10.4, code, truth, drifted)[0]  # silent 0.4 s, within blind_after: a lie still
    assert gate.check(12.0, code, truth, drifted)[0]  # silent 2 s so far: 0.5 + 0.1 + 4 m allowed
    assert gate.allowed(12.0) == pytest.approx(0.5 + 4.0)  # taken at 12: only the silence goes on
    gate.dead_reckoning(15.0)  # back after 5 s
    assert gate.allowed(15.0) == pytest.approx(0.5 + 0.05 * 3.0 + 10.0)
    assert gate.check(15.1, code, truth, drifted)[0]
    assert gate.allowed(15.1) == pytest.approx(0.5)
    assert not gate.check(15.2, code, truth, drifted)[0]  # the outage's allowance went with that fix
    with pytest.raises(ValueError, match="blind_after 0"):
        JumpGate(base=0.5, drift_speed=0.05, agree=0.3, blind_after=0.0)


def test_a_bad_imu_attitude_gives_way_to_the_estimates():
    from math import cos, sin

    from dron_path.localization.landmarks import trusted_attitude
    level = [0.0, 0.0, 0.0, 1.0]
    tilted = [sin(0.05), 0.0, 0.0, cos(0.05)]  # 0.1 rad of roll: within 0.35 rad
    q, source = trusted_attitude(tilted, level, 0.35)
    assert source == "imu" and np.allclose(q, tilted)
    # the fault bench's bad IMU: a NaN, a valid quaternion 90 deg off, a zero quaternion
    for bad in ([np.nan, 0.0, 0.0, 1.0], [0.0, 0.0, 0.7071, 0.7071], [0.0, 0.0, 0.0, 0.0]):
        q, source = trusted_attitude(bad, level, 0.35)
        assert source == "estimate" and np.allclose(q, level), bad
    # the sign of a quaternion is no rotation: -q agrees with q
    assert trusted_attitude([-v for v in tilted], level, 0.35)[1] == "imu"
    # no estimate yet: a good IMU is taken, a bad one gives nothing
    assert trusted_attitude(tilted, None, 0.35)[1] == "imu"
    assert trusted_attitude([0.0, 0.0, 0.0, 0.0], None, 0.35) == (None, None)


A, B = (1.05, 2.25, 0.0), (1.45, 2.25, 0.0)  # two neighbouring codes of the square, 0.4 m apart


def pairs_of(pairing, events):
    """Feed (time, "pose" | "payload", value) events; the (pose, payload) pairs decided."""
    decided = []
    for time, kind, value in events:
        decided += pairing.pose(time, value) if kind == "pose" else pairing.payload(time, value)
    return [(pose, tuple(code)) for pose, code in decided]


@pytest.mark.parametrize("pose_first", [True, False])
def test_a_pose_is_paired_with_the_code_on_both_sides_of_it(pose_first):
    """lagadic's tracker publishes a frame's pose before its payload, ours did the other way; the
    subscribers' threads keep neither.  Either way a pose between two payloads of one code is that
    code's, and one where the code changed is dropped, never paired with the neighbour's payload."""
    pairing, events, time = PayloadPairing(max_age=0.2, max_wait=0.5), [], 0.0
    for frame, code in enumerate([A, A, A, B, B, B]):
        time += 1 / 60
        kinds = (("pose", f"pose{frame}"), ("payload", code)) if pose_first else (("payload", code), ("pose", f"pose{frame}"))
        events += [(time, kind, value) for kind, value in kinds]
    pairs = pairs_of(pairing, events)
    names = [pose for pose, _ in pairs]
    assert all(code == (A if int(pose[-1]) < 3 else B) for pose, code in pairs), pairs
    assert len(pairs) == 4 and ("pose3" if pose_first else "pose2") not in names  # the pose at the change
    # pose first: the first pose had no payload before it; payload first: the last waits for the next
    assert (pairing.dropped, len(pairing.waiting)) == ((2, 0) if pose_first else (1, 1))


def test_a_pose_the_payload_after_which_is_empty_refused_late_or_missing_gives_nothing():
    pairing = PayloadPairing(max_age=0.2, max_wait=0.5)
    assert pairs_of(pairing, [(0.0, "payload", A), (0.01, "pose", "p0"), (0.02, "payload", None)]) == []
    assert pairing.dropped == 1                                  # the code lost (an empty or refused payload)
    assert pairs_of(pairing, [(1.0, "payload", A), (1.01, "pose", "p1"), (1.6, "payload", A)]) == []
    assert pairing.dropped == 2                                  # the payload after it came too late
    assert pairs_of(pairing, [(2.0, "payload", A), (2.5, "pose", "p2"), (2.51, "payload", A)]) == []
    assert pairing.dropped == 3                                  # the one before it, too old
    pairs_of(pairing, [(3.0, "payload", A), (3.01, "pose", "p3"), (3.6, "pose", "p4")])
    assert pairing.dropped == 4 and len(pairing.waiting) == 1  # no payload came for p3: not kept for ever
    assert pairs_of(pairing, [(3.61, "payload", A)]) == []      # p4's payload before it was too old
    assert pairs_of(pairing, [(4.0, "payload", A), (4.01, "pose", "p5"), (4.3, "payload", A)]) == [("p5", A)]
    with pytest.raises(ValueError, match="must be positive"):
        PayloadPairing(max_age=0.0, max_wait=0.5)
