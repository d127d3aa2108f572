# The offline coverage experiment of the thesis's chapter 5 (python -m dron_path.bench.coverage).
sonar:
  half_angle: 0.2617993877991494    # cone half-angle [rad] (15 deg, §4.4.1 theta)
  range: 3.0                        # cone height along the heading [m] (§4.4.1 h)
  max_incidence: 0.7853981633974483 # a point counts only if its normal is within this of head-on [rad] (45 deg, §4.4.3.2)
  occlusion: true                   # a point is seen only when the line from the drone to it meets no wall or
                                    # obstacle first; false: the thesis's model, which sees through walls (its
                                    # Tables 5.1-5.3 are compared with that; the L's and H's inner corners hide)
optimizer:
  method: Powell       # the planner: a scipy method (Powell, COBYLA, Nelder-Mead, ...), greedy or setcover (§3.7)
  maxiter: 4000        # iteration cap handed to scipy.optimize.minimize each cycle (§4.3)
  max_cycles: 500      # cycles before giving up (§4.3)
  margin: 0.0001       # a cycle gaining less than this fraction of the map is stalled: recommend_pose next (§4.3)
  diff_step: null      # [m] finite-difference step of the derivative-based methods (CG, BFGS, L-BFGS-B, TNC, SLSQP,
                       # Newton-CG, trust-*), and it over the sonar's range in yaw [rad]; null: the map's point
                       # spacing (scipy's default, ~1.5e-8, moves no cone edge across a point: every gradient is 0)
  target: 1.0          # fraction of the map to see before stopping
flight_margin:         # the optimizer node plans with a cone this much smaller than the sonar's, so a pose
  range: 0.2           # still sees what was planned when server_waypoint stops within its 0.2 m ... [m]
  angle: 0.035         # ... and the 2-3 deg it typically ends off in yaw [rad] (5 deg, the tolerance, would
                       #     halve the cone and double the poses); the map is marked with the full cone
  wall_clearance: 0.3  # goals and the routes to them keep this far from the walls and below their tops [m]
                       #     (the hull is 0.52 m wide; the H map's 1 m door leaves a 0.4 m lane)
  min_height: 0.5      # goals are flown at least this high [m] (the thesis's bounds reach the floor, where
                       #     the bottom camera sees no whole code and the estimate drifts); the optimizer
                       #     plans inside these flight bounds, so its poses are flown as planned
mission:               # the optimizer node's flight around the cycles [s of ROS time]
  goal_timeout: 180.0  # a goal (its route's poses) still running after this is cancelled, the next one planned
  takeoff_timeout: 60.0  # the mission fails when the drone has not taken off by then
  land_timeout: 30.0   # land is requested until navdata says landed, or for this long
  # faults, in s of wall time (simulated time stops with the simulator)
  server_timeout: 60.0   # a server (server_waypoint, points_acomulador) or the estimate gone this long ends the mission
  estimate_gap: 1.0      # odometry/filtered silent this long, then back from a restarted EKF: placed at its last estimate
  clock_timeout: 3.0     # simulated time standing still this long (the simulator died) ends the mission; 0 = never
sensing:               # what marks the map (dron_path.mission.flown; docs/missions.md "Sensing")
  mode: at_pose        # at_pose: the sonar's cone at each pose reached, the thesis's (§4.3) | continuous: every
                       # forward-sonar reading along the flight, from the pose at its stamp (§6.2's future work)
  stamp_tolerance: 0.05  # [s] flown, continuous: a /sonar_front reading is marked from the estimate nearest its
                       # stamp within this, else dropped and counted (the EKF's 50 Hz puts one within 10 ms)
ideal_flight:          # the ideal drone (--flight ideal, dron_path.mission.ideal_flight): its simulated time and
  speed: 0.5           # where its readings fall: [m/s] along each leg of a route (the flown velocity stage caps
  yaw_rate: 0.5        # its set-point at 1 m/s) ... [rad/s] turning ...
  sonar_rate: 10.0     # ... and [Hz] its forward sonar's readings (the simulated drone's publish_rates/sonar_front)
recommend:
  depth: 10            # breadth-first search depth over the neighbour graph, in hops (§4.4.4)
  standoff: 1.0        # distance of the recommended pose from the chosen point, along its normal [m]
candidates:            # the candidate poses of the greedy and setcover planners (dron_path.coverage.candidates)
  spacing: 0.25        # grid step in x and y [m]
  clearance: 0.3       # least distance from a wall [m]
  z_levels: [0.5, 1.0, 1.5, 2.0, 2.5]   # heights [m]
  yaw_steps: 16        # headings per full turn (22.5 deg apart)
  standoff: 1.0        # distance of the extra poses facing points no grid pose sees [m]
sweep:                 # the sweep planner (method sweep, dron_path.planning.sweep): rings of stations facing the surfaces
  standoffs: [2.5, 2.0, 1.5, 1.0, 0.6]  # [m] a station's distance off its surface: a column takes the furthest
                       #     that fits (in the flight bounds, clear of every surface, seeing its point at mid
                       #     height); further sweeps a taller band, 2 d tan(half_angle)
  spacing: 0.5         # [m] between a ring's stations (the forward sonar sweeps the stretch between them)
  overlap: 0.25        # fraction of a ring's band the next ring up shares, so the bands meet despite a flight's error
  # sensing: continuous: the tour's stations are flown in runs, passed through without stopping
  pass_speed: 0.65     # [m/s] along a run (the flown square: 0.5 -> 271 s, 0.65 -> 225 s, 0.8 misses 4 % of it);
                       #     at most half the cone's narrowest footprint (2 * 0.6 m * tan(15 deg) = 0.32 m) per
                       #     forward-sonar period (10 Hz), 1.6 m/s, so every point gets 2 readings
  run_gap: 1.0         # [m] consecutive stations of the tour at most this far apart ...
  run_turn: 90.0       # [deg] ... and turning at most this much are one run; a run ends at a stop
  run_length: 20.0     # [m] a run is at most this long (one goal of server_waypoint, within mission/goal_timeout)
planner: null          # an outside planner's own keys (method:=module:Class or an entry point's name; docs/planners.md),
                       # read strictly against its class's defaults; null: it takes them all
reading:               # how the thesis is read where it is open or says two things (dron_path.coverage.reading,
                       # docs/reproduction.md "Readings"); a switch left null takes its preset's value
  preset: ours         # ours: this package's reading; thesis: the listing's, literally (§3.7, §4.3, §4.4.3);
                       # thesis_figures: the listing's with the cone's yaw in radians, as its Figures 5.6-5.7 ran
  bounds: null         # enforced (ours): poses clipped into the bounds | ignored (thesis): evaluated as proposed
                       # (the thesis's scipy ignored minimize's bounds for Powell, Nelder-Mead and COBYLA, §4.3)
  pose_applied: null   # best (ours): the best pose the method evaluated | result (thesis): minimize's x (§3.7)
  recommend_trigger: null  # stalled_cycles (ours): recommend_pose after recommend_after cycles gaining under margin
                       # (§4.4.4) | failed_attempts (thesis): after recommend_after evaluations seeing nothing new (§3.7)
  recommend_after: null  # N of the trigger, a whole number >= 1 (ours 1; thesis 500, §3.7)
  cone_limit: null     # the cone's inequality: inclusive (ours; the listing's f <= 0, §4.4.3) | strict (§3.8.1's F < 0)
  range_limit: null    # the range: inclusive (ours) | strict (thesis: the listing's 0 < d < h, §4.4.3)
  incidence_limit: null  # the incidence: inclusive (ours) | strict (thesis: the listing's |p - 180| < 45, §4.4.3)
  yaw_units: null      # the cone reads yaw in radians (ours) | degrees (thesis: the listing's cone converts it, §4.4.3)
  start_poses: null    # ours: §4.3's 20 poses centred on the map's bounds | listing (thesis): its numbers, on any map
perturbation:          # a campaign's replicate (dron_path.planning.perturbation, docs/campaigns.md); the loop
                       # itself is deterministic, so replicates differ by a seeded perturbation this small
  seed: null           # null: the unperturbed loop (replicate 0); a whole number >= 0: the replicate's seed
  start_shift: 0.001   # [m] scipy's methods: each start pose of §4.3 moved this far, in a seeded direction
  start_turn: 0.0017453292519943296  # [rad] ... and turned this much (0.1 deg), a seeded way
  grid_shift: 1.0      # greedy, setcover: the candidate grid moved in x, y and yaw by a seeded offset of up to
                       # this fraction of its step (0: not moved)
setcover:
  time_limit: 60.0     # the integer program's time limit [s]; greedy is the fallback
  mip_gap: 0.05        # the integer program stops once its cover is within this fraction of its own lower bound
                       #     (HiGHS's mip_rel_gap; 0: proven optimal, or the time limit)
  yaw_weight: 0.3      # tour cost of a turn [m/rad]: a leg costs its length plus this times its turn
  # sensing: continuous (dron_path.planning.runs): the tour flown in runs, its poses passed through without
  # stopping but the last of each run; with at_pose, and with runs: false, it is flown pose by pose
  runs: true           # fly the tour in runs with continuous sensing; what the passes leave is covered again as a tour
  pass_speed: 0.65     # [m/s] along a run (as sweep/pass_speed: each point still gets 2 readings at 10 Hz)
  run_gap: 1.5         # [m] consecutive poses of the tour at most this far apart ...
  run_turn: 90.0       # [deg] ... and turning at most this much are one run; a run ends at a stop
  run_length: 20.0     # [m] a run is at most this long (one goal of server_waypoint, within mission/goal_timeout)
