# The thesis's square room (config/maps/square.yaml) sampled 8 times finer in both directions: columns
# every 0.0125 m, 400 points a column; 640000 points (64 times the thesis's). For §6.2's density conjecture
# (campaigns/density.yaml, docs/reproduction.md).
name: square_0.0125
height: 3.0        # wall height [m]
rows: 400          # points per column; z = k * height / rows, k = 0 .. rows - 1
spacing: 0.0125     # distance between columns along a wall [m] (rounded to fit each wall exactly)
walls:             # the room lies on the left of from -> to; normals point into it
  - {from: [0.0, 0.0], to: [5.0, 0.0], corners: both}
  - {from: [5.0, 0.0], to: [5.0, 5.0], corners: none}
  - {from: [5.0, 5.0], to: [0.0, 5.0], corners: both}
  - {from: [0.0, 5.0], to: [0.0, 0.0], corners: none}
bounds:            # the optimizer's search box (§4.3): x, y, z [m], yaw [rad]
  x: [0.0, 5.0]
  y: [0.0, 5.0]
  z: [0.0, 3.0]
  yaw: [0.0, 6.283185307179586]
start_pose: [2.5, 0.5, 0.0, 1.5707963267948966]   # landed drone: x, y, z [m], yaw [rad]
qr_markers:        # floor landmarks carrying their own position (§4.1.2); the simulator prints them
  size: 0.3        # side of a code [m]: zbar reads it from about 0.5 to 2 m above
  grid: {spacing: 0.4, margin: 0.25}   # centres every 0.4 m from 0.25 m inside the bounds, kept inside the walls: one whole code in view from 1 m up
