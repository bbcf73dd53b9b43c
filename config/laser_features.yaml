# Parameters of the semantic_places/LaserFeatures nodelet (private, read once at start-up).
# The feature set itself is the package's reference set (laser_features.h, 215 features); its identity is sent in
# every message (feature_set_id) so that a classifier trained on another set refuses it.

# L_max of the beam rules (laser_scan.h): no-return beams get this length and longer returns are clipped to it.
# Must equal the max_range of the scanner the model was trained for (models/laser_360.yaml: 20).
# Unit: m. Finite and > 0. Default: 20.0
max_range: 20.0
