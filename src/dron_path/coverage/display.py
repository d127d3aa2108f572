"""What rviz draws of a map: per-point colours and the walls' outline."""

import numpy as np


def seen_colours(seen, seen_rgb=(0x2c, 0xa0, 0x2c), unseen_rgb=(0xd6, 0x27, 0x28)):
    """PCL-style packed float32 'rgb' per point: green where seen, red where not (rviz RGB8)."""
    packed = np.where(seen, (seen_rgb[0] << 16) | (seen_rgb[1] << 8) | seen_rgb[2],
                      (unseen_rgb[0] << 16) | (unseen_rgb[1] << 8) | unseen_rgb[2]).astype(np.uint32)
    return packed.view(np.float32)


def wall_outline(walls, height):
    """Segment end points (2 M, 3) outlining each wall: its bottom and top edges and its start post."""
    segments = []
    for wall in walls:
        (x0, y0), (x1, y1) = wall.start, wall.end
        segments += [(x0, y0, 0.0), (x1, y1, 0.0), (x0, y0, height), (x1, y1, height),
                     (x0, y0, 0.0), (x0, y0, height)]
    return np.array(segments, dtype=float).reshape(-1, 3)


def wall_faces(walls, height):
    """Triangles (6 M, 3) filling each wall's rectangle from the floor to ``height`` (an obstacle's
    faces in rviz)."""
    triangles = []
    for wall in walls:
        (x0, y0), (x1, y1) = wall.start, wall.end
        a, b, c, d = (x0, y0, 0.0), (x1, y1, 0.0), (x1, y1, height), (x0, y0, height)
        triangles += [a, b, c, a, c, d]
    return np.array(triangles, dtype=float).reshape(-1, 3)
