# The thesis's square room (§4.4.2, §5.2.1): four walls of a 5 x 5 m room, 3 m high.
# 10,000 points: columns every 0.1 m along the walls, 50 points a column at z = k * 3 / 50
# (k = 0..49, so 0 to 2.94 m), stored wall after wall and bottom to top within a column.
# Wall order and corner ownership follow the thesis: wall 1 (y = 0) and wall 3 (y = 5) hold the
# corner columns, walls 2 and 4 run from 0.1 to 4.9 m between them.  The corner columns get the
# diagonal normals of §4.4.2 (the thesis writes them (+-0.5, +-0.5, 0); stored here at unit length).
#
#    3 ------- 2        y
#    |         |        ^
#    |  room   |        |
#    0 ------- 1        +--> x       (corners 0..3; walls 1: 0->1, 2: 1->2, 3: 2->3, 4: 3->0)
name: square
height: 3.0        # wall height [m]
rows: 50           # points per column; z = k * height / rows, k = 0 .. rows - 1
spacing: 0.1       # distance between columns along a wall [m] (rounded to fit each wall exactly)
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
