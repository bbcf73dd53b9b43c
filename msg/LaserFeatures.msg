# Laser place features of one scan (semantic_places/LaserFeatures nodelet -> PlaceClassifier).
# header: stamp and frame of the scan the features were computed from.
std_msgs/Header header
# Identity of the feature extractor (e.g. "mozos_bp+siemiatkowska/v1/00b6f645"); a classifier refuses other sets.
string feature_set_id
# Feature names in vector order. Sent on the first message and whenever the set changes; empty otherwise.
string[] names
# Feature values (SI units: m, m^2, rad, counts normalised per beam), all finite.
float32[] values
