// localization_experiment and bench_localization as a user meets them: --help, exit code 2 naming the file on bad
// input, no partial output, and a small end-to-end run on a generated ambiguous world and its simulated run.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tool_test_support.h"

namespace
{
using semantic_places::test::fileExists;
using semantic_places::test::runCommand;
using semantic_places::test::runTool;
using semantic_places::test::ToolResult;

/// A generated ambiguous world and a 40 s simulated run in it (once for the whole file).
struct Fixture
{
  std::string dir;
  std::string world;
  std::string bag;
  bool ok = false;
  std::string log;
  Fixture()
  {
    dir = semantic_places::test::makeTempDir("test_localization_tools_");
    world = dir + "/world";
    bag = dir + "/run.bag";
    const ToolResult g =
        runTool("generate_world", "--config " + std::string(PACKAGE_DIR) +
                                      "/config/ambiguous_worlds.yaml --style ambiguous_corridor --seed 3 "
                                      "--out " +
                                      world);
    const ToolResult s = runTool("simulate_run", "--world " + world + " --out " + bag + " --duration 40 --seed 3");
    ok = !dir.empty() && g.code == 0 && s.code == 0;
    log = g.output + s.output;
  }
  ~Fixture()
  {
    semantic_places::test::removeTree(dir);
  }
};

const Fixture& fixture()
{
  static Fixture f;
  return f;
}
}  // namespace

TEST(LocalizationExperimentTool, HelpExitsZero)
{
  const ToolResult r = runTool("localization_experiment", "--help");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("--particles"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--mode"), std::string::npos) << r.output;
}

TEST(LocalizationExperimentTool, MissingMapIsBadInputNamingTheFile)
{
  const ToolResult r = runTool("localization_experiment", "--map /nonexistent/map.yaml --scans /nonexistent/s.jsonl");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/map.yaml"), std::string::npos) << r.output;
}

TEST(LocalizationExperimentTool, BagWithoutSideCarIsBadInputNamingTheSideCar)
{
  const Fixture& f = fixture();
  ASSERT_TRUE(f.ok) << f.log;
  const std::string lonely = f.dir + "/lonely.bag";
  runCommand("cp " + f.bag + " " + lonely);
  const ToolResult r = runTool("localization_experiment", "--world " + f.world + " --bag " + lonely);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("lonely.scans.jsonl"), std::string::npos) << r.output;
}

TEST(LocalizationExperimentTool, UnknownModeAndScansWithoutPosesAreBadInput)
{
  const Fixture& f = fixture();
  ASSERT_TRUE(f.ok) << f.log;
  ToolResult r = runTool("localization_experiment", "--world " + f.world + " --bag " + f.bag + " --mode amcl");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("amcl"), std::string::npos) << r.output;
  // The same scans without their true poses: no ground truth, no experiment; no partial --json-out either.
  const std::string no_pose = f.dir + "/no_pose.scans.jsonl";
  runCommand("sed 's/\"pose\": \\[[^]]*\\]/\"pose\": null/' " + f.dir + "/run.scans.jsonl > " + no_pose);
  const std::string out = f.dir + "/out.json";
  r = runTool("localization_experiment", "--world " + f.world + " --scans " + no_pose + " --json-out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no_pose.scans.jsonl"), std::string::npos) << r.output;
  EXPECT_FALSE(fileExists(out));
}

TEST(LocalizationExperimentTool, SmallRunReportsEveryMode)
{
  const Fixture& f = fixture();
  ASSERT_TRUE(f.ok) << f.log;
  const std::string out = f.dir + "/result.json";
  const ToolResult r =
      runTool("localization_experiment", "--world " + f.world + " --bag " + f.bag +
                                             " --mode semantic_laser,odometry --particles 2000 --runs 2 "
                                             "--json --json-out " +
                                             out);
  ASSERT_EQ(r.code, 0) << r.output;
  nlohmann::json j;
  std::ifstream in(out);
  ASSERT_NO_THROW(j = nlohmann::json::parse(in));
  EXPECT_EQ(j["runs"].get<int>(), 2);
  EXPECT_EQ(j["particles"].get<int>(), 2000);
  ASSERT_TRUE(j["modes"].contains("semantic_laser"));
  ASSERT_TRUE(j["modes"].contains("odometry"));
  for (const char* m : {"semantic_laser", "odometry"})
  {
    const auto& mode = j["modes"][m];
    EXPECT_GE(mode["success_rate"].get<double>(), 0.0);
    EXPECT_LE(mode["success_rate"].get<double>(), 1.0);
    EXPECT_EQ(mode["runs"].size(), 2u);
    EXPECT_GT(mode["runs"][0]["updates"].get<int>(), 10);
    EXPECT_GT(mode["update_time_ms"]["median"].get<double>(), 0.0);
    // Over all runs, a failed run counting as infinite: the successful runs' median when every run succeeded,
    // null when the median run failed.
    ASSERT_TRUE(mode.contains("distance_to_convergence_all_runs")) << mode.dump();
    const double rate = mode["success_rate"].get<double>();
    const auto& all = mode["distance_to_convergence_all_runs"]["median"];
    if (rate == 1.0)
    {
      EXPECT_DOUBLE_EQ(all.get<double>(), mode["distance_to_convergence"]["median"].get<double>());
    }
    else if (rate < 0.5)
    {
      EXPECT_TRUE(all.is_null()) << mode.dump();
    }
  }
  EXPECT_GT(j["path_length"].get<double>(), 5.0);
}

TEST(LocalizationExperimentTool, GlobalLocalizationOnTheShippedBagWithTheGlobalSettings)
{
  // The rostests' building and bag (test/data), the place labels of the shipped classifier, the settings of
  // config/localization_global.yaml as flags, 40,000 particles: deterministic per seed. Measured 9 of 10 runs right
  // (10,000 particles: 6 of 10; the defaults: 4 of 10 - the building has look-alike wings the three classes do not
  // tell apart). localization_global.test checks the nodelet's side of the same (service, collapse of the cloud).
  const std::string data = std::string(PACKAGE_DIR) + "/test/data";
  const std::string out = semantic_places::test::makeTempDir("test_localization_global_") + "/result.json";
  const ToolResult r = runTool(
      "localization_experiment",
      "--map " + data + "/sim_world/map.yaml --scans " + data +
          "/sim_run.scans.jsonl --mode semantic_laser --runs 10 "
          "--particles 40000 --labels classifier --model " +
          std::string(PACKAGE_DIR) +
          "/models/laser_360.yaml "
          "--estimate cluster --laser-sigma 0.5 --laser-max-corr 1.0 --laser-decimation 20 --alpha 0.5 --laser-alpha "
          "0.2 "
          "--recovery semantic --recovery-alpha-slow 0.05 --recovery-alpha-fast 0.5 --recovery-max-fraction 0.1 "
          "--json-out " +
          out);
  ASSERT_EQ(r.code, 0) << r.output;
  nlohmann::json j;
  std::ifstream in(out);
  ASSERT_NO_THROW(j = nlohmann::json::parse(in));
  const auto& mode = j["modes"]["semantic_laser"];
  RecordProperty("success_rate", std::to_string(mode["success_rate"].get<double>()));
  EXPECT_GE(mode["success_rate"].get<double>(), 0.8) << mode.dump();
}

TEST(BenchLocalizationTool, HelpAndBadArguments)
{
  ToolResult r = runTool("bench_localization", "--help");
  EXPECT_EQ(r.code, 0) << r.output;
  r = runTool("bench_localization", "--particles 0");
  EXPECT_EQ(r.code, 2) << r.output;
  r = runTool("bench_localization", "--frobnicate 3");
  EXPECT_EQ(r.code, 2) << r.output;
}
