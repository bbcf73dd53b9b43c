/**
 * @file room_segmentation.cpp
 * @brief Room segmentation of occupancy grids (morphological, distance transform, doors) and Bormann et al.'s metric.
 *
 * All loops run in row-major order and the region growing is a FIFO wavefront, so results are deterministic.
 */
#include "semantic_places/core/room_segmentation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <map>
#include <opencv2/imgproc.hpp>
#include <unordered_map>
#include <utility>

namespace semantic_places
{
namespace
{
bool finitePositive(double v)
{
  return std::isfinite(v) && v > 0.0;
}

/// Adds to seeds (CV_32SC1) every connected part of binary whose area (cells) lies in [min_cells, max_cells], with
/// ids from *next_id on; clears those parts in binary when remove is true. Returns the number of parts taken.
int takeParts(cv::Mat* binary, std::size_t min_cells, std::size_t max_cells, bool remove, cv::Mat* seeds, int* next_id)
{
  cv::Mat comp;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(*binary, comp, stats, centroids, 8, CV_32S);
  std::vector<int> new_id(static_cast<std::size_t>(n), 0);
  int taken = 0;
  for (int i = 1; i < n; ++i)
  {
    const auto area = static_cast<std::size_t>(stats.at<int>(i, cv::CC_STAT_AREA));
    if (area >= min_cells && area <= max_cells)
    {
      new_id[static_cast<std::size_t>(i)] = (*next_id)++;
      ++taken;
    }
  }
  if (taken == 0)
  {
    return 0;
  }
  for (int r = 0; r < comp.rows; ++r)
  {
    const int32_t* c = comp.ptr<int32_t>(r);
    int32_t* s = seeds->ptr<int32_t>(r);
    uint8_t* b = binary->ptr<uint8_t>(r);
    for (int col = 0; col < comp.cols; ++col)
    {
      const int id = new_id[static_cast<std::size_t>(c[col])];
      if (id != 0)
      {
        s[col] = id;
        if (remove)
        {
          b[col] = 0;
        }
      }
    }
  }
  return taken;
}

/// Morphological seeds (Bormann et al. Sec. III-A): erode by one cell per step, take the parts in the area range.
cv::Mat morphologicalSeeds(const cv::Mat& closed, std::size_t min_cells, std::size_t max_cells)
{
  cv::Mat seeds = cv::Mat::zeros(closed.size(), CV_32SC1);
  cv::Mat eroded = closed.clone();
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  int next_id = 1;
  while (cv::countNonZero(eroded) > 0)
  {
    cv::erode(eroded, eroded, kernel, cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
    takeParts(&eroded, min_cells, max_cells, true, &seeds, &next_id);
  }
  return seeds;
}

/// Distance-transform seeds (Bormann et al. Sec. III-B): the clearance threshold giving the most parts in range.
cv::Mat distanceSeeds(const cv::Mat& closed, std::size_t min_cells, std::size_t max_cells)
{
  cv::Mat dist;
  cv::distanceTransform(closed, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  double max_dist = 0.0;
  cv::minMaxLoc(dist, nullptr, &max_dist);
  int best_count = -1;
  float best_t = 0.0F;
  cv::Mat scratch = cv::Mat::zeros(closed.size(), CV_32SC1);
  for (int t = 0; t < static_cast<int>(max_dist); ++t)
  {
    cv::Mat bin = dist > static_cast<float>(t);
    int next_id = 1;
    const int count = takeParts(&bin, min_cells, max_cells, false, &scratch, &next_id);
    if (count > best_count)  // the first (smallest) threshold with the maximum count
    {
      best_count = count;
      best_t = static_cast<float>(t);
    }
  }
  cv::Mat seeds = cv::Mat::zeros(closed.size(), CV_32SC1);
  cv::Mat bin = dist > best_t;
  int next_id = 1;
  takeParts(&bin, min_cells, max_cells, false, &seeds, &next_id);
  return seeds;
}

/// Door seeds (Siemiatkowska): parts of the closed free space; without door input, passages narrower than
/// door_width are closed first (clearance < door_width / 2).
cv::Mat doorSeeds(const cv::Mat& closed, bool have_doors, double door_width_cells, std::size_t min_cells)
{
  cv::Mat seeds = cv::Mat::zeros(closed.size(), CV_32SC1);
  cv::Mat bin;
  if (have_doors)
  {
    bin = closed.clone();
  }
  else
  {
    cv::Mat dist;
    cv::distanceTransform(closed, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    bin = dist > static_cast<float>(0.5 * door_width_cells);
  }
  int next_id = 1;
  takeParts(&bin, have_doors ? min_cells : 1, static_cast<std::size_t>(-1), false, &seeds, &next_id);
  return seeds;
}

/// Wavefront region growing (FIFO, 4-neighbours) of the seeds over the free cells; then every free part no seed
/// reached gets its own id when it has at least min_cells cells.
cv::Mat growRegions(const cv::Mat& free, const cv::Mat& seeds, std::size_t min_cells)
{
  cv::Mat labels = seeds.clone();
  const int rows = free.rows;
  const int cols = free.cols;
  std::deque<int> queue;
  int max_id = 0;
  for (int r = 0; r < rows; ++r)
  {
    const int32_t* l = labels.ptr<int32_t>(r);
    const uint8_t* f = free.ptr<uint8_t>(r);
    int32_t* lw = labels.ptr<int32_t>(r);
    for (int c = 0; c < cols; ++c)
    {
      if (f[c] == 0)
      {
        lw[c] = 0;
      }
      else if (l[c] > 0)
      {
        queue.push_back(r * cols + c);
        max_id = std::max(max_id, l[c]);
      }
    }
  }
  auto* lab = reinterpret_cast<int32_t*>(labels.data);
  const uint8_t* fr = free.data;
  while (!queue.empty())
  {
    const int idx = queue.front();
    queue.pop_front();
    const int r = idx / cols;
    const int c = idx % cols;
    const int32_t id = lab[idx];
    const int nbr[4] = {c > 0 ? idx - 1 : -1, c + 1 < cols ? idx + 1 : -1, r > 0 ? idx - cols : -1,
                        r + 1 < rows ? idx + cols : -1};
    for (int n : nbr)
    {
      if (n >= 0 && fr[n] != 0 && lab[n] == 0)
      {
        lab[n] = id;
        queue.push_back(n);
      }
    }
  }
  // Free parts without a seed (e.g. a room smaller than the seed area, cut off by a door line).
  cv::Mat rest = (labels == 0) & (free != 0);
  int next_id = max_id + 1;
  takeParts(&rest, min_cells, static_cast<std::size_t>(-1), false, &labels, &next_id);
  return labels;
}

/// Merges every segment smaller than merge_cells into the neighbour it shares the longest border with (4-neighbour
/// contacts), smallest segment first, until none is left or no small segment has a neighbour.
void mergeSmallSegments(cv::Mat* labels, std::size_t merge_cells)
{
  if (merge_cells == 0)
  {
    return;
  }
  int max_id = 0;
  for (int r = 0; r < labels->rows; ++r)
  {
    const int32_t* l = labels->ptr<int32_t>(r);
    for (int c = 0; c < labels->cols; ++c)
    {
      max_id = std::max(max_id, l[c]);
    }
  }
  std::vector<std::size_t> area(static_cast<std::size_t>(max_id) + 1, 0);
  std::vector<std::map<int, std::size_t>> contact(static_cast<std::size_t>(max_id) + 1);
  for (int r = 0; r < labels->rows; ++r)
  {
    const int32_t* l = labels->ptr<int32_t>(r);
    const int32_t* below = r + 1 < labels->rows ? labels->ptr<int32_t>(r + 1) : nullptr;
    for (int c = 0; c < labels->cols; ++c)
    {
      const int a = l[c];
      if (a <= 0)
      {
        continue;
      }
      ++area[static_cast<std::size_t>(a)];
      const int right = c + 1 < labels->cols ? l[c + 1] : 0;
      const int down = below != nullptr ? below[c] : 0;
      for (int b : {right, down})
      {
        if (b > 0 && b != a)
        {
          ++contact[static_cast<std::size_t>(a)][b];
          ++contact[static_cast<std::size_t>(b)][a];
        }
      }
    }
  }
  std::vector<int> target(static_cast<std::size_t>(max_id) + 1);
  for (int i = 0; i <= max_id; ++i)
  {
    target[static_cast<std::size_t>(i)] = i;
  }
  for (;;)
  {
    int smallest = 0;
    for (int i = 1; i <= max_id; ++i)
    {
      const auto k = static_cast<std::size_t>(i);
      if (target[k] == i && area[k] > 0 && area[k] < merge_cells && !contact[k].empty() &&
          (smallest == 0 || area[k] < area[static_cast<std::size_t>(smallest)]))
      {
        smallest = i;
      }
    }
    if (smallest == 0)
    {
      break;
    }
    const auto ks = static_cast<std::size_t>(smallest);
    int into = 0;
    std::size_t best = 0;
    for (const auto& [b, n] : contact[ks])
    {
      if (n > best)  // ties: the smaller id (map order)
      {
        best = n;
        into = b;
      }
    }
    const auto ki = static_cast<std::size_t>(into);
    target[ks] = into;
    area[ki] += area[ks];
    area[ks] = 0;
    for (const auto& [b, n] : contact[ks])
    {
      const auto kb = static_cast<std::size_t>(b);
      contact[kb].erase(smallest);
      if (b != into)
      {
        contact[ki][b] += n;
        contact[kb][into] += n;
      }
    }
    contact[ki].erase(smallest);
    contact[ks].clear();
  }
  // Resolve merge chains and relabel.
  for (int i = 1; i <= max_id; ++i)
  {
    int t = i;
    while (target[static_cast<std::size_t>(t)] != t)
    {
      t = target[static_cast<std::size_t>(t)];
    }
    target[static_cast<std::size_t>(i)] = t;
  }
  for (int r = 0; r < labels->rows; ++r)
  {
    int32_t* l = labels->ptr<int32_t>(r);
    for (int c = 0; c < labels->cols; ++c)
    {
      if (l[c] > 0)
      {
        l[c] = target[static_cast<std::size_t>(l[c])];
      }
    }
  }
}

/// True when component i (connectedComponentsWithStats) touches the border of an image of this size.
bool touchesBorder(const cv::Mat& stats, int i, const cv::Size& size)
{
  const int x = stats.at<int>(i, cv::CC_STAT_LEFT);
  const int y = stats.at<int>(i, cv::CC_STAT_TOP);
  return x == 0 || y == 0 || x + stats.at<int>(i, cv::CC_STAT_WIDTH) == size.width ||
         y + stats.at<int>(i, cv::CC_STAT_HEIGHT) == size.height;
}

/// Sets free every 8-connected obstacle part with fewer than max_cells cells that does not touch the image border.
void fillSmallObstacles(cv::Mat* free, std::size_t max_cells)
{
  cv::Mat obstacles = *free == 0;
  cv::Mat comp;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(obstacles, comp, stats, centroids, 8, CV_32S);
  std::vector<uint8_t> fill(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i)
  {
    fill[static_cast<std::size_t>(i)] = !touchesBorder(stats, i, free->size()) &&
                                                static_cast<std::size_t>(stats.at<int>(i, cv::CC_STAT_AREA)) < max_cells
                                            ? 1
                                            : 0;
  }
  for (int r = 0; r < comp.rows; ++r)
  {
    const int32_t* c = comp.ptr<int32_t>(r);
    uint8_t* f = free->ptr<uint8_t>(r);
    for (int col = 0; col < comp.cols; ++col)
    {
      if (fill[static_cast<std::size_t>(c[col])] != 0)
      {
        f[col] = 255;
      }
    }
  }
}

/**
 * Gives each obstacle part (8-connected, not touching the border, at most max_cells cells) the room label of its free
 * 4-neighbours when they all carry the same label >= 1 (free-standing furniture inside one room); parts next to two
 * rooms, to unlabelled free space or to the border (walls) stay 0.
 */
void labelEnclosedObstacles(const cv::Mat& original_free, std::size_t max_cells, cv::Mat* labels)
{
  cv::Mat obstacles = original_free == 0;
  cv::Mat comp;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(obstacles, comp, stats, centroids, 8, CV_32S);
  constexpr int32_t kNone = 0, kConflict = -1;
  std::vector<int32_t> room(static_cast<std::size_t>(n), kNone);
  std::vector<uint8_t> candidate(static_cast<std::size_t>(n), 0);
  for (int i = 1; i < n; ++i)
  {
    candidate[static_cast<std::size_t>(i)] =
        !touchesBorder(stats, i, comp.size()) &&
                static_cast<std::size_t>(stats.at<int>(i, cv::CC_STAT_AREA)) <= max_cells
            ? 1
            : 0;
  }
  const int dr[4] = {-1, 1, 0, 0};
  const int dc[4] = {0, 0, -1, 1};
  for (int r = 1; r + 1 < comp.rows; ++r)
  {
    const int32_t* c = comp.ptr<int32_t>(r);
    for (int col = 1; col + 1 < comp.cols; ++col)
    {
      const auto i = static_cast<std::size_t>(c[col]);
      if (i == 0 || candidate[i] == 0 || room[i] == kConflict)
      {
        continue;
      }
      for (int k = 0; k < 4; ++k)
      {
        const int rr = r + dr[k], cc = col + dc[k];
        if (original_free.at<uint8_t>(rr, cc) == 0)
        {
          continue;
        }
        const int32_t l = labels->at<int32_t>(rr, cc);
        if (l <= 0 || (room[i] != kNone && room[i] != l))
        {
          room[i] = kConflict;
          break;
        }
        room[i] = l;
      }
    }
  }
  for (int r = 0; r < comp.rows; ++r)
  {
    const int32_t* c = comp.ptr<int32_t>(r);
    int32_t* out = labels->ptr<int32_t>(r);
    for (int col = 0; col < comp.cols; ++col)
    {
      const int32_t l = room[static_cast<std::size_t>(c[col])];
      if (c[col] != 0 && candidate[static_cast<std::size_t>(c[col])] != 0 && l > 0)
      {
        out[col] = l;
      }
    }
  }
}

/// Deterministic, well-separated colour of a room id (golden-ratio hue steps).
cv::Vec3b colourOf(int id)
{
  const double h = std::fmod(0.61803398875 * id, 1.0) * 180.0;
  const double s = 150 + (id * 37) % 106;
  const double v = 170 + (id * 53) % 86;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, s, v));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}
}  // namespace

const char* segmentationMethodName(SegmentationMethod method)
{
  switch (method)
  {
    case SegmentationMethod::kMorphological:
      return "morphological";
    case SegmentationMethod::kDistance:
      return "distance";
    case SegmentationMethod::kDoors:
      return "doors";
  }
  return "unknown";
}

bool parseSegmentationMethod(const std::string& name, SegmentationMethod* method)
{
  for (SegmentationMethod m :
       {SegmentationMethod::kMorphological, SegmentationMethod::kDistance, SegmentationMethod::kDoors})
  {
    if (name == segmentationMethodName(m))
    {
      *method = m;
      return true;
    }
  }
  return false;
}

DoorSegment doorAcrossOpening(double x, double y, double yaw, double width)
{
  const double hx = -std::sin(yaw) * 0.5 * width;
  const double hy = std::cos(yaw) * 0.5 * width;
  DoorSegment d;
  d.x1 = x - hx;
  d.y1 = y - hy;
  d.x2 = x + hx;
  d.y2 = y + hy;
  return d;
}

bool SegmentationConfig::validate(std::string* error) const
{
  const auto bad = [error](const std::string& name, const std::string& why)
  {
    *error = name + " " + why;
    return false;
  };
  if (!(std::isfinite(room_area_min) && room_area_min >= 0.0))
  {
    return bad("room_area_min", "must be >= 0 m^2");
  }
  if (!(std::isfinite(room_area_max) && room_area_max >= room_area_min))
  {
    return bad("room_area_max", "must be finite and >= room_area_min");
  }
  if (!finitePositive(door_width))
  {
    return bad("door_width", "must be > 0 m");
  }
  if (!finitePositive(door_thickness))
  {
    return bad("door_thickness", "must be > 0 m");
  }
  if (!(std::isfinite(min_region_area) && min_region_area >= 0.0))
  {
    return bad("min_region_area", "must be >= 0 m^2");
  }
  if (!(std::isfinite(merge_area) && merge_area >= 0.0))
  {
    return bad("merge_area", "must be >= 0 m^2");
  }
  if (!(std::isfinite(fill_obstacle_area) && fill_obstacle_area >= 0.0))
  {
    return bad("fill_obstacle_area", "must be >= 0 m^2");
  }
  if (!(std::isfinite(furniture_area) && furniture_area >= 0.0))
  {
    return bad("furniture_area", "must be >= 0 m^2");
  }
  if (!(std::isfinite(polygon_min_hole_area) && polygon_min_hole_area >= 0.0))
  {
    return bad("polygon_min_hole_area", "must be >= 0 m^2");
  }
  if (!(std::isfinite(polygon_epsilon) && polygon_epsilon >= 0.0))
  {
    return bad("polygon_epsilon", "must be >= 0 m");
  }
  if (!(std::isfinite(corridor_min_side) && corridor_min_side >= 0.0))
  {
    return bad("corridor_min_side", "must be >= 0 m");
  }
  if (!(std::isfinite(corridor_min_span_ratio) && corridor_min_span_ratio >= 1.0))
  {
    return bad("corridor_min_span_ratio", "must be >= 1");
  }
  if (!(std::isfinite(corridor_min_compactness) && corridor_min_compactness >= 0.0))
  {
    return bad("corridor_min_compactness", "must be >= 0");
  }
  return true;
}

int RoomSegmentation::roomAt(double x, double y) const
{
  int c = 0;
  int r = 0;
  return worldToCell(x, y, &c, &r) ? roomAtCell(c, r) : 0;
}

int RoomSegmentation::roomAtCell(int col, int row) const
{
  if (col < 0 || row < 0 || col >= labels_.cols || row >= labels_.rows)
  {
    return 0;
  }
  return labels_.at<int32_t>(row, col);
}

const Room* RoomSegmentation::room(int id) const
{
  return id >= 1 && static_cast<std::size_t>(id) <= rooms_.size() ? &rooms_[static_cast<std::size_t>(id - 1)] : nullptr;
}

std::vector<int> RoomSegmentation::adjacentRooms(int id) const
{
  const Room* r = room(id);
  return r ? r->neighbours : std::vector<int>();
}

const RoomDoor* RoomSegmentation::doorBetween(int a, int b) const
{
  const int lo = std::min(a, b);
  const int hi = std::max(a, b);
  const auto it = std::lower_bound(doors_.begin(), doors_.end(), std::make_pair(lo, hi),
                                   [](const RoomDoor& d, const std::pair<int, int>& key)
                                   { return std::make_pair(d.room_a, d.room_b) < key; });
  return it != doors_.end() && it->room_a == lo && it->room_b == hi ? &*it : nullptr;
}

void RoomSegmentation::cellToWorld(int col, int row, double* x, double* y) const
{
  const double gx = (col + 0.5) * resolution_;
  const double gy = (labels_.rows - row - 0.5) * resolution_;
  *x = origin_x_ + cos_yaw_ * gx - sin_yaw_ * gy;
  *y = origin_y_ + sin_yaw_ * gx + cos_yaw_ * gy;
}

bool RoomSegmentation::worldToCell(double x, double y, int* col, int* row) const
{
  const double dx = x - origin_x_;
  const double dy = y - origin_y_;
  const double gx = cos_yaw_ * dx + sin_yaw_ * dy;
  const double gy = -sin_yaw_ * dx + cos_yaw_ * dy;
  *col = static_cast<int>(std::floor(gx / resolution_));
  *row = labels_.rows - 1 - static_cast<int>(std::floor(gy / resolution_));
  return *col >= 0 && *row >= 0 && *col < labels_.cols && *row < labels_.rows;
}

RoomSegmentation RoomSegmentation::fromLabels(const cv::Mat& labels, const OccupancyGridInput& grid,
                                              const SegmentationConfig& config)
{
  RoomSegmentation s;
  s.resolution_ = grid.resolution;
  s.origin_x_ = grid.origin_x;
  s.origin_y_ = grid.origin_y;
  s.cos_yaw_ = std::cos(grid.origin_yaw);
  s.sin_yaw_ = std::sin(grid.origin_yaw);
  s.labels_ = cv::Mat::zeros(labels.size(), CV_32SC1);

  // Renumber 1..N in row-major order of first appearance.
  std::unordered_map<int32_t, int32_t> renumber;
  for (int r = 0; r < labels.rows; ++r)
  {
    const int32_t* in = labels.ptr<int32_t>(r);
    int32_t* out = s.labels_.ptr<int32_t>(r);
    for (int c = 0; c < labels.cols; ++c)
    {
      if (in[c] <= 0)
      {
        continue;
      }
      auto it = renumber.find(in[c]);
      if (it == renumber.end())
      {
        it = renumber.emplace(in[c], static_cast<int32_t>(renumber.size() + 1)).first;
        Room room;
        room.id = it->second;
        room.bbox = cv::Rect(c, r, 1, 1);
        s.rooms_.push_back(room);
      }
      out[c] = it->second;
    }
  }

  // Cells, centroids, bounding boxes, and the cells where two rooms touch (right and lower neighbours).
  std::vector<double> sum_x(s.rooms_.size(), 0.0);
  std::vector<double> sum_y(s.rooms_.size(), 0.0);
  std::vector<int> min_c(s.rooms_.size(), labels.cols), max_c(s.rooms_.size(), -1);
  std::vector<int> min_r(s.rooms_.size(), labels.rows), max_r(s.rooms_.size(), -1);
  std::map<std::pair<int, int>, std::vector<cv::Point>> touching;
  for (int r = 0; r < s.labels_.rows; ++r)
  {
    const int32_t* l = s.labels_.ptr<int32_t>(r);
    const int32_t* below = r + 1 < s.labels_.rows ? s.labels_.ptr<int32_t>(r + 1) : nullptr;
    for (int c = 0; c < s.labels_.cols; ++c)
    {
      const int id = l[c];
      if (id <= 0)
      {
        continue;
      }
      const auto k = static_cast<std::size_t>(id - 1);
      ++s.rooms_[k].n_cells;
      double x = 0.0;
      double y = 0.0;
      s.cellToWorld(c, r, &x, &y);
      sum_x[k] += x;
      sum_y[k] += y;
      min_c[k] = std::min(min_c[k], c);
      max_c[k] = std::max(max_c[k], c);
      min_r[k] = std::min(min_r[k], r);
      max_r[k] = std::max(max_r[k], r);
      const auto touch = [&](int other, cv::Point p_other)
      {
        if (other > 0 && other != id)
        {
          auto& cells = touching[std::make_pair(std::min(id, other), std::max(id, other))];
          cells.emplace_back(c, r);
          cells.push_back(p_other);
        }
      };
      if (c + 1 < s.labels_.cols)
      {
        touch(l[c + 1], cv::Point(c + 1, r));
      }
      if (below != nullptr)
      {
        touch(below[c], cv::Point(c, r + 1));
      }
    }
  }
  for (auto& [key, cells] : touching)
  {
    std::sort(cells.begin(), cells.end(),
              [](const cv::Point& a, const cv::Point& b) { return a.y < b.y || (a.y == b.y && a.x < b.x); });
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    RoomDoor door;
    door.room_a = key.first;
    door.room_b = key.second;
    double sx = 0.0;
    double sy = 0.0;
    for (const cv::Point& p : cells)
    {
      double x = 0.0;
      double y = 0.0;
      s.cellToWorld(p.x, p.y, &x, &y);
      sx += x;
      sy += y;
    }
    door.x = sx / static_cast<double>(cells.size());
    door.y = sy / static_cast<double>(cells.size());
    door.cells = std::move(cells);
    s.rooms_[static_cast<std::size_t>(door.room_a - 1)].neighbours.push_back(door.room_b);
    s.rooms_[static_cast<std::size_t>(door.room_b - 1)].neighbours.push_back(door.room_a);
    s.doors_.push_back(std::move(door));
  }

  const double res = grid.resolution;
  for (std::size_t k = 0; k < s.rooms_.size(); ++k)
  {
    Room& room = s.rooms_[k];
    std::sort(room.neighbours.begin(), room.neighbours.end());
    room.area = static_cast<double>(room.n_cells) * res * res;
    room.centroid_x = sum_x[k] / static_cast<double>(room.n_cells);
    room.centroid_y = sum_y[k] / static_cast<double>(room.n_cells);
    room.bbox = cv::Rect(min_c[k], min_r[k], max_c[k] - min_c[k] + 1, max_r[k] - min_r[k] + 1);
    // Outer contour of the room's largest part, in a padded ROI so that contours never touch the border.
    cv::Mat mask = cv::Mat::zeros(room.bbox.height + 2, room.bbox.width + 2, CV_8UC1);
    cv::Mat roi_labels = s.labels_(room.bbox);
    cv::Mat inner = mask(cv::Rect(1, 1, room.bbox.width, room.bbox.height));
    inner.setTo(255, roi_labels == room.id);
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Vec4i> hierarchy;
    cv::findContours(mask, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
    int best = -1;
    double best_area = -1.0;
    for (std::size_t i = 0; i < contours.size(); ++i)
    {
      if (hierarchy[i][3] >= 0)
      {
        continue;  // a hole
      }
      const double a = std::abs(cv::contourArea(contours[i])) + static_cast<double>(contours[i].size());
      if (a > best_area)
      {
        best_area = a;
        best = static_cast<int>(i);
      }
    }
    if (best < 0)
    {
      continue;
    }
    const cv::Point offset(room.bbox.x - 1, room.bbox.y - 1);
    // Contour points are cell centres; the polygons run through them in the map frame.
    const auto to_polygon = [&](const std::vector<cv::Point>& contour)
    {
      std::vector<cv::Point> simplified;
      cv::approxPolyDP(contour, simplified, config.polygon_epsilon / res, true);
      std::vector<Point2> polygon;
      for (const cv::Point& p : simplified)
      {
        Point2 q;
        s.cellToWorld(p.x + offset.x, p.y + offset.y, &q.x, &q.y);
        polygon.push_back(q);
      }
      return polygon;
    };
    room.contour = contours[static_cast<std::size_t>(best)];
    for (cv::Point& p : room.contour)
    {
      p += offset;
    }
    room.polygon = to_polygon(contours[static_cast<std::size_t>(best)]);
    room.shape = shapeOf(room.polygon.data(), room.polygon.size());
    // Holes of at least polygon_min_hole_area (a block the corridor runs round) count in the perimeter and are taken
    // off the area, so that the compactness p^2 / A (Eq. 1) of a ring-shaped corridor is that of the region, not of its
    // outline.
    for (int h = hierarchy[static_cast<std::size_t>(best)][2]; h >= 0; h = hierarchy[static_cast<std::size_t>(h)][0])
    {
      const std::vector<Point2> hole = to_polygon(contours[static_cast<std::size_t>(h)]);
      const PolygonShape hole_shape = shapeOf(hole.data(), hole.size());
      if (hole_shape.area < config.polygon_min_hole_area)
      {
        continue;  // furniture inside the room, not part of its outline
      }
      room.shape.perimeter += hole_shape.perimeter;
      room.shape.area = std::max(0.0, room.shape.area - hole_shape.area);
    }
    room.shape.compactness =
        room.shape.area > 0.0 ? std::min(SHAPE_RATIO_CAP, room.shape.perimeter * room.shape.perimeter / room.shape.area)
                              : SHAPE_RATIO_CAP;
    // Siemiatkowska et al. Sec. 3: corridors from eccentricity (span ratio), compactness (Eq. 1) and longest side.
    room.is_corridor =
        room.shape.max_side >= config.corridor_min_side && (room.shape.span_ratio >= config.corridor_min_span_ratio ||
                                                            room.shape.compactness >= config.corridor_min_compactness);
  }
  return s;
}

bool segmentRooms(const OccupancyGridInput& grid, const SegmentationConfig& config,
                  const std::vector<DoorSegment>& doors, const cv::Mat& doorway_mask, RoomSegmentation* out,
                  std::string* error)
{
  if (!config.validate(error))
  {
    return false;
  }
  if (grid.free.empty() || grid.free.type() != CV_8UC1)
  {
    *error = "the occupancy grid is empty or not CV_8UC1";
    return false;
  }
  if (!finitePositive(grid.resolution))
  {
    *error = "resolution must be > 0 m";
    return false;
  }
  if (!doorway_mask.empty() && (doorway_mask.size() != grid.free.size() || doorway_mask.type() != CV_8UC1))
  {
    *error = "the doorway mask must be CV_8UC1 of the grid's size";
    return false;
  }
  const cv::Mat original_free = grid.free != 0;
  if (cv::countNonZero(original_free) == 0)
  {
    *error = "no free cells in the occupancy grid";
    return false;
  }
  const double res = grid.resolution;
  const double cell_area = res * res;
  const auto cells_of = [cell_area](double area)
  { return static_cast<std::size_t>(std::ceil(area / cell_area - 1e-9)); };
  cv::Mat free = original_free.clone();
  if (config.fill_obstacle_area > 0.0)
  {
    fillSmallObstacles(&free, cells_of(config.fill_obstacle_area));
  }

  // Close the given doors (as obstacle lines across the opening) and the doorway cells.
  cv::Mat closed = free.clone();
  RoomSegmentation frame = RoomSegmentation::fromLabels(cv::Mat::zeros(free.size(), CV_32SC1), grid, config);
  const int thickness = std::max(1, static_cast<int>(std::lround(config.door_thickness / res)));
  for (const DoorSegment& d : doors)
  {
    int c1 = 0, r1 = 0, c2 = 0, r2 = 0;
    frame.worldToCell(d.x1, d.y1, &c1, &r1);
    frame.worldToCell(d.x2, d.y2, &c2, &r2);
    cv::line(closed, cv::Point(c1, r1), cv::Point(c2, r2), cv::Scalar(0), thickness, cv::LINE_8);
  }
  if (!doorway_mask.empty())
  {
    closed.setTo(0, doorway_mask != 0);
  }
  const bool have_doors = !doors.empty() || (!doorway_mask.empty() && cv::countNonZero(doorway_mask) > 0);

  cv::Mat seeds;
  const std::size_t min_cells = std::max<std::size_t>(1, cells_of(config.room_area_min));
  const std::size_t max_cells =
      std::max(min_cells, static_cast<std::size_t>(std::floor(config.room_area_max / cell_area)));
  switch (config.method)
  {
    case SegmentationMethod::kMorphological:
      seeds = morphologicalSeeds(closed, min_cells, max_cells);
      break;
    case SegmentationMethod::kDistance:
      seeds = distanceSeeds(closed, min_cells, max_cells);
      break;
    case SegmentationMethod::kDoors:
      seeds = doorSeeds(closed, have_doors, config.door_width / res, min_cells);
      break;
  }
  cv::Mat labels = growRegions(free, seeds, cells_of(config.min_region_area));
  mergeSmallSegments(&labels, cells_of(config.merge_area));
  labels.setTo(0, original_free == 0);
  if (config.furniture_area > 0.0)
  {
    labelEnclosedObstacles(original_free, cells_of(config.furniture_area), &labels);
  }
  *out = RoomSegmentation::fromLabels(labels, grid, config);
  return true;
}

bool scoreSegmentation(const cv::Mat& gt_labels, const cv::Mat& seg_labels, int min_region_cells,
                       SegmentationScore* score, std::string* error)
{
  if (gt_labels.type() != CV_32SC1 || seg_labels.type() != CV_32SC1)
  {
    *error = "both label images must be CV_32SC1";
    return false;
  }
  if (gt_labels.size() != seg_labels.size())
  {
    *error = "the label images differ in size (" + std::to_string(gt_labels.cols) + "x" +
             std::to_string(gt_labels.rows) + " vs " + std::to_string(seg_labels.cols) + "x" +
             std::to_string(seg_labels.rows) + ")";
    return false;
  }
  std::unordered_map<int32_t, std::size_t> gt_size;
  std::unordered_map<int32_t, std::size_t> seg_size;
  for (int r = 0; r < gt_labels.rows; ++r)
  {
    const int32_t* g = gt_labels.ptr<int32_t>(r);
    const int32_t* s = seg_labels.ptr<int32_t>(r);
    for (int c = 0; c < gt_labels.cols; ++c)
    {
      if (g[c] > 0)
      {
        ++gt_size[g[c]];
      }
      if (s[c] > 0)
      {
        ++seg_size[s[c]];
      }
    }
  }
  const auto keep = [min_region_cells](std::size_t n)
  { return n > static_cast<std::size_t>(std::max(0, min_region_cells)); };
  // Overlap counts of (gt, seg) pairs among kept regions.
  std::map<std::pair<int32_t, int32_t>, std::size_t> overlap;
  for (int r = 0; r < gt_labels.rows; ++r)
  {
    const int32_t* g = gt_labels.ptr<int32_t>(r);
    const int32_t* s = seg_labels.ptr<int32_t>(r);
    for (int c = 0; c < gt_labels.cols; ++c)
    {
      if (g[c] > 0 && s[c] > 0 && keep(gt_size[g[c]]) && keep(seg_size[s[c]]))
      {
        ++overlap[std::make_pair(g[c], s[c])];
      }
    }
  }
  std::map<int32_t, std::size_t> best_for_gt;
  std::map<int32_t, std::size_t> best_for_seg;
  for (const auto& [key, n] : overlap)
  {
    best_for_gt[key.first] = std::max(best_for_gt[key.first], n);
    best_for_seg[key.second] = std::max(best_for_seg[key.second], n);
  }
  SegmentationScore out;
  double sum_ratio = 0.0;
  double sum_overlap = 0.0;
  double sum_size = 0.0;
  std::map<int32_t, std::size_t> gt_sorted(gt_size.begin(), gt_size.end());
  for (const auto& [id, n] : gt_sorted)
  {
    if (!keep(n))
    {
      continue;
    }
    ++out.n_gt_rooms;
    const auto it = best_for_gt.find(id);
    const double best = it == best_for_gt.end() ? 0.0 : static_cast<double>(it->second);
    sum_ratio += best / static_cast<double>(n);
    sum_overlap += best;
    sum_size += static_cast<double>(n);
  }
  out.recall = out.n_gt_rooms > 0 ? sum_ratio / static_cast<double>(out.n_gt_rooms) : 0.0;
  out.recall_pooled = sum_size > 0.0 ? sum_overlap / sum_size : 0.0;
  sum_ratio = sum_overlap = sum_size = 0.0;
  std::map<int32_t, std::size_t> seg_sorted(seg_size.begin(), seg_size.end());
  for (const auto& [id, n] : seg_sorted)
  {
    if (!keep(n))
    {
      continue;
    }
    ++out.n_segments;
    const auto it = best_for_seg.find(id);
    const double best = it == best_for_seg.end() ? 0.0 : static_cast<double>(it->second);
    sum_ratio += best / static_cast<double>(n);
    sum_overlap += best;
    sum_size += static_cast<double>(n);
  }
  out.precision = out.n_segments > 0 ? sum_ratio / static_cast<double>(out.n_segments) : 0.0;
  out.precision_pooled = sum_size > 0.0 ? sum_overlap / sum_size : 0.0;
  *score = out;
  return true;
}

cv::Mat groundTruthRooms(const cv::Mat& grey)
{
  cv::Mat room_space = grey > 250;
  cv::Mat labels;
  cv::connectedComponents(room_space, labels, 8, CV_32S);
  return labels;
}

cv::Mat colouriseLabels(const cv::Mat& labels)
{
  cv::Mat out = cv::Mat::zeros(labels.size(), CV_8UC3);
  std::unordered_map<int32_t, cv::Vec3b> cache;
  for (int r = 0; r < labels.rows; ++r)
  {
    const int32_t* l = labels.ptr<int32_t>(r);
    cv::Vec3b* o = out.ptr<cv::Vec3b>(r);
    for (int c = 0; c < labels.cols; ++c)
    {
      if (l[c] <= 0)
      {
        continue;
      }
      auto it = cache.find(l[c]);
      if (it == cache.end())
      {
        it = cache.emplace(l[c], colourOf(l[c])).first;
      }
      o[c] = it->second;
    }
  }
  return out;
}

}  // namespace semantic_places
