"""Sensor errors for the simulator: white noise plus a wandering bias, per channel.

The bias is a random walk (``drift``) that, with a ``correlation_time``, is pulled back towards zero
(a first-order Gauss-Markov process): an optical-flow speed or a magnetometer heading has a bias
that wanders but stays bounded, since the sensor measures anew all the time.  A pure random walk
grows without bound (its std after t seconds is drift * sqrt(t)): over a 25-minute mission the
navdata velocity's bias had reached 0.14 m/s, and the dead-reckoning between codes drifted 12 m.
"""

from dataclasses import dataclass
from math import exp, sqrt

import numpy as np

from dron_path import settings


@dataclass
class NoisyChannel:
    """``sigma``: white noise std [unit]; ``drift``: the bias's random-walk std [unit / sqrt(s)];
    ``correlation_time`` [s]: how fast the bias forgets (0: never, a pure random walk; else its
    std settles at drift * sqrt(correlation_time / 2)).

    Zero for sigma and drift returns values unchanged, so a noiseless simulation is exact.
    """

    sigma: float = 0.0
    drift: float = 0.0
    size: int = 1
    correlation_time: float = 0.0

    def __post_init__(self):
        if self.sigma < 0 or self.drift < 0 or self.correlation_time < 0:
            raise ValueError(f"noise sigma, drift and correlation_time must be >= 0, got {self.sigma}, "
                             f"{self.drift}, {self.correlation_time}")
        self.bias = np.zeros(self.size)

    def apply(self, value, dt, rng):
        """``value`` plus the current bias (advanced by dt [s]) and fresh white noise."""
        if self.drift > 0 and dt > 0:
            if self.correlation_time > 0:  # the exact discrete Gauss-Markov step
                keep = exp(-dt / self.correlation_time)
                spread = self.drift * sqrt(self.correlation_time / 2.0 * (1.0 - keep * keep))
                self.bias = self.bias * keep + rng.normal(0.0, spread, self.size)
            else:
                self.bias = self.bias + rng.normal(0.0, self.drift * sqrt(dt), self.size)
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
    """All channels of CHANNELS from a mapping ``{name: {sigma, drift, correlation_time}}``, seeded
    for repeatability."""

    def __init__(self, spec=None, seed=0, defaults=None):
        """``defaults``: what a channel not in ``spec``, or a key it does not give, takes
        (config/simulator.yaml's noise_channel_defaults: no noise)."""
        spec = dict(spec or {})
        unknown = set(spec) - set(CHANNELS)
        if unknown:
            raise ValueError(f"unknown noise channels {sorted(unknown)}; known: {sorted(CHANNELS)}")
        defaults = settings.defaults("simulator.yaml")["noise_channel_defaults"] if defaults is None else defaults
        self.rng = np.random.default_rng(seed)
        self.channels = {}
        for name, size in CHANNELS.items():
            given = settings.merged(defaults, spec.get(name) or {}, f"noise channel {name}")
            self.channels[name] = NoisyChannel(float(given["sigma"]), float(given["drift"]), size,
                                               float(given["correlation_time"]))

    def apply(self, name, value, dt):
        return self.channels[name].apply(value, dt, self.rng)

    def variance(self, name):
        """The white-noise variance of a channel, one value per component (for message covariances)."""
        channel = self.channels[name]
        return np.full(channel.size, channel.sigma ** 2)
