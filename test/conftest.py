"""Unit tests of the core import dron_path from src/ when the catkin devel space is not sourced."""
import sys
from pathlib import Path

try:
    import dron_path  # noqa: F401  (the devel space's, which also carries the generated messages)
except ImportError:
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))
