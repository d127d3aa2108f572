# The AR.Drone 2.0 front camera as ardrone_autonomy streams it (640 x 360), 92 deg diagonal field
# of view, no distortion: fx = fy = (diagonal / 2) / tan(46 deg) = 367.2 / 1.0355.
image_width: 640
image_height: 360
camera_name: ardrone_front
camera_matrix:
  rows: 3
  cols: 3
  data: [354.61, 0.0, 319.5, 0.0, 354.61, 179.5, 0.0, 0.0, 1.0]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.0, 0.0, 0.0, 0.0, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
projection_matrix:
  rows: 3
  cols: 4
  data: [354.61, 0.0, 319.5, 0.0, 0.0, 354.61, 179.5, 0.0, 0.0, 0.0, 1.0, 0.0]
