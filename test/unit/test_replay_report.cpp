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
