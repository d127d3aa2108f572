# The AR.Drone 2.0 bottom camera as the simulator renders it (camera_calibration_parsers format,
# the file ardrone_autonomy and camera_info_manager read): QVGA, 64 deg diagonal field of view,
# no distortion.  fx = fy = (diagonal / 2) / tan(32 deg) = 200 / 0.6249; the principal point is the
# image centre in pixel-centre coordinates ((W - 1) / 2, (H - 1) / 2), as the renderer draws it.
image_width: 320
image_height: 240
camera_name: ardrone_bottom
camera_matrix:
  rows: 3
  cols: 3
  data: [320.07, 0.0, 159.5, 0.0, 320.07, 119.5, 0.0, 0.0, 1.0]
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
  data: [320.07, 0.0, 159.5, 0.0, 0.0, 320.07, 119.5, 0.0, 0.0, 0.0, 1.0, 0.0]
