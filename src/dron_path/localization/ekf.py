"""The extended Kalman filter of robot_localization's ekf_localization_node, without ROS (§4.1.3).

State (15): x y z [m], roll pitch yaw [rad], body-frame velocities vx vy vz [m/s], body rates
vroll vpitch vyaw [rad/s], body-frame accelerations ax ay az [m/s^2], in that order (robot_
localization's StateMembers).  The motion model is robot_localization's omnidirectional 3-D
kinematic model: position advances by the body velocity and half the acceleration turned into the
world frame, orientation by the body rates through the Euler-rate matrix, velocity by the
acceleration; the process noise is added scaled by the time step.  Measurements update any subset
of the state; as robot_localization does, a non-finite value is dropped element by element, a
negative variance is made positive and one below 1e-9 floored, angle innovations are wrapped and
the covariance is updated in Joseph form.  The first measurement initialises the state it measures.
robot_localization's two options of the prediction are here too: ``control`` (a control.ControlInput:
a commanded velocity turned into accelerations before the state is advanced) and
``dynamic_process_noise`` (the pose's process noise scaled by the speed, none standing still).
"""

from dataclasses import dataclass
from math import cos, sin, tan

import numpy as np

from dron_path.angles import wrap_angle

STATE_SIZE = 15
X, Y, Z, ROLL, PITCH, YAW, VX, VY, VZ, VROLL, VPITCH, VYAW, AX, AY, AZ = range(STATE_SIZE)
STATE_NAMES = ("x", "y", "z", "roll", "pitch", "yaw", "vx", "vy", "vz", "vroll", "vpitch", "vyaw", "ax", "ay", "az")
ANGLES = (ROLL, PITCH, YAW)
IS_ANGLE = np.isin(np.arange(STATE_SIZE), ANGLES)
ANGLE_INDEX = np.array(ANGLES)
MIN_VARIANCE = 1e-9
IDENTITY = np.eye(STATE_SIZE)
IDENTITY.setflags(write=False)


@dataclass
class Measurement:
    """One sensor reading: a full-length value vector, its 15x15 covariance and which to use."""

    time: float                 # [s]
    values: np.ndarray          # (15,), unused entries ignored
    covariance: np.ndarray      # (15, 15)
    update: np.ndarray          # (15,) bool: robot_localization's sensor _config
    source: str = ""
    rejection_threshold: float = float("inf")  # Mahalanobis distance beyond which it is refused


class Ekf:
    """robot_localization's EKF over the 15-element state.

    ``process_noise`` and ``initial_covariance`` are 15x15; ``initial_state`` (15,).
    """

    def __init__(self, process_noise, initial_covariance, initial_state=None):
        self.process_noise = np.asarray(process_noise, dtype=float)
        self.covariance = np.asarray(initial_covariance, dtype=float).copy()
        for name, matrix in (("process_noise", self.process_noise), ("initial_covariance", self.covariance)):
            if matrix.shape != (STATE_SIZE, STATE_SIZE) or not np.all(np.isfinite(matrix)):
                raise ValueError(f"{name} must be a finite 15x15 matrix, got shape {matrix.shape}")
        self.state = np.zeros(STATE_SIZE) if initial_state is None else np.asarray(initial_state, float).copy()
        if self.state.shape != (STATE_SIZE,):
            raise ValueError(f"initial_state must have 15 values, got {self.state.shape}")
        self.initialized = False
        self.last_time = None
        self.control = None                 # a control.ControlInput, or None: no control term
        self.dynamic_process_noise = False  # robot_localization's dynamic_process_noise_covariance

    # --- prediction --------------------------------------------------------------------------
    def transfer(self, dt):
        """The linearised motion model F (15x15) at the current state and its Jacobian J."""
        roll, pitch, yaw = self.state[ROLL], self.state[PITCH], self.state[YAW]
        sr, cr, sp, cp, sy, cy = sin(roll), cos(roll), sin(pitch), cos(pitch), sin(yaw), cos(yaw)
        tp, secp = tan(pitch), 1.0 / cp
        # body -> world rotation (z-y-x Euler angles)
        rotation = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                             [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                             [-sp, cp * sr, cp * cr]])
        euler_rates = np.array([[1.0, sr * tp, cr * tp], [0.0, cr, -sr], [0.0, sr * secp, cr * secp]])
        F = IDENTITY.copy()
        F[0:3, 6:9] = rotation * dt
        F[0:3, 12:15] = rotation * (0.5 * dt * dt)
        F[3:6, 9:12] = euler_rates * dt
        F[6:9, 12:15] = np.eye(3) * dt

        # the Jacobian adds the derivatives of the rotated terms with respect to the angles
        v, a = self.state[6:9], self.state[12:15]
        motion = v * dt + a * (0.5 * dt * dt)
        d_roll = np.array([[0.0, cy * sp * cr + sy * sr, -cy * sp * sr + sy * cr],
                           [0.0, sy * sp * cr - cy * sr, -sy * sp * sr - cy * cr],
                           [0.0, cp * cr, -cp * sr]])
        d_pitch = np.array([[-cy * sp, cy * cp * sr, cy * cp * cr],
                            [-sy * sp, sy * cp * sr, sy * cp * cr],
                            [-cp, -sp * sr, -sp * cr]])
        d_yaw = np.array([[-sy * cp, -sy * sp * sr - cy * cr, -sy * sp * cr + cy * sr],
                          [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                          [0.0, 0.0, 0.0]])
        J = F.copy()
        J[0:3, ROLL] = d_roll @ motion
        J[0:3, PITCH] = d_pitch @ motion
        J[0:3, YAW] = d_yaw @ motion
        w = self.state[9:12]
        d_rates_roll = np.array([[0.0, cr * tp, -sr * tp], [0.0, -sr, -cr], [0.0, cr * secp, -sr * secp]])
        d_rates_pitch = np.array([[0.0, sr * secp ** 2, cr * secp ** 2], [0.0, 0.0, 0.0],
                                  [0.0, sr * tp * secp, cr * tp * secp]])
        J[3:6, ROLL] += d_rates_roll @ w * dt
        J[3:6, PITCH] += d_rates_pitch @ w * dt
        return F, J

    def predict(self, dt, time=None):
        """Advance the state and covariance by ``dt`` [s] (> 0), to ``time`` [s] (the control
        term's reference: a command older than its timeout then counts as zero)."""
        if not dt > 0:
            return
        F, J = self.transfer(dt)  # at the state before the control term, as robot_localization
        noise = self.process_noise
        if self.dynamic_process_noise:  # the pose block scaled by |twist| on both sides
            noise = noise.copy()
            noise[:6, :6] *= float(np.linalg.norm(self.state[6:12])) ** 2
        if self.control is not None:
            reference = self.last_time + dt if time is None else time
            acceleration = self.control.accelerations(self.state[6:12], reference)
            self.state[VROLL:VYAW + 1] += acceleration[3:6] * dt
            linear = self.control.update[:3]
            self.state[AX:AZ + 1][linear] = acceleration[:3][linear]
        self.state = F @ self.state
        self.state[ANGLE_INDEX] = wrap_angle(self.state[ANGLE_INDEX])
        self.covariance = J @ self.covariance @ J.T + noise * dt

    # --- correction --------------------------------------------------------------------------
    def correct(self, measurement):
        """Update with the finite, selected entries of ``measurement``; returns how many were used."""
        values = np.asarray(measurement.values, dtype=float)
        covariance = np.asarray(measurement.covariance, dtype=float)
        used = np.flatnonzero(np.asarray(measurement.update, dtype=bool) & np.isfinite(values)
                              & np.isfinite(covariance.diagonal()))
        if len(used) == 0:
            return 0
        R = covariance[used[:, None], used]
        R[~np.isfinite(R)] = 0.0
        R.flat[::len(used) + 1] = np.maximum(np.abs(R.diagonal()), MIN_VARIANCE)
        # H selects the used entries, so P H^T, H P H^T and K H are column and row picks of P and K
        innovation = values[used] - self.state[used]
        angular = IS_ANGLE[used]
        if angular.any():
            innovation[angular] = wrap_angle(innovation[angular])
        PHt = self.covariance[:, used]
        innovation_inverse = np.linalg.inv(PHt[used] + R)
        # robot_localization's *_rejection_threshold: an outlier by this many sigmas is refused whole
        if measurement.rejection_threshold != float("inf"):
            if innovation @ innovation_inverse @ innovation >= measurement.rejection_threshold ** 2:
                return 0
        gain = PHt @ innovation_inverse
        self.state += gain @ innovation
        self.state[ANGLE_INDEX] = wrap_angle(self.state[ANGLE_INDEX])
        residual = IDENTITY.copy()
        residual[:, used] -= gain
        self.covariance = residual @ self.covariance @ residual.T + gain @ R @ gain.T
        return len(used)

    def process(self, measurement):
        """robot_localization's processMeasurement: initialise from the first one, else predict to
        its time (only forward) and correct.  Returns the number of state entries updated."""
        if not self.initialized:
            update = np.asarray(measurement.update, dtype=bool) & np.isfinite(measurement.values)
            self.state[update] = np.asarray(measurement.values)[update]
            self.covariance[np.ix_(update, update)] = np.asarray(measurement.covariance)[np.ix_(update, update)]
            self.initialized = True
            self.last_time = measurement.time
            return int(update.sum())
        dt = measurement.time - self.last_time
        if dt > 0:
            self.predict(dt, measurement.time)
        used = self.correct(measurement)
        if dt >= 0:
            self.last_time = measurement.time
        return used
