"""One run of a campaign, as a Dask worker does it (``execute``): its state written before and after,
the run itself a process tree of its own (an offline loop, or mission.launch on a master of its
own), stopped with it.

A run already done is not run again; a flown run interrupted before (its attempt left a record)
goes on from that record (mission.launch resume:=), so a worker killed mid-mission loses nothing
but the cycle in flight.  Nothing here imports rospy: a flown run is a roslaunch process.
"""

import csv
import json
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

from dron_path.campaign import store
from dron_path.campaign.offline import effective_config
from dron_path.campaign.orphans import PARENT
from dron_path.campaign.provenance import provenance
from dron_path.mission.log import MissionRecordError, conclude, read_record
from dron_path.ros.launching import claimed_port, master_env, stop_process_group

STOP_GRACE = 30.0  # [s] a stopped run's launch has to end after its Ctrl-C, then SIGKILL
POLL = 1.0         # [s] how often a running run looks at its process and the campaign's stop


def _guarded(command):
    """``command`` under the orphan guard (it gets SIGINT when this process dies)."""
    return [sys.executable, "-m", "dron_path.campaign.orphans", *command]


def _wait(process, timeout, stopping):
    """Wait for ``process``: 'ended', 'timed out' after ``timeout`` [s], or 'stopped' when
    ``stopping()`` says so; the process is stopped in the two latter cases."""
    deadline = time.monotonic() + timeout
    while process.poll() is None:
        if stopping():
            stop_process_group(process, STOP_GRACE)
            return "stopped"
        if time.monotonic() > deadline:
            stop_process_group(process, STOP_GRACE)
            return "timed out"
        time.sleep(POLL)
    stop_process_group(process, STOP_GRACE)  # anything it left behind
    return "ended"


def _spawn(command, log, env=None):
    env = dict(os.environ if env is None else env, **{PARENT: str(os.getpid())})
    with open(log, "a") as stream:
        return subprocess.Popen(_guarded(command), env=env, stdout=stream, stderr=subprocess.STDOUT,
                                start_new_session=True)


# An offline run takes one core: its numpy's BLAS (and OpenMP) threads are held to one as well.
ONE_CORE = {name: "1" for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}


def _offline(run, folder, attempt, stopping, save):
    process = _spawn([sys.executable, "-m", "dron_path.campaign.offline", str(folder)], folder / "offline.log",
                     dict(os.environ, **ONE_CORE))
    attempt["pid"] = process.pid
    save()
    how = _wait(process, float("inf"), stopping)
    if how != "ended":
        return how, None
    if process.returncode != 0:
        tail = (folder / "offline.log").read_text().strip().splitlines()[-1:] or ["no output"]
        return f"failed: exit {process.returncode}: {tail[0]}", None
    return "ended", json.loads((folder / "figures.json").read_text())


def _last_record(folder):
    """The latest attempt folder of a flown run holding a readable record with cycles, or None."""
    attempts = sorted(folder.glob("attempt-*"), key=lambda p: int(p.name.split("-")[1]), reverse=True)
    for candidate in attempts:
        try:
            if read_record(candidate).cycles:
                return candidate
        except MissionRecordError:
            continue
    return None


def mission_command(run, port, results_dir, resume=None):
    """roslaunch's command line for the flown ``run`` on a master at ``port``."""
    given = {"record": "false", "real_time_factor": "0", **run["arguments"]}
    arguments = [f"map:={run['map']}", f"method:={run['method']}", f"seed:={run['seed']}",
                 f"results_dir:={results_dir}", *(f"{k}:={v}" for k, v in sorted(given.items()))]
    if resume is not None:
        arguments.append(f"resume:={resume}")
    return ["roslaunch", "-p", str(port), "dron_path", "mission.launch", *arguments]


def _flown(run, folder, attempt, stopping, save):
    here = folder / f"attempt-{attempt['attempt']}"
    here.mkdir(parents=True, exist_ok=True)
    resume = _last_record(folder)
    attempt["resumed_from"] = resume.name if resume else None
    with claimed_port() as port:
        env = master_env(port)
        env["ROS_HOME"] = str(here / "ros_home")  # logs and roslaunch's state apart from other runs'
        env.pop("ROS_LOG_DIR", None)
        attempt["port"] = port
        process = _spawn(mission_command(run, port, here, resume), here / "launch.log", env)
        attempt["pid"] = process.pid
        save()  # its port and process are on record while it runs
        how = _wait(process, run["timeout"], stopping)
    if how == "stopped":
        return how, None
    done, line = conclude(here)
    with open(here / "summary.csv", newline="") as stream:
        summary = next(csv.DictReader(stream), {})
    if summary.get("ended", "").startswith("failed") or not summary.get("cycles") or how == "timed out":
        reason = f"timed out after {run['timeout']:g} s" if how == "timed out" else line
        return f"failed: {reason}", None
    if (here / "cycles.csv").exists():
        shutil.copyfile(here / "cycles.csv", folder / "cycles.csv")
    return "ended", {key: _number(value) for key, value in summary.items()}


def _number(text):
    for kind in (int, float):
        try:
            return kind(text)
        except (TypeError, ValueError):
            pass
    return None if text in ("", None) else text


def _stopping_after(event_name):
    """A callable saying whether the campaign asked its runs to stop (a Dask Event), or never."""
    if not event_name:
        return lambda: False
    from distributed import Event

    event, last = Event(event_name), [0.0, False]

    def stopping():
        if time.monotonic() - last[0] >= 2.0:  # at most every 2 s: each is a call to the scheduler
            try:
                last[:] = [time.monotonic(), event.is_set()]
            except Exception:  # the scheduler gone: go on, the run's record is kept either way
                last[0] = time.monotonic()
        return last[1]
    return stopping


def execute(run, results, stop_event=None):
    """Do the campaign run ``run`` (spec.Run.as_dict()) under ``results``; returns its record."""
    results = Path(results)
    folder = store.run_folder(results, run["id"])
    record = store.read(results, run["id"]) or {"run": run, "attempts": []}
    if record.get("state") == store.DONE:
        return record
    effective = effective_config(run) if run["kind"] == "offline" else run["arguments"]
    attempt = {"attempt": len(record["attempts"]) + 1, "host": socket.gethostname(), "worker_pid": os.getpid(),
               "began": time.time()}
    record.update(run=run, state=store.RUNNING, provenance=provenance(effective), seed=run["seed"])
    record["attempts"].append(attempt)
    store.write(results, run["id"], record)
    stopping = _stopping_after(stop_event)
    try:
        how, figures = (_offline if run["kind"] == "offline" else _flown)(
            run, folder, attempt, stopping, lambda: store.write(results, run["id"], record))
    except Exception as error:  # the run's own failure is recorded, never lost in a worker's log
        how, figures = f"failed: {type(error).__name__}: {error}", None
    attempt.update(ended=time.time(), outcome=how)
    if how == "stopped":
        record["state"] = store.RUNNING  # interrupted: the next campaign goes on from here
    elif figures is None:
        record.update(state=store.FAILED, reason=how[len("failed: "):] if how.startswith("failed: ") else how)
    else:
        record.update(state=store.DONE, figures=figures, reason=None)
    store.write(results, run["id"], record)
    return record
