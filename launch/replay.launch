<!-- Replay ANY bag with sensor_msgs/LaserScan and tf (odom -> base_link -> laser) through the pipeline for live
     viewing: the place classifier (launch/place_classification.launch), and with map:= the semantic localizer too
     (launch/localization.launch, which includes the classifier), with /use_sim_time and rosbag play with its clock.
     roslaunch semantic_places replay.launch bag:=/path/to/your.bag scan:=/base_scan
     roslaunch semantic_places replay.launch bag:=your.bag map:=labelled_map.yaml use_rviz:=true
     Use models/laser_180.yaml (model:=...) for a laser of <= 200 deg. The offline report (timeline, path, semantic
     map, counts, accuracy) is `make replay BAG=your.bag`; README "Replaying your own bag" lists its options. -->
<launch>
  <!-- The bag to play (default: the shipped simulated run). -->
  <arg name="bag" default="$(find semantic_places)/test/data/sim_run.bag"/>
  <!-- Its sensor_msgs/LaserScan topic. -->
  <arg name="scan" default="/scan"/>
  <!-- Place model (laser_360 for a 360 deg laser, laser_180 for <= 200 deg). -->
  <arg name="model" default="$(find semantic_places)/models/laser_360.yaml"/>
  <!-- Labelled map YAML: when given, the semantic localizer runs too (publishes map -> odom). -->
  <arg name="map" default=""/>
  <!-- Playback speed factor (rosbag play -r). -->
  <arg name="rate" default="1.0"/>
  <arg name="use_rviz" default="false"/>

  <param name="/use_sim_time" value="true"/>
  <include unless="$(eval map != '')" file="$(find semantic_places)/launch/place_classification.launch">
    <arg name="scan" value="$(arg scan)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="use_rviz" value="$(arg use_rviz)"/>
  </include>
  <include if="$(eval map != '')" file="$(find semantic_places)/launch/localization.launch">
    <arg name="scan" value="$(arg scan)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="map" value="$(arg map)"/>
    <arg name="use_rviz" value="$(arg use_rviz)"/>
  </include>

  <node pkg="rosbag" type="play" name="play" output="screen" required="true"
        args="--clock --quiet -d 2 -r $(arg rate) $(arg bag)"/>
</launch>
