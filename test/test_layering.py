"""The package's layering (docs/design.md): which sub-package may import which, where ROS,
pybullet and qrcode may be imported, how ros/ is split (node bodies, helpers, benches), and that
nodes/ and scripts/ are shims.  Read from the source with ast; nothing is imported."""
import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "dron_path"
ROS_CLIENT = {"rospy", "rosgraph", "roslaunch", "rosbag", "tf2_ros", "actionlib", "cv_bridge", "message_filters"}

# sub-package -> the sub-packages it may import (the top-level modules ardrone, poses and resources
# are free for all; bench, campaign and ros sit on top and may import everything)
MAY_IMPORT = {
    "world": set(),
    "coverage": {"world"},
    "planning": {"world", "coverage"},
    "control": set(),
    "localization": set(),
    "sim": {"world", "control"},
    "mission": {"world", "coverage", "planning", "control", "localization"},
}
TOP_LEVEL = {"ardrone", "poses", "resources", "angles", "settings", "plots"}
# ros/: node bodies (ros.nodes), the benches that need ROS (ros.benches) and the helpers beside them;
# a helper imports neither, a node body no bench (nor another node's body)
ROS_PARTS = {"nodes": {"helpers"}, "benches": {"helpers", "benches"}, "helpers": {"helpers"}}
ROOT = SRC.parents[1]


def modules():
    return sorted(p for p in SRC.rglob("*.py"))


def imports(path):
    """The dotted names a module imports (absolute; the package uses no relative imports)."""
    names = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            assert node.level == 0, f"{path}: relative import"
            names += [f"{node.module}.{alias.name}" for alias in node.names]
    return names


def layer(path):
    relative = path.relative_to(SRC)
    return relative.parts[0] if len(relative.parts) > 1 else relative.stem


@pytest.mark.parametrize("path", modules(), ids=lambda p: str(p.relative_to(SRC)))
def test_module_respects_the_layers(path):
    own = layer(path)
    for name in imports(path):
        root = name.split(".")[0]
        where = f"{path.relative_to(SRC)} imports {name}"
        if root in ROS_CLIENT:
            assert own == "ros", f"{where}: only dron_path.ros and the nodes talk to ROS"
        if root == "pybullet" or root == "pybullet_data":
            assert own == "sim", f"{where}: only dron_path.sim may use pybullet"
        if root == "qrcode":
            assert path.name == "qr_images.py", f"{where}: only what draws or prints codes may use qrcode"
        if root != "dron_path" or name.split(".")[1] in ("msg", "srv"):
            continue
        target = name.split(".")[1]
        if own in TOP_LEVEL:
            assert target in TOP_LEVEL, f"{where}: top-level modules import no sub-package"
        elif own in MAY_IMPORT and target not in TOP_LEVEL and target != own:
            assert target in MAY_IMPORT[own], f"{where}: {own} may import only {sorted(MAY_IMPORT[own])}"


def ros_part(dotted):
    """nodes, benches or helpers: which part of ros/ ``dotted`` (dron_path.ros.<...>) is in."""
    parts = dotted.split(".")
    return parts[2] if len(parts) > 3 and parts[2] in ("nodes", "benches") else "helpers"


@pytest.mark.parametrize("path", sorted((SRC / "ros").rglob("*.py")), ids=lambda p: str(p.relative_to(SRC)))
def test_ros_is_split_into_node_bodies_helpers_and_benches(path):
    own = ros_part("dron_path." + ".".join(path.relative_to(SRC).with_suffix("").parts))
    for name in imports(path):
        if name.startswith("dron_path.ros.") and name.count(".") >= 3:
            target = ros_part(name)
            assert target in ROS_PARTS[own], f"{path.relative_to(SRC)} ({own}) imports {name} ({target})"
            if own == "nodes" and target == "nodes":
                raise AssertionError(f"{path.relative_to(SRC)}: a node body imports another's ({name})")


SHIMS = sorted([*ROOT.glob("nodes/*"), *ROOT.glob("scripts/*")])


@pytest.mark.parametrize("path", SHIMS, ids=lambda p: str(p.relative_to(ROOT)))
def test_nodes_and_scripts_are_shims_over_a_tested_function(path):
    """A node or script only imports its entry point (the venv's modules first, where it needs them)
    and calls it: its logic lives in the package, where tests reach it."""
    tree = ast.parse(path.read_text(), str(path))
    body = [node for node in tree.body if not (isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant))]
    defined = [node for node in ast.walk(tree) if isinstance(node, (ast.FunctionDef, ast.ClassDef))]
    assert not defined, f"{path.relative_to(ROOT)} defines {[d.name for d in defined]}: move it into src/dron_path"
    assert len(body) <= 6, f"{path.relative_to(ROOT)}: {len(body)} statements; a shim imports and calls main"


def test_every_sub_package_has_a_rule():
    packages = {p.parent.name for p in SRC.glob("*/__init__.py")}
    assert packages <= set(MAY_IMPORT) | {"bench", "campaign", "ros"}, packages
