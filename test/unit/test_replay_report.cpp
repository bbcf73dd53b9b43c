// replay_report as a user runs it: --help, exit code 2 naming the file on a missing bag, a full report on the
// package's simulated bag (test/data/sim_run.bag with its map), and a report per real bag of
// $SEMANTIC_PLACES_DATA/scans (skipped when the data is absent).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace
{
struct Result
{
  int code = -1;
  std::string output;  ///< stdout and stderr
};

Result run(const std::string& args)
{
  const std::string cmd = std::string(TOOLS_DIR) + "/replay_report " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p)
  {
    return r;
  }
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0)
  {
    r.output.append(buf.data(), n);
  }
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

bool exists(const std::string& p)
{
  return access(p.c_str(), F_OK) == 0;
}

/// A fresh folder name per test (several engineers run the suite on one machine); the tool creates it.
std::string tempDir(const std::string& name)
{
  return testing::TempDir() + "replay_" + std::to_string(getpid()) + "_" + name;
}

nlohmann::json readJson(const std::string& path)
{
  std::ifstream in(path);
  return nlohmann::json::parse(in, nullptr, false);
}
}  // namespace

TEST(ReplayReport, HelpExitsZeroAndNamesTheOptions)
{
  const Result r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("--bag"), std::string::npos);
  EXPECT_NE(r.output.find("--map"), std::string::npos);
  EXPECT_NE(r.output.find("--out"), std::string::npos);
}

TEST(ReplayReport, MissingBagExitsTwoNamingTheFileAndWritesNothing)
{
  const std::string out = tempDir("missing");
  const Result r = run("--bag /nonexistent/no.bag --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/no.bag"), std::string::npos) << r.output;
  EXPECT_FALSE(exists(out + "/report.json"));
}

TEST(ReplayReport, MissingMapExitsTwoNamingTheFile)
{
  const Result r = run(std::string("--bag ") + PACKAGE_DIR +
                       "/test/data/sim_run.bag --map /nonexistent/map.yaml --out " + tempDir("nomap"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/map.yaml"), std::string::npos) << r.output;
}

TEST(ReplayReport, SimulatedBagGivesTheFullReport)
{
  const std::string out = tempDir("sim");
  const Result r = run(std::string("--bag ") + PACKAGE_DIR + "/test/data/sim_run.bag --map " + PACKAGE_DIR +
                       "/test/data/sim_world/map.yaml --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"timeline.png", "path.png", "semantic_map.png", "report.json", "report.md"})
  {
    EXPECT_TRUE(exists(out + "/" + f)) << f;
  }
  const nlohmann::json j = readJson(out + "/report.json");
  ASSERT_TRUE(j.is_object());
  // simulate_run's test bag: 60 s of a 360 deg laser at 10 Hz, odometry and ground truth at every scan.
  EXPECT_EQ(j["scans"].get<int>(), 600);
  EXPECT_EQ(j["scans_with_odometry"].get<int>(), 600);
  EXPECT_EQ(j["scans_with_truth"].get<int>(), 600);
  EXPECT_NEAR(j["scan_rate_hz"].get<double>(), 10.0, 0.1);
  EXPECT_NEAR(j["duration_s"].get<double>(), 59.9, 0.1);
  EXPECT_NE(j["model"].get<std::string>().find("laser_360.yaml"), std::string::npos);
  EXPECT_TRUE(j["hmm"].get<bool>());
  int total = 0;
  for (const auto& [name, n] : j["counts_filtered"].items())
  {
    total += n.get<int>();
  }
  EXPECT_EQ(total, 600);
  // Measured 0.82 raw / 0.83 filtered; a broken classifier or filter falls far below.
  EXPECT_GT(j["accuracy_raw"].get<double>(), 0.7);
  EXPECT_GT(j["accuracy_filtered"].get<double>(), 0.7);
  // The robot visits a few rooms of the map; each visited room gets a label.
  int visited = 0;
  for (const auto& room : j["rooms"])
  {
    visited += room["scans"].get<int>() > 0 ? 1 : 0;
  }
  EXPECT_GE(visited, 2);
  // The localizer (global start, semantic_laser): on the simulated 360 deg scans in their own map it converges at
  // the first update and tracks within centimetres (measured: median 0.008 m, final 0.005 m).
  const nlohmann::json& loc = j["localization"];
  ASSERT_TRUE(loc.is_object()) << r.output;
  EXPECT_EQ(loc["start"].get<std::string>(), "global");
  EXPECT_GT(loc["updates"].get<int>(), 50);
  EXPECT_TRUE(loc["converged_at_end"].get<bool>());
  EXPECT_EQ(loc["ground_truth"].get<std::string>(), "/ground_truth/pose");
  EXPECT_LT(loc["final_error_xy"].get<double>(), 0.3);
  EXPECT_LT(loc["median_error_xy"].get<double>(), 0.3);
  EXPECT_FALSE(loc["settled_below_0_5m_s"].is_null());
  ASSERT_EQ(loc["per_update"].size(), loc["updates"].get<std::size_t>());
  EXPECT_TRUE(loc["per_update"][0].contains("error_xy"));
  // The semantic map: the fusion engine decided some rooms from the place output and the simulated detections.
  const nlohmann::json& fusion = j["fusion"];
  ASSERT_TRUE(fusion.is_object());
  EXPECT_EQ(fusion["place_observations"].get<int>(), 600);
  EXPECT_GT(fusion["detections_used"].get<int>(), 0);
  EXPECT_GT(fusion["object_instances"].get<int>(), 0);
  int decided = 0;
  for (const auto& room : j["rooms"])
  {
    decided += room["label"].get<std::string>() != "unknown" ? 1 : 0;
  }
  EXPECT_GE(decided, 2);
  // In the classifier's classes (default --fusion-classes model): corridor and room; measured 5 of 7 decided rooms
  // agree with the map's labels.
  EXPECT_EQ(fusion["classes"], nlohmann::json({"corridor", "room"}));
  EXPECT_GE(fusion["rooms_correct"].get<int>(), 3);
}

TEST(ReplayReport, LocalizationIsOptionalAndItsOptionsAreChecked)
{
  const std::string bag = std::string(PACKAGE_DIR) + "/test/data/sim_run.bag";
  const std::string map = std::string(PACKAGE_DIR) + "/test/data/sim_world/map.yaml";
  const std::string out = tempDir("noloc");
  Result r = run("--bag " + bag + " --map " + map + " --no-localization --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = readJson(out + "/report.json");
  EXPECT_TRUE(j["localization"].is_null());
  EXPECT_EQ(j["fusion"]["room_poses"].get<std::string>(), "odometry on the map");
  EXPECT_TRUE(exists(out + "/semantic_map.png"));
  r = run("--bag " + bag + " --map " + map + " --initial-pose 1,2 --out " + tempDir("badpose"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--initial-pose"), std::string::npos) << r.output;
  r = run("--bag " + bag + " --map " + map + " --loc-mode magic --out " + tempDir("badmode"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("magic"), std::string::npos) << r.output;
  r = run("--bag " + bag + " --map " + map + " --truth-from-odom --out " + tempDir("badtruth"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--map-odom"), std::string::npos) << r.output;
}

TEST(ReplayReport, TrackingFromAnInitialPoseStaysOnTheTruth)
{
  // The first ground-truth pose of the shipped bag, as a user would give it from rviz's 2D Pose Estimate.
  const std::string out = tempDir("tracking");
  const Result r = run(std::string("--bag ") + PACKAGE_DIR + "/test/data/sim_run.bag --map " + PACKAGE_DIR +
                       "/test/data/sim_world/map.yaml --loc-mode semantic --particles 1000 --initial-pose " +
                       "9.075,5.375,0.745 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = readJson(out + "/report.json");
  const nlohmann::json& loc = j["localization"];
  ASSERT_TRUE(loc.is_object());
  EXPECT_EQ(loc["mode"].get<std::string>(), "semantic");
  EXPECT_NE(loc["start"].get<std::string>().find("initial pose"), std::string::npos);
  EXPECT_LT(loc["median_error_xy"].get<double>(), 1.0);
}

TEST(ReplayReport, RealBagsGiveAReportEach)
{
  const char* data = std::getenv("SEMANTIC_PLACES_DATA");
  if (data == nullptr || !exists(std::string(data) + "/scans"))
  {
    GTEST_SKIP() << "SEMANTIC_PLACES_DATA is not set or has no scans/ folder: the real bags are not available";
  }
  struct Bag
  {
    const char* name;
    bool odometry;
    const char* model;
  };
  const Bag bags[] = {{"intel", true, "laser_180.yaml"},
                      {"mrpt_localization_demo", true, "laser_180.yaml"},
                      {"scan_tools_demo", false, "laser_360.yaml"},  // 239 deg, no odom -> base_link on /tf
                      {"mrpt_sena_telecom", true, "laser_180.yaml"}};
  for (const Bag& b : bags)
  {
    const std::string bag = std::string(data) + "/scans/" + b.name + ".bag";
    if (!exists(bag))
    {
      ADD_FAILURE() << bag << " is missing from SEMANTIC_PLACES_DATA";
      continue;
    }
    const std::string out = tempDir(b.name);
    const Result r = run("--bag " + bag + " --out " + out);
    ASSERT_EQ(r.code, 0) << b.name << ": " << r.output;
    const nlohmann::json j = readJson(out + "/report.json");
    ASSERT_TRUE(j.is_object()) << b.name;
    EXPECT_GT(j["scans"].get<int>(), 0) << b.name;
    EXPECT_TRUE(j["accuracy_raw"].is_null()) << b.name << ": the real bags have no ground truth";
    EXPECT_NE(j["model"].get<std::string>().find(b.model), std::string::npos) << b.name;
    EXPECT_TRUE(exists(out + "/timeline.png")) << b.name;
    EXPECT_EQ(exists(out + "/path.png"), b.odometry) << b.name;
    EXPECT_EQ(j["scans_with_odometry"].get<int>() > 0, b.odometry) << b.name;
    if (!b.odometry)
    {
      EXPECT_NE(j["path_note"].get<std::string>().find("no path"), std::string::npos) << b.name;
    }
  }
}
