"""A recorded mission's sensors replayed through the EKF core, once per setting, each against the
bag's ground truth: what robot_localization's control term and lagged-data smoothing do to the
mission's estimate, on the very same data (a flown run's error varies too much between runs to
compare two settings flown apart).

The mission's inputs are read from the bag as ekf_localization receives them (config/ekf.yaml:
odom0 /landmark_odom, odom1 /ardrone/odometry, imu0 /ardrone/imu), in the order they arrived
(the bag's receive times: a QR fix comes 15-70 ms after its camera frame), and the filter is
updated every 1 / frequency of bag time, as the node's cycle does; /server_waypoint/velocity_setpoint
is the command of the control term.  The estimate is compared with /ground_truth/state each time
the truth is recorded (100 Hz), brought into the world through the bag's world -> odom.

    rosrun dron_path ekf_replay results/<mission>/mission.bag [--settings none control smoothing both]
"""

import argparse
import sys

import numpy as np
import rosbag

from dron_path import settings
from dron_path.localization import parameters
from dron_path.localization.control import ControlInput
from dron_path.localization.ekf import STATE_SIZE, Ekf
from dron_path.localization.error_stats import position_errors, summary
from dron_path.localization.measurements import (
    IDENTITY,
    POSE_MEMBERS,
    TWIST_MEMBERS,
    covariance_matrix,
    imu_measurement,
    imu_parts,
    pose_measurement,
    restricted,
    twist_measurement,
)
from dron_path.localization.pipeline import LocalizationFilter
from dron_path.poses import rotation_matrix

SETTINGS = {  # what each setting adds to config/ekf.yaml (robot_localization's names)
    "none": {},
    "control": {"use_control": True, "control_config": [True, True, True, False, False, True],
                "acceleration_limits": [2.0, 2.0, 1.0, 0.0, 0.0, 2.0], "acceleration_gains": [1.5, 1.5, 1.5, 0.0, 0.0, 1.5],
                "control_timeout": 0.3},
    # a QR fix is 15-20 ms late at the median, 70 ms at the 95th percentile: 0.1 s of history
    # smooths those; the rare fix 0.3-0.7 s late is then corrected without re-filtering (1 s: all of them)
    "smoothing": {"smooth_lagged_data": True, "history_length": 0.1},
    "smoothing_1s": {"smooth_lagged_data": True, "history_length": 1.0},
}
SETTINGS["both"] = {**SETTINGS["control"], **SETTINGS["smoothing"]}
SETPOINT = "/server_waypoint/velocity_setpoint"
TRUTH = "/ground_truth/state"


def world_to_odom(bag):
    """(R, t) of odom in world from the bag's /tf_static (world_to_odom's transform)."""
    for _, message, _ in bag.read_messages(topics=["/tf_static"]):
        for transform in message.transforms:
            if transform.header.frame_id == "world" and transform.child_frame_id == "odom":
                r, t = transform.transform.rotation, transform.transform.translation
                return rotation_matrix((r.x, r.y, r.z, r.w)), np.array([t.x, t.y, t.z])
    raise ValueError("the bag has no world -> odom on /tf_static")


def make_filter(config, inputs):
    ekf = Ekf(covariance_matrix(config["process_noise_covariance"] or config["process_noise_covariance_diagonal"],
                                STATE_SIZE),
              covariance_matrix(config["initial_estimate_covariance"] or config["initial_estimate_covariance_diagonal"],
                                STATE_SIZE))
    timeout = config["sensor_timeout"] or 1.0 / config["frequency"]
    if config["use_control"]:
        ekf.control = ControlInput(np.asarray(config["control_config"], bool), config["control_timeout"] or timeout,
                                   config["acceleration_limits"], config["acceleration_gains"],
                                   config["deceleration_limits"] or config["acceleration_limits"],
                                   config["deceleration_gains"] or config["acceleration_gains"])
    return LocalizationFilter(ekf, timeout, config["two_d_mode"], config["max_future_stamp"], config["max_stamp_lag"],
                              config["smooth_lagged_data"], config["history_length"])


def measurements(message, sensor, world_in_odom, state, gravity):
    """The Measurements ekf_localization makes of one mission message (its three inputs' kinds)."""
    time, mask, name = message.header.stamp.to_sec(), sensor.options["_config"], sensor.name
    if sensor.kind == "imu":
        o, w, a = message.orientation, message.angular_velocity, message.linear_acceleration
        whole = imu_measurement(time, (o.x, o.y, o.z, o.w), message.orientation_covariance, (w.x, w.y, w.z),
                                message.angular_velocity_covariance, (a.x, a.y, a.z),
                                message.linear_acceleration_covariance, mask, sensor.options[
                                    "_remove_gravitational_acceleration"], IDENTITY, state[3:6], gravity, name)
        thresholds = {"_pose": sensor.options["_pose_rejection_threshold"],
                      "_twist": sensor.options["_twist_rejection_threshold"],
                      "_acceleration": sensor.options["_linear_acceleration_rejection_threshold"]}
        return [measurement for _, measurement in imu_parts(whole, thresholds)]
    out = []
    rotation, translation = world_in_odom if message.header.frame_id == "world" else (IDENTITY, np.zeros(3))
    if mask[:6].any():
        p, q = message.pose.pose.position, message.pose.pose.orientation
        pose = pose_measurement(time, (p.x, p.y, p.z), (q.x, q.y, q.z, q.w), np.reshape(message.pose.covariance, (6, 6)),
                                mask, rotation, translation, name + "_pose")
        out.append(restricted(pose, POSE_MEMBERS, sensor.options["_pose_rejection_threshold"]))
    if mask[6:12].any():
        v, w = message.twist.twist.linear, message.twist.twist.angular
        twist = twist_measurement(time, (v.x, v.y, v.z), (w.x, w.y, w.z), np.reshape(message.twist.covariance, (6, 6)),
                                  mask, IDENTITY, name + "_twist")
        out.append(restricted(twist, TWIST_MEMBERS, sensor.options["_twist_rejection_threshold"]))
    return out


def replay(path, extra):
    """Position errors [m] of the estimate against the truth over the bag, with ``extra`` over config/ekf.yaml."""
    config, inputs, _ = parameters.read({**settings.defaults("ekf.yaml"), **extra})
    by_topic = {sensor.topic: sensor for sensor in inputs}
    bag = rosbag.Bag(str(path))
    odom_in_world = world_to_odom(bag)
    world_in_odom = (odom_in_world[0].T, -odom_in_world[0].T @ odom_in_world[1])
    localization = make_filter(config, inputs)
    period, next_cycle = 1.0 / config["frequency"], None
    estimates, truths = [], []
    for topic, message, received in bag.read_messages(topics=[*by_topic, SETPOINT, TRUTH]):
        now = received.to_sec()
        if next_cycle is None:
            next_cycle = now
        while now >= next_cycle:  # the node's cycle: every queued measurement, in stamp order
            if not localization.update():
                localization.predict_to(next_cycle)
            next_cycle += period
        if topic == SETPOINT:
            if localization.ekf.control is not None:
                localization.ekf.control.set_command([message.linear.x, message.linear.y, message.linear.z,
                                                      message.angular.x, message.angular.y, message.angular.z], now)
        elif topic == TRUTH:
            if localization.ekf.initialized:
                p = message.pose.pose.position
                truths.append([p.x, p.y, p.z])
                estimates.append(odom_in_world[0] @ localization.ekf.state[:3] + odom_in_world[1])
        else:
            for measurement in measurements(message, by_topic[topic], world_in_odom, localization.ekf.state,
                                            config["gravitational_acceleration"]):
                localization.enqueue(measurement, now=now)
    if not truths:
        raise ValueError(f"{path}: no {TRUTH} while the filter ran: nothing to compare with")
    return position_errors(np.array(estimates), np.array(truths))


def main(argv=None):
    parser = argparse.ArgumentParser(prog="ekf_replay", description=__doc__.split("\n\n")[0])
    parser.add_argument("bag", help="a mission's bag (make mission records it in results/<timestamp>/)")
    parser.add_argument("--settings", nargs="+", default=list(SETTINGS), choices=list(SETTINGS),
                        help="what each adds to config/ekf.yaml: " + "; ".join(f"{k}: {v or 'nothing'}"
                                                                             for k, v in SETTINGS.items()))
    args = parser.parse_args(argv)
    print(f"ekf_replay: {args.bag} through config/ekf.yaml, position error against the ground truth [m]")
    print(f"  {'setting':<14}{'RMS':>8}{'median':>8}{'p95':>8}{'max':>8}")
    for name in args.settings:
        try:
            errors = replay(args.bag, SETTINGS[name])
        except (OSError, ValueError, rosbag.ROSBagException) as error:
            sys.exit(f"ekf_replay: {error}")
        stats = summary(errors)
        print(f"  {name:<14}{stats['rms']:>8.3f}{np.median(errors):>8.3f}{np.percentile(errors, 95):>8.3f}"
              f"{stats['max']:>8.3f}", flush=True)
    return 0
