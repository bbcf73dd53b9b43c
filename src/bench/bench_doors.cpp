// bench_doors: milliseconds per organized cloud for the door detector, on synthetic Kinect frames (door_scene.h:
// 640 x 480 and 320 x 240, each state and a plain wall, axial noise 1.425e-3 z^2 and 1 % dropout), single thread;
// wall time and the thread's CPU time (the machine may be shared).
// `bench_doors [--repeat N] [--json F]`.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/door_detector.h"
#include "semantic_places/core/door_scene.h"

using namespace semantic_places;

namespace
{
/// CPU time of the calling thread, ms (what one core spends, whatever else the machine runs).
double threadCpuMs()
{
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

struct Row
{
  std::string scene;
  int width = 0;
  int row_step = 1;
  double median_ms = 0.0;
  double p95_ms = 0.0;
  double max_ms = 0.0;
  double cpu_median_ms = 0.0;
  double cpu_p95_ms = 0.0;
  std::size_t doors = 0;
};

DoorScene scene(int which, int width)
{
  DoorScene s;
  s.camera_y = -3.0;
  s.camera_x = 0.8;
  s.yaw = 0.26;
  s.state = which == 0   ? DetectedDoorState::CLOSED
            : which == 1 ? DetectedDoorState::OPEN
                         : DetectedDoorState::HALF_OPEN;
  s.leaf_angle = which == 1 ? 1.5707963 : which == 2 ? 0.9 : 0.0;
  s.has_door = which != 3;
  s.noise_coefficient = 1.425e-3;
  s.dropout = 0.01;
  s.seed = 7 + which;
  if (width == 640)
  {
    s.image_width = 640;
    s.image_height = 480;
    s.fx = s.fy = 570.0;  // Kinect v1 at VGA
    s.cx = 319.5;
    s.cy = 239.5;
  }
  return s;
}

}  // namespace

int main(int argc, char** argv)
{
  int repeat = 200;
  std::string json_path;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h")
    {
      std::printf(
          "bench_doors [--repeat N] [--json F]: door detector time per organized cloud (synthetic Kinect frames, one "
          "thread)\n");
      return 0;
    }
    if (a == "--repeat" && i + 1 < argc)
    {
      repeat = std::max(1, std::atoi(argv[++i]));
    }
    else if (a == "--json" && i + 1 < argc)
    {
      json_path = argv[++i];
    }
    else
    {
      std::fprintf(stderr, "bench_doors: error: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  const char* names[] = {"closed", "open", "half_open", "plain wall"};
  std::vector<Row> rows;
  for (int width : {640, 320})
  {
    for (int row_step : {1, 2})
    {
      DoorDetectorConfig config;
      config.row_step = row_step;
      const DoorDetector detector(config);
      for (int which = 0; which < 4; ++which)
      {
        const DoorSceneFrame frame = renderDoorScene(scene(which, width));
        const CloudView view = frame.cloud.view();
        std::vector<double> ms, cpu;
        std::size_t doors = 0;
        for (int r = 0; r < repeat; ++r)
        {
          const double c0 = threadCpuMs();
          const auto t0 = std::chrono::steady_clock::now();
          doors = detector.detect(view).size();
          ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
          cpu.push_back(threadCpuMs() - c0);
        }
        std::sort(ms.begin(), ms.end());
        std::sort(cpu.begin(), cpu.end());
        Row row;
        row.scene = names[which];
        row.width = width;
        row.row_step = row_step;
        row.median_ms = ms[ms.size() / 2];
        row.p95_ms = ms[std::min(ms.size() - 1, static_cast<std::size_t>(0.95 * ms.size()))];
        row.max_ms = ms.back();
        row.cpu_median_ms = cpu[cpu.size() / 2];
        row.cpu_p95_ms = cpu[std::min(cpu.size() - 1, static_cast<std::size_t>(0.95 * cpu.size()))];
        row.doors = doors;
        rows.push_back(row);
      }
    }
  }
  std::printf("%-11s %-9s %-8s %10s %10s %10s %10s %10s %6s\n", "scene", "cloud", "row_step", "median ms", "p95 ms",
              "max ms", "cpu median", "cpu p95", "doors");
  for (const Row& r : rows)
  {
    std::printf("%-11s %-9s %-8d %10.2f %10.2f %10.2f %10.2f %10.2f %6zu\n", r.scene.c_str(),
                r.width == 640 ? "640x480" : "320x240", r.row_step, r.median_ms, r.p95_ms, r.max_ms, r.cpu_median_ms,
                r.cpu_p95_ms, r.doors);
  }
  if (!json_path.empty())
  {
    std::string text = "{\"benchmark\": \"doors\", \"repeat\": " + std::to_string(repeat) + ", \"rows\": [";
    for (std::size_t i = 0; i < rows.size(); ++i)
    {
      char buf[384];
      std::snprintf(buf, sizeof(buf),
                    "%s{\"scene\": \"%s\", \"width\": %d, \"row_step\": %d, \"median_ms\": %.4f, \"p95_ms\": %.4f, "
                    "\"max_ms\": %.4f, \"cpu_median_ms\": %.4f, \"cpu_p95_ms\": %.4f, \"doors\": %zu}",
                    i == 0 ? "" : ", ", rows[i].scene.c_str(), rows[i].width, rows[i].row_step, rows[i].median_ms,
                    rows[i].p95_ms, rows[i].max_ms, rows[i].cpu_median_ms, rows[i].cpu_p95_ms, rows[i].doors);
      text += buf;
    }
    text += "]}\n";
    std::string error;
    if (!writeFileAtomic(json_path, text, &error))
    {
      std::fprintf(stderr, "bench_doors: error: %s\n", error.c_str());
      return 1;
    }
  }
  return 0;
}
