"""QR landmarks on the floor: their layout in a map file and their payload.

A code's payload is its own centre in ``world``, "x,y,z" in metres with two decimals (the thesis's
qr_code, §4.1.2).  Codes lie flat on the floor, aligned with ``world`` as the thesis lays them out: the top edge of
the printed image faces +y and its left edge -x, so the code's own axes are world's.  Drawing a
code (its module matrix) is ``dron_path.world.qr_images``'s job, so that reading a map needs no
QR library.
"""

from dataclasses import dataclass

import numpy as np

from dron_path.world.geometry import Surfaces
from dron_path.world.room import inside_room


@dataclass(frozen=True)
class QrMarker:
    """A square code of side ``size`` [m] centred at ``position`` (x, y, z) [m] in world."""

    position: tuple
    size: float

    @property
    def payload(self):
        return format_payload(self.position)


def format_payload(position):
    """The text a code at ``position`` carries: "x,y,z" [m]."""
    return ",".join(f"{value:.2f}" for value in position)


def parse_payload(text):
    """The (x, y, z) [m] a payload names; ValueError when it is not three finite numbers."""
    if isinstance(text, bytes):
        text = text.decode("utf-8", errors="replace")
    parts = text.strip().split(",")
    if len(parts) != 3:
        raise ValueError(f"QR payload {text!r} is not 'x,y,z'")
    try:
        values = tuple(float(part) for part in parts)
    except ValueError:
        raise ValueError(f"QR payload {text!r} is not three numbers") from None
    if not np.all(np.isfinite(values)):
        raise ValueError(f"QR payload {text!r} has non-finite values")
    return values


def marker_layout(spec, bounds, walls=(), obstacles=()):
    """The codes of a map file's ``qr_markers`` entry.

    ``spec`` is either a list of ``{position: [x, y] or [x, y, z], size: s}`` or a grid
    ``{size: s, grid: {spacing: d, margin: m}}`` filling ``bounds`` (4 x [min, max]) inside the
    room's walls, and clear of the obstacles (nothing lies under a pillar, and a table's top hides
    what is under it).  Raises ValueError on a malformed entry.
    """
    if spec is None or spec == []:
        return []
    if isinstance(spec, list):
        markers = []
        for index, entry in enumerate(spec):
            try:
                position = [float(value) for value in entry["position"]]
                size = float(entry["size"])
            except (KeyError, TypeError, ValueError):
                raise ValueError(f"qr_markers[{index}] needs position: [x, y(, z)] and size") from None
            if len(position) not in (2, 3) or not size > 0 or not np.all(np.isfinite(position)):
                raise ValueError(f"qr_markers[{index}]: bad position {position} or size {size}")
            markers.append(QrMarker(tuple(position + [0.0] * (3 - len(position))), size))
        return markers
    if not isinstance(spec, dict) or "grid" not in spec:
        raise ValueError("qr_markers must be a list of markers or {size, grid: {spacing, margin}}")
    try:
        size = float(spec["size"])
        spacing = float(spec["grid"]["spacing"])
        margin = float(spec["grid"].get("margin", spacing / 2))
    except (KeyError, TypeError, ValueError, AttributeError):
        raise ValueError("qr_markers grid needs size, grid.spacing and optionally grid.margin") from None
    if not (size > 0 and spacing >= size and margin >= size / 2):
        raise ValueError(f"qr_markers grid: need size > 0, spacing >= size, margin >= size/2 "
                         f"(size {size}, spacing {spacing}, margin {margin})")
    xs = np.arange(bounds[0][0] + margin, bounds[0][1] - margin + 1e-9, spacing)
    ys = np.arange(bounds[1][0] + margin, bounds[1][1] - margin + 1e-9, spacing)
    centres = np.array([(x, y) for y in ys for x in xs]).reshape(-1, 2)
    if len(centres):
        # the whole code must lie in the room: test its four corners
        half = size / 2 * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])
        centres = centres[np.all([inside_room(centres + corner, walls) for corner in half], axis=0)]
    if len(centres) and len(obstacles):  # the code's circumscribed circle clear of every obstacle
        floor = np.column_stack([centres, np.zeros(len(centres))])
        centres = centres[Surfaces([], 1.0, obstacles).clear_of_obstacles(floor, size / np.sqrt(2))]
    return [QrMarker((round(float(x), 6), round(float(y), 6), 0.0), size) for x, y in centres]
