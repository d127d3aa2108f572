"""A mission's bag replayed into rviz on a virtual screen (Xvfb), saved as a PNG.

Starts its own Xvfb, rosmaster (a free loopback port) and rviz with config/mission.rviz, plays the
bag with --clock, and grabs the screen ``settle`` seconds after the bag ends: the walls, the cloud
(green seen, red unseen), the poses planned and reached, the path and the drone as the mission left
them.  Each step waits for what it needs (the display's socket, the master's port, rviz's
subscriptions on the master), not for a fixed time; everything it started is stopped by its id.

    rosrun dron_path render_mission results/<timestamp>/mission.bag [--out mission.png] [--rate 20]
"""

import argparse
import subprocess
import time
from pathlib import Path

from dron_path.resources import config_path
from dron_path.ros.launching import master_env, own_master

CONFIG = config_path("mission.rviz")
DISPLAYED = {"/points_acomulador/cloud", "/points_acomulador/markers", "/optimizer/poses"}  # what the picture shows
SCREEN = "1280x800x24"
WAIT = 60.0  # [s of wall time] for Xvfb and rviz to come up on a loaded machine


def free_display():
    """An X display number nobody holds (no socket, no lock file)."""
    for number in range(99, 200):
        if not Path(f"/tmp/.X11-unix/X{number}").exists() and not Path(f"/tmp/.X{number}-lock").exists():
            return f":{number}"
    raise RuntimeError("no free X display number")


def wait_until(ready, what, timeout=WAIT):
    """Poll ``ready()`` until it is true; RuntimeError naming ``what`` after ``timeout`` [s]."""
    deadline = time.monotonic() + timeout
    while not ready():
        if time.monotonic() > deadline:
            raise RuntimeError(f"{what} not ready within {timeout:g} s")
        time.sleep(0.1)


def rviz_listening(env):
    """Whether rviz (a node named /rviz*) subscribes to every topic of config/mission.rviz's displays
    on the master of ``env``: then its displays are up, and a message played reaches them."""
    import rosgraph

    try:
        _, subscribers, _ = rosgraph.Master("/render_mission", master_uri=env["ROS_MASTER_URI"]).getSystemState()
    except OSError:
        return False
    listened = {topic for topic, nodes in subscribers if any(node.startswith("/rviz") for node in nodes)}
    return DISPLAYED <= listened


def render(bag, out, rate=20.0, settle=5.0):
    """Play ``bag`` into rviz on a virtual screen and write the picture to ``out``."""
    from PIL import ImageGrab

    display = free_display()
    processes = []
    try:
        processes.append(subprocess.Popen(["Xvfb", display, "-screen", "0", SCREEN], stderr=subprocess.DEVNULL))
        wait_until(lambda: Path(f"/tmp/.X11-unix/X{display[1:]}").exists(), f"Xvfb {display}")
        with own_master() as port:
            env = dict(master_env(port), DISPLAY=display)
            subprocess.run(["rosparam", "set", "/use_sim_time", "true"], env=env, check=True)
            processes.append(subprocess.Popen(["rviz", "-d", str(CONFIG)], env=env, stdout=subprocess.DEVNULL,
                                              stderr=subprocess.DEVNULL))
            wait_until(lambda: rviz_listening(env), "rviz")
            subprocess.run(["rosbag", "play", "--clock", "-q", "-r", str(rate), str(bag)], env=env, check=True)
            time.sleep(settle)  # rviz draws what the bag's last messages left
            ImageGrab.grab(xdisplay=display).save(out)
    finally:
        for process in reversed(processes):
            process.terminate()
        for process in processes:
            try:
                process.wait(10)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
    return out


def main(argv=None):
    parser = argparse.ArgumentParser(prog="render_mission", description=__doc__.split("\n")[0])
    parser.add_argument("bag")
    parser.add_argument("--out", default=None, help="PNG to write (default: beside the bag)")
    parser.add_argument("--rate", type=float, default=20.0, help="playback rate")
    parser.add_argument("--settle", type=float, default=5.0, help="seconds to wait after the bag before the grab")
    args = parser.parse_args(argv)
    bag = Path(args.bag).resolve()
    out = Path(args.out) if args.out else bag.with_suffix(".png")
    if not bag.is_file():  # rosbag play would play nothing, and the grab show an empty room
        raise SystemExit(f"render_mission: no bag at {bag}")
    try:
        render(bag, out, args.rate, args.settle)
    except (RuntimeError, OSError, subprocess.CalledProcessError) as error:
        raise SystemExit(f"render_mission: {error}") from None
    print(f"render_mission: wrote {out}")
