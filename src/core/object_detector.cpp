#include "semantic_places/core/object_detector.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

namespace semantic_places
{
namespace
{
constexpr double DEFAULT_HFOV = 1.0471975511965976;  // rad, 60 deg, when the intrinsics are unknown

bool fileReadable(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return in.good() && in.peek() != std::ifstream::traits_type::eof();
}

/// Downscale factor so that the image is at most max_width wide (1 = unchanged).
double downscale(const cv::Mat& image, double max_width, cv::Mat* out)
{
  if (max_width > 0.0 && image.cols > max_width)
  {
    const double f = max_width / image.cols;
    cv::resize(image, *out, cv::Size(), f, f, cv::INTER_AREA);
    return f;
  }
  *out = image;
  return 1.0;
}

cv::Rect scaleBack(const cv::Rect& r, double f)
{
  if (f == 1.0)
  {
    return r;
  }
  return cv::Rect(static_cast<int>(std::lround(r.x / f)), static_cast<int>(std::lround(r.y / f)),
                  static_cast<int>(std::lround(r.width / f)), static_cast<int>(std::lround(r.height / f)));
}

bool toGrey(const cv::Mat& image, cv::Mat* grey, std::string* error)
{
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
  {
    *error = "expected a non-empty 8-bit grey or BGR image";
    return false;
  }
  if (image.channels() == 3)
  {
    cv::cvtColor(image, *grey, cv::COLOR_BGR2GRAY);
  }
  else
  {
    *grey = image;
  }
  return true;
}
}  // namespace

CameraIntrinsics CameraIntrinsics::fromFieldOfView(int width, int height, double hfov)
{
  CameraIntrinsics c;
  c.fx = 0.5 * width / std::tan(0.5 * hfov);
  c.fy = c.fx;
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

double bearingOfColumn(double u, const CameraIntrinsics& camera)
{
  return std::atan2(camera.cx - u, camera.fx);
}

double rangeFromDepth(const cv::Mat& depth, const cv::Rect& box, const CameraIntrinsics& camera)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (depth.empty() || (depth.type() != CV_32FC1 && depth.type() != CV_16UC1) || !camera.valid())
  {
    return nan;
  }
  const cv::Rect inner(box.x + box.width / 4, box.y + box.height / 4, std::max(1, box.width / 2),
                       std::max(1, box.height / 2));
  const cv::Rect r = inner & cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<double> values;
  for (int v = r.y; v < r.y + r.height; ++v)
  {
    for (int u = r.x; u < r.x + r.width; ++u)
    {
      const double z = depth.type() == CV_32FC1 ? depth.at<float>(v, u) : depth.at<uint16_t>(v, u) * 1e-3;
      if (std::isfinite(z) && z > 0.0)
      {
        values.push_back(z);
      }
    }
  }
  if (values.empty())
  {
    return nan;
  }
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  const double z = values[values.size() / 2];
  const double xu = (box.x + 0.5 * box.width - camera.cx) / camera.fx;
  return z * std::sqrt(1.0 + xu * xu);
}

// ---------------------------------------------------------------------------------------------------------------
void ObjectTypeMap::add(const std::string& detector_class, const std::string& type)
{
  map_[detector_class] = type;
}

std::string ObjectTypeMap::typeOf(const std::string& detector_class) const
{
  const auto it = map_.find(detector_class);
  if (it != map_.end())
  {
    return it->second;
  }
  return keep_unmapped_ ? detector_class : std::string();
}

bool ObjectTypeMap::load(const std::string& path, ObjectTypeMap* out, std::string* error)
{
  std::ifstream in(path);
  if (!in)
  {
    *error = path + ": cannot read the file";
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), path, out, error);
}

bool ObjectTypeMap::parse(const std::string& yaml, const std::string& source, ObjectTypeMap* out, std::string* error)
{
  ObjectTypeMap m;
  try
  {
    const YAML::Node root = YAML::Load(yaml);
    if (!root.IsMap())
    {
      *error = source + ": expected a mapping with keys keep_unmapped and classes";
      return false;
    }
    for (const auto& kv : root)
    {
      const std::string key = kv.first.as<std::string>();
      if (key == "keep_unmapped")
      {
        m.keep_unmapped_ = kv.second.as<bool>();
      }
      else if (key == "classes")
      {
        if (!kv.second.IsMap())
        {
          *error = source + ": classes: expected a mapping detector_class: type";
          return false;
        }
        for (const auto& c : kv.second)
        {
          m.add(c.first.as<std::string>(), c.second.IsNull() ? std::string() : c.second.as<std::string>());
        }
      }
      else
      {
        *error = source + ": unknown key '" + key + "'";
        return false;
      }
    }
  }
  catch (const YAML::Exception& e)
  {
    *error = source + ": " + e.what();
    return false;
  }
  *out = std::move(m);
  return true;
}

// ---------------------------------------------------------------------------------------------------------------
bool CascadeDetector::create(const CascadeSettings& settings, std::unique_ptr<ObjectDetector>* out, std::string* error)
{
  if (!(settings.scale_factor > 1.0) || settings.min_neighbors < 0 || settings.min_size < 0 || settings.max_size < 0)
  {
    *error = settings.file + ": need scale_factor > 1, min_neighbors >= 0, min_size >= 0, max_size >= 0";
    return false;
  }
  if (!fileReadable(settings.file))
  {
    *error = settings.file + ": cascade file missing or unreadable";
    return false;
  }
  std::unique_ptr<CascadeDetector> d(new CascadeDetector());
  d->settings_ = settings;
  if (d->settings_.detector_class.empty())
  {
    d->settings_.detector_class = settings.file;
  }
  bool ok = false;
  try
  {
    ok = d->cascade_.load(settings.file) && !d->cascade_.empty();
  }
  catch (const cv::Exception& e)
  {
    *error = settings.file + ": not a cascade: " + e.what();
    return false;
  }
  if (!ok)
  {
    *error = settings.file + ": not a Haar or LBP cascade";
    return false;
  }
  *out = std::move(d);
  return true;
}

bool CascadeDetector::detect(const cv::Mat& image, std::vector<VisualDetection>* out, std::string* error)
{
  cv::Mat grey;
  if (!toGrey(image, &grey, error))
  {
    return false;
  }
  cv::Mat small;
  const double f = downscale(grey, settings_.max_image_width, &small);
  cv::Mat eq;
  cv::equalizeHist(small, eq);
  std::vector<cv::Rect> boxes;
  std::vector<int> neighbours;
  const int min_side = static_cast<int>(std::lround(settings_.min_size * f));
  const int max_side = static_cast<int>(std::lround(settings_.max_size * f));
  cascade_.detectMultiScale(eq, boxes, neighbours, settings_.scale_factor, settings_.min_neighbors, 0,
                            cv::Size(min_side, min_side), cv::Size(max_side, max_side));
  for (std::size_t i = 0; i < boxes.size(); ++i)
  {
    VisualDetection d;
    d.detector_class = settings_.detector_class;
    const double n = i < neighbours.size() ? neighbours[i] : 0.0;
    d.score = n / (n + settings_.min_neighbors + 1.0);
    d.box = scaleBack(boxes[i], f);
    out->push_back(d);
  }
  return true;
}

std::string CascadeDetector::describe() const
{
  return "cascade " + settings_.detector_class + " (" + settings_.file + ")";
}

// ---------------------------------------------------------------------------------------------------------------
bool HogPeopleDetector::create(const HogSettings& settings, std::unique_ptr<ObjectDetector>* out, std::string* error)
{
  if (!(settings.scale > 1.0) || settings.win_stride <= 0 || !std::isfinite(settings.hit_threshold))
  {
    *error = "hog: need scale > 1, win_stride > 0 and a finite hit_threshold";
    return false;
  }
  std::unique_ptr<HogPeopleDetector> d(new HogPeopleDetector());
  d->settings_ = settings;
  d->hog_.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  *out = std::move(d);
  return true;
}

bool HogPeopleDetector::detect(const cv::Mat& image, std::vector<VisualDetection>* out, std::string* error)
{
  if (image.empty() || image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3))
  {
    *error = "expected a non-empty 8-bit grey or BGR image";
    return false;
  }
  cv::Mat small;
  const double f = downscale(image, settings_.max_image_width, &small);
  if (small.cols < hog_.winSize.width || small.rows < hog_.winSize.height)
  {
    return true;  // smaller than one window: nothing to find
  }
  std::vector<cv::Rect> boxes;
  std::vector<double> weights;
  hog_.detectMultiScale(small, boxes, weights, settings_.hit_threshold,
                        cv::Size(settings_.win_stride, settings_.win_stride), cv::Size(), settings_.scale);
  for (std::size_t i = 0; i < boxes.size(); ++i)
  {
    VisualDetection d;
    d.detector_class = settings_.detector_class;
    const double w = i < weights.size() ? weights[i] : 0.0;
    d.score = 1.0 / (1.0 + std::exp(-w));
    d.box = scaleBack(boxes[i], f) & cv::Rect(0, 0, image.cols, image.rows);
    out->push_back(d);
  }
  return true;
}

std::string HogPeopleDetector::describe() const
{
  return "hog " + settings_.detector_class + " (OpenCV default people detector)";
}

// ---------------------------------------------------------------------------------------------------------------
bool readClassNames(const std::string& path, std::vector<std::string>* names, std::string* error)
{
  std::ifstream in(path);
  if (!in)
  {
    *error = path + ": class-name file missing or unreadable";
    return false;
  }
  names->clear();
  std::string line;
  while (std::getline(in, line))
  {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t'))
    {
      line.pop_back();
    }
    names->push_back(line);
  }
  if (names->empty())
  {
    *error = path + ": class-name file is empty";
    return false;
  }
  return true;
}

bool DnnDetector::create(const DnnSettings& settings, std::unique_ptr<ObjectDetector>* out, std::string* error)
{
  if (settings.model.empty())
  {
    *error = "dnn: no model file given";
    return false;
  }
  if (!fileReadable(settings.model))
  {
    *error = settings.model + ": DNN model file missing or unreadable";
    return false;
  }
  if (!settings.config.empty() && !fileReadable(settings.config))
  {
    *error = settings.config + ": DNN config file missing or unreadable";
    return false;
  }
  if (settings.input_width <= 0 || settings.input_height <= 0 || !(settings.confidence_threshold >= 0.0) ||
      !(settings.nms_threshold >= 0.0))
  {
    *error = settings.model + ": need input_width, input_height > 0 and thresholds >= 0";
    return false;
  }
  std::unique_ptr<DnnDetector> d(new DnnDetector());
  d->settings_ = settings;
  if (!readClassNames(settings.class_names, &d->class_names_, error))
  {
    return false;
  }
  try
  {
    d->net_ = cv::dnn::readNet(settings.model, settings.config);
  }
  catch (const cv::Exception& e)
  {
    *error = settings.model + ": cannot read the DNN model: " + e.what();
    return false;
  }
  if (d->net_.empty())
  {
    *error = settings.model + ": cannot read the DNN model";
    return false;
  }
  d->net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  d->net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  d->output_names_ = d->net_.getUnconnectedOutLayersNames();
  *out = std::move(d);
  return true;
}

bool DnnDetector::detect(const cv::Mat& image, std::vector<VisualDetection>* out, std::string* error)
{
  if (image.empty() || image.depth() != CV_8U || image.channels() != 3)
  {
    *error = "expected a non-empty 8-bit BGR image";
    return false;
  }
  const cv::Mat blob =
      cv::dnn::blobFromImage(image, settings_.scale, cv::Size(settings_.input_width, settings_.input_height),
                             settings_.mean, settings_.swap_rb, false);
  std::vector<cv::Mat> outs;
  try
  {
    net_.setInput(blob);
    net_.forward(outs, output_names_);
  }
  catch (const cv::Exception& e)
  {
    *error = settings_.model + ": forward pass failed: " + e.what();
    return false;
  }
  std::map<int, std::vector<cv::Rect>> boxes;
  std::map<int, std::vector<float>> scores;
  const double W = image.cols;
  const double H = image.rows;
  for (const cv::Mat& o : outs)
  {
    if (o.dims == 4 && o.size[3] == 7)
    {
      // SSD DetectionOutput: [1, 1, N, 7] = image id, class id, confidence, x0, y0, x1, y1 (relative).
      const float* p = o.ptr<float>();
      const int n = o.size[2];
      for (int i = 0; i < n; ++i, p += 7)
      {
        if (p[2] < settings_.confidence_threshold)
        {
          continue;
        }
        const int cls = static_cast<int>(p[1]) - settings_.class_offset;
        const cv::Rect r(cv::Point(static_cast<int>(p[3] * W), static_cast<int>(p[4] * H)),
                         cv::Point(static_cast<int>(p[5] * W), static_cast<int>(p[6] * H)));
        boxes[cls].push_back(r);
        scores[cls].push_back(p[2]);
      }
    }
    else if (o.dims == 2 && o.cols > 5)
    {
      // YOLO rows: cx, cy, w, h (relative), objectness, class scores.
      for (int i = 0; i < o.rows; ++i)
      {
        const float* p = o.ptr<float>(i);
        const cv::Mat cls_scores(1, o.cols - 5, CV_32F, const_cast<float*>(p + 5));
        cv::Point best;
        double best_score = 0.0;
        cv::minMaxLoc(cls_scores, nullptr, &best_score, nullptr, &best);
        const double conf = best_score * (p[4] > 0.0f ? p[4] : 1.0f);
        if (conf < settings_.confidence_threshold)
        {
          continue;
        }
        const double cx = p[0] * W;
        const double cy = p[1] * H;
        const double w = p[2] * W;
        const double h = p[3] * H;
        boxes[best.x].push_back(cv::Rect(static_cast<int>(cx - 0.5 * w), static_cast<int>(cy - 0.5 * h),
                                         static_cast<int>(w), static_cast<int>(h)));
        scores[best.x].push_back(static_cast<float>(conf));
      }
    }
    else
    {
      *error = settings_.model + ": unsupported output layout (neither SSD [1,1,N,7] nor YOLO [N,5+C])";
      return false;
    }
  }
  for (const auto& kv : boxes)
  {
    std::vector<int> keep;
    cv::dnn::NMSBoxes(kv.second, scores[kv.first], static_cast<float>(settings_.confidence_threshold),
                      static_cast<float>(settings_.nms_threshold), keep);
    for (const int k : keep)
    {
      VisualDetection d;
      d.detector_class = kv.first >= 0 && kv.first < static_cast<int>(class_names_.size())
                             ? class_names_[kv.first]
                             : "class_" + std::to_string(kv.first);
      d.score = scores[kv.first][k];
      d.box = kv.second[k] & cv::Rect(0, 0, image.cols, image.rows);
      out->push_back(d);
    }
  }
  return true;
}

std::string DnnDetector::describe() const
{
  return "dnn " + settings_.model + " (" + std::to_string(class_names_.size()) + " classes)";
}

// ---------------------------------------------------------------------------------------------------------------
std::vector<CascadeSettings> defaultCascades(const std::string& dir)
{
  const std::pair<const char*, const char*> files[] = {
      {"haarcascade_frontalface_default.xml", "frontal_face"},
      {"haarcascade_profileface.xml", "profile_face"},
      {"haarcascade_fullbody.xml", "full_body"},
      {"haarcascade_upperbody.xml", "upper_body"},
  };
  std::vector<CascadeSettings> out;
  for (const auto& f : files)
  {
    CascadeSettings s;
    s.file = dir + "/" + f.first;
    s.detector_class = f.second;
    out.push_back(s);
  }
  return out;
}

void DetectorSet::add(std::unique_ptr<ObjectDetector> detector)
{
  detectors_.push_back(std::move(detector));
}

bool DetectorSet::detect(const cv::Mat& image, const CameraIntrinsics& camera, const cv::Mat& depth,
                         std::vector<VisualDetection>* out, std::string* error)
{
  out->clear();
  const CameraIntrinsics cam =
      camera.valid() ? camera : CameraIntrinsics::fromFieldOfView(image.cols, image.rows, DEFAULT_HFOV);
  std::vector<VisualDetection> raw;
  for (auto& d : detectors_)
  {
    if (!d->detect(image, &raw, error))
    {
      *error = d->describe() + ": " + *error;
      return false;
    }
  }
  for (VisualDetection& d : raw)
  {
    d.type = type_map_.typeOf(d.detector_class);
    if (d.type.empty())
    {
      continue;
    }
    d.bearing = bearingOfColumn(d.box.x + 0.5 * d.box.width, cam);
    d.range = rangeFromDepth(depth, d.box, cam);
    out->push_back(d);
  }
  return true;
}

cv::Mat drawDetections(const cv::Mat& image, const std::vector<VisualDetection>& detections)
{
  cv::Mat out;
  if (image.channels() == 1)
  {
    cv::cvtColor(image, out, cv::COLOR_GRAY2BGR);
  }
  else
  {
    out = image.clone();
  }
  for (const VisualDetection& d : detections)
  {
    const cv::Scalar colour(0, 255, 0);
    cv::rectangle(out, d.box, colour, 2);
    std::ostringstream label;
    label.precision(2);
    label << d.type << " " << std::fixed << d.score;
    cv::putText(out, label.str(), cv::Point(d.box.x, std::max(12, d.box.y - 4)), cv::FONT_HERSHEY_SIMPLEX, 0.45, colour,
                1);
  }
  return out;
}

}  // namespace semantic_places
