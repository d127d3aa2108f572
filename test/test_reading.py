"""The reading of the thesis (dron_path.coverage.reading, config/coverage.yaml's reading): each
switch where the thesis is open, the presets, and what the literal reading reproduces of §5."""
import math

import numpy as np
import pytest

from dron_path.coverage.reading import PRESETS, Reading
from dron_path.coverage.sonar import SonarCone, sonar_cone_visible
from dron_path.planning import registry
from dron_path.planning.experiment import load_config, make_coverage
from dron_path.planning.optimization import LISTING_START_POSES, PoseOptimization, thesis_start_poses
from dron_path.world.maps import load_map

FACING_X = np.array([[-1.0, 0.0, 0.0]])


def _seen(cone, point, normal, pose):
    return bool(sonar_cone_visible(np.atleast_2d(point), normal, np.asarray(pose, float), cone)[0])


# the drone at (1, 1, 1) looking along +x, written three ways: yaw 0, 2 pi and the quaternion's -0.0
POSES = [[1.0, 1.0, 1.0, 0.0], [1.0, 1.0, 1.0, 2 * math.pi], [1.0, 1.0, 1.0, -0.0]]
CONE = SonarCone(occlusion=False)


@pytest.mark.parametrize("pose", POSES)
def test_a_point_exactly_at_the_range_is_seen_inclusive_and_not_strict(pose):
    # three ways of writing the point at 3 m: 1 + 3, 4.0 and 1 + 0.1 * 30 (4.000000000000001)
    for x in (1.0 + CONE.range, 4.0, 1.0 + 0.1 * 30):
        point = [x, 1.0, 1.0]
        assert _seen(CONE, point, FACING_X, pose)
        assert not _seen(SonarCone(occlusion=False, range_limit="strict"), point, FACING_X, pose)
    assert _seen(SonarCone(occlusion=False, range_limit="strict"), [3.9, 1.0, 1.0], FACING_X, pose)


@pytest.mark.parametrize("pose", POSES)
def test_a_point_exactly_at_45_degrees_incidence_is_seen_inclusive_and_not_strict(pose):
    # its normal 45 degrees from head-on, three ways: cos/sin of 3 pi / 4, -sqrt(1/2) twice, the rounded
    for normal in ([math.cos(3 * math.pi / 4), math.sin(3 * math.pi / 4), 0.0], [-math.sqrt(0.5), math.sqrt(0.5), 0.0],
                   [-0.7071067811865476, 0.7071067811865475, 0.0]):
        assert _seen(CONE, [3.0, 1.0, 1.0], np.array([normal]), pose)
        assert not _seen(SonarCone(occlusion=False, incidence_limit="strict"), [3.0, 1.0, 1.0], np.array([normal]), pose)


@pytest.mark.parametrize("pose", POSES)
def test_a_point_on_the_cone_surface_is_seen_inclusive_and_not_strict(pose):
    tan = math.tan(CONE.half_angle)
    for point in ([3.0, 1.0 + 2.0 * tan, 1.0], [3.0, 1.0, 1.0 + 2.0 * tan], [3.0, 1.0 - 2.0 * tan, 1.0]):
        assert _seen(CONE, point, FACING_X, pose)
        assert not _seen(SonarCone(occlusion=False, cone_limit="strict"), point, FACING_X, pose)


def test_the_listings_degrees_turn_the_cone_by_a_degree_per_unit():
    degrees = SonarCone(occlusion=False, yaw_units="degrees")
    assert _seen(degrees, [3.0, 1.0 + 2.0 * math.tan(math.radians(10)), 1.0], FACING_X, [1.0, 1.0, 1.0, 10.0])
    assert not _seen(degrees, [1.0, 3.0, 1.0], np.array([[0.0, -1.0, 0.0]]), [1.0, 1.0, 1.0, math.pi / 2])


def test_presets_and_switches_resolve():
    assert Reading.from_dict().label() == "ours" and not Reading.from_dict().differences()
    thesis = Reading.from_dict({"preset": "thesis"})
    assert thesis.differences() == {k: v for k, v in PRESETS["thesis"].items() if v != PRESETS["ours"][k]}
    one = Reading.from_dict({"bounds": "ignored"})
    assert one.label() == "ours+bounds=ignored" and one.pose_applied == "best"
    assert Reading.from_dict({"preset": "thesis", "yaw_units": "radians"}).label() == "thesis+yaw_units=radians"
    with pytest.raises(ValueError, match="reading/bounds must be one of enforced, ignored"):
        Reading.from_dict({"bounds": "loose"})
    with pytest.raises(ValueError, match="reading/preset must be one of ours, thesis, thesis_figures"):
        Reading.from_dict({"preset": "theirs"})
    with pytest.raises(ValueError, match="recommend_after must be a whole number >= 1"):
        Reading.from_dict({"recommend_after": 0})


def _loop(method, **reading):
    config = load_config()
    config["sonar"]["occlusion"] = False
    config["reading"].update(reading)
    return registry.make(make_coverage("square", config), method, config)


def test_bounds_ignored_evaluates_the_pose_outside_the_box_unclipped():
    evaluated = []
    for bounds in ("enforced", "ignored"):
        loop = _loop("Powell", bounds=bounds)
        real = loop.coverage.new_points
        loop.coverage.new_points = lambda pose, real=real: evaluated.append(np.array(pose)) or real(pose)
        loop.objective([6.5, 2.5, 1.5, 7.0])
    np.testing.assert_allclose(evaluated[0], [5.0, 2.5, 1.5, 7.0 - 2 * math.pi])  # clipped into 5 x 5 x 3, wrapped
    np.testing.assert_allclose(evaluated[1], [6.5, 2.5, 1.5, 7.0])                # as proposed
    assert "bounds" not in _loop("Powell", bounds="ignored")._minimize_options()


def test_the_listings_start_poses_are_its_numbers_on_any_map():
    np.testing.assert_allclose(LISTING_START_POSES, thesis_start_poses(load_map("square").bounds))
    assert _loop("Powell", start_poses="listing").start_poses.tolist() == LISTING_START_POSES.tolist()


def test_the_recommendation_waits_for_its_trigger():
    stalled = _loop("Powell", recommend_after=2)
    stalled.observe(0)
    assert stalled.next_start()[1] == "cardinal"   # one stalled cycle of the two
    stalled.observe(0)
    assert stalled.next_start()[1] == "recommended"
    attempts = _loop("Powell", recommend_trigger="failed_attempts", recommend_after=3)
    attempts.objective([2.5, 2.5, 1.5, 0.0])        # sees something: no failed attempt
    for _ in range(2):
        attempts.objective([-1.0, -1.0, 5.0, 0.0])  # clipped to the corner, up: sees nothing new
    attempts.observe(0)
    assert attempts.next_start()[1] == "cardinal"
    attempts.objective([-1.0, -1.0, 5.0, 0.0])
    attempts.observe(0)
    assert attempts.next_start()[1] == "recommended"


def test_the_literal_reading_as_the_figures_ran_reproduces_the_first_poses_of_section_5():
    """§5's Figure 5.6: Powell's first pose saw 3.38 % of the square; Figure 5.7: Nelder-Mead's
    first pose was (1.82, 2.28, 0.92, 5.21), seeing 2.99 %.  The listing's reading with the cone's
    yaw in radians (thesis_figures) gives both; read in degrees, as the listing's cone converts it,
    Figure 5.6's first pose would have seen 0.33 %."""
    (powell,) = _loop("Powell", preset="thesis_figures").run(max_cycles=1)
    assert 100 * powell.coverage == pytest.approx(3.38, abs=0.01)
    (nelder_mead,) = _loop("Nelder-Mead", preset="thesis_figures").run(max_cycles=1)
    np.testing.assert_allclose(nelder_mead.pose, [1.82, 2.28, 0.92, 5.21], atol=0.006)
    assert 100 * nelder_mead.coverage == pytest.approx(2.99, abs=0.01)
    square = load_map("square")
    in_degrees = SonarCone(occlusion=False).read_as(Reading.from_dict({"preset": "thesis"}))
    share = sonar_cone_visible(square.points, square.normals, [4.07, 2.98, 1.85, 4.71], in_degrees).mean()
    assert 100 * share == pytest.approx(0.33, abs=0.01)


def test_a_flown_cycle_refuses_the_yaw_in_degrees():
    from dron_path.mission.flown import FlownMission

    config = load_config()
    config["reading"]["yaw_units"] = "degrees"
    with pytest.raises(ValueError, match="reading/yaw_units: degrees is the listing's offline loop's"):
        FlownMission(make_coverage("square", config), "greedy", config, fly=None, where=lambda: None)


def test_pose_optimization_defaults_to_our_reading():
    loop = PoseOptimization(make_coverage("square", load_config()), "Powell")
    assert loop.reading == Reading.from_dict()


def test_the_derivative_based_methods_take_a_step_that_moves_the_cone_across_points():
    """§6.2's conjecture needs a gradient: at scipy's default step (~1.5e-8) the unseen count's is
    zero at any density; at the map's point spacing (diff_step: null) it is not."""
    from scipy.optimize import approx_fprime

    loop = _loop("BFGS")
    np.testing.assert_allclose(loop.diff_steps, [0.06, 0.06, 0.06, 0.02], rtol=1e-6)  # the square's rows: 3 m / 50
    pose = np.array([2.5, 2.0, 1.2, 4.0])
    assert np.any(approx_fprime(pose, loop.objective, loop.diff_steps) != 0)
    assert np.all(approx_fprime(pose, loop.objective, 1.49e-8) == 0)
    assert "jac" in loop._minimize_options() and "jac" not in _loop("Powell")._minimize_options()
    assert _loop("Powell").diff_steps is None
