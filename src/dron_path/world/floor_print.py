"""The floor codes of a map on paper, at their true size, and the plan to lay them out.

``rosrun dron_path print_markers --map <map> --out <dir>`` writes ``markers.pdf`` (each code at its
printed size with its payload and position under it; a code too large for the paper is split into
tiles, each labelled with its place) and ``plan.png`` / ``plan.pdf`` (a top view with the walls,
the obstacles and every code with its number, and a table of each code's offsets from its two
nearest walls, to measure on the floor).  Sizes in millimetres on paper, metres in the room.
"""

import argparse
import sys
from dataclasses import dataclass
from math import ceil
from pathlib import Path

import numpy as np

from dron_path.world.maps import MapFileError, default_map, load_map
from dron_path.world.qr_images import qr_modules

PAPER_MM = {"A4": (210.0, 297.0), "A3": (297.0, 420.0), "A2": (420.0, 594.0), "A1": (594.0, 841.0),
            "letter": (215.9, 279.4)}
MARGIN_MM = 12.0    # what a printer leaves blank on every side
CAPTION_MM = 14.0   # the text under a code (or a tile)
MM_PER_INCH = 25.4


@dataclass(frozen=True)
class Sheet:
    """One page: code ``index`` (0-based), the part of it ``window`` (x0, y0, x1, y1) in mm of the
    code's square (all of it when not tiled), tile ``tile`` of ``tiles`` (row, column)."""

    index: int
    window: tuple
    tile: tuple
    tiles: tuple


def printable(paper):
    """(width, height) [mm] a page leaves for a code, its caption below it."""
    width, height = PAPER_MM[paper]
    return width - 2 * MARGIN_MM, height - 2 * MARGIN_MM - CAPTION_MM


def smallest_paper(size_mm):
    """The smallest paper of PAPER_MM's A series a code of ``size_mm`` fits on whole, or None."""
    for paper in ("A4", "A3", "A2", "A1"):
        if min(printable(paper)) >= size_mm:
            return paper
    return None


def sheets(markers, paper):
    """The pages for ``markers`` on ``paper``: one per code when it fits, else a grid of tiles."""
    width, height = printable(paper)
    pages = []
    for index, marker in enumerate(markers):
        size = marker.size * 1000.0
        columns, rows = max(1, ceil(size / width - 1e-9)), max(1, ceil(size / height - 1e-9))
        for row in range(rows):
            for column in range(columns):
                x0, y0 = column * size / columns, row * size / rows
                pages.append(Sheet(index, (x0, y0, x0 + size / columns, y0 + size / rows), (row, column),
                                   (rows, columns)))
    return pages


def wall_offsets(position, walls):
    """The two nearest walls' indices and the code centre's distances to them [m] (perpendicular to
    each wall's line, which is what a tape measure squared against the wall gives)."""
    point = np.asarray(position[:2], float)
    distances = []
    for index, wall in enumerate(walls):
        direction = (wall.end - wall.start) / np.linalg.norm(wall.end - wall.start)
        along = np.clip(np.dot(point - wall.start, direction), 0.0, np.linalg.norm(wall.end - wall.start))
        distances.append((float(np.linalg.norm(point - (wall.start + along * direction))), index))
    distances.sort()
    return distances[:2]


def code_figure(marker, sheet, paper, number):
    """The matplotlib Figure of one page: the code's square (or its tile) at true size, its caption."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    page_w, page_h = PAPER_MM[paper]
    figure = Figure(figsize=(page_w / MM_PER_INCH, page_h / MM_PER_INCH))
    x0, y0, x1, y1 = sheet.window
    w, h = x1 - x0, y1 - y0
    top = page_h - MARGIN_MM
    axes = figure.add_axes([MARGIN_MM / page_w, (top - h) / page_h, w / page_w, h / page_h])
    size = marker.size * 1000.0
    modules = qr_modules(marker.payload)
    # image row 0 faces +y on the floor, as the simulator prints it: the page's top edge is +y
    axes.imshow(np.where(modules, 0, 255), cmap="gray", vmin=0, vmax=255, interpolation="nearest",
                extent=(0.0, size, size, 0.0))
    axes.set_xlim(x0, x1)
    axes.set_ylim(y1, y0)
    axes.set_axis_off()
    x, y, _ = marker.position
    caption = f"code {number}: {marker.payload}   centre at x {x:.2f} m, y {y:.2f} m, side {size:.0f} mm   (top edge: +y)"
    if sheet.tiles != (1, 1):
        caption += f"\ntile row {sheet.tile[0] + 1} of {sheet.tiles[0]}, column {sheet.tile[1] + 1} of {sheet.tiles[1]}: " \
                   "butt the tiles edge to edge, this page's window at the code's top left"
    figure.text(MARGIN_MM / page_w, (top - h - 4.0) / page_h, caption, fontsize=7, va="top")
    return figure


def plan_figure(coverage_map, markers):
    """The matplotlib Figure of the layout: walls, obstacles, the codes with their numbers, and the
    table of offsets from the two nearest walls."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure
    from matplotlib.patches import Polygon, Rectangle

    figure = Figure(figsize=(11.69, 8.27))  # A4 landscape
    plan = figure.add_axes([0.05, 0.08, 0.55, 0.84])
    outline = np.array([w.start for w in coverage_map.walls] + [coverage_map.walls[0].start])
    plan.plot(outline[:, 0], outline[:, 1], color="black", lw=1.5)
    for index, wall in enumerate(coverage_map.walls):
        middle = (wall.start + wall.end) / 2 + wall.normal[:2] * 0.15
        plan.text(*middle, f"W{index}", fontsize=6, color="tab:blue", ha="center", va="center")
    for obstacle in coverage_map.obstacles:
        plan.add_patch(Polygon(obstacle.footprint, closed=True, color="tab:brown", alpha=0.5))
    for number, marker in enumerate(markers, 1):
        x, y, _ = marker.position
        s = marker.size
        plan.add_patch(Rectangle((x - s / 2, y - s / 2), s, s, fill=False, lw=0.5))
        plan.text(x, y, str(number), fontsize=4, ha="center", va="center")
    plan.set_aspect("equal")
    plan.set(title=f"{coverage_map.name}: {len(markers)} floor codes, the printed page's top edge toward +y",
             xlabel="x [m]", ylabel="y [m]")
    table = figure.add_axes([0.63, 0.05, 0.35, 0.9])
    table.set_axis_off()
    lines = ["code  payload           offsets from the nearest walls"]
    for number, marker in enumerate(markers, 1):
        (d0, w0), (d1, w1) = wall_offsets(marker.position, coverage_map.walls)
        lines.append(f"{number:>4}  {marker.payload:<16}  W{w0} {d0:.3f} m, W{w1} {d1:.3f} m")
    rows_per_column = 95
    for column in range(ceil(len(lines) / rows_per_column)):
        chunk = lines[column * rows_per_column:(column + 1) * rows_per_column]
        table.text(column * 0.5, 1.0, "\n".join(chunk), family="monospace", fontsize=3.2, va="top",
                   transform=table.transAxes)
    return figure


def write(coverage_map, out, paper="A4"):
    """markers.pdf, plan.png and plan.pdf under ``out``; returns (pages, the smallest paper a code
    fits on whole or None)."""
    from matplotlib.backends.backend_pdf import PdfPages

    markers = list(coverage_map.qr_markers)
    if not markers:
        raise ValueError(f"map {coverage_map.name} has no floor codes to print")
    pages = sheets(markers, paper)
    with PdfPages(out / "markers.pdf") as pdf:
        for sheet in pages:
            pdf.savefig(code_figure(markers[sheet.index], sheet, paper, sheet.index + 1))
    plan = plan_figure(coverage_map, markers)
    plan.savefig(out / "plan.png", dpi=200)
    plan.savefig(out / "plan.pdf")
    return pages, smallest_paper(max(m.size for m in markers) * 1000.0)


MAIN_DOC = ("the map's floor codes at their true size (markers.pdf) and the plan to lay them out "
            "(plan.png, plan.pdf)")


def main(argv=None):
    parser = argparse.ArgumentParser(prog="print_markers", description=MAIN_DOC)
    parser.add_argument("--map", default=default_map(), help="a shipped map's name or a map file")
    parser.add_argument("--out", required=True, help="the folder for markers.pdf, plan.png and plan.pdf")
    parser.add_argument("--paper", default="A4", choices=sorted(PAPER_MM), help="the paper the printer takes")
    args = parser.parse_args(argv)
    try:
        room = load_map(args.map)
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        pages, whole = write(room, out, args.paper)
    except (MapFileError, ValueError, OSError) as error:
        sys.exit(f"print_markers: {error}")
    codes = len(room.qr_markers)
    tiles = len(pages) // codes
    print(f"print_markers: {codes} codes of map {room.name} on {len(pages)} {args.paper} pages in {out / 'markers.pdf'}")
    if tiles > 1:
        print(f"print_markers: a {room.qr_markers[0].size * 1000:.0f} mm code does not fit {args.paper}: "
              f"each is split into {tiles} tiles" + (f" (whole on {whole}: --paper {whole})" if whole else ""))
    print(f"print_markers: the layout in {out / 'plan.png'} and {out / 'plan.pdf'}")
