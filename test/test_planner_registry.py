"""The planner registry: built-ins by name, outside planners by module:Class or entry point, each
section read strictly, the listing; an outside planner flies offline and ideally (no roscore)."""
import pytest

from dron_path import settings
from dron_path.coverage.coverage import Coverage
from dron_path.mission.ideal_flight import fly_ideally
from dron_path.planning import listing, registry
from dron_path.planning.experiment import load_config, make_method
from dron_path.planning.optimization import PoseOptimization
from dron_path.planning.planners import GreedyPlanner, SetCoverPlanner
from dron_path.world.maps import load_map

OUTSIDE = "outside_planner:SampledFacing"  # test/outside_planner.py, on the tests' sys.path


@pytest.fixture
def config():
    config = load_config()
    config["candidates"] = {**config["candidates"], "spacing": 0.5, "z_levels": [1.0], "yaw_steps": 4}
    return config


def test_built_ins_are_registered_without_package_metadata(config):
    square = Coverage(load_map("square"))
    assert {"Powell", "COBYLA", "Nelder-Mead", "greedy", "setcover"} <= set(registry.BUILT_IN)
    assert isinstance(make_method(square, "Powell", config), PoseOptimization)
    assert isinstance(make_method(square, "greedy", config), GreedyPlanner)
    assert isinstance(make_method(square, "setcover", config), SetCoverPlanner)


def test_an_unknown_method_names_what_exists():
    with pytest.raises(ValueError, match=r"unknown method 'simplex'; choose from Powell, .*setcover.*module:Class"):
        registry.find("simplex")
    with pytest.raises(ValueError, match="cannot be loaded"):
        registry.find("no_such_module:Planner")
    with pytest.raises(ValueError, match="must be a dron_path.planning.optimization.CycleLoop subclass"):
        registry.find("dron_path.settings:ConfigError")


def test_an_outside_planner_flies_offline_and_ideally(config):
    coverage = Coverage(load_map("square"))
    planner = make_method(coverage, OUTSIDE, config)
    cycles = planner.run(max_cycles=40, target=0.15)
    assert coverage.fraction >= 0.15 and cycles[-1].start_kind == "sampled"
    log = fly_ideally(Coverage(load_map("square")), OUTSIDE, config, target=0.1, max_cycles=30)
    assert log.cycles and log.cycles[-1].coverage >= 0.1


def test_its_section_is_read_strictly_against_its_defaults(config):
    config["planner"] = {"samples": 8}
    assert make_method(Coverage(load_map("square")), OUTSIDE, config).settings == {
        "samples": 8, "standoff": 2.5, "seed": 0}
    config["planner"] = {"sampels": 8}
    with pytest.raises(settings.ConfigError, match=r"planner \(outside_planner:SampledFacing\): unknown "
                                                   r"parameter\(s\) sampels; known: samples, seed, standoff"):
        make_method(Coverage(load_map("square")), OUTSIDE, config)


def test_an_entry_point_registers_a_planner_by_name(tmp_path, monkeypatch, capsys):
    info = tmp_path / "outside_planners-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: outside-planners\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(f"[{registry.ENTRY_POINTS}]\nsampled = {OUTSIDE}\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    found = registry.find("sampled")
    assert found.origin == f"entry point {OUTSIDE}" and found.reads == {"planner": None}
    assert "sampled" in registry.registered()
    assert listing.main([]) == 0
    printed = capsys.readouterr().out
    assert "sampled  (entry point outside_planner:SampledFacing)" in printed and "planner/samples: 64" in printed
    assert "setcover/time_limit: 60.0" in printed and "optimizer/maxiter: 4000" in printed


def test_the_listing_loads_a_class_by_name_and_refuses_a_bad_one(capsys):
    assert listing.main(["--load", OUTSIDE]) == 0
    assert "face a random sample of unseen points" in capsys.readouterr().out
    assert listing.main(["--load", "nowhere:Planner"]) == 1
    assert "cannot be loaded" in capsys.readouterr().err
