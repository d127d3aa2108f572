"""§4.2.3's tuning experiment, Tables 4.1-4.12: sweep one PID term of one axis, fly to a target,
time the arrival.

    python -m dron_path.bench.pid_tuning --tables all [--repetitions 10] [--out results/pid_tables]
    python -m dron_path.bench.pid_tuning --tables 1 4         # Tables 4.1 and 4.4 alone
    make pid-tables

As the thesis does (§4.2.3): each table's constants as its column reads (the text says e^k from
k = -5 to 4, but the columns are e^k + 0.033 for k = -4 .. 6 in the P tables of x, z and yaw, e^k
for k = -4 .. 5 in y's P table, and e^k for k = -4 .. 10 in every I and D table); the swept axis's
later terms zero while an earlier one is swept (P with I = D = 0, I with D = 0), the other terms and
axes at Table 4.13; 10 repetitions each toward a target 3 m away along x, y or z (z from 0.5 to
3.5 m: the square has no ceiling, the drone climbs over its 3 m walls' height in the middle of the
room), or 90 degrees round for yaw.  Each repetition flies the simulated drone (pybullet, no
cameras: the simulator core, no ROS) under the same WaypointFollower as server_waypoint (but each
axis flown by its own PID: no turn-and-advance), its commands sent every 0.1 s as the drone
controller does, following ground truth plus an estimate's noise
(seeded per repetition).

The thesis's two columns, "Tiempo [s]" and "Iteraciones", keep a ratio of about 30 in every row of
every table (1542 / 51.4, 47.4 / 1.55, ...): one counts the other in thirtieths.  Read as printed,
a tuned drone would take 47 s to fly 3 m and the weakest gain 26 minutes; read as control
iterations of a 30 Hz loop (the rate of our server_waypoint and, by this ratio, of the thesis's)
and seconds, the tuned drone flies 3 m in 1.55 s and the weakest gain in 51 s, which the AR.Drone
can.  So ours: "Tiempo" is the control iterations at 30 Hz, "Iteraciones" the seconds; the tables
print ours beside the thesis's in those units.  Writes ``table_4_<n>.csv`` (first column the
constant) per table under ``--out``.
"""

import argparse
import csv
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from functools import lru_cache
from math import exp, pi
from pathlib import Path

import numpy as np
import yaml

from dron_path.ardrone import Command, DroneState
from dron_path.control.flight_phases import FlightTolerances, Phase, VelocityStage, WaypointFollower, gains_from_config
from dron_path.resources import config_path
from dron_path.sim.simulator import Simulator
from dron_path.world.maps import default_map, load_map

CONFIG_DIR = config_path()
TERMS = ("p", "i", "d")
# start pose and target per axis in the square room (x, y, z [m], yaw [rad]): §4.2.3.1-4.2.3.4
MOVES = {"x": ([1.0, 2.5, 1.0, 0.0], [4.0, 2.5, 1.0, 0.0]),
         "y": ([2.5, 1.0, 1.0, 0.0], [2.5, 4.0, 1.0, 0.0]),
         "z": ([2.5, 2.5, 0.5, 0.0], [2.5, 2.5, 3.5, 0.0]),
         "w": ([2.5, 2.5, 1.0, 0.0], [2.5, 2.5, 1.0, pi / 2])}
# Table 4.n -> (axis, term): x, y, z and yaw (w), each P, I, D (§4.2.3.1-4.2.3.4)
TABLES = {n: (axis, term) for n, (axis, term) in
          enumerate(((a, t) for a in ("x", "y", "z", "w") for t in TERMS), start=1)}


def grid(table):
    """The constants of Table 4.``table``, as its column reads: e^k + 0.033 (k = -4 .. 6) in Tables
    4.1, 4.7 and 4.10; e^k (k = -4 .. 5) in Table 4.4; e^k (k = -4 .. 10) in the I and D tables."""
    if table in (1, 7, 10):
        return [exp(k) + 0.033 for k in range(-4, 7)]
    if table == 4:
        return [exp(k) for k in range(-4, 6)]
    return [exp(k) for k in range(-4, 11)]


THESIS_ROWS = {  # Tables 4.1-4.12 as printed: (constant, Tiempo mean, sigma, Iteraciones mean, sigma)
    1: ((0.051, 1542.0, 16.0, 51.4, 0.5), (0.083, 999.0, 7.0, 33.2, 0.2), (0.168, 485.0, 1.0, 16.15, 0.05),
        (0.401, 190.4, 0.8, 6.31, 0.03), (1.033, 77.1, 1.3, 2.54, 0.04), (2.751, 61.6, 0.7, 2.02, 0.02),
        (7.422, 52.7, 0.6, 1.72, 0.02), (20.118, 47.4, 1.0, 1.55, 0.03), (54.631, 49.1, 1.1, 1.6, 0.04),
        (148.446, 48.0, 2.1, 1.57, 0.07), (403.462, 47.1, 1.5, 1.54, 0.05)),
    2: ((0.0183, 72.4, 3.5, 2.3, 0.1), (0.0497, 48.2, 3.8, 1.5, 0.1), (0.135, 48.2, 1.4, 1.58, 0.05),
        (0.367, 47.9, 1.6, 1.56, 0.05), (1.0, 47.5, 1.8, 1.55, 0.06), (2.7182, 48.0, 1.6, 1.56, 0.05),
        (7.389, 47.6, 1.6, 1.55, 0.05), (20.085, 47.4, 1.4, 1.54, 0.04), (54.598, 48.0, 2.8, 1.56, 0.09),
        (148.413, 48.1, 1.7, 1.57, 0.05), (403.428, 47.7, 1.4, 1.55, 0.04), (1096.633, 48.0, 1.5, 1.56, 0.05),
        (2980.957, 47.9, 1.4, 1.56, 0.04), (8103.083, 47.5, 1.5, 1.55, 0.04), (22026.465, 48.0, 1.1, 1.56, 0.03)),
    3: ((0.018, 72.8, 4.1, 2.3, 0.1), (0.0497, 47.8, 1.7, 1.56, 0.05), (0.135, 48.3, 1.5, 1.57, 0.05),
        (0.367, 47.2, 1.0, 1.54, 0.03), (1.0, 47.9, 1.5, 1.56, 0.05), (2.718, 48.1, 1.8, 1.57, 0.06),
        (7.389, 49.9, 2.6, 1.63, 0.08), (20.085, 48.8, 1.8, 1.59, 0.06), (54.598, 53.1, 13.6, 1.7, 0.4),
        (148.413, 49.9, 7.3, 1.6, 0.2), (403.428, 52.5, 15.8, 1.7, 0.5), (1096.633, 50.9, 7.1, 1.6, 0.2),
        (2980.957, 48.3, 1.7, 1.57, 0.05), (8103.083, 46.8, 5.5, 1.5, 0.1), (22026.465, 48.4, 1.2, 1.58, 0.04)),
    4: ((0.0183, 653.8, 698.4, 21.7, 23.3), (0.0497, 58.5, 19.9, 1.9, 0.6), (0.1353, 48.3, 1.7, 1.57, 0.05),
        (0.367, 47.5, 1.8, 1.55, 0.06), (1.0, 47.3, 1.4, 1.54, 0.04), (2.718, 47.4, 0.9, 1.54, 0.03),
        (7.389, 56.6, 12.7, 1.8, 0.4), (20.085, 3070.7, 8976.4, 102.3, 299.3), (54.598, 3147.5, 8952.1, 104.9, 298.5),
        (148.413, 3355.1, 8897.7, 111.8, 296.8)),
    5: ((0.018, 71.4, 14.3, 2.3, 0.4), (0.049, 51.7, 9.8, 1.6, 0.3), (0.135, 49.0, 2.9, 1.6, 0.09),
        (0.367, 48.3, 1.6, 1.57, 0.05), (1.0, 51.8, 10.1, 1.6, 0.3), (2.718, 50.0, 7.5, 1.6, 0.2),
        (7.389, 47.6, 1.5, 1.55, 0.05), (20.085, 80.5, 16.3, 2.6, 0.5), (54.598, 93.4, 23.2, 3.0, 0.7),
        (148.413, 83.6, 27.1, 2.7, 0.9), (403.428, 77.1, 22.8, 2.5, 0.7), (1096.633, 69.4, 22.0, 2.2, 0.7),
        (2980.957, 79.6, 21.0, 2.6, 0.7), (8103.083, 91.2, 34.6, 3.0, 1.1), (22026.465, 73.3, 23.9, 2.4, 0.7)),
    6: ((0.018, 79.1, 8.6, 2.6, 0.2), (0.049, 56.8, 10.9, 1.8, 0.3), (0.135, 61.9, 27.4, 2.0, 0.9),
        (0.367, 58.8, 15.6, 1.9, 0.5), (1.0, 59.2, 23.2, 1.9, 0.7), (2.718, 129.5, 160.2, 4.2, 5.3),
        (7.389, 131.7, 172.9, 4.3, 5.7), (20.085, 133.5, 139.8, 4.4, 4.6), (54.598, 285.7, 303.3, 9.4, 10.1),
        (148.413, 250.9, 274.5, 8.3, 9.1), (403.428, 253.5, 311.3, 8.4, 10.3), (1096.633, 479.1, 753.5, 15.9, 25.1),
        (2980.957987, 662.2, 766.5, 22.0, 25.5), (8103.083928, 123.2, 129.5, 4.0, 4.3), (22026.46579, 89.1, 49.5, 2.9, 1.6)),
    7: ((0.051, 1524.9, 13.9, 50.9, 0.3), (0.083, 990.5, 2.4, 32.99, 0.08), (0.168, 484.3, 4.7, 16.1, 0.1),
        (0.401, 246.7, 11.5, 8.2, 0.1), (1.033, 195.4, 1.3, 6.48, 0.04), (2.751, 187.2, 1.3, 6.21, 0.04),
        (7.422, 181.2, 1.9, 6.01, 0.06), (20.118, 183.1, 1.5, 6.07, 0.05), (54.631, 179.8, 4.1, 6.01, 0.04),
        (148.446, 181.3, 1.8, 6.01, 0.06), (403.462, 182.3, 2.0, 6.05, 0.06)),
    8: ((0.018, 187.1, 2.5, 6.21, 0.08), (0.049, 181.8, 1.7, 6.03, 0.05), (0.135, 182.0, 1.6, 6.03, 0.05),
        (0.367, 181.3, 3.1, 6.03, 0.07), (1.0, 181.7, 1.3, 6.02, 0.04), (2.718, 181.6, 1.4, 6.02, 0.04),
        (7.389, 182.7, 1.6, 6.06, 0.05), (20.085, 181.9, 1.6, 6.03, 0.05), (54.598, 181.7, 1.5, 6.03, 0.05),
        (148.413, 181.5, 1.5, 6.02, 0.05), (403.428, 181.3, 2.2, 6.03, 0.06), (1096.633, 181.6, 1.4, 6.02, 0.04),
        (2980.957, 181.8, 1.7, 6.03, 0.05), (8103.083, 181.8, 1.5, 6.03, 0.05), (22026.465, 181.8, 1.6, 6.03, 0.05)),
    9: ((0.018, 189.0, 4.1, 6.2, 0.1), (0.049, 197.7, 46.4, 6.5, 1.5), (0.135, 193.9, 39.1, 6.4, 1.2),
        (0.367, 201.0, 60.0, 6.6, 2.0), (1.0, 186.0, 12.0, 6.1, 0.4), (2.718, 190.0, 27.0, 6.3, 0.9),
        (7.389, 186.9, 9.5, 6.1, 0.3), (20.085, 190.7, 8.8, 6.3, 0.2), (54.598, 188.3, 10.8, 6.2, 0.3),
        (148.413, 180.8, 2.1, 5.99, 0.07), (403.428, 180.8, 3.5, 6.02, 0.05), (1096.633, 182.0, 1.2, 6.03, 0.04),
        (2980.957, 181.3, 0.4, 6.01, 0.01), (8103.083, 181.3, 1.4, 6.02, 0.04), (22026.465, 182.0, 1.2, 6.03, 0.04)),
    10: ((0.051, 1941.3, 45.7, 64.7, 1.4), (0.083, 1229.6, 6.9, 40.9, 0.2), (0.168, 593.0, 15.9, 19.7, 0.5),
        (0.401, 249.8, 2.9, 8.3, 0.09), (1.033, 95.9, 3.9, 3.1, 0.1), (2.751, 42.1, 0.9, 1.37, 0.03),
        (7.422, 34.4, 1.0, 1.11, 0.03), (20.118, 36.1, 1.4, 1.17, 0.04), (54.631, 37.6, 1.4, 1.22, 0.04),
        (148.446, 37.0, 1.1, 1.2, 0.03), (403.462, 36.8, 1.1, 1.19, 0.03)),
    11: ((0.0183, 36.1, 0.9, 1.2, 0.2), (0.0497, 36.3, 0.9, 1.18, 0.03), (0.135, 36.6, 1.1, 1.19, 0.04),
        (0.367, 36.3, 1.4, 1.18, 0.04), (1.0, 37.1, 1.5, 1.21, 0.05), (2.718, 36.6, 1.1, 1.19, 0.03),
        (7.389, 37.9, 1.2, 1.23, 0.03), (20.085, 37.5, 1.1, 1.22, 0.03), (54.598, 37.6, 0.9, 1.22, 0.02),
        (148.413, 37.0, 1.0, 1.2, 0.03), (403.428, 37.4, 0.9, 1.21, 0.03), (1096.633, 38.3, 0.7, 1.25, 0.02),
        (2980.957, 38.0, 2.0, 1.24, 0.06), (8103.083, 36.7, 2.3, 1.19, 0.08), (22026.465, 37.3, 1.1, 1.21, 0.03)),
    12: ((0.018, 35.2, 0.6, 1.14, 0.02), (0.049, 37.2, 0.6, 1.2, 0.02), (0.135, 35.8, 0.8, 1.16, 0.02),
        (0.367, 38.8, 2.4, 1.26, 0.08), (1.0, 35.6, 1.4, 1.15, 0.04), (2.718, 38.5, 4.2, 1.28, 0.08),
        (7.389, 40.2, 3.0, 1.3, 0.1), (20.085, 37.8, 1.1, 1.22, 0.03), (54.598, 38.1, 2.6, 1.23, 0.08),
        (148.413, 39.3, 7.4, 1.2, 0.2), (403.428, 37.4, 1.3, 1.21, 0.04), (1096.633, 37.2, 0.9, 1.2, 0.03),
        (2980.957, 36.6, 0.6, 1.18, 0.02), (8103.083, 37.2, 0.9, 1.2, 0.03), (22026.465, 36.9, 1.7, 1.19, 0.05)),
}


def swept_gains(table, axis, term, value):
    """Table 4.13 with ``axis``'s ``term`` set to ``value`` and its later terms zero."""
    gains = {a: dict(g) for a, g in table.items()}
    gains[axis][term] = value
    for later in TERMS[TERMS.index(term) + 1:]:
        gains[axis][later] = 0.0
    return gains_from_config(gains)


def fly_once(coverage_map, sim_config, gains, tolerances, stage, move, seed, rate=30.0, command_period=0.1,
             position_noise=0.02, yaw_noise=0.01, time_limit=120.0):
    """One repetition: (seconds to arrive or None, control iterations)."""
    start, target = (np.array(pose, dtype=float) for pose in move)
    sim = Simulator(coverage_map, dict(sim_config, seed=seed, cameras={}))
    try:
        sim.firmware.takeoff()
        while sim.state != DroneState.HOVERING:
            sim.step()
        sim.place(start[:3], start[3])
        follower = WaypointFollower(gains, tolerances, stage)
        return fly_targets(sim, follower, [(target, None)], np.random.default_rng(seed), rate, command_period,
                           position_noise, yaw_noise, time_limit)
    finally:
        sim.close()


def fly_targets(sim, follower, targets, rng, rate=30.0, command_period=0.1, position_noise=0.02, yaw_noise=0.01,
                time_limit=120.0, on_control=lambda _truth, _control: None):
    """Fly ``sim``'s drone through ``targets`` [(pose (4,), pass speed [m/s] or None to settle)] as
    server_waypoint does (its loop at ``rate`` [Hz], the drone controller's command every
    ``command_period`` [s], the estimate the truth plus ``rng``'s noise [m, rad]); ``on_control(truth,
    control)`` at each step.  (seconds to the last target or None, control iterations)."""
    began, iterations, next_control, next_command = sim.time, 0, sim.time, sim.time
    command = pending = Command()
    targets = list(targets)
    follower.set_target(*targets.pop(0))
    while sim.time - began < time_limit:
        if sim.time >= next_control:
            next_control += 1.0 / rate
            truth = sim.truth()
            estimate = np.append(truth.position + rng.normal(0, position_noise, 3), truth.rpy[2] + rng.normal(0, yaw_noise))
            control = follower.update(estimate, truth.velocity, sim.time)
            iterations += 1
            on_control(truth, control)
            if control.phase in (Phase.ARRIVED, Phase.PASSED):
                if not targets:
                    return sim.time - began, iterations
                follower.set_target(*targets.pop(0))
                continue
            pending = Command.from_twist_values(control.pitch, control.roll, control.z_velocity, control.yaw_velocity)
        if sim.time >= next_command:  # the drone controller's timer
            next_command += command_period
            command = pending
        sim.firmware.command(command)
        sim.step()
    return None, iterations


@lru_cache(maxsize=1)
def _setting():
    """(pid config, simulator config, map, tolerances, velocity stage), read once per worker process.
    Each axis is flown by its own PID, as the thesis's per-axis experiment: no turn-and-advance
    (§3.6), which would fly a 3 m move along y by turning and pitching."""
    pid_config = yaml.safe_load((CONFIG_DIR / "pid.yaml").read_text())
    sim_config = yaml.safe_load((CONFIG_DIR / "simulator.yaml").read_text())
    tolerances = replace(FlightTolerances.from_dict(pid_config.get("tolerances")), advance_distance=float("inf"))
    return pid_config, sim_config, load_map(default_map()), tolerances, \
        VelocityStage.from_dict(pid_config.get("velocity_stage"))


def _repetition(job):
    """Worker: one repetition of one constant of one table, (seconds or None, iterations)."""
    axis, term, value, seed = job
    pid_config, sim_config, coverage_map, tolerances, stage = _setting()
    gains = swept_gains(pid_config["pid"], axis, term, value)
    return fly_once(coverage_map, sim_config, gains, tolerances, stage, MOVES[axis], seed)


def sweep(table, repetitions=10, jobs=1):
    """Rows of Table 4.``table`` (constant, arrivals, iterations and seconds, mean and sigma) for
    each constant of its grid, flown ``repetitions`` times each, ``jobs`` flights at once."""
    axis, term = TABLES[table]
    values = grid(table)
    flights = [(axis, term, value, seed) for value in values for seed in range(repetitions)]
    with ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        results = list(pool.map(_repetition, flights))
    for index, value in enumerate(values):
        runs = results[index * repetitions:(index + 1) * repetitions]
        arrived = [(t, n) for t, n in runs if t is not None]
        seconds = np.array([t for t, _ in arrived]) if arrived else np.array([np.nan])
        counts = np.array([n for _, n in arrived]) if arrived else np.array([np.nan])
        yield {"constant": round(value, 4), "axis": axis, "term": term, "arrived": len(arrived),
               "repetitions": repetitions, "iterations_mean": float(np.mean(counts)),
               "iterations_sigma": float(np.std(counts)), "seconds_mean": float(np.mean(seconds)),
               "seconds_sigma": float(np.std(seconds))}


def _thesis_row(table, value):
    """The thesis's row of Table 4.``table`` whose printed constant is ``value``'s, or None."""
    for row in THESIS_ROWS[table]:
        if abs(row[0] - value) <= 0.0051 * max(1.0, value):
            return row
    return None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tables", nargs="+", default=["1"], help="table numbers 1-12 (Table 4.n) or 'all'")
    parser.add_argument("--repetitions", type=int, default=10)
    parser.add_argument("--jobs", type=int, default=1, help="flights at once")
    parser.add_argument("--out", default="results/pid_tables")
    args = parser.parse_args(argv)
    numbers = sorted(TABLES) if args.tables == ["all"] else [int(n) for n in args.tables]
    unknown = [n for n in numbers if n not in TABLES]
    if unknown:
        parser.error(f"no Table 4.{unknown[0]}: choose from 1-12 or all")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for table in numbers:
        axis, term = TABLES[table]
        print(f"\nTable 4.{table}: axis {axis}, term {term.upper()}, {args.repetitions} repetitions each; ours (thesis): "
              "control iterations at 30 Hz (its 'Tiempo') and seconds (its 'Iteraciones') to arrive, mean and sigma")
        print(f"{'constant':>10}{'arrived':>9}  {'iterations (thesis Tiempo)':>28}  {'seconds (thesis Iteraciones)':>30}")
        began = time.perf_counter()
        rows = []
        for row in sweep(table, args.repetitions, args.jobs):
            thesis = _thesis_row(table, row["constant"])
            row.update(dict(zip(("thesis_tiempo_mean", "thesis_tiempo_sigma", "thesis_iteraciones_mean",
                                 "thesis_iteraciones_sigma"), thesis[1:] if thesis else (None,) * 4)))
            rows.append(row)
            mine = (f"{row['iterations_mean']:.1f} ± {row['iterations_sigma']:.1f}",
                    f"{row['seconds_mean']:.2f} ± {row['seconds_sigma']:.2f}")
            theirs = (f"({thesis[1]:g} ± {thesis[2]:g})", f"({thesis[3]:g} ± {thesis[4]:g})") if thesis else ("", "")
            print(f"{row['constant']:>10.3f}{row['arrived']:>6}/{row['repetitions']:<2}"
                  f"  {mine[0] + ' ' + theirs[0]:>28}  {mine[1] + ' ' + theirs[1]:>30}", flush=True)
        path = out / f"table_4_{table}.csv"
        with open(path, "w", newline="") as stream:
            writer = csv.DictWriter(stream, list(rows[0]))
            writer.writeheader()
            writer.writerows(rows)
        print(f"wall time {time.perf_counter() - began:.1f} s; wrote {path}")


if __name__ == "__main__":
    main()
