# visp_auto_tracker (§4.1.2): the QR code under the bottom camera, found by zbar, its pose by ViSP.
# Parameters and topics as lagadic/vision_visp's visp_auto_tracker; the node refuses unknown keys.
model_name: pattern          # <model_name>.cfg (the code's corners) and .cao (its square) in model_path
tracker_ref_frame: ardrone_base_bottomcam  # frame_id of the poses it publishes (lagadic's default: /map)
code_message: ""             # follow only the code with this payload; empty = any code
debug_display: false         # lagadic's ViSP window: not available headless (a warning when true)
max_projection_error: 25.0   # [deg] the model-based tracker's fit above which a followed square is lost
refine_projection_error: 10.0  # [deg] the fit below which the edge-refined pose replaces the corners' pose
max_refine_shift: 0.02       # [m] a refinement moving the code farther than this has slid onto a neighbour's edges
max_refine_turn: 15.0        # [deg] ... or turning it more than this
max_frames_without_code: 15  # frames the square is followed with no zbar decode (0.25 s at 60 fps)
max_corner_error: 2.0        # [px] rms reprojection of zbar's corners above which a code's pose is refused
roi_margin: 0.5              # zbar scans the tracked code's projection grown by this fraction of its size first
search_window: 2.5           # [code sizes] then, where the last code spanned under 64 px (high up), the frame in
                             # overlapping square windows this many times its side, from the centre out, else the
                             # whole frame (zbar's time grows far faster than the codes in view: 0.4 s a whole frame
                             # at 2 m over the maps' grid); > 1.5, or 0 = the whole frame always, as lagadic's
timing_period: 30.0          # [s of wall time] how often the cost per frame is logged; 0 = only at exit
model_code_size: 0.3         # [m] the printed code size the model files (pattern.cfg, pattern.cao) describe; a
                             # code_size (localization.launch reads it from the map) scales them to the map's codes
