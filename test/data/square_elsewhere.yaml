# The thesis's square room with the drone switched on elsewhere than the map's start pose (at
# (1.5, 2.5) facing +x, where square.yaml says (2.5, 0.5) facing +y): test/placed_mission.launch
# starts the simulated drone here and tells the localization with /initialpose.
name: square
height: 3.0
rows: 50
spacing: 0.1
walls:
  - {from: [0.0, 0.0], to: [5.0, 0.0], corners: both}
  - {from: [5.0, 0.0], to: [5.0, 5.0], corners: none}
  - {from: [5.0, 5.0], to: [0.0, 5.0], corners: both}
  - {from: [0.0, 5.0], to: [0.0, 0.0], corners: none}
bounds:
  x: [0.0, 5.0]
  y: [0.0, 5.0]
  z: [0.0, 3.0]
  yaw: [0.0, 6.283185307179586]
start_pose: [1.5, 2.5, 0.0, 0.0]
qr_markers:
  size: 0.3
  grid: {spacing: 0.4, margin: 0.25}
