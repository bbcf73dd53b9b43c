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
  <!-- [vision plugins] -->
  <!-- [fusion plugins] -->
</class_libraries>
