"""Speed of the simulated AR.Drone: real-time factor with and without cameras, cost per frame.

    python -m dron_path.bench.simulator [--seconds 10] [--map square]

Flies one scripted flight (takeoff, forward legs, turns, hover) per case, side by side in one run,
rendering each camera at its rate as the bridge does when someone subscribes:
(a) bottom camera at the real drone's 60 fps and the front camera on at 15 fps, (b) both at 15 fps,
(c) cameras off (physics and the firmware model alone).  Cases (a) and (b) are run with each
renderer, the numpy ray caster (planar) and pybullet's TinyRenderer.  ROS message serialisation is
not included (the bridge adds it).
"""

import argparse
import time

import yaml

from dron_path.ardrone import Command
from dron_path.resources import config_path
from dron_path.sim.simulator import Periodic, Simulator
from dron_path.world.maps import default_map, load_map

CONFIG = config_path("simulator.yaml")
# the flight: (seconds, command) legs after takeoff
LEGS = [(2.0, Command(forward=0.4)), (1.0, Command(yaw=0.6)), (2.0, Command(forward=0.3, left=0.2)),
        (1.0, Command()), (1.0, Command(yaw=-0.6)), (2.0, Command(forward=-0.3)), (1.0, Command(up=0.3))]


def run_case(coverage_map, config, rates, renderer, seconds):
    """Fly ``seconds`` of sim time rendering camera ``name`` at ``rates[name]`` Hz; return figures."""
    config = dict(config, cameras={name: dict(spec, renderer=renderer) for name, spec in config["cameras"].items()})
    sim = Simulator(coverage_map, config)
    schedules = {name: Periodic(rate) for name, rate in rates.items()}
    render_time = {name: 0.0 for name in rates}
    frames = {name: 0 for name in rates}
    sim.firmware.takeoff()
    legs, leg_end, command = iter(LEGS * 100), 5.0, None
    began = time.perf_counter()
    while sim.time < seconds:
        if sim.time >= leg_end:
            duration, command = next(legs)
            leg_end = sim.time + duration
        if command is not None:
            sim.firmware.command(command)
        sim.step()
        for name, schedule in schedules.items():
            if schedule.due(sim.time):
                tic = time.perf_counter()
                sim.render(name)
                render_time[name] += time.perf_counter() - tic
                frames[name] += 1
    wall = time.perf_counter() - began
    sim.close()
    per_frame = {name: render_time[name] / frames[name] * 1e3 for name in rates if frames[name]}
    return sim.time / wall, per_frame


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated seconds per case")
    parser.add_argument("--map", default=default_map())
    args = parser.parse_args(argv)
    coverage_map = load_map(args.map)
    config = yaml.safe_load(CONFIG.read_text())
    cases = [("(a) bottom 60 fps + front 15 fps", {"bottom": 60.0, "front": 15.0}),
             ("(b) bottom 15 fps + front 15 fps", {"bottom": 15.0, "front": 15.0}),
             ("(c) cameras off", {})]
    print(f"Simulator speed, map {args.map}, {args.seconds:g} s of flight per case, physics at "
          f"{config['physics_rate']:g} Hz (targets: a >= 1x, b >= 3x, c hundreds of x)")
    print(f"{'case':<36}{'renderer':<10}{'real-time x':>12}{'bottom ms':>11}{'front ms':>10}")
    for label, rates in cases:
        for renderer in (("planar", "pybullet") if rates else ("-",)):
            factor, per_frame = run_case(coverage_map, config, rates, renderer if rates else "planar", args.seconds)
            bottom = f"{per_frame['bottom']:.1f}" if "bottom" in per_frame else "-"
            front = f"{per_frame['front']:.1f}" if "front" in per_frame else "-"
            print(f"{label:<36}{renderer:<10}{factor:>12.1f}{bottom:>11}{front:>10}", flush=True)


if __name__ == "__main__":
    main()
