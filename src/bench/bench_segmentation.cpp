// bench_segmentation: every segmentation method on every ground-truth map of ../shared/data/segmentation (with and
// without furniture); prints a Markdown table of Bormann et al.'s recall / precision per map, the means and the time.
// Usage: bench_segmentation [DATA_DIR] [VARIANT ...], VARIANT =
// method[:door_width[:merge_area[:fill_obstacle_area[:furniture_area]]]], e.g. doors:1.3:0:0 (the paper's door
// segmentation without our additions); omitted fields keep the defaults. DATA_DIR defaults to
// $SEMANTIC_PLACES_DATA/segmentation. bench_segmentation --corridors MAP.yaml ...: the corridor rules against labelled
// maps (classes "corridor" and "room"/others): each room of the default segmentation takes the majority class of its
// labelled cells (doorway and unlabelled cells ignored); prints the confusion of is_corridor against it, by room count
// and by area.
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
  std::string furniture;
  std::getline(ss, method, ':');
  std::getline(ss, width, ':');
  std::getline(ss, merge, ':');
  std::getline(ss, fill, ':');
  std::getline(ss, furniture, ':');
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
  if (!furniture.empty())
  {
    v->config.furniture_area = std::atof(furniture.c_str());
  }
  v->name = text;
  return true;
}
int corridorBench(int argc, char** argv)
{
  std::printf(
      "| map | rooms | corridor->corridor | corridor->room | room->corridor | room->room | area correct %% |\n"
      "|---|---|---|---|---|---|---|\n");
  std::size_t total[4] = {0, 0, 0, 0};
  double area_ok = 0.0;
  double area_all = 0.0;
  for (int i = 2; i < argc; ++i)
  {
    LabelledMap map;
    std::string error;
    if (!LabelledMap::load(argv[i], &map, &error))
    {
      std::cerr << "bench_segmentation: " << error << "\n";
      return 2;
    }
    const int corridor_id = map.classIdOf("corridor");
    const int doorway_id = map.classIdOf("doorway");
    OccupancyGridInput grid;
    grid.free = map.states() == static_cast<int>(CellState::FREE);
    grid.resolution = map.resolution();
    RoomSegmentation seg;
    if (!segmentRooms(grid, SegmentationConfig(), {}, cv::Mat(), &seg, &error))
    {
      std::cerr << "bench_segmentation: " << argv[i] << ": " << error << "\n";
      return 1;
    }
    std::vector<std::size_t> n_corridor(seg.rooms().size() + 1, 0);
    std::vector<std::size_t> n_other(seg.rooms().size() + 1, 0);
    for (int r = 0; r < map.height(); ++r)
    {
      for (int c = 0; c < map.width(); ++c)
      {
        const int id = seg.roomAtCell(c, r);
        const int cls = map.classId(c, r);
        if (id > 0 && cls != 0 && cls != doorway_id)
        {
          ++(cls == corridor_id ? n_corridor : n_other)[static_cast<std::size_t>(id)];
        }
      }
    }
    std::size_t counts[4] = {0, 0, 0, 0};  // truth corridor/room x predicted corridor/room
    for (const Room& room : seg.rooms())
    {
      const auto k = static_cast<std::size_t>(room.id);
      if (n_corridor[k] + n_other[k] == 0)
      {
        continue;
      }
      const bool truth = n_corridor[k] > n_other[k];
      ++counts[(truth ? 0 : 2) + (room.is_corridor ? 0 : 1)];
      area_all += room.area;
      area_ok += truth == room.is_corridor ? room.area : 0.0;
    }
    std::printf("| %s | %zu | %zu | %zu | %zu | %zu | |\n", argv[i], counts[0] + counts[1] + counts[2] + counts[3],
                counts[0], counts[1], counts[2], counts[3]);
    for (int k = 0; k < 4; ++k)
    {
      total[k] += counts[k];
    }
  }
  std::printf("| **all** | %zu | %zu | %zu | %zu | %zu | %.1f |\n", total[0] + total[1] + total[2] + total[3], total[0],
              total[1], total[2], total[3], area_all > 0.0 ? 100.0 * area_ok / area_all : 0.0);
  return 0;
}

}  // namespace

int main(int argc, char** argv)
{
  if (argc > 1 && std::string(argv[1]) == "--corridors")
  {
    return corridorBench(argc, argv);
  }
  const char* env = std::getenv("SEMANTIC_PLACES_DATA");
  std::string dir = argc > 1 ? argv[1] : (env ? std::string(env) + "/segmentation" : std::string());
  if (dir.empty())
  {
    std::cerr << "usage: bench_segmentation DATA_DIR "
                 "[method[:door_width[:merge_area[:fill_obstacle_area[:furniture_area]]]] ...]\n";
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
