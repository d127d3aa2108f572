"""Sensor errors for the simulator: white noise plus a random-walk drift, per channel."""

from dataclasses import dataclass

import numpy as np


@dataclass
class NoisyChannel:
    """``sigma``: white noise std [unit]; ``drift``: random-walk std [unit / sqrt(s)].

    Zero for both returns values unchanged, so a noiseless simulation is exact.
    """

    sigma: float = 0.0
    drift: float = 0.0
    size: int = 1

    def __post_init__(self):
        if self.sigma < 0 or self.drift < 0:
            raise ValueError(f"noise sigma and drift must be >= 0, got {self.sigma}, {self.drift}")
        self.bias = np.zeros(self.size)

    def apply(self, value, dt, rng):
        """``value`` plus the current bias (advanced by dt [s]) and fresh white noise."""
        if self.drift > 0 and dt > 0:
            self.bias = self.bias + rng.normal(0.0, self.drift * np.sqrt(dt), self.size)
        if self.sigma == 0 and self.drift == 0:
            return np.asarray(value, dtype=float)
        noise = rng.normal(0.0, self.sigma, self.size) if self.sigma > 0 else 0.0
        return np.asarray(value, dtype=float) + self.bias + noise


CHANNELS = {  # name: vector size; the units are those of the simulator's truth (SI)
    "velocity": 3,   # navdata vx vy vz [m/s]
    "attitude": 2,   # navdata rotX rotY, imu roll pitch [rad]
    "yaw": 1,        # navdata rotZ, imu yaw [rad] (the magnetometer's heading drifts)
    "altitude": 1,   # navdata altd, /sonar_height [m]
    "gyro": 3,       # imu angular velocity [rad/s]
    "accel": 3,      # imu / navdata linear acceleration [m/s^2]
}


class SensorNoise:
    """All channels of CHANNELS from a mapping ``{name: {sigma, drift}}``, seeded for repeatability."""

    def __init__(self, spec=None, seed=0):
        spec = dict(spec or {})
        unknown = set(spec) - set(CHANNELS)
        if unknown:
            raise ValueError(f"unknown noise channels {sorted(unknown)}; known: {sorted(CHANNELS)}")
        self.rng = np.random.default_rng(seed)
        self.channels = {name: NoisyChannel(float(spec.get(name, {}).get("sigma", 0.0)),
                                            float(spec.get(name, {}).get("drift", 0.0)), size)
                         for name, size in CHANNELS.items()}

    def apply(self, name, value, dt):
        return self.channels[name].apply(value, dt, self.rng)

    def variance(self, name):
        """The white-noise variance of a channel, one value per component (for message covariances)."""
        channel = self.channels[name]
        return np.full(channel.size, channel.sigma ** 2)
