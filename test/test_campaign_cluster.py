"""A campaign on a real Dask cluster: a scheduler and two workers as processes of their own on
loopback run 2 short flown missions and 6 offline runs; one worker is killed with kill -9 in the
middle of a mission, whose run goes on from its record on the other worker; a re-run does nothing."""
import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from dron_path.ros.launching import port_open, process_tree, stop_process_group

pytestmark = pytest.mark.system

ROOT = Path(__file__).resolve().parents[1]
DASK = str(Path(sys.executable).parent / "dask")
CAMPAIGN = {"seed": 5, "groups": [
    {"name": "offline", "kind": "offline", "maps": ["square"], "methods": ["Powell", "COBYLA", "greedy"],
     "replicates": 2, "config": {"optimizer": {"target": 0.3}}},  # no offline setcover: its LP costs 15 s
    {"name": "flown", "kind": "flown", "maps": ["square"], "methods": ["setcover"], "replicates": 2,
     "arguments": {"target": 0.1}, "timeout": 600}]}


def _start(command, log):
    return subprocess.Popen(command, stdout=open(log, "w"), stderr=subprocess.STDOUT, start_new_session=True)


def _record(results, run_id):
    try:
        return json.loads((results / "runs" / run_id / "run.json").read_text())
    except (OSError, ValueError):
        return None


def _flying(results):
    """(run id, its record) of a flown run whose first attempt has recorded a cycle, or None."""
    for run_id in ("flown-square-setcover-r00", "flown-square-setcover-r01"):
        record = _record(results, run_id)
        cycles = results / "runs" / run_id / "attempt-1" / "cycles.csv"
        if record and record["state"] == "running" and "port" in record["attempts"][-1] and cycles.exists() \
                and len(cycles.read_text().splitlines()) >= 2:
            return run_id, record
    return None


def _gone(pids, timeout):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        alive = [pid for pid in pids if Path(f"/proc/{pid}").exists()
                 and "Z" not in Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]]
        if not alive:
            return []
        time.sleep(0.5)
    return alive


def test_a_cluster_runs_every_run_once_and_a_killed_workers_mission_finishes_elsewhere(tmp_path):
    results = tmp_path / "results"
    path = tmp_path / "campaign.yaml"
    path.write_text(yaml.safe_dump(dict(CAMPAIGN, results=str(results))))
    scheduler_file = tmp_path / "scheduler.json"
    processes = [_start([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                         "--scheduler-file", str(scheduler_file)], tmp_path / "scheduler.log")]
    try:
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        address = json.loads(scheduler_file.read_text())["address"]
        workers = [_start([DASK, "worker", "--scheduler-file", str(scheduler_file), "--nthreads", "2", "--resources",
                           "cores=2", "--no-nanny", "--host", "127.0.0.1", "--no-dashboard"], tmp_path / f"worker{i}.log")
                   for i in range(2)]
        processes += workers
        command = [sys.executable, str(ROOT / "scripts" / "campaign"), str(path), "--scheduler", address]
        campaign = _start(command, tmp_path / "campaign.log")
        processes.append(campaign)
        deadline, flying = time.monotonic() + 400, None
        while flying is None and campaign.poll() is None and time.monotonic() < deadline:
            flying = _flying(results)
            time.sleep(0.5)
        assert flying, f"no mission got going: {(tmp_path / 'campaign.log').read_text()[-2000:]}"
        run_id, record = flying
        attempt = record["attempts"][-1]
        mission = process_tree(attempt["pid"])
        os.kill(attempt["worker_pid"], signal.SIGKILL)   # the worker flying it, by its id
        left = _gone(mission, 60)
        assert not left, f"the killed worker's mission left processes {left}"
        assert not port_open(attempt["port"]), "its master still listens"
        assert campaign.wait(900) == 0, (tmp_path / "campaign.log").read_text()[-3000:]

        with open(results / "replicates.csv", newline="") as stream:
            rows = list(csv.DictReader(stream))
        assert len(rows) == 8 and len({row["id"] for row in rows}) == 8
        assert {row["state"] for row in rows} == {"done"}, rows
        killed = _record(results, run_id)
        assert len(killed["attempts"]) == 2 and killed["attempts"][1]["resumed_from"] == "attempt-1"
        assert killed["attempts"][1]["worker_pid"] != attempt["worker_pid"]
        first = [_record(results, f"flown-square-setcover-r0{i}")["attempts"][0]["port"] for i in range(2)]
        assert first[0] != first[1], "two missions on one host shared a port"
        assert float(killed["figures"]["coverage"]) >= 0.1
        table = (results / "table.md").read_text()
        assert "| setcover | 2 of 2 |" in table and "| COBYLA | 2 of 2 |" in table

        attempts = {row["id"]: len(_record(results, row["id"])["attempts"]) for row in rows}
        again = subprocess.run(command, capture_output=True, text=True, timeout=120)
        assert again.returncode == 0, again.stderr
        assert "8 runs, 8 done before, 0 to run" in again.stdout
        assert {row["id"]: len(_record(results, row["id"])["attempts"]) for row in rows} == attempts
    finally:
        for process in reversed(processes):
            stop_process_group(process, grace=20.0)
