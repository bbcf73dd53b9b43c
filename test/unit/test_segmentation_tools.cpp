// segment_rooms and evaluate_segmentation as a user meets them: --help, exit code 2 with the file named on a missing
// or corrupt input, no partial output, and a segment -> evaluate round trip on a two-room map written here.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "semantic_places/core/labelled_map.h"
#include "tool_test_support.h"

namespace
{
using semantic_places::test::fileExists;
using semantic_places::test::runTool;
using semantic_places::test::ToolResult;

/// A fresh folder per test (several engineers run the suite on one machine).
std::string tempDir(const std::string& name)
{
  return semantic_places::test::makeTempDir("segtools_" + name + "_");
}

/// Two 4 m x 4 m rooms joined by a 0.9 m door, 0.05 m cells; also writes the ground truth (a separator line in the
/// door) to dir/gt.png. Returns dir/map.yaml.
std::string writeTwoRooms(const std::string& dir)
{
  using semantic_places::CellState;
  cv::Mat states(88, 172, CV_8UC1, cv::Scalar(static_cast<int>(CellState::OCCUPIED)));
  states(cv::Rect(4, 4, 80, 80)).setTo(static_cast<int>(CellState::FREE));
  states(cv::Rect(88, 4, 80, 80)).setTo(static_cast<int>(CellState::FREE));
  states(cv::Rect(84, 35, 4, 18)).setTo(static_cast<int>(CellState::FREE));
  semantic_places::LabelledMap map;
  std::string err;
  EXPECT_TRUE(semantic_places::LabelledMap::create(states, cv::Mat(), 0.05, 0.0, 0.0, 0.0, {}, &map, &err)) << err;
  EXPECT_TRUE(map.save(dir, &err)) << err;
  cv::Mat gt = (states == static_cast<int>(CellState::FREE));
  gt.col(86).setTo(0);
  EXPECT_TRUE(cv::imwrite(dir + "/gt.png", gt));
  return dir + "/map.yaml";
}
}  // namespace

TEST(SegmentationTools, HelpExitsZeroAndListsTheOptions)
{
  const ToolResult s = runTool("segment_rooms", "--help");
  EXPECT_EQ(s.code, 0) << s.output;
  EXPECT_NE(s.output.find("usage:"), std::string::npos);
  EXPECT_NE(s.output.find("--method"), std::string::npos);
  EXPECT_NE(s.output.find("--doors"), std::string::npos);
  const ToolResult e = runTool("evaluate_segmentation", "--help");
  EXPECT_EQ(e.code, 0) << e.output;
  EXPECT_NE(e.output.find("--gt"), std::string::npos);
  EXPECT_NE(e.output.find("--json"), std::string::npos);
}

TEST(SegmentationTools, MissingMapExitsTwoNamingTheFileAndWritesNothing)
{
  const std::string dir = tempDir("missing");
  const std::string out = dir + "/seg.png";
  const ToolResult r = runTool("segment_rooms", "--map " + dir + "/no_such_map.yaml --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no_such_map.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(out));
  EXPECT_FALSE(fileExists(dir + "/seg_labels.png"));
}

TEST(SegmentationTools, CorruptMapExitsTwoNamingTheFileAndWritesNothing)
{
  const std::string dir = tempDir("corrupt");
  const std::string yaml = writeTwoRooms(dir);
  {
    std::ofstream png(dir + "/map.png", std::ios::trunc);
    png << "this is not a PNG";
  }
  const std::string out = dir + "/seg.png";
  ToolResult r = runTool("segment_rooms", "--map " + yaml + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("map.png"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(out));
  {
    std::ofstream y(yaml, std::ios::trunc);
    y << "image: [unclosed\n";
  }
  r = runTool("segment_rooms", "--map " + yaml + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("map.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(out));
}

TEST(SegmentationTools, BadArgumentsExitTwo)
{
  const std::string dir = tempDir("badargs");
  const std::string yaml = writeTwoRooms(dir);
  EXPECT_EQ(runTool("segment_rooms", "--map " + yaml).code, 2);  // no --out
  ToolResult r = runTool("segment_rooms", "--map " + yaml + " --out " + dir + "/s.png --method voronoi");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--method"), std::string::npos) << r.output;
  r = runTool("segment_rooms", "--map " + yaml + " --out " + dir + "/s.png --door-width -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("door_width"), std::string::npos) << r.output;
  {
    std::ofstream d(dir + "/doors.yaml");
    d << "doors:\n  - {x: 1.0}\n";
  }
  r = runTool("segment_rooms", "--map " + yaml + " --out " + dir + "/s.png --doors " + dir + "/doors.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("doors.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(dir + "/s.png"));
  EXPECT_EQ(runTool("evaluate_segmentation", "--gt " + dir + "/gt.png").code, 2);  // no --seg
  r = runTool("evaluate_segmentation", "--gt " + dir + "/gt.png --seg " + dir + "/missing.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("missing.png"), std::string::npos) << r.output;
  r = runTool("evaluate_segmentation", "--gt " + dir + "/nothere.png --seg " + dir + "/gt.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("nothere.png"), std::string::npos) << r.output;
  cv::imwrite(dir + "/small.png", cv::Mat::zeros(10, 10, CV_8UC1));
  r = runTool("evaluate_segmentation", "--gt " + dir + "/gt.png --seg " + dir + "/small.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("size"), std::string::npos) << r.output;
}

TEST(SegmentationTools, SegmentThenEvaluateRoundTrip)
{
  const std::string dir = tempDir("roundtrip");
  const std::string yaml = writeTwoRooms(dir);
  const ToolResult s =
      runTool("segment_rooms", "--map " + yaml + " --out " + dir + "/seg.png --rooms " + dir + "/rooms.json");
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_NE(s.output.find("2 rooms"), std::string::npos) << s.output;
  ASSERT_TRUE(fileExists(dir + "/seg.png"));
  ASSERT_TRUE(fileExists(dir + "/seg_labels.png"));
  const cv::Mat colour = cv::imread(dir + "/seg.png", cv::IMREAD_UNCHANGED);
  EXPECT_EQ(colour.channels(), 3);
  const cv::Mat ids = cv::imread(dir + "/seg_labels.png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(ids.type(), CV_16UC1);
  EXPECT_NE(ids.at<uint16_t>(40, 40), ids.at<uint16_t>(40, 130));
  EXPECT_EQ(ids.at<uint16_t>(0, 0), 0);
  std::ifstream rooms_file(dir + "/rooms.json");
  const nlohmann::json rooms = nlohmann::json::parse(rooms_file);
  ASSERT_EQ(rooms["rooms"].size(), 2u);
  EXPECT_EQ(rooms["doors"].size(), 1u);
  EXPECT_EQ(rooms["rooms"][0]["neighbours"].size(), 1u);

  const ToolResult e = runTool("evaluate_segmentation", "--gt " + dir + "/gt.png --seg " + dir +
                                                            "/seg_labels.png --json --out " + dir + "/score.json");
  ASSERT_EQ(e.code, 0) << e.output;
  const nlohmann::json j = nlohmann::json::parse(e.output);
  EXPECT_EQ(j["gt_rooms"], 2);
  EXPECT_EQ(j["segments"], 2);
  // Each segment is a room plus up to half the 4 x 18 cell passage; the GT line takes 18 cells.
  EXPECT_GT(j["recall"].get<double>(), 0.99);
  EXPECT_GT(j["precision"].get<double>(), 0.99);
  EXPECT_TRUE(fileExists(dir + "/score.json"));
}
