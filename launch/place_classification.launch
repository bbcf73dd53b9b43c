<!-- Laser place classification: remap `scan` to your laser, give a model, see the label on /place.
     roslaunch semantic_places place_classification.launch scan:=/base_scan
     Both nodelets load into one manager (zero-copy). PlaceClassifier reads the scan itself (use_scan: true in
     config/place_classifier.yaml); the LaserFeatures nodelet publishes `features` only while someone subscribes. -->
<launch>
  <!-- Input sensor_msgs/LaserScan topic. -->
  <arg name="scan" default="scan"/>
  <!-- Place model file (train, or the shipped 360-degree model). -->
  <arg name="model" default="$(find semantic_places)/models/laser_360.yaml"/>
  <!-- Nodelet manager to load into; started here when start_manager is true. -->
  <arg name="manager" default="semantic_places_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="use_rviz" default="false"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>

  <node pkg="nodelet" type="nodelet" name="laser_features" output="screen"
        args="load semantic_places/LaserFeatures $(arg manager)">
    <rosparam command="load" file="$(find semantic_places)/config/laser_features.yaml"/>
    <remap from="scan" to="$(arg scan)"/>
  </node>

  <node pkg="nodelet" type="nodelet" name="place_classifier" output="screen"
        args="load semantic_places/PlaceClassifier $(arg manager)">
    <rosparam command="load" file="$(find semantic_places)/config/place_classifier.yaml"/>
    <param name="model" value="$(arg model)"/>
    <remap from="scan" to="$(arg scan)"/>
  </node>

  <node if="$(arg use_rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find semantic_places)/rviz/semantic_places.rviz"/>
</launch>
