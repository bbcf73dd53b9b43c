// label_map and train --polygons as a user runs them: --help, exit 2 with the file and polygon index on bad input,
// no output on failure, a labelled map that loads, and a model trained in one command.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../unit/tool_test_support.h"
#include "semantic_places/core/labelled_map.h"

using namespace semantic_places;
using namespace semantic_places::test;

namespace
{
const std::string kWorld = std::string(PACKAGE_DIR) + "/test/data/sim_world";

void writeText(const std::string& path, const std::string& text)
{
  std::ofstream(path) << text;
}
}  // namespace

TEST(LabelMapTool, HelpExitsZero)
{
  const ToolResult r = runTool("label_map", "--help");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("--polygons"), std::string::npos);
  EXPECT_NE(runTool("train", "--help").output.find("--polygons"), std::string::npos);
}

TEST(LabelMapTool, LabelsTheSimWorldFromItsExamplePolygons)
{
  const std::string dir = makeTempDir("test_label_map_tool.");
  ASSERT_FALSE(dir.empty());
  const ToolResult r = runTool("label_map", "--map " + kWorld + "/map.yaml --polygons " + kWorld +
                                                "/rooms.yaml --out " + dir + "/labelled.yaml");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("corridor"), std::string::npos) << r.output;
  LabelledMap map;
  std::string error;
  ASSERT_TRUE(LabelledMap::load(dir + "/labelled.yaml", &map, &error)) << error;
  EXPECT_EQ(map.classes().size(), 7u);
  EXPECT_GT(map.labelCounts(true).at(map.classIdOf("corridor")), 1000u);
  removeTree(dir);
}

TEST(LabelMapTool, BadPolygonExitsTwoNamingFileAndIndexAndWritesNothing)
{
  const std::string dir = makeTempDir("test_label_map_tool.");
  ASSERT_FALSE(dir.empty());
  const std::string polys = dir + "/bad.yaml";
  writeText(polys,
            "classes: {1: corridor}\npolygons:\n  - {class: corridor, vertices: [[1, 1], [3, 1], [3, 3]]}\n"
            "  - {name: bow, class: corridor, vertices: [[1, 1], [4, 4], [4, 1], [1, 3]]}\n");
  ToolResult r =
      runTool("label_map", "--map " + kWorld + "/map.yaml --polygons " + polys + " --out " + dir + "/out.yaml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(polys + ": polygon 1 ('bow'): is self-intersecting"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(dir + "/out.yaml"));
  EXPECT_FALSE(fileExists(dir + "/out.png"));
  // Out of the map (the sim_world spans x in [-1, 61] m).
  writeText(polys, "classes: {1: corridor}\npolygons:\n  - {class: corridor, vertices: [[1, 1], [99, 1], [3, 3]]}\n");
  r = runTool("label_map", "--map " + kWorld + "/map.yaml --polygons " + polys + " --out " + dir + "/out.yaml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("polygon 0: vertex 1 (99, 1) m lies outside the map"), std::string::npos) << r.output;
  r = runTool("label_map", "--map " + dir + "/missing.yaml --polygons " + polys + " --out " + dir + "/out.yaml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + "/missing.yaml"), std::string::npos) << r.output;
  r = runTool("label_map", "--map " + kWorld + "/map.yaml --polygons " + dir + "/none.yaml --out " + dir + "/o.yaml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(dir + "/none.yaml: polygons file not found"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(dir + "/out.yaml"));
  removeTree(dir);
}

TEST(LabelMapTool, TrainTakesPolygonsInOneCommand)
{
  const std::string dir = makeTempDir("test_label_map_tool.");
  ASSERT_FALSE(dir.empty());
  // A small, fast model: few samples and rounds, no HMM.
  const ToolResult r = runTool("train", "--maps " + kWorld + "/map.yaml --polygons " + kWorld +
                                            "/rooms.yaml --class-map office=room,kitchen=room,toilet=room,lab=room,"
                                            "meeting=room --samples 600 --rounds 10 --hmm-runs 0 --threads 1 --out " +
                                            dir + "/model.yaml");
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream model(dir + "/model.yaml");
  const std::string text((std::istreambuf_iterator<char>(model)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("labelled by the polygons of"), std::string::npos);
  EXPECT_NE(text.find("corridor"), std::string::npos);
  // Two maps with --polygons: exit 2.
  const ToolResult two = runTool("train", "--maps " + kWorld + "/map.yaml " + kWorld + "/map.yaml --polygons " +
                                              kWorld + "/rooms.yaml --out " + dir + "/m2.yaml");
  EXPECT_EQ(two.code, 2) << two.output;
  EXPECT_NE(two.output.find("exactly one map"), std::string::npos) << two.output;
  removeTree(dir);
}
