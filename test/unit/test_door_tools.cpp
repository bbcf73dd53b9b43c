// detect_doors and evaluate_doors as a user runs them: --help, exit code 2 with the file named on bad input, a door
// found in an organized ASCII PCD file of a synthetic doorway, JSON written atomically.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "semantic_places/core/door_scene.h"
#include "tool_test_support.h"

namespace
{
using semantic_places::test::runTool;
using semantic_places::test::ToolResult;

std::string tempPath(const std::string& name)
{
  return ::testing::TempDir() + "door_tools_" + name;
}

}  // namespace

TEST(DoorTools, PrintHelp)
{
  for (const char* tool : {"detect_doors", "evaluate_doors"})
  {
    const ToolResult r = runTool(tool, "--help");
    EXPECT_EQ(r.code, 0) << tool;
    EXPECT_NE(r.output.find("--json"), std::string::npos) << r.output;
  }
}

TEST(DoorTools, RefuseBadInputWithExitCodeTwoNamingTheFile)
{
  const std::string missing = tempPath("missing.bag");
  ToolResult r = runTool("detect_doors", "--bag " + missing);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  r = runTool("detect_doors", "--pcd " + tempPath("missing.pcd"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("missing.pcd"), std::string::npos) << r.output;
  r = runTool("detect_doors");  // neither --bag nor --pcd
  EXPECT_EQ(r.code, 2);
  const std::string bad_config = tempPath("bad.yaml");
  std::ofstream(bad_config) << "min_width: 2.0\n";
  r = runTool("detect_doors", "--pcd x.pcd --config " + bad_config);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find(bad_config), std::string::npos) << r.output;
  r = runTool("evaluate_doors", "--world " + tempPath("no_world") + " --bag " + missing);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("no_world"), std::string::npos) << r.output;
}

TEST(DoorTools, DetectsTheDoorOfAnOrganizedPcdFile)
{
  semantic_places::DoorScene s;
  s.state = semantic_places::DetectedDoorState::OPEN;
  s.leaf_angle = 1.5707963;
  s.camera_y = -3.0;
  const semantic_places::DoorSceneFrame frame = semantic_places::renderDoorScene(s);
  const std::string pcd = tempPath("door.pcd");
  {
    std::ofstream out(pcd);
    out << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " << frame.cloud.width
        << "\nHEIGHT " << frame.cloud.height << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS "
        << frame.cloud.width * frame.cloud.height << "\nDATA ascii\n";
    for (std::size_t i = 0; i < frame.cloud.xyz.size(); i += 3)
    {
      out << frame.cloud.xyz[i] << " " << frame.cloud.xyz[i + 1] << " " << frame.cloud.xyz[i + 2] << "\n";
    }
  }
  const std::string json_out = tempPath("door.json");
  std::remove(json_out.c_str());
  const ToolResult r = runTool("detect_doors", "--pcd " + pcd + " --json --json-out " + json_out);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(json_out));
  EXPECT_EQ(j["frames_total"], 1);
  ASSERT_EQ(j["doors_total"], 1);
  const nlohmann::json& door = j["frames"][0]["doors"][0];
  EXPECT_EQ(door["state"], "open");
  EXPECT_NEAR(door["width"].get<double>(), 0.9, 0.05);
  EXPECT_NEAR(door["centre"][2].get<double>(), 3.075, 0.05);  // the middle of the 15 cm wall, 3 m ahead
}
