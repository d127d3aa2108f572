# flight_guard: the failsafes that hold /cmd_vel's last word (dron_path.control.flight_guard).
# Times are seconds of ROS time (simulated time on the simulator, wall time on a real drone).
rate: 20.0                 # [Hz] how often the guard decides; an overriding command is re-sent this often
command_timeout: 1.0       # [s] the commander (server_waypoint, 10 Hz while flying) silent this long: hover
navdata_timeout: 0.5       # [s] no navdata (200 Hz; 15 Hz in navdata_demo) this long: the link is down, send nothing
recovery_hover: 1.0        # [s] navdata back: hover this long before the commander's commands pass again
navdata_end_after: 10.0    # [s] navdata silent this long: request landing and end the mission
odometry_timeout: 1.0      # [s] airborne, the dead-reckoning (the filter's velocities: simulador_odometry, 200 Hz)
                           # silent this long: hover, then recovery_hover once it is back.  Without it the filter
                           # keeps its last velocity and acceleration, and the commander chased that guess at 2 m/s.
                           # The EKF's max_stamp_lag: 0.5 s fired on a starved process (0.15 s of wall time flat out)
odometry_end_after: 10.0   # [s] the dead-reckoning silent this long while airborne: land and end the mission
min_battery: 15.0          # [%] navdata batteryPercent below this: land and end the mission (also before take-off)
foreign_commands: land     # another node publishing /cmd_vel: land (and end the mission), or yield (stop
                           # commanding and end the mission: a manual take-over with a joystick or keyboard)
landmark_timeout: 20.0     # [s] airborne without a floor-code fix this long ...
max_position_std: 2.0      # [m] ... and the estimate's horizontal position std above this: the position is lost.
                           # A normal Powell mission on the square went up to 68 s without a fix (poses above the
                           # height where codes are read) with the std at most 1.85 m, so neither fires there
reacquire_altitude: 1.0    # [m] position lost: hold position and climb or descend to this height, where the
                           # bottom camera reads the codes (at 0.5 m it sees no whole one, above 2 m it resolves none)
descent_speed: 0.3         # [m/s] ... at this vertical speed
lost_land_after: 20.0      # [s] position lost this long (back only once the std is below max_position_std: a
                           # drifted filter refuses true fixes) : land and end the mission
geofence_margin: 0.3       # [m] the estimate beyond the flight bounds (the map's, inset by config/coverage.yaml's
                           # flight_margin) by more than this: drop the commands and fly back inside
return_gain: 0.3           # [command fraction per m] the return's pull toward the bounds ...
return_damping: 0.3        # [command fraction per m/s] ... braked by the drone's speed ...
return_limit: 0.3          # [command fraction] ... each component at most this (0.3 of euler_angle_max, of control_vz_max)
