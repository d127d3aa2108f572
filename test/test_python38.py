"""ROS Noetic (Ubuntu 20.04) runs Python 3.8: every module of the package parses with 3.8's grammar
(no match statements, no parenthesised context managers, ...).  ast's feature_version checks the
grammar from a newer interpreter; a python3.8 on PATH also compiles everything for real."""
import ast
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SOURCES = sorted([*ROOT.glob("src/**/*.py"), *ROOT.glob("nodes/*"), *ROOT.glob("scripts/*"), *ROOT.glob("test/*.py"),
                  *ROOT.glob("tools/*.py")])


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: str(p.relative_to(ROOT)))
def test_parses_with_python_3_8_grammar(path):
    ast.parse(path.read_text(), filename=str(path), feature_version=(3, 8))


def test_compiles_with_python_3_8_when_one_is_installed():
    python38 = shutil.which("python3.8")
    if python38 is None or subprocess.run([python38, "--version"], capture_output=True).returncode != 0:
        pytest.skip("no python3.8 on this machine (Debian 12 has 3.11); the grammar test above stands in")
    done = subprocess.run([python38, "-m", "py_compile", *map(str, SOURCES)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
