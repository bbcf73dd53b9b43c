// bench_segmentation: every segmentation method on every ground-truth map of ../shared/data/segmentation (with and
// without furniture); prints a Markdown table of Bormann et al.'s recall / precision per map, the means and the time.
// Usage: bench_segmentation [DATA_DIR] [VARIANT ...], VARIANT = method[:door_width[:merge_area[:fill_obstacle_area]]],
// e.g. doors:1.3:0:0 (the paper's door segmentation without our additions); omitted fields keep the defaults.
// DATA_DIR defaults to $SEMANTIC_PLACES_DATA/segmentation.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/room_segmentation.h"

using namespace semantic_places;

namespace
{
const char* const MAPS[] = {"Freiburg101_scan", "lab_intel", "lab_a_scan", "lab_c_scan", "lab_d_scan", "NLB",
                            "office_a",         "office_c",  "office_e",   "office_g"};

struct Variant
{
  std::string name;
  SegmentationConfig config;
};

bool parseVariant(const std::string& text, Variant* v)
{
  std::stringstream ss(text);
  std::string method;
  std::string width;
  std::string merge;
  std::string fill;
  std::getline(ss, method, ':');
  std::getline(ss, width, ':');
  std::getline(ss, merge, ':');
  std::getline(ss, fill, ':');
  if (!parseSegmentationMethod(method, &v->config.method))
  {
    return false;
  }
  if (v->config.method == SegmentationMethod::kDistance)
  {
    v->config.room_area_max = 163.0;  // ipa's room_upper_limit_distance
  }
  if (!width.empty())
  {
    v->config.door_width = std::atof(width.c_str());
  }
  if (!merge.empty())
  {
    v->config.merge_area = std::atof(merge.c_str());
  }
  if (!fill.empty())
  {
    v->config.fill_obstacle_area = std::atof(fill.c_str());
  }
  v->name = text;
  return true;
}
}  // namespace

int main(int argc, char** argv)
{
  const char* env = std::getenv("SEMANTIC_PLACES_DATA");
  std::string dir = argc > 1 ? argv[1] : (env ? std::string(env) + "/segmentation" : std::string());
  if (dir.empty())
  {
    std::cerr << "usage: bench_segmentation DATA_DIR [method[:door_width[:merge_area[:fill_obstacle_area]]] ...]\n";
    return 2;
  }
  std::vector<Variant> variants;
  for (int i = 2; i < argc; ++i)
  {
    Variant v;
    if (!parseVariant(argv[i], &v))
    {
      std::cerr << "bench_segmentation: unknown variant '" << argv[i] << "'\n";
      return 2;
    }
    variants.push_back(v);
  }
  if (variants.empty())
  {
    for (const char* t : {"morphological", "distance", "doors"})
    {
      Variant v;
      parseVariant(t, &v);
      variants.push_back(v);
    }
  }
  for (const bool furnished : {false, true})
  {
    for (const Variant& v : variants)
    {
      std::printf(
          "\n### %s, maps %s furniture\n\n| map | GT rooms | segments | recall %% | precision %% | time s |\n"
          "|---|---|---|---|---|---|\n",
          v.name.c_str(), furnished ? "with" : "without");
      double sum_r = 0.0;
      double sum_p = 0.0;
      double sum_t = 0.0;
      int n = 0;
      for (const char* m : MAPS)
      {
        const std::string yaml = dir + "/" + m + (furnished ? "_furnitures.yaml" : ".yaml");
        LabelledMap map;
        std::string error;
        if (!LabelledMap::load(yaml, &map, &error))
        {
          std::cerr << "bench_segmentation: " << error << "\n";
          return 2;
        }
        const cv::Mat gt = cv::imread(dir + "/" + m + "_gt_segmentation.png", cv::IMREAD_GRAYSCALE);
        if (gt.empty())
        {
          std::cerr << "bench_segmentation: cannot read the ground truth of " << m << "\n";
          return 2;
        }
        OccupancyGridInput grid;
        // ipa's convention for these maps (and the ground truth's): free = luma grey > 250. map_server's thresholds
        // would make the grey background of the LA / RGBA maps free (it averages alpha into grey).
        grid.free = cv::imread(dir + "/" + m + (furnished ? "_furnitures.png" : ".png"), cv::IMREAD_GRAYSCALE) > 250;
        grid.resolution = map.resolution();
        RoomSegmentation seg;
        const auto t0 = std::chrono::steady_clock::now();
        if (!segmentRooms(grid, v.config, {}, cv::Mat(), &seg, &error))
        {
          std::cerr << "bench_segmentation: " << yaml << ": " << error << "\n";
          return 1;
        }
        const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        SegmentationScore s;
        if (!scoreSegmentation(groundTruthRooms(gt), seg.labels(), 100, &s, &error))
        {
          std::cerr << "bench_segmentation: " << m << ": " << error << "\n";
          return 1;
        }
        std::printf("| %s | %zu | %zu | %.1f | %.1f | %.2f |\n", m, s.n_gt_rooms, s.n_segments, 100.0 * s.recall,
                    100.0 * s.precision, t);
        std::fflush(stdout);
        sum_r += s.recall;
        sum_p += s.precision;
        sum_t += t;
        ++n;
      }
      std::printf("| **mean** | | | **%.1f** | **%.1f** | %.2f |\n", 100.0 * sum_r / n, 100.0 * sum_p / n, sum_t / n);
    }
  }
  return 0;
}
