"""mission_table over hand-written mission records: the thesis's layout, unfinished runs marked,
mismatched settings footnoted, and every unreadable folder or file reported by its path, never a
traceback (the tables of flown missions themselves: test_mission.py)."""
import csv
import subprocess
import sys
from pathlib import Path

import pytest

from dron_path.mission.log import SETTINGS
from dron_path.mission.table import TableInputError, build_tables, markdown, read_offline, read_run

SCRIPT = Path(__file__).resolve().parents[1] / "scripts" / "mission_table"
SETTINGS_OF = {"sonar": "occluded", "target": "1.0", "wall_clearance": "0.3", "min_height": "0.5",
               "drone": "simulated", "commit": "abc123", "reading": "ours", "scipy": "1.10.1",
               "sensing": "at_pose"}


def write_run(folder, method="Powell", map_name="square", coverages=(0.3, 0.6, 0.8, 1.0), **settings):
    """A mission folder as the optimizer writes it: summary.csv and cycles.csv."""
    folder.mkdir(parents=True)
    reached = [next((i + 1 for i, c in enumerate(coverages) if c >= level), None) for level in (0.25, 0.5, 0.75, 1.0)]
    summary = {"map": map_name, "method": method, "ended": "done" if coverages[-1] >= 1 else "stopped",
               "cycles": len(coverages), "coverage": coverages[-1], "sim_seconds": 40.0, "wall_seconds": 20.0,
               "real_time_factor": 2.0, "path_m": 12.5, "failed_goals": 1, "estimate_error_median_m": 0.05,
               **{f"cycles_to_{p}": r for p, r in zip((25, 50, 75, 100), reached)}, **{**SETTINGS_OF, **settings}}
    with open(folder / "summary.csv", "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(list(summary))
        writer.writerow(list(summary.values()))
    with open(folder / "cycles.csv", "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["cycle", "coverage"])
        writer.writerows(enumerate(coverages, start=1))
    return folder


def write_offline(folder, sonar="thesis", flight="none", cycles=156, sensing="at_pose", sim_seconds=""):
    folder.mkdir(parents=True)
    with open(folder / "summary.csv", "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["map", "method", "sonar", "flight", "sensing", "cycles", "coverage", "wall_seconds",
                         "sim_seconds", "cycles_to_25", "cycles_to_50", "cycles_to_75", "cycles_to_100",
                         "thesis_cycles_to_25"])
        writer.writerow(["square", "Powell", sonar, flight, sensing, cycles, 1.0, 8.6, sim_seconds, 8, 16, 29, cycles, 8])
    return folder / "summary.csv"


def test_a_table_per_map_with_flown_offline_and_thesis_columns(tmp_path):
    runs = [read_run(write_run(tmp_path / "a")), read_run(write_run(tmp_path / "b", method="COBYLA")),
            read_run(write_run(tmp_path / "c", map_name="H", coverages=(0.3, 0.4)))]
    offline = read_offline(write_offline(tmp_path / "bench"))
    square, h = build_tables(runs, [offline])
    assert square.title == "Table 5.1, square map" and h.title == "Table 5.3, H map"
    assert [c.label for c in square.columns] == ["COBYLA flown (b)", "COBYLA thesis", "Powell flown (a)",
                                                 "Powell offline", "Powell thesis"]
    rows = {row[0]: row[1:] for row in square.rows()}
    assert rows["cycles to 100 %"] == ["4", "192", "4", "156", "169"]
    assert rows["path [m]"] == ["12", "-", "12", "-", "-"]
    assert rows["cycles flown"] == ["4", "-", "4", "156", "-"] and rows["wall time [s]"][3] == "-"
    # the offline figure is of the thesis's sonar model, the flown runs' of the occluded one
    assert any("sonar model thesis (flown: occluded): Powell offline;" in note for note in square.notes)
    h_rows = {row[0]: row[1:] for row in h.rows()}
    ideal = read_offline(write_offline(tmp_path / "ideal", sonar="occluded", flight="ideal", cycles=140))
    square, _ = build_tables(runs, [offline, ideal])
    assert [c.label for c in square.columns][3:5] == ["Powell offline", "Powell offline, occluded, ideal flight"]
    assert {row[0]: row[1:] for row in square.rows()}["cycles to 100 %"][3:5] == ["156", "140"]
    assert h_rows["cycles to 100 %"][0] == "not reached (40.0 %) *" and h.columns[0].label.endswith(" *")
    assert any(note.startswith("*: the run stopped") for note in h.notes)


def test_an_ideal_flight_with_continuous_sensing_is_named_and_shows_its_simulated_time(tmp_path):
    run = read_run(write_run(tmp_path / "a"))
    swept = read_offline(write_offline(tmp_path / "swept", sonar="occluded", flight="ideal", cycles=80,
                                       sensing="continuous", sim_seconds=353.6))
    (square,) = build_tables([run], [swept])
    labels = [c.label for c in square.columns]
    assert "Powell offline, occluded, ideal flight, continuous sensing" in labels
    column = labels.index("Powell offline, occluded, ideal flight, continuous sensing")
    assert {row[0]: row[1:] for row in square.rows()}["simulated time [s]"][column] == "354"


def test_a_level_the_thesis_never_reached_is_shown_as_beyond_its_cap(tmp_path):
    (table,) = build_tables([read_run(write_run(tmp_path / "a", method="Nelder-Mead", map_name="H"))])
    rows = {row[0]: row[1:] for row in table.rows()}
    assert [c.label for c in table.columns][1] == "Nelder-Mead thesis"
    assert rows["cycles to 75 %"][1] == "112" and rows["cycles to 100 %"][1] == ">500"


@pytest.mark.parametrize("key", SETTINGS)
def test_runs_whose_settings_differ_are_footnoted(tmp_path, key):
    runs = [read_run(write_run(tmp_path / "a")), read_run(write_run(tmp_path / "b", **{key: "other"}))]
    (table,) = build_tables(runs)
    assert [note for note in table.notes if note.startswith(f"the runs differ in {key}: ")], table.notes
    assert f"Powell flown (a): {SETTINGS_OF[key]}; Powell flown (b): other" in markdown([table])


def test_a_run_that_recorded_no_settings_is_footnoted(tmp_path):
    old = write_run(tmp_path / "old")
    rows = list(csv.reader(open(old / "summary.csv")))
    keep = [i for i, key in enumerate(rows[0]) if key not in SETTINGS]
    with open(old / "summary.csv", "w", newline="") as stream:
        csv.writer(stream).writerows([[row[i] for i in keep] for row in rows])
    (table,) = build_tables([read_run(old), read_run(write_run(tmp_path / "new"))])
    assert any("Powell flown (old): not recorded" in note for note in table.notes)


@pytest.mark.parametrize("content, complaint", [
    (None, "no summary.csv"),
    ("", "has one row of figures, this one has 0"),
    ("map,method\nsquare,Powell\n", "not a mission's summary (no cycles, coverage"),
    ("map,method,cycles,coverage,cycles_to_25,cycles_to_50,cycles_to_75,cycles_to_100\nsquare,Powell,x,1,1,2,3,4\n",
     "cycles is 'x', not a number"),
    (b"\xff\xfe\x00garbage", "cannot be read"),
])
def test_a_missing_or_broken_summary_is_reported_by_path(tmp_path, content, complaint):
    folder = tmp_path / "broken"
    folder.mkdir()
    if isinstance(content, bytes):
        (folder / "summary.csv").write_bytes(content)
    elif content is not None:
        (folder / "summary.csv").write_text(content)
    with pytest.raises(TableInputError, match=str(folder)) as raised:
        read_run(folder)
    assert complaint in str(raised.value)


def test_the_command_tabulates_what_it_can_and_names_what_it_cannot(tmp_path):
    results = tmp_path / "results"
    write_run(results / "20261215-010101")
    write_run(results / "20261215-020202", method="setcover", map_name="office", coverages=(0.5, 0.98))
    write_offline(results / "bench")
    write_offline(results / "bench_occluded", sonar="occluded")
    (results / "20261215-030303").mkdir()
    (results / "20261215-030303" / "summary.csv").write_text("map,method\n")
    (results / "empty").mkdir()
    out = tmp_path / "table"
    done = subprocess.run([sys.executable, str(SCRIPT), str(results), str(results / "empty"), str(tmp_path / "nowhere"),
                           "--out", str(out)], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    assert f"{results / '20261215-030303' / 'summary.csv'}: a mission's summary has one row" in done.stderr
    assert f"{results / 'empty'}: no summary.csv in it nor in its sub-folders" in done.stderr
    assert f"{tmp_path / 'nowhere'}: no such folder" in done.stderr
    tables = (out / "tables.md").read_text()
    assert "(20261215-010101)" in tables and "(20261215-020202) *" in tables and "Powell offline |" in tables
    assert "Powell offline, occluded |" in tables  # every offline summary found is a column
    assert (out / "coverage_square.png").stat().st_size > 0 and (out / "coverage_office.png").stat().st_size > 0
    assert "Table 5.1, square map" in done.stdout


def test_the_command_says_when_there_is_nothing_to_tabulate(tmp_path):
    done = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path), "--out", str(tmp_path / "t")],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2 and "no mission to tabulate" in done.stderr and "Traceback" not in done.stderr
