"""The checks before a real drone takes off (``rosrun dron_path preflight``): each takes what was
observed for a few seconds and says passed or failed, with the reason and the fix.

Pure functions over observations; dron_path.ros.nodes.preflight gathers them from the running
driver, localization and tf.
"""

from dataclasses import dataclass

import numpy as np

from dron_path.ardrone import DroneState

LIMIT_KEYS = ("euler_angle_max", "control_vz_max", "control_yaw", "altitude_max")
LIMIT_TOLERANCE = 1e-6  # relative: a value read back through the parameter server is the same number


@dataclass(frozen=True)
class Check:
    name: str
    passed: bool
    detail: str
    fix: str = ""

    def line(self):
        """One line: PASS or FAIL, the check, what was seen, and for a failure how to fix it."""
        text = f"{'PASS' if self.passed else 'FAIL'} {self.name}: {self.detail}"
        return text if self.passed or not self.fix else f"{text} -- fix: {self.fix}"


def stamped_rate(stamps):
    """Messages per second of a stream, measured on their own stamps [s] (the publisher's clock):
    (n - 1) over the span from the first to the last.  The receiver's scheduling (a loaded machine
    delaying callbacks, a window opened mid-burst) then does not enter; 0 with fewer than two."""
    if len(stamps) < 2:
        return 0.0
    span = max(stamps) - min(stamps)
    return (len(stamps) - 1) / span if span > 0 else 0.0


def navdata_rate(rate, expected_hz):
    """``rate`` [Hz] (stamped_rate) against the expected; half of it passes."""
    return Check("navdata", rate >= 0.5 * expected_hz, f"{rate:.0f} Hz (expected {expected_hz:g} Hz)",
                 "start the driver with roslaunch dron_path ardrone_driver.launch (navdata_demo 0, realtime_navdata); "
                 "check the Wi-Fi link to the drone")


def drone_state(state):
    if state is None:
        return Check("state", False, "no navdata", "start the driver and connect to the drone's Wi-Fi")
    name = DroneState(state).name if state in DroneState._value2member_map_ else str(state)
    fix = "rostopic pub -1 /ardrone/reset std_msgs/Empty (the emergency state)" if state == DroneState.EMERGENCY \
        else "land the drone first"
    return Check("state", state == DroneState.LANDED, f"{name} (expected LANDED)", fix)


def driver_limits(driver, ours):
    """``driver``: the driver's parameters (a dict, maybe missing keys); ``ours``: config/ardrone.yaml's."""
    differing = []
    for key in LIMIT_KEYS:
        value = driver.get(key)
        if not isinstance(value, (int, float)) or abs(float(value) - float(ours[key])) > LIMIT_TOLERANCE * abs(float(ours[key])):
            differing.append(f"{key} {value} (ours {ours[key]})")
    detail = ", ".join(differing) if differing else "equal to config/ardrone.yaml"
    return Check("limits", not differing, detail,
                 "start the driver with roslaunch dron_path ardrone_driver.launch, which loads config/ardrone.yaml")


def camera(rate, expected_hz, info_ok):
    """The bottom camera's ``rate`` [Hz] (stamped_rate) against the expected, and its camera_info."""
    passed = rate >= 0.25 * expected_hz and info_ok  # streaming (a loaded machine slows it, none stops it)
    detail = f"{rate:.0f} images/s (expected {expected_hz:g}), camera_info {'ok' if info_ok else 'missing or empty'}"
    return Check("bottom camera", passed, detail,
                 "rosservice call /ardrone/setcamchannel 1 (the bottom camera), or video_channel: 1 in "
                 "config/ardrone_driver.yaml; a camera_info needs a calibration (docs/real-drone.md, 'The camera')")


def landmark(codes_read, fixes, required=True):
    """A code read and a fix from where the drone is.  A landed drone's bottom camera is a few
    centimetres off the floor and sees no whole code: lift it over one while preflight runs, or do
    not require it (the first fix comes after take-off; flight_guard guards a floor without codes)."""
    passed = codes_read > 0 and fixes > 0
    detail = f"{codes_read} code readings, {fixes} landmark fixes"
    if not passed and not required:
        return Check("floor code", True, detail + " (not required: the first fix comes after take-off)")
    return Check("floor code", passed, detail,
                 "hold the drone 0.5-1 m over a printed floor code (rosrun dron_path print_markers) while "
                 "preflight runs, in even light, with the localization running (localization.launch); or "
                 "_require_code:=false to take the first fix after take-off")


def battery(percent, threshold):
    if percent is None:
        return Check("battery", False, "no navdata", "start the driver")
    return Check("battery", percent >= threshold, f"{percent:.0f} % (at least {threshold:g} % to take off)",
                 "charge or swap the battery")


def inside_bounds(position, bounds):
    """``position`` (x, y, z) in the map's frame or None; ``bounds`` (3, 2): the flight bounds in plan
    view (the landed drone's z only has to be above the floor's)."""
    if position is None:
        return Check("estimate", False, "no estimate on odometry/filtered",
                     "start the localization (roslaunch dron_path localization.launch)")
    x, y = position[0], position[1]
    inside = bounds[0, 0] <= x <= bounds[0, 1] and bounds[1, 0] <= y <= bounds[1, 1] and np.isfinite(position).all()
    return Check("estimate", bool(inside), f"({x:.2f}, {y:.2f}) m, flight bounds x {bounds[0].tolist()} y {bounds[1].tolist()}",
                 "place the drone inside the room or tell the EKF where it stands (rviz's 2D Pose Estimate, "
                 "/initialpose; or the set_pose service)")


def transforms(missing):
    return Check("tf", not missing, "complete" if not missing else "missing " + ", ".join(missing),
                 "start world_to_odom and the EKF (localization.launch) and the driver (its camera frames)")


def publishers(found, expected):
    """Each topic of ``expected`` ({topic: how many publish it}) against ``found`` ({topic: [node, ...]},
    the master's): two dead-reckonings interleaved on one topic, or a stray publisher, fail by name."""
    wrong = {topic: sorted(found.get(topic, [])) for topic, count in expected.items()
             if len(found.get(topic, [])) != count}
    if not wrong:
        return Check("publishers", True, f"one each on {len(expected)} topics" if set(expected.values()) == {1}
                     else f"as expected on {len(expected)} topics")
    detail = "; ".join(f"{topic} has {len(nodes)} ({', '.join(nodes) or 'none'}), expected {expected[topic]}"
                       for topic, nodes in wrong.items())
    return Check("publishers", False, detail,
                 "stop the extra node or remap its topic (beside a real driver run mission.launch sim:=false: "
                 "no simulador_odometry on /ardrone/odometry); start what is missing")


def frame_parents(edges):
    """``edges``: the (parent, child, publisher) seen on /tf and /tf_static.  A frame with two parents,
    or one parent sent by two nodes (the driver's and the EKF's odom -> ardrone_base_link), jumps
    between them; each such frame fails with who sends it."""
    by_child = {}
    for parent, child, node in edges:
        by_child.setdefault(child, set()).add((parent, node))
    clashes = {child: sorted(sent) for child, sent in by_child.items() if len(sent) > 1}
    if not clashes:
        return Check("tf parents", True, f"one parent, one broadcaster for each of {len(by_child)} frames")
    detail = "; ".join(f"{child} from " + ", ".join(f"{parent} ({node})" for parent, node in sent)
                       for child, sent in sorted(clashes.items()))
    return Check("tf parents", False, detail,
                 "keep one broadcaster of each frame (beside a real driver, which owns odom -> ardrone_base_link, "
                 "run mission.launch sim:=false: the EKF then publishes odom_start -> odom above it)")


def all_passed(checks):
    return all(check.passed for check in checks)
