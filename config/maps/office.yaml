# An office with obstacles (ours, not the thesis's): an 8 x 6 m room, 3 m high, with two pillars,
# a free-standing partition and a low table, sampled as the thesis's rooms (columns every 0.1 m,
# 50 rows up the 3 m walls; an obstacle's faces keep that row spacing up to its own top).
#
# Schema: walls: the room's outline, one closed loop running counter-clockwise (the room on the
# left of each from -> to).  obstacles: a list of {walls: [...], height: h}, each one closed loop
# running clockwise (free space, outside it, on the left of each from -> to), height [m] when lower
# than the room (default: the room's height), inside the outline and apart from the others.  A
# low obstacle's top is not sampled (a horizontal sonar never meets it head-on); it hides the floor
# codes under it, and the downward sonar reads its top.
#
#   y
#   6 +------------------------------------------+
#     |                                          |
#   4 |              [P]          [B]            |     A, B: pillars 0.6 x 0.6 m, full height
#     |              [P]          (5.4-6.0,      |     P: partition 0.1 x 2 m, 2 m high
#     |     [A]      [P]           3.4-4.0)      |     T: table 1.2 x 0.8 m, 0.75 m high
#   2 |  (2.0-2.6)   [P]                         |
#     |              (4.0-4.1,     [ T  T ]      |
#     |  start        1.5-3.5)     (5.5-6.7,     |
#   0 +------------------------------------------+ x
#     0                                          8      the table: y 0.9-1.7
name: office
height: 3.0
rows: 50
spacing: 0.1
walls:
  - {from: [0.0, 0.0], to: [8.0, 0.0]}
  - {from: [8.0, 0.0], to: [8.0, 6.0]}
  - {from: [8.0, 6.0], to: [0.0, 6.0]}
  - {from: [0.0, 6.0], to: [0.0, 0.0]}
obstacles:
  - walls:                                   # pillar A
      - {from: [2.0, 2.0], to: [2.0, 2.6]}
      - {from: [2.0, 2.6], to: [2.6, 2.6]}
      - {from: [2.6, 2.6], to: [2.6, 2.0]}
      - {from: [2.6, 2.0], to: [2.0, 2.0]}
  - walls:                                   # pillar B
      - {from: [5.4, 3.4], to: [5.4, 4.0]}
      - {from: [5.4, 4.0], to: [6.0, 4.0]}
      - {from: [6.0, 4.0], to: [6.0, 3.4]}
      - {from: [6.0, 3.4], to: [5.4, 3.4]}
  - walls:                                   # the partition
      - {from: [4.0, 1.5], to: [4.0, 3.5]}
      - {from: [4.0, 3.5], to: [4.1, 3.5]}
      - {from: [4.1, 3.5], to: [4.1, 1.5]}
      - {from: [4.1, 1.5], to: [4.0, 1.5]}
    height: 2.0
  - walls:                                   # the table
      - {from: [5.5, 0.9], to: [5.5, 1.7]}
      - {from: [5.5, 1.7], to: [6.7, 1.7]}
      - {from: [6.7, 1.7], to: [6.7, 0.9]}
      - {from: [6.7, 0.9], to: [5.5, 0.9]}
    height: 0.75
bounds:
  x: [0.0, 8.0]
  y: [0.0, 6.0]
  z: [0.0, 3.0]
  yaw: [0.0, 6.283185307179586]
start_pose: [1.0, 1.0, 0.0, 0.0]
qr_markers:        # floor landmarks carrying their own position (§4.1.2); none under an obstacle
  size: 0.3        # side of a code [m]: zbar reads it from about 0.5 to 2 m above
  grid: {spacing: 0.4, margin: 0.25}
