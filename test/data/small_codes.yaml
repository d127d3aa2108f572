# A test floor printed at another code size (0.2 m instead of the shipped maps' 0.3 m):
# test/tracker_code_size.test checks the tracker's model follows the map (map_info code_size).
name: small_codes
height: 3.0
rows: 10
spacing: 0.5
walls:
  - {from: [0.0, 0.0], to: [4.0, 0.0]}
  - {from: [4.0, 0.0], to: [4.0, 4.0]}
  - {from: [4.0, 4.0], to: [0.0, 4.0]}
  - {from: [0.0, 4.0], to: [0.0, 0.0]}
start_pose: [2.0, 2.0, 0.0, 0.0]
qr_markers:
  size: 0.2
  grid: {spacing: 0.5, margin: 0.25}
