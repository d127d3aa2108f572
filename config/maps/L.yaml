# A corridor corner (§5.2.2, Figure 5.3): an L of two 2.5 m wide, 6 m long corridors, 3 m high,
# sampled as the square room (columns every 0.1 m, 50 points a column): 24 m of wall, 12,000 points.
# The thesis shows this map only as a figure; this geometry is ours.  Each wall owns its start
# corner; the inner corner at (2.5, 2.5) gets the diagonal normal pointing into the corridor.
#
#    5 --- 4                 y
#    |     |                 ^
#    |     3 ------- 2       |
#    |               |       +--> x
#    0 ------------- 1
name: L
height: 3.0
rows: 50
spacing: 0.1
walls:
  - {from: [0.0, 0.0], to: [6.0, 0.0]}
  - {from: [6.0, 0.0], to: [6.0, 2.5]}
  - {from: [6.0, 2.5], to: [2.5, 2.5]}
  - {from: [2.5, 2.5], to: [2.5, 6.0]}
  - {from: [2.5, 6.0], to: [0.0, 6.0]}
  - {from: [0.0, 6.0], to: [0.0, 0.0]}
bounds:
  x: [0.0, 6.0]
  y: [0.0, 6.0]
  z: [0.0, 3.0]
  yaw: [0.0, 6.283185307179586]
start_pose: [1.25, 1.25, 0.0, 0.0]
qr_markers:        # floor landmarks carrying their own position (§4.1.2); the simulator prints them
  size: 0.3        # side of a code [m]: zbar reads it from about 0.5 to 2 m above
  grid: {spacing: 0.4, margin: 0.25}   # centres every 0.4 m from 0.25 m inside the bounds, kept inside the walls: one whole code in view from 1 m up
