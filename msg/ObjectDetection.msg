# One object seen by a camera (ObjectDetector nodelet, or simulated in generated bags).
# Object type in the package's vocabulary (monitor, coffee_machine, sink, toilet, person, ...).
string type
# Detector score in [0, 1].
float32 score
# Bearing of the object centre in the camera's optical frame projected to the horizontal plane, rad, counter-
# clockwise positive about the robot's z axis (REP 103 base frame convention): 0 straight ahead.
float32 bearing
# Range to the object, m; NaN when unknown (no depth).
float32 range
# Image box (pixels); all zero when not from an image (simulated detections).
sensor_msgs/RegionOfInterest box
# Position in the frame of the ObjectDetections header when position_valid (e.g. map via tf).
geometry_msgs/Point position
bool position_valid
