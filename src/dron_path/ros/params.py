"""A node's private parameters, read strictly: config/*.yaml sections over the package's defaults,
and no parameter the node does not know (a misspelt one is reported by name, not ignored)."""

import rospy

from dron_path import settings


def private_params(own, config_file=None, sections=()):
    """(the node's private parameters, its config sections) from ``~``.

    own: the names of the node's own parameters (read by the node, with their defaults);
    sections: the top-level sections of ``config/<config_file>`` the node reads, returned complete
    (the file's values under what was given).  Raises settings.ConfigError naming what is unknown
    or mistyped.
    """
    given = rospy.get_param("~", {})
    unknown = sorted(set(given) - set(own) - set(sections))
    if unknown:
        known = sorted(set(own) | set(sections))
        raise settings.ConfigError(f"unknown parameter(s) {', '.join('~' + k for k in unknown)}; "
                                   f"this node reads {', '.join('~' + k for k in known)}")
    config = settings.load(config_file, given, sections) if config_file else {}
    return given, config
