"""A campaign's folder: each run's state in ``runs/<id>/run.json``, written whole and atomically, so a
campaign stopped any way (Ctrl-C, kill -9 of a worker, a machine gone) keeps every finished run and
knows which were interrupted.

    runs/<id>/run.json      the run, its seed, provenance, attempts, state, figures
    runs/<id>/cycles.csv    every cycle (offline: written by the run; flown: the last attempt's record)
    runs/<id>/attempt-<n>/  a flown attempt's mission folder (its record, log, ROS_HOME)

States: ``running`` (an attempt started and has not ended: if nothing runs it, it was interrupted),
``done`` (the run ended and its figures are in), ``failed`` (it ended without figures: the reason).
"""

import json
import os
import tempfile
from pathlib import Path

RUNNING, DONE, FAILED = "running", "done", "failed"


def run_folder(results, run_id):
    return Path(results) / "runs" / run_id


def read(results, run_id):
    """The run's record (a dict), or None when it never started."""
    path = run_folder(results, run_id) / "run.json"
    try:
        return json.loads(path.read_text())
    except FileNotFoundError:
        return None
    except (OSError, ValueError) as error:
        raise RuntimeError(f"{path}: unreadable run record ({error}); move it away to run the run again") from None


def write(results, run_id, record):
    """Write the run's record whole (a temporary file renamed over the old one)."""
    folder = run_folder(results, run_id)
    folder.mkdir(parents=True, exist_ok=True)
    descriptor, temporary = tempfile.mkstemp(dir=folder, prefix=".run.", suffix=".json")
    with os.fdopen(descriptor, "w") as stream:
        json.dump(record, stream, indent=1, sort_keys=True)
    os.chmod(temporary, 0o644)  # mkstemp's 0600 would hide it from a cluster's other users
    os.replace(temporary, folder / "run.json")


def states(results, runs):
    """{run id: its state (None: never started)} of ``runs``."""
    found = {}
    for run in runs:
        record = read(results, run.id)
        found[run.id] = record and record.get("state")
    return found
