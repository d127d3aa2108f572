"""rosrun dron_path campaign <file>: run an experiment campaign (docs/campaigns.md).

    rosrun dron_path campaign campaigns/smoke.yaml                 # an embedded cluster on loopback
    rosrun dron_path campaign <file> --workers 2 --flown-at-once 1
    rosrun dron_path campaign <file> --scheduler tls://host:8786 --tls-ca-file ca.pem \\
        --tls-cert client.pem --tls-key client.key                 # a cluster of machines
    rosrun dron_path campaign <file> --table                        # only the tables, from what ran

Exits 0 when every run is done, 1 when some failed (each named with its reason), 2 for a campaign
file or a cluster it cannot use, 130 on Ctrl-C or SIGTERM (every finished run kept; run it again to
go on).
"""

import argparse
import os
import shutil
import signal
import sys
import time

from dron_path.campaign import engine, spec, store, table


def _arguments(argv):
    parser = argparse.ArgumentParser(prog="campaign", description=__doc__.split("\n")[0])
    parser.add_argument("file", help="the campaign (YAML: campaigns/*.yaml)")
    parser.add_argument("--results", help="its results folder (default: the file's results)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="the embedded cluster's cores: runs at once, an offline run taking one (default: this "
                             "machine's)")
    parser.add_argument("--flown-at-once", type=int,
                        help="flown missions at once (default: as many as the cores carry, mission_cores each)")
    parser.add_argument("--scheduler", help="a Dask scheduler's address (tcp:// or tls://) instead of the embedded cluster")
    parser.add_argument("--tls-ca-file", help="TLS: the certificate authority's certificate")
    parser.add_argument("--tls-cert", help="TLS: this client's certificate")
    parser.add_argument("--tls-key", help="TLS: this client's private key")
    parser.add_argument("--no-dashboard", action="store_true", help="no dashboard for the embedded cluster")
    parser.add_argument("--table", action="store_true", help="run nothing: write the tables from what ran")
    parser.add_argument("--groups", nargs="+", metavar="GROUP",
                        help="run only these groups' runs now (the flown ones start first otherwise); the tables "
                             "still cover every group")
    args = parser.parse_args(argv)
    tls = (args.tls_ca_file, args.tls_cert, args.tls_key)
    if any(tls) and not all(tls):
        parser.error("TLS needs all three of --tls-ca-file, --tls-cert and --tls-key")
    if args.scheduler and args.scheduler.startswith("tls://") and not all(tls):
        parser.error("a tls:// scheduler needs --tls-ca-file, --tls-cert and --tls-key (docs/campaigns.md)")
    if args.workers < 1 or (args.flown_at_once is not None and args.flown_at_once < 1):
        parser.error("--workers and --flown-at-once must be at least 1")
    return args, tls if all(tls) else None


def _flown_cores(campaign, largest, at_once):
    """Cores a flown run asks for: mission_cores (at most a worker's), or a worker's share."""
    return largest / at_once if at_once else min(campaign.mission_cores, largest)


def _throughput(records, wall):
    """Print the flown runs' simulated mission-seconds per wall second over this invocation."""
    flown = [r for r in records.values() if r["run"]["kind"] == "flown" and r.get("state") == store.DONE]
    simulated = sum(float((r.get("figures") or {}).get("sim_seconds") or 0) for r in flown)
    if flown and wall > 0:
        print(f"campaign: {len(flown)} flown run(s), {simulated:.0f} simulated mission-seconds in {wall:.0f} s of "
              f"wall time: {simulated / wall:.2f} simulated s per wall s (every run counted whole, resumed ones "
              "included)")


def stop_on_signals():
    """SIGTERM (a batch system's time limit, a plain ``kill``) stops the campaign as Ctrl-C does; so
    does SIGINT when the shell that started it in the background left it ignored (Python then
    installs no handler of its own, and the campaign could not be stopped cleanly at all)."""
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, signal.default_int_handler)


def main(argv=None):
    args, tls = _arguments(argv)
    stop_on_signals()
    try:
        campaign = spec.load(args.file, args.results)
    except spec.CampaignError as error:
        print(f"campaign: {error}", file=sys.stderr)
        return 2
    unknown = sorted(set(args.groups or ()) - {run.group for run in campaign.runs})
    if unknown:
        print(f"campaign: --groups: {campaign.path} has no group {', '.join(unknown)} (its groups: "
              f"{', '.join(dict.fromkeys(run.group for run in campaign.runs))})", file=sys.stderr)
        return 2
    results = campaign.results.resolve()
    campaign = spec.Campaign(campaign.path, results, campaign.seed, campaign.mission_cores, campaign.runs)
    results.mkdir(parents=True, exist_ok=True)
    copy = results / "campaign.yaml"
    if not copy.exists() or not copy.samefile(campaign.path):  # resuming from the copy itself
        shutil.copyfile(campaign.path, copy)
    states = store.states(results, campaign.runs)
    todo = [run for run in campaign.runs if states[run.id] != store.DONE]
    if args.groups:
        later = sum(run.group not in args.groups for run in todo)
        todo = [run for run in todo if run.group in args.groups]
        print(f"campaign: --groups {' '.join(args.groups)}: {later} runs of the other groups left for later")
    interrupted = sum(states[run.id] == store.RUNNING for run in todo)
    print(f"campaign {campaign.path}: {len(campaign.runs)} runs, {len(campaign.runs) - len(todo)} done before, "
          f"{len(todo)} to run ({interrupted} interrupted, to resume); results in {results}")
    if todo and not args.table:
        try:
            client = engine.remote_client(args.scheduler, tls) if args.scheduler else \
                engine.local_client(args.workers, not args.no_dashboard)
        except (OSError, ValueError, TimeoutError) as error:
            print(f"campaign: cannot reach the Dask scheduler {args.scheduler}: {error}", file=sys.stderr)
            return 2
        try:
            largest = engine.check_cluster(client, results)
            flown = _flown_cores(campaign, largest, args.flown_at_once)
            dashboard = client.dashboard_link if (args.scheduler or engine.dashboard_available()) \
                and not args.no_dashboard else None
            print(f"campaign: Dask {client.scheduler.address}; dashboard: "
                  + (dashboard or "off (pip install bokeh for it)")
                  + f"; a flown mission takes {flown:g} of {largest:g} cores a worker has")
            began = time.monotonic()
            records = engine.run_all(client, campaign, todo, flown)
            _throughput(records, time.monotonic() - began)
        except engine.EngineError as error:
            print(f"campaign: {error}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            table.write(results, campaign.runs)
            print(f"campaign: stopped; finished runs kept in {results}", file=sys.stderr)
            return 130
        finally:
            cluster = getattr(client, "cluster", None)
            client.close()
            if cluster is not None:
                cluster.close()
    text = table.write(results, campaign.runs)
    print(text)
    chosen = [run for run in campaign.runs if not args.groups or run.group in args.groups]
    records = {run.id: store.read(results, run.id) or {} for run in chosen}
    failed = [(run_id, record.get("reason") or "never ran") for run_id, record in records.items()
              if record.get("state") != store.DONE]
    for run_id, reason in failed:
        print(f"campaign: {run_id}: {reason}", file=sys.stderr)
    print(f"campaign: {len(chosen) - len(failed)} of {len(chosen)} runs done"
          + (f" (of the groups {' '.join(args.groups)})" if args.groups else "")
          + f"; replicates.csv, table.md and the plots in {results}")
    return 1 if failed else 0
