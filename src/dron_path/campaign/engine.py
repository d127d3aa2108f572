"""The campaign's runs on Dask distributed: an embedded LocalCluster on loopback by default, or any
Dask cluster (``--scheduler``).  Each run is one task; a task needs cores (a Dask resource): an
offline run one, a flown mission ``mission_cores`` (its CPU per simulated second times its
real-time factor, flat out), so a machine flies as many missions at once as its cores carry.

A worker that dies (kill -9, a machine gone) has its tasks rescheduled by Dask's scheduler on
another worker, where the run goes on from its record (dron_path.campaign.runs).  Ctrl-C sets the
campaign's stop Event: every running run stops its process tree and stays ``running`` in its
record, to be resumed by the next invocation.
"""

import os
import signal
import sys
import threading
import time
import uuid

from distributed.diagnostics.plugin import WorkerPlugin

from dron_path.campaign import store
from dron_path.campaign.runs import execute

LOOPBACK = "127.0.0.1"
PROGRESS_PERIOD = 5.0  # [s] between progress lines when output is not a terminal
POLL = 0.5  # [s] between looks for finished runs


class EngineError(RuntimeError):
    """A cluster the campaign cannot run on; the message says what to change."""


def dashboard_available():
    try:
        import bokeh  # noqa: F401  (the dashboard's only extra)
    except ImportError:
        return False
    return True


class IgnoreInterrupt(WorkerPlugin):
    """A worker plugin: the worker process ignores SIGINT.  A terminal's Ctrl-C reaches the whole
    foreground process group, the embedded cluster's worker included; the campaign (the client)
    takes it and asks each run to stop and keep its record, which a worker killed by it could not."""

    name = "dron_path-ignore-interrupt"

    def setup(self, worker):
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)


def local_client(workers, dashboard=True):
    """A Client of an embedded LocalCluster: one worker process with ``workers`` threads and as many
    cores, everything bound to loopback (Dask runs code sent to it: nothing off this host may)."""
    from distributed import Client, LocalCluster

    cluster = LocalCluster(n_workers=1, threads_per_worker=workers, processes=True, host=LOOPBACK,
                           scheduler_port=0, resources={"cores": workers},
                           dashboard_address=f"{LOOPBACK}:0" if dashboard and dashboard_available() else None,
                           worker_dashboard_address=None, silence_logs=40)
    client = Client(cluster)
    register = getattr(client, "register_plugin", None) or client.register_worker_plugin  # 2023.5: the latter
    register(IgnoreInterrupt())
    return client


def remote_client(address, tls=None):
    """A Client of the scheduler at ``address`` (tcp:// or tls://); ``tls``: (ca, cert, key) files."""
    from distributed import Client
    from distributed.security import Security

    security = None
    if tls:
        ca, cert, key = tls
        security = Security(tls_ca_file=ca, tls_client_cert=cert, tls_client_key=key, require_encryption=True)
    return Client(address, security=security, timeout="30s")


def check_cluster(client, results):
    """Every worker offers cores and sees the results folder; returns the largest worker's cores."""
    try:
        workers = client.scheduler_info(n_workers=-1)["workers"]  # from 2025: the first 5 workers without it
    except TypeError:
        workers = client.scheduler_info()["workers"]  # older (Python 3.8's 2023.5): all of them
    if not workers:
        raise EngineError("the cluster has no workers yet: start some (docs/campaigns.md)")
    lacking = [address for address, info in workers.items() if "cores" not in (info.get("resources") or {})]
    if lacking:
        raise EngineError(f"worker(s) {', '.join(lacking)} offer no 'cores': start each with "
                          "`dask worker <scheduler> --nthreads N --resources cores=N`")
    seen = client.run(os.path.isdir, str(results))
    blind = [address for address, ok in seen.items() if not ok]
    if blind:
        raise EngineError(f"worker(s) {', '.join(blind)} do not see {results}: the results folder must be on a "
                          "file system every worker mounts at the same path")
    return max(info["resources"]["cores"] for info in workers.values())


def _line(done, running, failed, total, began, finished_recently):
    elapsed = time.monotonic() - began
    eta = "-"
    if finished_recently and done + failed < total:
        seconds = elapsed / finished_recently * (total - done - failed)
        eta = f"{seconds / 60:.0f} min" if seconds >= 90 else f"{seconds:.0f} s"
    return f"campaign: {done} done, {running} running, {failed} failed of {total}; ETA {eta}"


def _started(results, run_id, since):
    """Whether the run's record says an attempt of it began after ``since`` and runs on."""
    try:
        record = store.read(results, run_id)
    except RuntimeError:  # being rewritten this instant
        return False
    return bool(record and record.get("state") == store.RUNNING and record["attempts"]
                and record["attempts"][-1].get("began", 0) >= since and "ended" not in record["attempts"][-1])


def run_all(client, campaign, runs, flown_cores, out=sys.stdout):
    """Run ``runs`` (spec.Run) on ``client``; returns {run id: record}.  Ctrl-C stops them (each run
    keeps its record) and re-raises."""
    from distributed import Event, as_completed

    stop = f"dron_path-campaign-stop-{uuid.uuid4().hex[:8]}"
    event = Event(stop, client=client)
    futures = {}
    for index, run in enumerate(runs):
        cores = 1 if run.kind == "offline" else flown_cores
        # flown first: the long runs start early; the offline ones fill the cores left.  Within a
        # kind, in the file's order (Dask runs tasks of one priority in no set order), so a campaign
        # that puts its slow groups last has its fast ones done first
        priority = (len(runs) if run.kind == "flown" else 0) + len(runs) - index
        futures[client.submit(execute, run.as_dict(), str(campaign.results), stop, key=f"{run.id}-{uuid.uuid4().hex[:6]}",
                              pure=False, resources={"cores": cores}, priority=priority)] = run
    records, began, wall_began, failed, done = {}, time.monotonic(), time.time(), 0, 0
    terminal = out.isatty()
    pending = set(futures)
    # as_completed, not distributed.wait(timeout=): every wait that timed out left ~2.6 kB per pending
    # future behind (4.7 GB after 41 minutes of a 990-run campaign polling once a second)
    completed = as_completed(list(futures))
    last = 0.0
    try:
        while pending:
            finished = completed.next_batch(block=False) if completed.has_ready() else []
            if not finished:
                time.sleep(POLL)
            pending.difference_update(finished)
            for future in finished:
                run = futures[future]
                try:
                    record = future.result()
                except Exception as error:  # a task Dask gave up on (its worker died too often)
                    record = store.read(campaign.results, run.id) or {"run": run.as_dict(), "attempts": []}
                    record.update(state=store.FAILED, reason=f"{type(error).__name__}: {error}")
                    store.write(campaign.results, run.id, record)
                records[run.id] = record
                done += record.get("state") == store.DONE
                failed += record.get("state") != store.DONE
            if terminal or time.monotonic() - last >= PROGRESS_PERIOD or not pending:
                # read from the runs' records only for a line printed (a record per pending run)
                running = sum(_started(campaign.results, futures[future].id, wall_began) for future in pending)
                line = _line(done, running, failed, len(runs), began, done + failed)
                print(f"\r{line}   " if terminal else line, end="" if terminal and pending else "\n", file=out,
                      flush=True)
                last = time.monotonic()
    except KeyboardInterrupt:
        print("\ncampaign: stopping the running runs (each keeps its record; run the campaign again to go on)",
              file=out, flush=True)
        event.set()
        client.cancel(list(pending))  # nothing more starts; what runs hears the event and stops
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and any(_started(campaign.results, futures[f].id, wall_began)
                                                  for f in pending):
            time.sleep(0.5)
        raise
    return records
