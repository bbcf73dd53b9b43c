// Room segmentation on synthetic maps (hand-built, 0.05 m cells), Bormann et al.'s metric on hand-computed cases,
// and the real ground-truth maps of $SEMANTIC_PLACES_DATA/segmentation (skipped when absent).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/room_segmentation.h"

using namespace semantic_places;

namespace
{
constexpr double RES = 0.05;

/// Free rectangle [x0, x1) x [y0, y1) in metres of the grid frame (y up) on a grid of height h cells.
void carve(cv::Mat* free, double x0, double y0, double x1, double y1)
{
  const int h = free->rows;
  const int c0 = static_cast<int>(std::lround(x0 / RES));
  const int c1 = static_cast<int>(std::lround(x1 / RES));
  const int r0 = h - static_cast<int>(std::lround(y1 / RES));
  const int r1 = h - static_cast<int>(std::lround(y0 / RES));
  (*free)(cv::Rect(c0, r0, c1 - c0, r1 - r0)).setTo(255);
}

/// Two 6 m x 6 m rooms side by side (together more than the 47 m^2 seed limit), a 0.2 m wall between them at
/// x = 6.2 .. 6.4 with a gap of gap_width metres centred at y = 3.2 (room 1: x 0.2 .. 6.2, room 2: x 6.4 .. 12.4,
/// y 0.2 .. 6.2).
OccupancyGridInput twoRooms(double gap_width)
{
  OccupancyGridInput g;
  g.free = cv::Mat::zeros(static_cast<int>(std::lround(6.4 / RES)), static_cast<int>(std::lround(12.6 / RES)), CV_8UC1);
  g.resolution = RES;
  carve(&g.free, 0.2, 0.2, 6.2, 6.2);
  carve(&g.free, 6.4, 0.2, 12.4, 6.2);
  carve(&g.free, 6.2, 3.2 - 0.5 * gap_width, 6.4, 3.2 + 0.5 * gap_width);
  return g;
}

SegmentationConfig configFor(SegmentationMethod method)
{
  SegmentationConfig c;
  c.method = method;
  return c;
}

cv::Mat idImage(int rows, int cols, int value)
{
  return cv::Mat(rows, cols, CV_32SC1, cv::Scalar(value));
}
}  // namespace

TEST(RoomSegmentation, TwoRoomsJoinedByDoorGiveTwoRoomsWithEveryMethod)
{
  const OccupancyGridInput g = twoRooms(0.9);
  for (SegmentationMethod m :
       {SegmentationMethod::kMorphological, SegmentationMethod::kDistance, SegmentationMethod::kDoors})
  {
    SCOPED_TRACE(segmentationMethodName(m));
    RoomSegmentation seg;
    std::string error;
    ASSERT_TRUE(segmentRooms(g, configFor(m), {}, cv::Mat(), &seg, &error)) << error;
    ASSERT_EQ(seg.rooms().size(), 2u);
    const int left = seg.roomAt(3.0, 3.0);
    const int right = seg.roomAt(9.0, 3.0);
    EXPECT_GT(left, 0);
    EXPECT_GT(right, 0);
    EXPECT_NE(left, right);
    EXPECT_EQ(seg.roomAt(6.3, 0.5), 0);   // inside the wall
    EXPECT_EQ(seg.roomAt(-1.0, 2.0), 0);  // outside the grid
    EXPECT_EQ(seg.adjacentRooms(left), std::vector<int>{right});
    const RoomDoor* door = seg.doorBetween(right, left);
    ASSERT_NE(door, nullptr);
    EXPECT_NEAR(door->x, 6.3, 0.15);  // the boundary lies in the 0.2 m door passage
    EXPECT_NEAR(door->y, 3.2, 0.1);
    // Each room: 36 m^2 plus at most the 0.2 m x 0.9 m passage.
    for (const Room& r : seg.rooms())
    {
      EXPECT_GE(r.area, 36.0 - 1e-9);
      EXPECT_LE(r.area, 36.0 + 0.18 + 1e-9);
      EXPECT_FALSE(r.is_corridor);
    }
    EXPECT_NEAR(seg.room(left)->centroid_x, 3.2, 0.05);
    EXPECT_NEAR(seg.room(left)->centroid_y, 3.2, 0.01);
  }
}

TEST(RoomSegmentation, GivenDoorSplitsAnOpeningWiderThanTheDoorWidth)
{
  const OccupancyGridInput g = twoRooms(2.0);  // 2 m opening: no doorway for the geometric finder (1.3 m)
  RoomSegmentation seg;
  std::string error;
  const SegmentationConfig config = configFor(SegmentationMethod::kDoors);
  ASSERT_TRUE(segmentRooms(g, config, {}, cv::Mat(), &seg, &error)) << error;
  EXPECT_EQ(seg.rooms().size(), 1u);
  // A detected door across the opening (centre on the wall, normal along +x, 2 m wide).
  const DoorSegment door = doorAcrossOpening(6.3, 3.2, 0.0, 2.0);
  EXPECT_NEAR(door.x1, 6.3, 1e-12);
  EXPECT_NEAR(door.y1, 2.2, 1e-12);
  EXPECT_NEAR(door.x2, 6.3, 1e-12);
  EXPECT_NEAR(door.y2, 4.2, 1e-12);
  ASSERT_TRUE(segmentRooms(g, config, {door}, cv::Mat(), &seg, &error)) << error;
  ASSERT_EQ(seg.rooms().size(), 2u);
  EXPECT_NE(seg.roomAt(3.0, 3.0), seg.roomAt(9.0, 3.0));
  // The door cells are given back to the rooms: every free cell is in a room.
  EXPECT_EQ(cv::countNonZero(seg.labels() > 0), cv::countNonZero(g.free));
}

TEST(RoomSegmentation, DoorwayMaskSplitsLikeADoor)
{
  const OccupancyGridInput g = twoRooms(2.0);
  cv::Mat mask = cv::Mat::zeros(g.free.size(), CV_8UC1);
  const int c0 = static_cast<int>(std::lround(6.2 / RES));
  mask(cv::Rect(c0, 0, 4, mask.rows)).setTo(1);
  RoomSegmentation seg;
  std::string error;
  ASSERT_TRUE(segmentRooms(g, configFor(SegmentationMethod::kDoors), {}, mask, &seg, &error)) << error;
  EXPECT_EQ(seg.rooms().size(), 2u);
  cv::Mat wrong = cv::Mat::zeros(3, 3, CV_8UC1);
  EXPECT_FALSE(segmentRooms(g, configFor(SegmentationMethod::kDoors), {}, wrong, &seg, &error));
  EXPECT_NE(error.find("doorway mask"), std::string::npos) << error;
}

TEST(RoomSegmentation, CorridorWithRoomsIsFlaggedAsCorridor)
{
  // Corridor 20 m x 2 m (y 0.2 .. 2.2); three 4 m x 4 m rooms above it (y 2.4 .. 6.4), joined by 0.9 m doors.
  OccupancyGridInput g;
  g.free = cv::Mat::zeros(static_cast<int>(std::lround(6.6 / RES)), static_cast<int>(std::lround(20.4 / RES)), CV_8UC1);
  g.resolution = RES;
  carve(&g.free, 0.2, 0.2, 20.2, 2.2);
  for (int i = 0; i < 3; ++i)
  {
    const double x0 = 1.0 + 6.0 * i;
    carve(&g.free, x0, 2.4, x0 + 4.0, 6.4);
    carve(&g.free, x0 + 1.5, 2.2, x0 + 2.4, 2.4);
  }
  for (SegmentationMethod m :
       {SegmentationMethod::kMorphological, SegmentationMethod::kDistance, SegmentationMethod::kDoors})
  {
    SCOPED_TRACE(segmentationMethodName(m));
    RoomSegmentation seg;
    std::string error;
    ASSERT_TRUE(segmentRooms(g, configFor(m), {}, cv::Mat(), &seg, &error)) << error;
    ASSERT_EQ(seg.rooms().size(), 4u);
    const Room* corridor = seg.room(seg.roomAt(10.0, 1.0));
    ASSERT_NE(corridor, nullptr);
    EXPECT_TRUE(corridor->is_corridor);
    EXPECT_NEAR(corridor->shape.max_side, 20.0, 0.3);
    EXPECT_NEAR(corridor->shape.span_ratio, 10.0, 0.5);  // the paper's eccentricity: 20 m / 2 m
    EXPECT_EQ(corridor->neighbours.size(), 3u);
    for (int i = 0; i < 3; ++i)
    {
      const Room* room = seg.room(seg.roomAt(3.0 + 6.0 * i, 4.4));
      ASSERT_NE(room, nullptr);
      EXPECT_FALSE(room->is_corridor);
      EXPECT_EQ(room->neighbours, std::vector<int>{corridor->id});
      // A 4 m square: compactness p^2 / A = 16 (Eq. 1).
      EXPECT_NEAR(room->shape.compactness, 16.0, 1.0);
    }
  }
}

TEST(RoomSegmentation, RingCorridorRoundABlockIsACorridor)
{
  // A 2 m wide corridor round a 6 m x 6 m block (outline 10 m x 10 m): the outline alone is a square (p^2 / A = 16),
  // the region with its hole has p = 40 + 24 m, A = 64 m^2, p^2 / A = 64 >= 40.
  OccupancyGridInput g;
  g.free =
      cv::Mat::zeros(static_cast<int>(std::lround(10.4 / RES)), static_cast<int>(std::lround(10.4 / RES)), CV_8UC1);
  g.resolution = RES;
  carve(&g.free, 0.2, 0.2, 10.2, 10.2);
  g.free(cv::Rect(static_cast<int>(std::lround(2.2 / RES)), static_cast<int>(std::lround(2.2 / RES)),
                  static_cast<int>(std::lround(6.0 / RES)), static_cast<int>(std::lround(6.0 / RES))))
      .setTo(0);
  RoomSegmentation seg;
  std::string error;
  ASSERT_TRUE(segmentRooms(g, configFor(SegmentationMethod::kDoors), {}, cv::Mat(), &seg, &error)) << error;
  ASSERT_EQ(seg.rooms().size(), 1u);
  const Room& ring = seg.rooms()[0];
  EXPECT_NEAR(ring.area, 64.0, 1e-9);
  EXPECT_NEAR(ring.shape.area, 64.0, 2.0);  // polygons through the boundary cell centres
  EXPECT_NEAR(ring.shape.perimeter, 64.0, 1.5);
  EXPECT_NEAR(ring.shape.compactness, 64.0, 4.0);
  EXPECT_NEAR(ring.shape.span_ratio, std::sqrt(2.0), 0.05);  // diagonal / side of the outline
  EXPECT_TRUE(ring.is_corridor);
}

TEST(RoomSegmentation, MapWithoutFreeCellsIsAClearError)
{
  OccupancyGridInput g;
  g.free = cv::Mat::zeros(50, 60, CV_8UC1);
  RoomSegmentation seg;
  std::string error;
  EXPECT_FALSE(segmentRooms(g, SegmentationConfig(), {}, cv::Mat(), &seg, &error));
  EXPECT_NE(error.find("no free cells"), std::string::npos) << error;
  g.free = cv::Mat();
  EXPECT_FALSE(segmentRooms(g, SegmentationConfig(), {}, cv::Mat(), &seg, &error));
  EXPECT_NE(error.find("empty"), std::string::npos) << error;
}

TEST(RoomSegmentation, InvalidParametersAreNamed)
{
  SegmentationConfig c;
  std::string error;
  EXPECT_TRUE(c.validate(&error));
  c.door_width = 0.0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("door_width"), std::string::npos) << error;
  c = SegmentationConfig();
  c.room_area_max = 0.5;  // below room_area_min
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("room_area_max"), std::string::npos) << error;
  c = SegmentationConfig();
  c.merge_area = -1.0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("merge_area"), std::string::npos) << error;
  c = SegmentationConfig();
  c.polygon_min_hole_area = -1.0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("polygon_min_hole_area"), std::string::npos) << error;
  c = SegmentationConfig();
  c.fill_obstacle_area = std::nan("");
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("fill_obstacle_area"), std::string::npos) << error;
  SegmentationMethod m = SegmentationMethod::kDoors;
  EXPECT_TRUE(parseSegmentationMethod("distance", &m));
  EXPECT_EQ(m, SegmentationMethod::kDistance);
  EXPECT_FALSE(parseSegmentationMethod("voronoi", &m));
}

TEST(RoomSegmentation, SmallSegmentsAreMergedIntoTheirLongestNeighbour)
{
  // A 4 m x 4 m room with a 1.5 m x 1.5 m alcove behind a 0.9 m gap: the doors method gives 2 rooms, merge_area
  // 3 m^2 one.
  OccupancyGridInput g;
  g.free = cv::Mat::zeros(static_cast<int>(std::lround(4.4 / RES)), static_cast<int>(std::lround(6.2 / RES)), CV_8UC1);
  g.resolution = RES;
  carve(&g.free, 0.2, 0.2, 4.2, 4.2);
  carve(&g.free, 4.4, 1.45, 5.9, 2.95);
  carve(&g.free, 4.2, 1.75, 4.4, 2.65);
  SegmentationConfig c = configFor(SegmentationMethod::kDoors);
  RoomSegmentation seg;
  std::string error;
  ASSERT_TRUE(segmentRooms(g, c, {}, cv::Mat(), &seg, &error)) << error;
  EXPECT_EQ(seg.rooms().size(), 2u);
  c.merge_area = 3.0;
  ASSERT_TRUE(segmentRooms(g, c, {}, cv::Mat(), &seg, &error)) << error;
  ASSERT_EQ(seg.rooms().size(), 1u);
  EXPECT_NEAR(seg.rooms()[0].area, 16.0 + 2.25 + 0.2 * 0.9, 1e-9);
}

TEST(RoomSegmentation, SmallFreeStandingObstaclesDoNotSplitARoom)
{
  // A 6 m x 2.4 m room with a 0.3 m x 0.3 m post in its middle: the passages beside the post (1.05 m) are narrower
  // than the 1.3 m door width, so the paper's door segmentation splits the room; fill_obstacle_area 0.1 m^2 ignores
  // the 0.09 m^2 post while segmenting and leaves it an obstacle (0) in the result.
  OccupancyGridInput g;
  g.free = cv::Mat::zeros(static_cast<int>(std::lround(2.8 / RES)), static_cast<int>(std::lround(6.4 / RES)), CV_8UC1);
  g.resolution = RES;
  carve(&g.free, 0.2, 0.2, 6.2, 2.6);
  g.free(cv::Rect(static_cast<int>(std::lround(3.05 / RES)), static_cast<int>(std::lround(1.25 / RES)), 6, 6)).setTo(0);
  SegmentationConfig c = configFor(SegmentationMethod::kDoors);
  c.fill_obstacle_area = 0.0;
  c.furniture_area = 0.0;  // the post stays an obstacle in the result (see the next test)
  RoomSegmentation seg;
  std::string error;
  ASSERT_TRUE(segmentRooms(g, c, {}, cv::Mat(), &seg, &error)) << error;
  EXPECT_EQ(seg.rooms().size(), 2u);
  c.fill_obstacle_area = 0.1;
  ASSERT_TRUE(segmentRooms(g, c, {}, cv::Mat(), &seg, &error)) << error;
  ASSERT_EQ(seg.rooms().size(), 1u);
  EXPECT_EQ(seg.roomAt(3.2, 1.4), 0);  // the post
  EXPECT_NEAR(seg.rooms()[0].area, 6.0 * 2.4 - 0.09, 1e-9);
  c.fill_obstacle_area = 0.05;  // smaller than the post: it splits again
  ASSERT_TRUE(segmentRooms(g, c, {}, cv::Mat(), &seg, &error)) << error;
  EXPECT_EQ(seg.rooms().size(), 2u);
}

TEST(RoomSegmentation, FreeStandingFurnitureBelongsToItsRoom)
{
  // Two 6 m x 6 m rooms joined by a 0.9 m door: a 0.5 m x 0.5 m table in the left room, a 0.4 m x 0.4 m cabinet
  // against the right room's outer wall (part of the wall's obstacle) and a 0.4 m x 0.4 m box spanning the
  // door's opening so that it touches both rooms.
  OccupancyGridInput g = twoRooms(0.9);
  const auto block = [&g](double x, double y, double side)
  {
    const int n = static_cast<int>(std::lround(side / RES));  // rows grow downwards, y upwards (as carve())
    g.free(cv::Rect(static_cast<int>(std::lround(x / RES)),
                    g.free.rows - static_cast<int>(std::lround((y + side) / RES)), n, n))
        .setTo(0);
  };
  block(2.0, 2.0, 0.5);
  block(12.0, 3.0, 0.4);
  block(6.1, 3.15, 0.3);
  SegmentationConfig c = configFor(SegmentationMethod::kDoors);
  RoomSegmentation seg;
  std::string error;
  ASSERT_TRUE(segmentRooms(g, c, {}, cv::Mat(), &seg, &error)) << error;
  ASSERT_EQ(seg.rooms().size(), 2u);
  const int left = seg.roomAt(1.0, 1.0);
  ASSERT_GT(left, 0);
  EXPECT_EQ(seg.roomAt(2.25, 2.25), left);  // the table is in its room
  EXPECT_EQ(seg.roomAt(12.3, 3.2), 0);      // the cabinet is part of the wall
  EXPECT_EQ(seg.roomAt(6.3, 3.3), 0);       // next to both rooms: in neither
  EXPECT_EQ(seg.roomAt(6.3, 0.1), 0);       // walls stay walls
  c.furniture_area = 0.2;                   // smaller than the table: it stays an obstacle
  ASSERT_TRUE(segmentRooms(g, c, {}, cv::Mat(), &seg, &error)) << error;
  EXPECT_EQ(seg.roomAt(2.25, 2.25), 0);
  c.furniture_area = -1.0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("furniture_area"), std::string::npos) << error;
}

TEST(RoomSegmentation, WorldCoordinatesFollowTheOrigin)
{
  OccupancyGridInput g = twoRooms(0.9);
  g.origin_x = -10.0;
  g.origin_y = 5.0;
  RoomSegmentation seg;
  std::string error;
  ASSERT_TRUE(segmentRooms(g, SegmentationConfig(), {}, cv::Mat(), &seg, &error)) << error;
  EXPECT_GT(seg.roomAt(-8.0, 7.0), 0);
  EXPECT_EQ(seg.roomAt(2.0, 2.0), 0);
  int col = 0;
  int row = 0;
  ASSERT_TRUE(seg.worldToCell(-10.0 + 0.07, 5.0 + 0.01, &col, &row));
  EXPECT_EQ(col, 1);
  EXPECT_EQ(row, g.free.rows - 1);
  double x = 0.0;
  double y = 0.0;
  seg.cellToWorld(1, g.free.rows - 1, &x, &y);
  EXPECT_NEAR(x, -10.0 + 0.075, 1e-12);
  EXPECT_NEAR(y, 5.0 + 0.025, 1e-12);
}

TEST(RoomSegmentation, IsDeterministic)
{
  const OccupancyGridInput g = twoRooms(0.9);
  RoomSegmentation a;
  RoomSegmentation b;
  std::string error;
  ASSERT_TRUE(segmentRooms(g, configFor(SegmentationMethod::kMorphological), {}, cv::Mat(), &a, &error));
  ASSERT_TRUE(segmentRooms(g, configFor(SegmentationMethod::kMorphological), {}, cv::Mat(), &b, &error));
  EXPECT_EQ(cv::countNonZero(a.labels() != b.labels()), 0);
}

TEST(SegmentationScore, OneSegmentOverTwoRoomsHasFullRecallAndHalfPrecision)
{
  cv::Mat gt = idImage(20, 20, 1);
  gt(cv::Rect(10, 0, 10, 20)).setTo(2);  // two GT rooms of 200 cells
  const cv::Mat seg = idImage(20, 20, 7);
  SegmentationScore s;
  std::string error;
  ASSERT_TRUE(scoreSegmentation(gt, seg, 100, &s, &error)) << error;
  EXPECT_EQ(s.n_gt_rooms, 2u);
  EXPECT_EQ(s.n_segments, 1u);
  EXPECT_DOUBLE_EQ(s.recall, 1.0);
  EXPECT_DOUBLE_EQ(s.precision, 0.5);
  EXPECT_DOUBLE_EQ(s.recall_pooled, 1.0);
  EXPECT_DOUBLE_EQ(s.precision_pooled, 0.5);
}

TEST(SegmentationScore, OversegmentedRoomLowersRecallMicroAndPooledDifferently)
{
  // GT: room 1 = 300 cells (columns 0-14), room 2 = 100 cells (columns 15-19) -> room 2 is dropped (<= 100 cells).
  cv::Mat gt = idImage(20, 20, 1);
  gt(cv::Rect(15, 0, 5, 20)).setTo(2);
  // Segments: A = columns 0-9 (200 cells, all in room 1), B = columns 10-19 (200 cells: 100 in room 1, 100 in room 2).
  cv::Mat seg = idImage(20, 20, 1);
  seg(cv::Rect(10, 0, 10, 20)).setTo(2);
  SegmentationScore s;
  std::string error;
  ASSERT_TRUE(scoreSegmentation(gt, seg, 100, &s, &error)) << error;
  EXPECT_EQ(s.n_gt_rooms, 1u);
  EXPECT_EQ(s.n_segments, 2u);
  EXPECT_DOUBLE_EQ(s.recall, 200.0 / 300.0);
  // Precision: A 200/200; B overlaps room 1 by 100 (room 2 is dropped) -> 100/200. Mean 0.75, pooled 300/400.
  EXPECT_DOUBLE_EQ(s.precision, 0.75);
  EXPECT_DOUBLE_EQ(s.precision_pooled, 0.75);
  // With min_region_cells 0 room 2 counts: recall (200/300 + 100/100) / 2, pooled 300/400.
  ASSERT_TRUE(scoreSegmentation(gt, seg, 0, &s, &error)) << error;
  EXPECT_EQ(s.n_gt_rooms, 2u);
  EXPECT_DOUBLE_EQ(s.recall, (200.0 / 300.0 + 1.0) / 2.0);
  EXPECT_DOUBLE_EQ(s.recall_pooled, 300.0 / 400.0);
  EXPECT_DOUBLE_EQ(s.precision, (1.0 + 0.5) / 2.0);
}

TEST(SegmentationScore, RejectsMismatchedImages)
{
  SegmentationScore s;
  std::string error;
  EXPECT_FALSE(scoreSegmentation(idImage(10, 10, 1), idImage(10, 11, 1), 0, &s, &error));
  EXPECT_NE(error.find("size"), std::string::npos) << error;
  EXPECT_FALSE(scoreSegmentation(cv::Mat::zeros(10, 10, CV_8UC1), idImage(10, 10, 1), 0, &s, &error));
}

TEST(SegmentationScore, GroundTruthRoomsAreWhiteRegionsBetweenLines)
{
  cv::Mat grey(30, 30, CV_8UC1, cv::Scalar(255));
  grey.col(15).setTo(0);   // separator line
  grey.row(0).setTo(240);  // not room space (grey <= 250)
  const cv::Mat ids = groundTruthRooms(grey);
  EXPECT_EQ(ids.type(), CV_32SC1);
  EXPECT_EQ(ids.at<int32_t>(0, 3), 0);
  EXPECT_EQ(ids.at<int32_t>(5, 15), 0);
  EXPECT_GT(ids.at<int32_t>(5, 3), 0);
  EXPECT_GT(ids.at<int32_t>(5, 20), 0);
  EXPECT_NE(ids.at<int32_t>(5, 3), ids.at<int32_t>(5, 20));
  double max_id = 0.0;
  cv::minMaxLoc(ids, nullptr, &max_id);
  EXPECT_EQ(max_id, 2.0);
}

namespace
{
/// Mean recall / precision of a configuration on the ten ground-truth maps.
bool scoreRealMaps(const std::string& dir, bool furnished, const SegmentationConfig& config, double* recall,
                   double* precision)
{
  const char* maps[] = {"Freiburg101_scan", "lab_intel", "lab_a_scan", "lab_c_scan", "lab_d_scan", "NLB",
                        "office_a",         "office_c",  "office_e",   "office_g"};
  double sr = 0.0;
  double sp = 0.0;
  for (const char* m : maps)
  {
    LabelledMap map;
    std::string error;
    if (!LabelledMap::load(dir + "/" + m + (furnished ? "_furnitures.yaml" : ".yaml"), &map, &error))
    {
      ADD_FAILURE() << error;
      return false;
    }
    const cv::Mat gt = cv::imread(dir + "/" + m + "_gt_segmentation.png", cv::IMREAD_GRAYSCALE);
    EXPECT_FALSE(gt.empty()) << m;
    OccupancyGridInput grid;
    // ipa's convention for these maps (and the ground truth's): free = luma grey > 250. map_server's thresholds
    // would make the grey background of the LA / RGBA maps free (it averages alpha into grey).
    grid.free = cv::imread(dir + "/" + m + (furnished ? "_furnitures.png" : ".png"), cv::IMREAD_GRAYSCALE) > 250;
    grid.resolution = map.resolution();
    RoomSegmentation seg;
    SegmentationScore s;
    if (!segmentRooms(grid, config, {}, cv::Mat(), &seg, &error) ||
        !scoreSegmentation(groundTruthRooms(gt), seg.labels(), 100, &s, &error))
    {
      ADD_FAILURE() << m << ": " << error;
      return false;
    }
    sr += s.recall;
    sp += s.precision;
  }
  *recall = sr / 10.0;
  *precision = sp / 10.0;
  return true;
}

std::string segmentationData()
{
  const char* env = std::getenv("SEMANTIC_PLACES_DATA");
  if (env == nullptr || std::string(env).empty())
  {
    return "";
  }
  const std::string dir = std::string(env) + "/segmentation";
  return std::ifstream(dir + "/office_e_gt_segmentation.png").good() ? dir : "";
}
}  // namespace

TEST(RealGroundTruth, DoorsMethodReachesTheTargetsOnMapsWithoutFurniture)
{
  const std::string dir = segmentationData();
  if (dir.empty())
  {
    GTEST_SKIP() << "SEMANTIC_PLACES_DATA/segmentation (ipa ground-truth maps) not found; "
                    "run with make test DATA=/work/shared/data";
  }
  double recall = 0.0;
  double precision = 0.0;
  ASSERT_TRUE(scoreRealMaps(dir, false, SegmentationConfig(), &recall, &precision));
  RecordProperty("recall", std::to_string(recall));
  RecordProperty("precision", std::to_string(precision));
  EXPECT_GE(recall, 0.95);
  EXPECT_GE(precision, 0.95);
}

TEST(RealGroundTruth, DoorsMethodReachesTheTargetsOnMapsWithFurniture)
{
  const std::string dir = segmentationData();
  if (dir.empty())
  {
    GTEST_SKIP() << "SEMANTIC_PLACES_DATA/segmentation (ipa ground-truth maps) not found; "
                    "run with make test DATA=/work/shared/data";
  }
  double recall = 0.0;
  double precision = 0.0;
  ASSERT_TRUE(scoreRealMaps(dir, true, SegmentationConfig(), &recall, &precision));
  RecordProperty("recall", std::to_string(recall));
  RecordProperty("precision", std::to_string(precision));
  // Measured 95.8 / 95.1 with furniture_area 1 m^2 (free-standing furniture belongs to its room); without it
  // 94.4 / 95.1, furniture cells never being room cells (dev/experiments/segmentation.md).
  EXPECT_GE(recall, 0.95);
  EXPECT_GE(precision, 0.95);
  SegmentationConfig paper;
  paper.furniture_area = 0.0;
  ASSERT_TRUE(scoreRealMaps(dir, true, paper, &recall, &precision));
  EXPECT_LT(recall, 0.95);  // the addition is what reaches the target
}
