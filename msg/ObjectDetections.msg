# Objects detected in one camera frame (or one panoramic step).
# header.frame_id: the camera frame of bearing/range; position frame when valid is `position_frame`.
std_msgs/Header header
string position_frame
ObjectDetection[] detections
