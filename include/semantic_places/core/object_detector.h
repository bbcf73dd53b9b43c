/**
 * @file object_detector.h
 * @brief Object detectors on camera images behind one interface (ROS-free): OpenCV Haar/LBP cascades (the four
 *        person types Rottmann et al. 2005 count: frontal face, face profile, full body, upper body), OpenCV's
 *        built-in HOG people detector, and OpenCV DNN for a user-supplied Darknet / ONNX / Caffe model. Every
 *        detection gets a bearing from the camera intrinsics and, with an aligned depth image, a range; detector
 *        class names are mapped to the package's object types (config/objects.yaml).
 *
 * Geometry (REP 103): the optical frame has z forward, x right, y down. The bearing of a pixel column u is the angle
 * of its ray projected to the horizontal plane, counter-clockwise positive about the camera's up axis, 0 straight
 * ahead: bearing = atan2(cx - u, fx). The range is the horizontal distance to the object: with optical depth z (m)
 * at the box centre, range = z * sqrt(1 + ((u - cx) / fx)^2).
 */
#ifndef SEMANTIC_PLACES_CORE_OBJECT_DETECTOR_H
#define SEMANTIC_PLACES_CORE_OBJECT_DETECTOR_H

#include <map>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/objdetect.hpp>
#include <string>
#include <vector>

namespace semantic_places
{
/// Pinhole intrinsics of the (rectified) image, pixels.
struct CameraIntrinsics
{
  double fx = 0.0;  ///< px; 0 = unknown (bearing() then uses a 60 deg horizontal field of view)
  double fy = 0.0;  ///< px
  double cx = 0.0;  ///< px; with fx == 0 the image centre is used
  double cy = 0.0;  ///< px

  bool valid() const
  {
    return fx > 0.0 && fy > 0.0;
  }
  /// Intrinsics of an image of width x height pixels with the given horizontal field of view (rad), centred.
  static CameraIntrinsics fromFieldOfView(int width, int height, double hfov);
};

/// One object found in an image.
struct VisualDetection
{
  std::string detector_class;  ///< class name of the detector (cascade name, "hog_person", a DNN class name)
  std::string type;            ///< object type of the package after the ObjectTypeMap ("" = unmapped)
  double score = 0.0;          ///< [0, 1]
  cv::Rect box;                ///< pixels
  double bearing = 0.0;        ///< rad, counter-clockwise, 0 straight ahead (file comment)
  double range = 0.0;          ///< m, horizontal; NaN when unknown
};

/// Horizontal bearing (rad) of pixel column u (file comment).
double bearingOfColumn(double u, const CameraIntrinsics& camera);

/**
 * Horizontal range (m) of a box from an aligned depth image (CV_32FC1 in m, or CV_16UC1 in mm, same size as the
 * colour image): the median of the valid depths in the central half of the box (width and height), converted as in
 * the file comment. NaN when the image is empty, of another size or type, or has no valid depth there.
 */
double rangeFromDepth(const cv::Mat& depth, const cv::Rect& box, const CameraIntrinsics& camera);

/// Mapping from detector class names to the package's object types (config/objects.yaml).
class ObjectTypeMap
{
public:
  /// Adds one entry (a later entry for the same class replaces the earlier one).
  void add(const std::string& detector_class, const std::string& type);
  /// The type of a class: the mapped type, else the class itself when keepUnmapped(), else "".
  std::string typeOf(const std::string& detector_class) const;
  void setKeepUnmapped(bool keep)
  {
    keep_unmapped_ = keep;
  }
  bool keepUnmapped() const
  {
    return keep_unmapped_;
  }
  const std::map<std::string, std::string>& entries() const
  {
    return map_;
  }
  /**
   * Reads `{keep_unmapped: bool, classes: {detector_class: type, ...}}` from a YAML file.
   * @return false with "<path>: <problem>" in *error.
   */
  static bool load(const std::string& path, ObjectTypeMap* out, std::string* error);
  /// As load(), from YAML text; messages start with source.
  static bool parse(const std::string& yaml, const std::string& source, ObjectTypeMap* out, std::string* error);

private:
  std::map<std::string, std::string> map_;
  bool keep_unmapped_ = false;
};

/// The interface: a BGR (or grey) image in, detections out (detector_class, score, box; bearing/range are filled by
/// DetectorSet).
class ObjectDetector
{
public:
  virtual ~ObjectDetector() = default;
  /// Detects objects; false with a reason when the image cannot be processed (empty, wrong type).
  virtual bool detect(const cv::Mat& image, std::vector<VisualDetection>* out, std::string* error) = 0;
  /// A short description for logs ("cascade frontal_face (haarcascade_frontalface_default.xml)").
  virtual std::string describe() const = 0;
};

/// Settings of a cascade detector (cv::CascadeClassifier::detectMultiScale).
struct CascadeSettings
{
  std::string file;            ///< Haar or LBP cascade XML
  std::string detector_class;  ///< class name reported (e.g. "frontal_face")
  double scale_factor = 1.1;   ///< > 1
  int min_neighbors = 3;       ///< >= 0
  int min_size = 24;           ///< px, smallest object side; 0 = the cascade's window
  int max_size = 0;            ///< px, 0 = no limit
  double max_image_width = 0;  ///< px; wider images are downscaled first (boxes are scaled back); 0 = never
};

/**
 * A Haar or LBP cascade. The score of a detection is n / (n + min_neighbors + 1) with n the number of neighbouring
 * raw detections merged into it (OpenCV's numDetections), so more support gives a higher score in (0, 1).
 */
class CascadeDetector : public ObjectDetector
{
public:
  /// Loads the cascade; false with "<file>: <problem>" when it is missing, unreadable or not a cascade.
  static bool create(const CascadeSettings& settings, std::unique_ptr<ObjectDetector>* out, std::string* error);
  bool detect(const cv::Mat& image, std::vector<VisualDetection>* out, std::string* error) override;
  std::string describe() const override;

private:
  CascadeSettings settings_;
  cv::CascadeClassifier cascade_;
};

/// Settings of OpenCV's built-in HOG + linear SVM people detector (Dalal and Triggs, 64 x 128 window).
struct HogSettings
{
  std::string detector_class = "hog_person";
  double hit_threshold = 0.0;  ///< SVM margin a window needs
  double scale = 1.05;         ///< pyramid step, > 1
  int win_stride = 8;          ///< px
  double max_image_width = 0;  ///< px; wider images are downscaled first; 0 = never
};

/// The HOG people detector; score = 1 / (1 + exp(-weight)) of the SVM weight of the merged window.
class HogPeopleDetector : public ObjectDetector
{
public:
  static bool create(const HogSettings& settings, std::unique_ptr<ObjectDetector>* out, std::string* error);
  bool detect(const cv::Mat& image, std::vector<VisualDetection>* out, std::string* error) override;
  std::string describe() const override;

private:
  HogSettings settings_;
  cv::HOGDescriptor hog_;
};

/// Settings of a DNN detector (cv::dnn::readNet: the framework follows the file extensions).
struct DnnSettings
{
  std::string model;                  ///< .weights (Darknet), .onnx, .caffemodel (Caffe), ...
  std::string config;                 ///< .cfg (Darknet), .prototxt (Caffe); "" for ONNX
  std::string class_names;            ///< text file, one class name per line (line i = class index i)
  int class_offset = 0;               ///< subtract from SSD class ids before the lookup (1 for 90-line COCO lists: 0)
  int input_width = 416;              ///< px
  int input_height = 416;             ///< px
  double scale = 1.0 / 255.0;         ///< pixel scale factor of blobFromImage
  cv::Scalar mean = cv::Scalar();     ///< subtracted before scaling
  bool swap_rb = true;                ///< BGR -> RGB
  double confidence_threshold = 0.5;  ///< minimum class score (YOLO: objectness x class score)
  double nms_threshold = 0.4;         ///< IoU of non-maximum suppression per class
};

/**
 * OpenCV DNN for a user-supplied model. Output layouts understood: SSD / DetectionOutput ([1, 1, N, 7]: image, class
 * id, confidence, x0, y0, x1, y1 in [0, 1]) and YOLO rows ([N, 5 + C]: cx, cy, w, h in [0, 1], objectness, C class
 * scores). Non-maximum suppression per class.
 */
class DnnDetector : public ObjectDetector
{
public:
  /// Loads the model; false naming the missing / unreadable file (model, config or class names).
  static bool create(const DnnSettings& settings, std::unique_ptr<ObjectDetector>* out, std::string* error);
  bool detect(const cv::Mat& image, std::vector<VisualDetection>* out, std::string* error) override;
  std::string describe() const override;
  const std::vector<std::string>& classNames() const
  {
    return class_names_;
  }

private:
  DnnSettings settings_;
  std::vector<std::string> class_names_;
  cv::dnn::Net net_;
  std::vector<std::string> output_names_;
};

/// Reads a class-name file (one name per line, trailing spaces and '\r' stripped, empty lines kept as "").
bool readClassNames(const std::string& path, std::vector<std::string>* names, std::string* error);

/// The cascade files of Debian's opencv-data for the paper's four person types, with their class names:
/// frontal_face, profile_face, full_body, upper_body (under dir, default /usr/share/opencv4/haarcascades).
std::vector<CascadeSettings> defaultCascades(const std::string& dir = "/usr/share/opencv4/haarcascades");

/**
 * Several detectors run on the same image, their class names mapped to object types, bearings and ranges added.
 * Detections whose type maps to "" are dropped.
 */
class DetectorSet
{
public:
  void add(std::unique_ptr<ObjectDetector> detector);
  void setTypeMap(ObjectTypeMap map)
  {
    type_map_ = std::move(map);
  }
  const ObjectTypeMap& typeMap() const
  {
    return type_map_;
  }
  std::size_t size() const
  {
    return detectors_.size();
  }
  const ObjectDetector& detector(std::size_t i) const
  {
    return *detectors_[i];
  }
  /**
   * Runs every detector. camera: intrinsics of image (invalid: a 60 deg field of view is assumed); depth: aligned
   * depth image or empty. False with the first detector's reason when the image cannot be processed.
   */
  bool detect(const cv::Mat& image, const CameraIntrinsics& camera, const cv::Mat& depth,
              std::vector<VisualDetection>* out, std::string* error);

private:
  std::vector<std::unique_ptr<ObjectDetector>> detectors_;
  ObjectTypeMap type_map_;
};

/// Draws the boxes with "type score" labels on a BGR copy of image (debug output).
cv::Mat drawDetections(const cv::Mat& image, const std::vector<VisualDetection>& detections);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_OBJECT_DETECTOR_H
