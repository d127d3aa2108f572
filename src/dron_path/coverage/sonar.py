"""The forward sonar's field of view: which map points a drone pose sees (§3.8.1, §4.4.3).

A point is seen from pose (x, y, z, yaw) when it lies in the cone whose apex is the drone, whose
axis is the heading and whose half-angle and range are the sonar's, and when the sonar meets its
surface nearly head-on: the angle between the point's normal and the heading is within
``max_incidence`` of 180° (echoes from glancing surfaces do not return, §4.4.3.2).

With ``occlusion`` (the default) a point is seen only when the straight line from the drone to it
meets no wall or obstacle face first (dron_path.world.geometry.Surfaces.blocked, in 3-D: a low
obstacle does not hide what the sonar looks at over it); without it, the thesis's model, which sees
through walls (its rooms are hollow, and its Tables 5.1-5.3 are compared with that model).

Boundaries are inclusive by default, within ``BOUNDARY_TOLERANCE``: a point on the cone's
surface, at its range or at the incidence limit counts as seen.  Each limit can be made strict on
its own (the thesis's listing has the range and the incidence strict, dron_path.coverage.reading):
then a point within the tolerance of it is not seen.  Either way no decision rests on the last bit:
the thesis's grids put many points exactly on a limit (a heading at 45° to a wall, a pose 3 m from
a column), where the last bit of cos and sin, which differs between yaw and yaw + 2 pi, the
quaternion round trip and CPUs' SIMD paths, would decide.
"""

from dataclasses import dataclass, replace
from math import acos, cos, degrees, pi, sin, sqrt

import numpy as np

from dron_path import settings

# Pose x point elements per vectorised block: small enough for the temporaries to stay in cache
# (measured here: 1,000 poses x 10,000 points take 0.7 s in 2M-element blocks, 0.08 s in 50k).
_BLOCK_ELEMENTS = 50_000

# How far past a limit a point still counts as seen: metres for the range, cosines for the
# incidence, m^2 for the cone inequality (magnitudes up to ~10).  Rounding errors of the pose's
# cos/sin and of the products are ~1e-15 (measured: at most 4e-16 between yaw and yaw + 2 pi over
# the thesis's maps), so 1e-9 decides every boundary case the same way with a wide margin, and
# moves a true boundary by a nanometre.  The apex is excluded: a point must lie ahead of the drone.
BOUNDARY_TOLERANCE = 1e-9

_SONAR = settings.defaults("coverage.yaml")["sonar"]


@dataclass(frozen=True)
class SonarCone:
    """Sonar model. Angles in radians, range in metres (defaults: config/coverage.yaml's sonar, the
    thesis's 15°, 3 m, 45°); ``occlusion``: walls and obstacles hide what is behind them."""

    half_angle: float = _SONAR["half_angle"]
    range: float = _SONAR["range"]
    max_incidence: float = _SONAR["max_incidence"]
    occlusion: bool = _SONAR["occlusion"]
    # the reading of the thesis (dron_path.coverage.reading): each limit inclusive or strict, and the
    # unit the cone reads a pose's yaw in
    cone_limit: str = "inclusive"
    range_limit: str = "inclusive"
    incidence_limit: str = "inclusive"
    yaw_units: str = "radians"

    def __post_init__(self):
        if not 0 < self.half_angle < np.pi / 2:
            raise ValueError(f"half_angle must be in (0, pi/2) rad, got {self.half_angle}")
        if not self.range > 0:
            raise ValueError(f"range must be positive, got {self.range}")
        if not 0 < self.max_incidence <= np.pi / 2:
            raise ValueError(f"max_incidence must be in (0, pi/2] rad, got {self.max_incidence}")
        for name in ("cone_limit", "range_limit", "incidence_limit"):
            if getattr(self, name) not in ("inclusive", "strict"):
                raise ValueError(f"{name} must be inclusive or strict, got {getattr(self, name)!r}")
        if self.yaw_units not in ("radians", "degrees"):
            raise ValueError(f"yaw_units must be radians or degrees, got {self.yaw_units!r}")

    def read_as(self, reading):
        """This cone under a dron_path.coverage.reading.Reading's limits and yaw units."""
        return replace(self, cone_limit=reading.cone_limit, range_limit=reading.range_limit,
                       incidence_limit=reading.incidence_limit, yaw_units=reading.yaw_units)

    def tolerance(self, limit):
        """How far past ``limit`` (cone, range or incidence) a point still counts: +BOUNDARY_TOLERANCE
        inclusive, -BOUNDARY_TOLERANCE strict (a point within it of a strict limit is not seen)."""
        return BOUNDARY_TOLERANCE if getattr(self, f"{limit}_limit") == "inclusive" else -BOUNDARY_TOLERANCE

    def incidence_bound(self):
        """The largest n . heading a seen point's normal may have: within max_incidence of facing
        the heading head-on, past it by the incidence limit's tolerance."""
        return self.tolerance("incidence") - cos(self.max_incidence)

    def yaws(self, yaw):
        """The headings [rad] the cone looks along for the poses' ``yaw`` (read in yaw_units)."""
        return yaw * (pi / 180.0) if self.yaw_units == "degrees" else yaw

    @classmethod
    def from_params(cls, params):
        """Build from a mapping with ``half_angle``, ``range``, ``max_incidence`` (any subset).

        Raises ValueError naming an unknown key (a misspelt key would silently keep a default)."""
        fields = ("half_angle", "range", "max_incidence", "occlusion")
        unknown = sorted(set(params) - set(fields))
        if unknown:
            raise ValueError(f"unknown sonar parameter(s) {unknown}; expected any of {list(fields)}")
        if "occlusion" in params and not isinstance(params["occlusion"], bool):
            raise ValueError(f"sonar occlusion must be true or false, got {params['occlusion']!r}")
        return cls(**{k: (params[k] if k == "occlusion" else float(params[k])) for k in fields if k in params})

    def shrunk(self, distance=0.0, angle=0.0):
        """A cone ``distance`` [m] shorter and ``angle`` [rad] narrower (half-angle and incidence):
        what a pose still sees when the drone stops up to that far off it (plan with this one)."""
        return replace(self, half_angle=self.half_angle - angle, range=self.range - distance,
                       max_incidence=self.max_incidence - angle)


def sonar_cone_visible(points, normals, poses, cone=SonarCone(), surfaces=None):
    """Boolean visibility of every point from every pose.

    points, normals: (N, 3) arrays, normals of unit length; poses: (4,) or (P, 4) of x, y, z [m],
    yaw [rad]; surfaces: the map's (dron_path.world.geometry.Surfaces), which hide what is behind
    them when ``cone.occlusion`` (None: nothing hides).  Returns (N,) for one pose, (P, N) for a batch.
    """
    points = np.asarray(points, dtype=float)
    normals = np.asarray(normals, dtype=float)
    poses = np.asarray(poses, dtype=float)
    single = poses.ndim == 1
    poses = np.atleast_2d(poses)
    out = np.empty((len(poses), len(points)), dtype=bool)
    block = max(1, _BLOCK_ELEMENTS // max(1, len(points)))
    occluding = surfaces is not None and cone.occlusion and len(surfaces) > 0
    for first in range(0, len(poses), block):
        visible = _visible_block(points, normals, poses[first:first + block], cone)
        if occluding:  # only the pairs inside the cone are traced
            pose_index, point_index = np.nonzero(visible)
            hidden = surfaces.blocked(poses[first + pose_index, :3], points[point_index])
            visible[pose_index[hidden], point_index[hidden]] = False
        out[first:first + block] = visible
    return out[0] if single else out


def _visible_block(points, normals, poses, cone):
    heading = cone.yaws(poses[:, 3])
    cos_yaw = np.cos(heading)[:, None]
    sin_yaw = np.sin(heading)[:, None]
    # incidence first, it needs no translation: angle(normal, heading) within max_incidence of 180°
    visible = normals[:, 0] * cos_yaw
    visible += normals[:, 1] * sin_yaw
    visible = visible <= cone.incidence_bound()
    # the point in the drone's frame (§3.8.1): `along` the heading, `across` it, and dz; the rotation
    # of the fixed points is done before subtracting the rotated drone position, one op fewer each
    along = points[:, 0] * cos_yaw
    along += points[:, 1] * sin_yaw
    along -= poses[:, 0, None] * cos_yaw + poses[:, 1, None] * sin_yaw
    across = points[:, 1] * cos_yaw
    across -= points[:, 0] * sin_yaw
    across -= poses[:, 1, None] * cos_yaw - poses[:, 0, None] * sin_yaw
    dz = points[:, 2] - poses[:, 2, None]
    # cone inequality F = (y^2 + z^2) cos^2(theta) - x^2 sin^2(theta) <= 0 with 0 < x < h
    np.multiply(across, across, out=across)
    across += np.multiply(dz, dz, out=dz)
    across *= cos(cone.half_angle) ** 2
    visible &= (along > BOUNDARY_TOLERANCE) & (along <= cone.range + cone.tolerance("range"))
    np.multiply(along, along, out=along)
    along *= sin(cone.half_angle) ** 2
    along += cone.tolerance("cone")
    visible &= across <= along
    return visible


def sonar_cone_visible_pairs(points, normals, poses, cone=SonarCone(), surfaces=None, pose_of=None):
    """(K,) whether pose k sees point k (aligned (K, 3), (K, 3), (K, 4) arrays): the same test as
    ``sonar_cone_visible`` pair by pair, without the (P, N) matrix.  With ``pose_of`` (K,) pair k's
    pose is ``poses[pose_of[k]]`` of a (P, 4) array: the heading's cos and sin are then taken once a
    pose (the same values), not once a pair."""
    heading = cone.yaws(poses[:, 3])
    c, s = np.cos(heading), np.sin(heading)
    origins = poses[:, :3]
    if pose_of is not None:
        # np.take: a row gather several times faster than fancy indexing (numpy 1.24)
        c, s, origins = np.take(c, pose_of), np.take(s, pose_of), np.take(origins, pose_of, axis=0)
    d = points - origins
    along = d[:, 0] * c + d[:, 1] * s
    across = d[:, 1] * c - d[:, 0] * s
    seen = normals[:, 0] * c + normals[:, 1] * s <= cone.incidence_bound()
    seen &= (along > BOUNDARY_TOLERANCE) & (along <= cone.range + cone.tolerance("range"))
    seen &= (across ** 2 + d[:, 2] ** 2) * cos(cone.half_angle) ** 2 <= along ** 2 * sin(cone.half_angle) ** 2 \
        + cone.tolerance("cone")
    if surfaces is not None and cone.occlusion and len(surfaces) > 0:
        inside = np.flatnonzero(seen)
        seen[inside[surfaces.blocked(np.take(origins, inside, axis=0), np.take(points, inside, axis=0))]] = False
    return seen


def sonar_cone_mesh(pose, cone=SonarCone(), segments=24):
    """Triangles (3 * 2 * segments, 3) of the cone's surface and base at ``pose``, for display."""
    x, y, z, yaw = (float(v) for v in pose)
    angles = np.linspace(0.0, 2 * np.pi, segments + 1)
    radius = cone.range * np.tan(cone.half_angle)
    # rim in the drone's frame (x along the heading), then rotated by yaw and moved to the pose
    rim = np.column_stack([np.full_like(angles, cone.range), radius * np.cos(angles), radius * np.sin(angles)])
    rotation = np.array([[cos(yaw), -sin(yaw), 0.0], [sin(yaw), cos(yaw), 0.0], [0.0, 0.0, 1.0]])
    rim = rim @ rotation.T + [x, y, z]
    apex, centre = np.array([x, y, z]), rotation @ [cone.range, 0.0, 0.0] + [x, y, z]
    n = segments
    # per segment: a side triangle (apex, rim i, rim i+1) and a base one (centre, rim i+1, rim i)
    triangles = np.stack([np.tile(apex, (n, 1)), rim[:-1], rim[1:], np.tile(centre, (n, 1)), rim[1:], rim[:-1]], axis=1)
    return triangles.reshape(-1, 3)


def sonar_cone_visible_loop(points, normals, pose, cone=SonarCone()):
    """The same test point by point in plain Python, written as §4.4.3 writes it; a reference only.

    Kept for the benchmark and to cross-check ``sonar_cone_visible``.  Yaw in radians (the thesis's
    listing converts degrees; its optimizer works in radians, Figure 5.6).
    """
    seen = np.zeros(len(points), dtype=bool)
    limit = degrees(cone.max_incidence)
    for i in range(0, len(points)):
        d_x_o = points[i, 0] - pose[0]
        d_y_o = points[i, 1] - pose[1]
        d_z = points[i, 2] - pose[2]
        cosa = cos(-1.0 * pose[3])
        sina = sin(-1.0 * pose[3])
        d_x = d_x_o * cosa - d_y_o * sina
        d_y = d_x_o * sina + d_y_o * cosa
        cosf = cos(cone.half_angle)
        sinf = sin(cone.half_angle)
        f = (pow(d_z, 2) + pow(d_y, 2)) * pow(cosf, 2) - pow(d_x, 2) * pow(sinf, 2)
        n_x = normals[i, 0] * cosa - normals[i, 1] * sina
        n_y = normals[i, 0] * sina + normals[i, 1] * cosa
        n_z = normals[i, 2]
        divisor = sqrt(pow(n_x, 2) + pow(n_y, 2) + pow(n_z, 2))
        p = degrees(acos(max(-1.0, min(1.0, n_x / divisor))))
        if f <= 0 and 0 < d_x and d_x < cone.range and abs(p - 180) < limit:
            seen[i] = True
    return seen
