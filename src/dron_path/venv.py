"""Finding the Python that has the package's pip-only dependencies (pybullet, plyfile).

Debian 12 refuses `pip install` into /usr/bin/python3 (PEP 668), and catkin's node wrappers run
that interpreter unless the workspace was built with another.  So the package keeps its pip-only
dependencies in a virtualenv made with --system-site-packages (it sees Debian's ROS modules, numpy
and scipy too): `rosrun dron_path install-python-deps` makes it, by default as `.venv` in the
package's source directory, or where DRON_PATH_VENV says.  A node that needs those modules and
runs elsewhere re-runs itself under that venv's interpreter.
"""

import importlib.util
import os
import sys
from pathlib import Path

from dron_path.resources import share_dir

INSTALL_COMMAND = "rosrun dron_path install-python-deps"


def venv_dir():
    """The venv: DRON_PATH_VENV, the package's .venv, or the one the install space recorded at build
    time (share/dron_path/venv_path); None when none of them exists."""
    candidates = []
    if os.environ.get("DRON_PATH_VENV"):
        candidates.append(Path(os.environ["DRON_PATH_VENV"]))
    share = share_dir()
    candidates.append(share / ".venv")
    recorded = share / "venv_path"
    if recorded.is_file():
        candidates.append(Path(recorded.read_text().strip()))
    return next((venv for venv in candidates if (venv / "bin" / "python").exists()), None)


def require(*modules):
    """Return when ``modules`` import here; else re-run this process under the venv's interpreter
    (replacing it), or exit with the command that installs them."""
    missing = [name for name in modules if importlib.util.find_spec(name) is None]
    if not missing:
        return
    venv = venv_dir()
    # a venv's bin/python is a link to the system's: being in it shows in sys.prefix, not the path
    inside = venv is not None and Path(sys.prefix).resolve() == venv.resolve()
    if venv is None or inside or os.environ.get("DRON_PATH_REEXEC"):
        raise SystemExit(f"{Path(sys.argv[0]).name}: Python modules {', '.join(missing)} are missing from "
                         f"{sys.executable}; install them with `{INSTALL_COMMAND}`")
    os.environ["DRON_PATH_REEXEC"] = "1"  # once: a venv that lacks them too ends with the message above
    python = venv / "bin" / "python"
    os.execv(str(python), [str(python), *sys.argv])
