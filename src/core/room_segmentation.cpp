/**
 * @file room_segmentation.cpp
 * @brief Room segmentation (stub: the API compiles; the algorithms follow).
 */
#include "semantic_places/core/room_segmentation.h"

#include <cmath>

namespace semantic_places
{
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

bool SegmentationConfig::validate(std::string* error) const
{
  (void)error;
  return true;
}

int RoomSegmentation::roomAt(double x, double y) const
{
  int c = 0, r = 0;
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
  (void)a;
  (void)b;
  return nullptr;
}

void RoomSegmentation::cellToWorld(int col, int row, double* x, double* y) const
{
  *x = origin_x_ + (col + 0.5) * resolution_;
  *y = origin_y_ + (labels_.rows - row - 0.5) * resolution_;
}

bool RoomSegmentation::worldToCell(double x, double y, int* col, int* row) const
{
  *col = static_cast<int>(std::floor((x - origin_x_) / resolution_));
  *row = labels_.rows - 1 - static_cast<int>(std::floor((y - origin_y_) / resolution_));
  return *col >= 0 && *row >= 0 && *col < labels_.cols && *row < labels_.rows;
}

RoomSegmentation RoomSegmentation::fromLabels(const cv::Mat& labels, const OccupancyGridInput& grid,
                                              const SegmentationConfig& config)
{
  (void)config;
  RoomSegmentation s;
  s.labels_ = labels.clone();
  s.resolution_ = grid.resolution;
  return s;
}

bool segmentRooms(const OccupancyGridInput& grid, const SegmentationConfig& config,
                  const std::vector<DoorSegment>& doors, const cv::Mat& doorway_mask, RoomSegmentation* out,
                  std::string* error)
{
  (void)grid;
  (void)config;
  (void)doors;
  (void)doorway_mask;
  (void)out;
  *error = "not implemented yet";
  return false;
}

bool scoreSegmentation(const cv::Mat& gt_labels, const cv::Mat& seg_labels, int min_region_cells,
                       SegmentationScore* score, std::string* error)
{
  (void)gt_labels;
  (void)seg_labels;
  (void)min_region_cells;
  (void)score;
  *error = "not implemented yet";
  return false;
}

cv::Mat groundTruthRooms(const cv::Mat& grey)
{
  return cv::Mat::zeros(grey.size(), CV_32SC1);
}

cv::Mat colouriseLabels(const cv::Mat& labels)
{
  return cv::Mat::zeros(labels.size(), CV_8UC3);
}

}  // namespace semantic_places
