// Polygon labelling (polygon_labels.h): parsing and its error messages, point-in-polygon with half-open edges,
// self-intersection, rasterisation against hand-computed cells, overlaps, saving, and the sim_world example file.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/polygon_labels.h"

using namespace semantic_places;

namespace
{
/// A w x h map, all free, resolution res, origin (ox, oy).
LabelledMap freeMap(int w, int h, double res, double ox, double oy)
{
  LabelledMap map;
  std::string error;
  const cv::Mat states(h, w, CV_8UC1, cv::Scalar(static_cast<int>(CellState::FREE)));
  EXPECT_TRUE(LabelledMap::create(states, cv::Mat(), res, ox, oy, 0.0, {}, &map, &error)) << error;
  return map;
}

PolygonLabels parseOk(const std::string& text)
{
  PolygonLabels labels;
  std::string error;
  EXPECT_TRUE(parsePolygonLabels(text, "rooms.yaml", &labels, &error)) << error;
  return labels;
}

std::string parseError(const std::string& text)
{
  PolygonLabels labels;
  std::string error;
  EXPECT_FALSE(parsePolygonLabels(text, "rooms.yaml", &labels, &error));
  return error;
}

const char* kTwoClasses = "classes: {1: corridor, 2: room}\n";
}  // namespace

TEST(PolygonLabels, PointInPolygonUsesHalfOpenEdges)
{
  const std::vector<std::array<double, 2>> square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(pointInPolygon(square, 1.0, 1.0));
  EXPECT_TRUE(pointInPolygon(square, 0.0, 1.0));   // left edge: inside
  EXPECT_FALSE(pointInPolygon(square, 2.0, 1.0));  // right edge: outside
  EXPECT_TRUE(pointInPolygon(square, 1.0, 0.0));   // bottom edge: inside
  EXPECT_FALSE(pointInPolygon(square, 1.0, 2.0));  // top edge: outside
  EXPECT_FALSE(pointInPolygon(square, 3.0, 1.0));
  // A concave L: the notch (1.5, 1.5) is outside.
  const std::vector<std::array<double, 2>> ell{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_FALSE(pointInPolygon(ell, 1.5, 1.5));
  EXPECT_TRUE(pointInPolygon(ell, 0.5, 1.5));
  EXPECT_TRUE(pointInPolygon(ell, 1.5, 0.5));
}

TEST(PolygonLabels, SelfIntersectionIsDetected)
{
  EXPECT_FALSE(polygonSelfIntersects({{0, 0}, {2, 0}, {2, 2}, {0, 2}}));
  EXPECT_FALSE(polygonSelfIntersects({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}));
  EXPECT_TRUE(polygonSelfIntersects({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));          // bow tie
  EXPECT_TRUE(polygonSelfIntersects({{0, 0}, {4, 0}, {4, 2}, {2, 0}, {0, 2}}));  // touches an earlier edge
  EXPECT_TRUE(polygonSelfIntersects({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));          // folds back on itself
}

TEST(PolygonLabels, RasterisesASquareIntoTheHandComputedCells)
{
  // 10 x 10 cells of 1 m from (0, 0): cell centres at (c + 0.5, b + 0.5), b counted from the bottom row.
  const LabelledMap map = freeMap(10, 10, 1.0, 0.0, 0.0);
  const PolygonLabels labels = parseOk(std::string(kTwoClasses) +
                                       "polygons:\n  - {name: hall, class: corridor, vertices: [[1, 1], [4, 1], "
                                       "[4, 3], [1, 3]]}\n");
  LabelledMap out;
  std::string error;
  ASSERT_TRUE(rasterisePolygonLabels(map, labels, "rooms.yaml", &out, &error)) << error;
  // Columns 1..3, grid rows 1..2 from the bottom = image rows 8 and 7.
  EXPECT_EQ(out.labelCounts().at(1), 6u);
  for (int row = 7; row <= 8; ++row)
  {
    for (int col = 1; col <= 3; ++col)
    {
      EXPECT_EQ(out.classId(col, row), 1) << col << "," << row;
    }
  }
  EXPECT_EQ(out.classId(0, 8), 0);
  EXPECT_EQ(out.classId(4, 8), 0);
  EXPECT_EQ(out.classId(1, 6), 0);
  EXPECT_EQ(out.className(2, 7), "corridor");
  EXPECT_EQ(out.states().at<uchar>(0, 0), static_cast<uchar>(CellState::FREE));  // occupancy copied
}

TEST(PolygonLabels, RasterisesATriangleLeavingCentresOnTheHypotenuseOut)
{
  // Triangle (0,0) (4,0) (0,4): centres (c + .5, b + .5) inside when c + b < 3 (c + b = 3 lies on the hypotenuse,
  // a right edge: outside) -> 3 + 2 + 1 = 6 cells.
  const LabelledMap map = freeMap(6, 6, 1.0, 0.0, 0.0);
  const PolygonLabels labels =
      parseOk(std::string(kTwoClasses) + "polygons:\n  - {class: room, vertices: [[0, 0], [4, 0], [0, 4]]}\n");
  LabelledMap out;
  std::string error;
  ASSERT_TRUE(rasterisePolygonLabels(map, labels, "rooms.yaml", &out, &error)) << error;
  EXPECT_EQ(out.labelCounts().at(2), 6u);
  EXPECT_EQ(out.classId(2, 5), 2);  // c 2, b 0
  EXPECT_EQ(out.classId(0, 3), 2);  // c 0, b 2
  EXPECT_EQ(out.classId(1, 3), 0);  // c 1, b 2: on the hypotenuse
  EXPECT_EQ(out.classId(3, 5), 0);  // c 3, b 0: on the hypotenuse
}

TEST(PolygonLabels, OriginAndResolutionPlaceTheCells)
{
  // 0.5 m cells from (-1, -1): the square [0, 1] x [0, 1] covers centres x, y in {0.25, 0.75} = columns 2, 3 and
  // grid rows 2, 3 from the bottom (image rows 8 - 1 - 2 = 5 and 4) of an 8 x 8 map.
  const LabelledMap map = freeMap(8, 8, 0.5, -1.0, -1.0);
  const PolygonLabels labels =
      parseOk(std::string(kTwoClasses) + "polygons:\n  - {class: room, vertices: [[0, 0], [1, 0], [1, 1], [0, 1]]}\n");
  LabelledMap out;
  std::string error;
  ASSERT_TRUE(rasterisePolygonLabels(map, labels, "rooms.yaml", &out, &error)) << error;
  EXPECT_EQ(out.labelCounts().at(2), 4u);
  EXPECT_EQ(out.classId(2, 5), 2);
  EXPECT_EQ(out.classId(3, 4), 2);
  EXPECT_EQ(out.classId(1, 5), 0);
  EXPECT_EQ(out.classId(2, 3), 0);
}

TEST(PolygonLabels, NeighboursSharingAnEdgeDoNotOverlap)
{
  // Centres at integer metres (origin -0.5): the shared edge x = 2 holds centres that belong to the right polygon
  // only (left edges inside, right edges outside), so overlap: error accepts the pair.
  const LabelledMap map = freeMap(6, 4, 1.0, -0.5, -0.5);
  const PolygonLabels labels = parseOk(std::string(kTwoClasses) +
                                       "overlap: error\npolygons:\n"
                                       "  - {name: a, class: corridor, vertices: [[0, 0], [2, 0], [2, 2], [0, 2]]}\n"
                                       "  - {name: b, class: room, vertices: [[2, 0], [4, 0], [4, 2], [2, 2]]}\n");
  LabelledMap out;
  std::string error;
  ASSERT_TRUE(rasterisePolygonLabels(map, labels, "rooms.yaml", &out, &error)) << error;
  EXPECT_EQ(out.labelCounts().at(1), 4u);  // x in {0, 1}, y in {0, 1}
  EXPECT_EQ(out.labelCounts().at(2), 4u);  // x in {2, 3}, y in {0, 1}
}

TEST(PolygonLabels, LaterPolygonWinsOrOverlapIsAnError)
{
  const LabelledMap map = freeMap(6, 6, 1.0, 0.0, 0.0);
  const std::string polys =
      "polygons:\n"
      "  - {name: big, class: corridor, vertices: [[0, 0], [3, 0], [3, 3], [0, 3]]}\n"
      "  - {name: corner, class: room, vertices: [[1, 1], [4, 1], [4, 4], [1, 4]]}\n";
  LabelledMap out;
  std::string error;
  ASSERT_TRUE(rasterisePolygonLabels(map, parseOk(std::string(kTwoClasses) + polys), "rooms.yaml", &out, &error));
  EXPECT_EQ(out.labelCounts().at(2), 9u);      // all of the later polygon
  EXPECT_EQ(out.labelCounts().at(1), 9u - 4);  // the first minus the 2 x 2 overlap
  EXPECT_FALSE(rasterisePolygonLabels(map, parseOk(std::string(kTwoClasses) + "overlap: error\n" + polys), "rooms.yaml",
                                      &out, &error));
  EXPECT_NE(error.find("rooms.yaml: polygon 1 ('corner'): overlaps polygon 0 ('big')"), std::string::npos) << error;
}

TEST(PolygonLabels, RejectsBadPolygonsNamingFileAndIndex)
{
  const std::string head =
      std::string(kTwoClasses) + "polygons:\n  - {class: room, vertices: [[0, 0], [1, 0], [1, 1]]}\n";
  EXPECT_NE(parseError(head + "  - {name: x, class: room, vertices: [[0, 0], [3, 3], [3, 0], [0, 2]]}\n")
                .find("rooms.yaml: polygon 1 ('x'): is self-intersecting"),
            std::string::npos);
  EXPECT_NE(parseError(head + "  - {class: lab, vertices: [[0, 0], [1, 0], [1, 1]]}\n")
                .find("polygon 1: unknown class 'lab'"),
            std::string::npos);
  EXPECT_NE(parseError(head + "  - {class: room, vertices: [[0, 0], [1, 0]]}\n").find("polygon 1: needs at least 3"),
            std::string::npos);
  EXPECT_NE(
      parseError(head + "  - {class: room, vertices: [[0, 0], [1], [1, 1]]}\n").find("polygon 1: vertex 1 is not"),
      std::string::npos);
  EXPECT_NE(parseError(head + "  - {class: room, vertices: [[0, 0], [a, 0], [1, 1]]}\n").find("vertex 1 is not"),
            std::string::npos);
  EXPECT_NE(parseError(head + "  - {class: room, vertices: [[0, 0], [1, 1], [2, 2]]}\n").find("zero area"),
            std::string::npos);
  EXPECT_NE(parseError(head + "  - {vertices: [[0, 0], [1, 0], [1, 1]]}\n").find("polygon 1: missing 'class'"),
            std::string::npos);
  EXPECT_NE(parseError("polygons: [}\n").find("rooms.yaml: bad YAML at line 1"), std::string::npos);
  EXPECT_NE(parseError("polygons: []\n").find("'classes'"), std::string::npos);
  EXPECT_NE(parseError(std::string(kTwoClasses) + "polygons: []\n").find("'polygons' must be a non-empty list"),
            std::string::npos);
  EXPECT_NE(parseError("classes: {0: room}\npolygons: []\n").find("not in 1..255"), std::string::npos);
  EXPECT_NE(parseError(std::string("frame: odom\n") + head).find("frame"), std::string::npos);
  EXPECT_NE(parseError(std::string("overlap: merge\n") + head).find("overlap"), std::string::npos);
  // An explicitly closed ring is accepted (the repeated first vertex is dropped).
  const PolygonLabels closed =
      parseOk(std::string(kTwoClasses) + "polygons:\n  - {class: room, vertices: [[0, 0], [1, 0], [1, 1], [0, 0]]}\n");
  ASSERT_EQ(closed.polygons.size(), 1u);
  EXPECT_EQ(closed.polygons[0].vertices.size(), 3u);
}

TEST(PolygonLabels, RejectsVerticesOutsideTheMapAndEmptyPolygons)
{
  const LabelledMap map = freeMap(10, 10, 1.0, 0.0, 0.0);
  LabelledMap out;
  std::string error;
  const PolygonLabels outside = parseOk(std::string(kTwoClasses) +
                                        "polygons:\n  - {class: room, vertices: [[1, 1], [2, 1], [2, 2]]}\n"
                                        "  - {name: far, class: room, vertices: [[1, 1], [10.5, 1], [1, 5]]}\n");
  EXPECT_FALSE(rasterisePolygonLabels(map, outside, "rooms.yaml", &out, &error));
  EXPECT_NE(error.find("rooms.yaml: polygon 1 ('far'): vertex 1 (10.5, 1) m lies outside the map"), std::string::npos)
      << error;
  // A sliver between cell centres covers none.
  const PolygonLabels sliver = parseOk(
      std::string(kTwoClasses) + "polygons:\n  - {class: room, vertices: [[1.1, 1.1], [1.4, 1.1], [1.4, 1.4]]}\n");
  EXPECT_FALSE(rasterisePolygonLabels(map, sliver, "rooms.yaml", &out, &error));
  EXPECT_NE(error.find("polygon 0: covers no cell centre"), std::string::npos) << error;
}

TEST(PolygonLabels, SavedMapLoadsBackWithTheSameLabels)
{
  const LabelledMap map = freeMap(10, 10, 1.0, 0.0, 0.0);
  LabelledMap out;
  std::string error;
  ASSERT_TRUE(rasterisePolygonLabels(
      map, parseOk(std::string(kTwoClasses) + "polygons:\n  - {class: room, vertices: [[1, 1], [4, 1], [4, 3]]}\n"),
      "rooms.yaml", &out, &error));
  std::string dir = ::testing::TempDir() + "test_polygon_labels.XXXXXX";
  ASSERT_NE(mkdtemp(dir.data()), nullptr);
  ASSERT_TRUE(saveLabelledMapAs(out, dir + "/labelled.yaml", &error)) << error;
  EXPECT_TRUE(std::filesystem::exists(dir + "/labelled.png"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/labelled_labels.png"));
  LabelledMap back;
  ASSERT_TRUE(LabelledMap::load(dir + "/labelled.yaml", &back, &error)) << error;
  EXPECT_EQ(back.labelCounts(), out.labelCounts());
  EXPECT_EQ(back.classes(), out.classes());
  EXPECT_EQ(cv::countNonZero(back.labels() != out.labels()), 0);
  // Only the three files: the private folder is gone.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()), 3);
  std::filesystem::remove_all(dir);
}

TEST(PolygonLabels, SimWorldExampleReproducesMostOfTheWorldsLabels)
{
  // test/data/sim_world/rooms.yaml was made from the world's own label image (bounding boxes of its regions).
  const std::string dir = std::string(PACKAGE_DIR) + "/test/data/sim_world";
  LabelledMap world, out;
  PolygonLabels labels;
  std::string error;
  ASSERT_TRUE(LabelledMap::load(dir + "/map.yaml", &world, &error)) << error;
  ASSERT_TRUE(loadPolygonLabels(dir + "/rooms.yaml", &labels, &error)) << error;
  ASSERT_TRUE(rasterisePolygonLabels(world, labels, dir + "/rooms.yaml", &out, &error)) << error;
  std::size_t free_labelled = 0, agree = 0;
  for (int r = 0; r < world.height(); ++r)
  {
    for (int c = 0; c < world.width(); ++c)
    {
      if (world.state(c, r) == CellState::FREE && world.classId(c, r) != 0)
      {
        ++free_labelled;
        agree += world.className(c, r) == out.className(c, r) ? 1 : 0;
      }
    }
  }
  ASSERT_GT(free_labelled, 0u);
  EXPECT_EQ(agree, free_labelled);  // measured: all 731,244 (the rooms are rectangles)
}
