// learn_masses and evaluate_fusion as a user runs them: --help, exit 2 naming the file on bad input, no partial
// output, masses learned from a counts file equal to Eq. 10-13 by hand, and a short evaluation on a generated world.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "semantic_places/core/ds_fusion.h"

namespace
{
struct Result
{
  int code = -1;
  std::string output;  ///< stdout and stderr
};

Result run(const std::string& tool, const std::string& args)
{
  const std::string cmd = std::string(TOOLS_DIR) + "/" + tool + " " + args + " 2>&1";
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

class FusionTools : public ::testing::Test
{
protected:
  void SetUp() override
  {
    char tmpl[] = "/tmp/test_fusion_tools.XXXXXX";
    ASSERT_NE(mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override
  {
    const std::string cmd = "rm -rf '" + dir_ + "'";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  std::string dir_;
};
}  // namespace

TEST_F(FusionTools, HelpExitsZero)
{
  const std::pair<const char*, const char*> tools[] = {{"learn_masses", "--counts"}, {"evaluate_fusion", "--masses"}};
  for (const auto& t : tools)
  {
    const Result r = run(t.first, "--help");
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
  const Result r = run("learn_masses", "--counts " + counts + " --classes toilet,kitchen,office,corridor --out " + out);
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
  Result r = run("learn_masses", "--counts " + dir_ + "/missing.yaml --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;
  const std::string counts = dir_ + "/bad.yaml";
  std::ofstream(counts) << "places: {a: 2}\nseen_in: {x: {a: 5}}\n";
  r = run("learn_masses", "--counts " + counts + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(exists(out));
  r = run("learn_masses", "--out " + out);  // no source
  EXPECT_EQ(r.code, 2);
  r = run("evaluate_fusion", "--seeds 1:1 --masses " + counts);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.yaml"), std::string::npos) << r.output;
}

TEST_F(FusionTools, EvaluatesAShortRunOnAGeneratedWorld)
{
  const std::string masses = dir_ + "/ds_masses.yaml";
  Result r = run("learn_masses", "--seeds 1000:1001 --out " + masses);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string json = dir_ + "/eval.json";
  r = run("evaluate_fusion", "--seeds 1:1 --duration 40 --masses " + masses + " --json --json-out " + json);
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
