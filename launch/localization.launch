<!-- Semantic Monte-Carlo localization, a drop-in for amcl: the place classifier (launch/place_classification.launch)
     and the SemanticLocalization nodelet in one manager.
     roslaunch semantic_places localization.launch scan:=/base_scan map:=/path/to/labelled/map.yaml
     The localizer publishes amcl_pose, particlecloud, tf map -> odom and the map (on `map`, latched); it needs
     odom -> base_link and base_link -> <laser frame> in tf. rosservice call /global_localization when the pose is
     unknown, or set it in rviz ("2D Pose Estimate" publishes initialpose). -->
<launch>
  <!-- Input sensor_msgs/LaserScan topic. -->
  <arg name="scan" default="scan"/>
  <!-- Labelled map: a map_server YAML with a labels section (README "Data formats"; generate_world writes one).
       Empty: wait for a nav_msgs/OccupancyGrid on `map` instead (only with mode laser or odometry). -->
  <arg name="map" default=""/>
  <!-- Place model of the classifier; its hmm section gives the confusion matrix of the semantic term. -->
  <arg name="model" default="$(find semantic_places)/models/laser_360.yaml"/>
  <!-- semantic | laser | semantic_laser | odometry (config/localization.yaml). -->
  <arg name="mode" default="semantic_laser"/>
  <!-- Map class names -> model classes. -->
  <arg name="class_map" default="office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room"/>
  <!-- Initial pose in the map frame (m, m, rad) and its variances (m^2, m^2, rad^2). -->
  <arg name="initial_pose_x" default="0.0"/>
  <arg name="initial_pose_y" default="0.0"/>
  <arg name="initial_pose_a" default="0.0"/>
  <arg name="initial_cov_xx" default="0.25"/>
  <arg name="initial_cov_yy" default="0.25"/>
  <arg name="initial_cov_aa" default="0.0685"/>
  <!-- Particles (amcl's names). -->
  <arg name="max_particles" default="5000"/>
  <!-- Start the place classifier here (false: `place` comes from elsewhere). -->
  <arg name="classifier" default="true"/>
  <!-- Nodelet manager to load into; started here when start_manager is true. -->
  <arg name="manager" default="semantic_places_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="use_rviz" default="false"/>
  <!-- A parameter file loaded after config/localization.yaml, e.g. config/localization_global.yaml (global
       localization in look-alike buildings); empty: none. -->
  <arg name="overrides" default=""/>

  <include if="$(arg classifier)" file="$(find semantic_places)/launch/place_classification.launch">
    <arg name="scan" value="$(arg scan)"/>
    <arg name="model" value="$(arg model)"/>
    <arg name="manager" value="$(arg manager)"/>
    <arg name="start_manager" value="$(arg start_manager)"/>
    <arg name="use_rviz" value="false"/>
  </include>
  <group unless="$(arg classifier)">
    <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager"
          output="screen"/>
  </group>

  <node pkg="nodelet" type="nodelet" name="semantic_localization" output="screen"
        args="load semantic_places/SemanticLocalization $(arg manager)">
    <rosparam command="load" file="$(find semantic_places)/config/localization.yaml"/>
    <rosparam if="$(eval overrides != '')" command="load" file="$(arg overrides)"/>
    <param name="map_file" value="$(arg map)"/>
    <param name="model" value="$(arg model)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="class_map" value="$(arg class_map)"/>
    <param name="initial_pose_x" value="$(arg initial_pose_x)"/>
    <param name="initial_pose_y" value="$(arg initial_pose_y)"/>
    <param name="initial_pose_a" value="$(arg initial_pose_a)"/>
    <param name="initial_cov_xx" value="$(arg initial_cov_xx)"/>
    <param name="initial_cov_yy" value="$(arg initial_cov_yy)"/>
    <param name="initial_cov_aa" value="$(arg initial_cov_aa)"/>
    <param name="max_particles" value="$(arg max_particles)"/>
    <remap from="scan" to="$(arg scan)"/>
  </node>

  <node if="$(arg use_rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find semantic_places)/rviz/localization.rviz"/>
</launch>
