"""``python -m dron_path.campaign.density <results>``: §6.2's density experiment from its campaign
(campaigns/density.yaml): cycles to 100 % against the map's points, one line per scipy method, a
run that never saw everything in the 500-cycle cap drawn at the cap with an open marker;
``density.png`` in the results folder, and the table printed (docs/reproduction.md)."""

import csv
import statistics
import sys
from collections import defaultdict
from pathlib import Path

from dron_path.world.maps import load_map

CAP = 500


def read(results):
    """{(group, method): [(cycles to 100 % or None, coverage)]} and {group: (map, points)} of the
    done runs in ``results``/replicates.csv."""
    runs, maps = defaultdict(list), {}
    with open(Path(results) / "replicates.csv", newline="") as stream:
        for row in csv.DictReader(stream):
            if row["state"] != "done":
                continue
            reached = int(row["cycles_to_100"]) if row["cycles_to_100"] not in ("", "None") else None
            runs[(row["group"], row["method"])].append((reached, float(row["coverage"])))
            maps.setdefault(row["group"], row["map"])
    return runs, {group: (name, len(load_map(name))) for group, name in maps.items()}


def cell(runs):
    """A table cell: the median and range of the cycles to 100 %, or the coverages reached."""
    reached = [c for c, _ in runs if c is not None]
    if runs and len(reached) == len(runs):
        return str(reached[0]) if len(runs) == 1 else f"{statistics.median(reached):g} [{min(reached)}-{max(reached)}]"
    never = ", ".join(f"{100 * coverage:.1f} %" for c, coverage in runs if c is None)
    return "-" if not runs else f"never ({never})" + (f", {len(reached)} of {len(runs)} reached" if reached else "")


def plot(runs, maps, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    groups = sorted((g for g in maps if not g.startswith("scipy-step")), key=lambda g: maps[g][1])
    figure, axes = plt.subplots(figsize=(8, 5))
    colours = plt.get_cmap("tab20").colors
    for number, method in enumerate(sorted({m for _, m in runs})):
        xs, ys, nevers = [], [], []
        for group in groups:
            found = runs.get((group, method))
            if not found:
                continue
            reached = [c if c is not None else CAP for c, _ in found]
            (nevers if any(c is None for c, _ in found) else xs).append(maps[group][1])
            ys.append(statistics.median(reached))
        if not ys:
            continue
        points = [maps[g][1] for g in groups if (g, method) in runs]
        # the derivative-free methods solid, the derivative-based dashed (never: drawn at the cap)
        line, = axes.plot(points, ys, "-" if method in ("Powell", "COBYLA", "Nelder-Mead") else "--", label=method,
                          color=colours[2 * number % 20 + number // 10])
        done = [(x, y) for x, y in zip(points, ys) if x not in nevers]
        if done:
            axes.plot(*zip(*done), "o", color=line.get_color())
        cap = [(x, y) for x, y in zip(points, ys) if x in nevers]
        if cap:
            axes.plot(*zip(*cap), "o", mfc="none", color=line.get_color())
    axes.set_xscale("log")
    axes.set_xlabel("points of the square map")
    axes.set_ylabel("cycles to 100 % (median; open: not reached, at the cap)")
    axes.set_title("§6.2: every scipy method against the map's density")
    axes.legend(fontsize=7, ncol=2)
    figure.tight_layout()
    figure.savefig(path, dpi=100)
    plt.close(figure)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    results = Path(argv[0] if argv else "results/campaigns/density")
    runs, maps = read(results)
    groups = sorted(maps, key=lambda g: (maps[g][1], g))
    methods = sorted({m for _, m in runs}, key=lambda m: min(i for i, (g, mm) in enumerate(runs) if mm == m))
    print("| method | " + " | ".join(f"{g} ({maps[g][1]:,} points)" for g in groups) + " |")
    print("|---|" + "---|" * len(groups))
    for method in methods:
        print(f"| {method} | " + " | ".join(cell(runs.get((g, method), [])) for g in groups) + " |")
    plot(runs, maps, results / "density.png")
    print(f"\n{results / 'density.png'}")


if __name__ == "__main__":
    main()
