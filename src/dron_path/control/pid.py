"""A PID controller on a measured error, its time step taken from message stamps (§4.2.1)."""

from dataclasses import dataclass
from math import isfinite


@dataclass(frozen=True)
class PidGains:
    """Proportional, integral and derivative gains (the thesis's Table 4.13 per axis)."""

    kp: float
    ki: float = 0.0
    kd: float = 0.0

    def __post_init__(self):
        for name in ("kp", "ki", "kd"):
            value = getattr(self, name)
            if not (isfinite(value) and value >= 0):
                raise ValueError(f"PID gain {name} must be finite and >= 0, got {value}")

    @classmethod
    def from_dict(cls, values):
        """From ``{p: .., i: .., d: ..}`` (config/pid.yaml's layout)."""
        unknown = set(values) - {"p", "i", "d"}
        if unknown:
            raise ValueError(f"unknown PID keys {sorted(unknown)}; use p, i, d")
        return cls(float(values.get("p", 0.0)), float(values.get("i", 0.0)), float(values.get("d", 0.0)))


class PID:
    """u = kp e + ki integral(e) + kd de/dt, clipped to [-output_limit, output_limit].

    The time step is the difference of the stamps [s] passed to ``update``: a first call has no
    derivative or integral yet, and a step with dt <= 0 (a repeated or out-of-order stamp) changes
    nothing and returns the previous output.  Anti-windup: the integral only grows while the output
    is not saturated in the error's direction, and |ki * integral| never exceeds the output limit.
    """

    def __init__(self, gains, output_limit=1.0):
        if not output_limit > 0:
            raise ValueError(f"output_limit must be positive, got {output_limit}")
        self.gains = gains
        self.output_limit = float(output_limit)
        self.reset()

    def reset(self):
        self.integral = 0.0
        self.last_error = None
        self.last_stamp = None
        self.output = 0.0

    def update(self, error, stamp):
        """The control output for ``error`` measured at ``stamp`` [s]."""
        if not (isfinite(error) and isfinite(stamp)):
            raise ValueError(f"PID input must be finite, got error {error} at {stamp}")
        gains, limit = self.gains, self.output_limit
        if self.last_stamp is None:
            self.last_error, self.last_stamp = error, stamp
            self.output = self._clip(gains.kp * error)
            return self.output
        dt = stamp - self.last_stamp
        if dt <= 0:
            return self.output
        derivative = (error - self.last_error) / dt
        unclipped = gains.kp * error + gains.ki * self.integral + gains.kd * derivative
        saturated_same_way = abs(unclipped) >= limit and unclipped * error > 0
        if gains.ki > 0 and not saturated_same_way:
            self.integral += error * dt
            bound = limit / gains.ki
            self.integral = min(max(self.integral, -bound), bound)
        self.last_error, self.last_stamp = error, stamp
        self.output = self._clip(gains.kp * error + gains.ki * self.integral + gains.kd * derivative)
        return self.output

    def _clip(self, value):
        return min(max(value, -self.output_limit), self.output_limit)
