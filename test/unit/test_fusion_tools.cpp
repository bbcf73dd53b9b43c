// learn_masses and evaluate_fusion as a user runs them: --help, exit 2 naming the file on bad input, no partial
// output, masses learned from a counts file equal to Eq. 10-13 by hand, and a short evaluation on a generated world.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "semantic_places/core/ds_fusion.h"
#include "tool_test_support.h"

namespace
{
using semantic_places::test::fileExists;
using semantic_places::test::runTool;
using semantic_places::test::ToolResult;

class FusionTools : public ::testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = semantic_places::test::makeTempDir("test_fusion_tools.");
    ASSERT_FALSE(dir_.empty());
  }
  void TearDown() override
  {
    EXPECT_TRUE(semantic_places::test::removeTree(dir_));
  }
  std::string dir_;
};
}  // namespace

TEST_F(FusionTools, HelpExitsZero)
{
  const std::pair<const char*, const char*> tools[] = {{"learn_masses", "--counts"}, {"evaluate_fusion", "--masses"}};
  for (const auto& t : tools)
  {
    const ToolResult r = runTool(t.first, "--help");
    EXPECT_EQ(r.code, 0) << t.first;
    EXPECT_NE(r.output.find(t.second), std::string::npos) << r.output;
  }
}

TEST_F(FusionTools, LearnsMassesFromACountsFile)
{
  const std::string counts = dir_ + "/counts.yaml";
  std::ofstream(counts) << "places: {toilet: 10, kitchen: 10, office: 10, corridor: 10}\n"
                           "seen_in:\n  sink: {toilet: 10, kitchen: 6, office: 2, corridor: 2}\n"
                           "  monitor: {kitchen: 2, office: 9, corridor: 1}\n";
  const std::string out = dir_ + "/ds_masses.yaml";
  const ToolResult r =
      runTool("learn_masses", "--counts " + counts + " --classes toilet,kitchen,office,corridor --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  semantic_places::MassTable t;
  std::string error;
  ASSERT_TRUE(semantic_places::loadMassTable(out, &t, &error)) << error;
  ASSERT_NE(t.find("sink"), nullptr);
  // Eq. 10-13 by hand: a(sink) = (1, 0.6, 0.2, 0.2), s = 0.5.
  EXPECT_NEAR(t.find("sink")->per_class[0].h, 0.5, 1e-6);
  EXPECT_NEAR(t.find("sink")->per_class[2].nh, 0.3, 1e-6);
  EXPECT_NEAR(t.find("monitor")->per_class[2].h, 0.6, 1e-6);
}

TEST_F(FusionTools, BadInputExitsTwoNamingTheFileAndWritesNothing)
{
  const std::string out = dir_ + "/ds_masses.yaml";
  ToolResult r = runTool("learn_masses", "--counts " + dir_ + "/missing.yaml --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;
  const std::string counts = dir_ + "/bad.yaml";
  std::ofstream(counts) << "places: {a: 2}\nseen_in: {x: {a: 5}}\n";
  r = runTool("learn_masses", "--counts " + counts + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(out));
  r = runTool("learn_masses", "--out " + out);  // no source
  EXPECT_EQ(r.code, 2);
  r = runTool("evaluate_fusion", "--seeds 1:1 --masses " + counts);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;
}

TEST_F(FusionTools, EvaluatesAShortRunOnAGeneratedWorld)
{
  const std::string masses = dir_ + "/ds_masses.yaml";
  ToolResult r = runTool("learn_masses", "--seeds 1000:1001 --out " + masses);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string json = dir_ + "/eval.json";
  r = runTool("evaluate_fusion", "--seeds 1:1 --duration 40 --masses " + masses + " --json --json-out " + json);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(json);
  ASSERT_TRUE(in.good());
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_GE(j.at("visited_rooms").get<int>(), 1);
  EXPECT_GE(j.at("accuracy").get<double>(), 0.0);
  // Rooms neither visited nor seen keep m_uh = 1 (the target's second clause).
  EXPECT_EQ(j.at("unobserved_rooms").get<int>(), j.at("unvisited_vacuous").get<int>());
  EXPECT_GT(j.at("unobserved_rooms").get<int>(), 10);
}

// --verbose: every visited room with its segment, its decision and the world's objects in it, marked + (detected at
// least once) or - (never detected): the error analysis of README "Measured (fusion)".
TEST_F(FusionTools, VerboseListsEachVisitedRoomsObjects)
{
  const std::string masses = dir_ + "/ds_masses.yaml";
  ToolResult r = runTool("learn_masses", "--seeds 1000:1001 --out " + masses);
  ASSERT_EQ(r.code, 0) << r.output;
  r = runTool("evaluate_fusion", "--seeds 1:1 --duration 40 --masses " + masses + " --verbose");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("  room 0 (segment "), std::string::npos) << r.output;  // the corridor is visited
  EXPECT_NE(r.output.find("; objects in the world:"), std::string::npos) << r.output;
  EXPECT_TRUE(r.output.find("+") != std::string::npos || r.output.find("-\n") != std::string::npos) << r.output;
}
