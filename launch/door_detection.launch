<!-- Kinect door detection: organized clouds on `points` (or a depth image) in, semantic_places/DoorDetections on
     /doors and markers on /door_markers out.
     roslaunch semantic_places door_detection.launch points:=/camera/depth/points
     roslaunch semantic_places door_detection.launch manager:=camera_nodelet_manager start_manager:=false
     The nodelet has no MRPT dependency: load it into the camera driver's manager for zero-copy clouds. -->
<launch>
  <!-- Input organized sensor_msgs/PointCloud2 topic. -->
  <arg name="points" default="camera/depth/points"/>
  <!-- Depth image input instead (use_depth_image:=true); its camera_info is the sibling topic "camera_info". -->
  <arg name="use_depth_image" default="false"/>
  <arg name="depth_image" default="camera/depth/image_raw"/>
  <!-- Frame of the output poses (tf map <- sensor at each stamp; the sensor frame when not available). -->
  <arg name="map_frame" default="map"/>
  <!-- Nodelet manager to load into; started here when start_manager is true. -->
  <arg name="manager" default="door_detector_manager"/>
  <arg name="start_manager" default="true"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>

  <node pkg="nodelet" type="nodelet" name="door_detector" output="screen"
        args="load semantic_places/DoorDetector $(arg manager)">
    <rosparam command="load" file="$(find semantic_places)/config/door_detector.yaml"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="use_depth_image" value="$(arg use_depth_image)"/>
    <remap from="points" to="$(arg points)"/>
    <remap from="depth/image_raw" to="$(arg depth_image)"/>
    <remap from="doors" to="/doors"/>
    <remap from="door_markers" to="/door_markers"/>
  </node>
</launch>
