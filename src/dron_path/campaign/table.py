"""A campaign's tables with their spread: for each group, map and method, the median and range of
every figure over the replicates (the IQR too from 10 replicates), the thesis's figure beside it
with a mark saying whether it lies inside the replicates' range; every replicate in a CSV; coverage
against cycle with the replicates' band; the thesis's Figure 5.5 in its layout with the range, and
Figures 5.6-5.7 (the first poses) of each offline cell's replicate 0; and how close each group
comes to the thesis's figures, and per figure which group comes closest (a campaign of readings).

A cycle count a replicate never reached (its cap, or a stopped run) counts as infinitely many: the
median and range say "never" where it decides them, and a thesis figure "not reached in 500" lies
inside a range that reaches "never".
"""

import csv
import math
from pathlib import Path

import numpy as np

from dron_path.campaign import store
from dron_path.planning.experiment import THESIS_TABLES
from dron_path.plots import coverage_plot, levels_plot, pose_sequence_plot
from dron_path.world.maps import load_map, map_label

LEVEL_KEYS = ("cycles_to_25", "cycles_to_50", "cycles_to_75", "cycles_to_100")
FIGURES = (*LEVEL_KEYS, "coverage", "cycles", "path_m", "sim_seconds", "wall_seconds")
# a flown run's too: what the sonar saw from the ground truth, and the estimate's error at the cycles'
# ends and (continuous sensing) at the readings the map was marked from
FLOWN_FIGURES = ("coverage_truth", "estimate_error_p95_m", "reading_error_p95_m")
REPLICATE_COLUMNS = ("id", "group", "kind", "flight", "sonar", "map", "method", "replicate", "seed", "state",
                     "reason", "attempts", *FIGURES, "ended", *FLOWN_FIGURES, "reading", "commit", "config_hash",
                     "scipy", "numpy", "pybullet")
IQR_FROM = 10  # replicates


def replicate_rows(results, runs):
    """One row per run of ``runs`` (REPLICATE_COLUMNS), from its record (runs never started: state '')."""
    rows = []
    for run in runs:
        record = store.read(results, run.id) or {}
        figures, versions = record.get("figures") or {}, (record.get("provenance") or {}).get("versions", {})
        row = {"id": run.id, "group": run.group, "kind": run.kind, "flight": run.flight if run.kind == "offline" else "",
               "sonar": run.sonar if run.kind == "offline" else "", "map": run.map, "method": run.method,
               "replicate": run.replicate, "seed": run.seed, "state": record.get("state") or "",
               "reason": record.get("reason") or "", "attempts": len(record.get("attempts", [])),
               "commit": (record.get("provenance") or {}).get("commit", ""),
               "config_hash": (record.get("provenance") or {}).get("config_hash", ""),
               **{name: versions.get(name, "") for name in ("scipy", "numpy", "pybullet")}}
        for key in (*FIGURES, "ended", *FLOWN_FIGURES, "reading"):
            value = figures.get(key)
            row[key] = "" if value is None else value
        rows.append(row)
    return rows


def _values(rows, key):
    """The figure ``key`` of the done replicates; a cycle count not reached is +inf."""
    values = []
    for row in rows:
        value = row.get(key)
        if value in ("", None):
            if key in LEVEL_KEYS:
                values.append(math.inf)
            continue
        values.append(float(value))
    return np.array(values, dtype=float)


def quantile(values, q):
    """numpy's linear quantile of ``values``, where an infinite end of the interval gives inf rather
    than nan (numpy interpolates inf - inf)."""
    ordered = np.sort(np.asarray(values, dtype=float))
    position = (len(ordered) - 1) * q
    low, high = int(math.floor(position)), int(math.ceil(position))
    if low == high or not np.isfinite(ordered[high]):
        return float(ordered[low] if low == high else math.inf)
    return float(ordered[low] + (ordered[high] - ordered[low]) * (position - low))


def spread(values):
    """{n, median, low, high, iqr (None under IQR_FROM values)} of ``values`` (inf allowed)."""
    values = np.asarray(values, dtype=float)
    if len(values) == 0:
        return {"n": 0, "median": None, "low": None, "high": None, "iqr": None}
    q25, q75 = quantile(values, 0.25), quantile(values, 0.75)
    iqr = (q75 - q25 if np.isfinite(q75) else math.inf) if len(values) >= IQR_FROM else None
    return {"n": len(values), "median": quantile(values, 0.5), "low": float(values.min()),
            "high": float(values.max()), "iqr": iqr}


def thesis_figure(map_name, method, key):
    """The thesis's figure for ``key`` (cycles to a level) of map x method: a number, inf (not reached
    in its 500 cycles), or None when the thesis has no such cell."""
    if key not in LEVEL_KEYS or method not in THESIS_TABLES.get(map_name, {}):
        return None
    value = THESIS_TABLES[map_name][method][LEVEL_KEYS.index(key)]
    return math.inf if value is None else float(value)


def inside(figure, cell):
    return cell["n"] > 0 and cell["low"] <= figure <= cell["high"]


def aggregate(rows):
    """[{group, kind, map, method, n, figures: {key: spread}, thesis: {key: (figure, inside)}}] over
    the done replicates of ``rows``, in the order the cells first appear."""
    cells = {}
    for row in rows:
        cells.setdefault((row["group"], row["map"], row["method"]), []).append(row)
    table = []
    for (group, map_name, method), members in cells.items():
        done = [row for row in members if row["state"] == store.DONE]
        figures = {key: spread(_values(done, key)) for key in (*FIGURES, *FLOWN_FIGURES)}
        thesis = {}
        for key in LEVEL_KEYS:
            figure = thesis_figure(map_name, method, key)
            if figure is not None:
                thesis[key] = (figure, inside(figure, figures[key]))
        table.append({"group": group, "kind": members[0]["kind"], "map": map_name, "method": method,
                      "runs": len(members), "n": len(done), "figures": figures, "thesis": thesis})
    return table


def _number(value, digits=0):
    if value is None:
        return "-"
    if math.isinf(value):
        return "never"
    return f"{value:.{digits}f}" if digits else f"{value:.0f}" if abs(value - round(value)) < 1e-9 else f"{value:.1f}"


def cell_text(cell, digits=0, percent=False):
    """'median [low-high]' (and ', IQR x'), or '-' with no replicate."""
    if cell["n"] == 0:
        return "-"
    scale = 100.0 if percent else 1.0
    pick = {key: None if cell[key] is None else cell[key] * scale for key in ("median", "low", "high", "iqr")}
    text = _number(pick["median"], digits)
    low, high = _number(pick["low"], digits), _number(pick["high"], digits)
    if cell["n"] > 1 and low != high:
        text += f" [{low}-{high}]"
    if pick["iqr"] is not None:
        text += f", IQR {_number(pick['iqr'], digits)}"
    return text


def markdown(table):
    """The tables as Markdown: one per group and map, a row per method."""
    lines = []
    for group in dict.fromkeys(cell["group"] for cell in table):
        for map_name in dict.fromkeys(cell["map"] for cell in table if cell["group"] == group):
            cells = [cell for cell in table if cell["group"] == group and cell["map"] == map_name]
            flown = all(cell["kind"] == "flown" for cell in cells)
            lines += [f"### {group}: {map_name}", "",
                      "| method | replicates | to 25 % | to 50 % | to 75 % | to 100 % | thesis 25/50/75/100 | "
                      "coverage [%] | path [m] | simulated [s] |"
                      + (" from the ground truth [%] | estimate error p95 [m] | at the readings p95 [m] |" if flown else ""),
                      "|---|---|---|---|---|---|---|---|---|---|" + ("---|---|---|" if flown else "")]
            for cell in cells:
                figures = cell["figures"]
                thesis = "/".join(f"{_number(cell['thesis'][k][0])}{'' if cell['thesis'][k][1] else '*'}"
                                  for k in LEVEL_KEYS) if cell["thesis"] else "-"
                lines.append(f"| {cell['method']} | {cell['n']} of {cell['runs']} | "
                             + " | ".join(cell_text(figures[k]) for k in LEVEL_KEYS)
                             + f" | {thesis} | {cell_text(figures['coverage'], 1, percent=True)} | "
                             f"{cell_text(figures['path_m'])} | {cell_text(figures['sim_seconds'])} |"
                             + (f" {cell_text(figures['coverage_truth'], 1, percent=True)} | "
                                f"{cell_text(figures['estimate_error_p95_m'], 2)} | "
                                f"{cell_text(figures['reading_error_p95_m'], 2)} |" if flown else ""))
            lines.append("")
    lines.append("Cells: median [lowest-highest] over the replicates that ended, and the IQR from 10 of them; "
                 "\"never\": not reached in the run's cycles.  Thesis: its Tables 5.1-5.3; a * marks a figure "
                 "outside the replicates' range.")
    return "\n".join(lines) + "\n"


def distance(median, figure):
    """How far a median lies from the thesis's figure, as |log(median / figure)| (0: the figure; a
    cycle count never reached equals only another never, and is infinitely far from any number)."""
    if math.isinf(median) or math.isinf(figure):
        return 0.0 if math.isinf(median) and math.isinf(figure) else math.inf
    return abs(math.log(median / figure))


def _factor(value):
    return "never" if math.isinf(value) else f"{math.exp(value):.2f}x"


def thesis_comparison(table):
    """Markdown comparing each group with the thesis's Tables 5.1-5.3 (empty when no cell has a
    thesis figure): per group, the figures inside its replicates' range and how far its medians lie
    (a factor: 1.00x is the figure); with more than one group, per figure the group whose median
    lies closest and the groups whose range holds it."""
    cells = [cell for cell in table if cell["thesis"] and cell["n"]]
    if not cells:
        return ""
    groups = list(dict.fromkeys(cell["group"] for cell in cells))
    lines = ["### Against the thesis", "",
             "| group | thesis figures inside the range | median off by | largest off by |", "|---|---|---|---|"]
    for group in groups:
        pairs = [(cell["thesis"][key], cell["figures"][key]["median"]) for cell in cells if cell["group"] == group
                 for key in LEVEL_KEYS if key in cell["thesis"]]
        off = sorted(distance(median, figure) for (figure, _), median in pairs)
        held = sum(1 for (_, ok), _ in pairs if ok)
        lines.append(f"| {group} | {held} of {len(pairs)} | {_factor(float(np.median(off)))} | {_factor(off[-1])} |")
    lines += ["", "Off by: the factor between a cell's median and the thesis's figure (1.00x: equal; a "
              "figure or median never reached is off by \"never\" unless both are).", ""]
    if len(groups) > 1:
        lines += ["| map | method | to | thesis | closest median (group) | ranges holding it |", "|---|---|---|---|---|---|"]
        figures = dict.fromkeys((cell["map"], cell["method"], key) for cell in cells for key in cell["thesis"])
        for map_name, method, key in figures:
            here = [cell for cell in cells if (cell["map"], cell["method"]) == (map_name, method) and key in cell["thesis"]]
            figure = here[0]["thesis"][key][0]
            best = min(here, key=lambda cell: distance(cell["figures"][key]["median"], figure))
            holding = [cell["group"] for cell in here if cell["thesis"][key][1]]
            lines.append(f"| {map_name} | {method} | {key.rsplit('_', 1)[1]} % | {_number(figure)} | "
                         f"{_number(best['figures'][key]['median'])} ({best['group']}) | {', '.join(holding) or '-'} |")
        lines.append("")
    return "\n".join(lines)


def write_replicates(path, rows):
    with open(path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, REPLICATE_COLUMNS)
        writer.writeheader()
        writer.writerows(rows)


def _coverage_curve(results, run_id):
    path = store.run_folder(results, run_id) / "cycles.csv"
    try:
        with open(path, newline="") as stream:
            return [float(row["coverage"]) for row in csv.DictReader(stream)]
    except (OSError, KeyError, ValueError):
        return None


def plot_bands(results, rows, out):
    """coverage_<group>_<map>.png under ``out``: per method the median coverage against cycle and the
    replicates' band (a replicate that ended keeps its last coverage)."""
    written = []
    groups = {}
    for row in rows:
        if row["state"] == store.DONE:
            groups.setdefault((row["group"], row["map"]), {}).setdefault(row["method"], []).append(row["id"])
    for (group, map_name), methods in groups.items():
        curves, bands = [], []
        for method, ids in methods.items():
            runs = [curve for curve in (_coverage_curve(results, run_id) for run_id in ids) if curve]
            if not runs:
                continue
            length = max(len(curve) for curve in runs)
            padded = np.array([curve + [curve[-1]] * (length - len(curve)) for curve in runs])
            cycles = list(range(1, length + 1))
            curves.append((f"{method} ({len(runs)})", cycles, list(np.median(padded, axis=0)), "-"))
            bands.append((cycles, list(padded.min(axis=0)), list(padded.max(axis=0))))
        if curves:
            path = Path(out) / f"coverage_{group}_{map_label(map_name)}.png"  # a map file: its stem
            coverage_plot(path, curves, f"{group}: the {map_name} map, median and range", size=(7, 4.5), bands=bands)
            written.append(path)
    return written


def plot_figures(results, table, rows, out):
    """The thesis's Figure 5.5 layout per group and method (cycles to each share, a line per map:
    the median, the replicates' range as bars), and Figures 5.6-5.7 (the first poses from above) of
    each offline cell's replicate 0."""
    def finite(value):
        return None if value is None or math.isinf(value) else value

    for group in dict.fromkeys(cell["group"] for cell in table):
        for method in dict.fromkeys(cell["method"] for cell in table if cell["group"] == group):
            cells = [cell for cell in table if cell["group"] == group and cell["method"] == method and cell["n"]]
            if not cells:
                continue
            series = [(f"{cell['map']} ({cell['n']})", *([finite(cell["figures"][k][part]) for k in LEVEL_KEYS]
                                                         for part in ("median", "low", "high")))
                      for cell in cells]
            levels_plot(Path(out) / f"figure_5_5_{group}_{method.replace(':', '.')}.png", series,
                        f"{group}: {method}, cycles to each share of the map (median and range)")
    for row in rows:
        if row["kind"] != "offline" or row["state"] != store.DONE or int(row["replicate"]) != 0:
            continue
        try:
            with open(store.run_folder(results, row["id"]) / "cycles.csv", newline="") as stream:
                cycles = list(csv.DictReader(stream))[:8]
        except OSError:
            continue
        poses = [[float(c[k]) for k in ("x", "y", "z", "yaw")] for c in cycles]
        pose_sequence_plot(Path(out) / f"figure_5_6_{row['id']}.png", load_map(row["map"]).walls, poses,
                           [float(c["coverage"]) for c in cycles],
                           f"{row['method']}, {row['map']}: the first poses\n(thesis Figures 5.6-5.7)")


def write(results, runs):
    """replicates.csv, table.md and the plots under ``results``; returns the Markdown."""
    rows = replicate_rows(results, runs)
    write_replicates(Path(results) / "replicates.csv", rows)
    cells = aggregate(rows)
    comparison = thesis_comparison(cells)
    text = markdown(cells) + ("\n" + comparison if comparison else "")
    (Path(results) / "table.md").write_text(text)
    plot_bands(results, rows, results)
    plot_figures(results, cells, rows, results)
    return text
