"""The package's layering (docs/design.md): which sub-package may import which, and where ROS,
pybullet and qrcode may be imported.  Read from the source with ast; nothing is imported."""
import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src" / "dron_path"
ROS_CLIENT = {"rospy", "rosgraph", "roslaunch", "rosbag", "tf2_ros", "actionlib", "cv_bridge", "message_filters"}

# sub-package -> the sub-packages it may import (the top-level modules ardrone, poses and resources
# are free for all; bench and ros sit on top and may import everything)
MAY_IMPORT = {
    "world": set(),
    "coverage": {"world"},
    "planning": {"world", "coverage"},
    "control": set(),
    "localization": set(),
    "sim": {"world", "control"},
    "mission": {"world", "coverage", "planning", "control", "localization"},
}
TOP_LEVEL = {"ardrone", "poses", "resources", "angles", "settings"}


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


def test_every_sub_package_has_a_rule():
    packages = {p.parent.name for p in SRC.glob("*/__init__.py")}
    assert packages <= set(MAY_IMPORT) | {"bench", "ros"}, packages
