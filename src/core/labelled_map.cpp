#include "semantic_places/core/labelled_map.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/number_format.h"

namespace semantic_places
{
namespace
{
namespace fs = std::filesystem;

/// Shortest round-trip decimal (number_format.h), with this format's spelling of non-finite values.
std::string formatDouble(double v)
{
  if (!std::isfinite(v))
  {
    return v > 0 ? ".inf" : (v < 0 ? "-.inf" : ".nan");
  }
  return formatShortestDouble(v);
}

/**
 * Reads the image size from a PNG IHDR or a PGM/PPM header without decoding, so that an absurd image is rejected
 * before OpenCV allocates it. Returns false for other formats (the size is then checked after decoding).
 */
bool peekImageSize(const std::string& path, long long* width, long long* height)
{
  std::ifstream in(path, std::ios::binary);
  std::array<unsigned char, 24> head{};
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  const std::streamsize got = in.gcount();
  static const unsigned char PNG_SIGNATURE[8] = {0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a};
  if (got >= 24 && std::equal(PNG_SIGNATURE, PNG_SIGNATURE + 8, head.begin()) && head[12] == 'I' && head[13] == 'H' &&
      head[14] == 'D' && head[15] == 'R')
  {
    auto be32 = [&head](int i)
    {
      return (static_cast<long long>(head[i]) << 24) | (static_cast<long long>(head[i + 1]) << 16) |
             (static_cast<long long>(head[i + 2]) << 8) | static_cast<long long>(head[i + 3]);
    };
    *width = be32(16);
    *height = be32(20);
    return true;
  }
  if (got >= 2 && head[0] == 'P' && head[1] >= '1' && head[1] <= '6')
  {
    // Netpbm: magic, then width and height as decimal tokens; '#' starts a comment to the end of the line.
    in.clear();
    in.seekg(2);
    long long values[2] = {0, 0};
    for (long long& value : values)
    {
      int c = in.get();
      while (c != EOF && (std::isspace(c) || c == '#'))
      {
        if (c == '#')
        {
          while (c != EOF && c != '\n')
          {
            c = in.get();
          }
        }
        c = in.get();
      }
      if (c == EOF || !std::isdigit(c))
      {
        return false;
      }
      while (c != EOF && std::isdigit(c) && value < (1LL << 40))
      {
        value = value * 10 + (c - '0');
        c = in.get();
      }
    }
    *width = values[0];
    *height = values[1];
    return true;
  }
  return false;
}

/// Reads an 8-bit image with the checks common to map.png and labels.png. *what names the role for messages.
bool readImage(const std::string& path, const char* what, cv::Mat* out, std::string* error)
{
  std::error_code ec;
  if (!fs::exists(path, ec))
  {
    *error = path + ": " + what + " not found";
    return false;
  }
  if (!fs::is_regular_file(path, ec))
  {
    *error = path + ": " + what + " is not a regular file";
    return false;
  }
  long long w = 0;
  long long h = 0;
  if (peekImageSize(path, &w, &h) && (w > LabelledMap::MAX_SIDE || h > LabelledMap::MAX_SIDE))
  {
    *error = path + ": " + what + " is " + std::to_string(w) + " x " + std::to_string(h) +
             " px, larger than the limit of " + std::to_string(LabelledMap::MAX_SIDE) + " px a side";
    return false;
  }
  cv::Mat img;
  try
  {
    img = cv::imread(path, cv::IMREAD_UNCHANGED);
  }
  catch (const cv::Exception& e)
  {
    *error = path + ": " + what + " cannot be decoded (" + e.what() + ")";
    return false;
  }
  if (img.empty())
  {
    *error = path + ": " + what + " cannot be read as an image (unsupported or corrupt file)";
    return false;
  }
  if (img.cols > LabelledMap::MAX_SIDE || img.rows > LabelledMap::MAX_SIDE)
  {
    *error = path + ": " + what + " is " + std::to_string(img.cols) + " x " + std::to_string(img.rows) +
             " px, larger than the limit of " + std::to_string(LabelledMap::MAX_SIDE) + " px a side";
    return false;
  }
  if (img.depth() != CV_8U)
  {
    *error =
        path + ": " + what + " must be 8 bits per channel (it has OpenCV depth " + std::to_string(img.depth()) + ")";
    return false;
  }
  *out = img;
  return true;
}

/**
 * map_server trinary/scale conversion of an 8-bit image of 1-4 channels to CellState.
 * Trinary: v = mean over all channels (alpha included, as map_server does in trinary mode).
 * Scale: v = mean over the colour channels; alpha == 0 -> UNKNOWN.
 */
cv::Mat toStates(const cv::Mat& img, bool negate, double occupied_thresh, double free_thresh, bool scale_mode)
{
  const int n_channels = img.channels();
  const bool has_alpha = n_channels == 2 || n_channels == 4;
  const int avg_channels = (scale_mode && has_alpha) ? n_channels - 1 : n_channels;
  // Classify by the channel sum, which takes at most 255 * 4 + 1 values.
  std::vector<uint8_t> lut(static_cast<std::size_t>(255 * avg_channels + 1));
  for (std::size_t sum = 0; sum < lut.size(); ++sum)
  {
    double v = static_cast<double>(sum) / avg_channels;
    if (negate)
    {
      v = 255.0 - v;
    }
    const double p = (255.0 - v) / 255.0;
    CellState s = CellState::UNKNOWN;
    if (p > occupied_thresh)
    {
      s = CellState::OCCUPIED;
    }
    else if (p < free_thresh)
    {
      s = CellState::FREE;
    }
    lut[sum] = static_cast<uint8_t>(s);
  }
  cv::Mat states(img.rows, img.cols, CV_8UC1);
  for (int r = 0; r < img.rows; ++r)
  {
    const uint8_t* src = img.ptr<uint8_t>(r);
    uint8_t* dst = states.ptr<uint8_t>(r);
    for (int c = 0; c < img.cols; ++c)
    {
      const uint8_t* px = src + static_cast<std::size_t>(c) * n_channels;
      int sum = 0;
      for (int k = 0; k < avg_channels; ++k)
      {
        sum += px[k];
      }
      dst[c] = lut[static_cast<std::size_t>(sum)];
      if (scale_mode && has_alpha && px[n_channels - 1] == 0)
      {
        dst[c] = static_cast<uint8_t>(CellState::UNKNOWN);
      }
    }
  }
  return states;
}

/// Reads a required or optional scalar key with a typed error message.
template <typename T>
bool readKey(const YAML::Node& node, const std::string& key, const std::string& file, const char* type_name, T* value,
             std::string* error, bool required = true)
{
  const YAML::Node child = node[key];
  if (!child)
  {
    if (required)
    {
      *error = file + ": missing key '" + key + "'";
    }
    return !required;
  }
  try
  {
    *value = child.as<T>();
  }
  catch (const YAML::Exception&)
  {
    *error = file + ": key '" + key + "' must be " + type_name;
    return false;
  }
  return true;
}

/// True when text is well-formed UTF-8 (no overlong forms, surrogates or code points above U+10FFFF).
bool isUtf8(const std::string& text)
{
  std::size_t i = 0;
  while (i < text.size())
  {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    std::size_t extra = 0;
    unsigned int cp = 0;
    if (c < 0x80)
    {
      ++i;
      continue;
    }
    if (c >= 0xc2 && c <= 0xdf)
    {
      extra = 1;
      cp = c & 0x1f;
    }
    else if (c >= 0xe0 && c <= 0xef)
    {
      extra = 2;
      cp = c & 0x0f;
    }
    else if (c >= 0xf0 && c <= 0xf4)
    {
      extra = 3;
      cp = c & 0x07;
    }
    else
    {
      return false;
    }
    if (i + extra >= text.size())
    {
      return false;
    }
    for (std::size_t k = 1; k <= extra; ++k)
    {
      const unsigned char cc = static_cast<unsigned char>(text[i + k]);
      if ((cc & 0xc0) != 0x80)
      {
        return false;
      }
      cp = (cp << 6) | (cc & 0x3f);
    }
    if ((extra == 2 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) ||
        (extra == 3 && (cp < 0x10000 || cp > 0x10ffff)))
    {
      return false;
    }
    i += extra + 1;
  }
  return true;
}

/// A class name is non-empty UTF-8 text without control characters (it is written back to YAML and to ROS messages,
/// which would otherwise change it).
bool validClassName(const std::string& name)
{
  if (name.empty())
  {
    return false;
  }
  for (const char ch : name)
  {
    if (static_cast<unsigned char>(ch) < 0x20)
    {
      return false;
    }
  }
  return isUtf8(name);
}

std::string resolveRelative(const std::string& yaml_path, const std::string& image)
{
  const fs::path p(image);
  if (p.is_absolute())
  {
    return image;
  }
  return (fs::path(yaml_path).parent_path() / p).string();
}
}  // namespace

LabelledMap::LabelledMap()
    : resolution_(0.0)
    , origin_x_(0.0)
    , origin_y_(0.0)
    , origin_yaw_(0.0)
    , cos_yaw_(1.0)
    , sin_yaw_(0.0)
    , names_by_id_(256, UNLABELLED_CLASS)
{
}

void LabelledMap::setGeometry(double resolution, double origin_x, double origin_y, double origin_yaw)
{
  resolution_ = resolution;
  origin_x_ = origin_x;
  origin_y_ = origin_y;
  origin_yaw_ = origin_yaw;
  cos_yaw_ = std::cos(origin_yaw);
  sin_yaw_ = std::sin(origin_yaw);
}

void LabelledMap::setClasses(const std::map<int, std::string>& classes)
{
  classes_ = classes;
  names_by_id_.assign(256, UNLABELLED_CLASS);
  for (const auto& entry : classes_)
  {
    names_by_id_[static_cast<std::size_t>(entry.first)] = entry.second;
  }
}

bool LabelledMap::load(const std::string& yaml_path, LabelledMap* map, std::string* error,
                       std::vector<std::string>* warnings)
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  std::error_code ec;
  if (!fs::exists(yaml_path, ec))
  {
    *err = yaml_path + ": map YAML not found";
    return false;
  }
  if (!fs::is_regular_file(yaml_path, ec))
  {
    *err = yaml_path + ": map YAML is not a regular file";
    return false;
  }
  const std::uintmax_t yaml_bytes = fs::file_size(yaml_path, ec);
  if (!ec && yaml_bytes > MAX_YAML_BYTES)
  {
    *err = yaml_path + ": map YAML is " + std::to_string(yaml_bytes) + " bytes, larger than the limit of " +
           std::to_string(MAX_YAML_BYTES >> 10) + " KiB (corrupt, or not a map_server YAML)";
    return false;
  }
  YAML::Node doc;
  try
  {
    doc = YAML::LoadFile(yaml_path);
  }
  catch (const YAML::ParserException& e)
  {
    *err = yaml_path + ": bad YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  catch (const YAML::Exception& e)
  {
    *err = yaml_path + ": cannot read YAML (" + e.msg + ")";
    return false;
  }
  if (!doc.IsMap())
  {
    *err = yaml_path + ": bad YAML: the document must be a mapping with keys image, resolution, origin, ...";
    return false;
  }

  std::string image;
  double resolution = 0.0;
  double occupied_thresh = 0.0;
  double free_thresh = 0.0;
  if (!readKey(doc, "image", yaml_path, "a file name", &image, err) ||
      !readKey(doc, "resolution", yaml_path, "a number", &resolution, err) ||
      !readKey(doc, "occupied_thresh", yaml_path, "a number", &occupied_thresh, err) ||
      !readKey(doc, "free_thresh", yaml_path, "a number", &free_thresh, err))
  {
    return false;
  }
  if (image.empty())
  {
    *err = yaml_path + ": key 'image' is empty";
    return false;
  }
  if (!std::isfinite(resolution) || resolution <= 0.0)
  {
    *err =
        yaml_path + ": resolution must be a positive number of metres per pixel (got " + formatDouble(resolution) + ")";
    return false;
  }
  if (!(occupied_thresh >= 0.0 && occupied_thresh <= 1.0 && free_thresh >= 0.0 && free_thresh <= 1.0))
  {
    *err = yaml_path + ": occupied_thresh and free_thresh must lie in [0, 1]";
    return false;
  }
  if (free_thresh > occupied_thresh)
  {
    *err = yaml_path + ": free_thresh (" + formatDouble(free_thresh) + ") is greater than occupied_thresh (" +
           formatDouble(occupied_thresh) + ")";
    return false;
  }
  const YAML::Node origin_node = doc["origin"];
  if (!origin_node)
  {
    *err = yaml_path + ": missing key 'origin'";
    return false;
  }
  std::vector<double> origin;
  try
  {
    origin = origin_node.as<std::vector<double>>();
  }
  catch (const YAML::Exception&)
  {
    origin.clear();
  }
  if (origin.size() != 3 || !std::isfinite(origin[0]) || !std::isfinite(origin[1]) || !std::isfinite(origin[2]))
  {
    *err = yaml_path + ": key 'origin' must be a list of three numbers [x, y, yaw]";
    return false;
  }
  const YAML::Node negate_node = doc["negate"];
  if (!negate_node)
  {
    *err = yaml_path + ": missing key 'negate'";
    return false;
  }
  bool negate = false;
  try
  {
    const int n = negate_node.as<int>();
    if (n != 0 && n != 1)
    {
      *err = yaml_path + ": key 'negate' must be 0 or 1";
      return false;
    }
    negate = n == 1;
  }
  catch (const YAML::Exception&)
  {
    try
    {
      negate = negate_node.as<bool>();
    }
    catch (const YAML::Exception&)
    {
      *err = yaml_path + ": key 'negate' must be 0 or 1";
      return false;
    }
  }
  std::string mode = "trinary";
  if (!readKey(doc, "mode", yaml_path, "a string", &mode, err, false))
  {
    return false;
  }
  if (mode != "trinary" && mode != "scale")
  {
    *err = yaml_path + ": mode '" + mode + "' is not supported (use trinary or scale)";
    return false;
  }

  const std::string image_path = resolveRelative(yaml_path, image);
  cv::Mat img;
  if (!readImage(image_path, "map image", &img, err))
  {
    return false;
  }
  if (img.channels() > 4)
  {
    *err = image_path + ": map image has " + std::to_string(img.channels()) + " channels (1 to 4 expected)";
    return false;
  }

  // Optional labels section.
  std::map<int, std::string> classes;
  cv::Mat labels;
  const YAML::Node labels_node = doc["labels"];
  if (labels_node)
  {
    if (!labels_node.IsMap())
    {
      *err = yaml_path + ": key 'labels' must be a mapping {image: ..., classes: {id: name}}";
      return false;
    }
    std::string labels_image;
    if (!readKey(labels_node, "image", yaml_path, "a file name", &labels_image, err))
    {
      *err += " (in section 'labels')";
      return false;
    }
    const YAML::Node classes_node = labels_node["classes"];
    if (!classes_node)
    {
      *err = yaml_path + ": missing key 'classes' in section 'labels'";
      return false;
    }
    if (!classes_node.IsMap())
    {
      *err = yaml_path + ": labels.classes must be a mapping {id: name}";
      return false;
    }
    for (const auto& entry : classes_node)
    {
      int id = -1;
      std::string name;
      try
      {
        id = entry.first.as<int>();
        name = entry.second.as<std::string>();
      }
      catch (const YAML::Exception&)
      {
        *err = yaml_path + ": labels.classes entries must be integer id: name";
        return false;
      }
      if (id < 0 || id > 255)
      {
        *err = yaml_path + ": class id " + std::to_string(id) + " in labels.classes is outside 0..255";
        return false;
      }
      if (!validClassName(name))
      {
        *err = yaml_path + ": class id " + std::to_string(id) + " has an empty or invalid name";
        return false;
      }
      if (id == 0)
      {
        if (name != UNLABELLED_CLASS)
        {
          *err = yaml_path + ": class id 0 is reserved for '" + UNLABELLED_CLASS + "' (got '" + name + "')";
          return false;
        }
        continue;
      }
      if (name == UNLABELLED_CLASS)
      {
        *err = yaml_path + ": class id " + std::to_string(id) + " may not be named '" + UNLABELLED_CLASS + "'";
        return false;
      }
      if (classes.count(id) != 0)
      {
        *err = yaml_path + ": class id " + std::to_string(id) + " is listed twice";
        return false;
      }
      classes[id] = name;
    }
    const std::string labels_path = resolveRelative(yaml_path, labels_image);
    if (!readImage(labels_path, "label image", &labels, err))
    {
      return false;
    }
    if (labels.channels() != 1)
    {
      *err = labels_path + ": label image must have 1 channel (it has " + std::to_string(labels.channels()) + ")";
      return false;
    }
    if (labels.cols != img.cols || labels.rows != img.rows)
    {
      *err = labels_path + ": label image is " + std::to_string(labels.cols) + " x " + std::to_string(labels.rows) +
             " px but the map image " + image_path + " is " + std::to_string(img.cols) + " x " +
             std::to_string(img.rows) + " px";
      return false;
    }
    // Ids in the image that are not listed become unlabelled (warning level).
    std::array<std::size_t, 256> hist{};
    for (int r = 0; r < labels.rows; ++r)
    {
      const uint8_t* row = labels.ptr<uint8_t>(r);
      for (int c = 0; c < labels.cols; ++c)
      {
        ++hist[row[c]];
      }
    }
    std::array<uint8_t, 256> keep{};
    for (int id = 0; id < 256; ++id)
    {
      keep[static_cast<std::size_t>(id)] = static_cast<uint8_t>((id == 0 || classes.count(id) != 0) ? id : 0);
      if (id != 0 && hist[static_cast<std::size_t>(id)] > 0 && classes.count(id) == 0 && warnings != nullptr)
      {
        warnings->push_back(labels_path + ": class id " + std::to_string(id) + " (" +
                            std::to_string(hist[static_cast<std::size_t>(id)]) +
                            " px) is not listed in labels.classes; those pixels are treated as unlabelled");
      }
    }
    cv::LUT(labels, cv::Mat(1, 256, CV_8UC1, keep.data()), labels);
  }
  else
  {
    labels = cv::Mat::zeros(img.rows, img.cols, CV_8UC1);
  }

  LabelledMap loaded;
  loaded.states_ = toStates(img, negate, occupied_thresh, free_thresh, mode == "scale");
  loaded.labels_ = labels;
  loaded.setGeometry(resolution, origin[0], origin[1], origin[2]);
  loaded.setClasses(classes);
  loaded.yaml_path_ = yaml_path;
  std::string text;
  if (readKey(doc, "source", yaml_path, "a string", &text, err, false))
  {
    loaded.source_ = text;
  }
  text.clear();
  if (readKey(doc, "license", yaml_path, "a string", &text, err, false))
  {
    loaded.license_ = text;
  }
  err->clear();
  *map = std::move(loaded);
  return true;
}

bool LabelledMap::create(const cv::Mat& states, const cv::Mat& labels, double resolution, double origin_x,
                         double origin_y, double origin_yaw, const std::map<int, std::string>& classes,
                         LabelledMap* map, std::string* error)
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  if (states.empty() || states.type() != CV_8UC1)
  {
    *err = "LabelledMap::create: states must be a non-empty CV_8UC1 image";
    return false;
  }
  if (states.cols > MAX_SIDE || states.rows > MAX_SIDE)
  {
    *err = "LabelledMap::create: grid larger than " + std::to_string(MAX_SIDE) + " px a side";
    return false;
  }
  if (!labels.empty() && (labels.type() != CV_8UC1 || labels.size() != states.size()))
  {
    *err = "LabelledMap::create: labels must be CV_8UC1 and the size of states";
    return false;
  }
  if (!std::isfinite(resolution) || resolution <= 0.0)
  {
    *err = "LabelledMap::create: resolution must be positive";
    return false;
  }
  if (!std::isfinite(origin_x) || !std::isfinite(origin_y) || !std::isfinite(origin_yaw))
  {
    *err = "LabelledMap::create: origin must be finite";
    return false;
  }
  double max_state = 0.0;
  cv::minMaxLoc(states, nullptr, &max_state);
  if (max_state > static_cast<double>(CellState::UNKNOWN))
  {
    *err = "LabelledMap::create: states hold values other than FREE, OCCUPIED, UNKNOWN";
    return false;
  }
  for (const auto& entry : classes)
  {
    if (entry.first < 1 || entry.first > 255 || !validClassName(entry.second) || entry.second == UNLABELLED_CLASS)
    {
      *err = "LabelledMap::create: class " + std::to_string(entry.first) + " '" + entry.second +
             "' is invalid (ids 1..255, non-empty names other than 'unlabelled')";
      return false;
    }
  }
  if (!labels.empty())
  {
    for (int r = 0; r < labels.rows; ++r)
    {
      const uint8_t* row = labels.ptr<uint8_t>(r);
      for (int c = 0; c < labels.cols; ++c)
      {
        if (row[c] != 0 && classes.count(row[c]) == 0)
        {
          *err = "LabelledMap::create: label id " + std::to_string(row[c]) + " is used but not listed in classes";
          return false;
        }
      }
    }
  }
  LabelledMap created;
  created.states_ = states.clone();
  created.labels_ = labels.empty() ? cv::Mat::zeros(states.rows, states.cols, CV_8UC1) : labels.clone();
  created.setGeometry(resolution, origin_x, origin_y, origin_yaw);
  created.setClasses(classes);
  *map = std::move(created);
  return true;
}

bool LabelledMap::save(const std::string& dir, std::string* error) const
{
  std::string local_error;
  std::string* err = error != nullptr ? error : &local_error;
  if (empty())
  {
    *err = dir + ": cannot save an empty map";
    return false;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
  {
    *err = dir + ": cannot create folder (" + ec.message() + ")";
    return false;
  }
  // map_saver's encoding: occupied 0, free 254, unknown 205 (p = 0.196 is not < free_thresh 0.196).
  std::array<uint8_t, 256> lut{};
  lut.fill(205);
  lut[static_cast<std::size_t>(CellState::FREE)] = 254;
  lut[static_cast<std::size_t>(CellState::OCCUPIED)] = 0;
  cv::Mat grey;
  cv::LUT(states_, cv::Mat(1, 256, CV_8UC1, lut.data()), grey);

  std::vector<uchar> png;
  const fs::path base(dir);
  if (!cv::imencode(".png", grey, png) || !writeFileAtomic((base / "map.png").string(), png.data(), png.size(), err))
  {
    if (err->empty())
    {
      *err = (base / "map.png").string() + ": PNG encoding failed";
    }
    return false;
  }
  png.clear();
  if (!cv::imencode(".png", labels_, png) ||
      !writeFileAtomic((base / "labels.png").string(), png.data(), png.size(), err))
  {
    if (err->empty())
    {
      *err = (base / "labels.png").string() + ": PNG encoding failed";
    }
    return false;
  }

  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "image" << YAML::Value << "map.png";
  out << YAML::Key << "resolution" << YAML::Value << formatDouble(resolution_);
  out << YAML::Key << "origin" << YAML::Value << YAML::Flow << YAML::BeginSeq << formatDouble(origin_x_)
      << formatDouble(origin_y_) << formatDouble(origin_yaw_) << YAML::EndSeq;
  out << YAML::Key << "negate" << YAML::Value << 0;
  out << YAML::Key << "occupied_thresh" << YAML::Value << "0.65";
  out << YAML::Key << "free_thresh" << YAML::Value << "0.196";
  out << YAML::Key << "labels" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "image" << YAML::Value << "labels.png";
  out << YAML::Key << "classes" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& entry : classes_)
  {
    out << YAML::Key << entry.first << YAML::Value << YAML::DoubleQuoted << entry.second;
  }
  out << YAML::EndMap;
  out << YAML::EndMap;
  if (!source_.empty())
  {
    out << YAML::Key << "source" << YAML::Value << YAML::DoubleQuoted << source_;
  }
  if (!license_.empty())
  {
    out << YAML::Key << "license" << YAML::Value << YAML::DoubleQuoted << license_;
  }
  out << YAML::EndMap;
  if (!out.good())
  {
    *err = dir + ": YAML emitter failed (" + out.GetLastError() + ")";
    return false;
  }
  std::string text = out.c_str();
  text += "\n";
  return writeFileAtomic((base / "map.yaml").string(), text, err);
}

CellState LabelledMap::state(int col, int row) const
{
  if (!contains(col, row))
  {
    return CellState::UNKNOWN;
  }
  return static_cast<CellState>(states_.at<uint8_t>(row, col));
}

int LabelledMap::classId(int col, int row) const
{
  if (!contains(col, row))
  {
    return 0;
  }
  return labels_.at<uint8_t>(row, col);
}

const std::string& LabelledMap::className(int col, int row) const
{
  return names_by_id_[static_cast<std::size_t>(classId(col, row))];
}

const std::string& LabelledMap::classNameOf(int class_id) const
{
  if (class_id < 0 || class_id > 255)
  {
    return names_by_id_[0];
  }
  return names_by_id_[static_cast<std::size_t>(class_id)];
}

int LabelledMap::classIdOf(const std::string& name) const
{
  if (name == UNLABELLED_CLASS)
  {
    return 0;
  }
  for (const auto& entry : classes_)
  {
    if (entry.second == name)
    {
      return entry.first;
    }
  }
  return -1;
}

void LabelledMap::worldToGrid(double x, double y, double* gx, double* gy) const
{
  const double dx = x - origin_x_;
  const double dy = y - origin_y_;
  // Rotate into the grid frame (inverse of the origin yaw), then scale to cells.
  *gx = (cos_yaw_ * dx + sin_yaw_ * dy) / resolution_;
  *gy = (-sin_yaw_ * dx + cos_yaw_ * dy) / resolution_;
}

bool LabelledMap::worldToCell(double x, double y, int* col, int* row) const
{
  double gx = 0.0;
  double gy = 0.0;
  worldToGrid(x, y, &gx, &gy);
  const double fc = std::floor(gx);
  const double fr = std::floor(gy);
  // Clamp before converting so that far-away points cannot overflow int.
  const double lim = 4.0 * MAX_SIDE;
  *col = static_cast<int>(std::max(-lim, std::min(lim, fc)));
  *row = height() - 1 - static_cast<int>(std::max(-lim, std::min(lim, fr)));
  return contains(*col, *row);
}

void LabelledMap::cellToWorld(int col, int row, double* x, double* y) const
{
  const double lx = (col + 0.5) * resolution_;
  const double ly = (height() - 1 - row + 0.5) * resolution_;
  *x = origin_x_ + cos_yaw_ * lx - sin_yaw_ * ly;
  *y = origin_y_ + sin_yaw_ * lx + cos_yaw_ * ly;
}

std::map<int, std::size_t> LabelledMap::labelCounts(bool free_only) const
{
  std::array<std::size_t, 256> hist{};
  for (int r = 0; r < labels_.rows; ++r)
  {
    const uint8_t* lab = labels_.ptr<uint8_t>(r);
    const uint8_t* st = states_.ptr<uint8_t>(r);
    for (int c = 0; c < labels_.cols; ++c)
    {
      if (!free_only || st[c] == static_cast<uint8_t>(CellState::FREE))
      {
        ++hist[lab[c]];
      }
    }
  }
  std::map<int, std::size_t> counts;
  for (int id = 0; id < 256; ++id)
  {
    if (hist[static_cast<std::size_t>(id)] > 0)
    {
      counts[id] = hist[static_cast<std::size_t>(id)];
    }
  }
  return counts;
}

std::vector<std::size_t> LabelledMap::stateCounts() const
{
  std::vector<std::size_t> counts(3, 0);
  for (int r = 0; r < states_.rows; ++r)
  {
    const uint8_t* st = states_.ptr<uint8_t>(r);
    for (int c = 0; c < states_.cols; ++c)
    {
      ++counts[st[c]];
    }
  }
  return counts;
}

}  // namespace semantic_places
