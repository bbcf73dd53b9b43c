# Parameters of the semantic_places/ObjectDetector nodelet (launch/object_detection.launch loads this file).
# Units: s, Hz, px, m. Every key has the default shown; a bad value is a fatal error naming the parameter.

# Detectors (any combination; at least one must be enabled).
use_cascades: true              # run the Haar / LBP cascades below
cascade_dir: /usr/share/opencv4/haarcascades   # where relative cascade file names are looked up (opencv-data)
cascades:                       # [file, class] pairs; the class is mapped to a type by object_map
  - {file: haarcascade_frontalface_default.xml, class: frontal_face}
  - {file: haarcascade_profileface.xml, class: profile_face}
  - {file: haarcascade_fullbody.xml, class: full_body}
  - {file: haarcascade_upperbody.xml, class: upper_body}
cascade_scale_factor: 1.2       # pyramid step of detectMultiScale (> 1); 1.1 finds a little more, 2-4x slower
cascade_min_neighbors: 3        # raw detections needed to keep one (>= 0)
cascade_min_size: 40            # px, smallest object side (>= 0) in the original image
use_hog: false                  # OpenCV's built-in HOG people detector (64 x 128 window; ~4x slower than a cascade)
hog_hit_threshold: 0.0          # SVM margin a window needs
hog_max_image_width: 0          # px; the HOG window is 64 x 128, so people need >= 128 px: 0 = never downscale
max_image_width: 320            # px; wider images are downscaled before the cascades (0 = never); bench_vision
dnn_model: ""                   # user-supplied DNN (Darknet .weights, .onnx, Caffe .caffemodel); "" = none
dnn_config: ""                  # .cfg (Darknet) / .prototxt (Caffe); "" for ONNX
dnn_classes: ""                 # class-name file, one name per line (e.g. /usr/share/darknet/data/coco.names)
dnn_input_size: 416             # px, square network input
dnn_confidence: 0.5             # minimum class score
dnn_nms: 0.4                    # IoU of non-maximum suppression

# Classes -> object types.
object_map: ""                  # "" = $(find semantic_places)/config/objects.yaml (set by the launch file)

# Timing: never queue frames behind a slow detector.
max_rate: 5.0                   # Hz, at most this many frames are processed per second (0 = every frame)
max_age: 0.5                    # s, frames older than this (header stamp vs now) are dropped unprocessed (0 = never)

# Geometry.
use_depth: false                # subscribe `depth` (aligned to `image`, 32FC1 m or 16UC1 mm) for ranges
map_frame: map                  # detections get a position in this frame when tf has camera -> map_frame ("" = off)
tf_timeout: 0.05                # s, how long to wait for that transform
