"""The thesis's Tables 5.1-5.3 for flown missions: any set of mission records, side by side with the
offline experiment and the thesis's own figures.

One table per map, a column per run: each flown run (its folder's summary.csv and cycles.csv), the
offline experiment's figures for the same method (``make bench``'s summary.csv, and any other run of
python -m dron_path.bench.coverage: with the occluded sonar, the flown cycle flown ideally) and the
thesis's.
Rows: cycles to 25/50/75/100 % of the points, how the run ended and the coverage it reached (and
what the sonar saw from the ground truth's poses, simulated), the path, simulated and wall time,
the real-time factor, failed goals and the estimate's error.  A run that did not reach 100 % shows
the coverage it reached, marked.  Runs of one map whose settings
(mission.log.SETTINGS: sonar model, target, margins, drone, commit) differ are footnoted, and so is
an offline figure computed with another sonar model than the flown runs'.
"""

import argparse
import csv
import sys
from dataclasses import dataclass, field
from pathlib import Path

from dron_path.mission.log import LEVELS, SETTINGS
from dron_path.planning.experiment import TABLE_NUMBERS, THESIS_CAP, THESIS_TABLES
from dron_path.plots import coverage_plot

MAP_ORDER = ("square", "L", "H")  # the thesis's tables first, then any other map by name
LEVEL_KEYS = [f"cycles_to_{int(level * 100)}" for level in LEVELS]
REQUIRED = ["map", "method", "cycles", "coverage", *LEVEL_KEYS]
# what an offline column has of the rows (path and simulated time: the ideal flight's, when flown)
OFFLINE_KEYS = {"cycles", "coverage", "path_m", "sim_seconds", *LEVEL_KEYS}
ROWS = (  # (label, summary key, format); a missing figure is shown as a dash
    *((f"cycles to {int(level * 100)} %", key, "{:.0f}") for level, key in zip(LEVELS, LEVEL_KEYS)),
    ("ended", "ended", "{}"),
    ("coverage reached [%]", "coverage", "percent"),
    ("seen from the ground truth [%]", "coverage_truth", "percent"),
    ("cycles flown", "cycles", "{:.0f}"),
    ("path [m]", "path_m", "{:.0f}"),
    ("simulated time [s]", "sim_seconds", "{:.0f}"),
    ("wall time [s]", "wall_seconds", "{:.0f}"),
    ("real-time factor", "real_time_factor", "{:.2f}"),
    ("failed goals", "failed_goals", "{:.0f}"),
    ("estimate error median [m]", "estimate_error_median_m", "{:.3f}"),
    ("estimate error 95 % [m]", "estimate_error_p95_m", "{:.3f}"),
    ("estimate error max [m]", "estimate_error_max_m", "{:.3f}"),
)


class TableInputError(ValueError):
    """A mission folder or an offline summary that cannot be tabulated; the message names the path."""


@dataclass
class Column:
    """One column of a table: a flown run, an offline figure or the thesis's."""

    kind: str          # flown, offline, thesis
    method: str
    label: str
    figures: dict      # summary keys -> values (strings as read, numbers for the thesis)
    coverage: list = field(default_factory=list)  # per cycle, for the plot
    source: str = ""   # the folder or file it came from


def _number(value):
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def read_run(folder):
    """The flown Column of a mission ``folder`` (summary.csv, and cycles.csv for the plot);
    TableInputError naming the file and the fault when it cannot be read."""
    folder = Path(folder)
    summary = folder / "summary.csv"
    try:
        with open(summary, newline="") as stream:
            rows = list(csv.DictReader(stream))
    except FileNotFoundError:
        raise TableInputError(f"{folder}: no summary.csv (not a mission folder, or the mission never ran a cycle)") \
            from None
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise TableInputError(f"{summary}: cannot be read ({error})") from None
    if len(rows) != 1:
        raise TableInputError(f"{summary}: a mission's summary has one row of figures, this one has {len(rows)}")
    figures = rows[0]
    missing = [key for key in REQUIRED if key not in figures]
    if missing:
        raise TableInputError(f"{summary}: not a mission's summary (no {', '.join(missing)})")
    for key in ("cycles", "coverage"):
        if _number(figures[key]) is None:
            raise TableInputError(f"{summary}: {key} is {figures[key]!r}, not a number")
    coverage = []
    cycles = folder / "cycles.csv"
    if cycles.exists():
        try:
            with open(cycles, newline="") as stream:
                coverage = [float(row["coverage"]) for row in csv.DictReader(stream)]
        except (OSError, UnicodeDecodeError, csv.Error, KeyError, TypeError, ValueError) as error:
            raise TableInputError(f"{cycles}: cannot be read ({error!r})") from None
    done = _number(figures.get("cycles_to_100")) is not None
    label = f"{figures['method']} flown ({folder.name})" + ("" if done else " *")
    return Column("flown", figures["method"], label, figures, coverage, str(folder))


def read_offline(path):
    """{(map, method): Column} of ``make bench``'s summary.csv (and its cycles.csv beside it);
    TableInputError when it cannot be read."""
    path = Path(path)
    try:
        with open(path, newline="") as stream:
            rows = list(csv.DictReader(stream))
    except (OSError, UnicodeDecodeError, csv.Error) as error:
        raise TableInputError(f"{path}: cannot be read ({error})") from None
    if rows and any(key not in rows[0] for key in ("map", "method", *LEVEL_KEYS)):
        raise TableInputError(f"{path}: not the offline experiment's summary (python -m dron_path.bench.coverage)")
    curves = {}
    cycles = path.parent / "cycles.csv"
    if cycles.exists():
        try:
            with open(cycles, newline="") as stream:
                for row in csv.DictReader(stream):
                    curves.setdefault((row["map"], row["method"]), []).append(float(row["coverage"]))
        except (OSError, UnicodeDecodeError, csv.Error, KeyError, TypeError, ValueError) as error:
            raise TableInputError(f"{cycles}: cannot be read ({error!r})") from None
    return {(row["map"], row["method"]): Column("offline", row["method"], _offline_label(row), row,
                                                 curves.get((row["map"], row["method"]), []), str(path))
            for row in rows}


def _offline_label(row):
    """An offline column's label ("Powell offline"), qualified by what is not the thesis's loop: the
    occluded sonar, the ideal flight, continuous sensing."""
    qualifiers = (["occluded"] if row.get("sonar") == "occluded" else []) \
        + (["ideal flight"] if row.get("flight") == "ideal" else []) \
        + (["continuous sensing"] if row.get("sensing") == "continuous" else [])
    return f"{row['method']} offline" + "".join(f", {q}" for q in qualifiers)


def is_offline_summary(path):
    """Whether ``path`` is the offline experiment's summary.csv (it has the thesis's columns)."""
    try:
        with open(path, newline="") as stream:
            return "thesis_cycles_to_25" in next(csv.reader(stream), [])
    except (OSError, UnicodeDecodeError, csv.Error):
        return False


def _thesis(map_name, method):
    figures = THESIS_TABLES.get(map_name, {}).get(method)
    if figures is None:
        return None
    return Column("thesis", method, f"{method} thesis", dict(zip(LEVEL_KEYS, figures)), source="the thesis")


@dataclass
class MapTable:
    """The table of one map: its columns in order and its footnotes."""

    map_name: str
    columns: list
    notes: list

    @property
    def title(self):
        number = TABLE_NUMBERS.get(self.map_name)
        return f"Table {number}, {self.map_name} map" if number else f"The {self.map_name} map"

    def cell(self, column, key, style):
        if column.kind == "offline" and key not in OFFLINE_KEYS:
            return "-"  # the bench's wall_seconds is its computing time, not a flight's
        value = column.figures.get(key)
        if column.kind == "thesis" and key in LEVEL_KEYS and value is None:
            return f">{THESIS_CAP}"  # not reached when the thesis's runs stopped
        if key == "cycles_to_100" and column.kind == "flown" and _number(value) is None:
            coverage = _number(column.figures.get("coverage"))
            return "-" if coverage is None else f"not reached ({100 * coverage:.1f} %) *"
        if value in (None, "", "None"):
            return "-"
        if style == "{}":
            return str(value)
        number = _number(value)
        if number is None:
            return str(value)
        return f"{100 * number:.1f}" if style == "percent" else style.format(number)

    def rows(self):
        """[label, cell, ...] per row of ROWS, without the rows that no column has."""
        out = []
        for label, key, style in ROWS:
            cells = [self.cell(column, key, style) for column in self.columns]
            if any(cell != "-" for cell in cells):
                out.append([label, *cells])
        return out


def build_tables(runs, offline=()):
    """MapTables of the flown ``runs`` (Columns) with, per method flown, its Column of each
    ``offline`` summary (read_offline's {(map, method): Column}, in the order given) and the thesis's."""
    by_map = {}
    for run in runs:
        by_map.setdefault(run.figures["map"], []).append(run)
    order = [m for m in MAP_ORDER if m in by_map] + sorted(m for m in by_map if m not in MAP_ORDER)
    tables = []
    for map_name in order:
        flown = sorted(by_map[map_name], key=lambda run: (run.method, run.source))
        columns, notes = [], []
        for method in dict.fromkeys(run.method for run in flown):
            columns += [run for run in flown if run.method == method]
            for extra in (*(summary.get((map_name, method)) for summary in offline), _thesis(map_name, method)):
                if extra is not None:
                    columns.append(extra)
        notes += _setting_notes(flown)
        sonars = {run.figures.get("sonar") for run in flown} - {None, ""}
        others = {}  # a model not recorded on either side is not guessed at
        for column in columns:
            offline_sonar = column.figures.get("sonar")
            if column.kind == "offline" and sonars and offline_sonar and offline_sonar not in sonars:
                others.setdefault(offline_sonar, []).append(column.label)
        for offline_sonar, labels in others.items():
            notes.append(f"sonar model {offline_sonar} (flown: {', '.join(sorted(sonars))}): {', '.join(labels)}; "
                         "the thesis's figures are of the thesis's model, which sees through walls")
        if any(column.kind == "flown" and _number(column.figures.get("cycles_to_100")) is None for column in columns):
            notes.append("*: the run stopped before it saw every point; the coverage it reached is shown")
        tables.append(MapTable(map_name, columns, notes))
    return tables


def _setting_notes(runs):
    """A note per setting on which the flown runs of one map differ (or that some did not record)."""
    notes = []
    for key in SETTINGS:
        values = {run.label: run.figures.get(key) or "not recorded" for run in runs}
        if len(set(values.values())) > 1:
            notes.append(f"the runs differ in {key}: " + "; ".join(f"{label}: {value}" for label, value in values.items()))
    return notes


def markdown(tables):
    """The tables as Markdown, each under its title, with its footnotes."""
    lines = []
    for table in tables:
        lines += [f"### {table.title}", "", "| | " + " | ".join(c.label for c in table.columns) + " |",
                  "|---" * (len(table.columns) + 1) + "|"]
        lines += ["| " + " | ".join(row) + " |" for row in table.rows()]
        lines += [""] + [f"- {note}" for note in table.notes] + ([""] if table.notes else [])
    return "\n".join(lines).rstrip() + "\n"


def text(tables):
    """The tables as aligned plain text for the console."""
    blocks = []
    for table in tables:
        rows = [["", *(c.label for c in table.columns)]] + table.rows()
        widths = [max(len(row[i]) for row in rows) for i in range(len(rows[0]))]
        body = ["  ".join(cell.ljust(width) for cell, width in zip(row, widths)).rstrip() for row in rows]
        blocks.append("\n".join([table.title, *body, *(f"  {note}" for note in table.notes)]))
    return "\n\n".join(blocks) + "\n"


def write_csv(tables, path):
    """One CSV: a row per (map, column, figure)."""
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["map", "column", "kind", "method", "source", "figure", "value"])
        for table in tables:
            for column in table.columns:
                for label, key, style in ROWS:
                    value = table.cell(column, key, style)
                    if value != "-":
                        writer.writerow([table.map_name, column.label, column.kind, column.method, column.source,
                                         label, value])


def plot(table, path):
    """Coverage against cycle, every flown run of the map solid and the offline runs dashed (the
    thesis's Figure 5.5, flown)."""
    coverage_plot(path, [(column.label, range(1, len(column.coverage) + 1), column.coverage,
                          "-" if column.kind == "flown" else "--") for column in table.columns if column.coverage],
                  f"{table.title}: points seen per cycle", size=(7, 4.5))


MAIN_DOC = "the thesis's Tables 5.1-5.3 of flown missions, their folders found under the paths given"


def mission_folders(paths, problems):
    """The mission folders named or held one level down, and the offline summaries found on the way."""
    folders, offline = [], []
    for path in map(Path, paths):
        if not path.is_dir():
            problems.append(f"{path}: no such folder")
            continue
        held = [path] if (path / "summary.csv").exists() else \
            sorted(p for p in path.iterdir() if p.is_dir() and (p / "summary.csv").exists())
        if not held:
            problems.append(f"{path}: no summary.csv in it nor in its sub-folders")
        for folder in held:
            summary = folder / "summary.csv"
            if is_offline_summary(summary):
                offline.append(summary)
            else:
                folders.append(folder)
    return folders, offline


def main(argv=None):
    parser = argparse.ArgumentParser(prog="mission_table", description=MAIN_DOC)
    parser.add_argument("folders", nargs="+", help="mission results folders, or folders holding them")
    parser.add_argument("--offline", nargs="+", default=[],
                        help="offline experiments' summary.csv files (make bench, python -m dron_path.bench.coverage), "
                             "a column each; default: those found among the folders")
    parser.add_argument("--out", default="results/table", help="where tables.md, tables.csv and the PNGs go")
    args = parser.parse_args(argv)
    problems = []
    folders, found = mission_folders(args.folders, problems)
    runs = []
    for folder in folders:
        try:
            runs.append(read_run(folder))
        except TableInputError as error:
            problems.append(str(error))
    offline = []
    for path in args.offline or found:
        try:
            offline.append(read_offline(path))
        except TableInputError as error:
            problems.append(str(error))
    for problem in problems:
        print(f"mission_table: {problem}", file=sys.stderr)
    if not runs:
        print("mission_table: no mission to tabulate", file=sys.stderr)
        return 2
    tables = build_tables(runs, offline)
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
        (out / "tables.md").write_text(markdown(tables))
        write_csv(tables, out / "tables.csv")
        pictures = []
        for table in tables:
            pictures.append(out / f"coverage_{table.map_name}.png")
            plot(table, pictures[-1])
    except OSError as error:
        print(f"mission_table: cannot write under {out}: {error}", file=sys.stderr)
        return 1
    print(text(tables))
    print(f"mission_table: {len(runs)} runs in {len(tables)} tables; {out / 'tables.md'}, {out / 'tables.csv'}, "
          + ", ".join(str(p) for p in pictures))
    return 0
