// bench_vision: milliseconds per 640 x 480 image of each detector on one core (cv::setNumThreads(1)), on frames of
// Debian's opencv-doc vtest.avi and messi5.jpg resized to 640 x 480 (skipped with a message when absent). Table on
// stdout; --json FILE writes the figures.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/object_detector.h"

using namespace semantic_places;

int main(int argc, char** argv)
{
  std::string json_path;
  int repeats = 3;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--help")
    {
      std::cout << "bench_vision [--json FILE] [--repeats N]: ms per 640x480 image per detector, one core\n";
      return 0;
    }
    if (a == "--json" && i + 1 < argc)
    {
      json_path = argv[++i];
    }
    else if (a == "--repeats" && i + 1 < argc)
    {
      repeats = std::max(1, std::atoi(argv[++i]));
    }
    else
    {
      std::cerr << "bench_vision: unknown argument '" << a << "' (see --help)\n";
      return 2;
    }
  }
  cv::setNumThreads(1);
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data/";
  std::vector<cv::Mat> images;
  cv::VideoCapture cap(dir + "vtest.avi");
  cv::Mat f;
  for (int k = 0; k < 100 && cap.read(f); ++k)
  {
    if (k % 10 == 0)
    {
      cv::Mat r;
      cv::resize(f, r, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
      images.push_back(r);
    }
  }
  const cv::Mat messi = cv::imread(dir + "messi5.jpg");
  if (!messi.empty())
  {
    cv::Mat r;
    cv::resize(messi, r, cv::Size(640, 480), 0, 0, cv::INTER_LINEAR);
    images.push_back(r);
  }
  if (images.empty())
  {
    std::cout << "bench_vision: skipped: " << dir << "vtest.avi and messi5.jpg missing (Debian package opencv-doc)\n";
    return 0;
  }
  struct Entry
  {
    std::string name;
    std::unique_ptr<ObjectDetector> detector;
  };
  std::vector<Entry> entries;
  std::string err;
  for (const CascadeSettings& s : defaultCascades())
  {
    std::unique_ptr<ObjectDetector> d;
    if (CascadeDetector::create(s, &d, &err))
    {
      entries.push_back({"cascade " + s.detector_class, std::move(d)});
    }
    else
    {
      std::cout << "bench_vision: " << err << "\n";
    }
  }
  // Faster settings: pyramid step 1.2 and objects of at least 40 px (a face at up to ~3 m with a 60 deg lens);
  // "fast 320": the same on the image downscaled to 320 px wide (objects of at least 40 px in the original).
  for (const CascadeSettings& base : defaultCascades())
  {
    for (const double width : {0.0, 320.0})
    {
      CascadeSettings s = base;
      s.scale_factor = 1.2;
      s.min_size = 40;
      s.max_image_width = width;
      std::unique_ptr<ObjectDetector> d;
      if (CascadeDetector::create(s, &d, &err))
      {
        entries.push_back({"cascade " + s.detector_class + (width > 0 ? " fast 320" : " fast"), std::move(d)});
      }
    }
  }
  {
    CascadeSettings s = defaultCascades()[0];
    s.file = "/usr/share/opencv4/lbpcascades/lbpcascade_frontalface_improved.xml";
    s.detector_class = "frontal_face_lbp";
    std::unique_ptr<ObjectDetector> d;
    if (CascadeDetector::create(s, &d, &err))
    {
      entries.push_back({"lbp frontal_face_improved", std::move(d)});
    }
    s.scale_factor = 1.2;
    s.min_size = 40;
    if (CascadeDetector::create(s, &d, &err))
    {
      entries.push_back({"lbp frontal_face_improved fast", std::move(d)});
    }
  }
  {
    std::unique_ptr<ObjectDetector> d;
    HogPeopleDetector::create(HogSettings(), &d, &err);
    entries.push_back({"hog people", std::move(d)});
  }
  nlohmann::json j;
  std::printf("%-28s %10s %10s %10s %8s\n", "detector (640x480, 1 core)", "mean ms", "min ms", "max ms", "dets");
  for (Entry& e : entries)
  {
    std::vector<double> ms;
    std::size_t dets = 0;
    for (int r = 0; r < repeats; ++r)
    {
      for (const cv::Mat& img : images)
      {
        std::vector<VisualDetection> out;
        const auto t0 = std::chrono::steady_clock::now();
        e.detector->detect(img, &out, &err);
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        dets += r == 0 ? out.size() : 0;
      }
    }
    double sum = 0;
    for (double v : ms)
    {
      sum += v;
    }
    const double mean = sum / ms.size();
    const double mn = *std::min_element(ms.begin(), ms.end());
    const double mx = *std::max_element(ms.begin(), ms.end());
    std::printf("%-28s %10.1f %10.1f %10.1f %8zu\n", e.name.c_str(), mean, mn, mx, dets);
    j[e.name] = {{"mean_ms", mean}, {"min_ms", mn}, {"max_ms", mx}, {"images", images.size()}};
  }
  if (!json_path.empty() && !writeFileAtomic(json_path, j.dump(2) + "\n", &err))
  {
    std::cerr << "bench_vision: " << err << "\n";
    return 1;
  }
  return 0;
}
