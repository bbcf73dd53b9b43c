/**
 * @file bench_features.cpp
 * @brief Time per scan of the full default laser feature set on synthetic scans: 360 beams over 360 degrees and
 *        1081 beams over 270 degrees, in three rooms, with 1 cm range noise.
 *
 * The calls are timed in batches of BATCH (wall clock, steady_clock, and the thread's CPU time, which leaves out the
 * time the thread was descheduled on a shared machine); the table shows the median (and p10/p90) over the batches of
 * the time per call, after a warm-up. cleanScan() is timed separately.
 *
 * Usage: bench_features [--reps N] [--json FILE]   (N calls per scan, default 3000)
 */
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/laser_features.h"
#include "semantic_places/core/laser_scan.h"

namespace sp = semantic_places;

namespace
{
constexpr double PI = 3.14159265358979323846;

struct Wall
{
  double ax, ay, bx, by;
};

void addBox(std::vector<Wall>* world, double x0, double y0, double x1, double y1)
{
  world->push_back({x0, y0, x1, y0});
  world->push_back({x1, y0, x1, y1});
  world->push_back({x1, y1, x0, y1});
  world->push_back({x0, y1, x0, y0});
}

double castRay(const std::vector<Wall>& world, double ox, double oy, double phi)
{
  const double dx = std::cos(phi);
  const double dy = std::sin(phi);
  double best = std::numeric_limits<double>::infinity();
  for (const Wall& w : world)
  {
    const double ex = w.bx - w.ax;
    const double ey = w.by - w.ay;
    const double den = dx * ey - dy * ex;
    if (std::fabs(den) < 1e-15)
    {
      continue;
    }
    const double qx = w.ax - ox;
    const double qy = w.ay - oy;
    const double t = (qx * ey - qy * ex) / den;
    const double u = (qx * dy - qy * dx) / den;
    if (t > 1e-12 && u >= 0.0 && u <= 1.0)
    {
      best = std::min(best, t);
    }
  }
  return best;
}

struct Environment
{
  std::string name;
  std::vector<Wall> walls;
  double x;
  double y;
};

std::vector<Environment> environments()
{
  std::vector<Environment> envs;
  Environment office{"office", {}, 0.7, -0.4};
  addBox(&office.walls, -2.5, -2.0, 3.0, 2.5);
  addBox(&office.walls, 1.5, 1.2, 2.9, 2.4);     // cupboard
  addBox(&office.walls, -1.0, -1.9, 0.4, -1.2);  // desk
  envs.push_back(office);
  Environment corridor{"corridor", {}, 0.0, 0.1};
  corridor.walls.push_back({-15.0, -1.0, -1.0, -1.0});
  corridor.walls.push_back({-0.1, -1.0, 15.0, -1.0});  // an open door at x = -1 .. -0.1
  corridor.walls.push_back({-15.0, 1.0, 15.0, 1.0});
  corridor.walls.push_back({-1.0, -1.0, -1.0, -4.0});
  corridor.walls.push_back({-0.1, -1.0, -0.1, -4.0});
  corridor.walls.push_back({-1.0, -4.0, -0.1, -4.0});
  envs.push_back(corridor);
  Environment hall{"hall", {}, -1.0, 2.0};
  addBox(&hall.walls, -6.0, -5.0, 7.0, 6.0);
  for (int k = 0; k < 4; ++k)
  {
    addBox(&hall.walls, -3.0 + 3.0 * k, -1.0, -2.6 + 3.0 * k, -0.6);  // pillars
  }
  envs.push_back(hall);
  return envs;
}

sp::LaserScan makeScan(const Environment& env, std::size_t m, double angle_min, double inc, double range_max,
                       std::mt19937* rng)
{
  std::normal_distribution<double> noise(0.0, 0.01);
  sp::LaserScan scan;
  scan.angle_min = angle_min;
  scan.angle_increment = inc;
  scan.range_min = 0.02;
  scan.range_max = range_max;
  for (std::size_t i = 0; i < m; ++i)
  {
    const double t = castRay(env.walls, env.x, env.y, angle_min + static_cast<double>(i) * inc);
    scan.ranges.push_back(t < range_max ? static_cast<float>(t + noise(*rng)) : std::numeric_limits<float>::infinity());
  }
  return scan;
}

constexpr int BATCH = 10;

struct Result
{
  std::string scanner;
  std::string environment;
  std::size_t beams;
  double fov_deg;
  double median_us;
  double p10_us;
  double p90_us;
  double cpu_median_us;
  double clean_median_us;
};

double threadCpuMicros()
{
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}

double percentile(std::vector<double> v, double q)
{
  std::sort(v.begin(), v.end());
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
  return v[k];
}

}  // namespace

int main(int argc, char** argv)
{
  int reps = 3000;
  std::string json_path;
  for (int i = 1; i < argc; ++i)
  {
    if (std::strcmp(argv[i], "--reps") == 0 && i + 1 < argc)
    {
      reps = std::max(10 * BATCH, std::atoi(argv[++i]));
    }
    else if (std::strcmp(argv[i], "--json") == 0 && i + 1 < argc)
    {
      json_path = argv[++i];
    }
    else
    {
      std::fprintf(stderr, "usage: %s [--reps N] [--json FILE]\n", argv[0]);
      return 2;
    }
  }

  const sp::LaserFeatureExtractor extractor;
  struct Scanner
  {
    const char* name;
    std::size_t beams;
    double angle_min;
    double inc;
    double range_max;
    double max_range;
  };
  const double deg = PI / 180.0;
  const std::vector<Scanner> scanners{{"360beam_360deg", 360, -PI, deg, 30.0, 10.0},
                                      {"1081beam_270deg", 1081, -135.0 * deg, 0.25 * deg, 30.0, 30.0}};
  std::mt19937 rng(42);
  std::vector<float> out(extractor.size());
  std::vector<Result> results;
  using Clock = std::chrono::steady_clock;
  for (const Scanner& sc : scanners)
  {
    for (const Environment& env : environments())
    {
      const sp::LaserScan scan = makeScan(env, sc.beams, sc.angle_min, sc.inc, sc.range_max, &rng);
      sp::ScanPolicy policy;
      policy.max_range = sc.max_range;
      sp::CleanScan clean;
      std::string error;
      if (!sp::cleanScan(scan, policy, &clean, &error) || !extractor.extract(clean, out.data(), &error))
      {
        std::fprintf(stderr, "%s/%s: %s\n", sc.name, env.name.c_str(), error.c_str());
        return 1;
      }
      for (int w = 0; w < 50; ++w)
      {
        extractor.extract(clean, out.data(), nullptr);  // warm caches and per-thread buffers
      }
      std::vector<double> times;
      std::vector<double> cpu_times;
      std::vector<double> clean_times;
      for (int b = 0; b < reps / BATCH; ++b)
      {
        const auto c0 = Clock::now();
        for (int k = 0; k < BATCH; ++k)
        {
          sp::cleanScan(scan, policy, &clean, nullptr);
        }
        const double cpu0 = threadCpuMicros();
        const auto t0 = Clock::now();
        for (int k = 0; k < BATCH; ++k)
        {
          extractor.extract(clean, out.data(), nullptr);
        }
        const auto t1 = Clock::now();
        const double cpu1 = threadCpuMicros();
        clean_times.push_back(std::chrono::duration<double, std::micro>(t0 - c0).count() / BATCH);
        times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / BATCH);
        cpu_times.push_back((cpu1 - cpu0) / BATCH);
      }
      results.push_back(Result{sc.name, env.name, sc.beams, (sc.beams * sc.inc) / deg, percentile(times, 0.5),
                               percentile(times, 0.1), percentile(times, 0.9), percentile(cpu_times, 0.5),
                               percentile(clean_times, 0.5)});
    }
  }

  std::printf("feature set %s, %zu features, %d calls per scan in batches of %d\n", extractor.featureSetId().c_str(),
              extractor.size(), reps, BATCH);
  std::printf("%-16s %-9s %6s %6s %12s %9s %9s %11s %12s\n", "scanner", "room", "beams", "fov", "extract_us", "p10_us",
              "p90_us", "cpu_us", "cleanScan_us");
  for (const Result& r : results)
  {
    std::printf("%-16s %-9s %6zu %6.1f %12.2f %9.2f %9.2f %11.2f %12.2f\n", r.scanner.c_str(), r.environment.c_str(),
                r.beams, r.fov_deg, r.median_us, r.p10_us, r.p90_us, r.cpu_median_us, r.clean_median_us);
  }
  if (!json_path.empty())
  {
    FILE* f = std::fopen(json_path.c_str(), "w");
    if (f == nullptr)
    {
      std::fprintf(stderr, "cannot write %s\n", json_path.c_str());
      return 1;
    }
    std::fprintf(f, "{\n  \"benchmark\": \"bench_features\",\n  \"feature_set_id\": \"%s\",\n",
                 extractor.featureSetId().c_str());
    std::fprintf(f, "  \"num_features\": %zu,\n  \"calls_per_scan\": %d,\n  \"batch\": %d,\n  \"results\": [\n",
                 extractor.size(), reps, BATCH);
    for (std::size_t k = 0; k < results.size(); ++k)
    {
      const Result& r = results[k];
      std::fprintf(f,
                   "    {\"scanner\": \"%s\", \"environment\": \"%s\", \"beams\": %zu, \"fov_deg\": %.2f, "
                   "\"extract_median_us\": %.3f, \"extract_p10_us\": %.3f, \"extract_p90_us\": %.3f, "
                   "\"extract_cpu_median_us\": %.3f, \"clean_scan_median_us\": %.3f}%s\n",
                   r.scanner.c_str(), r.environment.c_str(), r.beams, r.fov_deg, r.median_us, r.p10_us, r.p90_us,
                   r.cpu_median_us, r.clean_median_us, k + 1 < results.size() ? "," : "");
    }
    std::fprintf(f, "  ]\n}\n");
    std::fclose(f);
  }
  return 0;
}
