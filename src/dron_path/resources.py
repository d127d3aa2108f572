"""Where the package's files (config/, launch/) are: the source tree, a devel or an install space.

In the source tree and a devel space the modules run from ``src/dron_path``, beside ``config/``; in
an install space they run from ``lib/python3/dist-packages`` and the files are in the package's
share directory, which rospkg finds on ROS_PACKAGE_PATH (rospkg is not rospy: the core stays free
of ROS's client library).
"""

from functools import lru_cache
from pathlib import Path

PACKAGE = "dron_path"


@lru_cache(maxsize=1)
def share_dir():
    """The directory holding the package's ``config/`` (raises FileNotFoundError when none does)."""
    source = Path(__file__).resolve().parents[2]
    if (source / "config").is_dir() and (source / "package.xml").is_file():
        return source
    try:
        import rospkg

        installed = Path(rospkg.RosPack().get_path(PACKAGE))
    except Exception as error:  # rospkg missing, or the package not on ROS_PACKAGE_PATH
        raise FileNotFoundError(f"{PACKAGE}'s share directory not found beside {source} nor by rospkg "
                                f"({error}); source the workspace's setup.bash") from None
    if not (installed / "config").is_dir():
        raise FileNotFoundError(f"{installed} has no config/ directory")
    return installed


def config_path(*parts):
    """A path under the package's ``config/``, e.g. ``config_path("maps", "square.yaml")``."""
    return share_dir().joinpath("config", *parts)


@lru_cache(maxsize=1)
def source_commit():
    """The git commit the package runs from ("<hash>", "<hash>+changes" with uncommitted changes to
    tracked files), or "unknown" outside a git checkout (an install space, a tarball): what a
    mission's record says produced it."""
    import subprocess

    root = share_dir()
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "--short=12", "HEAD"], capture_output=True,
                                text=True, timeout=10, check=True).stdout.strip()
        changes = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                                 capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return f"{commit}+changes" if changes else commit
