"""Every default once: each sits in config/*.yaml, no launch file restates one (compared on
``roslaunch --dump-params`` of every launch file, under the argument values that change what it
starts), and no node body or bench falls back on a value of its own (read from the source with ast).

The exceptions are the packages we stand in for: the EKF runs on config/ekf.yaml, the thesis's
mission configuration over robot_localization's defaults (config/robot_localization.yaml); the C++
tracker keeps lagadic's defaults in its code (docs/design.md, "Parameters")."""
import ast
import importlib
import math
import subprocess
from pathlib import Path

import pytest
import yaml

from dron_path import settings

ROOT = Path(__file__).resolve().parents[1]
NODES = ("optimizer", "points_acomulador", "server_waypoint", "flight_guard", "preflight", "pybullet_bridge",
         "qr_marker", "simulador_odometry", "world_to_odom", "driver_check")
# each launch file, with the argument values under which it starts other nodes or sets other parameters
LAUNCHES = [(path.name, ()) for path in sorted((ROOT / "launch").glob("*.launch"))] + [
    ("mission.launch", ("sim:=false",)), ("simulator.launch", ("clock:=wall", "ground_truth:=false")),
    ("mission.launch", ("map:=L", "method:=greedy", "target:=0.5", "results_dir:=/tmp/somewhere"))]
EKF_MISSION_KEYS = set(settings.defaults("ekf.yaml"))


def node_defaults(node):
    """The node's defaults, as its parameter mechanism assembles them."""
    pytest.importorskip("dron_path.msg", reason="the catkin devel space is not sourced")
    if node == "ekf_localization":
        return settings.defaults("robot_localization.yaml")
    return importlib.import_module(f"dron_path.ros.nodes.{node}").PARAMETERS.defaults()


def equal(a, b):
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12)
    return a == b


def restated(params, node):
    """The ``(key, value)`` pairs of ``params`` (a node's, '/'-joined below it) equal to its defaults."""
    defaults, found = node_defaults(node), []
    for key, value in params.items():
        if node == "ekf_localization" and key.split("/")[0] in EKF_MISSION_KEYS:
            continue  # config/ekf.yaml: the mission's configuration, a file of its own
        default = defaults
        for part in key.split("/"):
            default = default.get(part) if isinstance(default, dict) else None
        if default is not None and not isinstance(default, dict) and equal(value, default):
            found.append((key, value))
    return found


@pytest.mark.parametrize("launch, args", LAUNCHES, ids=lambda x: " ".join(x) if isinstance(x, tuple) else x)
def test_no_launch_file_restates_a_default(launch, args):
    pytest.importorskip("roslaunch", reason="no ROS")
    done = subprocess.run(["roslaunch", "--dump-params", str(ROOT / "launch" / launch), *args], capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    dumped = yaml.safe_load(done.stdout) or {}
    by_node = {}
    for name, value in dumped.items():
        node, _, key = name.lstrip("/").partition("/")
        if key:
            by_node.setdefault(node, {})[key] = value
    offending = {node: restated(params, node) for node, params in by_node.items()
                 if node in NODES + ("ekf_localization",)}
    offending = {node: pairs for node, pairs in offending.items() if pairs}
    assert not offending, f"{launch} {' '.join(args)} restates the defaults of {offending}: pass only what differs"


def default_fallbacks(path):
    """Calls in ``path`` that supply a default of their own for a parameter: rospy.get_param("~x", d),
    and params.get("x", d) / config.get("x", d) on a node's parameters."""
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)):
            continue
        name, owner = node.func.attr, node.func.value
        literal = node.args[0].value if node.args and isinstance(node.args[0], ast.Constant) else None
        whole = literal == "~"  # the whole private namespace, {} when none: no default of a parameter
        if name == "get_param" and len(node.args) + len(node.keywords) >= 2 and not str(literal).startswith("/") \
                and not whole:
            found.append(f"line {node.lineno}: rospy.get_param({literal!r}, <default>)")
        if name == "get" and len(node.args) == 2 and isinstance(owner, ast.Name) \
                and owner.id in ("params", "config", "own", "given"):
            found.append(f"line {node.lineno}: {owner.id}.get({literal!r}, <default>)")
    return found


@pytest.mark.parametrize("path", sorted([*(ROOT / "src/dron_path/ros").rglob("*.py")]),
                         ids=lambda p: str(p.relative_to(ROOT / "src/dron_path/ros")))
def test_no_node_or_bench_falls_back_on_a_default_of_its_own(path):
    assert not default_fallbacks(path), f"{path.name}: {default_fallbacks(path)}; put the default in config/"


@pytest.mark.parametrize("node", NODES)
def test_each_node_reads_its_section_and_files_strictly(node):
    """Its section of config/nodes.yaml is its own, and an unknown key is refused by name."""
    node_defaults(node)  # skips without the devel space
    parameters = importlib.import_module(f"dron_path.ros.nodes.{node}").PARAMETERS
    assert parameters.own == node
    with pytest.raises(settings.ConfigError, match=f"{node}: unknown parameter.*no_such_key"):
        parameters.read({"no_such_key": 1}, node)


def literal_values(text):
    """The values written literally (not *references) in a YAML file's ``key: value`` lines."""
    values = []
    for line in text.splitlines():
        content = line.split(" #", 1)[0].strip()
        if ":" in content and not content.startswith(("#", "-")):
            value = content.split(":", 1)[1].strip()
            if value.startswith("&"):
                value = value.split(" ", 1)[1] if " " in value else ""
            if value and not value.startswith("*"):
                values.append(value)
    return values


def test_every_key_of_nodes_yaml_is_commented_or_a_reference():
    for line in (ROOT / "config" / "nodes.yaml").read_text().splitlines():
        content = line.strip()
        if not content or content.startswith(("#", "- ")) or content.endswith((":", "{}")):
            continue
        assert "#" in content or content.split(":", 1)[1].strip().startswith("*"), \
            f"config/nodes.yaml: {line!r} says neither its unit and meaning nor which shared value it takes"


def test_the_shared_values_are_each_written_once():
    values = literal_values((ROOT / "config" / "nodes.yaml").read_text())
    for key, value in settings.defaults("nodes.yaml")["shared"].items():
        if value:  # "" (no resume) is written once too, but so is every other empty string
            assert values.count(str(value)) == 1, f"shared {key}: {value!r} written {values.count(str(value))} times"
