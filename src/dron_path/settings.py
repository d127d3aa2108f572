"""Parameters: the YAML files under config/ hold every default, and anything given elsewhere (a
launch file's parameters, a user's file) is read against them.

``merged(defaults, given, where)`` lays ``given`` over ``defaults``: a key the defaults do not have
is refused by name, a value of another type than its default's is refused with what was expected
(an integer is taken for a float; a float for an integer only when it is whole), nested sections
are read the same way.  So a misspelt key never silently keeps a default.
"""

import copy
from collections.abc import Mapping
from functools import lru_cache

import yaml

from dron_path.resources import config_path


class ConfigError(ValueError):
    """A parameter that is unknown or of the wrong type; the message names it."""


@lru_cache(maxsize=None)
def _parsed(filename):
    with open(config_path(filename)) as stream:
        return yaml.safe_load(stream) or {}


def defaults(filename):
    """A fresh copy of ``config/<filename>`` (the package's defaults) as a dict."""
    return copy.deepcopy(_parsed(filename))


def load(filename, given=None, sections=None):
    """``given`` (a mapping, e.g. a node's private parameters) over ``config/<filename>``.

    With ``sections``, only those top-level sections are read and returned (the rest of ``given``,
    e.g. a node's own parameters, is not checked here)."""
    base = defaults(filename)
    given = {} if given is None else given
    if sections is not None:
        base = {name: base[name] for name in sections}
        given = {name: given[name] for name in sections if name in given}
    return merged(base, given, filename)


def merged(defaults, given, where):
    """``given`` laid over ``defaults`` (see the module's docstring); ConfigError names the key."""
    if given is None:
        given = {}
    if not isinstance(given, Mapping):
        raise ConfigError(f"{where} must be a mapping of parameters, got {type(given).__name__} {given!r}")
    unknown = sorted(set(given) - set(defaults))
    if unknown:
        raise ConfigError(f"{where}: unknown parameter(s) {', '.join(map(str, unknown))}; "
                          f"known: {', '.join(sorted(defaults))}")
    out = copy.deepcopy(dict(defaults))
    for key, value in given.items():
        out[key] = _checked(defaults[key], value, f"{where}/{key}")
    return out


def _checked(default, value, where):
    if isinstance(default, Mapping):
        return merged(default, value, where)
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ConfigError(f"{where} must be true or false, got {value!r}")
        return value
    if isinstance(default, (int, float)):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{where} must be a number, got {value!r}")
        if isinstance(default, int) and float(value) != int(value):
            raise ConfigError(f"{where} must be a whole number, got {value!r}")
        return type(default)(value)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise ConfigError(f"{where} must be a string, got {value!r}")
        return value
    if isinstance(default, list):
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{where} must be a list, got {value!r}")
        if default and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in default):
            for index, item in enumerate(value):
                if isinstance(item, bool) or not isinstance(item, (int, float)):
                    raise ConfigError(f"{where}[{index}] must be a number, got {item!r}")
        return list(value)
    return value  # a default of null: anything goes


# Where a node's, a script's or a bench's parameters take their defaults from: one mechanism for
# all of them (ros.node reads ``~`` through it; a bench hands it its own mapping).
NODES_FILE = "nodes.yaml"


class Parameters:
    """The defaults of one program's parameters, assembled from config/ and read strictly.

    own: the program's section of config/nodes.yaml (its own keys: map, frames, ...), or None;
    files: (filename, sections) pairs whose top-level ``sections`` are read as the program's own
    top-level keys (sections=None: every top-level key of the file);
    nested: (key, filename) pairs: the whole file is read under ``key`` (``~ardrone``);
    whole: keys whose given value replaces the default's whole, unchecked here (the simulator's
    ``cameras`` and ``noise``: a camera set of one's own; its reader checks it).
    """

    def __init__(self, own=None, files=(), nested=(), whole=()):
        self.own, self.files, self.nested, self.whole = own, tuple(files), tuple(nested), tuple(whole)

    def defaults(self):
        """A fresh dict of every default, each key from the one file that holds it."""
        out = {}
        if self.own is not None:
            nodes = defaults(NODES_FILE)
            if self.own not in nodes:
                raise KeyError(f"config/{NODES_FILE} has no section {self.own!r}")
            out.update(nodes[self.own])
        for filename, sections in self.files:
            values = defaults(filename)
            for name in (values if sections is None else sections):
                out[name] = values[name]
        for key, filename in self.nested:
            out[key] = defaults(filename)
        return out

    def read(self, given, where):
        """``given`` (a node's ``~``, a bench's mapping) over the defaults; ConfigError names what is off."""
        if isinstance(given, Mapping):
            whole = {key: given[key] for key in self.whole if key in given}
            given = {key: value for key, value in given.items() if key not in whole}
        else:
            whole = {}  # None reads as no parameters; anything else merged refuses
        out = merged(self.defaults(), given, where)
        out.update(whole)
        return out


def choice(value, allowed, where):
    """``value`` if it is one of ``allowed`` (strings), else ConfigError saying what is allowed."""
    if value not in allowed:
        raise ConfigError(f"{where} must be one of {', '.join(map(repr, allowed))}, got {value!r}")
    return value
