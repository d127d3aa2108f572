"""flight_guard: the failsafes that hold /cmd_vel's last word (dron_path.control.flight_guard).

The commander (server_waypoint) publishes to ~cmd_vel; the guard passes each command on to cmd_vel
(the driver's) while nothing is wrong, and otherwise hovers, flies back inside the flight bounds,
descends to reacquire the floor codes, stops commanding or lands, as config/flight_guard.yaml says.
Listens to ardrone/navdata (state and battery, read raw), landmark_odom (the code fixes' arrival),
ardrone/odometry (the dead-reckoning's arrival: the filter's velocities), odometry/filtered
(brought into ~frame_id through tf2) and cmd_vel itself (a second publisher there
is a fault).  Publishes ~status (diagnostic_msgs/DiagnosticStatus, latched: level OK / WARN while
overriding / ERROR once the mission must end; values ``mode`` and ``final``) on each change and
every second, and ardrone/land when landing.  The geofence is the mission's flight bounds: the map's
bounds inset by config/coverage.yaml's flight_margin (wall_clearance, min_height).  Service ~reset (std_srvs/Trigger): re-arm after a
final mode, with the drone landed.  Parameters: config/flight_guard.yaml's keys, ~map (its flight
bounds are the geofence) and ~frame_id (config/nodes.yaml), ~ardrone (config/ardrone.yaml: control_vz_max).
"""
import threading

import numpy as np
import rospy
from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from std_msgs.msg import Empty
from std_srvs.srv import Trigger, TriggerResponse

from dron_path import settings
from dron_path.ardrone import DroneState, driver_params
from dron_path.control.flight_guard import Action, FlightGuard, GuardConfig
from dron_path.mission.events import GUARDED
from dron_path.ros import node
from dron_path.ros.conversions import PoseInFrame
from dron_path.ros.events import MissionEvents
from dron_path.ros.latest_message import LatestMessage
from dron_path.ros.navdata_state import NavdataState
from dron_path.ros.publisher import Publisher
from dron_path.world.maps import flight_bounds, load_map

PARAMETERS = settings.Parameters("flight_guard", files=[("flight_guard.yaml", None)],
                                 nested=[("ardrone", "ardrone.yaml")])
LAND_REPEAT = 1.0  # [s] a landing request is repeated this often until the drone is landing


def position_std(covariance):
    """The horizontal position's standard deviation [m]: the larger axis of the x-y covariance."""
    xy = np.reshape(np.asarray(covariance, dtype=float), (6, 6))[:2, :2]
    return float(np.sqrt(max(np.linalg.eigvalsh(xy)[-1], 0.0)))


class FlightGuardNode:
    def __init__(self, config):
        self.map = load_map(config["map"])
        vz_max = driver_params(config["ardrone"])["control_vz_max"] / 1000.0
        self.bounds = flight_bounds(self.map)
        guard_keys = set(settings.defaults("flight_guard.yaml")) - {"rate"}
        self.guard = FlightGuard(GuardConfig.from_dict({k: config[k] for k in guard_keys}), self.bounds, vz_max)
        self.in_frame = PoseInFrame(config["frame_id"])
        self.lock = threading.Lock()
        self.name = rospy.get_name()
        self.odometry = LatestMessage("odometry/filtered", Odometry)  # 50 Hz, read at the guard's rate
        self.last = None  # the last Decision
        self.status_at = self.land_at = -np.inf

        self.cmd_pub = Publisher("cmd_vel", Twist, queue_size=1)
        self.land_pub = Publisher("ardrone/land", Empty, queue_size=1)
        self.status_pub = Publisher("~status", DiagnosticStatus, queue_size=1, latch=True)
        self.events = MissionEvents("flight_guard")  # its mode changes, on /mission_events
        self.navdata = NavdataState(on_state=self._on_navdata)
        rospy.Subscriber("~cmd_vel", Twist, self._on_command, queue_size=1)
        rospy.Subscriber("cmd_vel", rospy.AnyMsg, self._on_driver_command, queue_size=10)
        rospy.Subscriber("landmark_odom", rospy.AnyMsg, lambda _: self._locked(self.guard.landmark), queue_size=1)
        rospy.Subscriber("ardrone/odometry", rospy.AnyMsg, lambda _: self._locked(self.guard.dead_reckoning),
                         queue_size=1)
        rospy.Service("~reset", Trigger, self._on_reset)
        rospy.Timer(rospy.Duration(1.0 / float(config["rate"])), lambda _: self.tick())
        rospy.loginfo("flight_guard: geofence %s + %g m, min battery %g %%, foreign commands: %s",
                      self.bounds[:3].round(2).tolist(), self.guard.config.geofence_margin,
                      self.guard.config.min_battery, self.guard.config.foreign_commands)

    def _locked(self, update, *args):
        with self.lock:
            update(rospy.get_time(), *args)

    # --- inputs -----------------------------------------------------------------------------------
    def _on_navdata(self, state):
        self._locked(self.guard.navdata, state, self.navdata.battery)

    def _on_command(self, twist):
        with self.lock:
            now = rospy.get_time()
            self.guard.command(now)
            decision = self._decide(now)
        if decision.action == Action.FORWARD:
            self.cmd_pub.publish(twist)

    def _on_driver_command(self, message):
        caller = message._connection_header.get("callerid", "")
        if caller and caller != self.name:
            self._locked(self.guard.foreign_command, caller)

    def _estimate(self, now):
        odometry = self.odometry.message
        if odometry is None:
            return
        try:
            x, y, z, yaw = self.in_frame.odometry(odometry)
        except ValueError as error:  # FrameError too: no estimate for the geofence this time
            rospy.logwarn_throttle(5.0, f"flight_guard: {error}")
            return
        v = odometry.twist.twist.linear
        self.guard.estimate(now, (x, y, z), yaw, (v.x, v.y, v.z), position_std(odometry.pose.covariance))

    def _on_reset(self, _request):
        with self.lock:
            done, why = self.guard.reset()
        (rospy.loginfo if done else rospy.logwarn)("flight_guard: reset: %s", why)
        self.events.send(GUARDED, "reset", why)
        return TriggerResponse(success=done, message=why)

    # --- the decision -----------------------------------------------------------------------------
    def _decide(self, now):
        decision = self.guard.decide(now)
        if self.last is None or decision.mode != self.last.mode:
            log = rospy.loginfo if decision.action == Action.FORWARD else rospy.logwarn
            log("flight_guard: %s%s", decision.mode.value, f": {decision.reason}" if decision.reason else "")
            self.events.send(GUARDED, decision.mode.value, decision.reason or decision.mode.value)
            self.status_at = -np.inf  # published on the next tick
        self.last = decision
        return decision

    def tick(self):
        with self.lock:
            now = rospy.get_time()
            self._estimate(now)
            decision = self._decide(now)
        if decision.action == Action.HOVER:
            self.cmd_pub.publish(Twist())
        elif decision.action == Action.COMMAND:
            command = Twist()
            command.linear.x, command.linear.y, command.linear.z, command.angular.z = decision.command
            self.cmd_pub.publish(command)
        elif decision.action == Action.LAND and now - self.land_at > LAND_REPEAT \
                and self.navdata.state not in (DroneState.LANDING, DroneState.LANDED):
            self.land_pub.publish(Empty())
            self.land_at = now
        if now - self.status_at >= 1.0 or now < self.status_at:
            self.status_pub.publish(self._status(decision))
            self.status_at = now

    def _status(self, decision):
        level = DiagnosticStatus.ERROR if decision.mode.final else \
            DiagnosticStatus.OK if decision.action == Action.FORWARD else DiagnosticStatus.WARN
        return DiagnosticStatus(level=level, name="flight_guard", hardware_id="ardrone",
                                message=decision.reason or decision.mode.value,
                                values=[KeyValue("mode", decision.mode.value),
                                        KeyValue("final", str(decision.mode.final).lower())])


def main():
    node.run("flight_guard", FlightGuardNode, PARAMETERS)
