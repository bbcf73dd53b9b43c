# Detector class -> object type of the package (the `type` of semantic_places/ObjectDetection and the vision count
# features `vision_count_<type>` of a laser + vision place model). Read by the ObjectDetector nodelet (~object_map).
# Cascade classes are the `class` names of config/object_detector.yaml; DNN classes are the lines of the model's
# class-name file. Both COCO spellings are listed (Darknet's coco.names: tvmonitor, sofa, diningtable; the current
# COCO names: tv, couch, dining table). A class mapped to ~ (null) is dropped.
keep_unmapped: false      # true: a class not listed here is published under its own name; false: dropped
classes:
  # Haar / LBP cascades of opencv-data (Rottmann et al. 2005 count these four person types separately)
  frontal_face: frontal_face
  profile_face: profile_face
  full_body: full_body
  upper_body: upper_body
  # OpenCV's built-in HOG people detector
  hog_person: full_body
  # COCO classes of a user-supplied DNN detector
  person: person
  tv: monitor
  tvmonitor: monitor
  laptop: laptop
  keyboard: keyboard
  mouse: mouse
  cup: cup
  chair: chair
  couch: couch
  sofa: couch
  dining table: table
  diningtable: table
  toilet: toilet
  sink: sink
  refrigerator: fridge
  microwave: microwave
  oven: oven
  book: book
  potted plant: plant
  pottedplant: plant
  # Work surfaces (ours; config/ds_masses.yaml has their masses, learn_masses --furniture-objects). COCO has no
  # class for them (its "bench" is a park bench and stays unmapped): these are the names a user-trained model would
  # give them.
  desk: desk
  workbench: bench
  lab_bench: bench
  counter: counter
  countertop: counter
