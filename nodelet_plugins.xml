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
</class_libraries>
