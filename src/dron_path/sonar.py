"""The forward sonar's field of view: which map points a drone pose sees (§3.8.1, §4.4.3).

A point is seen from pose (x, y, z, yaw) when it lies in the cone whose apex is the drone, whose
axis is the heading and whose half-angle and range are the sonar's, and when the sonar meets its
surface nearly head-on: the angle between the point's normal and the heading is within
``max_incidence`` of 180° (echoes from glancing surfaces do not return, §4.4.3.2).
"""

from dataclasses import dataclass
from math import acos, cos, degrees, radians, sin, sqrt

import numpy as np

# Cap on pose x point elements per vectorised block, to bound temporaries (~8 bytes each, a few alive).
_BLOCK_ELEMENTS = 2_000_000


@dataclass(frozen=True)
class SonarCone:
    """Sonar model. Angles in radians, range in metres (thesis: 15°, 3 m, 45°)."""

    half_angle: float = radians(15.0)
    range: float = 3.0
    max_incidence: float = radians(45.0)

    def __post_init__(self):
        if not 0 < self.half_angle < np.pi / 2:
            raise ValueError(f"half_angle must be in (0, pi/2) rad, got {self.half_angle}")
        if not self.range > 0:
            raise ValueError(f"range must be positive, got {self.range}")
        if not 0 < self.max_incidence <= np.pi / 2:
            raise ValueError(f"max_incidence must be in (0, pi/2] rad, got {self.max_incidence}")

    @classmethod
    def from_params(cls, params):
        """Build from a mapping with ``half_angle``, ``range``, ``max_incidence`` (any subset)."""
        known = {k: float(params[k]) for k in ("half_angle", "range", "max_incidence") if k in params}
        return cls(**known)


def sonar_cone_visible(points, normals, poses, cone=SonarCone()):
    """Boolean visibility of every point from every pose.

    points, normals: (N, 3) arrays, normals of unit length; poses: (4,) or (P, 4) of x, y, z [m],
    yaw [rad].  Returns (N,) for one pose, (P, N) for a batch.
    """
    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    poses = np.asarray(poses, dtype=float)
    single = poses.ndim == 1
    poses = np.atleast_2d(poses)
    out = np.empty((len(poses), len(points)), dtype=bool)
    block = max(1, _BLOCK_ELEMENTS // max(1, len(points)))
    for first in range(0, len(poses), block):
        out[first:first + block] = _visible_block(points, normals, poses[first:first + block], cone)
    return out[0] if single else out


def _visible_block(points, normals, poses, cone):
    cos_yaw = np.cos(poses[:, 3])[:, None]
    sin_yaw = np.sin(poses[:, 3])[:, None]
    dx = points[None, :, 0] - poses[:, 0, None]
    dy = points[None, :, 1] - poses[:, 1, None]
    dz = points[None, :, 2] - poses[:, 2, None]
    # the point in the drone's frame: `along` the heading, the rest across it (§3.8.1)
    along = dx * cos_yaw + dy * sin_yaw
    across = dy * cos_yaw - dx * sin_yaw
    # cone inequality F = (y^2 + z^2) cos^2(theta) - x^2 sin^2(theta) <= 0, 0 < x < h
    in_cone = (across * across + dz * dz) * cos(cone.half_angle) ** 2 <= along * along * sin(cone.half_angle) ** 2
    in_cone &= (along > 0) & (along < cone.range)
    # incidence: angle(normal, heading) within max_incidence of 180°, i.e. cos < -cos(max_incidence)
    facing = normals[None, :, 0] * cos_yaw + normals[None, :, 1] * sin_yaw < -cos(cone.max_incidence)
    return in_cone & facing


def sonar_cone_visible_loop(points, normals, pose, cone=SonarCone()):
    """The same test point by point in plain Python, as §4.4.3 wrote it; a reference, not for use.

    Kept for the benchmark and to cross-check ``sonar_cone_visible``; yaw in radians.
    """
    x, y, z, yaw = (float(v) for v in pose)
    cos_a, sin_a = cos(-yaw), sin(-yaw)
    cos_f, sin_f = cos(cone.half_angle), sin(cone.half_angle)
    limit = 180.0 - degrees(cone.max_incidence)
    seen = []
    for (px, py, pz), (nx, ny, nz) in zip(points.tolist(), normals.tolist()):
        d_x_o, d_y_o, d_z = px - x, py - y, pz - z
        d_x = d_x_o * cos_a - d_y_o * sin_a
        d_y = d_x_o * sin_a + d_y_o * cos_a
        f = (d_z ** 2 + d_y ** 2) * cos_f ** 2 - d_x ** 2 * sin_f ** 2
        n_x = nx * cos_a - ny * sin_a
        ratio = max(-1.0, min(1.0, n_x / sqrt(nx * nx + ny * ny + nz * nz)))
        angle = degrees(acos(ratio))
        seen.append(f <= 0 and 0 < d_x < cone.range and angle > limit)
    return np.array(seen, dtype=bool)
