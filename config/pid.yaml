# server_waypoint (§3.6, §4.2.4): the four PIDs and the flight phases.
pid:                 # Table 4.13 (the text of §4.2.3 picks y p = 2.718 and z d = 0; the table is kept)
  x: {p: 20.118, i: 0.135, d: 0.367}   # forward error [m] in the drone's frame -> velocity set-point [m/s] -> pitch
  y: {p: 0.367, i: 7.389, d: 0.049}    # leftward error [m] -> velocity set-point [m/s] -> roll
  z: {p: 7.422, i: 1.000, d: 0.018}    # height error [m] -> vertical speed fraction (the text picks d = 0)
  w: {p: 7.422, i: 0.0183, d: 0.018}   # heading error [rad] -> yaw rate fraction
velocity_stage:      # x and y PIDs give velocity set-points, as tum_simulator (where Table 4.13 was tuned)
                     # read cmd_vel; this stage turns them into tilt for the AR.Drone (dron_path.control.flight_phases)
  max_speed: 1.0       # [m/s] cap on the set-point
  braking: 1.0         # [m/s^2] the set-point is also capped to sqrt(2 * braking * distance left)
  approach_gain: 1.0   # [1/s] ... and to approach_gain * distance left: a smooth last approach
                       #       (z's vertical speed likewise)
  yaw_approach_gain: 1.5  # [1/s] the yaw rate is capped to this times the heading error
  time_constant: 0.3   # [s] how fast the set-point is tracked
                       # (the drone's drag and command limits are config/ardrone.yaml's)
tolerances:
  position: 0.2          # [m] arrived within this 3-D distance of the target (§3.6's 20 cm) ...
  yaw: 5.0               # [deg] ... and this heading error (§3.6's 5 degrees)
  advance_distance: 2.0  # [m] farther than this: turn to the target, then advance on pitch
  turn: 5.0              # [deg] facing the target within this counts as facing it
  slow_speed: 0.1        # [m/s] reorient and arrive only below this horizontal speed
  settle_time: 1.0       # [s] hover this long on arrival before checking again (§4.2.4)
  pass_radius: 0.3       # [m] a via point (an intermediate trajectory point given a velocity) is passed within
                         #     this 3-D distance of it, or once past it along its leg ...
  pass_yaw: 15.0         # [deg] ... with the heading within this of its yaw; nothing settles there
rate: 30.0               # [Hz] control loop, on simulated time
command_period: 0.1      # [s] the drone controller sends /cmd_vel this often (ardrone_tutorials' 100 ms)
time_limit: 120.0        # [s] a goal not reached by then aborts (GOAL_TOLERANCE_VIOLATED); a
                         #     trajectory point's time_from_start, when set, is its own limit
odometry_timeout: 0.5    # [s] no /odometry/filtered for this long during a goal: hover and abort
auto_takeoff: true       # a goal sent to a landed drone takes off first
takeoff_timeout: 20.0    # [s] to reach hover after takeoff
