"""The one skeleton every node runs on: start the node, read its parameters strictly, report a
fatal error the same way everywhere, spin, and shut down cleanly.

    def main():
        node.run("qr_marker", QrMarker, PARAMETERS)

``PARAMETERS`` (a settings.Parameters) says where the node's defaults are: its section of
config/nodes.yaml and the config files it reads.  The node's class is built with the dict read
from ``~`` over them (an unknown key refused by name, a mistyped value with what was expected);
a node with a ``run()`` method is run by it (it returns when the node is done), any other spins.
"""

import rospy

# What a node reports as FATAL and exits 1 on, at start: a bad parameter, map, calibration or
# record, a missing package (LookupError).  settings.ConfigError, maps.MapFileError,
# log.MissionRecordError and cameras.CalibrationError are ValueErrors (test_node_skeleton checks),
# so they need not be imported here.
START_ERRORS = (ValueError, LookupError)


def private_params(parameters, where):
    """The node's ``~`` parameters read strictly over ``parameters``' defaults (a dict); an error
    names ``where`` (the node) and the key: ``flight_guard: unknown parameter(s) min_batery``."""
    return parameters.read(rospy.get_param("~", {}), where)


def fatal(name, error):
    """Log ``error`` as the node's FATAL line (prefixed with ``name`` unless it names it first) and exit 1."""
    message = str(error)
    rospy.logfatal("%s", message if message.startswith(name) else f"{name}: {message}")
    raise SystemExit(1)


def run(name, build, parameters=None, on_start_error=None):
    """Start node ``name``, build it (``build(params)`` with its parameters, or ``build()`` when
    ``parameters`` is None: a node that reads its own), then run or spin it until shutdown.
    ``on_start_error(error)``, if given, is called before the FATAL exit (to say no on a topic)."""
    rospy.init_node(name)
    try:
        node = build(private_params(parameters, name)) if parameters is not None else build()
    except START_ERRORS as error:
        if on_start_error is not None:
            on_start_error(error)
        fatal(name, error)
    try:
        if hasattr(node, "run"):
            status = node.run()
            if status:
                raise SystemExit(status)
        else:
            rospy.spin()
    except rospy.ROSInterruptException:
        pass
