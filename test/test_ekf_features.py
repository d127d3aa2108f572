"""robot_localization's options of the filter core, without ROS: the control term, lagged-data
smoothing, the dynamic process noise, the reset on a time jump and the debug log."""
import numpy as np
import pytest

from dron_path.localization.control import ControlInput, control_acceleration
from dron_path.localization.ekf import AX, STATE_SIZE, VX, VYAW, Ekf, Measurement, X
from dron_path.localization.pipeline import LocalizationFilter

Q = np.eye(STATE_SIZE) * 0.01


def ekf(initialized=True):
    filter_ = Ekf(Q, np.eye(STATE_SIZE) * 1e-3)
    if initialized:
        filter_.initialized, filter_.last_time = True, 0.0
    return filter_


def control(update=(True, False, False, False, False, True), timeout=0.2):
    return ControlInput(np.array(update), timeout, [1.3, 0, 0, 0, 0, 3.4], [0.8, 0, 0, 0, 0, 0.9],
                        [2.0, 0, 0, 0, 0, 4.5], [1.0, 0, 0, 0, 0, 1.0])


def pose_measurement(time, x, y=0.0, variance=0.01, source="pose0"):
    values = np.zeros(STATE_SIZE)
    values[:2] = x, y
    update = np.zeros(STATE_SIZE, dtype=bool)
    update[:2] = True
    return Measurement(time, values, np.eye(STATE_SIZE) * variance, update, source)


def velocity_measurement(time, vx, source="odom0"):
    values = np.zeros(STATE_SIZE)
    values[VX] = vx
    update = np.zeros(STATE_SIZE, dtype=bool)
    update[VX] = True
    return Measurement(time, values, np.eye(STATE_SIZE) * 0.01, update, source)


@pytest.mark.parametrize("state, command, expected", [
    (0.0, 1.0, 0.8),     # speeding up: gain 0.8 on the error 1.0, under the 1.3 limit
    (0.0, 5.0, 1.3),     # ... clipped to the acceleration limit
    (2.0, 1.0, -1.0),    # slowing down toward the command: the deceleration gain 1.0 on -1.0
    (3.0, 0.0, -2.0),    # stopping: the deceleration limit 2.0
    (1.0, -1.0, -2.0),   # the command turned around: set-point 0 first, decelerating
])
def test_control_acceleration_is_robot_localizations(state, command, expected):
    assert control_acceleration(state, command, 1.3, 0.8, 2.0, 1.0) == pytest.approx(expected)


def test_with_control_on_the_prediction_moves_toward_the_commanded_velocity():
    steered, free = ekf(), ekf()
    steered.control = control()
    for filter_ in (steered, free):
        for step in range(1, 11):  # the command repeated at 10 Hz, as server_waypoint sends it
            steered.control.set_command([1.0, 0.0, 0.0, 0.0, 0.0, 0.5], 0.1 * (step - 1))
            filter_.predict(0.1, 0.1 * step)
            filter_.last_time = 0.1 * step
    assert free.state[VX] == 0.0 and free.state[X] == 0.0
    # first order toward 1 m/s at the gain 0.8: 1 - (1 - 0.08)^10 after 1 s
    assert steered.state[VX] == pytest.approx(1.0 - 0.92 ** 10)
    assert steered.state[AX] == pytest.approx(0.8 * (1.0 - (1.0 - 0.92 ** 9)))
    assert steered.state[X] > 0.0 and 0.0 < steered.state[VYAW] < 0.5


def test_a_command_older_than_the_timeout_counts_as_stop():
    filter_ = ekf()
    filter_.state[VX] = 1.0
    filter_.control = control(timeout=0.2)
    filter_.control.set_command([1.0, 0, 0, 0, 0, 0], 0.0)
    filter_.predict(0.1, 5.0)  # 5 s after the command: the robot was told to stop
    assert filter_.state[AX] == pytest.approx(-1.0)  # decelerating toward 0 with gain 1.0
    with pytest.raises(ValueError, match="6 finite values"):
        filter_.control.set_command([np.nan] * 6, 1.0)


def in_order(measurements, **options):
    pipeline = LocalizationFilter(ekf(initialized=False), **options)
    for measurement in sorted(measurements, key=lambda m: m.time):
        pipeline.enqueue(measurement)
        pipeline.update()
    return pipeline


def test_with_smoothing_a_late_measurement_gives_the_state_of_the_same_measurements_in_order():
    early = [pose_measurement(1.0, 1.0), velocity_measurement(1.5, 0.5), pose_measurement(2.0, 1.3),
             velocity_measurement(2.5, 0.4), pose_measurement(3.0, 1.5)]
    late = pose_measurement(2.2, 1.35, source="pose1")  # a camera fix computed while the others went on
    reference = in_order(early + [late])
    smoothed = LocalizationFilter(ekf(initialized=False), smooth=True, history_length=5.0)
    for measurement in early:
        smoothed.enqueue(measurement)
        smoothed.update()
    assert smoothed.enqueue(late)[0]
    smoothed.update()
    assert smoothed.corrected and smoothed.ekf.last_time == 3.0
    np.testing.assert_allclose(smoothed.ekf.state, reference.ekf.state, rtol=0, atol=1e-9)
    np.testing.assert_allclose(smoothed.ekf.covariance, reference.ekf.covariance, rtol=0, atol=1e-9)
    # without smoothing the late fix corrects the present without a prediction: another state
    plain = LocalizationFilter(ekf(initialized=False))
    for measurement in early + [late]:
        plain.enqueue(measurement)
        plain.update()
    assert not plain.corrected and np.abs(plain.ekf.state - reference.ekf.state).max() > 1e-6


def test_a_measurement_older_than_the_history_corrects_without_reverting():
    smoothed = LocalizationFilter(ekf(initialized=False), smooth=True, history_length=0.5)
    for measurement in (pose_measurement(1.0, 1.0), pose_measurement(2.0, 1.2), pose_measurement(3.0, 1.4)):
        smoothed.enqueue(measurement)
        smoothed.update()
    assert [step.measurement.time for step in smoothed.history] == [3.0]  # 0.5 s kept
    smoothed.enqueue(pose_measurement(1.5, 1.1, source="pose1"))
    smoothed.update()
    assert not smoothed.corrected and smoothed.ekf.last_time == 3.0


def test_dynamic_process_noise_holds_a_robot_standing_still():
    still, moving = ekf(), ekf()
    still.dynamic_process_noise = moving.dynamic_process_noise = True
    moving.state[VX] = 1.0
    before = still.covariance[X, X]
    still.predict(0.1)
    moving.predict(0.1)
    noiseless = Ekf(np.zeros((STATE_SIZE, STATE_SIZE)), np.eye(STATE_SIZE) * 1e-3)
    noiseless.initialized, noiseless.last_time = True, 0.0
    noiseless.predict(0.1)
    motion = noiseless.covariance[X, X]  # the velocity's and acceleration's variances carried into x
    assert motion > before
    assert still.covariance[X, X] == pytest.approx(motion, rel=1e-12)  # no process noise standing still
    # moving at 1 m/s: the pose's noise scaled by |v|^2 (and the motion's share through the Jacobian)
    assert moving.covariance[X, X] == pytest.approx(motion + 0.01 * 1.0 ** 2 * 0.1, rel=1e-9)
    plain = ekf()
    plain.predict(0.1)
    assert plain.covariance[X, X] == pytest.approx(motion + 0.01 * 0.1, rel=1e-12)


def test_reset_forgets_everything_and_the_debug_log_tells_each_step():
    lines = []
    pipeline = LocalizationFilter(Ekf(Q, np.eye(STATE_SIZE) * 1e-3, initial_state=np.full(STATE_SIZE, 0.0)))
    pipeline.debug = lines.append
    pipeline.enqueue(pose_measurement(1.0, 2.0))
    pipeline.update()
    assert pipeline.ekf.initialized and pipeline.ekf.state[X] == 2.0
    assert lines and lines[-1].startswith("measurement pose0 at 1.000000: state [2.0")
    pipeline.reset()
    assert not pipeline.ekf.initialized and pipeline.ekf.last_time is None and pipeline.ekf.state[X] == 0.0
    assert lines[-1] == "reset: time jumped back"
    assert pipeline.enqueue(pose_measurement(0.5, 1.0))[0]  # an earlier stamp is good again after a reset


def test_an_imus_orientation_rates_and_acceleration_are_gated_apart():
    """robot_localization's imuN_pose_, _twist_ and _linear_acceleration_rejection_threshold: an
    absurd acceleration is refused while the orientation and the rates of the same message are used."""
    from dron_path.localization.measurements import imu_measurement, imu_parts, parse_config

    mask = parse_config([False] * 3 + [True] * 3 + [False] * 3 + [True] * 6)
    covariance = [1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4]
    whole = imu_measurement(1.0, (0.0, 0.0, 0.0, 1.0), covariance, (0.0, 0.0, 0.1), covariance, (50.0, 0.0, 0.0),
                            covariance, mask, source="imu0")
    parts = dict(imu_parts(whole, {"_pose": 5.0, "_twist": 5.0, "_acceleration": 5.0}))
    assert sorted(parts) == ["_acceleration", "_pose", "_twist"]
    assert [parts[p].source for p in ("_pose", "_twist", "_acceleration")] == ["imu0_pose", "imu0_twist",
                                                                             "imu0_acceleration"]
    filter_ = ekf()
    used = {part: filter_.correct(measurement) for part, measurement in parts.items()}
    assert used == {"_pose": 3, "_twist": 3, "_acceleration": 0}  # 50 m/s^2 against 0: refused alone
