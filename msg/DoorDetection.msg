# One door found by the DoorDetector nodelet: a pair of vertical edges of metric width (Siemiatkowska et al.).
uint8 STATE_CLOSED=0
uint8 STATE_OPEN=1
uint8 STATE_HALF_OPEN=2
uint8 STATE_UNKNOWN=3
# Door centre at floor height and orientation, in the frame of the DoorDetections header: x along the door normal,
# pointing to the side the sensor saw the door from; z up (REP 103).
geometry_msgs/Pose pose
# Distance between the two edges (the clear opening), m.
float32 width
# Height of the opening (floor to lintel, or to the top of the edges seen), m.
float32 height
# STATE_* above.
uint8 state
# Detector confidence in [0, 1].
float32 confidence
# The two vertical edges at floor height, in the header frame (left and right as seen from the sensor).
geometry_msgs/Point left_edge
geometry_msgs/Point right_edge
