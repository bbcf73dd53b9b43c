// The vision tools as a user runs them: --help, exit code 2 with the bad file named, no partial output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "tool_test_support.h"

namespace
{
using semantic_places::test::runTool;
using semantic_places::test::ToolResult;

TEST(VisionTools, PrintHelp)
{
  for (const char* tool : {"vision_experiment", "make_image_bag", "bench_vision"})
  {
    const ToolResult r = runTool(tool, "--help");
    EXPECT_EQ(r.code, 0) << tool << ": " << r.output;
    EXPECT_NE(r.output.find(tool), std::string::npos) << r.output;
  }
}

TEST(VisionTools, VisionExperimentNamesAMissingWorld)
{
  const ToolResult r = runTool("vision_experiment", "--worlds /nonexistent/w1 --test-worlds /nonexistent/w2");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/w1"), std::string::npos) << r.output;
  EXPECT_EQ(runTool("vision_experiment", "--worlds a --test-worlds b --weak stump").code, 2);
}

TEST(VisionTools, MakeImageBagNamesABadInputAndWritesNothing)
{
  const std::string dir = testing::TempDir() + "vision_tools";
  std::filesystem::create_directories(dir);
  const std::string junk = dir + "/not_an_image.jpg";
  std::ofstream(junk) << "hello";
  const std::string out = dir + "/out.bag";
  std::filesystem::remove(out);
  ToolResult r = runTool("make_image_bag", "--input " + junk + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(junk), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  r = runTool("make_image_bag", "--input /nonexistent/v.avi --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("/nonexistent/v.avi"), std::string::npos) << r.output;
  const std::string messi = "/usr/share/doc/opencv-doc/examples/data/messi5.jpg";
  if (!std::ifstream(messi).good())
  {
    GTEST_SKIP() << messi << " missing (Debian package opencv-doc)";
  }
  r = runTool("make_image_bag", "--input " + messi + " " + messi + " --width 274 --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("wrote 2 frames (274 x 171)"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out));
  std::size_t leftovers = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
  {
    leftovers += e.path().string().find(".tmp.") != std::string::npos ? 1 : 0;
  }
  EXPECT_EQ(leftovers, 0u);
}

}  // namespace
