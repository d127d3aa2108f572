"""ekf_localization's parameters, read as robot_localization's ekf_localization_node reads them,
over config/robot_localization.yaml (its defaults), strictly.

The vocabulary is every key robot_localization's ``src/ros_filter.cpp`` (noetic-devel) reads, and
our own documented extensions (``*_diagonal``, ``max_future_stamp``, ``max_stamp_lag``,
``initialpose``): the filter's keys are that file's top-level keys; each input is ``<kind><n>``
(kind odom, pose, twist or imu; n from 0 without gaps, as robot_localization looks for them) naming
its topic, with the suffixes robot_localization reads for that kind (``odom0_config``,
``pose0_rejection_threshold``, ``imu0_linear_acceleration_rejection_threshold``, ...).  A name that
is neither is refused by name with the closest known one: robot_localization would ignore it and
leave a sensor unfused.  Values are read as robot_localization reads them: a number where it reads
a double (an integer is taken), a list of booleans for a ``*_config``; where robot_localization warns
and goes on (a ``*_config`` of the wrong length, a control vector of the wrong size) the reader
returns a warning and goes on the same way; a value that cannot work (NaN, the wrong type) is refused
with the reason.
"""

import difflib
import math
import re
from dataclasses import dataclass

import numpy as np

from dron_path import settings

DEFAULTS_FILE = "robot_localization.yaml"
KINDS = ("odom", "pose", "twist", "imu")
STATE_SIZE, TWIST_SIZE = 15, 6
INPUT_KEY = re.compile(r"(odom|pose|twist|imu)([0-9]+)(_\w+)?")
# the keys whose default is null: their meaning then follows from another's (the file says which)
OPTIONAL = {"sensor_timeout": "a number [s]", "world_frame": "a frame name", "base_link_frame_output": "a frame name",
            "control_timeout": "a number [s]", "deceleration_limits": "6 numbers", "deceleration_gains": "6 numbers",
            "process_noise_covariance": "225 numbers", "initial_estimate_covariance": "225 numbers"}
OPTIONAL_TYPES = {"a number [s]": (int, float), "a frame name": str, "6 numbers": list, "225 numbers": list}


@dataclass
class InputParameters:
    """One input: its name (``odom0``), kind, topic and its kind's suffixes' values."""

    name: str
    kind: str
    topic: str
    options: dict


def vocabulary():
    """(the filter's keys, {kind: its inputs' suffixes}) this node reads."""
    defaults = settings.defaults(DEFAULTS_FILE)
    inputs = defaults.pop("inputs")
    return sorted(defaults), {kind: sorted(inputs[kind]) for kind in KINDS}


def read(given):
    """(the filter's parameters, [InputParameters in kind order, then number], [warnings]) from
    ``given`` (the node's ``~``); settings.ConfigError names every key that is unknown (with the
    closest known name) or whose value cannot work."""
    defaults = settings.defaults(DEFAULTS_FILE)
    input_defaults = defaults.pop("inputs")
    given = dict(given or {})
    warnings = []
    filter_given = {key: value for key, value in given.items() if not INPUT_KEY.fullmatch(key)}
    unknown = sorted(set(filter_given) - set(defaults))
    if unknown:
        raise settings.ConfigError("; ".join(_unknown(key, defaults) for key in unknown))
    config = settings.merged(defaults, filter_given, "ekf_localization")
    _check_optional(config)
    _check_finite(config, "")
    warnings += _check_control(config)
    topics, options = {}, {}
    for key, value in given.items():
        match = INPUT_KEY.fullmatch(key)
        if match is None:
            continue
        kind, name, suffix = match.group(1), match.group(1) + match.group(2), match.group(3)
        if suffix is None:
            if not isinstance(value, str) or not value:
                raise settings.ConfigError(f"~{key} must be a topic name, got {value!r}")
            topics[name] = (kind, int(match.group(2)), value)
        elif suffix not in input_defaults[kind]:
            raise settings.ConfigError(_unknown(key, [f"{name}{s}" for s in input_defaults[kind]] + list(defaults),
                                                f"; {kind} inputs take {', '.join(input_defaults[kind])}"))
        else:
            options.setdefault(name, {})[suffix] = value
    orphans = sorted(set(options) - set(topics))
    if orphans:
        raise settings.ConfigError(f"~{orphans[0]}_* given but no ~{orphans[0]} topic")
    inputs = []
    for kind in KINDS:
        numbers = sorted(number for k, number, _ in topics.values() if k == kind)
        if numbers != list(range(len(numbers))):
            missing = next(n for n in range(len(numbers) + 1) if n not in numbers)
            raise settings.ConfigError(f"~{kind}{numbers[-1]} given without ~{kind}{missing}: robot_localization "
                                       "reads each kind's inputs from 0 up and stops at the first missing")
        for number in numbers:
            name = f"{kind}{number}"
            given_options = options.get(name, {})
            mask, warning = update_vector(given_options.get("_config", input_defaults[kind]["_config"]),
                                          f"{name}_config", STATE_SIZE)
            warnings += [warning] if warning else []
            # read under their whole names, so a message names ~odom0_queue_size, not a section
            values = settings.merged({name + s: v for s, v in input_defaults[kind].items() if s != "_config"},
                                     {name + s: v for s, v in given_options.items() if s != "_config"},
                                     "ekf_localization")
            values = {key[len(name):]: value for key, value in values.items()}
            _check_finite(values, name)
            values["_config"] = mask
            inputs.append(InputParameters(name, kind, topics[name][2], values))
    return config, inputs, warnings


def update_vector(values, name, size):
    """A ``*_config`` as robot_localization's loadUpdateConfig reads it: each entry as a boolean; the
    wrong length warns and goes on (missing entries false, extra ones ignored).  (vector, warning)."""
    if not isinstance(values, (list, tuple)) or not all(isinstance(v, (bool, int)) for v in values):
        raise settings.ConfigError(f"~{name} must be a list of {size} booleans, got {values!r}")
    vector = np.zeros(size, dtype=bool)
    vector[:min(size, len(values))] = [bool(v) for v in values[:size]]
    warning = f"~{name} should have {size} entries, got {len(values)}" if len(values) != size else ""
    return vector, warning


def _unknown(key, known, tail=""):
    close = difflib.get_close_matches(key, list(known), n=1, cutoff=0.6)
    hint = f" (did you mean ~{close[0]}?)" if close else ""
    return f"unknown parameter ~{key}{hint}: robot_localization's ekf_localization_node does not read it{tail}"


def _check_optional(config):
    for key, what in OPTIONAL.items():
        value = config[key]
        if value is not None and (isinstance(value, bool) or not isinstance(value, OPTIONAL_TYPES[what])):
            raise settings.ConfigError(f"~{key} must be {what}, got {value!r}")


def _check_finite(values, prefix):
    """NaN works nowhere (infinity does, as a threshold that never refuses)."""
    for key, value in values.items():
        items = value if isinstance(value, list) else [value]
        if any(isinstance(v, float) and math.isnan(v) for v in items):
            raise settings.ConfigError(f"~{prefix}{key} is NaN: give a number")


def _check_control(config):
    """robot_localization's checks of the control term: a wrong size turns it off (or, for the
    gains, makes them 1), with a warning, as robot_localization does."""
    warnings = []
    if not config["use_control"]:
        return warnings
    for key in ("control_config", "acceleration_limits", "deceleration_limits"):
        if config[key] is not None and len(config[key]) != TWIST_SIZE:
            warnings.append(f"~{key} must have {TWIST_SIZE} entries, got {len(config[key])}: no control term is used")
            config["use_control"] = False
    for key in ("acceleration_gains", "deceleration_gains"):
        if config[key] is not None and len(config[key]) != TWIST_SIZE:
            warnings.append(f"~{key} must have {TWIST_SIZE} entries, got {len(config[key])}: every gain is 1")
            config[key] = [1.0] * TWIST_SIZE
    return warnings
