// Corrupt, truncated, wrong-version and absurdly large input files (issue 10, "Files"): every tool exits with code 2,
// names the file and writes no output. The core loaders' limits behind this are tested in test_input_limits.cpp.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "semantic_places/core/labelled_map.h"
#include "tool_test_support.h"

namespace
{
namespace fs = std::filesystem;
using semantic_places::LabelledMap;

using Result = semantic_places::test::ToolResult;

Result run(const std::string& tool, const std::string& args)
{
  return semantic_places::test::runTool(tool, args);
}

std::string readText(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const std::string& path, const std::string& text)
{
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

/// A sparse file of `bytes` NUL bytes: absurdly large on paper, instant to create, no disk used.
void writeSparse(const std::string& path, std::uintmax_t bytes)
{
  writeText(path, "");
  fs::resize_file(path, bytes);
}

/// A fresh folder under the test temp dir.
std::string freshDir(const std::string& name)
{
  const std::string dir = testing::TempDir() + "file_robustness_" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

/// A valid 40 x 30 labelled map (corridor below, office above) saved in dir; returns the YAML path.
std::string writeMap(const std::string& dir)
{
  using semantic_places::CellState;
  cv::Mat states(30, 40, CV_8UC1, cv::Scalar(static_cast<int>(CellState::OCCUPIED)));
  cv::Mat labels(30, 40, CV_8UC1, cv::Scalar(0));
  states(cv::Rect(1, 16, 38, 13)).setTo(static_cast<int>(CellState::FREE));
  labels(cv::Rect(1, 16, 38, 13)).setTo(1);
  states(cv::Rect(1, 1, 38, 14)).setTo(static_cast<int>(CellState::FREE));
  labels(cv::Rect(1, 1, 38, 14)).setTo(2);
  LabelledMap map;
  std::string err;
  EXPECT_TRUE(LabelledMap::create(states, labels, 0.1, 0.0, 0.0, 0.0, {{1, "corridor"}, {2, "office"}}, &map, &err))
      << err;
  EXPECT_TRUE(map.save(dir, &err)) << err;
  return dir + "/map.yaml";
}

const std::string MODEL = std::string(PACKAGE_DIR) + "/models/laser_360.yaml";
const std::string SCANS = std::string(PACKAGE_DIR) + "/test/data/sim_run.scans.jsonl";

/// The first n lines of the shipped scan sequence.
std::string scanLines(std::size_t n)
{
  std::istringstream in(readText(SCANS));
  std::string line;
  std::string out;
  for (std::size_t i = 0; i < n && std::getline(in, line); ++i)
  {
    out += line + "\n";
  }
  return out;
}

/// Expects exit code 2, the file named in the output and none of the outputs written.
void expectRefused(const Result& r, const std::string& file, const std::vector<std::string>& outputs)
{
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find(file), std::string::npos) << "the message does not name " << file << ":\n" << r.output;
  for (const std::string& o : outputs)
  {
    EXPECT_FALSE(fs::exists(o)) << o << " was written";
  }
}

// ------------------------------------------------------------------------------------------------------------------
// Models: evaluate --model BAD --scans good --json-out J --predictions-out P.

class BadModel : public testing::Test
{
protected:
  void check(const std::string& name, const std::string& contents)
  {
    const std::string dir = freshDir("model_" + name);
    const std::string model = dir + "/model.yaml";
    writeText(model, contents);
    refuse(model, dir);
  }
  void refuse(const std::string& model, const std::string& dir)
  {
    const std::string json = dir + "/out.json";
    const std::string pred = dir + "/pred.jsonl";
    expectRefused(run("evaluate", "--model " + model + " --scans " + SCANS + " --json --json-out " + json +
                                      " --predictions-out " + pred),
                  model, {json, pred});
  }
};

TEST_F(BadModel, TruncatedModelIsRefused)
{
  const std::string text = readText(MODEL);
  ASSERT_GT(text.size(), 1000u);
  check("truncated", text.substr(0, text.size() / 2));
}

TEST_F(BadModel, WrongFormatVersionIsRefused)
{
  std::string text = readText(MODEL);
  const std::size_t at = text.find("format_version: 1");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "format_version: 99");
  check("version", text);
}

TEST_F(BadModel, WrongFormatIsRefused)
{
  std::string text = readText(MODEL);
  const std::size_t at = text.find("semantic_places/place_model");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 27, "semantic_places/labelled_map");
  check("format", text);
}

TEST_F(BadModel, BinaryGarbageIsRefused)
{
  std::string bytes(4096, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i)
  {
    bytes[i] = static_cast<char>((i * 2654435761u) >> 13);
  }
  check("binary", bytes);
}

TEST_F(BadModel, EmptyFileAndFolderAreRefused)
{
  check("empty", "");
  const std::string dir = freshDir("model_folder");
  fs::create_directories(dir + "/model.yaml");
  refuse(dir + "/model.yaml", dir);
}

TEST_F(BadModel, AbsurdlyLargeModelIsRefusedWithoutReadingIt)
{
  const std::string dir = freshDir("model_huge");
  const std::string model = dir + "/model.yaml";
  writeSparse(model, std::uintmax_t{4} << 30);  // 4 GiB
  refuse(model, dir);
  EXPECT_NE(run("evaluate", "--model " + model + " --scans " + SCANS).output.find("larger than the limit"),
            std::string::npos);
}

// ------------------------------------------------------------------------------------------------------------------
// Labelled maps: train --maps BAD --out O (and a model would be written only after a successful load).

class BadMap : public testing::Test
{
protected:
  void SetUp() override
  {
    dir_ = freshDir(testing::UnitTest::GetInstance()->current_test_info()->name());
    yaml_ = writeMap(dir_);
  }
  /// Runs train on the map and expects a refusal naming `file`.
  void refuse(const std::string& file)
  {
    const std::string out = dir_ + "/model.yaml";
    expectRefused(run("train", "--maps " + yaml_ + " --out " + out + " --samples 50 --beams 30 --rounds 2"), file,
                  {out});
  }
  std::string dir_;
  std::string yaml_;
};

TEST_F(BadMap, TheValidMapTrains)
{
  // The fixture's map is fine: the refusals below come from the damage, not from the map.
  const std::string out = dir_ + "/ok.yaml";
  const Result r =
      run("train", "--maps " + yaml_ + " --out " + out + " --samples 60 --beams 30 --rounds 2 --threads 1");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out));
}

TEST_F(BadMap, TruncatedYamlIsRefused)
{
  const std::string text = readText(yaml_);
  writeText(yaml_, text.substr(0, text.find("labels:") + 12));
  refuse(yaml_);
}

TEST_F(BadMap, YamlThatIsNotAMappingIsRefused)
{
  writeText(yaml_, "- just\n- a list\n");
  refuse(yaml_);
}

TEST_F(BadMap, TruncatedImageIsRefused)
{
  const std::string png = dir_ + "/map.png";
  const std::string bytes = readText(png);
  writeText(png, bytes.substr(0, bytes.size() / 2));
  refuse(png);
}

TEST_F(BadMap, ImageThatIsTextIsRefused)
{
  writeText(dir_ + "/map.png", "this is not an image\n");
  refuse(dir_ + "/map.png");
}

TEST_F(BadMap, MissingLabelImageIsRefused)
{
  fs::remove(dir_ + "/labels.png");
  refuse(dir_ + "/labels.png");
}

TEST_F(BadMap, PngDeclaringAMillionByAMillionPixelsIsRefusedBeforeDecoding)
{
  // Patch the IHDR width and height of the real map.png to 10^6 x 10^6 (a 10^12-pixel image).
  const std::string png = dir_ + "/map.png";
  std::string bytes = readText(png);
  ASSERT_GT(bytes.size(), 24u);
  ASSERT_EQ(bytes.substr(12, 4), "IHDR");
  const unsigned char million[4] = {0x00, 0x0f, 0x42, 0x40};
  for (int k = 0; k < 4; ++k)
  {
    bytes[16 + k] = static_cast<char>(million[k]);
    bytes[20 + k] = static_cast<char>(million[k]);
  }
  writeText(png, bytes);
  refuse(png);
  const Result r = run("train", "--maps " + yaml_ + " --out " + dir_ + "/m.yaml --samples 50");
  EXPECT_NE(r.output.find("1000000 x 1000000"), std::string::npos) << r.output;
}

TEST_F(BadMap, PgmDeclaringAMillionByAMillionPixelsIsRefusedBeforeDecoding)
{
  writeText(dir_ + "/map.pgm", "P5\n1000000 1000000\n255\n" + std::string(64, '\xfe'));
  std::string text = readText(yaml_);
  text.replace(text.find("image: map.png"), 14, "image: map.pgm");
  writeText(yaml_, text);
  refuse(dir_ + "/map.pgm");
}

TEST_F(BadMap, AbsurdlyLargeYamlIsRefusedWithoutReadingIt)
{
  writeSparse(yaml_, std::uintmax_t{2} << 30);  // 2 GiB of NUL bytes
  refuse(yaml_);
}

// ------------------------------------------------------------------------------------------------------------------
// Scan sequences: train --scans BAD --out O and evaluate --scans BAD --json-out J.

class BadScans : public testing::Test
{
protected:
  void refuse(const std::string& name, const std::string& contents)
  {
    const std::string dir = freshDir("scans_" + name);
    const std::string scans = dir + "/run.scans.jsonl";
    writeText(scans, contents);
    refuseFile(scans, dir);
  }
  void refuseFile(const std::string& scans, const std::string& dir)
  {
    const std::string model = dir + "/model.yaml";
    expectRefused(run("train", "--scans " + scans + " --out " + model + " --rounds 2"), scans, {model});
    const std::string json = dir + "/out.json";
    const std::string pred = dir + "/pred.jsonl";
    expectRefused(run("evaluate",
                      "--model " + MODEL + " --scans " + scans + " --json-out " + json + " --predictions-out " + pred),
                  scans, {json, pred});
  }
};

TEST_F(BadScans, TruncatedLastLineIsRefused)
{
  const std::string text = scanLines(3);
  refuse("truncated", text.substr(0, text.size() - text.size() / 5));
}

TEST_F(BadScans, WrongTypesAreRefused)
{
  refuse("types", scanLines(2) +
                      "{\"t\": \"soon\", \"angle_min\": 0, \"angle_increment\": 0.1, \"range_min\": 0, "
                      "\"range_max\": 5, \"ranges\": [1, 2], \"label\": \"corridor\"}\n");
}

TEST_F(BadScans, BinaryGarbageIsRefused)
{
  refuse("binary", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16));
}

TEST_F(BadScans, AHundredMegabyteLineIsRefusedWithoutReadingIt)
{
  const std::string dir = freshDir("scans_huge_line");
  const std::string scans = dir + "/run.scans.jsonl";
  writeSparse(scans, std::uintmax_t{100} << 20);  // one 100 MB "line" of NUL bytes
  refuseFile(scans, dir);
  EXPECT_NE(run("evaluate", "--model " + MODEL + " --scans " + scans).output.find(scans + ":1: line longer than"),
            std::string::npos);
}

}  // namespace
