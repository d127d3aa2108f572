"""qr_marker's geometry (§4.1.2): the drone's position in the world from a code it sees.

The tracker gives the code's pose in the camera's optical frame (its "object" frame: origin at the
code's centre, x along the printed image's rows to the right, y down the image, z into the code).
A code lies face up on the floor aligned with world, so its object frame is world turned 180 deg
about x.  The code's payload gives its position in world.  With the camera's mounting on the body,
p_code = p_base + R_wb (R_bc t_co + t_bc), so

    p_base = p_code - R_wb (R_bc t_co + t_bc)

The body's attitude R_wb comes from the IMU (roll, pitch and the heading, as the thesis uses the
heading) or from the code's own orientation (R_wb = R_wo R_co^T R_bc^T).
"""

import numpy as np
from scipy.spatial.transform import Rotation

from dron_path.poses import UNIT_TOLERANCE

OBJECT_IN_WORLD = np.diag([1.0, -1.0, -1.0])  # a floor code's object frame, in world


def attitude_from_code(code_rotation, mount_rotation):
    """R_wb of the body from the code's rotation in the camera (R_co) and the mounting (R_bc)."""
    return OBJECT_IN_WORLD @ np.asarray(code_rotation).T @ np.asarray(mount_rotation).T


def base_position(code_world, code_translation, mount_rotation, mount_translation, attitude):
    """p_base [m] in world from the code's world position, its position in the camera (t_co), the
    camera mounting (R_bc, t_bc) and the body's attitude R_wb."""
    camera_to_code = np.asarray(mount_rotation) @ np.asarray(code_translation, float) + np.asarray(mount_translation, float)
    return np.asarray(code_world, float) - np.asarray(attitude) @ camera_to_code


def trusted_attitude(imu_quaternion, estimate_quaternion, agreement):
    """(the attitude quaternion (x, y, z, w) to place a fix with, "imu" | "estimate" | None).

    The IMU's, unless it is no unit quaternion (a NaN, a zero) or lies further than ``agreement``
    [rad] from the estimate's (a valid but wrong one: a burst of bad IMU data, which the filter's
    gates refuse too); then the estimate's, which fused the good ones; None when neither is usable.
    A fix placed with a wrong heading lands metres off at 1.5 m up, and a NaN one raised."""
    def unit(q):
        if q is None:
            return None
        q = np.asarray(q, dtype=float)
        norm = float(np.linalg.norm(q)) if np.all(np.isfinite(q)) else 0.0
        return q / norm if abs(norm - 1.0) <= UNIT_TOLERANCE else None
    imu, estimate = unit(imu_quaternion), unit(estimate_quaternion)
    if imu is not None and (estimate is None or _angle_between(imu, estimate) <= agreement):
        return imu, "imu"
    return (estimate, "estimate") if estimate is not None else (None, None)


def _angle_between(a, b):
    """[rad] the rotation from unit quaternion ``a`` to ``b`` (either sign of either)."""
    return float((Rotation.from_quat(a).inv() * Rotation.from_quat(b)).magnitude())


def position_variance(distance, sigma_at_1m=0.01):
    """Variance [m^2] of a landmark fix from a code ``distance`` [m] away: sigma grows with it."""
    return (sigma_at_1m * max(distance, 0.1)) ** 2


class PayloadPairing:
    """Which payload a code's pose belongs to, when the two come on two topics (visp_auto_tracker's
    object_position and code_message, one of each a frame, in an order the subscribers' threads do
    not keep).  Paired by arrival, a pose taken where the followed code changes (another code came
    nearer the image's centre) gets its neighbour's payload, and the fix lands one code spacing off
    (0.40 m on the square: 87 of 5,305 fixes of a flown sweep, each pulling the estimate).

    So a pose is paired only when the payloads on both sides of it, the last one before it and the
    first one after it, are the same code: whichever frame's payload it is, it is that one.  A pose
    waits for the payload after it at most ``max_wait`` [s] (the tracker's frame period, at most,
    and longer at heights where zbar decodes dozens of codes a frame); the payload before it counts
    when it came at most ``max_age`` [s] before it.  A change of code, a code lost (an empty
    payload) or a payload too late costs the pose at it (``dropped``), never a wrong fix.

    ``payload(time, code)`` (code: the payload's (x, y, z), or None for an empty or refused one) and
    ``pose(time, pose)`` return the (pose, code) pairs decided, in arrival order.
    """

    def __init__(self, max_age, max_wait):
        if not (max_age > 0 and max_wait > 0):
            raise ValueError(f"payload pairing: max_age {max_age} and max_wait {max_wait} must be positive [s]")
        self.max_age, self.max_wait = float(max_age), float(max_wait)
        self.before = None   # (arrival [s], code tuple) of the last payload, None after an empty one
        self.waiting = []    # [(arrival [s], pose, the code before it or None)]
        self.dropped = 0

    @staticmethod
    def _key(code):
        return tuple(np.round(np.asarray(code, dtype=float), 3))

    def pose(self, time, pose):
        """A code's pose arrived at ``time`` [s]; it waits for the payload after it (returns [])."""
        before = self.before if self.before is not None and time - self.before[0] <= self.max_age else None
        late = [entry for entry in self.waiting if time - entry[0] > self.max_wait]  # no payload came
        if late:
            self.dropped += len(late)
            self.waiting = [entry for entry in self.waiting if time - entry[0] <= self.max_wait]
        self.waiting.append((float(time), pose, None if before is None else before[1]))
        return []

    def payload(self, time, code):
        """A payload arrived at ``time`` [s]: the waiting poses it confirms, as (pose, code) pairs."""
        key = None if code is None else self._key(code)
        decided = []
        for arrived, pose, before in self.waiting:
            if key is not None and before == key and time - arrived <= self.max_wait:
                decided.append((pose, np.asarray(code, dtype=float)))
            else:
                self.dropped += 1
        self.waiting = []
        self.before = None if key is None else (float(time), key)
        return decided


class MapCodes:
    """The floor codes a map lays out: a payload is believed only when it names one of them.

    A second line behind the EKF's gate: a code whose payload lies about where it lies (a spoofed
    landmark), or a code of another floor, is refused before it becomes a fix.  ``positions`` (N, 3)
    [m] in world; ``tolerance`` [m] (payloads carry two decimals).
    """

    def __init__(self, positions, tolerance, map_name=""):
        self.positions = np.asarray(positions, dtype=float).reshape(-1, 3)
        self.tolerance = float(tolerance)
        self.map_name = map_name

    def check(self, position):
        """Raise ValueError naming the payload's position when no code of the map is within tolerance."""
        if not len(self.positions):
            raise ValueError(f"map {self.map_name} has no codes")
        distance = np.linalg.norm(self.positions - np.asarray(position, float), axis=1)
        if distance.min() > self.tolerance:
            raise ValueError(f"a code says it lies at {np.round(position, 2).tolist()}, where map {self.map_name} has none "
                             f"(the nearest is {distance.min():.2f} m away): refused")


class JumpGate:
    """A third line (not in the thesis): a fix that would move the estimate further than the
    dead-reckoning can have drifted since the last fix taken is held back until a second, other
    code agrees with it.

    A code that lies consistently (moved on the floor, or reprinted with another code's payload) then
    gives no fix while the codes around it keep the estimate; a drone whose estimate did drift far
    (codes hidden for long, a wrong start pose) is set right by the second code it sees.  It does
    not stop two codes that lie alike, a lie that creeps slower than ``drift_speed``, or a lie in the
    very first fix (nothing is taken yet to compare with).

    Two codes agree when they see the same error of the estimate (fix minus estimate), not the same
    position: the drone moves between the two codes' fixes, and its estimate moves with it, so a
    drifted estimate is set right as soon as a second code comes into view, hovering or not.

    The allowance also grows with what the filter knows of its own drift: ``filter_sigmas`` times the
    estimate's position standard deviation.  A filter that ran blind (navdata lost for seconds, the
    dead-reckoning restarting) says so in its covariance, and the first code it sees then sets it
    right even when no second code is in view (a corner code, seen alone from 1 m up).

    The dead-reckoning's outages count too (``dead_reckoning``): without its velocities the filter goes on
    with its last velocity and acceleration, metres off in a few seconds, and its covariance says
    too little of it.  Each outage adds ``blind_speed`` times its length to the allowance until the
    next fix taken (and the silence so far, while it lasts), so the first code after it sets the
    estimate right, alone.  A lie that comes during or right after an outage gets in the same way.

    ``base`` [m]: the jump always allowed (the fixes' and the estimate's own errors); ``drift_speed``
    [m/s]: how fast the estimate may drift without fixes; ``agree`` [m]: how close a second code's
    error of the estimate must come to a held one's (plus the drift between them) to vouch for it;
    ``filter_sigmas``: how many of the estimate's own standard deviations a fix may lie away too;
    ``blind_speed`` [m/s]: how fast the estimate may run off while the dead-reckoning is silent for
    longer than ``blind_after`` [s] (its messages come every 5 ms).
    """

    def __init__(self, base, drift_speed, agree, filter_sigmas=0.0, blind_speed=0.0, blind_after=0.5):
        if not (base > 0 and drift_speed >= 0 and agree > 0 and filter_sigmas >= 0 and blind_speed >= 0
                and blind_after > 0):
            raise ValueError(f"jump gate: base {base}, agree {agree} and blind_after {blind_after} must be positive, "
                             f"drift_speed {drift_speed}, filter_sigmas {filter_sigmas} and blind_speed {blind_speed} "
                             "not negative")
        self.base, self.drift_speed, self.agree = float(base), float(drift_speed), float(agree)
        self.filter_sigmas, self.blind_speed, self.blind_after = float(filter_sigmas), float(blind_speed), float(blind_after)
        self.heard_at = None    # [s] the dead-reckoning's last message
        self.last_taken = None  # [s] the time of the last fix taken
        self.held = {}          # {code: (time, fix - estimate)} the latest fix of each code held back
        self.blind_allowance = 0.0  # [m] from the dead-reckoning's outages since the last fix taken

    def dead_reckoning(self, time):
        """The dead-reckoning published at ``time`` [s]; a silence before it longer than ``blind_after``
        lets the fixes lie ``blind_speed`` times its length further, until one is taken."""
        if self.heard_at is not None:
            self.blind_allowance += self._silence(time)
        self.heard_at = time

    def _silence(self, time):
        silent = 0.0 if self.heard_at is None else time - self.heard_at
        return self.blind_speed * silent if silent > self.blind_after else 0.0

    def allowed(self, time, spread=0.0):
        """[m] how far a fix at ``time`` [s] may lie from an estimate whose position standard
        deviation is ``spread`` [m]."""
        return (self.base + self.drift_speed * max(0.0, time - self.last_taken) + self.filter_sigmas * spread
                + self.blind_allowance + self._silence(time))

    def check(self, time, code, fix, estimate, spread=0.0):
        """(taken, why) for a ``fix`` (x, y, z [m] in world) from ``code`` (its payload's position) at
        ``time`` [s], against the ``estimate`` (x, y, z, or None when there is none yet) and its
        position standard deviation ``spread`` [m]."""
        fix = np.asarray(fix, dtype=float)
        code = tuple(np.round(np.asarray(code, dtype=float), 3))
        if estimate is None or self.last_taken is None:
            return self._take(time, "")
        error = fix - np.asarray(estimate, dtype=float)
        off = float(np.linalg.norm(error))
        allowed = self.allowed(time, spread)
        if off <= allowed:
            return self._take(time, "")
        for other, (then, held) in self.held.items():
            if other != code and np.linalg.norm(error - held) <= self.agree + self.drift_speed * abs(time - then):
                return self._take(time, f"a fix {off:.2f} m from the estimate, vouched for by a second code")
        self.held[code] = (time, error)
        return False, (f"a fix {off:.2f} m from the estimate (at most {allowed:.2f} m since the last fix "
                       f"taken, the estimate's std {spread:.2f} m) held back until a second code agrees")

    def _take(self, time, why):
        self.last_taken, self.held, self.blind_allowance = time, {}, 0.0
        return True, why
