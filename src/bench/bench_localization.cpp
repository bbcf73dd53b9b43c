/**
 * @file bench_localization.cpp
 * @brief One particle-filter update (prediction + weighting + resampling) of SemanticLocalizer with 10,000
 *        particles, laser only vs semantic + laser vs semantic only, in the same process (issue 5 targets: the
 *        semantic term adds <= 10 % to the laser-only update; a semantic-only update takes <= 2 ms), and the
 *        semantic-only update through the lean step (semantic_fast_path) next to MRPT's.
 *
 * Usage: bench_localization [--particles N] [--reps R] [--decimation D] [--json F]
 * The map is the built-in default generated building (60 x 40 m at 0.05 m); the scan (360 beams, 20 m) is
 * simulated at a corridor pose. Two particle sets: "global" (uniform over free space, the start of global
 * localization) and "tracking" (Gaussian, 0.3 m / 0.1 rad around the true pose). Each repetition resets the set
 * with the same seed and times one forced update; modes are interleaved. Single-threaded; steady_clock.
 */
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/scan_simulator.h"
#include "semantic_places/core/semantic_localizer.h"
#include "semantic_places/core/world_generator.h"

using namespace semantic_places;

namespace
{
/// CPU time of the calling thread (s): unlike the wall clock, not inflated while other processes hold the cores.
double threadSeconds()
{
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv)
{
  std::size_t particles = 10000;
  int reps = 30;
  std::size_t decimation = 10;
  std::string json_path;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h")
    {
      std::printf(
          "bench_localization [--particles N] [--reps R] [--decimation D] [--json F]\n"
          "One PF update, laser only vs semantic + laser vs semantic only, same process.\n");
      return 0;
    }
    if (i + 1 >= argc)
    {
      std::fprintf(stderr, "bench_localization: %s needs a value\n", a.c_str());
      return 2;
    }
    const char* v = argv[++i];
    if (a == "--particles")
      particles = static_cast<std::size_t>(std::atol(v));
    else if (a == "--reps")
      reps = std::atoi(v);
    else if (a == "--decimation")
      decimation = static_cast<std::size_t>(std::atol(v));
    else if (a == "--json")
      json_path = v;
    else
    {
      std::fprintf(stderr, "bench_localization: unknown option %s\n", a.c_str());
      return 2;
    }
  }
  if (particles < 1 || reps < 1 || decimation < 1)
  {
    std::fprintf(stderr, "bench_localization: --particles, --reps and --decimation must be >= 1\n");
    return 2;
  }
  std::string error;
  World world;
  if (!generateWorld(WorldConfig(), 1, &world, &error))
  {
    std::fprintf(stderr, "bench_localization: %s\n", error.c_str());
    return 1;
  }
  LabelledMap map;
  if (!worldToLabelledMap(world, &map, &error))
  {
    std::fprintf(stderr, "bench_localization: %s\n", error.c_str());
    return 1;
  }
  // A true pose in the corridor.
  const WorldRect& c = world.rooms[0].interior.front();
  const double tx = 0.5 * (c.x_min + c.x_max);
  const double ty = 0.5 * (c.y_min + c.y_max);
  const double tt = 0.3;
  ScanSimulatorConfig sc;
  sc.beams = 360;
  sc.max_range = 20.0;
  ScanSimulator sim;
  if (!sim.setup(map, sc, &error))
  {
    std::fprintf(stderr, "bench_localization: %s\n", error.c_str());
    return 1;
  }
  std::mt19937_64 rng(5);
  LaserScan scan;
  sim.simulate(tx, ty, tt, &rng, &scan);
  std::vector<std::string> classes;
  for (const auto& [id, name] : map.classes())
    classes.push_back(name);
  const PlaceObservationModel model = PlaceObservationModel::symmetric(classes, 0.8);
  PlaceObservation z;
  z.label = 0;  // corridor

  const std::vector<LocalizationMode> modes = {LocalizationMode::LASER, LocalizationMode::SEMANTIC_LASER,
                                               LocalizationMode::SEMANTIC};
  std::map<std::string, std::vector<double>> times;      // wall clock (SemanticLocalizer's own timing)
  std::map<std::string, std::vector<double>> cpu_times;  // this thread's CPU time (robust on a shared machine)
  std::map<LocalizationMode, std::unique_ptr<SemanticLocalizer>> locs;
  // The semantic-only mode once more with the lean step (semantic_fast_path) instead of MRPT's filter.
  SemanticLocalizer fast;
  for (LocalizationMode m : modes)
  {
    SemanticLocalizerConfig cfg;
    cfg.mode = m;
    cfg.particles = particles;
    cfg.laser_decimation = decimation;
    locs[m] = std::make_unique<SemanticLocalizer>();
    if (!locs[m]->init(map, model, cfg, &error))
    {
      std::fprintf(stderr, "bench_localization: %s\n", error.c_str());
      return 1;
    }
    if (m == LocalizationMode::SEMANTIC)
    {
      cfg.semantic_fast_path = true;
      if (!fast.init(map, model, cfg, &error))
      {
        std::fprintf(stderr, "bench_localization: %s\n", error.c_str());
        return 1;
      }
    }
  }
  for (const char* set : {"global", "tracking"})
    for (int r = 0; r < reps + 2; ++r)  // two warm-up repetitions
      for (LocalizationMode m : modes)
      {
        SemanticLocalizer& loc = *locs[m];
        if (std::strcmp(set, "global") == 0)
          loc.resetUniformFreeSpace();
        else
          loc.resetGaussian(Pose2D{tx, ty, tt}, {0.09, 0, 0, 0, 0.09, 0, 0, 0, 0.01});
        double cpu = threadSeconds();
        const LocalizerUpdate u = loc.update(Pose2D{0.2, 0.0, 0.0}, &scan, Pose2D{}, &z, r, true);
        cpu = threadSeconds() - cpu;
        if (r >= 2)
        {
          times[std::string(set) + "/" + toString(m)].push_back(u.seconds);
          cpu_times[std::string(set) + "/" + toString(m)].push_back(cpu);
        }
        if (m == LocalizationMode::LASER)
        {
          // MRPT's prediction + normalisation + resampling with a neutral observation: laser mode without a scan.
          if (std::strcmp(set, "global") == 0)
            loc.resetUniformFreeSpace();
          else
            loc.resetGaussian(Pose2D{tx, ty, tt}, {0.09, 0, 0, 0, 0.09, 0, 0, 0, 0.01});
          double cpu_p = threadSeconds();
          const LocalizerUpdate p = loc.update(Pose2D{0.2, 0.0, 0.0}, nullptr, Pose2D{}, nullptr, r, true);
          cpu_p = threadSeconds() - cpu_p;
          if (r >= 2)
          {
            times[std::string(set) + "/prediction"].push_back(p.seconds);
            cpu_times[std::string(set) + "/prediction"].push_back(cpu_p);
          }
        }
        if (m == LocalizationMode::SEMANTIC)
        {
          if (std::strcmp(set, "global") == 0)
            fast.resetUniformFreeSpace();
          else
            fast.resetGaussian(Pose2D{tx, ty, tt}, {0.09, 0, 0, 0, 0.09, 0, 0, 0, 0.01});
          double cpu_f = threadSeconds();
          const LocalizerUpdate f = fast.update(Pose2D{0.2, 0.0, 0.0}, &scan, Pose2D{}, &z, r, true);
          cpu_f = threadSeconds() - cpu_f;
          if (r >= 2)
          {
            times[std::string(set) + "/semantic_fast"].push_back(f.seconds);
            cpu_times[std::string(set) + "/semantic_fast"].push_back(cpu_f);
          }
        }
      }
  std::printf(
      "One PF update, %zu particles, 360-beam scan (every %zu-th beam in the likelihood field), "
      "median of %d\n",
      particles, decimation, reps);
  std::printf("%-10s %12s %16s %12s %14s %16s %16s\n", "set", "laser ms", "semantic+laser", "semantic ms",
              "sem+las/laser", "no-obs update ms", "semantic fast ms");
  std::string json = "{\n  \"particles\": " + std::to_string(particles) +
                     ",\n  \"decimation\": " + std::to_string(decimation) + ",\n  \"reps\": " + std::to_string(reps) +
                     ",\n  \"sets\": {";
  bool first = true;
  for (const char* set : {"global", "tracking"})
  {
    const double l = 1e3 * median(times[std::string(set) + "/laser"]);
    const double sl = 1e3 * median(times[std::string(set) + "/semantic_laser"]);
    const double s = 1e3 * median(times[std::string(set) + "/semantic"]);
    const double p = 1e3 * median(times[std::string(set) + "/prediction"]);
    const double f = 1e3 * median(times[std::string(set) + "/semantic_fast"]);
    std::printf("%-10s %12.3f %16.3f %12.3f %14.3f %16.3f %16.3f\n", set, l, sl, s, sl / l, p, f);
    char buf[768];
    std::snprintf(buf, sizeof(buf),
                  "%s\n    \"%s\": {\"laser_ms\": %.4f, \"semantic_laser_ms\": %.4f, \"semantic_ms\": %.4f, "
                  "\"ratio_semantic_laser_to_laser\": %.4f, \"no_observation_ms\": %.4f, "
                  "\"semantic_fast_ms\": %.4f}",
                  first ? "" : ",", set, l, sl, s, sl / l, p, f);
    json += buf;
    first = false;
  }
  json += "\n  },\n  \"cpu_sets\": {";
  std::printf("thread CPU time (same steps):\n");
  first = true;
  for (const char* set : {"global", "tracking"})
  {
    const double l = 1e3 * median(cpu_times[std::string(set) + "/laser"]);
    const double sl = 1e3 * median(cpu_times[std::string(set) + "/semantic_laser"]);
    const double s = 1e3 * median(cpu_times[std::string(set) + "/semantic"]);
    const double p = 1e3 * median(cpu_times[std::string(set) + "/prediction"]);
    const double f = 1e3 * median(cpu_times[std::string(set) + "/semantic_fast"]);
    std::printf("%-10s %12.3f %16.3f %12.3f %14.3f %16.3f %16.3f\n", set, l, sl, s, sl / l, p, f);
    char buf[768];
    std::snprintf(buf, sizeof(buf),
                  "%s\n    \"%s\": {\"laser_ms\": %.4f, \"semantic_laser_ms\": %.4f, \"semantic_ms\": %.4f, "
                  "\"ratio_semantic_laser_to_laser\": %.4f, \"no_observation_ms\": %.4f, "
                  "\"semantic_fast_ms\": %.4f}",
                  first ? "" : ",", set, l, sl, s, sl / l, p, f);
    json += buf;
    first = false;
  }
  json += "\n  }\n}\n";
  if (!json_path.empty())
  {
    std::ofstream out(json_path);
    out << json;
    if (!out)
    {
      std::fprintf(stderr, "bench_localization: cannot write %s\n", json_path.c_str());
      return 1;
    }
  }
  return 0;
}
