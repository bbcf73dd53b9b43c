#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"

namespace sp = semantic_places;
namespace fs = std::filesystem;

namespace
{
std::string dataDir()
{
  const char* env = std::getenv("SEMANTIC_PLACES_DATA");
  return env != nullptr && *env != '\0' ? env : "/work/shared/data";
}

/// A fresh folder under the system temp dir, removed with everything in it at the end of the test.
class TempDir
{
public:
  TempDir()
  {
    std::string pattern = (fs::temp_directory_path() / "sp_labelled_map_XXXXXX").string();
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
  const std::string& path() const
  {
    return path_;
  }

private:
  std::string path_;
};

void writeText(const std::string& path, const std::string& text)
{
  std::ofstream out(path);
  out << text;
}

const char* const BASE_YAML =
    "image: map.png\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

/// A 4 x 3 map: row 0 = 0 254 205 255, row 1 = 100 80 50 254, row 2 = 254 x4, and labels.
void writeSmallMap(const TempDir& dir, const std::string& yaml_extra =
                                           "labels:\n  image: labels.png\n"
                                           "  classes: {1: corridor, 3: room}\n")
{
  cv::Mat img = (cv::Mat_<uint8_t>(3, 4) << 0, 254, 205, 255, 100, 80, 50, 254, 254, 254, 254, 254);
  cv::Mat lab = (cv::Mat_<uint8_t>(3, 4) << 0, 1, 1, 1, 3, 3, 0, 1, 3, 3, 3, 1);
  ASSERT_TRUE(cv::imwrite(dir.file("map.png"), img));
  ASSERT_TRUE(cv::imwrite(dir.file("labels.png"), lab));
  writeText(dir.file("map.yaml"), std::string(BASE_YAML) + yaml_extra);
}

std::string loadError(const std::string& yaml_path)
{
  sp::LabelledMap map;
  std::string error;
  EXPECT_FALSE(sp::LabelledMap::load(yaml_path, &map, &error));
  EXPECT_TRUE(map.empty());
  return error;
}

bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}
}  // namespace

TEST(LabelledMap, AppliesMapServerThresholds)
{
  TempDir dir;
  writeSmallMap(dir);
  sp::LabelledMap map;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("map.yaml"), &map, &error, &warnings)) << error;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(map.width(), 4);
  EXPECT_EQ(map.height(), 3);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.5);
  // p = (255 - v) / 255: 0 -> 1.0 occupied; 254 -> 0.004 free; 205 -> 0.196078 (not < 0.196) unknown;
  // 100 -> 0.608 unknown; 80 -> 0.686 occupied; 50 -> 0.804 occupied.
  EXPECT_EQ(map.state(0, 0), sp::CellState::OCCUPIED);
  EXPECT_EQ(map.state(1, 0), sp::CellState::FREE);
  EXPECT_EQ(map.state(2, 0), sp::CellState::UNKNOWN);
  EXPECT_EQ(map.state(3, 0), sp::CellState::FREE);
  EXPECT_EQ(map.state(0, 1), sp::CellState::UNKNOWN);
  EXPECT_EQ(map.state(1, 1), sp::CellState::OCCUPIED);
  EXPECT_EQ(map.state(2, 1), sp::CellState::OCCUPIED);
  EXPECT_EQ(map.state(-1, 0), sp::CellState::UNKNOWN);  // outside
  const std::vector<std::size_t> counts = map.stateCounts();
  EXPECT_EQ(counts[0], 7u);
  EXPECT_EQ(counts[1], 3u);
  EXPECT_EQ(counts[2], 2u);
}

TEST(LabelledMap, NegateInvertsThePixelValues)
{
  TempDir dir;
  cv::Mat img = (cv::Mat_<uint8_t>(1, 3) << 0, 255, 150);
  ASSERT_TRUE(cv::imwrite(dir.file("map.png"), img));
  writeText(dir.file("map.yaml"),
            "image: map.png\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\n"
            "free_thresh: 0.196\n");
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("map.yaml"), &map, &error)) << error;
  EXPECT_EQ(map.state(0, 0), sp::CellState::FREE);      // v' = 255 -> p = 0
  EXPECT_EQ(map.state(1, 0), sp::CellState::OCCUPIED);  // v' = 0 -> p = 1
  EXPECT_EQ(map.state(2, 0), sp::CellState::UNKNOWN);   // v' = 105 -> p = 0.588
}

TEST(LabelledMap, ColourImagesAreAveragedLikeMapServer)
{
  TempDir dir;
  // BGR: mean(0, 0, 255) = 85 -> p = 0.667 occupied; mean(254, 254, 254) free; mean(200, 210, 205) = 205 unknown.
  cv::Mat rgb(1, 3, CV_8UC3);
  rgb.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 255);
  rgb.at<cv::Vec3b>(0, 1) = cv::Vec3b(254, 254, 254);
  rgb.at<cv::Vec3b>(0, 2) = cv::Vec3b(200, 210, 205);
  ASSERT_TRUE(cv::imwrite(dir.file("map.png"), rgb));
  writeText(dir.file("map.yaml"),
            "image: map.png\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("map.yaml"), &map, &error)) << error;
  EXPECT_EQ(map.state(0, 0), sp::CellState::OCCUPIED);
  EXPECT_EQ(map.state(1, 0), sp::CellState::FREE);
  EXPECT_EQ(map.state(2, 0), sp::CellState::UNKNOWN);

  // RGBA in trinary mode: alpha is averaged in, as map_server does. (255, 255, 255, 0) -> 191.25 -> p = 0.25.
  cv::Mat rgba(1, 2, CV_8UC4);
  rgba.at<cv::Vec4b>(0, 0) = cv::Vec4b(255, 255, 255, 0);
  rgba.at<cv::Vec4b>(0, 1) = cv::Vec4b(254, 254, 254, 255);
  ASSERT_TRUE(cv::imwrite(dir.file("map.png"), rgba));
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("map.yaml"), &map, &error)) << error;
  EXPECT_EQ(map.state(0, 0), sp::CellState::UNKNOWN);
  EXPECT_EQ(map.state(1, 0), sp::CellState::FREE);
  // Scale mode leaves alpha out of the mean and makes alpha 0 unknown.
  writeText(dir.file("map.yaml"),
            "image: map.png\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\nmode: scale\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("map.yaml"), &map, &error)) << error;
  EXPECT_EQ(map.state(0, 0), sp::CellState::UNKNOWN);
  EXPECT_EQ(map.state(1, 0), sp::CellState::FREE);
}

TEST(LabelledMap, ReadsLabelsAndClassNames)
{
  TempDir dir;
  writeSmallMap(dir);
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("map.yaml"), &map, &error)) << error;
  EXPECT_EQ(map.classId(1, 0), 1);
  EXPECT_EQ(map.className(1, 0), "corridor");
  EXPECT_EQ(map.classId(0, 1), 3);
  EXPECT_EQ(map.className(0, 1), "room");
  EXPECT_EQ(map.className(0, 0), "unlabelled");
  EXPECT_EQ(map.classId(9, 9), 0);
  EXPECT_EQ(map.classIdOf("room"), 3);
  EXPECT_EQ(map.classIdOf("unlabelled"), 0);
  EXPECT_EQ(map.classIdOf("kitchen"), -1);
  ASSERT_EQ(map.classes().size(), 2u);
  const std::map<int, std::size_t> all = map.labelCounts();
  EXPECT_EQ(all.at(0), 2u);
  EXPECT_EQ(all.at(1), 5u);
  EXPECT_EQ(all.at(3), 5u);
  // FREE only: row 0 cols 1, 3 (corridor); row 2 all (room x3, corridor x1); row 1 col 3 (corridor).
  const std::map<int, std::size_t> free_counts = map.labelCounts(true);
  EXPECT_EQ(free_counts.at(1), 4u);
  EXPECT_EQ(free_counts.at(3), 3u);
  EXPECT_EQ(free_counts.count(0), 0u);
}

TEST(LabelledMap, UnlistedClassIdsBecomeUnlabelledWithAWarning)
{
  TempDir dir;
  writeSmallMap(dir, "labels:\n  image: labels.png\n  classes: {1: corridor}\n");
  sp::LabelledMap map;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("map.yaml"), &map, &error, &warnings)) << error;
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_TRUE(contains(warnings[0], "class id 3 (5 px)")) << warnings[0];
  EXPECT_TRUE(contains(warnings[0], "labels.png")) << warnings[0];
  EXPECT_EQ(map.classId(0, 1), 0);
  EXPECT_EQ(map.labelCounts().at(0), 7u);
}

TEST(LabelledMap, MapWithoutLabelsSectionIsAllUnlabelled)
{
  TempDir dir;
  writeSmallMap(dir, "");
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("map.yaml"), &map, &error)) << error;
  EXPECT_TRUE(map.classes().empty());
  EXPECT_EQ(map.labelCounts().at(0), 12u);
}

TEST(LabelledMap, ImagePathsAreRelativeToTheYamlFolder)
{
  TempDir dir;
  fs::create_directories(dir.file("sub/img"));
  cv::Mat img(2, 2, CV_8UC1, cv::Scalar(254));
  ASSERT_TRUE(cv::imwrite(dir.file("sub/img/m.png"), img));
  writeText(dir.file("sub/map.yaml"),
            "image: img/m.png\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("sub/map.yaml"), &map, &error)) << error;
  EXPECT_EQ(map.width(), 2);
  // An absolute path works from anywhere.
  writeText(dir.file("abs.yaml"), "image: " + dir.file("sub/img/m.png") +
                                      "\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                      "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("abs.yaml"), &map, &error)) << error;
}

TEST(LabelledMap, PixelAndWorldFollowTheReadmeConvention)
{
  TempDir dir;
  writeSmallMap(dir);
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(sp::LabelledMap::load(dir.file("map.yaml"), &map, &error)) << error;
  // W = 4, H = 3, res 0.5, origin (-1, 2). Pixel (c, r) covers x in [-1 + 0.5 c, -1 + 0.5 (c + 1)] and
  // y in [2 + 0.5 (2 - r), 2 + 0.5 (3 - r)].
  double x = 0.0;
  double y = 0.0;
  map.cellToWorld(0, 0, &x, &y);  // top-left pixel
  EXPECT_DOUBLE_EQ(x, -0.75);
  EXPECT_DOUBLE_EQ(y, 3.25);
  map.cellToWorld(3, 2, &x, &y);  // bottom-right pixel
  EXPECT_DOUBLE_EQ(x, 0.75);
  EXPECT_DOUBLE_EQ(y, 2.25);
  map.cellToWorld(0, 2, &x, &y);  // bottom-left pixel: its lower-left corner is the origin
  EXPECT_DOUBLE_EQ(x, -0.75);
  EXPECT_DOUBLE_EQ(y, 2.25);
  int c = -1;
  int r = -1;
  EXPECT_TRUE(map.worldToCell(-1.0, 2.0, &c, &r));  // the origin itself is in the bottom-left pixel
  EXPECT_EQ(c, 0);
  EXPECT_EQ(r, 2);
  EXPECT_TRUE(map.worldToCell(0.999, 3.499, &c, &r));  // just inside the top-right corner
  EXPECT_EQ(c, 3);
  EXPECT_EQ(r, 0);
  EXPECT_TRUE(map.worldToCell(-0.5, 2.5, &c, &r));  // a shared corner belongs to the pixel up and to the right
  EXPECT_EQ(c, 1);
  EXPECT_EQ(r, 1);
  EXPECT_FALSE(map.worldToCell(1.0, 3.0, &c, &r));  // x = x0 + W res is outside
  EXPECT_EQ(c, 4);
  EXPECT_FALSE(map.worldToCell(-1.01, 3.0, &c, &r));
  EXPECT_EQ(c, -1);
  EXPECT_FALSE(map.worldToCell(0.0, 1.99, &c, &r));
  EXPECT_EQ(r, 3);
  double gx = 0.0;
  double gy = 0.0;
  map.worldToGrid(0.0, 3.0, &gx, &gy);
  EXPECT_DOUBLE_EQ(gx, 2.0);
  EXPECT_DOUBLE_EQ(gy, 2.0);
}

TEST(LabelledMap, OriginYawRotatesAboutTheOrigin)
{
  cv::Mat states(3, 4, CV_8UC1, cv::Scalar(0));
  sp::LabelledMap map;
  std::string error;
  const double half_pi = 1.5707963267948966;
  ASSERT_TRUE(sp::LabelledMap::create(states, cv::Mat(), 1.0, 10.0, 20.0, half_pi, {}, &map, &error)) << error;
  double x = 0.0;
  double y = 0.0;
  // Pixel (0, 2) has grid-frame centre (0.5, 0.5); rotated by +90 degrees it is at (10 - 0.5, 20 + 0.5).
  map.cellToWorld(0, 2, &x, &y);
  EXPECT_NEAR(x, 9.5, 1e-12);
  EXPECT_NEAR(y, 20.5, 1e-12);
  map.cellToWorld(3, 0, &x, &y);  // grid (3.5, 2.5) -> (10 - 2.5, 20 + 3.5)
  EXPECT_NEAR(x, 7.5, 1e-12);
  EXPECT_NEAR(y, 23.5, 1e-12);
  int c = -1;
  int r = -1;
  ASSERT_TRUE(map.worldToCell(7.5, 23.5, &c, &r));
  EXPECT_EQ(c, 3);
  EXPECT_EQ(r, 0);
}

TEST(LabelledMap, SaveWritesAMapThatLoadsBackTheSame)
{
  TempDir dir;
  cv::Mat states = (cv::Mat_<uint8_t>(2, 3) << 0, 1, 2, 2, 1, 0);
  cv::Mat labels = (cv::Mat_<uint8_t>(2, 3) << 1, 0, 2, 2, 2, 0);
  sp::LabelledMap map;
  std::string error;
  ASSERT_TRUE(
      sp::LabelledMap::create(states, labels, 0.05, -3.25, 1.5, 0.0, {{1, "corridor"}, {2, "doorway"}}, &map, &error))
      << error;
  map.setSource("unit test: \"quoted\" source");
  map.setLicense("CC0");
  const std::string out = dir.file("generated/world_1");
  ASSERT_TRUE(map.save(out, &error)) << error;
  sp::LabelledMap back;
  std::vector<std::string> warnings;
  ASSERT_TRUE(sp::LabelledMap::load(out + "/map.yaml", &back, &error, &warnings)) << error;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(cv::countNonZero(back.states() != states), 0);
  EXPECT_EQ(cv::countNonZero(back.labels() != labels), 0);
  EXPECT_EQ(back.classes(), map.classes());
  EXPECT_DOUBLE_EQ(back.resolution(), 0.05);
  EXPECT_DOUBLE_EQ(back.originX(), -3.25);
  EXPECT_DOUBLE_EQ(back.originY(), 1.5);
  EXPECT_EQ(back.source(), "unit test: \"quoted\" source");
  EXPECT_EQ(back.license(), "CC0");
  // map_saver's pixel values and the exact numbers in the YAML; no temporary file is left behind.
  const cv::Mat png = cv::imread(out + "/map.png", cv::IMREAD_UNCHANGED);
  EXPECT_EQ(png.at<uint8_t>(0, 0), 254);
  EXPECT_EQ(png.at<uint8_t>(0, 1), 0);
  EXPECT_EQ(png.at<uint8_t>(0, 2), 205);
  std::ifstream in(out + "/map.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(yaml, "resolution: 0.05\n")) << yaml;
  EXPECT_TRUE(contains(yaml, "origin: [-3.25, 1.5, 0.0]")) << yaml;
  EXPECT_TRUE(contains(yaml, "free_thresh: 0.196")) << yaml;
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(out))
  {
    ++files;
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
  EXPECT_EQ(files, 3u);
}

TEST(LabelledMap, CreateRejectsInconsistentGrids)
{
  sp::LabelledMap map;
  std::string error;
  cv::Mat states(2, 2, CV_8UC1, cv::Scalar(0));
  cv::Mat labels(2, 2, CV_8UC1, cv::Scalar(5));
  EXPECT_FALSE(sp::LabelledMap::create(states, labels, 0.1, 0, 0, 0, {{1, "a"}}, &map, &error));
  EXPECT_TRUE(contains(error, "label id 5"));
  EXPECT_FALSE(sp::LabelledMap::create(states, cv::Mat(3, 2, CV_8UC1), 0.1, 0, 0, 0, {}, &map, &error));
  EXPECT_FALSE(sp::LabelledMap::create(states, cv::Mat(), 0.0, 0, 0, 0, {}, &map, &error));
  EXPECT_FALSE(
      sp::LabelledMap::create(cv::Mat(2, 2, CV_8UC1, cv::Scalar(7)), cv::Mat(), 0.1, 0, 0, 0, {}, &map, &error));
  EXPECT_FALSE(sp::LabelledMap::create(states, cv::Mat(), 0.1, 0, 0, 0, {{0, "x"}}, &map, &error));
  EXPECT_TRUE(map.empty());
}

TEST(LabelledMap, ReportsFileAndYamlErrors)
{
  TempDir dir;
  EXPECT_TRUE(contains(loadError(dir.file("nope.yaml")), "nope.yaml: map YAML not found"));

  writeText(dir.file("bad.yaml"), "image: [map.png\nresolution: 0.05\n");
  std::string e = loadError(dir.file("bad.yaml"));
  EXPECT_TRUE(contains(e, "bad.yaml: bad YAML at line")) << e;

  writeText(dir.file("list.yaml"), "- a\n- b\n");
  EXPECT_TRUE(contains(loadError(dir.file("list.yaml")), "must be a mapping"));

  const std::vector<std::string> keys = {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"};
  for (const std::string& key : keys)
  {
    std::string text;
    std::istringstream lines(BASE_YAML);
    std::string line;
    while (std::getline(lines, line))
    {
      if (line.rfind(key + ":", 0) != 0)
      {
        text += line + "\n";
      }
    }
    writeText(dir.file("missing.yaml"), text);
    e = loadError(dir.file("missing.yaml"));
    EXPECT_TRUE(contains(e, "missing.yaml: missing key '" + key + "'")) << e;
  }
}

TEST(LabelledMap, ReportsBadValues)
{
  TempDir dir;
  writeSmallMap(dir);
  const std::string base = BASE_YAML;
  auto variant = [&](const std::string& from, const std::string& to)
  {
    std::string text = base;
    text.replace(text.find(from), from.size(), to);
    writeText(dir.file("v.yaml"), text);
    return loadError(dir.file("v.yaml"));
  };
  EXPECT_TRUE(contains(variant("resolution: 0.5", "resolution: 0"), "resolution must be a positive"));
  EXPECT_TRUE(contains(variant("resolution: 0.5", "resolution: -0.05"), "resolution must be a positive"));
  EXPECT_TRUE(contains(variant("resolution: 0.5", "resolution: fine"), "key 'resolution' must be a number"));
  EXPECT_TRUE(contains(variant("origin: [-1.0, 2.0, 0.0]", "origin: [1, 2]"), "origin' must be a list of three"));
  EXPECT_TRUE(contains(variant("negate: 0", "negate: 2"), "'negate' must be 0 or 1"));
  EXPECT_TRUE(contains(variant("free_thresh: 0.196", "free_thresh: 0.7"), "greater than occupied_thresh"));
  EXPECT_TRUE(contains(variant("free_thresh: 0.196", "free_thresh: 0.196\nmode: raw"), "mode 'raw'"));
  EXPECT_TRUE(contains(variant("image: map.png", "image: other.png"), "other.png: map image not found"));
}

TEST(LabelledMap, ReportsImageErrors)
{
  TempDir dir;
  writeSmallMap(dir);
  const std::string labels_yaml = "labels:\n  image: labels.png\n  classes: {1: corridor, 3: room}\n";
  // Not an image at all.
  writeText(dir.file("junk.png"), "this is not a png");
  writeText(dir.file("j.yaml"), std::string(BASE_YAML).replace(7, 7, "junk.png"));
  std::string e = loadError(dir.file("j.yaml"));
  EXPECT_TRUE(contains(e, "junk.png: map image cannot be read as an image")) << e;
  // 16 bits per pixel.
  ASSERT_TRUE(cv::imwrite(dir.file("deep.png"), cv::Mat(3, 4, CV_16UC1, cv::Scalar(1000))));
  writeText(dir.file("d.yaml"), std::string(BASE_YAML).replace(7, 7, "deep.png"));
  e = loadError(dir.file("d.yaml"));
  EXPECT_TRUE(contains(e, "deep.png: map image must be 8 bits")) << e;
  // Absurd size (rejected from the PNG header, before decoding).
  ASSERT_TRUE(cv::imwrite(dir.file("huge.png"), cv::Mat(1, 20001, CV_8UC1, cv::Scalar(254))));
  writeText(dir.file("h.yaml"), std::string(BASE_YAML).replace(7, 7, "huge.png"));
  e = loadError(dir.file("h.yaml"));
  EXPECT_TRUE(contains(e, "huge.png: map image is 20001 x 1 px, larger than the limit of 20000")) << e;
  // The same check for a PGM, whose header is text.
  writeText(dir.file("huge.pgm"), "P5\n# comment\n30000 2\n255\n");
  writeText(dir.file("p.yaml"), std::string(BASE_YAML).replace(7, 7, "huge.pgm"));
  e = loadError(dir.file("p.yaml"));
  EXPECT_TRUE(contains(e, "30000 x 2 px")) << e;

  // Label image: wrong size, colour, missing, missing sections, bad classes.
  ASSERT_TRUE(cv::imwrite(dir.file("small_labels.png"), cv::Mat(2, 4, CV_8UC1, cv::Scalar(1))));
  writeText(dir.file("l.yaml"), std::string(BASE_YAML) + "labels:\n  image: small_labels.png\n  classes: {1: a}\n");
  e = loadError(dir.file("l.yaml"));
  EXPECT_TRUE(contains(e, "small_labels.png: label image is 4 x 2 px but the map image")) << e;
  ASSERT_TRUE(cv::imwrite(dir.file("colour_labels.png"), cv::Mat(3, 4, CV_8UC3, cv::Scalar(1, 1, 1))));
  writeText(dir.file("l.yaml"), std::string(BASE_YAML) + "labels:\n  image: colour_labels.png\n  classes: {1: a}\n");
  EXPECT_TRUE(contains(loadError(dir.file("l.yaml")), "label image must have 1 channel"));
  writeText(dir.file("l.yaml"), std::string(BASE_YAML) + "labels:\n  image: gone.png\n  classes: {1: a}\n");
  EXPECT_TRUE(contains(loadError(dir.file("l.yaml")), "gone.png: label image not found"));
  writeText(dir.file("l.yaml"), std::string(BASE_YAML) + "labels:\n  image: labels.png\n");
  EXPECT_TRUE(contains(loadError(dir.file("l.yaml")), "missing key 'classes' in section 'labels'"));
  writeText(dir.file("l.yaml"), std::string(BASE_YAML) + "labels:\n  classes: {1: a}\n");
  EXPECT_TRUE(contains(loadError(dir.file("l.yaml")), "missing key 'image' (in section 'labels')"));
  writeText(dir.file("l.yaml"), std::string(BASE_YAML) + "labels:\n  image: labels.png\n  classes: {300: a}\n");
  EXPECT_TRUE(contains(loadError(dir.file("l.yaml")), "class id 300"));
  writeText(dir.file("l.yaml"), std::string(BASE_YAML) + "labels:\n  image: labels.png\n  classes: {0: floor}\n");
  EXPECT_TRUE(contains(loadError(dir.file("l.yaml")), "class id 0 is reserved"));
  writeText(dir.file("l.yaml"), std::string(BASE_YAML) + "labels:\n  image: labels.png\n  classes: {x: a}\n");
  EXPECT_TRUE(contains(loadError(dir.file("l.yaml")), "integer id: name"));
  writeText(dir.file("l.yaml"), std::string(BASE_YAML) + labels_yaml);
  sp::LabelledMap ok;
  std::string error;
  EXPECT_TRUE(sp::LabelledMap::load(dir.file("l.yaml"), &ok, &error)) << error;
}

TEST(LabelledMap, LoadsTheRealIntelMap)
{
  const std::string yaml = dataDir() + "/maps/ipa_vrf_intel/map.yaml";
  if (!fs::exists(yaml))
  {
    GTEST_SKIP() << "shared data not found: " << yaml << " (set SEMANTIC_PLACES_DATA)";
  }
  sp::LabelledMap map;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(sp::LabelledMap::load(yaml, &map, &error, &warnings)) << error;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(map.width(), 763);
  EXPECT_EQ(map.height(), 708);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.043);
  EXPECT_EQ(map.classes(), (std::map<int, std::string>{{1, "corridor"}, {2, "doorway"}, {3, "room"}}));
  // README: corridor 223.3 m^2, doorway 15.1, room 332.8, all on free cells; binary map, no unknown cells.
  const std::map<int, std::size_t> counts = map.labelCounts(true);
  const double px_area = 0.043 * 0.043;
  EXPECT_NEAR(counts.at(1) * px_area, 223.3, 0.05);
  EXPECT_NEAR(counts.at(2) * px_area, 15.1, 0.05);
  EXPECT_NEAR(counts.at(3) * px_area, 332.8, 0.05);
  EXPECT_EQ(map.labelCounts(false).at(1), counts.at(1));
  EXPECT_EQ(map.stateCounts()[static_cast<int>(sp::CellState::UNKNOWN)], 0u);
  EXPECT_FALSE(map.source().empty());
}

TEST(LabelledMap, LoadsTheRealColdMap)
{
  const std::string yaml = dataDir() + "/maps/cold_saarbrucken_seq1/map.yaml";
  if (!fs::exists(yaml))
  {
    GTEST_SKIP() << "shared data not found: " << yaml << " (set SEMANTIC_PLACES_DATA)";
  }
  sp::LabelledMap map;
  std::string error;
  std::vector<std::string> warnings;
  ASSERT_TRUE(sp::LabelledMap::load(yaml, &map, &error, &warnings)) << error;
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(map.width(), 4992);
  EXPECT_EQ(map.height(), 4992);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.02);
  EXPECT_DOUBLE_EQ(map.originX(), -50.0);
  EXPECT_DOUBLE_EQ(map.originY(), -50.0);
  EXPECT_EQ(map.classes().size(), 5u);
  EXPECT_EQ(map.classNameOf(9), "printer");
  // README areas (m^2, all labelled pixels): corridor 78.0, doorway 2.3, office 17.8, toilet 5.2, printer 10.1;
  // 87% of labelled pixels are free.
  const std::map<int, std::size_t> all = map.labelCounts();
  const std::map<int, std::size_t> free_only = map.labelCounts(true);
  const double px_area = 0.02 * 0.02;
  EXPECT_NEAR(all.at(1) * px_area, 78.0, 0.05);
  EXPECT_NEAR(all.at(2) * px_area, 2.3, 0.05);
  EXPECT_NEAR(all.at(4) * px_area, 17.8, 0.05);
  EXPECT_NEAR(all.at(6) * px_area, 5.2, 0.05);
  EXPECT_NEAR(all.at(9) * px_area, 10.1, 0.05);
  std::size_t labelled = 0;
  std::size_t labelled_free = 0;
  for (const auto& entry : all)
  {
    if (entry.first != 0)
    {
      labelled += entry.second;
      labelled_free += free_only.count(entry.first) != 0 ? free_only.at(entry.first) : 0;
    }
  }
  EXPECT_NEAR(static_cast<double>(labelled_free) / static_cast<double>(labelled), 0.87, 0.005);
  // COLD maps use 0 / 205 / 254: all three states occur.
  const std::vector<std::size_t> states = map.stateCounts();
  EXPECT_GT(states[0], 0u);
  EXPECT_GT(states[1], 0u);
  EXPECT_GT(states[2], 0u);
}
