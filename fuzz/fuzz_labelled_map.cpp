// libFuzzer harness: LabelledMap::load() (labelled_map.h) on an arbitrary map_server YAML and arbitrary image bytes,
// written to a private temporary folder as map.yaml, map.png and labels.png (the content decides the image format,
// not the name). Input: YAML text, then optionally SEPARATOR and the map image bytes, then optionally SEPARATOR and
// the label image bytes. Checked: no crash, hang or sanitizer report; an error names a file; a map that loads obeys
// its contract (grids of the same size within MAX_SIDE, states 0..2, every label id listed) and survives save/load.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "semantic_places/core/labelled_map.h"

using semantic_places::LabelledMap;
using semantic_places::fuzz::invariantFailed;
using semantic_places::fuzz::TempDir;

namespace
{
const std::string SEPARATOR = "\n--8<--\n";
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  static const TempDir dir;
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::string parts[3];
  std::size_t start = 0;
  for (int k = 0; k < 3; ++k)
  {
    const std::size_t sep = k < 2 ? input.find(SEPARATOR, start) : std::string::npos;
    parts[k] = input.substr(start, sep == std::string::npos ? std::string::npos : sep - start);
    if (sep == std::string::npos)
    {
      break;
    }
    start = sep + SEPARATOR.size();
  }
  const std::string yaml = dir.write("map.yaml", reinterpret_cast<const uint8_t*>(parts[0].data()), parts[0].size());
  dir.write("map.png", reinterpret_cast<const uint8_t*>(parts[1].data()), parts[1].size());
  dir.write("labels.png", reinterpret_cast<const uint8_t*>(parts[2].data()), parts[2].size());

  LabelledMap map;
  std::string error;
  std::vector<std::string> warnings;
  if (!LabelledMap::load(yaml, &map, &error, &warnings))
  {
    if (error.find(": ") == std::string::npos || error.find('/') == std::string::npos)
    {
      invariantFailed("the error does not name a file: " + error);
    }
    return 0;
  }
  const cv::Mat& states = map.states();
  const cv::Mat& labels = map.labels();
  if (states.empty() || states.type() != CV_8UC1 || labels.type() != CV_8UC1 || labels.size() != states.size() ||
      states.cols > LabelledMap::MAX_SIDE || states.rows > LabelledMap::MAX_SIDE)
  {
    invariantFailed("the grids break the LabelledMap contract");
  }
  for (int r = 0; r < states.rows; ++r)
  {
    for (int c = 0; c < states.cols; ++c)
    {
      const int id = labels.at<uint8_t>(r, c);
      if (states.at<uint8_t>(r, c) > 2 || (id != 0 && map.classes().count(id) == 0))
      {
        invariantFailed("a cell has an unknown state or an unlisted class id");
      }
    }
  }
  // Saving and loading again gives the same grids (small maps only, to keep the harness fast).
  if (static_cast<long long>(states.cols) * states.rows <= 4096)
  {
    const std::string out = dir.path() + "/saved";
    if (!map.save(out, &error))
    {
      invariantFailed("a loaded map cannot be saved: " + error);
    }
    LabelledMap again;
    if (!LabelledMap::load(out + "/map.yaml", &again, &error))
    {
      invariantFailed("a saved map does not load: " + error);
    }
    if (cv::countNonZero(again.states() != states) != 0 || cv::countNonZero(again.labels() != labels) != 0 ||
        again.classes() != map.classes())
    {
      invariantFailed("a map does not survive save/load");
    }
  }
  return 0;
}
