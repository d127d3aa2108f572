"""ardrone_tutorials' drone controller (BasicDroneController) without ROS: what to send and when.

The controller remembers the last ``SetCommand`` and sends it on a timer, only while the drone is
flying, hovering or going to hover (so a landed drone never gets /cmd_vel); takeoff is sent only
to a landed drone; land and reset (emergency) are always passed on.
"""

from dron_path.ardrone import Command, DroneState

SENDS_COMMANDS = (DroneState.FLYING, DroneState.HOVERING, DroneState.GOTO_FIX_POINT)


class DroneCommander:
    """The controller's state: the drone's status from navdata and the command to send."""

    def __init__(self):
        self.status = None
        self.command = Command()

    def on_navdata(self, state):
        """Track ``Navdata.state``; unknown values are kept as plain ints."""
        try:
            self.status = DroneState(int(state))
        except ValueError:
            self.status = int(state)

    def set_command(self, roll=0.0, pitch=0.0, yaw_velocity=0.0, z_velocity=0.0):
        """SetCommand: roll (+ left), pitch (+ forward), yaw rate (+ ccw), vertical speed, in [-1, 1].

        Raises ValueError on a non-finite value; the previous command is then kept.
        """
        self.command = Command.from_twist_values(pitch, roll, z_velocity, yaw_velocity)

    def command_to_send(self):
        """The Command for the timer to publish now, or None when the drone must not get one."""
        return self.command if self.status in SENDS_COMMANDS else None

    def may_take_off(self):
        return self.status == DroneState.LANDED
