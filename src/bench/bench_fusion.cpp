/**
 * @file bench_fusion.cpp
 * @brief Time of one fusion update on a 2000 x 2000 map (Siemiatkowska Eq. 5-9 per class, then the changed room's
 *        cells of every class's belief / plausibility / uncertainty layer repainted and copied out as the partial
 *        update a nodelet publishes). Rooms of 10 x 10 m (200 x 200 cells at 0.05 m), 7 classes, 12 object types.
 *        Prints a table; `--json F` writes the figures.
 */
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/semantic_map.h"

namespace sp = semantic_places;

int main(int argc, char** argv)
{
  std::string json_path;
  int size = 2000;
  double room_m = 10.0;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h")
    {
      std::cout << "bench_fusion [--json F] [--size CELLS] [--room M]\n"
                   "One fusion update (an object instance fused into its room, the room's layer cells repainted and\n"
                   "copied out) on a CELLS x CELLS map of 0.05 m cells split into rooms of M x M m.\n";
      return 0;
    }
    if (a == "--json" && i + 1 < argc)
    {
      json_path = argv[++i];
    }
    else if (a == "--size" && i + 1 < argc)
    {
      size = std::max(100, std::atoi(argv[++i]));
    }
    else if (a == "--room" && i + 1 < argc)
    {
      room_m = std::max(1.0, std::atof(argv[++i]));
    }
    else
    {
      std::cerr << "bench_fusion: unknown argument " << a << "\n";
      return 2;
    }
  }
  const double res = 0.05;
  const int room_cells = static_cast<int>(room_m / res);
  cv::Mat labels(size, size, CV_32SC1, cv::Scalar(0));
  int id = 0;
  for (int r = 0; r + room_cells <= size; r += room_cells)
  {
    for (int c = 0; c + room_cells <= size; c += room_cells)
    {
      ++id;
      // One-cell walls between rooms.
      labels(cv::Rect(c + 1, r + 1, room_cells - 2, room_cells - 2)).setTo(id);
    }
  }
  sp::MassTable table;
  table.classes = {"corridor", "office", "kitchen", "toilet", "lab", "meeting", "printer"};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 0.6);
  const int types = 12;
  for (int t = 0; t < types; ++t)
  {
    sp::ObjectMasses om;
    for (std::size_t k = 0; k < table.classes.size(); ++k)
    {
      const double v = u(rng);
      om.per_class.push_back((t + k) % 3 == 0 ? sp::BinaryMass{v, 0.0, 1.0 - v} : sp::BinaryMass{0.0, v, 1.0 - v});
    }
    table.objects["type" + std::to_string(t)] = om;
  }
  sp::FusionConfig fc;
  fc.min_sightings = 1;
  fc.association_radius = 0.3;
  sp::SemanticMap map(table, fc);
  std::string error;
  const auto s0 = std::chrono::steady_clock::now();
  if (!map.setRooms(labels, {}, res, 0.0, 0.0, 0.0, &error))
  {
    std::cerr << "bench_fusion: " << error << "\n";
    return 1;
  }
  const double setup_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s0).count();
  const double extent = size * res;
  std::uniform_real_distribution<double> pos(0.5, extent - 0.5);
  const int n = 2000;
  std::vector<double> fuse_us, copy_us;
  std::vector<int8_t> buffer;
  std::size_t cells = 0;
  for (int i = 0; i < n; ++i)
  {
    sp::ObjectObservation o;
    o.type = "type" + std::to_string(i % types);
    o.score = 0.9;
    o.x = pos(rng);
    o.y = pos(rng);
    const auto t0 = std::chrono::steady_clock::now();
    const sp::DirtyRect rect = map.addObject(o);
    const auto t1 = std::chrono::steady_clock::now();
    if (!rect.empty())
    {
      for (std::size_t k = 0; k < table.classes.size(); ++k)
      {
        for (int kind = 0; kind < 3; ++kind)
        {
          map.copyRect(static_cast<int>(k), static_cast<sp::LayerKind>(kind), rect, &buffer);
          cells += buffer.size();
        }
      }
    }
    const auto t2 = std::chrono::steady_clock::now();
    if (!rect.empty())
    {
      fuse_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      copy_us.push_back(std::chrono::duration<double, std::micro>(t2 - t0).count());
    }
  }
  auto pct = [](std::vector<double> v, double q)
  {
    if (v.empty())
    {
      return 0.0;
    }
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
  };
  std::printf("bench_fusion: %d x %d cells (%.0f x %.0f m), %d rooms of %.0f x %.0f m, %zu classes\n", size, size,
              extent, extent, id, room_m, room_m, table.classes.size());
  std::printf("  set rooms (spans, %zu layers): %.1f ms\n", table.classes.size() * 3, setup_ms);
  std::printf("  %-44s %9s %9s %9s\n", "per update (us)", "median", "p95", "max");
  std::printf("  %-44s %9.1f %9.1f %9.1f\n", "Eq. 5-9 + repaint of the room's layer cells", pct(fuse_us, 0.5),
              pct(fuse_us, 0.95), pct(fuse_us, 1.0));
  std::printf("  %-44s %9.1f %9.1f %9.1f\n", "+ copy of the 21 partial updates", pct(copy_us, 0.5), pct(copy_us, 0.95),
              pct(copy_us, 1.0));
  std::printf("  updates: %zu, cells copied per update: %zu\n", fuse_us.size(),
              fuse_us.empty() ? 0 : cells / fuse_us.size());
  if (!json_path.empty())
  {
    char buf[512];
    std::snprintf(buf, sizeof(buf),
                  "{\"size\": %d, \"room_m\": %.1f, \"rooms\": %d, \"classes\": %zu, \"setup_ms\": %.3f, "
                  "\"fuse_us_median\": %.2f, \"fuse_us_p95\": %.2f, \"update_us_median\": %.2f, "
                  "\"update_us_p95\": %.2f, \"update_us_max\": %.2f}\n",
                  size, room_m, id, table.classes.size(), setup_ms, pct(fuse_us, 0.5), pct(fuse_us, 0.95),
                  pct(copy_us, 0.5), pct(copy_us, 0.95), pct(copy_us, 1.0));
    if (!sp::writeFileAtomic(json_path, std::string(buf), &error))
    {
      std::cerr << "bench_fusion: " << error << "\n";
      return 1;
    }
  }
  return 0;
}
