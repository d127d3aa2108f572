"""The test tiers (pytest.ini): a unit test starts no master, no launch and no node; a test file
that does is marked ``system``.  Read from the sources; nothing is run."""
import ast
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent
# what only a system test does: start ROS's processes, or the package's nodes and launches
STARTS_ROS = ("rosmaster", "roslaunch", "roscore", "rostest", "own_master", "start_launch", "DEVEL_BIN", "mission.launch")


def marked_system(tree):
    for node in tree.body:
        if isinstance(node, ast.Assign) and any(getattr(t, "id", "") == "pytestmark" for t in node.targets):
            return "system" in ast.unparse(node.value)
    return False


@pytest.mark.parametrize("path", sorted(TESTS.glob("test_*.py")), ids=lambda p: p.name)
def test_a_test_that_starts_ros_is_in_the_system_tier(path):
    source = path.read_text()
    tree = ast.parse(source, str(path))
    code = "\n".join(ast.unparse(node) for node in tree.body
                     if not (isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)))
    starts = [word for word in STARTS_ROS if f"'{word}" in code or f"{word}(" in code or f"{word} " in code]
    if path.name in ("test_tiers.py", "test_defaults.py", "test_layering.py", "test_test_summary.py"):
        return  # they name these words to look for them, dump a launch file's parameters offline, or
        # name rostest's result files
    assert not starts or marked_system(tree), f"{path.name} starts {starts}: mark it pytestmark = pytest.mark.system"
