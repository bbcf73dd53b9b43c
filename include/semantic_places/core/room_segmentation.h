/**
 * @file room_segmentation.h
 * @brief Room segmentation of an occupancy grid (issue 8, part 2): door / doorway gaps are closed and the free space
 *        is split into rooms; every room gets its polygon shape parameters and a corridor flag (Siemiatkowska rules);
 *        plus the recall / precision metric of Bormann et al. (ICRA 2016) against a ground-truth room image.
 *
 * Methods (SegmentationMethod):
 *  - kMorphological (Bormann et al. Sec. III-A, ipa_room_segmentation "morphological"): the free space is eroded
 *    with a 3x3 kernel, one cell per iteration; after each erosion, every connected part whose area lies in
 *    [room_area_min, room_area_max] is taken as a room seed and removed from the eroded map; this repeats until the
 *    eroded map is empty. The seeds are then grown back over the original free space (wavefront region growing).
 *  - kDistance (Bormann et al. Sec. III-B, "distance transform"): the free space is thresholded at every clearance
 *    t of the distance transform; the t that gives the most connected parts with area in [room_area_min,
 *    room_area_max] gives the seeds, which are grown back as above.
 *  - kDoors (Siemiatkowska et al. Sec. 1, "segmentation into rooms using information about doors and doorways"):
 *    the given doors (segments in the map frame) and doorway cells are closed, the remaining free space is split
 *    into connected parts, and the door cells are given back to the adjacent rooms by region growing. Without any
 *    door input, a geometric doorway finder closes every passage narrower than door_width (cells with clearance
 *    below door_width / 2 are removed, the parts left are the seeds).
 * Door detections and doorway cells, when given, are closed before any method runs (they are obstacles for the
 * seed search and free again for the region growing). Our additions, each off at 0: small free-standing obstacles
 * are ignored while segmenting (fill_obstacle_area, default 0.1 m^2) and small segments are merged into a
 * neighbour (merge_area, default 0).
 *
 * Grid convention (as LabelledMap and map_server): pixel (column c, row r), row 0 at the top of the image; its
 * centre is x = x0 + (c + 0.5) res, y = y0 + (H - r - 0.5) res in the grid frame, rotated by origin_yaw about
 * (x0, y0) into the map frame.
 */
#ifndef SEMANTIC_PLACES_CORE_ROOM_SEGMENTATION_H
#define SEMANTIC_PLACES_CORE_ROOM_SEGMENTATION_H

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semantic_places/core/polygon_approximation.h"

namespace semantic_places
{
/// Which algorithm splits the free space (see the file comment).
enum class SegmentationMethod : uint8_t
{
  kMorphological,
  kDistance,
  kDoors
};

/// "morphological", "distance", "doors".
const char* segmentationMethodName(SegmentationMethod method);
/// Parses a method name; false when unknown.
bool parseSegmentationMethod(const std::string& name, SegmentationMethod* method);

/// An occupancy grid for the segmentation.
struct OccupancyGridInput
{
  cv::Mat free;              ///< CV_8UC1, non-zero = free (room space), 0 = obstacle / unknown / outside
  double resolution = 0.05;  ///< m per cell, > 0
  double origin_x = 0.0;     ///< m, map frame position of the lower-left corner of the image
  double origin_y = 0.0;     ///< m
  double origin_yaw = 0.0;   ///< rad
};

/// A door (or doorway) seen by a detector, as the segment across the opening, in the map frame.
struct DoorSegment
{
  double x1 = 0.0;  ///< m, one jamb
  double y1 = 0.0;
  double x2 = 0.0;  ///< m, the other jamb
  double y2 = 0.0;
};

/**
 * The segment across a door opening given as generate_world's doors.yaml and DoorDetection give it: centre (x, y) on
 * the wall, yaw = wall normal, clear width; the jambs are (x, y) +- width / 2 (-sin yaw, cos yaw).
 */
DoorSegment doorAcrossOpening(double x, double y, double yaw, double width);

/// Parameters of segmentRooms(); defaults are ipa_room_segmentation's for 0.05 m maps unless noted.
struct SegmentationConfig
{
  SegmentationMethod method = SegmentationMethod::kDoors;  ///< best measured (dev/experiments/segmentation.md)
  double room_area_min = 1.0;                              ///< m^2, smallest seed / room (ipa: room_lower_limit_*)
  double room_area_max = 47.0;    ///< m^2, largest seed area taken during erosion / thresholding (ipa: 47 / 163)
  double door_width = 1.3;        ///< m, kDoors without door input: passages narrower than this are closed
  double door_thickness = 0.15;   ///< m, width of the closing line drawn over a DoorSegment
  double min_region_area = 0.25;  ///< m^2, free parts no seed reaches and smaller than this are left unlabelled (0)
  /// m^2, segments smaller than this are merged into the neighbour sharing the longest border (0 = off, as in the
  /// papers; our addition against the oversegmentation of furnished rooms)
  double merge_area = 0.0;
  /// m^2, obstacles (8-connected, not touching the image border) smaller than this (table legs, chairs, posts) are
  /// treated as free for the seed search and the region growing, and are obstacles (0) again in the result, so
  /// that small free-standing furniture does not split rooms (0 = off, as in the papers; our addition)
  double fill_obstacle_area = 0.1;
  /// m^2, obstacles (8-connected, not touching the image border) up to this area whose free neighbours all lie in
  /// one room are given that room's label in the result: a room includes its free-standing furniture, as a floor plan
  /// does (0 = off: obstacle cells are never in a room, as in the papers; our addition, default 1 m^2:
  /// with-furniture recall 94.4 -> 95.8 % on the ipa maps, README)
  double furniture_area = 1.0;

  // Corridor rules (Siemiatkowska et al. Sec. 3): a room is a corridor when its polygon (contour simplified by
  // Douglas-Peucker with polygon_epsilon) satisfies max_side >= corridor_min_side AND (span_ratio >=
  // corridor_min_span_ratio OR compactness >= corridor_min_compactness). The paper names the three parameters but no
  // thresholds; these defaults are ours (documented in README).
  double polygon_epsilon = 0.15;           ///< m, Douglas-Peucker tolerance of the room polygon
  double polygon_min_hole_area = 4.0;      ///< m^2, holes this large (not furniture) count in perimeter and area
  double corridor_min_side = 5.0;          ///< m, longest side of a corridor
  double corridor_min_span_ratio = 3.0;    ///< paper's "eccentricity": longest spanning line / minimum width
  double corridor_min_compactness = 40.0;  ///< p^2 / A (Eq. 1); a square is 16, a 1:8 rectangle 40.5

  /// @return false with a reason (naming the parameter) in *error when a value is out of range.
  bool validate(std::string* error) const;
};

/// One segmented room.
struct Room
{
  int id = 0;  ///< >= 1, the value in RoomSegmentation::labels
  std::size_t n_cells = 0;
  double area = 0.0;        ///< m^2 (n_cells * res^2)
  double centroid_x = 0.0;  ///< m, map frame, mean of the cell centres
  double centroid_y = 0.0;
  cv::Rect bbox;                   ///< pixels
  std::vector<cv::Point> contour;  ///< outer contour, pixels (largest part)
  std::vector<Point2> polygon;     ///< simplified contour in the map frame, m
  /// Shape of polygon (max_side, span_ratio = the paper's eccentricity, moment eccentricities); area, perimeter and
  /// compactness p^2 / A also count the region's holes of at least polygon_min_hole_area (simplified the same way).
  PolygonShape shape;
  bool is_corridor = false;     ///< corridor rules of SegmentationConfig
  std::vector<int> neighbours;  ///< ids of the rooms sharing a door with this one, ascending
};

/// The cells where two rooms touch (a door or doorway between them).
struct RoomDoor
{
  int room_a = 0;                ///< smaller id
  int room_b = 0;                ///< larger id
  std::vector<cv::Point> cells;  ///< cells of either room 4-adjacent to the other (pixels)
  double x = 0.0;                ///< m, map frame, mean of the cell centres
  double y = 0.0;
};

/// The result of segmentRooms(): a room-id image and the room graph.
class RoomSegmentation
{
public:
  /// CV_32SC1 room ids, 0 = not a room (obstacle, unknown, or an unreached speck), same size as the input.
  const cv::Mat& labels() const
  {
    return labels_;
  }
  /// Rooms by ascending id; rooms()[i].id == i + 1.
  const std::vector<Room>& rooms() const
  {
    return rooms_;
  }
  /// Every pair of touching rooms, once, ordered by (room_a, room_b).
  const std::vector<RoomDoor>& doors() const
  {
    return doors_;
  }
  double resolution() const
  {
    return resolution_;
  }

  /// Room id at a map-frame point, 0 outside the grid or outside any room.
  int roomAt(double x, double y) const;
  /// Room id of pixel (col, row), 0 outside the grid.
  int roomAtCell(int col, int row) const;
  /// The room with this id, nullptr when there is none.
  const Room* room(int id) const;
  /// Ids of the rooms adjacent to room id through a door (empty for an unknown id).
  std::vector<int> adjacentRooms(int id) const;
  /// The door between two rooms (any order), nullptr when they do not touch.
  const RoomDoor* doorBetween(int a, int b) const;

  /// Map frame centre of pixel (col, row).
  void cellToWorld(int col, int row, double* x, double* y) const;
  /// Pixel containing a map-frame point; false when outside the grid (*col, *row still set).
  bool worldToCell(double x, double y, int* col, int* row) const;

  /**
   * Builds the room list, doors and adjacency from a label image (used by segmentRooms(); public so that a label
   * image read back from a file gives the same graph). Ids need not be consecutive: they are renumbered 1..N in
   * order of first appearance in row-major scan order.
   */
  static RoomSegmentation fromLabels(const cv::Mat& labels, const OccupancyGridInput& grid,
                                     const SegmentationConfig& config);

private:
  cv::Mat labels_;
  std::vector<Room> rooms_;
  std::vector<RoomDoor> doors_;
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
};

/**
 * Segments the free space of grid into rooms.
 * @param doors door detections to close (map frame), may be empty.
 * @param doorway_mask CV_8UC1 of the grid's size, non-zero = doorway cell (e.g. the classifier's doorway labels),
 *        or empty.
 * @return false with a reason in *error on an invalid config, an empty grid, a mask of the wrong size, or a grid
 *         without a single free cell ("no free cells"); *out is then unchanged.
 */
bool segmentRooms(const OccupancyGridInput& grid, const SegmentationConfig& config,
                  const std::vector<DoorSegment>& doors, const cv::Mat& doorway_mask, RoomSegmentation* out,
                  std::string* error);

/// Recall and precision of a segmentation against ground-truth rooms (Bormann et al. ICRA 2016; ipa's evaluation).
struct SegmentationScore
{
  std::size_t n_gt_rooms = 0;     ///< ground-truth rooms larger than min_region_cells
  std::size_t n_segments = 0;     ///< segments larger than min_region_cells
  double recall = 0.0;            ///< mean over GT rooms of max overlap / room size (ipa "recall_micro")
  double precision = 0.0;         ///< mean over segments of max overlap / segment size (ipa "precision_micro")
  double recall_pooled = 0.0;     ///< sum over GT rooms of max overlap / total GT room area (ipa "recall_macro")
  double precision_pooled = 0.0;  ///< sum over segments of max overlap / total segment area (ipa "precision_macro")
};

/**
 * Bormann et al.'s metric. For every ground-truth room R (id > 0, more than min_region_cells cells) the segment S
 * overlapping it most; recall = mean_R |R ∩ S| / |R|; for every segment S (id > 0, more than min_region_cells cells)
 * the room R overlapping it most; precision = mean_S |S ∩ R| / |S|. The pooled variants divide the summed overlaps
 * by the summed sizes. Regions of min_region_cells or fewer cells are dropped first (their cells count as 0).
 * @return false with a reason in *error when the images differ in size or type (both must be CV_32SC1).
 */
bool scoreSegmentation(const cv::Mat& gt_labels, const cv::Mat& seg_labels, int min_region_cells,
                       SegmentationScore* score, std::string* error);

/**
 * Ground-truth rooms from a ground-truth segmentation image (../shared/data/segmentation/README.md): grey > 250 is
 * room space, flood-filled with 8-connectivity; each region gets its own id 1..N.
 * @param grey CV_8UC1.
 * @return CV_32SC1 ids, 0 = boundary.
 */
cv::Mat groundTruthRooms(const cv::Mat& grey);

/// A colour picture of a label image (CV_8UC3): each id a deterministic colour, 0 black; corridors may be outlined.
cv::Mat colouriseLabels(const cv::Mat& labels);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_ROOM_SEGMENTATION_H
