"""The mission speed benchmark: the whole chain of mission.launch on a master of its own, a fixed
short mission, and what each process costs.

It prints the real-time factor (simulated seconds the launch spanned, from /clock, over its wall
seconds) and each process's CPU seconds (user + system, from /proc/<pid>/stat) per simulated
second, and writes them as a CSV.  The mission is the same every run (setcover to 15 % of the
square map, no bag, real_time_factor 0: as fast as the machine goes) unless told otherwise, so runs
compare.  Figures, not assertions: a shared 2-core machine is noisy, so compare runs made side by
side.

With ``--missions 1 2`` it measures a machine's throughput instead: the same mission flown alone,
then two at once (each on its own master, in an interpreter of its own), and prints, side by side,
the simulated mission-seconds flown per wall second (all missions' simulated seconds over the wall
time from the first start to the last end), each mission's real-time factor and CPU per simulated
second; written to mission_throughput.csv.

    rosrun dron_path mission_bench [--method setcover] [--target 0.15] [--out results/bench]
    rosrun dron_path mission_bench --missions 1 2
"""

import argparse
import csv
import multiprocessing
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import rospy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock

from dron_path.ros.latest_message import LatestMessage, header_stamp
from dron_path.ros.launching import cpu_seconds, free_port, port_open, process_name, process_tree, start_launch, stop_launch
from dron_path.world.maps import default_map


class ClockSpan:
    """The first and last simulated time seen on /clock, and the wall times they came at."""

    def __init__(self):
        self.first = self.last = None
        self.first_wall = self.last_wall = None
        rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=1)

    def _on_clock(self, message):
        now, wall = message.clock.to_sec(), time.monotonic()
        if self.first is None:
            self.first, self.first_wall = now, wall
        self.last, self.last_wall = now, wall

    @property
    def seconds(self):
        return 0.0 if self.first is None else self.last - self.first

    @property
    def wall_seconds(self):
        """Wall time while the simulation ran (the launch's start-up and shut-down left out)."""
        return 0.0 if self.first is None else self.last_wall - self.first_wall


class EkfDrops:
    """The EKF's count of dropped measurements by source, from its last /diagnostics status: a
    chain that is fast because it drops what is late or early is not faster."""

    def __init__(self):
        self.dropped = {}
        rospy.Subscriber("/diagnostics", DiagnosticArray, self._on_diagnostics, queue_size=5)

    def _on_diagnostics(self, message):
        for status in message.status:
            if status.name.startswith("ekf_localization"):
                self.dropped = {value.key[len("dropped "):]: int(value.value) for value in status.values
                                if value.key.startswith("dropped ")}


class FixLag:
    """How late the QR fixes (/landmark_odom) come, in simulated seconds between their stamp (the
    camera frame's) and the clock when they arrive here: the camera -> tracker -> qr_marker chain's
    latency, which a faster simulation must not stretch past the EKF's max_stamp_lag.  The clock is
    the last /clock ``clock`` (a ClockSpan) heard, not rospy's time: this node starts as soon as the
    master answers, and may do so before the launch sets /use_sim_time, when rospy's time would be
    the wall clock's (a loaded machine once printed fixes 1.8e9 s late)."""

    def __init__(self, clock):
        self.lags = []
        self.clock = clock
        self.fixes = LatestMessage("/landmark_odom", Odometry, on_raw=self._on_fix)

    def _on_fix(self, raw):
        now = self.clock.last
        try:
            if now is not None:
                self.lags.append(now - header_stamp(raw))
        except ValueError:
            pass

    def summary(self):
        if not self.lags:
            return "no fixes"
        median, p95, worst = np.percentile(self.lags, [50, 95, 100])
        return f"{len(self.lags)} fixes, late by {median:.3f} s median, {p95:.3f} s 95 %, {worst:.3f} s max"


def run(method, map_name, target, record=False, timeout=900.0, period=0.5):
    """Fly one mission; returns (rows: name, cpu_s, cpu_per_sim_s; sim seconds; wall seconds; ended)."""
    port = free_port()
    results = Path(tempfile.mkdtemp(prefix="mission_bench_"))
    began = time.monotonic()
    log = results / "launch.log"
    launch, reader = start_launch(port, [f"method:={method}", f"map:={map_name}", f"target:={target}",
                                         "real_time_factor:=0", f"record:={str(record).lower()}",
                                         f"results_dir:={results}"], log)
    cpu, names, clock, drops, lag = {}, {}, None, None, None
    try:
        while launch.poll() is None and time.monotonic() - began < timeout:
            if clock is None and port_open(port):
                rospy.init_node("mission_bench", anonymous=True, disable_signals=True)
                clock = ClockSpan()
                drops, lag = EkfDrops(), FixLag(clock)
            for pid in process_tree(launch.pid):
                seconds = cpu_seconds(pid)
                name = process_name(pid)  # read each time: a child is roslaunch until it execs the node
                if seconds is not None and name is not None:
                    cpu[pid], names[pid] = seconds, name
            time.sleep(period)
        ended = "done" if launch.poll() is not None else "timed out"
    finally:
        stop_launch(launch, reader)
        if clock is not None:
            rospy.signal_shutdown("mission over")
    wall = time.monotonic() - began
    sim = clock.seconds if clock is not None else 0.0
    running = clock.wall_seconds if clock is not None else 0.0
    totals = {}
    for pid, seconds in cpu.items():
        totals[names[pid]] = totals.get(names[pid], 0.0) + seconds
    rows = sorted(((name, seconds, seconds / sim if sim > 0 else float("nan")) for name, seconds in totals.items()),
                  key=lambda row: -row[1])
    summary = next(csv.DictReader(open(results / "summary.csv")), {}) if (results / "summary.csv").exists() else {}
    if ended == "done":  # the launch ended: the mission's own word on how (failed, stopped), or that it never ran
        ended = summary.get("ended") or "no summary.csv: the mission never ran"
    return (rows, sim, wall, running, ended, summary, log, {} if drops is None else drops.dropped,
            "no fixes" if lag is None else lag.summary())


def _fly_at_once(count, method, map_name, target, timeout):
    """``count`` missions started together, each in a spawned interpreter (rospy takes one master a
    process); (their ``run`` results, wall seconds from the first start to the last end)."""
    began = time.monotonic()
    with multiprocessing.get_context("spawn").Pool(count) as pool:
        outcomes = pool.starmap(run, [(method, map_name, target, False, timeout)] * count)
    return outcomes, time.monotonic() - began


def throughput(counts, method, map_name, target, timeout):
    """For each of ``counts``, that many missions at once: a list of dicts with the missions, their
    wall seconds, simulated seconds in all, throughput (simulated s per wall s), and per mission
    real-time factor, CPU s per simulated s and how it ended."""
    measured = []
    for count in counts:
        outcomes, wall = _fly_at_once(count, method, map_name, target, timeout)
        sims = [outcome[1] for outcome in outcomes]
        cpus = [sum(row[1] for row in outcome[0]) for outcome in outcomes]
        measured.append({
            "missions": count, "wall_seconds": wall, "sim_seconds": sum(sims),
            "throughput": sum(sims) / wall if wall > 0 else 0.0,
            "real_time_factors": [outcome[1] / outcome[2] if outcome[2] > 0 else 0.0 for outcome in outcomes],
            "cpu_per_sim_second": [cpu / sim if sim > 0 else float("nan") for cpu, sim in zip(cpus, sims)],
            "ended": [outcome[4] for outcome in outcomes]})
    return measured


def print_throughput(measured, path):
    """The throughput table, and it written as CSV to ``path``."""
    print(f"\n  {'missions':>8}{'wall s':>9}{'sim s, all':>12}{'sim s / wall s':>16}   real-time factor, CPU s / sim s, "
          "ended (each mission)")
    for row in measured:
        each = "; ".join(f"{factor:.2f}, {cpu:.3f}, {ended}" for factor, cpu, ended in
                         zip(row["real_time_factors"], row["cpu_per_sim_second"], row["ended"]))
        print(f"  {row['missions']:>8}{row['wall_seconds']:>9.1f}{row['sim_seconds']:>12.1f}{row['throughput']:>16.2f}"
              f"   {each}")
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["missions", "mission", "wall_seconds", "sim_seconds", "throughput", "real_time_factor",
                         "cpu_per_sim_second", "ended"])
        for row in measured:
            for mission, (factor, cpu, ended) in enumerate(zip(row["real_time_factors"], row["cpu_per_sim_second"],
                                                               row["ended"])):
                writer.writerow([row["missions"], mission, round(row["wall_seconds"], 2), round(row["sim_seconds"], 2),
                                 round(row["throughput"], 3), round(factor, 3), round(cpu, 4), ended])
    print(f"  written to {path}")


def write_csv(path, rows, sim, wall, running, method, map_name, target):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["process", "cpu_seconds", "cpu_per_sim_second", "sim_seconds", "wall_seconds",
                         "real_time_factor", "running_real_time_factor", "method", "map", "target"])
        factor = sim / wall if wall > 0 else 0.0
        running_factor = sim / running if running > 0 else 0.0
        for name, seconds, per_sim in rows + [("total", sum(r[1] for r in rows), sum(r[1] for r in rows) / sim
                                                if sim > 0 else float("nan"))]:
            writer.writerow([name, round(seconds, 3), round(per_sim, 4), round(sim, 2), round(wall, 2), round(factor, 3),
                             round(running_factor, 3), method, map_name, target])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--method", default="setcover")
    parser.add_argument("--map", default=default_map())
    parser.add_argument("--target", type=float, default=0.15)
    parser.add_argument("--record", action="store_true", help="record the mission's bag too")
    parser.add_argument("--out", default="results/bench", help="folder for mission_bench.csv")
    parser.add_argument("--timeout", type=float, default=900.0, help="wall seconds before the mission is stopped")
    parser.add_argument("--missions", nargs="+", type=int, metavar="N",
                        help="throughput instead: N missions at once, for each N given in turn (e.g. 1 2)")
    args = parser.parse_args(rospy.myargv(argv if argv is not None else sys.argv)[1:])
    if args.missions:
        if min(args.missions) < 1:
            parser.error("--missions: each count must be at least 1")
        if args.record:
            parser.error("--missions measures the chain without its bag: leave --record out")
        measured = throughput(args.missions, args.method, args.map, args.target, args.timeout)
        print(f"\nmission bench, throughput: {args.method} on {args.map} to {100 * args.target:.0f} %, "
              f"{' then '.join(str(n) for n in args.missions)} at once")
        print_throughput(measured, Path(args.out) / "mission_throughput.csv")
        return 0 if all(ended == "done" for row in measured for ended in row["ended"]) else 1
    rows, sim, wall, running, ended, summary, log, dropped, lag = run(args.method, args.map, args.target, args.record, args.timeout)
    out = Path(args.out) / "mission_bench.csv"
    write_csv(out, rows, sim, wall, running, args.method, args.map, args.target)
    print(f"\nmission bench: {args.method} on {args.map} to {100 * args.target:.0f} % ({ended}; "
          f"{summary.get('cycles', '?')} cycles, coverage {summary.get('coverage', '?')}), log {log}")
    print(f"  sim {sim:.1f} s, wall {wall:.1f} s, real-time factor {sim / wall if wall else 0:.2f} (launch to end); "
          f"while the simulation ran {running:.1f} s wall, {sim / running if running else 0:.2f}")
    print(f"  {'process':<22}{'CPU s':>8}{'CPU s / sim s':>15}")
    for name, seconds, per_sim in rows:
        print(f"  {name:<22}{seconds:>8.1f}{per_sim:>15.3f}")
    total = sum(row[1] for row in rows)
    print(f"  {'total':<22}{total:>8.1f}{(total / sim if sim else float('nan')):>15.3f}   (2 cores: 2.0 is the machine)")
    print(f"  EKF measurements dropped: {', '.join(f'{k} {v}' for k, v in sorted(dropped.items())) or 'none'}")
    print(f"  QR fixes (simulated time from the camera frame to their arrival): {lag}")
    print(f"  written to {out}")
    return 0 if ended == "done" else 1
