#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "semantic_places/core/scan_sequence.h"

namespace sp = semantic_places;
namespace fs = std::filesystem;

namespace
{
std::string dataDir()
{
  const char* env = std::getenv("SEMANTIC_PLACES_DATA");
  return env != nullptr && *env != '\0' ? env : "/work/shared/data";
}

class TempDir
{
public:
  TempDir()
  {
    std::string pattern = (fs::temp_directory_path() / "sp_scan_sequence_XXXXXX").string();
    std::vector<char> buf(pattern.begin(), pattern.end());
    buf.push_back('\0');
    path_ = ::mkdtemp(buf.data());
  }
  ~TempDir()
  {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const
  {
    return (fs::path(path_) / name).string();
  }

private:
  std::string path_;
};

const char* const GOOD_LINE =
    "{\"t\": 32.9068, \"angle_min\": -1.5707963267948966, \"angle_increment\": 0.017453292519943295, "
    "\"range_min\": 0.0, \"range_max\": 80.0, \"ranges\": [1.09, 81.83, 0.5], \"label\": \"corridor\", "
    "\"pose\": [1.0, 2.0, 0.5], \"odom\": null}";

std::string withRanges(const std::string& ranges)
{
  std::string line = GOOD_LINE;
  const std::string from = "[1.09, 81.83, 0.5]";
  line.replace(line.find(from), from.size(), ranges);
  return line;
}

std::string readAll(const std::string& path)
{
  std::ifstream in(path);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}
}  // namespace

TEST(ScanSequence, ParsesOneLine)
{
  sp::ScanEntry e;
  std::string error;
  ASSERT_TRUE(sp::parseScanEntry(GOOD_LINE, &e, &error)) << error;
  EXPECT_DOUBLE_EQ(e.t, 32.9068);
  EXPECT_DOUBLE_EQ(e.scan.angle_min, -1.5707963267948966);
  EXPECT_DOUBLE_EQ(e.scan.angle_increment, 0.017453292519943295);
  EXPECT_DOUBLE_EQ(e.scan.range_max, 80.0);
  ASSERT_EQ(e.scan.size(), 3u);
  EXPECT_EQ(e.scan.ranges[0], 1.09f);
  EXPECT_EQ(e.scan.ranges[1], 81.83f);
  EXPECT_EQ(e.label, "corridor");
  ASSERT_TRUE(e.pose.has_value());
  EXPECT_DOUBLE_EQ((*e.pose)[2], 0.5);
  EXPECT_FALSE(e.odom.has_value());
  // The writer gives back the same line, shortest floats included.
  EXPECT_EQ(sp::formatScanEntry(e), GOOD_LINE);
}

TEST(ScanSequence, NonNumericRangesFollowTheDocumentedRule)
{
  sp::ScanEntry e;
  std::string error;
  ASSERT_TRUE(sp::parseScanEntry(withRanges("[null, \"inf\", \"-Infinity\", \"NaN\", \"+inf\", 3]"), &e, &error))
      << error;
  ASSERT_EQ(e.scan.size(), 6u);
  EXPECT_TRUE(std::isnan(e.scan.ranges[0]));
  EXPECT_EQ(e.scan.ranges[1], std::numeric_limits<float>::infinity());
  EXPECT_EQ(e.scan.ranges[2], -std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(e.scan.ranges[3]));
  EXPECT_EQ(e.scan.ranges[4], std::numeric_limits<float>::infinity());
  EXPECT_EQ(e.scan.ranges[5], 3.0f);
  // Python's json.dumps writes bare NaN / Infinity; they are accepted, but not rewritten inside strings.
  std::string line = withRanges("[NaN, Infinity, -Infinity, 1.5]");
  line.replace(line.find("\"corridor\""), 10, "\"NaN Infinity\"");
  ASSERT_TRUE(sp::parseScanEntry(line, &e, &error)) << error;
  EXPECT_TRUE(std::isnan(e.scan.ranges[0]));
  EXPECT_EQ(e.scan.ranges[1], std::numeric_limits<float>::infinity());
  EXPECT_EQ(e.scan.ranges[2], -std::numeric_limits<float>::infinity());
  EXPECT_EQ(e.label, "NaN Infinity");
  // Written back as strict JSON: null, "inf", "-inf".
  EXPECT_TRUE(contains(sp::formatScanEntry(e), "\"ranges\": [null, \"inf\", \"-inf\", 1.5]"));
}

TEST(ScanSequence, RejectsValuesThatAreNotRanges)
{
  sp::ScanEntry e;
  std::string error;
  EXPECT_FALSE(sp::parseScanEntry(withRanges("[1.0, true]"), &e, &error));
  EXPECT_TRUE(contains(error, "ranges[1] is a boolean")) << error;
  EXPECT_FALSE(sp::parseScanEntry(withRanges("[1.0, 2.0, \"far\"]"), &e, &error));
  EXPECT_TRUE(contains(error, "ranges[2] is a string 'far'")) << error;
  EXPECT_FALSE(sp::parseScanEntry(withRanges("[[1.0]]"), &e, &error));
  EXPECT_TRUE(contains(error, "ranges[0] is an array")) << error;
  EXPECT_FALSE(sp::parseScanEntry(withRanges("{}"), &e, &error));
  EXPECT_TRUE(contains(error, "key 'ranges' must be an array")) << error;
}

TEST(ScanSequence, ReportsMalformedLinesWithFileAndLineNumber)
{
  struct Case
  {
    std::string line;
    std::string expected;
  };
  std::string no_label = GOOD_LINE;
  no_label.replace(no_label.find("\"label\": \"corridor\", "), 21, "");
  std::string short_pose = GOOD_LINE;
  short_pose.replace(short_pose.find("[1.0, 2.0, 0.5]"), 15, "[1.0, 2.0]");
  std::string string_t = GOOD_LINE;
  string_t.replace(string_t.find("32.9068"), 7, "\"now\"");
  std::string numeric_label = GOOD_LINE;
  numeric_label.replace(numeric_label.find("\"corridor\""), 10, "7");
  const std::vector<Case> cases = {
      {"{\"t\": 1.0, ", "malformed JSON"},
      {"[1, 2, 3]", "expected a JSON object"},
      {no_label, "missing key 'label'"},
      {short_pose, "key 'pose' must be null or [x, y, theta]"},
      {string_t, "key 't' must be a number (it is a string)"},
      {numeric_label, "key 'label' must be a non-empty string"},
  };
  TempDir dir;
  for (const Case& c : cases)
  {
    // Lines 1 and 3 are good, line 2 is blank (skipped but counted), line 4 is the broken one.
    std::ofstream(dir.file("s.jsonl")) << GOOD_LINE << "\n\n"
                                       << GOOD_LINE << "\n"
                                       << c.line << "\n"
                                       << GOOD_LINE << "\n";
    sp::ScanSequence seq;
    std::string error;
    EXPECT_FALSE(sp::readScanSequence(dir.file("s.jsonl"), &seq, &error));
    EXPECT_TRUE(contains(error, dir.file("s.jsonl") + ":4: " + c.expected)) << error;
    EXPECT_EQ(seq.size(), 0u);
  }
  sp::ScanSequence seq;
  std::string error;
  EXPECT_FALSE(sp::readScanSequence(dir.file("absent.jsonl"), &seq, &error));
  EXPECT_TRUE(contains(error, "absent.jsonl: cannot open")) << error;
}

TEST(ScanSequence, RoundTripsThroughAFile)
{
  sp::ScanSequence seq;
  for (int i = 0; i < 3; ++i)
  {
    sp::ScanEntry e;
    e.t = 1137772793.0948527 + i;
    e.scan.angle_min = -2.0862138;
    e.scan.angle_increment = 0.0061359233;
    e.scan.range_min = 0.02;
    e.scan.range_max = 5.6;
    e.scan.ranges = {3.002f,
                     0.0f,
                     0.006f,
                     5.08f,
                     std::numeric_limits<float>::infinity(),
                     std::numeric_limits<float>::quiet_NaN(),
                     1e-5f,
                     12345.678f};
    e.label = i == 1 ? "unlabelled" : "doorway";
    if (i != 0)
    {
      e.pose = sp::PoseArray{0.1 * i, -2.5, 3.1};
    }
    if (i == 2)
    {
      e.odom = sp::PoseArray{0.003, 1.3e-05, 0.010647};
    }
    seq.entries.push_back(e);
  }
  TempDir dir;
  std::string error;
  ASSERT_TRUE(sp::writeScanSequence(dir.file("out.scans.jsonl"), seq, &error)) << error;
  sp::ScanSequence back;
  ASSERT_TRUE(sp::readScanSequence(dir.file("out.scans.jsonl"), &back, &error)) << error;
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
  {
    const sp::ScanEntry& a = seq.entries[i];
    const sp::ScanEntry& b = back.entries[i];
    EXPECT_EQ(a.t, b.t);
    EXPECT_EQ(a.scan.angle_min, b.scan.angle_min);
    EXPECT_EQ(a.scan.angle_increment, b.scan.angle_increment);
    EXPECT_EQ(a.scan.range_min, b.scan.range_min);
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.pose, b.pose);
    EXPECT_EQ(a.odom, b.odom);
    ASSERT_EQ(a.scan.size(), b.scan.size());
    for (std::size_t k = 0; k < a.scan.size(); ++k)
    {
      if (std::isnan(a.scan.ranges[k]))
      {
        EXPECT_TRUE(std::isnan(b.scan.ranges[k]));
      }
      else
      {
        EXPECT_EQ(a.scan.ranges[k], b.scan.ranges[k]) << k;
      }
    }
  }
  const std::string text = readAll(dir.file("out.scans.jsonl"));
  EXPECT_TRUE(contains(text, "\"ranges\": [3.002, 0.0, 0.006, 5.08, \"inf\", null, 1e-05, 12345.678]")) << text;
  EXPECT_TRUE(contains(text, "\"odom\": [0.003, 1.3e-05, 0.010647]")) << text;
  EXPECT_TRUE(contains(text, "\"t\": 1137772793.0948527")) << text;
  EXPECT_EQ(back.labelCounts().at("doorway"), 2u);
}

TEST(ScanSequence, WritesAtomically)
{
  TempDir dir;
  sp::ScanSequence seq;
  sp::ScanEntry e;
  std::string error;
  ASSERT_TRUE(sp::parseScanEntry(GOOD_LINE, &e, &error)) << error;
  seq.entries.push_back(e);
  const std::string path = dir.file("a.scans.jsonl");
  std::ofstream(path) << "old contents\n";
  ASSERT_TRUE(sp::writeScanSequence(path, seq, &error)) << error;
  EXPECT_EQ(readAll(path), std::string(GOOD_LINE) + "\n");
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(path).parent_path()))
  {
    ++files;
    EXPECT_EQ(entry.path().filename().string(), "a.scans.jsonl");
  }
  EXPECT_EQ(files, 1u);
  // A folder that does not exist: an error naming the target, and nothing written.
  const std::string bad = dir.file("no/such/folder/b.scans.jsonl");
  EXPECT_FALSE(sp::writeScanSequence(bad, seq, &error));
  EXPECT_TRUE(contains(error, bad + ": cannot create a temporary file")) << error;
  EXPECT_FALSE(fs::exists(bad));
}

TEST(ScanSequence, ReadsTheRealIntelSequence)
{
  const std::string path = dataDir() + "/scans/intel.scans.jsonl";
  if (!fs::exists(path))
  {
    GTEST_SKIP() << "shared data not found: " << path << " (set SEMANTIC_PLACES_DATA)";
  }
  sp::ScanSequence seq;
  std::string error;
  ASSERT_TRUE(sp::readScanSequence(path, &seq, &error)) << error;
  ASSERT_EQ(seq.size(), 910u);
  const auto labels = seq.labelCounts();
  EXPECT_EQ(labels.at("corridor"), 572u);
  EXPECT_EQ(labels.at("room"), 228u);
  EXPECT_EQ(labels.at("doorway"), 26u);
  EXPECT_EQ(labels.at("unlabelled"), 84u);
  std::size_t no_return = 0;
  float largest_return = 0.0f;
  for (const sp::ScanEntry& e : seq.entries)
  {
    ASSERT_EQ(e.scan.size(), 180u);
    ASSERT_TRUE(e.pose.has_value());
    ASSERT_FALSE(e.odom.has_value());
    EXPECT_DOUBLE_EQ(e.scan.range_max, 80.0);
    for (const float r : e.scan.ranges)
    {
      no_return += r == 81.83f ? 1 : 0;
      largest_return = r < 80.0f ? std::max(largest_return, r) : largest_return;
    }
  }
  // README: 4172 no-return beams recorded as 81.83; the largest real return is 25.38 m.
  EXPECT_EQ(no_return, 4172u);
  EXPECT_EQ(largest_return, 25.38f);
  EXPECT_DOUBLE_EQ(seq.entries[0].t, 32.9068);
  EXPECT_DOUBLE_EQ(seq.entries[0].scan.angle_min, -1.5707963267948966);
}

TEST(ScanSequence, RewritesEveryRealSequenceByteForByte)
{
  const std::vector<std::string> names = {"intel", "mrpt_localization_demo", "mrpt_sena_telecom", "scan_tools_demo"};
  const std::string dir = dataDir() + "/scans/";
  if (!fs::exists(dir + "intel.scans.jsonl"))
  {
    GTEST_SKIP() << "shared data not found under " << dir << " (set SEMANTIC_PLACES_DATA)";
  }
  const std::vector<std::size_t> sizes = {910, 37, 224, 360};
  const std::vector<std::size_t> beams = {180, 361, 361, 681};
  for (std::size_t k = 0; k < names.size(); ++k)
  {
    const std::string path = dir + names[k] + ".scans.jsonl";
    sp::ScanSequence seq;
    std::string error;
    ASSERT_TRUE(sp::readScanSequence(path, &seq, &error)) << error;
    ASSERT_EQ(seq.size(), sizes[k]) << names[k];
    EXPECT_EQ(seq.entries[0].scan.size(), beams[k]) << names[k];
    std::ifstream in(path);
    std::string line;
    std::size_t i = 0;
    while (std::getline(in, line))
    {
      ASSERT_EQ(sp::formatScanEntry(seq.entries[i]), line) << names[k] << " line " << i + 1;
      ++i;
    }
  }
  // CCNY: 12699 beams of exactly 0.0 (Hokuyo error codes, kept as recorded); MRPT: odometry, no pose.
  sp::ScanSequence ccny;
  std::string error;
  ASSERT_TRUE(sp::readScanSequence(dir + "scan_tools_demo.scans.jsonl", &ccny, &error)) << error;
  std::size_t zeros = 0;
  for (const auto& e : ccny.entries)
  {
    for (const float r : e.scan.ranges)
    {
      zeros += r == 0.0f ? 1 : 0;
    }
  }
  EXPECT_EQ(zeros, 12699u);
  sp::ScanSequence mrpt;
  ASSERT_TRUE(sp::readScanSequence(dir + "mrpt_localization_demo.scans.jsonl", &mrpt, &error)) << error;
  EXPECT_FALSE(mrpt.entries[5].pose.has_value());
  EXPECT_TRUE(mrpt.entries[5].odom.has_value());
}
