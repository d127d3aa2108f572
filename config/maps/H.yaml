# Two rooms joined by a door (§5.2.3, Figure 5.4): two 4 x 5 m rooms, 3 m high, side by side with
# a 1 m thick dividing wall pierced by a 1 m wide door (the H's bar), sampled as the square room
# (columns every 0.1 m, 50 points a column): 36 m of wall, 18,000 points.  The thesis shows this
# map only as a figure; this geometry is ours.  Each wall owns its start corner.
#
#    11 ------ 10   7 ------ 6          y
#    |          |   |        |          ^
#    |          9---8        |          |
#    |          2---3        |          +--> x
#    |          |   |        |
#    0 ------- 1    4 ------ 5
name: H
height: 3.0
rows: 50
spacing: 0.1
walls:
  - {from: [0.0, 0.0], to: [4.0, 0.0]}
  - {from: [4.0, 0.0], to: [4.0, 2.0]}
  - {from: [4.0, 2.0], to: [5.0, 2.0]}
  - {from: [5.0, 2.0], to: [5.0, 0.0]}
  - {from: [5.0, 0.0], to: [9.0, 0.0]}
  - {from: [9.0, 0.0], to: [9.0, 5.0]}
  - {from: [9.0, 5.0], to: [5.0, 5.0]}
  - {from: [5.0, 5.0], to: [5.0, 3.0]}
  - {from: [5.0, 3.0], to: [4.0, 3.0]}
  - {from: [4.0, 3.0], to: [4.0, 5.0]}
  - {from: [4.0, 5.0], to: [0.0, 5.0]}
  - {from: [0.0, 5.0], to: [0.0, 0.0]}
bounds:
  x: [0.0, 9.0]
  y: [0.0, 5.0]
  z: [0.0, 3.0]
  yaw: [0.0, 6.283185307179586]
start_pose: [2.0, 2.5, 0.0, 0.0]
qr_markers:        # floor landmarks carrying their own position (§4.1.2); the simulator prints them
  size: 0.3        # side of a code [m]: zbar reads it from about 0.5 to 2 m above
  grid: {spacing: 0.4, margin: 0.25}   # centres every 0.4 m from 0.25 m inside the bounds, kept inside the walls: one whole code in view from 1 m up
