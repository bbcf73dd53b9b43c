<!-- The whole system in one nodelet manager: laser place classification (+ HMM), semantic Monte-Carlo localization,
     Kinect door detection, camera object detection and the Dempster-Shafer semantic map. Each part can be switched
     off; the smaller launch files (place_classification, localization, door_detection, object_detection,
     semantic_fusion) stay usable on their own.
     roslaunch semantic_places semantic_places.launch scan:=/base_scan map:=/path/to/labelled_map.yaml
     roslaunch semantic_places semantic_places.launch ... use_rviz:=true       # the semantic map in rviz
     Frames (REP 105): the localizer publishes map -> odom; your robot publishes odom -> base_link and the sensor
     frames. Topics are absolute (/place, /doors, /objects, /amcl_pose, /layers/<class>/..., /labels). -->
<launch>
  <!-- Inputs. -->
  <arg name="scan" default="/scan"/>
  <!-- Labelled map (map_server YAML + labels section): the localizer publishes it on /map for the fusion. -->
  <arg name="map" default=""/>
  <arg name="model" default="$(find semantic_places)/models/laser_360.yaml"/>
  <!-- Labelled-map class -> classifier class (the localizer's ~class_map; the fusion's ~place_class_map is set in
       config/semantic_fusion.yaml, or with semantic_fusion.launch's place_class_map arg). -->
  <arg name="class_map" default="office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room"/>
  <arg name="camera" default="/camera"/>
  <arg name="image" default="image_raw"/>
  <arg name="points" default="/camera/depth/points"/>
  <!-- Object detections the fusion uses: the detector's /objects, or e.g. /camera/objects of a simulated bag. -->
  <arg name="objects" default="/objects"/>
  <!-- Which parts run. -->
  <arg name="classifier" default="true"/>
  <arg name="localization" default="true"/>
  <arg name="localization_mode" default="semantic_laser"/>
  <!-- The localizer's semantic grid: `map` (the labelled map's labels) or `fusion` (the fused rooms of the semantic
       map on /semantic_grid, unknown rooms uniform; needs fusion:=true). -->
  <arg name="semantic_source" default="map"/>
  <!-- Initial pose of the localizer (map frame, m, rad) and its variances; or call /global_localization. -->
  <arg name="initial_pose_x" default="0.0"/>
  <arg name="initial_pose_y" default="0.0"/>
  <arg name="initial_pose_a" default="0.0"/>
  <arg name="initial_cov_xx" default="0.25"/>
  <arg name="initial_cov_yy" default="0.25"/>
  <arg name="initial_cov_aa" default="0.0685"/>
  <arg name="doors" default="true"/>
  <arg name="object_detector" default="true"/>
  <arg name="fusion" default="true"/>
  <!-- Semantic map file for the fusion's save_map / load_map ('' for none). -->
  <arg name="semantic_map_file" default=""/>
  <!-- One manager for everything (or the camera driver's: start_manager:=false manager:=<its name>). -->
  <arg name="manager" default="semantic_places_manager"/>
  <arg name="start_manager" default="true"/>
  <!-- Worker threads of the manager started here: one per nodelet, so that a nodelet busy with a flooded or
       blocked input cannot starve the others (nodelet's default is the number of cores; found by faults_input.test:
       a /place flood held both threads of a 2-core machine and /features fell from 30 to 4 messages in 3 s). -->
  <arg name="num_worker_threads" default="6"/>
  <arg name="use_rviz" default="false"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen">
    <param name="num_worker_threads" value="$(arg num_worker_threads)"/>
  </node>

  <include if="$(arg classifier)" file="$(find semantic_places)/launch/place_classification.launch">
    <arg name="scan" value="$(arg scan)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>

  <include if="$(arg localization)" file="$(find semantic_places)/launch/localization.launch">
    <arg name="scan" value="$(arg scan)"/>
    <arg name="map" value="$(arg map)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="mode" value="$(arg localization_mode)"/>
    <arg name="class_map" value="$(arg class_map)"/>
    <arg name="classifier" value="false"/>
    <arg name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <arg name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <arg name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <arg name="initial_cov_xx" value="$(arg initial_cov_xx)"/>
    <arg name="initial_cov_yy" value="$(arg initial_cov_yy)"/>
    <arg name="initial_cov_aa" value="$(arg initial_cov_aa)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>

  <param if="$(arg localization)" name="semantic_localization/semantic_source" value="$(arg semantic_source)"/>

  <include if="$(arg doors)" file="$(find semantic_places)/launch/door_detection.launch">
    <arg name="points" value="$(arg points)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>

  <include if="$(arg object_detector)" file="$(find semantic_places)/launch/object_detection.launch">
    <arg name="camera" value="$(arg camera)"/>
    <arg name="image" value="$(arg image)"/>
    <arg name="objects" value="/objects"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>

  <include if="$(arg fusion)" file="$(find semantic_places)/launch/semantic_fusion.launch">
    <arg name="map" value="/map"/>
    <arg name="objects" value="$(arg objects)"/>
    <arg name="doors" value="/doors"/>
    <arg name="place" value="/place"/>
    <arg name="map_file" value="$(arg semantic_map_file)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="false"/>
  </include>

  <node if="$(arg use_rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find semantic_places)/rviz/semantic_places_system.rviz"/>
</launch>
