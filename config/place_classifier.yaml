# Parameters of the semantic_places/PlaceClassifier nodelet (private, read once at start-up).
# ~model (the model file, required, no default) is set by launch/place_classification.launch from its `model` arg.

# Input: true classifies sensor_msgs/LaserScan on `scan` directly, with the model's own feature extractor and beam
# rules (L_max from the model); false classifies semantic_places/LaserFeatures on `features` (a LaserFeatures
# nodelet upstream), refusing messages of another feature set.
# Unit: none (bool). Default: true
use_scan: true

# HMM observation (only when the model has an hmm section): false updates the belief with the single-scan hard
# label (Rottmann et al. 2005, Eq. 4); true with the expected likelihood over the classifier's probabilities.
# Unit: none (bool). Default: false
hmm_use_probabilities: false

# HMM motion rule (live-tunable with dynamic_reconfigure, cfg/PlaceClassifier.cfg, as is hmm_use_probabilities).
# move_step: metres of travel per MOVE prediction (0: one MOVE per update that moved more than move_threshold or
# turned more than move_threshold_rad, Rottmann et al.). A negative value keeps the model's own value (its hmm
# section: move_step_m, move_threshold_m, move_threshold_rad), which is what you want unless you are tuning.
# Unit: m (move_step, move_threshold), rad (move_threshold_rad). Ranges: [-1, 10], [-1, 5], [-1, 3.15]. Default: -1
move_step: -1.0
move_threshold: -1.0
move_threshold_rad: -1.0

# Odometry frame (REP 105) of the HMM's motion: the odom_frame -> base_frame displacement between two updates.
# Without that transform in tf the update counts as one MOVE.
# Unit: frame id. Default: odom
odom_frame: odom

# Robot base frame (REP 105). Must differ from odom_frame.
# Unit: frame id. Default: base_link
base_frame: base_link

# Diagnostics (/diagnostics, one report per ~diagnostic_period, default 1 s): the rate of `place` must stay within
# [min_rate, max_rate] (10 % tolerance, 10-report window). Unit: Hz. 0 <= min_rate < max_rate. Default: 1.0
min_rate: 1.0
# Unit: Hz. Default: 100.0
max_rate: 100.0

# Diagnostics: each place message's stamp (the scan's) may be at most max_delay behind the clock (scan -> place
# delay, transport included). Unit: s. Finite and > 0. Default: 0.2
max_delay: 0.2

# Markers on `place_markers` (visualization_msgs/MarkerArray, built and published only while someone subscribes;
# rviz/semantic_places.rviz shows them): the filtered label and its probability ("corridor 87%") as text 1 m above
# base_frame, and the path of base_frame in odom_frame as POINTS coloured by the filtered label at each point.
# Fixed palette: corridor yellow (1, 0.85, 0), doorway magenta (1, 0, 1), room and office blue (0.1, 0.4, 1),
# kitchen green (0, 0.8, 0.2), toilet cyan (0, 0.8, 0.8), lab purple (0.55, 0.25, 0.85), meeting brown
# (0.6, 0.4, 0.2), printer white, unknown label or other class names grey (0.5, 0.5, 0.5).
# The path records a point after each path_spacing of travel (odom_frame -> base_frame in tf), subscribed or not,
# and keeps the newest path_max_points. Unit: points. >= 1. Default: 5000
path_max_points: 5000
# Unit: m. Finite and >= 0. Default: 0.1
path_spacing: 0.1

# Time going backwards (a bag loop, a clock reset): a scan/features stamp older than the newest by more than
# time_jump_tolerance resets the HMM to its prior; one more than max_future ahead of ROS time is skipped.
# Unit: s, s. Finite and > 0. Defaults: 1.0, 10.0
time_jump_tolerance: 1.0
max_future: 10.0
# The first update after start or a jump waits up to tf_timeout for its odom tf (in [0, 1]); an odom tf older than
# tf_max_age counts as missing (one MOVE step, counted). Unit: s, s. Defaults: 0.1, 0.5
tf_timeout: 0.1
tf_max_age: 0.5
