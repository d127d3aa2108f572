"""ekf_localization's parameters (dron_path.localization.parameters): robot_localization's whole
vocabulary accepted in its template's layout, each kind's suffixes, our extensions, and every bad
key or value refused by name with the reason (no roscore)."""
import math
import re

import numpy as np
import pytest
import yaml

from dron_path import settings
from dron_path.localization import parameters

# robot_localization's params/ekf_template.yaml (noetic-devel), written out key for key with its
# example values: every key its ekf_localization_node reads, in its users' layout
TEMPLATE = """
frequency: 30
silent_tf_failure: false
sensor_timeout: 0.1
two_d_mode: false
transform_time_offset: 0.0
transform_timeout: 0.0
print_diagnostics: true
debug: false
debug_out_file: /path/to/debug/file.txt
publish_tf: true
publish_acceleration: false
permit_corrected_publication: false
map_frame: map
odom_frame: odom
base_link_frame: base_link
world_frame: odom
odom0: example/odom
odom0_config: [true, true, false, false, false, false, false, false, false, false, false, true, false, false, false]
odom0_queue_size: 2
odom0_nodelay: false
odom0_differential: false
odom0_relative: false
odom0_pose_rejection_threshold: 5
odom0_twist_rejection_threshold: 1
odom1: example/another_odom
odom1_config: [false, false, true, false, false, false, false, false, false, false, false, true, false, false, false]
odom1_differential: false
odom1_relative: true
odom1_queue_size: 2
odom1_pose_rejection_threshold: 2
odom1_twist_rejection_threshold: 0.2
odom1_nodelay: false
pose0: example/pose
pose0_config: [true, true, false, false, false, false, false, false, false, false, false, false, false, false, false]
pose0_differential: true
pose0_relative: false
pose0_queue_size: 5
pose0_rejection_threshold: 2
pose0_nodelay: false
twist0: example/twist
twist0_config: [false, false, false, false, false, false, true, true, true, false, false, false, false, false, false]
twist0_queue_size: 3
twist0_rejection_threshold: 2
twist0_nodelay: false
imu0: example/imu
imu0_config: [false, false, false, true, true, true, false, false, false, true, true, true, true, true, true]
imu0_nodelay: false
imu0_differential: false
imu0_relative: true
imu0_queue_size: 5
imu0_pose_rejection_threshold: 0.8
imu0_twist_rejection_threshold: 0.8
imu0_linear_acceleration_rejection_threshold: 0.8
imu0_remove_gravitational_acceleration: true
use_control: true
stamped_control: false
control_timeout: 0.2
control_config: [true, false, false, false, false, true]
acceleration_limits: [1.3, 0.0, 0.0, 0.0, 0.0, 3.4]
deceleration_limits: [1.3, 0.0, 0.0, 0.0, 0.0, 4.5]
acceleration_gains: [0.8, 0.0, 0.0, 0.0, 0.0, 0.9]
deceleration_gains: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
"""
# the keys robot_localization reads beside the template's (src/ros_filter.cpp)
MORE = {"base_link_frame_output": "base_link", "invert_tf": False, "tf_prefix": "", "smooth_lagged_data": True,
        "history_length": 1.0, "reset_on_time_jump": True, "predict_to_current_time": False,
        "dynamic_process_noise_covariance": True, "disabled_at_startup": False, "gravitational_acceleration": 9.81,
        "initial_state": [0.0] * 15, "process_noise_covariance": [0.0] * 225,
        "initial_estimate_covariance": [1e-9] * 225, "odom0_pose_use_child_frame": True}


def template():
    return {**yaml.safe_load(TEMPLATE), **MORE}


def test_the_whole_template_and_every_other_key_robot_localization_reads_are_accepted():
    config, inputs, warnings = parameters.read(template())
    assert warnings == []
    assert [(i.name, i.kind, i.topic) for i in inputs] == [
        ("odom0", "odom", "example/odom"), ("odom1", "odom", "example/another_odom"), ("pose0", "pose", "example/pose"),
        ("twist0", "twist", "example/twist"), ("imu0", "imu", "example/imu")]
    assert config["frequency"] == 30.0 and config["use_control"] and config["control_config"][5] is True
    pose0 = inputs[2].options
    assert pose0["_rejection_threshold"] == 2.0 and pose0["_differential"] and pose0["_queue_size"] == 5
    imu0 = inputs[4].options
    assert imu0["_linear_acceleration_rejection_threshold"] == pytest.approx(0.8) and imu0["_config"].dtype == bool
    assert inputs[0].options["_pose_use_child_frame"] is True


def test_the_defaults_are_robot_localizations():
    config, inputs, _ = parameters.read({"odom0": "/odom"})
    assert config["frequency"] == 30.0 and config["sensor_timeout"] is None  # 1 / frequency
    assert (config["map_frame"], config["odom_frame"], config["base_link_frame"]) == ("map", "odom", "base_link")
    assert config["print_diagnostics"] and config["publish_tf"] and not config["publish_acceleration"]
    assert config["transform_timeout"] == 0.0 and config["history_length"] == 0.0
    options = inputs[0].options
    assert math.isinf(options["_pose_rejection_threshold"]) and options["_queue_size"] == 1
    assert not options["_config"].any() and not options["_nodelay"]
    assert config["process_noise_covariance_diagonal"][:3] == [0.05, 0.05, 0.06]


@pytest.mark.parametrize("key, named", [
    ("odom0_cnofig", "did you mean ~odom0_config?"),
    ("frequncy", "did you mean ~frequency?"),
    ("pose0_pose_rejection_threshold", "pose inputs take _config, _differential"),
    ("twist0_relative", "twist inputs take _config, _rejection_threshold, _queue_size, _nodelay"),
    ("imu0_pose_use_child_frame", "imu inputs take"),
    ("no_such_thing", "unknown parameter ~no_such_thing"),
])
def test_a_key_robot_localization_does_not_read_is_refused_with_the_closest_name(key, named):
    with pytest.raises(settings.ConfigError, match="ekf_localization_node does not read it") as refused:
        parameters.read({"odom0": "/odom", "pose0": "/pose", "twist0": "/twist", "imu0": "/imu", key: 1})
    assert named in str(refused.value)


@pytest.mark.parametrize("given, reason", [
    ({"frequency": "fast"}, "frequency must be a number"),
    ({"frequency": float("nan")}, "~frequency is NaN"),
    ({"odom0_pose_rejection_threshold": float("nan")}, "~odom0_pose_rejection_threshold is NaN"),
    ({"publish_tf": "yes"}, "publish_tf must be true or false"),
    ({"odom0_queue_size": 2.5}, "odom0_queue_size must be a whole number"),
    ({"odom0_config": "all"}, "~odom0_config must be a list of 15 booleans"),
    ({"world_frame": 3}, "~world_frame must be a frame name"),
    ({"odom0": ""}, "~odom0 must be a topic name"),
    ({"odom1_config": [True] * 15}, "~odom1_* given but no ~odom1 topic"),
    ({"odom2": "/other"}, "~odom2 given without ~odom1"),
])
def test_a_value_that_cannot_work_is_refused_with_the_reason(given, reason):
    with pytest.raises(settings.ConfigError, match=re.escape(reason)):
        parameters.read({"odom0": "/odom", **given})


def test_a_config_of_the_wrong_length_warns_and_goes_on_as_robot_localization():
    _, inputs, warnings = parameters.read({"odom0": "/odom", "odom0_config": [True, True]})
    assert warnings == ["~odom0_config should have 15 entries, got 2"]
    assert inputs[0].options["_config"].tolist() == [True, True] + [False] * 13
    _, inputs, warnings = parameters.read({"odom0": "/odom", "odom0_config": [True] * 17})
    assert inputs[0].options["_config"].shape == (15,) and "got 17" in warnings[0]


def test_control_vectors_of_the_wrong_size_turn_the_control_off_or_the_gains_to_one():
    config, _, warnings = parameters.read({"use_control": True, "control_config": [True, False]})
    assert not config["use_control"] and "no control term is used" in warnings[0]
    config, _, warnings = parameters.read({"use_control": True, "control_config": [True] * 6,
                                           "acceleration_gains": [2.0]})
    assert config["use_control"] and config["acceleration_gains"] == [1.0] * 6 and "every gain is 1" in warnings[0]


def test_the_vocabulary_is_in_one_place():
    keys, suffixes = parameters.vocabulary()
    assert set(template()) - {key for key in template() if parameters.INPUT_KEY.fullmatch(key)} <= set(keys)
    assert suffixes["pose"] == sorted(["_config", "_differential", "_relative", "_rejection_threshold", "_queue_size",
                                       "_nodelay", "_publisher"])  # _publisher: ours, beside robot_localization's
    assert "_pose_use_child_frame" in suffixes["odom"] and "_pose_use_child_frame" not in suffixes["imu"]
    assert {"max_future_stamp", "max_stamp_lag", "initialpose", "process_noise_covariance_diagonal"} <= set(keys)


def test_the_shipped_mission_configuration_reads_without_a_warning():
    config, inputs, warnings = parameters.read(settings.defaults("ekf.yaml"))
    assert warnings == [] and [i.name for i in inputs] == ["odom0", "odom1", "imu0"]
    assert np.flatnonzero(inputs[0].options["_config"]).tolist() == [0, 1, 2]


def test_the_every_key_file_holds_the_whole_vocabulary():
    """test/ekf_every_key.yaml (test/ekf_options.test starts the node on it) keeps up with the vocabulary."""
    from pathlib import Path

    given = yaml.safe_load((Path(__file__).resolve().parent / "ekf_every_key.yaml").read_text())
    keys, suffixes = parameters.vocabulary()
    assert set(keys) <= set(given), sorted(set(keys) - set(given))
    for kind, names in suffixes.items():
        assert {f"{kind}0{suffix}" for suffix in names} <= set(given), kind
    parameters.read(given)  # and reads
