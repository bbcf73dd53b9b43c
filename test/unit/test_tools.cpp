// The command-line tools as a user meets them: --help, exit code 2 with the file named on bad input, no partial
// output, and a real train -> evaluate round trip on a small map written here.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "semantic_places/core/labelled_map.h"
#include "tool_test_support.h"

namespace
{
using semantic_places::test::fileExists;
using semantic_places::test::runTool;
using semantic_places::test::ToolResult;

// Corridor (bottom) and office (top) joined by a doorway, 12 x 6 m at 0.05 m.
std::string writeMap(const std::string& dir)
{
  using semantic_places::CellState;
  cv::Mat states(120, 240, CV_8UC1, cv::Scalar(static_cast<int>(CellState::OCCUPIED)));
  cv::Mat labels(120, 240, CV_8UC1, cv::Scalar(0));
  states(cv::Rect(2, 80, 236, 38)).setTo(static_cast<int>(CellState::FREE));
  labels(cv::Rect(2, 80, 236, 38)).setTo(1);
  states(cv::Rect(2, 2, 236, 70)).setTo(static_cast<int>(CellState::FREE));
  labels(cv::Rect(2, 2, 236, 70)).setTo(4);
  semantic_places::LabelledMap map;
  std::string err;
  EXPECT_TRUE(semantic_places::LabelledMap::create(states, labels, 0.05, 0.0, 0.0, 0.0,
                                                   {{1, "corridor"}, {4, "office"}}, &map, &err))
      << err;
  EXPECT_TRUE(map.save(dir, &err)) << err;
  return dir + "/map.yaml";
}

TEST(Tools, HelpExitsZeroAndListsTheOptions)
{
  for (const char* tool : {"train", "evaluate", "generate_world"})
  {
    const ToolResult r = runTool(tool, "--help");
    EXPECT_EQ(r.code, 0) << tool << ": " << r.output;
    EXPECT_NE(r.output.find("usage:"), std::string::npos) << tool;
  }
  EXPECT_NE(runTool("train", "--help").output.find("--class-map"), std::string::npos);
}

TEST(Tools, BadArgumentsExitTwo)
{
  EXPECT_EQ(runTool("train", "--no-such-option").code, 2);
  EXPECT_EQ(runTool("train", "--maps x.yaml").code, 2) << "--out is required";
  EXPECT_EQ(runTool("evaluate", "--model").code, 2);
  const ToolResult r = runTool("train", "--maps m.yaml --out o.yaml --beams many");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--beams"), std::string::npos) << r.output;
}

TEST(Tools, MissingInputIsNamedAndNothingIsWritten)
{
  const std::string out = testing::TempDir() + "tools_missing_model.yaml";
  std::remove(out.c_str());
  const ToolResult r = runTool("train", "--maps /nonexistent/map.yaml --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent/map.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(out));
}

TEST(Tools, TrainThenEvaluateOnASmallMap)
{
  const std::string dir = testing::TempDir() + "tools_roundtrip";
  const std::string map = writeMap(dir);
  const std::string model = dir + "/model.yaml";
  const ToolResult t = runTool("train", "--maps " + map + " --out " + model +
                                            " --samples 600 --beams 90 --max-range 10 --rounds 30 --robot-radius 0.15"
                                            " --class-map office=room --seed 3 --threads 1");
  ASSERT_EQ(t.code, 0) << t.output;
  EXPECT_NE(t.output.find("wrote"), std::string::npos);
  ASSERT_TRUE(fileExists(model));

  const ToolResult e = runTool(
      "evaluate", "--model " + model + " --maps " + map + " --samples 300 --seed 9 --class-map office=room --json");
  ASSERT_EQ(e.code, 0) << e.output;
  const auto j = nlohmann::json::parse(e.output);
  for (const char* key : {"accuracy", "per_class", "confusion", "classes", "n", "skipped"})
  {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["n"].get<int>(), 300);
  EXPECT_EQ(j["classes"], nlohmann::json({"corridor", "room"}));
  // A corridor 2 m wide and a 3.5 m deep room are easy to tell apart: anything near chance is a bug.
  EXPECT_GT(j["accuracy"].get<double>(), 0.85);

  // Unknown ground-truth classes are skipped and counted, not scored: without the class map "office" is unknown.
  const ToolResult u = runTool("evaluate", "--model " + model + " --maps " + map + " --samples 200 --seed 9 --json");
  ASSERT_EQ(u.code, 0) << u.output;
  const auto ju = nlohmann::json::parse(u.output);
  EXPECT_GT(ju["skipped"]["unknown_class"].get<int>(), 0);
  EXPECT_EQ(ju["n"].get<int>() + ju["skipped"]["unknown_class"].get<int>(), 200);
}

TEST(Tools, CorruptModelIsRefusedWithTheFileNamed)
{
  const std::string path = testing::TempDir() + "tools_corrupt_model.yaml";
  std::ofstream(path) << "format: semantic_places/place_model\nformat_version: 1\nclasses: [a, b\n";
  const ToolResult r = runTool("evaluate", "--model " + path + " --maps /nonexistent.yaml");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(path), std::string::npos) << r.output;
}

TEST(Tools, ShippedBagAndItsSideCarGiveTheSameEvaluation)
{
  // The committed run (make test-data) holds the same scans twice: in the bag (float32 LaserScan + ground truth on
  // /ground_truth/place) and in the *.scans.jsonl side-car. Offline tools must see identical data in both.
  const std::string data = std::string(PACKAGE_DIR) + "/test/data/sim_run";
  const std::string model = std::string(PACKAGE_DIR) + "/models/laser_360.yaml";
  const std::string cm = " --class-map office=room,kitchen=room,toilet=room,lab=room,meeting=room,printer=room --json";
  const ToolResult bag = runTool("evaluate", "--model " + model + " --bag " + data + ".bag" + cm);
  const ToolResult jsonl = runTool("evaluate", "--model " + model + " --scans " + data + ".scans.jsonl" + cm);
  ASSERT_EQ(bag.code, 0) << bag.output;
  ASSERT_EQ(jsonl.code, 0) << jsonl.output;
  const auto jb = nlohmann::json::parse(bag.output);
  const auto js = nlohmann::json::parse(jsonl.output);
  EXPECT_EQ(jb["n"].get<int>(), 600);
  EXPECT_EQ(jb["confusion"], js["confusion"]);
  EXPECT_EQ(jb["skipped"]["unlabelled"].get<int>(), 0) << "every scan of the bag has its ground truth";
  // The shipped model on a run through a generated building (not one it was trained on).
  EXPECT_GT(jb["accuracy"].get<double>(), 0.8);
}

TEST(Tools, SimulateRunWritesBagAndSideCarOrNothing)
{
  const std::string dir = testing::TempDir() + "tools_simrun";
  ASSERT_EQ(runTool("generate_world", "--seed 5 --style office_corridor --out " + dir + "/world").code, 0);
  const std::string bag = dir + "/run.bag";
  const ToolResult r =
      runTool("simulate_run", "--world " + dir + "/world --out " + bag + " --duration 5 --seed 2 --camera");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fileExists(bag));
  EXPECT_TRUE(fileExists(dir + "/run.scans.jsonl"));
  const ToolResult e =
      runTool("evaluate", "--model " + std::string(PACKAGE_DIR) + "/models/laser_360.yaml --bag " + bag +
                              " --class-map office=room,kitchen=room,toilet=room,lab=room,meeting=room,"
                              "printer=room --json");
  ASSERT_EQ(e.code, 0) << e.output;
  EXPECT_EQ(nlohmann::json::parse(e.output)["n"].get<int>(), 50) << "5 s at 10 Hz";

  const std::string bad = dir + "/bad.bag";
  const ToolResult b = runTool("simulate_run", "--world /nonexistent/world --out " + bad + " --duration 5");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.output.find("/nonexistent/world"), std::string::npos) << b.output;
  EXPECT_FALSE(fileExists(bad));
  // Furniture objects: an unknown kind, or the option without a camera, is refused before anything is written.
  const ToolResult f = runTool("simulate_run", "--world " + dir + "/world --out " + bad +
                                                   " --duration 5 --camera --furniture-objects desk,sofa");
  EXPECT_EQ(f.code, 2);
  EXPECT_NE(f.output.find("'sofa'"), std::string::npos) << f.output;
  const ToolResult g =
      runTool("simulate_run", "--world " + dir + "/world --out " + bad + " --duration 5 --furniture-objects desk");
  EXPECT_EQ(g.code, 2);
  EXPECT_NE(g.output.find("--camera"), std::string::npos) << g.output;
  EXPECT_FALSE(fileExists(bad));
}

}  // namespace
