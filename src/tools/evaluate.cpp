// evaluate: runs a model over labelled scans (real *.scans.jsonl, a bag, or scans simulated on labelled maps) and
// reports accuracy, per-class precision / recall / support and the confusion matrix.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/evaluation.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/scan_sequence.h"
#include "semantic_places/core/scan_simulator.h"
#include "semantic_places/core/training.h"
#include "semantic_places/ros/bag_reader.h"
#include "tool_common.h"

using namespace semantic_places;
using tools::ArgParser;

namespace
{
struct Counter
{
  ConfusionMatrix matrix;
  std::size_t invalid = 0;
  std::size_t fov_mismatch = 0;
  std::map<std::string, std::size_t> predicted_unlabelled;  ///< predictions on scans without a label
};

void evaluateScan(const PlaceClassifier& clf, const ClassMap& class_map, const LaserScan& scan,
                  const std::string& label, Counter* c)
{
  const double fov = std::abs(scan.angle_increment) * static_cast<double>(scan.size());
  const double trained_fov = clf.scanner().fov;
  if (std::abs(fov - trained_fov) > 0.1 * trained_fov)
  {
    ++c->fov_mismatch;
  }
  PlaceEstimate est;
  std::string err;
  if (!clf.classify(scan, &est, &err))
  {
    ++c->invalid;
    return;
  }
  const std::string truth = class_map.apply(label);
  const std::string& predicted = clf.classes()[static_cast<std::size_t>(est.label)];
  if (truth == UNLABELLED_CLASS)
  {
    c->matrix.addSkippedUnlabelled();
    ++c->predicted_unlabelled[predicted];
    return;
  }
  if (c->matrix.indexOf(truth) < 0)
  {
    c->matrix.addSkippedUnknownClass();
    return;
  }
  c->matrix.add(truth, predicted);
}
}  // namespace

int main(int argc, char** argv)
{
  ArgParser args("evaluate",
                 "Evaluates a place model on labelled scans: real sequences (--scans), a bag (--bag), or "
                 "scans simulated on labelled maps with the model's scanner (--maps).");
  args.option("model", "MODEL.yaml", "model written by train", "", false, true);
  args.option("scans", "S.jsonl", "labelled scan sequences (*.scans.jsonl)", "", true);
  args.option("bag", "B.bag", "ROS bags with sensor_msgs/LaserScan (and ground truth on --label-topic)", "", true);
  args.option("topic", "TOPIC", "scan topic in the bags (default: every LaserScan topic)");
  args.option("label-topic", "TOPIC",
              "ground-truth semantic_places/PlaceClassification topic in the bags ('' for none: predictions are "
              "only counted)",
              "/ground_truth/place");
  args.option("maps", "MAP.yaml", "labelled maps to simulate scans in", "", true);
  args.option("samples", "N", "scans to simulate per map (--maps)", "2000");
  args.option("seed", "N", "seed of the simulation (--maps)", "1");
  args.option("class-map", "MAP", "rename the ground-truth classes first: 'office=room,...'");
  args.flag("json", "print one JSON object instead of the tables");
  args.option("json-out", "FILE", "also write the JSON object to FILE (atomically)");
  int code = 0;
  if (!args.parse(argc, argv, &code))
  {
    return code;
  }
  const auto bad = [](const std::string& msg)
  {
    std::cerr << "evaluate: error: " << msg << "\n";
    return tools::EXIT_BAD_INPUT;
  };
  std::string err;
  PlaceClassifier clf;
  if (!PlaceClassifier::load(args.get("model"), &clf, &err))
  {
    return bad(err);
  }
  ClassMap class_map;
  if (args.has("class-map") && !ClassMap::fromArgument(args.get("class-map"), &class_map, &err))
  {
    return bad("--class-map: " + err);
  }
  const auto scan_files = args.getAll("scans");
  const auto bags = args.getAll("bag");
  const auto maps = args.getAll("maps");
  if (scan_files.empty() && bags.empty() && maps.empty())
  {
    return bad("give --scans, --bag or --maps");
  }
  long long samples = 0, seed = 0;
  if (!args.getInt("samples", &samples) || !args.getInt("seed", &seed))
  {
    return tools::EXIT_BAD_INPUT;
  }
  if (samples < 1)
  {
    return bad("--samples must be >= 1");
  }

  Counter c;
  c.matrix = ConfusionMatrix(clf.classes());
  for (const auto& path : scan_files)
  {
    ScanSequence seq;
    if (!readScanSequence(path, &seq, &err))
    {
      return bad(err);
    }
    for (const auto& e : seq.entries)
    {
      evaluateScan(clf, class_map, e.scan, e.label, &c);
    }
  }
  for (const auto& path : bags)
  {
    std::vector<StampedScan> scans;
    if (!readScansFromBag(path, args.get("topic"), &scans, &err, args.get("label-topic")))
    {
      return bad(err);
    }
    for (const auto& s : scans)
    {
      evaluateScan(clf, class_map, s.scan, s.label, &c);
    }
  }
  for (std::size_t m = 0; m < maps.size(); ++m)
  {
    LabelledMap map;
    if (!LabelledMap::load(maps[m], &map, &err))
    {
      return bad(err);
    }
    ScanSimulator sim;
    if (!sim.setup(map, clf.scanner(), &err))
    {
      return bad(maps[m] + ": " + err);
    }
    SamplingOptions options;
    options.robot_radius = clf.robotRadius();
    std::mt19937_64 rng(static_cast<uint64_t>(seed) + 7919 * m);
    std::vector<SimulatedSample> sim_samples;
    if (!sim.sampleLabelled(static_cast<std::size_t>(samples), options, &rng, &sim_samples, &err))
    {
      return bad(maps[m] + ": " + err);
    }
    for (const auto& s : sim_samples)
    {
      evaluateScan(clf, class_map, s.scan, s.class_name, &c);
    }
  }

  nlohmann::json j = nlohmann::json::parse(toJson(c.matrix));
  j["skipped"]["invalid_scan"] = c.invalid;
  j["model"] = args.get("model");
  j["predicted_on_unlabelled"] = c.predicted_unlabelled;
  const std::string json_text = j.dump(2) + "\n";
  if (args.has("json-out") && !writeFileAtomic(args.get("json-out"), json_text, &err))
  {
    std::cerr << "evaluate: error: " << err << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  if (args.has("json"))
  {
    std::cout << json_text;
  }
  else
  {
    printTable(c.matrix, std::cout);
    std::cout << "skipped: " << c.matrix.skippedUnlabelled() << " unlabelled, " << c.matrix.skippedUnknownClass()
              << " of classes the model lacks, " << c.invalid << " without a valid beam\n";
    if (!c.predicted_unlabelled.empty())
    {
      std::cout << "predictions on unlabelled scans:";
      for (const auto& kv : c.predicted_unlabelled)
      {
        std::cout << " " << kv.first << " " << kv.second;
      }
      std::cout << "\n";
    }
  }
  if (c.fov_mismatch > 0)
  {
    std::cerr << "evaluate: warning: " << c.fov_mismatch << " scans have a field of view more than 10 % away from the "
              << clf.scanner().fov * 180.0 / M_PI
              << " deg the model was trained for; retrain with the robot's own --fov and --beams\n";
  }
  return tools::EXIT_OK;
}
