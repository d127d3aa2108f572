"""The coverage bench end to end on a short run: table, CSVs and PNGs."""
import csv

import pytest
import yaml

from dron_path.bench import coverage as bench_coverage
from dron_path.planning.experiment import load_config


def test_bench_prints_the_table_and_writes_its_files(tmp_path, capsys):
    config = load_config()
    config["optimizer"].update(max_cycles=12, target=0.25)
    config_path = tmp_path / "coverage.yaml"
    config_path.write_text(yaml.safe_dump(config))
    out = tmp_path / "out"
    bench_coverage.main(["--maps", "square", "--methods", "Powell", "COBYLA", "--config", str(config_path),
                         "--out", str(out), "--jobs", "1"])
    printed = capsys.readouterr().out
    assert "Table 5.1 - square map (10000 points)" in printed
    assert "8 (8)" in printed  # Powell reaches 25 % in 8 cycles, as the thesis's Table 5.1
    with open(out / "summary.csv") as stream:
        rows = list(csv.DictReader(stream))
    assert [r["method"] for r in rows] == ["Powell", "COBYLA"]
    assert rows[0]["cycles_to_25"] == "8" and rows[0]["thesis_cycles_to_100"] == "169"
    with open(out / "cycles.csv") as stream:
        cycles = list(csv.DictReader(stream))
    assert cycles[0]["start_kind"] == "cardinal" and float(cycles[-1]["coverage"]) >= 0.25
    for name in ("coverage_square_Powell.png", "coverage_square_COBYLA.png", "figure_5_5_Powell.png",
                 "figure_5_5_Powell_levels.png", "figure_5_6_square_Powell.png"):
        assert (out / name).stat().st_size > 1000
    assert rows[0]["reading"] == "ours" and rows[0]["scipy"]


def test_bench_takes_a_reading(tmp_path, capsys):
    config = load_config()
    config["optimizer"].update(max_cycles=1, maxiter=200)
    config_path = tmp_path / "coverage.yaml"
    config_path.write_text(yaml.safe_dump(config))
    bench_coverage.main(["--maps", "square", "--methods", "Nelder-Mead", "--config", str(config_path), "--out",
                         str(tmp_path), "--jobs", "1", "--reading", "thesis_figures"])
    assert "reading thesis_figures" in capsys.readouterr().out
    with open(tmp_path / "summary.csv") as stream:
        assert next(csv.DictReader(stream))["reading"] == "thesis_figures"


def test_bench_takes_a_map_file_and_names_its_files_by_its_stem(tmp_path, capsys):
    from dron_path.resources import config_path as package_config

    config = load_config()
    config["optimizer"].update(max_cycles=2, maxiter=100)
    config_path = tmp_path / "coverage.yaml"
    config_path.write_text(yaml.safe_dump(config))
    square = str(package_config("maps", "square.yaml"))
    bench_coverage.main(["--maps", square, "--methods", "Powell", "--config", str(config_path), "--out",
                         str(tmp_path), "--jobs", "1"])
    assert (tmp_path / "coverage_square_Powell.png").is_file() and (tmp_path / "figure_5_6_square_Powell.png").is_file()
    with open(tmp_path / "summary.csv") as stream:
        assert next(csv.DictReader(stream))["map"] == square


def test_bench_flies_the_flown_cycle_ideally(tmp_path, capsys):
    config = load_config()
    config["optimizer"].update(max_cycles=12, target=0.2, maxiter=200)
    config_path = tmp_path / "coverage.yaml"
    config_path.write_text(yaml.safe_dump(config))
    out = tmp_path / "out"
    bench_coverage.main(["--maps", "L", "--methods", "Powell", "--config", str(config_path), "--out", str(out),
                         "--jobs", "1", "--occlusion", "on", "--flight", "ideal"])
    assert "the flown cycle with an ideal flight" in capsys.readouterr().out
    with open(out / "summary.csv") as stream:
        (row,) = list(csv.DictReader(stream))
    assert (row["sonar"], row["flight"]) == ("occluded", "ideal")
    with open(out / "cycles.csv") as stream:
        cycles = list(csv.DictReader(stream))
    margin = config["flight_margin"]
    assert all(float(c["z"]) >= margin["min_height"] - 1e-6 for c in cycles)  # inside the flight bounds
    assert [c["start_x"] for c in cycles[1:]] == [c["x"] for c in cycles[:-1]]  # each starts where the last ended
    assert float(cycles[-1]["coverage"]) >= 0.2 or len(cycles) == 12


def test_simulator_bench_runs_each_kind_of_case():
    from dron_path.bench.simulator import CONFIG, run_case
    from dron_path.world.maps import load_map

    config = yaml.safe_load(CONFIG.read_text())
    factor, per_frame = run_case(load_map("square"), config, {"bottom": 20.0}, "planar", seconds=0.5)
    assert factor > 0 and set(per_frame) == {"bottom"}
    factor, per_frame = run_case(load_map("square"), config, {}, "planar", seconds=0.5)
    assert factor > 0 and per_frame == {}


def test_planners_bench_compares_with_powell_and_the_bound(tmp_path, capsys):
    from dron_path.bench.planners import main

    config = load_config()
    config["optimizer"]["target"] = 0.25
    config["candidates"] = {"spacing": 0.5, "z_levels": [1.0, 2.0], "yaw_steps": 8}
    path = tmp_path / "coverage.yaml"
    path.write_text(yaml.safe_dump(config))
    main(["--maps", "square", "--config", str(path), "--out", str(tmp_path), "--jobs", "1"])
    printed = capsys.readouterr().out
    assert "LP bound" in printed and "setcover" in printed and "greedy" in printed
    assert (tmp_path / "planners.csv").read_text().count("\n") == 4


def test_planners_scale_bench_resamples_the_square_and_measures_each_size(tmp_path, capsys):
    from dron_path.bench.planner_scale import resampled_square
    from dron_path.bench.planners import main
    from dron_path.world.maps import load_map

    for points in (2_500, 40_000):  # the thesis's proportions: within a few percent of the size asked
        assert abs(len(load_map(resampled_square(points, tmp_path))) - points) < 0.05 * points
    config = load_config()
    config["candidates"] = {"spacing": 0.5, "z_levels": [1.0, 2.0], "yaw_steps": 8}
    path = tmp_path / "coverage.yaml"
    path.write_text(yaml.safe_dump(config))
    main(["--scale", "--points", "2500", "5000", "--cycles", "3", "--config", str(path), "--out", str(tmp_path)])
    rows = list(csv.DictReader(open(tmp_path / "planner_scale.csv")))
    assert [int(row["cycles"]) for row in rows] == [3, 3] and int(rows[1]["points"]) > int(rows[0]["points"])
    assert all(int(row["visible_pairs"]) > 0 and float(row["peak_gb"]) > 0 for row in rows)
    assert "peak GB" in capsys.readouterr().out
    with pytest.raises(SystemExit):
        main(["--scale", "--points", "0"])


def test_pid_tuning_flies_one_repetition_and_zeroes_later_terms():
    import yaml

    from dron_path.bench.pid_tuning import CONFIG_DIR, MOVES, fly_once, swept_gains
    from dron_path.control.flight_phases import FlightTolerances, VelocityStage
    from dron_path.world.maps import load_map

    pid = yaml.safe_load((CONFIG_DIR / "pid.yaml").read_text())
    gains = swept_gains(pid["pid"], "x", "p", 2.0)
    assert (gains["x"].kp, gains["x"].ki, gains["x"].kd) == (2.0, 0.0, 0.0)
    assert gains["y"].ki == pid["pid"]["y"]["i"]
    seconds, iterations = fly_once(load_map("square"), yaml.safe_load((CONFIG_DIR / "simulator.yaml").read_text()),
                                   gains, FlightTolerances(), VelocityStage(), MOVES["w"], seed=1)
    assert seconds is not None and 0 < seconds < 30 and iterations > 0


@pytest.mark.parametrize("table", range(1, 13))
def test_each_pid_tables_grid_is_the_thesiss_column(table):
    """Tables 4.1-4.12's constants as printed (THESIS_ROWS) are the grid's, to their printed digits
    (the thesis truncates: e^-1 = 0.3679 is printed 0.367)."""
    from dron_path.bench.pid_tuning import THESIS_ROWS, grid

    printed = [row[0] for row in THESIS_ROWS[table]]
    values = grid(table)
    assert len(values) == len(printed)
    for value, shown in zip(values, printed):
        assert abs(value - shown) <= max(1e-3, 1e-3 * shown), (table, value, shown)


def test_ekf_bench_prints_its_costs(capsys):
    from dron_path.bench import ekf
    ekf.main()
    out = capsys.readouterr().out
    assert "predict" in out and "qr fix" in out and "CPU s per simulated s" in out
