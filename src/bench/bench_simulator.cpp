/**
 * @file bench_simulator.cpp
 * @brief Throughput of the ray-cast scan simulator: rays per second and scans per second while sampling a
 *        training set of Rottmann et al.'s size (38,500 examples, Sec. 6) with 360 beams over 360 degrees.
 *
 * Usage: bench_simulator [map.yaml ...] [--samples N] [--beams B] [--max-range M]
 * Without map arguments it uses ipa_vrf_intel and cold_saarbrucken_seq1 from $SEMANTIC_PLACES_DATA
 * (fallback /work/shared/data) when present, and a synthetic 2500 x 2500 office floor otherwise.
 * Single-threaded; wall-clock time from std::chrono::steady_clock.
 */
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/scan_simulator.h"

namespace
{
using semantic_places::CellState;
using semantic_places::LabelledMap;
using semantic_places::SamplingOptions;
using semantic_places::ScanSimulator;
using semantic_places::ScanSimulatorConfig;
using semantic_places::SimulatedSample;

double secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// A synthetic floor: a grid of 4 m x 4 m offices along a 2 m corridor, 1 m doors, 0.02 m cells.
LabelledMap syntheticFloor()
{
  const int n = 2500;
  const double res = 0.02;
  cv::Mat states(n, n, CV_8UC1, cv::Scalar(static_cast<int>(CellState::FREE)));
  cv::Mat labels(n, n, CV_8UC1, cv::Scalar(3));
  const int room = static_cast<int>(4.0 / res);
  const int wall = 5;
  const int door = static_cast<int>(1.0 / res);
  for (int r = 0; r < n; ++r)
  {
    for (int c = 0; c < n; ++c)
    {
      const bool corridor = (r % (2 * room)) >= room && (r % (2 * room)) < room + static_cast<int>(2.0 / res);
      const bool wall_r = (r % room) < wall;
      const bool wall_c = (c % room) < wall;
      const bool in_door = (c % room) > room / 2 - door / 2 && (c % room) < room / 2 + door / 2;
      if (corridor)
      {
        labels.at<uint8_t>(r, c) = 1;
      }
      if ((wall_r && !in_door) || (wall_c && !corridor) || r < wall || c < wall || r >= n - wall || c >= n - wall)
      {
        states.at<uint8_t>(r, c) = static_cast<uint8_t>(CellState::OCCUPIED);
      }
      else if (wall_r && in_door)
      {
        labels.at<uint8_t>(r, c) = 2;
      }
    }
  }
  LabelledMap map;
  std::string error;
  LabelledMap::create(states, labels, res, 0.0, 0.0, 0.0, {{1, "corridor"}, {2, "doorway"}, {3, "room"}}, &map, &error);
  return map;
}

void benchOne(const std::string& name, const LabelledMap& map, std::size_t n_samples, int beams, double max_range)
{
  ScanSimulatorConfig config;
  config.beams = beams;
  config.max_range = max_range;
  config.range_noise_sigma = 0.01;
  ScanSimulator simulator;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  if (!simulator.setup(map, config, &error))
  {
    std::printf("%s: setup failed: %s\n", name.c_str(), error.c_str());
    return;
  }
  const double setup_s = secondsSince(t0);

  SamplingOptions options;
  std::mt19937_64 rng(42);
  std::vector<SimulatedSample> samples;
  const auto t1 = std::chrono::steady_clock::now();
  if (!simulator.sampleLabelled(n_samples, options, &rng, &samples, &error))
  {
    std::printf("%s: sampling failed: %s\n", name.c_str(), error.c_str());
    return;
  }
  const double sample_s = secondsSince(t1);
  const double rays = static_cast<double>(samples.size()) * beams;

  std::size_t no_return = 0;
  double sum_range = 0.0;
  std::size_t hits = 0;
  for (const SimulatedSample& s : samples)
  {
    for (const float r : s.scan.ranges)
    {
      if (r >= s.scan.range_max)
      {
        ++no_return;
      }
      else
      {
        sum_range += r;
        ++hits;
      }
    }
  }
  // castRay() alone (the localizer's use): 10^6 rays from the sampled poses in uniform random directions.
  std::size_t ray_hits = 0;
  const std::size_t n_rays = 1000000;
  const auto t2 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < n_rays; ++i)
  {
    const SimulatedSample& s = samples[i % samples.size()];
    const double a = -3.141592653589793 + 6.283185307179586 * semantic_places::uniform01(&rng);
    ray_hits += std::isfinite(simulator.castRay(s.x, s.y, a, max_range)) ? 1 : 0;
  }
  const double cast_s = secondsSince(t2);
  std::printf("%-28s castRay: %.2f M rays/s (%zu of %zu hit)\n", name.c_str(), n_rays / cast_s / 1e6, ray_hits, n_rays);
  std::printf(
      "%-28s %5d x %5d px @ %.3f m | setup (crop + distance transform) %.3f s | %zu scans x %d beams "
      "in %.3f s: %.2f M rays/s, %.0f scans/s | mean hit %.2f m, %.1f%% no-return (max %.0f m)\n",
      name.c_str(), map.width(), map.height(), map.resolution(), setup_s, samples.size(), beams, sample_s,
      rays / sample_s / 1e6, static_cast<double>(samples.size()) / sample_s,
      hits > 0 ? sum_range / static_cast<double>(hits) : 0.0,
      100.0 * static_cast<double>(no_return) / std::max(1.0, rays), max_range);
}
}  // namespace

int main(int argc, char** argv)
{
  std::size_t n_samples = 38500;
  int beams = 360;
  double max_range = 30.0;
  std::vector<std::string> maps;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    if (arg == "--samples" && i + 1 < argc)
    {
      n_samples = std::strtoul(argv[++i], nullptr, 10);
    }
    else if (arg == "--beams" && i + 1 < argc)
    {
      beams = std::atoi(argv[++i]);
    }
    else if (arg == "--max-range" && i + 1 < argc)
    {
      max_range = std::atof(argv[++i]);
    }
    else
    {
      maps.push_back(arg);
    }
  }
  if (maps.empty())
  {
    const char* env = std::getenv("SEMANTIC_PLACES_DATA");
    const std::string data = env != nullptr && *env != '\0' ? env : "/work/shared/data";
    for (const char* name : {"ipa_vrf_intel", "cold_saarbrucken_seq1"})
    {
      const std::string path = data + "/maps/" + name + "/map.yaml";
      if (std::filesystem::exists(path))
      {
        maps.push_back(path);
      }
    }
  }
  for (const std::string& path : maps)
  {
    LabelledMap map;
    std::string error;
    const auto t0 = std::chrono::steady_clock::now();
    if (!LabelledMap::load(path, &map, &error))
    {
      std::printf("%s\n", error.c_str());
      continue;
    }
    std::printf("loaded %s in %.3f s\n", path.c_str(), secondsSince(t0));
    benchOne(std::filesystem::path(path).parent_path().filename().string(), map, n_samples, beams, max_range);
  }
  if (maps.empty())
  {
    std::printf("no real map found; using a synthetic floor\n");
    benchOne("synthetic_floor", syntheticFloor(), n_samples, beams, max_range);
  }
  return 0;
}
