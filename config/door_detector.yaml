# Parameters of the semantic_places/DoorDetector nodelet (private, read once at start-up; a bad value is a fatal
# error naming the parameter). The detector keys are also read by `detect_doors --config` and
# `evaluate_doors --config`, which ignore the ROS-only keys of the first block. Lengths in m, angles in rad.

# --- ROS interface ---------------------------------------------------------------------------------------------
# Frame of the published doors (REP 105). When tf has map_frame <- sensor frame at the cloud's stamp the doors are
# in this frame (pose z up), else in the sensor's optical frame (a throttled warning, counted in the diagnostics).
# "" always publishes in the sensor frame. Default: map
map_frame: map
# Input: false = organized sensor_msgs/PointCloud2 on `points`; true = depth image on `depth/image_raw` (16UC1 mm
# or 32FC1 m) with sensor_msgs/CameraInfo on `depth/camera_info`. Default: false
use_depth_image: false
# How long to wait for the map_frame transform of a cloud. Unit: s. Default: 0.05
tf_timeout: 0.05
# Lifetime of the door markers on `door_markers`. Unit: s. Default: 1.0
marker_lifetime: 1.0
# Expected output rate bounds for the diagnostics of `doors`. Unit: Hz. Defaults: 0.5, 60
min_rate: 0.5
max_rate: 60.0

# --- Door geometry ---------------------------------------------------------------------------------------------
# Clear opening width of a door (distance between the two vertical edges). Defaults: 0.7, 1.2
min_width: 0.7
max_width: 1.2
# Measured widths this far outside [min_width, max_width] are kept with a lower confidence. Default: 0.05
width_tolerance: 0.05
# Lintel height above the floor, checked when the lintel is in view. Defaults: 1.8, 2.4
min_height: 1.8
max_height: 2.4
# Report a closed door only with its lintel in view (a closed leaf set back a few cm is otherwise the same as the
# wall between two bumps or pilasters). With a camera 1 m high that means from about 2.5 m. Default: true
closed_requires_lintel: true
# Where the centre and the edges are reported: this far behind the wall face (0.075 = the middle of a 15 cm wall,
# doors.yaml's centre of generated worlds; 0 = on the wall face). Default: 0.075
centre_depth: 0.075

# --- Sensor ----------------------------------------------------------------------------------------------------
# Height of the optical centre above the floor and its downward pitch (the camera must be level within a few
# degrees: image columns are taken as vertical lines). simulate_run's camera: 1.0 m, level. Defaults: 1.0, 0.0
camera_height: 1.0
camera_pitch: 0.0
# Points used: optical depth range. Defaults: 0.4, 6.0
min_range: 0.4
max_range: 6.0
# Axial noise sigma_z = noise_coefficient * z^2 (Khoshelham & Oude Elberink 2012: 1.425e-3 for the Kinect v1).
# Default: 1.425e-3
noise_coefficient: 1.425e-3
# Depth quantisation step q = quantisation_coefficient * z^2 (Kinect v1: 2.87e-3; 0 for the simulator's
# unquantised depth). Default: 0.0
quantisation_coefficient: 0.0
# Use every row_step-th image row (2 halves the work on 640 x 480 with the same results in the tests). Default: 1
row_step: 1

# --- Profile and edges -----------------------------------------------------------------------------------------
# Height band (above the floor) whose per-column median depth is the horizontal profile. Defaults: 0.3, 1.9
band_low: 0.3
band_high: 1.9
# A column needs this many points in the band. Default: 5
min_column_points: 5
# Base tolerance of a profile point to its straight segment (plus 3 sigma of the median, plus half a quantisation
# step). Default: 0.01
line_tolerance: 0.01
# Each edge needs this much straight wall beside it. Default: 0.15
min_wall_length: 0.15
# The two wall segments of a door: max angle between them and max offset of one from the other's line.
# Defaults: 0.14 (8 deg), 0.05
collinear_angle: 0.14
collinear_offset: 0.05
# Require the walls and the state in both halves of the band (the edges are vertical). Default: true
vertical_check: true

# --- State -----------------------------------------------------------------------------------------------------
# Closed: a leaf parallel to the wall (max angle), at most closed_max_recess behind the wall line, covering at least
# closed_min_fraction of the opening. Defaults: 0.22, 0.7, 0.1 (6 deg)
closed_max_recess: 0.22
closed_min_fraction: 0.7
closed_max_angle: 0.1
# Open: at least open_min_fraction of the opening lies through_depth or more behind the wall line (or has no return).
# Defaults: 0.3, 0.6
through_depth: 0.3
open_min_fraction: 0.6
# Half-open: a leaf line from one edge at half_open_min_angle..half_open_max_angle to the wall, seen over at least
# half_open_min_fraction of the door width. Defaults: 0.1745 (10 deg), 1.3963 (80 deg), 0.3
half_open_min_angle: 0.1745
half_open_max_angle: 1.3963
half_open_min_fraction: 0.3
# Anything else in front of the wall line over more than this share of the opening (an occluder) rejects the
# candidate. Default: 0.15
max_front_fraction: 0.15
# Doors below this confidence are dropped. Default: 0.5
min_confidence: 0.5
