// evaluate: runs a model over labelled scans (real *.scans.jsonl, a bag, or scans simulated on labelled maps) and
// reports accuracy, per-class precision / recall / support and the confusion matrix.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/evaluation.h"
#include "semantic_places/core/hmm_filter.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/number_format.h"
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
  ConfusionMatrix matrix;  ///< raw (single-scan) labels
  std::size_t invalid = 0;
  std::size_t fov_mismatch = 0;
  std::map<std::string, std::size_t> predicted_unlabelled;  ///< predictions on scans without a label
  // With --hmm: the filtered labels of the same counted scans, and per-scan correctness for the paired tests.
  ConfusionMatrix hard;
  ConfusionMatrix soft;
  std::vector<uint8_t> raw_correct, hard_correct, soft_correct;
  std::size_t moves = 0, stays = 0;
  std::string predictions;  ///< --predictions-out: one JSON object per scan, in sequence order
};

/// Where the filter gets MOVE / STAY from (--hmm).
struct FilterSettings
{
  bool enabled = false;
  HmmModel model;  ///< with the thresholds of --move-threshold / --move-threshold-rad
};

/// One scan of a time-ordered sequence.
struct SequenceItem
{
  const LaserScan* scan = nullptr;
  std::string label;
  std::optional<PoseArray> odom;
  std::optional<PoseArray> pose;
};

/// Classifies one scan; counts it into c->matrix. Returns the truth index when the scan counts, -1 otherwise.
int evaluateScan(const PlaceClassifier& clf, const ClassMap& class_map, const LaserScan& scan, const std::string& label,
                 Counter* c, PlaceEstimate* est)
{
  const double fov = std::abs(scan.angle_increment) * static_cast<double>(scan.size());
  const double trained_fov = clf.scanner().fov;
  if (std::abs(fov - trained_fov) > 0.1 * trained_fov)
  {
    ++c->fov_mismatch;
  }
  std::string err;
  est->label = -1;
  if (!clf.classify(scan, est, &err))
  {
    est->label = -1;
    ++c->invalid;
    return -1;
  }
  const std::string truth = class_map.apply(label);
  const std::string& predicted = clf.classes()[static_cast<std::size_t>(est->label)];
  if (truth == UNLABELLED_CLASS)
  {
    c->matrix.addSkippedUnlabelled();
    ++c->predicted_unlabelled[predicted];
    return -1;
  }
  const int t = c->matrix.indexOf(truth);
  if (t < 0)
  {
    c->matrix.addSkippedUnknownClass();
    return -1;
  }
  c->matrix.add(t, est->label);
  return t;
}

/// The motion between two consecutive scans: from odom when both have it, else from pose, else unknown (NaN).
void stepMotion(const SequenceItem& prev, const SequenceItem& cur, double* dx, double* dy, double* dtheta)
{
  const std::optional<PoseArray>* a = nullptr;
  const std::optional<PoseArray>* b = nullptr;
  if (prev.odom && cur.odom)
  {
    a = &prev.odom;
    b = &cur.odom;
  }
  else if (prev.pose && cur.pose)
  {
    a = &prev.pose;
    b = &cur.pose;
  }
  if (a == nullptr)
  {
    *dx = *dy = *dtheta = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  *dx = (**b)[0] - (**a)[0];
  *dy = (**b)[1] - (**a)[1];
  *dtheta = std::remainder((**b)[2] - (**a)[2], 2.0 * M_PI);
}

/// Class name of index i, or null for -1.
nlohmann::json classOrNull(const std::vector<std::string>& classes, int i)
{
  return i >= 0 && static_cast<std::size_t>(i) < classes.size() ? nlohmann::json(classes[static_cast<std::size_t>(i)])
                                                                : nlohmann::json(nullptr);
}

/// Appends the --predictions-out line of scan i of sequence `sequence` to c->predictions.
void recordPrediction(const std::vector<std::string>& classes, std::size_t sequence, std::size_t i,
                      const std::string& truth, const PlaceEstimate& est, const HmmFilter* hard, const HmmFilter* soft,
                      Counter* c)
{
  nlohmann::json j;
  j["sequence"] = sequence;
  j["index"] = i;
  j["truth"] = truth;
  j["raw"] = classOrNull(classes, est.label);
  j["probabilities"] = est.probabilities;
  if (hard != nullptr && soft != nullptr)
  {
    j["hard"] = classOrNull(classes, hard->mostLikely());
    j["hard_belief"] = hard->belief();
    j["soft"] = classOrNull(classes, soft->mostLikely());
    j["soft_belief"] = soft->belief();
  }
  c->predictions += j.dump() + "\n";
}

/// Classifies a sequence in time order; with the filter on, runs the hard and the soft HMM from a uniform belief.
void evaluateSequence(const PlaceClassifier& clf, const ClassMap& class_map, const FilterSettings& filter,
                      const std::vector<SequenceItem>& items, bool record, std::size_t sequence, Counter* c)
{
  HmmFilter hard(filter.model);
  HmmFilter soft(filter.model);
  for (std::size_t i = 0; i < items.size(); ++i)
  {
    PlaceEstimate est;
    const int truth = evaluateScan(clf, class_map, *items[i].scan, items[i].label, c, &est);
    if (!filter.enabled)
    {
      if (record)
      {
        recordPrediction(clf.classes(), sequence, i, class_map.apply(items[i].label), est, nullptr, nullptr, c);
      }
      continue;
    }
    // The first scan has no previous one: STAY (a symmetric STAY matrix keeps the uniform Bel(xi_0) uniform).
    // Both filters see the same motion, so one decides the number of MOVE predictions for both.
    std::size_t moves = 0;
    if (i > 0)
    {
      double dx = 0.0, dy = 0.0, dtheta = 0.0;
      stepMotion(items[i - 1], items[i], &dx, &dy, &dtheta);
      moves = hard.movesFromMotion(dx, dy, dtheta);
      c->moves += moves;
      c->stays += moves == 0 ? 1 : 0;
    }
    hard.updateSteps(moves, est.label);  // an invalid scan (label -1) only predicts
    soft.updateSoftSteps(
        moves, est.label >= 0 && est.probabilities.size() == filter.model.size() ? est.probabilities.data() : nullptr);
    if (record)
    {
      recordPrediction(clf.classes(), sequence, i, class_map.apply(items[i].label), est, &hard, &soft, c);
    }
    if (truth < 0)
    {
      continue;
    }
    c->hard.add(truth, hard.mostLikely());
    c->soft.add(truth, soft.mostLikely());
    c->raw_correct.push_back(est.label == truth ? 1 : 0);
    c->hard_correct.push_back(hard.mostLikely() == truth ? 1 : 0);
    c->soft_correct.push_back(soft.mostLikely() == truth ? 1 : 0);
  }
}

nlohmann::json testJson(const SignificanceTest& t)
{
  nlohmann::json j;
  j["statistic"] = t.statistic;
  j["p_value"] = t.p_value;
  j["dof"] = t.dof;
  j["valid"] = t.valid;
  return j;
}

/// Raw vs filtered on the same scans: McNemar on paired correctness and the two-sample t test of Rottmann et al.
nlohmann::json significanceJson(const std::vector<uint8_t>& raw, const std::vector<uint8_t>& filtered)
{
  std::size_t raw_only = 0, filtered_only = 0;
  std::vector<double> a, b;
  for (std::size_t i = 0; i < raw.size(); ++i)
  {
    raw_only += raw[i] && !filtered[i] ? 1 : 0;
    filtered_only += filtered[i] && !raw[i] ? 1 : 0;
    a.push_back(raw[i]);
    b.push_back(filtered[i]);
  }
  nlohmann::json j;
  j["mcnemar"] = testJson(mcNemarTest(raw, filtered));
  j["mcnemar"]["raw_only_correct"] = raw_only;
  j["mcnemar"]["filtered_only_correct"] = filtered_only;
  j["mcnemar_exact"] = testJson(mcNemarExactTest(raw_only, filtered_only));
  j["t_test"] = testJson(studentTTest(b, a));  // t > 0: filtered better
  return j;
}

nlohmann::json accuracyOrNull(const ConfusionMatrix& m)
{
  const double a = m.accuracy();
  return std::isfinite(a) ? nlohmann::json(a) : nlohmann::json(nullptr);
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
  args.flag("hmm",
            "filter the labels of each sequence (--scans, --bag) in time order with the model's HMM (Rottmann et al. "
            "Eq. 4, hard labels) and report raw and filtered accuracy with significance tests");
  args.flag("hmm-soft", "like --hmm, but the reported filter uses the classifier's probabilities as a soft label");
  args.option("move-threshold", "M",
              "odometry step (m, from the JSONL odom, else pose) above which the action is MOVE (default: the "
              "model's)");
  args.option("move-threshold-rad", "RAD", "turn (rad) above which the action is MOVE (default: the model's)");
  args.option("move-step", "M",
              "metres of travel per MOVE prediction (0: one MOVE per update above the thresholds, Rottmann et al.) "
              "(default: the model's hmm.move_step_m)");
  args.option("odom-frame", "FRAME", "with --bag and --hmm: odometry from the /tf transforms FRAME -> --base-frame",
              "odom");
  args.option("base-frame", "FRAME", "see --odom-frame", "base_link");
  args.option("predictions-out", "FILE",
              "write one JSON object per scan of the sequences (--scans, --bag) to FILE (atomically): sequence, "
              "index, truth, raw label and probabilities, and with --hmm the hard and soft filtered labels and "
              "beliefs");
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

  FilterSettings filter;
  filter.enabled = args.has("hmm") || args.has("hmm-soft");
  const bool soft_reported = args.has("hmm-soft");
  if (filter.enabled)
  {
    if (!clf.model().hmm)
    {
      return bad(args.get("model") +
                 ": the model has no hmm section (retrain with train --hmm-runs > 0, e.g. "
                 "re-run 'make models')");
    }
    if (!maps.empty())
    {
      return bad("--hmm filters time-ordered sequences (--scans, --bag); --maps draws independent poses");
    }
    filter.model = *clf.model().hmm;
    for (const auto& opt : {std::make_pair("move-threshold", &filter.model.move_threshold_m),
                            std::make_pair("move-threshold-rad", &filter.model.move_threshold_rad),
                            std::make_pair("move-step", &filter.model.move_step_m)})
    {
      if (!args.get(opt.first).empty() && (!args.getDouble(opt.first, opt.second) || !(*opt.second >= 0)))
      {
        return bad(std::string("--") + opt.first + " must be a number >= 0");
      }
    }
  }

  const bool record = args.has("predictions-out");
  std::size_t sequence = 0;
  Counter c;
  c.matrix = ConfusionMatrix(clf.classes());
  c.hard = ConfusionMatrix(clf.classes());
  c.soft = ConfusionMatrix(clf.classes());
  for (const auto& path : scan_files)
  {
    ScanSequence seq;
    if (!readScanSequence(path, &seq, &err))
    {
      return bad(err);
    }
    std::vector<SequenceItem> items;
    for (const auto& e : seq.entries)
    {
      items.push_back({&e.scan, e.label, e.odom, e.pose});
    }
    evaluateSequence(clf, class_map, filter, items, record, sequence++, &c);
  }
  for (const auto& path : bags)
  {
    std::vector<StampedScan> scans;
    if (!readScansFromBag(path, args.get("topic"), &scans, &err, args.get("label-topic")))
    {
      return bad(err);
    }
    // Odometry from the bag's odom -> base_link transforms (what the PlaceClassifier nodelet reads from tf);
    // without them every step is MOVE.
    if (filter.enabled && readOdometryFromBag(path, args.get("odom-frame"), args.get("base-frame"), &scans, &err) < 0)
    {
      return bad(err);
    }
    std::vector<SequenceItem> items;
    for (const auto& s : scans)
    {
      items.push_back({&s.scan, s.label, s.odom, std::nullopt});
    }
    evaluateSequence(clf, class_map, filter, items, record, sequence++, &c);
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
      PlaceEstimate est;
      evaluateScan(clf, class_map, s.scan, s.class_name, &c, &est);
    }
  }

  // The filtered labels are of the same scans: the same ones are left out.
  for (ConfusionMatrix* m : {&c.hard, &c.soft})
  {
    m->addSkippedUnlabelled(c.matrix.skippedUnlabelled());
    m->addSkippedUnknownClass(c.matrix.skippedUnknownClass());
  }
  // The reported matrix: the filtered one with --hmm (hard) / --hmm-soft, else the raw one.
  const ConfusionMatrix& reported = !filter.enabled ? c.matrix : (soft_reported ? c.soft : c.hard);
  nlohmann::json j = nlohmann::json::parse(toJson(reported));
  j["skipped"]["invalid_scan"] = c.invalid;
  j["model"] = args.get("model");
  j["predicted_on_unlabelled"] = c.predicted_unlabelled;
  if (filter.enabled)
  {
    j["raw_accuracy"] = accuracyOrNull(c.matrix);
    j["filtered_accuracy"] = accuracyOrNull(reported);
    j["significance"] = significanceJson(c.raw_correct, soft_reported ? c.soft_correct : c.hard_correct);
    nlohmann::json h;
    h["reported"] = soft_reported ? "soft" : "hard";
    h["move_threshold_m"] = filter.model.move_threshold_m;
    h["move_threshold_rad"] = filter.model.move_threshold_rad;
    h["move_step_m"] = filter.model.move_step_m;
    h["steps_move"] = c.moves;
    h["steps_stay"] = c.stays;
    h["raw_confusion"] = nlohmann::json::parse(toJson(c.matrix))["confusion"];
    h["hard"]["accuracy"] = accuracyOrNull(c.hard);
    h["hard"]["confusion"] = nlohmann::json::parse(toJson(c.hard))["confusion"];
    h["hard"]["significance"] = significanceJson(c.raw_correct, c.hard_correct);
    h["soft"]["accuracy"] = accuracyOrNull(c.soft);
    h["soft"]["confusion"] = nlohmann::json::parse(toJson(c.soft))["confusion"];
    h["soft"]["significance"] = significanceJson(c.raw_correct, c.soft_correct);
    j["hmm"] = h;
  }
  const std::string json_text = j.dump(2) + "\n";
  if (args.has("json-out") && !writeFileAtomic(args.get("json-out"), json_text, &err))
  {
    std::cerr << "evaluate: error: " << err << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  if (record && !writeFileAtomic(args.get("predictions-out"), c.predictions, &err))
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
    if (filter.enabled)
    {
      std::cout << "raw (single scans):\n";
    }
    printTable(c.matrix, std::cout);
    if (filter.enabled)
    {
      std::cout << "\nHMM-filtered (" << (soft_reported ? "soft" : "hard") << " labels):\n";
      printTable(reported, std::cout);
      std::cout << "\n";
      const auto line = [&c](const char* name, const ConfusionMatrix& m, const std::vector<uint8_t>& correct)
      {
        const nlohmann::json sig = significanceJson(c.raw_correct, correct);
        std::cout << std::fixed << std::setprecision(2) << name << ": raw " << 100.0 * c.matrix.accuracy()
                  << " % -> filtered " << 100.0 * m.accuracy() << " % on " << m.total() << " scans; McNemar chi2 "
                  << sig["mcnemar"]["statistic"].get<double>() << " p = " << std::scientific << std::setprecision(3)
                  << sig["mcnemar"]["p_value"].get<double>() << " (raw only right "
                  << sig["mcnemar"]["raw_only_correct"].get<std::size_t>() << ", filtered only right "
                  << sig["mcnemar"]["filtered_only_correct"].get<std::size_t>()
                  << "); t test p = " << sig["t_test"]["p_value"].get<double>() << std::defaultfloat << "\n";
      };
      line("hmm hard", c.hard, c.hard_correct);
      line("hmm soft", c.soft, c.soft_correct);
      std::cout << "predictions: " << c.moves << " MOVE, " << c.stays << " STAY ("
                << (filter.model.move_step_m > 0
                        ? "one MOVE per " + formatShortestDouble(filter.model.move_step_m) + " m travelled"
                        : "one MOVE per update above " + formatShortestDouble(filter.model.move_threshold_m) +
                              " m or " + formatShortestDouble(filter.model.move_threshold_rad) + " rad")
                << ")\n";
    }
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
