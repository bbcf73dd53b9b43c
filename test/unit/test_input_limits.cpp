// Regression tests of the core fixes made for issue 10 (file robustness and fuzzing findings): the loaders' size
// limits, and inputs found by the fuzz harnesses in fuzz/ that crashed or hit undefined behaviour before the fix.
// Core only (no tools, no ROS), so `make sanitize` runs it with ASan + UBSan as well.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/laser_features.h"
#include "semantic_places/core/place_model.h"
#include "semantic_places/core/scan_sequence.h"

namespace
{
namespace fs = std::filesystem;
using semantic_places::LabelledMap;

std::string freshDir(const std::string& name)
{
  const std::string dir = testing::TempDir() + "input_limits_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void writeText(const std::string& path, const std::string& text)
{
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

std::string readText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A 3-beam scan line; `t` is pasted verbatim so a test can put any number text there.
std::string scanLine(const std::string& t)
{
  return "{\"t\": " + t +
         ", \"angle_min\": 0, \"angle_increment\": 0.1, \"range_min\": 0, \"range_max\": 5, \"ranges\": [1, 2, 3], "
         "\"label\": \"corridor\"}";
}

/// A valid 8 x 6 map with classes 1 and 2 saved in dir; returns the YAML path.
std::string writeMap(const std::string& dir)
{
  cv::Mat states(6, 8, CV_8UC1, cv::Scalar(0));
  cv::Mat labels(6, 8, CV_8UC1, cv::Scalar(1));
  labels(cv::Rect(4, 0, 4, 6)).setTo(2);
  LabelledMap map;
  std::string err;
  EXPECT_TRUE(LabelledMap::create(states, labels, 0.1, 0.0, 0.0, 0.0, {{1, "corridor"}, {2, "office"}}, &map, &err))
      << err;
  EXPECT_TRUE(map.save(dir, &err)) << err;
  return dir + "/map.yaml";
}

// ------------------------------------------------------------------------------------------------------------------
// Scan sequences.

TEST(InputLimits, ScanLineLongerThanTheLimitIsAnErrorAtItsLine)
{
  std::string text = scanLine("1") + "\n" + scanLine("2") + "\n";
  text += std::string(semantic_places::MAX_SCAN_LINE_BYTES + 1, ' ') + "\n";
  std::istringstream in(text);
  semantic_places::ScanSequence seq;
  std::string error;
  EXPECT_FALSE(semantic_places::readScanSequence(in, "big.jsonl", &seq, &error));
  EXPECT_EQ(error.rfind("big.jsonl:3: line longer than 16 MiB", 0), 0u) << error;
  EXPECT_EQ(seq.size(), 0u) << "the sequence is left unchanged";
}

TEST(InputLimits, ScanLineOfExactlyTheLimitAndAMissingFinalNewlineStillRead)
{
  // A blank line of exactly MAX_SCAN_LINE_BYTES spaces is within the limit; the last line has no newline.
  const std::string text =
      scanLine("1") + "\n" + std::string(semantic_places::MAX_SCAN_LINE_BYTES, ' ') + "\n" + scanLine("2");
  std::istringstream in(text);
  semantic_places::ScanSequence seq;
  std::string error;
  ASSERT_TRUE(semantic_places::readScanSequence(in, "edge.jsonl", &seq, &error)) << error;
  ASSERT_EQ(seq.size(), 2u);
  EXPECT_EQ(seq.entries[1].t, 2.0);
}

TEST(InputLimits, NumberTooLargeForADoubleIsAnErrorNotAnException)
{
  // Found by fuzz_scan_sequence: nlohmann::json throws out_of_range (not parse_error) for 1e999; it escaped
  // parseScanEntry and terminated the tool.
  semantic_places::ScanEntry entry;
  std::string error;
  EXPECT_FALSE(semantic_places::parseScanEntry(scanLine("-1.5707E632"), &entry, &error));
  EXPECT_EQ(error.rfind("malformed JSON (", 0), 0u) << error;
  EXPECT_NE(error.find("number overflow"), std::string::npos) << error;
  std::istringstream in(scanLine("0") + "\n" + scanLine("1e999") + "\n");
  semantic_places::ScanSequence seq;
  EXPECT_FALSE(semantic_places::readScanSequence(in, "overflow.jsonl", &seq, &error));
  EXPECT_EQ(error.rfind("overflow.jsonl:2: malformed JSON", 0), 0u) << error;
  // With a Python NaN token elsewhere on the line the retry path is taken, and must not throw either.
  std::string with_nan = scanLine("1e999");
  with_nan.replace(with_nan.find("[1, 2, 3]"), 9, "[1, NaN, 3]");
  EXPECT_FALSE(semantic_places::parseScanEntry(with_nan, &entry, &error));
}

// ------------------------------------------------------------------------------------------------------------------
// Place models.

TEST(InputLimits, ModelLargerThanTheLimitIsRefusedAndTheModelLeftUnchanged)
{
  const std::string dir = freshDir("model");
  const std::string path = dir + "/m.yaml";
  writeText(path, "");
  fs::resize_file(path, semantic_places::MAX_PLACE_MODEL_BYTES + 1);  // sparse: no disk used
  semantic_places::PlaceModel model;
  model.created_by = "untouched";
  std::string error;
  EXPECT_FALSE(semantic_places::loadPlaceModel(path, &model, &error));
  EXPECT_EQ(error,
            path + ": 33554433 bytes, larger than the limit of 32 MiB for a place model (corrupt or not a model)");
  EXPECT_EQ(model.created_by, "untouched");
  EXPECT_FALSE(semantic_places::loadPlaceModel(dir, &model, &error));
  EXPECT_EQ(error, dir + ": not a regular file");
}

// ------------------------------------------------------------------------------------------------------------------
// Labelled maps.

TEST(InputLimits, MapYamlLargerThanTheLimitIsRefused)
{
  const std::string dir = freshDir("map_yaml");
  const std::string yaml = writeMap(dir);
  LabelledMap map;
  std::string error;
  ASSERT_TRUE(LabelledMap::load(yaml, &map, &error)) << error;
  // Padding with a YAML comment keeps the file valid: only its size is wrong.
  writeText(yaml, readText(yaml) + "#" + std::string(LabelledMap::MAX_YAML_BYTES, 'x') + "\n");
  LabelledMap other;
  EXPECT_FALSE(LabelledMap::load(yaml, &other, &error));
  EXPECT_EQ(error.rfind(yaml + ": map YAML is 10", 0), 0u) << error;
  EXPECT_NE(error.find("larger than the limit of 1024 KiB"), std::string::npos) << error;
  EXPECT_TRUE(other.empty());
  EXPECT_FALSE(LabelledMap::load(dir, &other, &error));
  EXPECT_EQ(error, dir + ": map YAML is not a regular file");
}

TEST(InputLimits, ClassNameThatIsNotUtf8IsRefused)
{
  // Found by fuzz_labelled_map: "corrid\x86r" loaded, but YAML writes invalid UTF-8 as U+FFFD, so save() changed the
  // class name. Names must be UTF-8 text; valid multi-byte names still load.
  const std::string dir = freshDir("map_utf8");
  const std::string yaml = writeMap(dir);
  const std::string text = readText(yaml);
  const std::size_t at = text.find("office");
  ASSERT_NE(at, std::string::npos);
  std::string bad = text;
  bad.replace(at, 6,
              "off\x86"
              "ce");
  writeText(yaml, bad);
  LabelledMap map;
  std::string error;
  EXPECT_FALSE(LabelledMap::load(yaml, &map, &error));
  EXPECT_EQ(error, yaml + ": class id 2 has an empty or invalid name");
  for (const char* invalid : {"\xc0\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80", "ab\xe2\x82"})
  {
    std::string t = text;
    t.replace(at, 6, invalid);
    writeText(yaml, t);
    EXPECT_FALSE(LabelledMap::load(yaml, &map, &error)) << "overlong, surrogate, > U+10FFFF or truncated";
  }
  std::string good = text;
  good.replace(at, 6, "b\xc3\xbcro \xe5\x8a\x9e\xe5\x85\xac\xe5\xae\xa4");  // "büro 办公室"
  writeText(yaml, good);
  ASSERT_TRUE(LabelledMap::load(yaml, &map, &error)) << error;
  EXPECT_EQ(map.classNameOf(2), "b\xc3\xbcro \xe5\x8a\x9e\xe5\x85\xac\xe5\xae\xa4");
}

// ------------------------------------------------------------------------------------------------------------------
// Laser features.

TEST(InputLimits, HugeMaxRangeGivesFiniteFeaturesWithoutOverflow)
{
  // Found by fuzz_laser_features: with L_max = 1e23 m the Hough accumulator size was cast to int before its size
  // check (undefined behaviour). Now the oversized accumulator is refused in double arithmetic: no lines, B8 = 0.
  semantic_places::LaserScan scan;
  scan.angle_min = -M_PI;
  scan.angle_increment = 2 * M_PI / 90;
  scan.range_min = 0.0;
  scan.range_max = 1e24;
  scan.ranges.assign(90, 1e22f);
  for (std::size_t i = 0; i < scan.ranges.size(); i += 3)
  {
    scan.ranges[i] = 5e22f;
  }
  semantic_places::ScanPolicy policy;
  policy.max_range = 1e23;
  const semantic_places::LaserFeatureExtractor extractor;
  std::vector<float> f(extractor.size());
  std::string error;
  ASSERT_TRUE(extractor.extract(scan, policy, f.data(), &error)) << error;
  for (std::size_t i = 0; i < f.size(); ++i)
  {
    EXPECT_TRUE(std::isfinite(f[i])) << extractor.names()[i];
  }
  const std::size_t b8 = extractor.indexOf("B8_fraction_beams_on_lines");
  ASSERT_LT(b8, f.size());
  EXPECT_EQ(f[b8], 0.0f);
}

}  // namespace
