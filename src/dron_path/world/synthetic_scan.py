"""A room as a scanner gives it: a cloud with noise, uneven density, clutter and no normals.

    python -m dron_path.world.synthetic_scan [--points 1000000] [--seed 0] --out results/scan

Writes ``scan_room.ply`` (binary, x y z only) and ``scan_room.yaml`` beside it (the map: the cloud,
its start pose), so ``load_map`` plans it like any map: occlusion and free space from the cloud
itself (dron_path.world.occupancy), normals estimated.  The room is 6 x 4.5 x 2.6 m: four walls,
the floor and the ceiling, a square pillar standing free, a cabinet against the north wall, a
table on four legs, and boxes on the floor at seeded places.  Each surface is sampled uniformly,
then thinned as a terrestrial scanner's returns thin with distance (the square of the nearer of two
stations' distance, up to a floor of a tenth), and every point moved by Gaussian noise.
"""

import argparse
from pathlib import Path

import numpy as np
import yaml

ROOM = (6.0, 4.5, 2.6)  # [m] x, y, z
STATIONS = np.array([[1.5, 3.2, 1.4], [4.5, 1.5, 1.4]])  # [m] where the scanner stood
NEAR = 1.5      # [m] closer than this to a station, every return is kept
FLOOR = 0.1     # the least share of returns kept, however far
NOISE = 0.005   # [m] standard deviation of each coordinate's noise
START = (0.8, 3.0, 0.0, 0.0)  # the drone's start: x, y, z [m], yaw [rad], on the floor and clear of all


def _box_faces(low, high, top=True, bottom=False, sides=True):
    """Rectangles (origin, edge u, edge v) of a box's faces from ``low`` to ``high`` (x, y, z)."""
    (x0, y0, z0), (x1, y1, z1) = low, high
    faces = []
    if sides:
        faces += [((x0, y0, z0), (x1 - x0, 0, 0), (0, 0, z1 - z0)), ((x0, y1, z0), (x1 - x0, 0, 0), (0, 0, z1 - z0)),
                  ((x0, y0, z0), (0, y1 - y0, 0), (0, 0, z1 - z0)), ((x1, y0, z0), (0, y1 - y0, 0), (0, 0, z1 - z0))]
    if top:
        faces.append(((x0, y0, z1), (x1 - x0, 0, 0), (0, y1 - y0, 0)))
    if bottom:
        faces.append(((x0, y0, z0), (x1 - x0, 0, 0), (0, y1 - y0, 0)))
    return faces


def room_surfaces(rng):
    """Every rectangle of the room (origin, u, v), clutter placed by ``rng``."""
    x, y, z = ROOM
    faces = _box_faces((0, 0, 0), (x, y, z), top=True, bottom=True)                 # walls, floor, ceiling
    faces += _box_faces((2.2, 2.0, 0), (2.6, 2.4, z), top=False)                     # the pillar
    faces += _box_faces((3.8, 4.0, 0), (5.0, 4.5, 1.4))                              # the cabinet
    faces += _box_faces((3.2, 0.6, 0.72), (4.6, 1.4, 0.75), bottom=True)             # the table's top
    for leg_x in (3.25, 4.5):
        for leg_y in (0.65, 1.3):
            faces += _box_faces((leg_x, leg_y, 0), (leg_x + 0.05, leg_y + 0.05, 0.72), top=False)
    placed = 0
    while placed < 5:  # boxes on the floor, clear of the pillar, the furniture and the start
        size = rng.uniform(0.3, 0.6, 3)
        corner = rng.uniform([0.3, 0.3], [x - 0.3 - size[0], y - 0.3 - size[1]])
        centre = corner + size[:2] / 2
        if (np.hypot(*(centre - [2.4, 2.2])) < 1.0 or np.hypot(*(centre - START[:2])) < 1.2
                or (centre[1] > 3.4 and 3.3 < centre[0] < 5.5) or (0.1 < centre[1] < 1.9 and 2.7 < centre[0] < 5.1)):
            continue
        faces += _box_faces((*corner, 0), (*(corner + size[:2]), size[2]))
        placed += 1
    return faces


def synthetic_scan(points=1_000_000, seed=0):
    """(points, 3) float32 cloud of the room, as a scanner returns it."""
    rng = np.random.default_rng(seed)
    faces = room_surfaces(rng)
    areas = np.array([np.linalg.norm(np.cross(u, v)) for _, u, v in faces])
    cloud = np.empty((0, 3))
    drawn = 4 * points
    while len(cloud) < points:  # uniform on the surfaces, thinned with distance, until enough
        face = rng.choice(len(faces), size=drawn, p=areas / areas.sum())
        origin, u, v = (np.array([f[k] for f in faces], dtype=float)[face] for k in range(3))
        a, b = rng.random((2, drawn))
        sampled = origin + a[:, None] * u + b[:, None] * v
        distance = np.min(np.linalg.norm(sampled[:, None] - STATIONS[None], axis=2), axis=1)
        kept = rng.random(drawn) < np.clip((NEAR / np.maximum(distance, 1e-9)) ** 2, FLOOR, 1.0)
        cloud = np.vstack([cloud, sampled[kept]])
    cloud = cloud[rng.permutation(len(cloud))[:points]]
    return (cloud + rng.normal(0.0, NOISE, cloud.shape)).astype(np.float32)


def write(points, seed, out):
    """The cloud as ``out``/scan_room.ply and its map ``out``/scan_room.yaml; the YAML's path."""
    from plyfile import PlyData, PlyElement

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    cloud = synthetic_scan(points, seed)
    vertices = np.empty(len(cloud), dtype=[("x", "f4"), ("y", "f4"), ("z", "f4")])
    vertices["x"], vertices["y"], vertices["z"] = cloud.T
    PlyData([PlyElement.describe(vertices, "vertex")]).write(str(out / "scan_room.ply"))
    spec = {"name": "scan_room", "cloud": "scan_room.ply", "start_pose": list(START),
            "bounds": {"x": [0.0, ROOM[0]], "y": [0.0, ROOM[1]], "z": [0.0, ROOM[2]]}}
    (out / "scan_room.yaml").write_text(yaml.safe_dump(spec, sort_keys=False))
    return out / "scan_room.yaml"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", required=True, help="folder for scan_room.ply and scan_room.yaml")
    args = parser.parse_args(argv)
    if args.points < 1:
        parser.error("--points must be at least 1")
    print(f"written {write(args.points, args.seed, args.out)}")


if __name__ == "__main__":
    main()
