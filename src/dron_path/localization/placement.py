"""Where a restarted EKF is placed: its last estimate, carried over the gap by the dead-reckoning.

A respawned ekf_localization starts at odom's origin; the optimizer puts it back through set_pose
(robot_localization's service).  The drone flew on while the filter was gone (for 1.5 s at the
speed of a leg: 0.5 m), at 0.5 m up where the bottom camera reads no code to set it right, so the
last estimate alone left it 0.5 m off for two cycles.  The dead-reckoning (simulador_odometry's
pose, integrated from navdata in its own odom) ran on meanwhile: its displacement over the gap,
turned from its heading into the estimate's, is what the drone moved.  No ROS here.
"""

from math import cos, sin

import numpy as np


def carried_forward(last, dead_reckoning_then, dead_reckoning_now, seconds, max_speed):
    """The position (x, y, z) of the ``last`` estimate (x, y, z, yaw) moved by the dead-reckoning's displacement from
    ``dead_reckoning_then`` (its pose when that estimate came) to ``dead_reckoning_now``, each
    (x, y, z, yaw) in its own frame; None when either is unknown or the displacement is more than
    ``max_speed`` [m/s] allows over ``seconds`` (the dead-reckoning itself restarted, at its
    origin, meanwhile).  The heading is left to the IMU, which the filter fuses at once."""
    if dead_reckoning_then is None or dead_reckoning_now is None:
        return None
    last, then, now = (np.asarray(p, dtype=float) for p in (last, dead_reckoning_then, dead_reckoning_now))
    if not (np.all(np.isfinite(then)) and np.all(np.isfinite(now))):
        return None
    turn = last[3] - then[3]  # the dead-reckoning's heading against the estimate's
    dx, dy = now[:2] - then[:2]
    moved = np.array([cos(turn) * dx - sin(turn) * dy, sin(turn) * dx + cos(turn) * dy, now[2] - then[2]])
    if np.linalg.norm(moved) > max_speed * max(seconds, 0.0) + 0.1:  # 0.1 m: the two clocks' misalignment
        return None
    return last[:3] + moved
