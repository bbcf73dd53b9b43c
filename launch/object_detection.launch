<!-- Object detection on a camera: remap `image` to your image topic (camera_info is taken from its namespace).
     roslaunch semantic_places object_detection.launch camera:=/camera image:=image_raw
     rostopic echo /objects
     The ObjectDetector nodelet can load into the camera driver's manager (manager:=<driver manager>,
     start_manager:=false) for zero-copy images. -->
<launch>
  <!-- Camera namespace and image topic inside it (image_transport base name); camera_info is <camera>/camera_info. -->
  <arg name="camera" default="camera"/>
  <arg name="image" default="image_raw"/>
  <!-- Aligned depth image (32FC1 m or 16UC1 mm) for ranges; only read when use_depth is true. -->
  <arg name="depth" default="depth_registered/image_raw"/>
  <arg name="use_depth" default="false"/>
  <!-- Output topic of semantic_places/ObjectDetections. -->
  <arg name="objects" default="objects"/>
  <arg name="use_cascades" default="true"/>
  <arg name="use_hog" default="false"/>
  <arg name="max_rate" default="5.0"/>
  <arg name="manager" default="semantic_places_vision_manager"/>
  <arg name="start_manager" default="true"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>

  <node pkg="nodelet" type="nodelet" name="object_detector" output="screen"
        args="load semantic_places/ObjectDetector $(arg manager)">
    <rosparam command="load" file="$(find semantic_places)/config/object_detector.yaml"/>
    <param name="object_map" value="$(find semantic_places)/config/objects.yaml"/>
    <param name="use_depth" value="$(arg use_depth)"/>
    <param name="use_cascades" value="$(arg use_cascades)"/>
    <param name="use_hog" value="$(arg use_hog)"/>
    <param name="max_rate" value="$(arg max_rate)"/>
    <remap from="image" to="$(arg camera)/$(arg image)"/>
    <remap from="camera_info" to="$(arg camera)/camera_info"/>
    <remap from="depth" to="$(arg camera)/$(arg depth)"/>
    <remap from="objects" to="$(arg objects)"/>
  </node>
</launch>
