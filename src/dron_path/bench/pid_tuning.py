"""§4.2.3's tuning experiment: sweep one PID term of one axis, fly to a target, time the arrival.

    python -m dron_path.bench.pid_tuning --axis x --term p [--repetitions 10] [--out results/pid_tuning]

As the thesis does: gains e^k over k = -5 .. 4 for P (10 values) and k = -5 .. 9 for I and D
(15 values); the swept axis's later terms are zero while an earlier one is swept (P with I = D = 0,
I with D = 0, the others at Table 4.13); 10 repetitions each toward a target 3 m away (1.5 m for z,
the room being 3 m high; 90 deg for yaw).  Each repetition flies the simulated drone (pybullet,
no cameras) under the same WaypointFollower as server_waypoint, its commands sent every 0.1 s as
the drone controller does, following ground truth plus an estimate's noise (seeded per
repetition).  Prints the mean and standard deviation of the time [s] and control iterations to
arrive, as Tables 4.1-4.12, and writes a CSV.
"""

import argparse
import csv
import time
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
EXPONENTS = {"p": range(-5, 5), "i": range(-5, 10), "d": range(-5, 10)}
# start pose and target per axis in the square room (x, y, z [m], yaw [rad])
MOVES = {"x": ([1.0, 2.5, 1.0, 0.0], [4.0, 2.5, 1.0, 0.0]),
         "y": ([2.5, 1.0, 1.0, 0.0], [2.5, 4.0, 1.0, 0.0]),
         "z": ([2.5, 2.5, 0.75, 0.0], [2.5, 2.5, 2.25, 0.0]),
         "w": ([2.5, 2.5, 1.0, 0.0], [2.5, 2.5, 1.0, pi / 2])}
# the thesis's Table 4.1 (x, P): gain -> (time mean, sigma [s], iterations mean, sigma)
TABLE_4_1 = {0.051: (1542, 16, 51.4, 0.5), 0.083: (999, 7, 33.2, 0.2), 0.168: (485, 1, 16.15, 0.05),
             0.401: (190.4, 0.8, 6.31, 0.03), 1.033: (77.1, 1.3, 2.54, 0.04), 2.751: (61.6, 0.7, 2.02, 0.02),
             7.422: (52.7, 0.6, 1.72, 0.02), 20.118: (47.4, 1.0, 1.55, 0.03), 54.631: (49.1, 1.1, 1.60, 0.04),
             148.446: (48.0, 2.1, 1.57, 0.07), 403.462: (47.1, 1.5, 1.54, 0.05)}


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
        rng = np.random.default_rng(seed)
        follower = WaypointFollower(gains, tolerances, stage)
        follower.set_target(target)
        began, iterations, next_control, next_command = sim.time, 0, sim.time, sim.time
        command = Command()
        while sim.time - began < time_limit:
            if sim.time >= next_control:
                next_control += 1.0 / rate
                truth = sim.truth()
                estimate = np.append(truth.position + rng.normal(0, position_noise, 3), truth.rpy[2] + rng.normal(0, yaw_noise))
                control = follower.update(estimate, truth.velocity, sim.time)
                iterations += 1
                if control.phase == Phase.ARRIVED:
                    return sim.time - began, iterations
                pending = Command.from_twist_values(control.pitch, control.roll, control.z_velocity, control.yaw_velocity)
            if sim.time >= next_command:  # the drone controller's timer
                next_command += command_period
                command = pending if iterations else command
            sim.firmware.command(command)
            sim.step()
        return None, iterations
    finally:
        sim.close()


def sweep(axis, term, repetitions=10, map_name=None):
    """Rows (gain, arrivals, time mean, sigma, iterations mean, sigma) for each swept gain (on
    ``map_name``, default the shared map)."""
    pid_config = yaml.safe_load((CONFIG_DIR / "pid.yaml").read_text())
    sim_config = yaml.safe_load((CONFIG_DIR / "simulator.yaml").read_text())
    tolerances = FlightTolerances.from_dict(pid_config.get("tolerances"))
    stage = VelocityStage.from_dict(pid_config.get("velocity_stage"))
    coverage_map = load_map(map_name or default_map())
    rows = []
    for k in EXPONENTS[term]:
        value = exp(k)
        gains = swept_gains(pid_config["pid"], axis, term, value)
        runs = [fly_once(coverage_map, sim_config, gains, tolerances, stage, MOVES[axis], seed) for seed in range(repetitions)]
        arrived = [(t, n) for t, n in runs if t is not None]
        times = np.array([t for t, _ in arrived]) if arrived else np.array([np.nan])
        counts = np.array([n for _, n in arrived]) if arrived else np.array([np.nan])
        rows.append({"axis": axis, "term": term, "gain": round(value, 4), "arrived": len(arrived),
                     "repetitions": repetitions, "time_mean": float(np.mean(times)), "time_sigma": float(np.std(times)),
                     "iterations_mean": float(np.mean(counts)), "iterations_sigma": float(np.std(counts))})
        yield rows[-1]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--axis", choices=tuple(MOVES), default="x")
    parser.add_argument("--term", choices=TERMS, default="p")
    parser.add_argument("--repetitions", type=int, default=10)
    parser.add_argument("--out", default="results/pid_tuning")
    args = parser.parse_args(argv)
    thesis = TABLE_4_1 if (args.axis, args.term) == ("x", "p") else {}
    print(f"PID tuning, axis {args.axis}, term {args.term.upper()}, {args.repetitions} repetitions each "
          f"(time [s] and control iterations to arrive; Table 4.1's figures beside x/P)")
    print(f"{'gain':>10}{'arrived':>9}{'time':>9}{'sigma':>8}{'iterations':>12}{'sigma':>8}   thesis (time, sigma, iterations, sigma)")
    began = time.perf_counter()
    rows = []
    for row in sweep(args.axis, args.term, args.repetitions):
        rows.append(row)
        near = min(thesis, key=lambda g: abs(np.log(g / row["gain"]))) if thesis else None
        beside = f"   e^{round(np.log(near))}: {thesis[near]}" if near and abs(np.log(near / row["gain"])) < 0.2 else ""
        print(f"{row['gain']:>10.3f}{row['arrived']:>6}/{row['repetitions']:<2}{row['time_mean']:>9.1f}"
              f"{row['time_sigma']:>8.2f}{row['iterations_mean']:>12.1f}{row['iterations_sigma']:>8.2f}{beside}", flush=True)
    print(f"wall time {time.perf_counter() - began:.1f} s")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"pid_{args.axis}_{args.term}.csv"
    with open(path, "w", newline="") as stream:
        writer = csv.DictWriter(stream, list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
