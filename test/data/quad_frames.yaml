drone_frame_id: quad  # the driver's frames stem: quad_link, quad_frontcam, quad_bottomcam
