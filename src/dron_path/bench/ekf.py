"""The EKF's cost per prediction and per correction (dron_path.localization.ekf), without ROS.

A mission's filter predicts to every measurement's stamp and corrects with it: dead-reckoning and
the IMU at navdata's 200 Hz, QR fixes at up to the camera's 60 fps, so about 460 predictions and
corrections a simulated second.  Printed in microseconds, best of repeated runs.

    python -m dron_path.bench.ekf
"""

import time

import numpy as np

from dron_path.localization.ekf import STATE_SIZE, Ekf, Measurement

RATES = {"odometry (z, attitude, velocities)": 200.0, "imu (attitude, rates)": 200.0, "qr fix (x, y, z)": 60.0}


def _mask(indices):
    mask = np.zeros(STATE_SIZE, dtype=bool)
    mask[list(indices)] = True
    return mask


MEASUREMENTS = {
    "odometry (z, attitude, velocities)": _mask([2, 3, 4, 5, 6, 7, 8]),
    "imu (attitude, rates)": _mask([3, 4, 5, 9, 10, 11]),
    "qr fix (x, y, z)": _mask([0, 1, 2]),
}


def _best(function, repeats=5, count=2000):
    best = float("inf")
    for _ in range(repeats):
        began = time.perf_counter()
        for _ in range(count):
            function()
        best = min(best, (time.perf_counter() - began) / count)
    return best


def main():
    ekf = Ekf(np.eye(STATE_SIZE) * 0.01, np.eye(STATE_SIZE) * 1e-3)
    ekf.state[6:9] = [0.3, 0.1, 0.0]
    predict = _best(lambda: ekf.predict(0.005))
    print("EKF cost, best of 5 runs of 2,000 calls (dron_path.localization.ekf)")
    print(f"  predict (dt 5 ms)                         {1e6 * predict:8.1f} us")
    per_second = 0.0
    for name, mask in MEASUREMENTS.items():
        measurement = Measurement(0.0, np.full(STATE_SIZE, 0.01), np.eye(STATE_SIZE) * 0.01, mask)
        seconds = _best(lambda: ekf.correct(measurement))
        per_second += RATES[name] * (seconds + predict)
        print(f"  correct, {name:<33}{1e6 * seconds:8.1f} us   at {RATES[name]:.0f} Hz")
    print(f"  a mission's filter: {per_second:.3f} CPU s per simulated s (each measurement predicted to and corrected)")


if __name__ == "__main__":
    main()
