// bench_pipeline: the whole per-scan cost with a real model: beam rules + features + decision list, and the decision
// list alone, on the real Intel scans (when ../shared/data is present) or on scans of a generated building.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/scan_sequence.h"
#include "semantic_places/core/scan_simulator.h"
#include "semantic_places/core/world_generator.h"

using namespace semantic_places;

namespace
{
double medianOf(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv)
{
  std::string model_path, json_path;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--model" && i + 1 < argc)
    {
      model_path = argv[++i];
    }
    else if (a == "--json" && i + 1 < argc)
    {
      json_path = argv[++i];
    }
    else
    {
      std::fprintf(stderr, "usage: bench_pipeline --model MODEL.yaml [--json FILE]\n");
      return a == "--help" ? 0 : 2;
    }
  }
  if (model_path.empty())
  {
    std::fprintf(stderr, "bench_pipeline: --model is required\n");
    return 2;
  }
  PlaceClassifier clf;
  std::string err;
  if (!PlaceClassifier::load(model_path, &clf, &err))
  {
    std::fprintf(stderr, "bench_pipeline: %s\n", err.c_str());
    return 2;
  }
  // Scans: the real Intel log when present, else scans of the model's scanner in a generated building.
  std::vector<LaserScan> scans;
  std::string source;
  const char* data = std::getenv("SEMANTIC_PLACES_DATA");
  const std::string intel = std::string(data ? data : "/work/shared/data") + "/scans/intel.scans.jsonl";
  ScanSequence seq;
  if (std::ifstream(intel).good() && readScanSequence(intel, &seq, &err))
  {
    for (const auto& e : seq.entries)
    {
      scans.push_back(e.scan);
    }
    source = "real Intel scans (" + intel + ")";
  }
  else
  {
    World world;
    LabelledMap map;
    ScanSimulator sim;
    if (!generateWorld(WorldConfig(), 1, &world, &err) || !worldToLabelledMap(world, &map, &err) ||
        !sim.setup(map, clf.scanner(), &err))
    {
      std::fprintf(stderr, "bench_pipeline: %s\n", err.c_str());
      return 1;
    }
    std::mt19937_64 rng(1);
    std::vector<SimulatedSample> samples;
    SamplingOptions options;
    if (!sim.sampleLabelled(1000, options, &rng, &samples, &err))
    {
      std::fprintf(stderr, "bench_pipeline: %s\n", err.c_str());
      return 1;
    }
    for (auto& s : samples)
    {
      scans.push_back(std::move(s.scan));
    }
    source = "scans simulated in generated building seed 1";
  }
  std::vector<float> features(clf.extractor().size());
  PlaceEstimate est;
  std::vector<double> full_us, classify_us;
  std::size_t valid = 0;
  for (int rep = 0; rep < 5; ++rep)
  {
    auto t0 = std::chrono::steady_clock::now();
    for (const auto& s : scans)
    {
      valid += clf.classify(s, &est, &err) ? 1 : 0;
    }
    auto t1 = std::chrono::steady_clock::now();
    full_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / static_cast<double>(scans.size()));
    clf.extractor().extract(scans.front(), clf.policy(), features.data(), &err);
    t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < scans.size(); ++i)
    {
      clf.classifyFeatures(features.data(), &est);
    }
    t1 = std::chrono::steady_clock::now();
    classify_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() /
                          static_cast<double>(scans.size()));
  }
  const double full = medianOf(full_us), cls = medianOf(classify_us);
  std::printf("model %s (%zu classes, %zu features), %zu scans of %s, median of 5 passes\n", model_path.c_str(),
              clf.classes().size(), clf.extractor().size(), scans.size(), source.c_str());
  std::printf("%-44s %10.2f us/scan\n", "beam rules + features + decision list", full);
  std::printf("%-44s %10.2f us/scan\n", "decision list + probabilities only", cls);
  if (!json_path.empty())
  {
    std::ofstream(json_path) << "{\"model\": \"" << model_path << "\", \"scans\": " << scans.size()
                             << ", \"full_us_per_scan\": " << full << ", \"classify_us_per_scan\": " << cls << "}\n";
  }
  return valid > 0 ? 0 : 1;
}
