"""ekf_localization's parameters, read as robot_localization's ekf_localization_node reads them,
over config/robot_localization.yaml (its defaults), strictly.

The filter's keys are that file's top-level keys; each input is ``<kind><n>`` (kind odom, pose,
twist or imu; n from 0 without gaps, as robot_localization looks for them) naming its topic, with
the suffixes under the file's ``inputs`` (``odom0_config``, ``imu0_queue_size``, ...).  A name that
is neither is refused by name: robot_localization would ignore it and leave a sensor unfused.
"""

import re
from dataclasses import dataclass

from dron_path import settings

DEFAULTS_FILE = "robot_localization.yaml"
KINDS = ("odom", "pose", "twist", "imu")
INPUT_KEY = re.compile(r"(odom|pose|twist|imu)([0-9]+)(_\w+)?")


@dataclass
class InputParameters:
    """One input: its name (``odom0``), kind, topic and suffixes' values (keys without the name)."""

    name: str
    kind: str
    topic: str
    options: dict


def read(given):
    """(the filter's parameters, [InputParameters in kind order, then number]) from ``given`` (the
    node's ``~``); settings.ConfigError names every key that is unknown or of the wrong type."""
    defaults = settings.defaults(DEFAULTS_FILE)
    input_defaults = defaults.pop("inputs")
    given = dict(given or {})
    filter_given = {key: value for key, value in given.items() if not INPUT_KEY.fullmatch(key)}
    config = settings.merged(defaults, filter_given, "ekf_localization")
    _check_optional(config)
    topics, options = {}, {}
    for key, value in given.items():
        match = INPUT_KEY.fullmatch(key)
        if match is None:
            continue
        name, suffix = match.group(1) + match.group(2), match.group(3)
        if suffix is None:
            if not isinstance(value, str) or not value:
                raise settings.ConfigError(f"~{key} must be a topic name, got {value!r}")
            topics[name] = (match.group(1), int(match.group(2)), value)
        elif suffix not in input_defaults:
            raise settings.ConfigError(f"unknown parameter ~{key}: an input's suffixes are "
                                       f"{', '.join(sorted(input_defaults))}")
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
            inputs.append(InputParameters(name, kind, topics[name][2],
                                          settings.merged(input_defaults, options.get(name, {}), f"~{name}")))
    return config, inputs


def _check_optional(config):
    """The keys whose default is null (their meaning then follows from another) take one type."""
    for key, kind, what in (("sensor_timeout", (int, float), "a number [s]"), ("world_frame", str, "a frame name"),
                            ("process_noise_covariance", list, "225 numbers"),
                            ("initial_estimate_covariance", list, "225 numbers")):
        value = config[key]
        if value is not None and (isinstance(value, bool) or not isinstance(value, kind)):
            raise settings.ConfigError(f"~{key} must be {what}, got {value!r}")
