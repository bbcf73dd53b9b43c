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
    <class name="semantic_places/PlaceAccuracy" type="semantic_places::PlaceAccuracyNodelet"
           base_class_type="nodelet::Nodelet">
      <description>
        Scores `place` against a ground-truth PlaceClassification topic `ground_truth` (paired by stamp, e.g. a
        simulate_run bag replayed through the pipeline): raw and HMM-filtered accuracy in the log, diagnostics, and
        the final tables at shutdown (~report_file: also as JSON).
      </description>
    </class>
  </library>
  <!-- [localization plugins] -->
  <library path="lib/libsemantic_places_localization_nodelets">
    <class name="semantic_places/SemanticLocalization" type="semantic_places::SemanticLocalizationNodelet"
           base_class_type="nodelet::Nodelet">
      <description>
        amcl-compatible Monte-Carlo localization (MRPT) with the semantic observation model of Rottmann et al. 2005
        (Eq. 5): `scan`, `place` (semantic_places/PlaceClassification), `initialpose`, `map` or ~map_file in;
        `amcl_pose`, `particlecloud`, tf map -> odom, services `global_localization`, `request_nomotion_update`.
      </description>
    </class>
  </library>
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
  <library path="lib/libsemantic_places_vision_nodelets">
    <class name="semantic_places/ObjectDetector" type="semantic_places::ObjectDetectorNodelet"
           base_class_type="nodelet::Nodelet">
      <description>
        Objects (OpenCV Haar/LBP cascades, HOG people detector, a user-supplied DNN) in each image on `image`
        (image_transport, with `camera_info` and optionally an aligned `depth`), published as
        semantic_places/ObjectDetections on `objects` (bearing, range, box, map position when tf allows), boxes on
        `debug_image` while subscribed. Subscribes only while `objects` or `debug_image` has subscribers.
      </description>
    </class>
  </library>
  <!-- [fusion plugins] -->
  <library path="lib/libsemantic_places_fusion_nodelets">
    <class name="semantic_places/SemanticFusion" type="semantic_places::SemanticFusionNodelet"
           base_class_type="nodelet::Nodelet">
      <description>
        Dempster-Shafer room labelling (Siemiatkowska et al.): segments `map` into rooms, fuses `objects`, `place` and
        the corridor rules per room, and publishes latched per-class layers layers/CLASS/{belief,plausibility,
        uncertainty} (with _updates), `labels` markers and `segmentation`; services ~get_place, ~save_map, ~load_map.
      </description>
    </class>
  </library>
</class_libraries>
