<!-- The demo: the shipped simulated run test/data/sim_run.bag (or bag:=yours, with LaserScan on /scan, tf and
     /ground_truth/place) played with /use_sim_time through launch/place_classification.launch; the PlaceAccuracy
     node scores /place against /ground_truth/place and prints raw and HMM-filtered accuracy when the bag ends.
     roslaunch semantic_places demo.launch                    # headless
     roslaunch semantic_places demo.launch use_rviz:=true     # with rviz/semantic_places.rviz
     `make demo` runs it (with rviz when a display is present). -->
<launch>
  <arg name="bag" default="$(find semantic_places)/test/data/sim_run.bag"/>
  <!-- Playback speed factor (rosbag play -r). -->
  <arg name="rate" default="1.0"/>
  <arg name="model" default="$(find semantic_places)/models/laser_360.yaml"/>
  <!-- Ground-truth class names -> the model's (the shipped models know corridor, doorway, room). -->
  <arg name="class_map" default="office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room,stairs=corridor"/>
  <arg name="use_rviz" default="false"/>
  <!-- JSON file for the final confusion matrices ('' for none). -->
  <arg name="report_file" default=""/>
  <!-- End the launch once the bag is scored (false: keep running, e.g. under rostest). -->
  <arg name="exit_when_done" default="true"/>

  <param name="/use_sim_time" value="true"/>
  <include file="$(find semantic_places)/launch/place_classification.launch">
    <arg name="scan" value="/scan"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="use_rviz" value="$(arg use_rviz)"/>
  </include>

  <!-- The scorer runs as its own node (the same class as the PlaceAccuracy nodelet): after the bag ends and the
       input has been idle for 3 s it prints the final tables and exits, which ends this launch (stdbuf: its log
       lines reach the screen as they come, not when the pipe buffer fills). -->
  <node pkg="semantic_places" type="place_accuracy_node" name="place_accuracy" output="screen" required="$(arg exit_when_done)"
        launch-prefix="stdbuf -oL">
    <param name="class_map" value="$(arg class_map)"/>
    <param name="report_file" value="$(arg report_file)"/>
    <param name="report_period" value="10.0"/>
    <param name="final_after_idle" value="3.0"/>
    <param name="exit_after_final" value="$(arg exit_when_done)"/>
    <remap from="ground_truth" to="/ground_truth/place"/>
  </node>

  <node pkg="rosbag" type="play" name="play" output="screen" args="--clock --quiet -d 2 -r $(arg rate) $(arg bag)"/>
</launch>
