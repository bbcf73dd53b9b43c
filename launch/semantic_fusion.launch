<!-- Dempster-Shafer room labelling: remap the inputs, give the learned masses, see the layers and labels in rviz.
     roslaunch semantic_places semantic_fusion.launch map:=/map objects:=/camera/objects place:=/place use_rviz:=true
     The map is segmented into rooms (door detections on `doors` close doorways); object instances, the place
     classifier and the corridor rules are fused per room; services ~get_place, ~save_map, ~load_map. -->
<launch>
  <!-- Inputs: nav_msgs/OccupancyGrid, semantic_places/ObjectDetections, DoorDetections, PlaceClassification. -->
  <arg name="map" default="map"/>
  <arg name="objects" default="objects"/>
  <arg name="doors" default="doors"/>
  <arg name="place" default="place"/>
  <!-- Learned object masses (learn_masses). -->
  <arg name="masses" default="$(find semantic_places)/config/ds_masses.yaml"/>
  <!-- Fusion class -> classifier class (config/semantic_fusion.yaml ~place_class_map); empty: the config's. -->
  <arg name="place_class_map" default=""/>
  <!-- Semantic map file for save_map / load_map (loaded at start when it exists); empty: none. -->
  <arg name="map_file" default=""/>
  <!-- Nodelet manager to load into; started here when start_manager is true. -->
  <arg name="manager" default="semantic_fusion_manager"/>
  <arg name="start_manager" default="true"/>
  <arg name="use_rviz" default="false"/>

  <node if="$(arg start_manager)" pkg="nodelet" type="nodelet" name="$(arg manager)" args="manager" output="screen"/>

  <node pkg="nodelet" type="nodelet" name="semantic_fusion" output="screen"
        args="load semantic_places/SemanticFusion $(arg manager)">
    <rosparam command="load" file="$(find semantic_places)/config/semantic_fusion.yaml"/>
    <param name="masses" value="$(arg masses)"/>
    <param name="map_file" value="$(arg map_file)"/>
    <param if="$(eval place_class_map != '')" name="place_class_map" value="$(arg place_class_map)"/>
    <remap from="map" to="$(arg map)"/>
    <remap from="objects" to="$(arg objects)"/>
    <remap from="doors" to="$(arg doors)"/>
    <remap from="place" to="$(arg place)"/>
  </node>

  <node if="$(arg use_rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find semantic_places)/rviz/semantic_map.rviz"/>
</launch>
