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

# Odometry frame (REP 105) of the MOVE/STAY decision: the odom_frame -> base_frame displacement between two
# updates, compared with the model's hmm thresholds. Without that transform in tf the step counts as MOVE.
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
