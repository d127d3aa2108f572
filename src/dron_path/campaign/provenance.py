"""What produced a run: the package's commit, a hash of the effective configuration, the versions of
the libraries that decide its figures, and the host."""

import hashlib
import json
import platform
import socket
from importlib import metadata

from dron_path.resources import config_path, source_commit

LIBRARIES = ("scipy", "numpy", "pybullet")


def versions():
    """{library: version} of LIBRARIES and Python ("absent" for one not installed)."""
    found = {"python": platform.python_version()}
    for name in LIBRARIES:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            try:
                found[name] = __import__(name).__version__
            except (ImportError, AttributeError):
                found[name] = "absent"
    return found


def config_hash(effective):
    """16 hex digits of SHA-256 over ``effective`` (JSON, keys sorted) and every file under config/
    (a flown run reads them all: the nodes' parameters, the maps)."""
    digest = hashlib.sha256(json.dumps(effective, sort_keys=True, default=str).encode())
    for path in sorted(config_path().rglob("*")):
        if path.is_file():
            digest.update(str(path.relative_to(config_path())).encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def provenance(effective):
    return {"commit": source_commit(), "config_hash": config_hash(effective), "versions": versions(),
            "host": socket.gethostname()}
