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

TEST_F(FusionTools, LearnsRoomAreaMassesOnlyFromWorlds)
{
  const std::string masses = dir_ + "/ds_masses.yaml";
  ToolResult r = runTool("learn_masses", "--seeds 1000:1001 --area-edges 32 --out " + masses);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("2 room-area bins"), std::string::npos) << r.output;
  semantic_places::MassTable t;
  std::string error;
  ASSERT_TRUE(semantic_places::loadMassTable(masses, &t, &error)) << error;
  ASSERT_EQ(t.area.per_bin.size(), 2u);
  EXPECT_EQ(t.area.places.count("corridor"), 0u);
  // Offices of the default style are at most 32 m^2: the large bin speaks against them.
  const auto office = static_cast<std::size_t>(t.classIndex("office"));
  EXPECT_GT(t.area.per_bin[1][office].nh, 0.0);
  EXPECT_EQ(t.area.per_bin[1][office].h, 0.0);

  const std::string other = dir_ + "/other.yaml";
  r = runTool("learn_masses", "--seeds 1000:1001 --area-edges 32,16 --out " + other);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("ascending"), std::string::npos) << r.output;
  r = runTool("learn_masses", "--seeds 1000:1001 --area-edges 3x --out " + other);
  EXPECT_EQ(r.code, 2);
  const std::string counts = dir_ + "/counts.yaml";
  std::ofstream(counts) << "places: {a: 2, b: 2}\nseen_in: {x: {a: 1}}\n";
  r = runTool("learn_masses", "--counts " + counts + " --area-edges 32 --out " + other);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--worlds or --seeds"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(other));
  // A weight without a room_area section is refused, naming the file.
  const std::string plain = dir_ + "/plain.yaml";
  ASSERT_EQ(runTool("learn_masses", "--seeds 1000:1000 --out " + plain).code, 0);
  r = runTool("evaluate_fusion", "--seeds 1:1 --duration 10 --masses " + plain + " --area-weight 0.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("plain.yaml"), std::string::npos) << r.output;
}

// Furniture as objects (ours): learn_masses counts the listed work surfaces per room like objects; both tools refuse
// an unknown kind, and evaluate_fusion refuses a kind the masses do not have, naming it.
TEST_F(FusionTools, FurnitureObjectsNeedKnownKindsAndTheirMasses)
{
  const std::string masses = dir_ + "/ds_masses.yaml";
  ToolResult r = runTool("learn_masses", "--seeds 1000:1001 --furniture-objects bench,desk --out " + masses);
  ASSERT_EQ(r.code, 0) << r.output;
  semantic_places::MassTable t;
  std::string error;
  ASSERT_TRUE(semantic_places::loadMassTable(masses, &t, &error)) << error;
  ASSERT_NE(t.find("bench"), nullptr);
  ASSERT_NE(t.find("desk"), nullptr);
  EXPECT_EQ(t.find("counter"), nullptr);
  EXPECT_NE(t.source.find("furniture objects bench,desk"), std::string::npos) << t.source;
  // In the built-in style benches stand in labs only and desks in offices only: m_h for that class alone.
  const auto lab = static_cast<std::size_t>(t.classIndex("lab"));
  const auto office = static_cast<std::size_t>(t.classIndex("office"));
  EXPECT_GT(t.find("bench")->per_class[lab].h, 0.5);
  EXPECT_GT(t.find("bench")->per_class[office].nh, 0.0);
  EXPECT_GT(t.find("desk")->per_class[office].h, 0.5);
  EXPECT_GT(t.find("desk")->per_class[lab].nh, 0.0);

  // Exit 2 with a message containing `needle`.
  auto refused = [](const std::string& tool, const std::string& arguments, const std::string& needle)
  {
    const ToolResult res = runTool(tool, arguments);
    EXPECT_EQ(res.code, 2) << tool << " " << arguments;
    EXPECT_NE(res.output.find(needle), std::string::npos) << res.output;
  };
  const std::string other = dir_ + "/other.yaml";
  refused("learn_masses", "--seeds 1000:1000 --furniture-objects bench,sofa --out " + other, "'sofa'");
  const std::string counts = dir_ + "/counts.yaml";
  std::ofstream(counts) << "places: {a: 2, b: 2}\nseen_in: {x: {a: 1}}\n";
  refused("learn_masses", "--counts " + counts + " --furniture-objects desk --out " + other, "--worlds or --seeds");
  EXPECT_FALSE(fileExists(other));
  const std::string eval = "--seeds 1:1 --duration 10 --masses " + masses + " --furniture-objects ";
  refused("evaluate_fusion", eval + "desk,counter", "'counter'");
  refused("evaluate_fusion", eval + "desk,counter", "ds_masses.yaml");
  refused("evaluate_fusion", eval + "chair", "'chair'");
}

// The room-area evidence, the line-of-sight room lookup and the corridor mass (our additions) with the shipped masses
// and the shipped fusion settings, on ten unseen buildings (seeds 1-10; edge, weight and corridor mass were chosen on
// seeds 11-20, the search distance 2 m on seeds 1-30: README "Measured (fusion)"). Last, a robot that turns a full
// circle in each room it enters: the 95 % of the visited rooms.
TEST_F(FusionTools, RoomAreaAndSightLineLabelMoreVisitedRoomsRight)
{
  const std::string masses = std::string(PACKAGE_DIR) + "/config/ds_masses.yaml";
  const std::string model = std::string(PACKAGE_DIR) + "/models/laser_360.yaml";
  const std::string common = "--seeds 1:10 --duration 600 --masses " + masses + " --model " + model +
                             " --decision pignistic --min-object-mass 0.1 --corridor-mass 0.8 --place-class-map "
                             "kitchen=room,lab=room,meeting=room,office=room,printer=room,stairs=corridor,toilet=room";
  struct Run
  {
    const char* options;
    int correct = 0;
    int visited = 0;
    int vacuous = 0;
    int unobserved = 0;
    int false_alarm_only = 0;
  };
  Run runs[] = {{"--area-weight 0 --sight-line-search 2"},
                {"--area-weight 0.5 --sight-line-search 0"},
                {"--area-weight 0.5 --sight-line-search 2"},  // the shipped setting
                {"--area-weight 0.5 --sight-line-search 2 --furniture-objects bench,counter,desk"},
                {"--area-weight 0.5 --sight-line-search 2 --furniture-objects bench,counter,desk --look-around"}};
  constexpr std::size_t N = sizeof(runs) / sizeof(runs[0]);
  for (std::size_t i = 0; i < N; ++i)
  {
    const std::string json = dir_ + "/run" + std::to_string(i) + ".json";
    const ToolResult r = runTool("evaluate_fusion", common + " " + runs[i].options + " --json-out " + json);
    ASSERT_EQ(r.code, 0) << r.output;
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    runs[i].correct = j.at("correct").get<int>();
    runs[i].visited = j.at("visited_rooms").get<int>();
    runs[i].vacuous = j.at("unvisited_vacuous").get<int>();
    runs[i].unobserved = j.at("unobserved_rooms").get<int>();
    runs[i].false_alarm_only = j.at("unvisited_false_alarm_evidence").get<int>();
  }
  // Measured (of 95): area 78 -> 84, sight line 80 -> 84; the shipped setting 88.4 %; with the camera also reporting
  // desks, benches and counters (furniture objects) 88 (92.6 %); looking around, 82 of the 85 rooms it visits.
  EXPECT_GE(runs[2].correct, runs[0].correct + 4);
  EXPECT_GE(runs[2].correct, runs[1].correct + 3);
  EXPECT_GE(runs[2].correct, 81);  // 85 % of 95
  EXPECT_GE(runs[3].correct, runs[2].correct + 3);
  EXPECT_GE(runs[4].visited, 75);  // fewer rooms in 600 s, each circle takes over 8 s
  EXPECT_GE(100 * runs[4].correct, 95 * runs[4].visited);
  // Rooms never observed keep m_uh = 1: with the line-of-sight lookup no object lands across a wall; without it
  // the snap to the nearest room cell puts 17 there. The only exception allowed is the detector's own error: a
  // false alarm repeated min_sightings times at one place (measured: once, in the look-around run, seed 6).
  for (const std::size_t i : {0u, 2u, 3u, 4u})
  {
    EXPECT_EQ(runs[i].vacuous + runs[i].false_alarm_only, runs[i].unobserved) << runs[i].options;
  }
  EXPECT_EQ(runs[0].false_alarm_only + runs[2].false_alarm_only + runs[3].false_alarm_only, 0);
  EXPECT_LT(runs[1].vacuous + runs[1].false_alarm_only, runs[1].unobserved);
}
