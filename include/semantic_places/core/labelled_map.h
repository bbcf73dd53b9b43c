/**
 * @file labelled_map.h
 * @brief An occupancy grid with a per-cell place class: a ROS map_server map plus a label image.
 *
 * File format (../shared/data/README.md "Labelled map format"): a map_server YAML (`image`, `resolution`,
 * `origin: [x, y, yaw]`, `negate`, `occupied_thresh`, `free_thresh`, optional `mode`) with an optional section
 * `labels: {image: labels.png, classes: {id: name, ...}}`; every label pixel value is a class id, 0 = unlabelled.
 *
 * Occupancy follows map_server (ROS 1 image_loader.cpp, default "trinary" mode): for a pixel value v (the mean of
 * all channels of a colour image, alpha included, exactly as map_server averages them in trinary mode),
 * v' = 255 - v when negate is 1, p = (255 - v') / 255; OCCUPIED if p > occupied_thresh, FREE if
 * p < free_thresh, else UNKNOWN. In "scale" mode the alpha channel is left out of the mean and a pixel with
 * alpha 0 is UNKNOWN; intermediate probabilities are UNKNOWN here (the map is three-state). "raw" is rejected.
 *
 * Pixel and world coordinates: pixel (column c, row r), row 0 at the top of the image, covers
 * x in [x0 + c*res, x0 + (c+1)*res] and y in [y0 + (H-1-r)*res, y0 + (H-r)*res] (README). A non-zero origin
 * yaw rotates that grid about (x0, y0), as nav_msgs/OccupancyGrid's origin pose does.
 */
#ifndef SEMANTIC_PLACES_CORE_LABELLED_MAP_H
#define SEMANTIC_PLACES_CORE_LABELLED_MAP_H

#include <cstddef>
#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semantic_places/core/class_map.h"

namespace semantic_places
{
/// Occupancy state of one cell. The numeric values are those stored in LabelledMap::states().
enum class CellState : uint8_t
{
  FREE = 0,
  OCCUPIED = 1,
  UNKNOWN = 2
};

/// An occupancy grid with a class id per cell, in the map_server frame of its YAML.
class LabelledMap
{
public:
  /// Images larger than this on either side are rejected as absurd (the largest real map is 4992 x 5504).
  static constexpr int MAX_SIDE = 20000;
  /// Map YAML files larger than this (1 MiB; a real one is a few hundred bytes) are rejected before parsing.
  static constexpr std::size_t MAX_YAML_BYTES = std::size_t{1} << 20;

  LabelledMap();

  /**
   * Loads map.yaml (and the images it names; relative paths are relative to the YAML's folder).
   * Class ids found in the label image but not listed under labels.classes are reset to 0 (unlabelled) and
   * reported in *warnings, one line per id with its pixel count.
   * Class names must be non-empty UTF-8 text without control characters.
   * @return false with "<file>: <problem>" in *error; *map is then left unchanged. Absurd files are refused before
   *         they are read: a YAML larger than MAX_YAML_BYTES, a PNG / PGM / PPM whose header declares more than
   *         MAX_SIDE pixels a side.
   */
  static bool load(const std::string& yaml_path, LabelledMap* map, std::string* error,
                   std::vector<std::string>* warnings = nullptr);

  /**
   * Builds a map from grids (the world generator and tests use this).
   * @param states CV_8UC1, values of CellState.
   * @param labels CV_8UC1 of the same size with class ids, or empty for "all unlabelled".
   * @param classes id -> name for every non-zero id in labels (ids 1..255, names non-empty, id 0 not listed).
   * @return false with a reason in *error when the inputs are inconsistent.
   */
  static bool create(const cv::Mat& states, const cv::Mat& labels, double resolution, double origin_x, double origin_y,
                     double origin_yaw, const std::map<int, std::string>& classes, LabelledMap* map,
                     std::string* error);

  /**
   * Writes dir/map.png (0 occupied, 205 unknown, 254 free, as map_saver does), dir/labels.png (class ids) and
   * dir/map.yaml, each atomically, the YAML last. The YAML holds image: map.png, resolution, origin, negate: 0,
   * occupied_thresh: 0.65, free_thresh: 0.196, labels: {image: labels.png, classes}, and source / license when
   * they are set. Creates dir if needed.
   */
  bool save(const std::string& dir, std::string* error) const;

  bool empty() const
  {
    return states_.empty();
  }
  int width() const
  {
    return states_.cols;
  }
  int height() const
  {
    return states_.rows;
  }
  double resolution() const
  {
    return resolution_;
  }
  double originX() const
  {
    return origin_x_;
  }
  double originY() const
  {
    return origin_y_;
  }
  double originYaw() const
  {
    return origin_yaw_;
  }

  bool contains(int col, int row) const
  {
    return col >= 0 && row >= 0 && col < width() && row < height();
  }
  /// Occupancy of pixel (col, row); UNKNOWN outside the image.
  CellState state(int col, int row) const;
  /// Class id of pixel (col, row); 0 outside the image.
  int classId(int col, int row) const;
  /// Class name of pixel (col, row); UNLABELLED_CLASS for id 0 and outside.
  const std::string& className(int col, int row) const;
  /// Name of a class id; UNLABELLED_CLASS for 0 and for ids not listed.
  const std::string& classNameOf(int class_id) const;
  /// Id of a listed class name, 0 for UNLABELLED_CLASS, -1 when not listed.
  int classIdOf(const std::string& name) const;
  /// The listed classes (id -> name), id 0 excluded.
  const std::map<int, std::string>& classes() const
  {
    return classes_;
  }

  /// Continuous grid coordinates of a world point: gx along the columns, gy upwards from the bottom edge, in cells.
  void worldToGrid(double x, double y, double* gx, double* gy) const;
  /// Pixel containing a world point; returns false when it lies outside the image (*col, *row are still set).
  bool worldToCell(double x, double y, int* col, int* row) const;
  /// World coordinates of the centre of pixel (col, row).
  void cellToWorld(int col, int row, double* x, double* y) const;

  /// CV_8UC1 CellState values, row 0 at the top.
  const cv::Mat& states() const
  {
    return states_;
  }
  /// CV_8UC1 class ids, row 0 at the top; every non-zero id is listed in classes().
  const cv::Mat& labels() const
  {
    return labels_;
  }

  /// Number of pixels per class id (ids with no pixel are absent); only FREE pixels when free_only.
  std::map<int, std::size_t> labelCounts(bool free_only = false) const;
  /// Number of pixels in each occupancy state, indexed by the CellState value.
  std::vector<std::size_t> stateCounts() const;

  /// Provenance strings copied from / written to the YAML keys `source` and `license` (may be empty).
  const std::string& source() const
  {
    return source_;
  }
  const std::string& license() const
  {
    return license_;
  }
  void setSource(const std::string& source)
  {
    source_ = source;
  }
  void setLicense(const std::string& license)
  {
    license_ = license;
  }
  /// Path of the YAML this map was loaded from (empty for created maps); used in messages.
  const std::string& yamlPath() const
  {
    return yaml_path_;
  }

private:
  cv::Mat states_;
  cv::Mat labels_;
  double resolution_;
  double origin_x_;
  double origin_y_;
  double origin_yaw_;
  double cos_yaw_;
  double sin_yaw_;
  std::map<int, std::string> classes_;
  std::vector<std::string> names_by_id_;  ///< 256 entries, UNLABELLED_CLASS where not listed
  std::string source_;
  std::string license_;
  std::string yaml_path_;

  void setGeometry(double resolution, double origin_x, double origin_y, double origin_yaw);
  void setClasses(const std::map<int, std::string>& classes);
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_LABELLED_MAP_H
