<class_libraries>
  <library path="lib/libsemantic_places_nodelets">
    <class name="semantic_places/LaserFeatures" type="semantic_places::LaserFeaturesNodelet"
           base_class_type="nodelet::Nodelet">
      <description>
        Laser place features (Mozos sets B and P, Siemiatkowska shape) of each sensor_msgs/LaserScan on `scan`,
        published as semantic_places/LaserFeatures on `features`; subscribes only while `features` has subscribers.
      </description>
    </class>
    <class name="semantic_places/PlaceClassifier" type="semantic_places::PlaceClassifierNodelet"
           base_class_type="nodelet::Nodelet">
      <description>
        Place class (decision list of AdaBoost stages, HMM-filtered when the model has an hmm section) of each scan on
        `scan` (or feature vector on `features`), published as semantic_places/PlaceClassification on `place`.
      </description>
    </class>
  </library>
  <!-- [localization plugins] -->
  <!-- [doors plugins] -->
  <library path="lib/libsemantic_places_door_nodelets">
    <class name="semantic_places/DoorDetector" type="semantic_places::DoorDetectorNodelet"
           base_class_type="nodelet::Nodelet">
      <description>
        Doors (pairs of vertical edges of door width; closed, open or half-open) in each organized
        sensor_msgs/PointCloud2 on `points` (or depth image on `depth/image_raw` with `depth/camera_info`),
        published as semantic_places/DoorDetections on `doors` (in ~map_frame via tf when available) and as
        visualization_msgs/MarkerArray on `door_markers`; subscribes only while an output has subscribers. No MRPT:
        loadable into a camera driver's nodelet manager.
      </description>
    </class>
  </library>
  <!-- [vision plugins] -->
  <!-- [fusion plugins] -->
</class_libraries>
