// vision_experiment: Rottmann et al. (AAAI 2005), "Improvement Obtained by Combining Laser and Vision Data",
// reproduced on generated buildings. Simulated 360 deg scans at poses sampled over the labelled free cells of the
// training worlds, each with a simulated panoramic vision observation (8 images, object counts per type) drawn in
// the same world at the same pose; one decision list trained on the laser features only, one on laser + vision
// counts; both evaluated on scans and panoramas simulated in other worlds; per-class error for both.
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <semantic_places/ObjectDetections.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/decision_list.h"
#include "semantic_places/core/evaluation.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/panoramic_counts.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/place_model.h"
#include "semantic_places/core/run_simulator.h"
#include "semantic_places/core/scan_sequence.h"
#include "semantic_places/core/scan_simulator.h"
#include "semantic_places/core/training.h"
#include "tool_common.h"

using namespace semantic_places;
using tools::ArgParser;

namespace
{
struct Examples
{
  Dataset laser;   // laser features only
  Dataset vision;  // laser features + vision counts
};

std::string joined(const std::vector<std::string>& v)
{
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    s += (i ? "," : "") + v[i];
  }
  return s;
}

/// Simulates n labelled examples in one world folder; appends those of the wanted classes.
bool simulateWorld(const std::string& dir, std::size_t n, uint64_t seed, const ScanSimulatorConfig& sensor,
                   const SamplingOptions& sampling, const PanoramaSimulation& pano,
                   const std::vector<std::string>& types, const LaserFeatureExtractor& extractor, Examples* out,
                   std::string* error)
{
  LabelledMap map;
  if (!LabelledMap::load(dir + "/map.yaml", &map, error))
  {
    return false;
  }
  World world;
  if (!readWorld(dir, &world, error))
  {
    return false;
  }
  ExtrudedWorld extruded;
  if (!extruded.setup(world, pano.extrusion, error))
  {
    *error = dir + ": " + *error;
    return false;
  }
  ScanSimulator sim;
  if (!sim.setup(map, sensor, error))
  {
    *error = dir + ": " + *error;
    return false;
  }
  SamplingOptions opts = sampling;
  for (const std::string& c : out->laser.class_names)
  {
    const int id = map.classIdOf(c);
    if (id > 0)
    {
      opts.class_ids.push_back(id);
    }
  }
  std::mt19937_64 rng(seed);
  std::vector<SimulatedSample> samples;
  if (!sim.sampleLabelled(n, opts, &rng, &samples, error))
  {
    *error = dir + ": " + *error;
    return false;
  }
  std::vector<const LaserScan*> scans;
  for (const auto& s : samples)
  {
    scans.push_back(&s.scan);
  }
  std::vector<float> features;
  std::vector<uint8_t> valid;
  ScanPolicy policy;
  policy.max_range = sensor.max_range;
  extractAll(scans, extractor, policy, 2, &features, &valid);
  std::mt19937_64 vision_rng(seed ^ 0x9e3779b97f4a7c15ULL);
  const std::size_t F = extractor.size();
  std::vector<float> row(F + types.size());
  for (std::size_t i = 0; i < samples.size(); ++i)
  {
    const auto& s = samples[i];
    // The panorama is drawn for every sample (valid or not) so the vision stream does not depend on the scans.
    const std::vector<float> counts = simulatePanorama(world, extruded, s.x, s.y, s.theta, pano, types, &vision_rng);
    const auto it = std::find(out->laser.class_names.begin(), out->laser.class_names.end(), s.class_name);
    if (!valid[i] || it == out->laser.class_names.end())
    {
      continue;
    }
    const int label = static_cast<int>(it - out->laser.class_names.begin());
    std::copy(features.begin() + static_cast<std::ptrdiff_t>(i * F),
              features.begin() + static_cast<std::ptrdiff_t>((i + 1) * F), row.begin());
    std::copy(counts.begin(), counts.end(), row.begin() + static_cast<std::ptrdiff_t>(F));
    out->laser.add(row.data(), label);
    out->vision.add(row.data(), label);
  }
  return true;
}

/**
 * One example per labelled scan of a simulate_run bag (scans and labels from its side-car RUN.scans.jsonl), with
 * the counts of a PanoramaAccumulator fed with the bag's /camera/objects frames up to the scan's stamp (scans
 * before the first full observation are left out): the observation a fixed camera gives the PlaceClassifier
 * nodelet at run time.
 */
bool examplesFromRun(const std::string& bag_path, const PanoramaConfig& pc, const LaserFeatureExtractor& extractor,
                     const ScanPolicy& policy, Examples* out, std::string* error)
{
  std::string sidecar = bag_path;
  if (sidecar.size() > 4 && sidecar.compare(sidecar.size() - 4, 4, ".bag") == 0)
  {
    sidecar.resize(sidecar.size() - 4);
  }
  sidecar += ".scans.jsonl";
  ScanSequence seq;
  if (!readScanSequence(sidecar, &seq, error))
  {
    return false;
  }
  std::vector<std::pair<double, std::vector<CountedDetection>>> frames;
  try
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery("/camera/objects")))
    {
      const auto msg = m.instantiate<semantic_places::ObjectDetections>();
      if (msg)
      {
        std::vector<CountedDetection> d;
        for (const auto& o : msg->detections)
        {
          d.push_back({o.type, o.score});
        }
        frames.emplace_back(msg->header.stamp.toSec(), std::move(d));
      }
    }
  }
  catch (const std::exception& e)
  {
    *error = bag_path + ": " + e.what();
    return false;
  }
  if (frames.empty())
  {
    *error = bag_path + ": no /camera/objects (record the run with simulate_run --camera)";
    return false;
  }
  PanoramaAccumulator acc(pc);
  std::size_t next = 0;
  const std::size_t F = extractor.size();
  std::vector<float> row(F + pc.types.size());
  for (const ScanEntry& e : seq.entries)
  {
    while (next < frames.size() && frames[next].first <= e.t + 1e-9)
    {
      acc.addFrame(frames[next].first, frames[next].second);
      ++next;
    }
    const auto it = std::find(out->laser.class_names.begin(), out->laser.class_names.end(), e.label);
    if (!acc.ready() || it == out->laser.class_names.end())
    {
      continue;
    }
    std::string err;
    if (!extractor.extract(e.scan, policy, row.data(), &err))
    {
      continue;
    }
    const std::vector<float> counts = acc.counts();
    std::copy(counts.begin(), counts.end(), row.begin() + static_cast<std::ptrdiff_t>(F));
    const int label = static_cast<int>(it - out->laser.class_names.begin());
    out->laser.add(row.data(), label);
    out->vision.add(row.data(), label);
  }
  return true;
}

ConfusionMatrix evaluate(const DecisionList& list, const Dataset& test)
{
  ConfusionMatrix m(test.class_names);
  for (std::size_t i = 0; i < test.size(); ++i)
  {
    m.add(test.labels[i], list.classify(test.row(i)));
  }
  return m;
}

double classError(const ConfusionMatrix& m, std::size_t k)
{
  const std::size_t n = m.support(k);
  return n == 0 ? std::nan("") : 1.0 - static_cast<double>(m.count(k, k)) / static_cast<double>(n);
}
}  // namespace

int main(int argc, char** argv)
{
  ArgParser args("vision_experiment",
                 "Rottmann et al. 2005, laser vs laser + vision: trains both decision lists on scans and simulated "
                 "panoramic object counts of generated worlds (generate_world folders) and reports per-class error "
                 "on other worlds.");
  args.option("worlds", "DIR", "training world folders (generate_world --out): simulated panoramas", "", true);
  args.option("test-worlds", "DIR", "test world folders", "", true);
  args.option("runs", "RUN.bag",
              "instead of --worlds: simulate_run --camera bags (with their .scans.jsonl); counts of /camera/objects "
              "over --vision-mode",
              "", true);
  args.option("test-runs", "RUN.bag", "instead of --test-worlds: test bags", "", true);
  args.option("vision-mode", "MODE", "for --runs: 'time_window' (fixed camera) or 'images'", "time_window");
  args.option("window", "S", "for --runs: seconds of the time window", "3");
  args.flag("balance", "for --runs: train on at most as many examples per class as the rarest class has (seeded)");
  args.option("classes", "a,b", "classes", "corridor,doorway,office,kitchen,lab,meeting");
  args.option("types", "a,b", "object types counted (vision features)",
              "monitor,coffee_machine,sink,microwave,whiteboard,projector,oscilloscope,person");
  args.option("samples", "N", "training examples per world", "3000");
  args.option("test-samples", "N", "test examples per world", "1500");
  args.option("images", "N", "images per panorama (Rottmann: 8)", "8");
  args.option("camera-fov", "DEG", "horizontal field of view of one image", "60");
  args.option("camera-range", "M", "max detection range", "6");
  args.option("miss-rate", "P", "probability that a visible object is missed", "0.1");
  args.option("false-alarms", "R", "false alarms per image (Poisson mean)", "0.05");
  args.option("rounds", "T", "maximum boosting rounds per binary classifier", "200");
  args.option("weak", "KIND", "weak classifiers of the laser features: threshold (Eq. 1) or interval (Eq. 2)",
              "threshold");
  args.option("seed", "N", "seed", "1");
  args.option("out-dir", "DIR", "write laser_only.yaml, laser_vision.yaml and results.json here", "");
  if (int code = 0; !args.parse(argc, argv, &code))
  {
    return code;
  }
  auto bad = [](const std::string& m)
  {
    std::cerr << "vision_experiment: " << m << std::endl;
    return tools::EXIT_BAD_INPUT;
  };
  long long samples = 0, test_samples = 0, images = 0, rounds = 0, seed = 0;
  double fov_deg = 0, range = 0, miss = 0, fa = 0;
  if (!args.getInt("samples", &samples) || !args.getInt("test-samples", &test_samples) ||
      !args.getInt("images", &images) || !args.getInt("rounds", &rounds) || !args.getInt("seed", &seed) ||
      !args.getDouble("camera-fov", &fov_deg) || !args.getDouble("camera-range", &range) ||
      !args.getDouble("miss-rate", &miss) || !args.getDouble("false-alarms", &fa))
  {
    return tools::EXIT_BAD_INPUT;
  }
  if (samples < 10 || test_samples < 10 || images < 1 || rounds < 1 || !(fov_deg > 0 && fov_deg <= 360) ||
      !(range > 0) || !(miss >= 0 && miss <= 1) || !(fa >= 0))
  {
    return bad(
        "--samples/--test-samples >= 10, --images >= 1, --rounds >= 1, 0 < --camera-fov <= 360, "
        "--camera-range > 0, --miss-rate in [0, 1], --false-alarms >= 0");
  }
  const std::string weak = args.get("weak");
  if (weak != "threshold" && weak != "interval")
  {
    return bad("--weak must be 'threshold' or 'interval'");
  }
  const bool from_runs = args.has("runs") || args.has("test-runs");
  if (from_runs ? (!args.has("runs") || !args.has("test-runs") || args.has("worlds") || args.has("test-worlds"))
                : (!args.has("worlds") || !args.has("test-worlds")))
  {
    return bad("give --worlds and --test-worlds, or --runs and --test-runs");
  }
  PanoramaConfig run_pc;
  run_pc.images = static_cast<int>(images);
  if (!parsePanoramaMode(args.get("vision-mode"), &run_pc.mode) || !args.getDouble("window", &run_pc.window))
  {
    return bad("--vision-mode must be 'time_window' or 'images', --window a number");
  }
  const std::vector<std::string> classes = tools::splitList(args.get("classes"));
  const std::vector<std::string> types = tools::splitList(args.get("types"));
  if (classes.size() < 2 || types.empty())
  {
    return bad("need at least 2 classes and 1 type");
  }

  ScanSimulatorConfig sensor;
  sensor.fov = 2 * M_PI;
  sensor.beams = 360;
  sensor.max_range = 20.0;
  SamplingOptions sampling;
  sampling.robot_radius = 0.3;
  sampling.balance_classes = true;
  PanoramaSimulation pano;
  pano.images = static_cast<int>(images);
  pano.camera.fov = fov_deg * M_PI / 180.0;
  pano.camera.max_range = range;
  pano.camera.miss_rate = miss;
  pano.camera.false_alarm_rate = fa;
  LaserFeatureExtractor extractor;

  auto fresh = [&]()
  {
    Examples e;
    e.laser.class_names = classes;
    e.vision.class_names = classes;
    e.laser.feature_names = extractor.names();
    e.vision.feature_names = extractor.names();
    for (const auto& t : types)
    {
      e.laser.feature_names.push_back(visionFeatureName(t));
      e.vision.feature_names.push_back(visionFeatureName(t));
    }
    return e;
  };
  std::string err;
  Examples train = fresh();
  Examples test = fresh();
  const auto t0 = std::chrono::steady_clock::now();
  uint64_t s = static_cast<uint64_t>(seed);
  run_pc.types = types;
  if (from_runs && !run_pc.validate(&err))
  {
    return bad(err);
  }
  ScanPolicy run_policy;
  run_policy.max_range = sensor.max_range;
  for (const auto& bag : args.getAll("runs"))
  {
    std::cout << "vision_experiment: training examples from " << bag << std::endl;
    if (!examplesFromRun(bag, run_pc, extractor, run_policy, &train, &err))
    {
      return bad(err);
    }
  }
  for (const auto& bag : args.getAll("test-runs"))
  {
    std::cout << "vision_experiment: test examples from " << bag << std::endl;
    if (!examplesFromRun(bag, run_pc, extractor, run_policy, &test, &err))
    {
      return bad(err);
    }
  }
  for (const auto& dir : args.getAll("worlds"))
  {
    std::cout << "vision_experiment: simulating " << samples << " training examples in " << dir << std::endl;
    if (!simulateWorld(dir, static_cast<std::size_t>(samples), s++, sensor, sampling, pano, types, extractor, &train,
                       &err))
    {
      return bad(err);
    }
  }
  for (const auto& dir : args.getAll("test-worlds"))
  {
    std::cout << "vision_experiment: simulating " << test_samples << " test examples in " << dir << std::endl;
    if (!simulateWorld(dir, static_cast<std::size_t>(test_samples), 1000 + s++, sensor, sampling, pano, types,
                       extractor, &test, &err))
    {
      return bad(err);
    }
  }
  if (args.has("balance"))
  {
    // Runs are mostly corridor; keep a seeded random subset of min-class size per class.
    std::vector<std::vector<std::size_t>> rows(classes.size());
    for (std::size_t i = 0; i < train.laser.size(); ++i)
    {
      rows[static_cast<std::size_t>(train.laser.labels[i])].push_back(i);
    }
    std::size_t n_min = train.laser.size();
    for (const auto& r : rows)
    {
      n_min = std::min(n_min, r.size());
    }
    std::mt19937_64 rng(static_cast<uint64_t>(seed));
    Examples balanced = fresh();
    for (auto& r : rows)
    {
      std::shuffle(r.begin(), r.end(), rng);
      r.resize(n_min);
      std::sort(r.begin(), r.end());
      for (const std::size_t i : r)
      {
        balanced.laser.add(train.laser.row(i), train.laser.labels[i]);
        balanced.vision.add(train.vision.row(i), train.vision.labels[i]);
      }
    }
    train = std::move(balanced);
    std::cout << "vision_experiment: balanced to " << n_min << " training examples per class" << std::endl;
  }
  // The laser-only dataset keeps the vision columns but masks them (all zero), so both lists see the same rows.
  maskFeatures({VISION_FEATURE_PREFIX}, &train.laser);
  maskFeatures({VISION_FEATURE_PREFIX}, &test.laser);
  for (std::size_t k = 0; k < classes.size(); ++k)
  {
    const auto n = std::count(train.laser.labels.begin(), train.laser.labels.end(), static_cast<int>(k));
    if (n == 0)
    {
      return bad("class '" + classes[k] + "' has no training example in the worlds");
    }
  }

  DecisionListConfig config;
  config.boosting.max_rounds = static_cast<int>(rounds);
  config.boosting.threads = 2;
  config.boosting.seed = static_cast<uint64_t>(seed);
  config.boosting.progress_every = 0;
  config.boosting.interval_all_features = weak == "interval";
  // Rottmann et al.: Eq. 2 (interval) weak classifiers only for the vision features.
  config.boosting.interval_features.assign(extractor.size() + types.size(), 0);
  for (std::size_t f = extractor.size(); f < extractor.size() + types.size(); ++f)
  {
    config.boosting.interval_features[f] = 1;
  }
  config.order_selection = OrderSelection::HEURISTIC;

  std::cout << "vision_experiment: training laser-only on " << train.laser.size() << " examples" << std::endl;
  const DecisionList laser_list = DecisionList::train(train.laser, Dataset(), config);
  std::cout << "vision_experiment: training laser + vision" << std::endl;
  const DecisionList vision_list = DecisionList::train(train.vision, Dataset(), config);
  const ConfusionMatrix cm_laser = evaluate(laser_list, test.laser);
  const ConfusionMatrix cm_vision = evaluate(vision_list, test.vision);

  std::ostringstream table;
  table << "| class | test examples | error laser [%] | error laser + vision [%] |\n|---|---|---|---|\n";
  nlohmann::json j;
  j["classes"] = classes;
  j["types"] = types;
  for (std::size_t k = 0; k < classes.size(); ++k)
  {
    const double el = 100.0 * classError(cm_laser, k);
    const double ev = 100.0 * classError(cm_vision, k);
    table << "| " << classes[k] << " | " << cm_laser.support(k) << " | " << std::fixed << std::setprecision(1) << el
          << " | " << ev << " |\n";
    j["per_class"][classes[k]]["support"] = cm_laser.support(k);
    j["per_class"][classes[k]]["error_laser"] = el;
    j["per_class"][classes[k]]["error_vision"] = ev;
  }
  table << "| all | " << cm_laser.total() << " | " << std::fixed << std::setprecision(1)
        << 100.0 * (1.0 - cm_laser.accuracy()) << " | " << 100.0 * (1.0 - cm_vision.accuracy()) << " |\n";
  j["error_laser"] = 100.0 * (1.0 - cm_laser.accuracy());
  j["error_vision"] = 100.0 * (1.0 - cm_vision.accuracy());
  j["train_examples"] = train.laser.size();
  j["test_examples"] = test.laser.size();
  j["confusion_laser"] = nlohmann::json::parse(toJson(cm_laser));
  j["confusion_vision"] = nlohmann::json::parse(toJson(cm_vision));
  std::cout << table.str();
  std::cout << "vision_experiment: " << std::fixed << std::setprecision(1)
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s" << std::endl;

  const std::string out_dir = args.get("out-dir");
  if (!out_dir.empty())
  {
    auto save = [&](const DecisionList& list, bool vision, const std::string& name)
    {
      PlaceModel m;
      m.created_by = "semantic_places vision_experiment";
      m.classifier = list;
      m.classes = list.classes();
      m.feature_set_id = extractor.featureSetId();
      m.feature_version = LaserFeatureExtractor::VERSION;
      m.feature_names = train.vision.feature_names;
      m.vision_types = types;
      if (!vision && list.requiredFeatures() <= static_cast<int>(extractor.size()))
      {
        // Trained with the counts masked: a plain laser model that needs no camera.
        m.feature_names = extractor.names();
        m.vision_types.clear();
      }
      m.feature_config = extractor.config().toKeyValues();
      m.scanner = scannerToModel(sensor, sampling.robot_radius);
      m.training = {{"worlds", joined(args.getAll("worlds"))},
                    {"runs", joined(args.getAll("runs"))},
                    {"vision", vision ? "counts" : "masked"},
                    {"vision_mode", from_runs ? panoramaModeName(run_pc.mode) : "images"},
                    {"vision_images", std::to_string(images)},
                    {"vision_window", from_runs ? args.get("window") : ""},
                    {"seed", std::to_string(seed)}};
      return savePlaceModel(out_dir + "/" + name, m, &err);
    };
    if (!save(laser_list, false, "laser_only.yaml") || !save(vision_list, true, "laser_vision.yaml") ||
        !writeFileAtomic(out_dir + "/results.json", j.dump(2) + "\n", &err) ||
        !writeFileAtomic(out_dir + "/results.md", table.str(), &err))
    {
      std::cerr << "vision_experiment: " << err << std::endl;
      return tools::EXIT_FAILURE_OTHER;
    }
  }
  return tools::EXIT_OK;
}
