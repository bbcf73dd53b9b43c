# The place class of the robot at one instant (PlaceClassifier nodelet; also ground truth in simulated bags).
std_msgs/Header header
# Class names, in the order of the arrays below (e.g. [corridor, doorway, room]).
string[] class_names
# Per-class probability of the single-scan classifier (calibrated decision list), summing to 1.
float32[] probabilities
# Per-class belief after the HMM filter (Rottmann Eq. 4), summing to 1; equals probabilities when unfiltered.
float32[] filtered_probabilities
# Index into class_names of the single-scan hard label (-1: none, e.g. no valid beam).
int32 raw_label
# Index into class_names of the filtered label (argmax of filtered_probabilities; -1: none).
int32 filtered_label
# filtered_probabilities[filtered_label] (0 when filtered_label is -1).
float32 confidence
