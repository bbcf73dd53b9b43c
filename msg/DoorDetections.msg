# Doors detected in one depth frame. header.stamp: the frame's stamp; header.frame_id: the map frame when the
# transform was available at that stamp (see the DoorDetector's ~map_frame), else the sensor's frame.
std_msgs/Header header
DoorDetection[] doors
