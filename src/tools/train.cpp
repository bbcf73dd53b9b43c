// train: simulates scans on labelled maps (Rottmann et al. trained on scans simulated in the building's map) and/or
// takes labelled real scans, extracts the laser features, trains the AdaBoost decision list and writes the model.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/decision_list.h"
#include "semantic_places/core/hmm_filter.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/place_model.h"
#include "semantic_places/core/polygon_labels.h"
#include "semantic_places/core/scan_sequence.h"
#include "semantic_places/core/training.h"
#include "tool_common.h"

using namespace semantic_places;
using tools::ArgParser;

namespace
{
double secondsSince(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string joined(const std::vector<std::string>& v, const char* sep = ",")
{
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    s += (i ? sep : "") + v[i];
  }
  return s;
}
}  // namespace

int main(int argc, char** argv)
{
  ArgParser args("train",
                 "Trains the laser place classifier (AdaBoost decision list) and writes a model file.\n"
                 "Examples come from scans simulated on labelled maps (--maps) and/or labelled real scans "
                 "(--scans).");
  args.option("maps", "MAP.yaml", "labelled maps (map_server YAML with a labels section) to simulate scans in", "",
              true);
  args.option("polygons", "ROOMS.yaml",
              "label the single --maps map with these named polygons first (as label_map does; the map's own "
              "labels are replaced)");
  args.option("scans", "S.jsonl", "labelled scan sequences (*.scans.jsonl) to add as examples", "", true);
  args.option("out", "MODEL.yaml", "model file to write", "", false, true);
  args.option("classes", "a,b,c",
              "classes to learn, in this order (default: every class of the data after --class-map)");
  args.option("class-map", "MAP", "rename classes first: 'office=room,kitchen=room', a YAML file or '{a: b}'");
  args.option("seed", "N", "seed of sampling and of the validation split", "1");
  args.option("samples", "N", "scans to simulate over all maps, shared by labelled area (Rottmann: 38,500)", "38500");
  args.option("fov", "DEG", "scanner field of view, degrees (the robot's own scanner!)", "360");
  args.option("beams", "N", "scanner beam count", "360");
  args.option("max-range", "M", "scanner max range L_max, metres (also the beam rules' L_max at run time)", "20");
  // Defaults measured on real scans (dev/experiments/intel_transfer.md): noise 0 and a 0.35 m radius transfer best.
  args.option("noise", "M", "Gaussian range noise of the simulated scans, metres", "0");
  args.option("robot-radius", "M", "clearance of sampled poses to the nearest obstacle, metres", "0.35");
  args.flag("balance", "simulate equal numbers of scans per class (default: in proportion to area)");
  args.option("clutter", "D",
              "augmentation: random rectangular obstacles per m^2 drawn into the free cells of --clutter-classes "
              "before simulating (0 = off; the maps lack furniture the real robot sees)",
              "0");
  args.option("clutter-size", "MIN,MAX", "side lengths of the clutter obstacles, metres", "0.1,0.6");
  args.option("clutter-classes", "a,b", "classes (after --class-map) that get clutter", "room");
  args.option("clutter-realisations", "K", "independent clutter draws per map (the samples are split among them)", "1");
  args.option("dropout", "P", "augmentation: probability that a simulated beam reports no return (0 = off)", "0");
  args.option("exclude-features", "P1,P2",
              "feature name prefixes to leave out of training, e.g. 'B8_,S_' (the model still computes them)", "");
  args.option("rounds", "T", "maximum boosting rounds per binary classifier", "500");
  args.flag("fixed-rounds", "keep all rounds instead of T at the minimum of the validation error");
  args.option("order", "ORDER", "decision-list order: 'heuristic', 'exhaustive' or the class names 'a,b,c'",
              "heuristic");
  args.option("weak", "KIND",
              "weak classifiers: 'threshold' (Eq. 1, the paper's choice for laser features) or 'interval' (Eq. 2, "
              "a superset; +0.6 to +6 points on real scans, twice the training time)",
              "interval");
  args.option("histogram-bins", "B",
              "0: exact presorted stump search (Viola-Jones); 2..256: quantile-binned search, faster, exact for "
              "features with at most B distinct values",
              "0");
  args.option("validation-fraction", "F", "share of each class held out to choose T, the order and calibration",
              "0.25");
  args.option("threads", "N", "worker threads", "2");
  args.option("dump-features", "F.csv",
              "also write the examples as CSV (a 'label' column, then one column per feature), e.g. for "
              "bench_boosting --csv");
  args.option("hmm-runs", "N",
              "HMM (Rottmann Eq. 4) MOVE transitions: simulated 20-50 cm forward steps per map from random free "
              "labelled poses (the paper: 1,000); 0 = no hmm section. Needs --maps",
              "1000");
  args.option("hmm-step", "MIN,MAX", "length of the simulated MOVE steps, metres", "0.2,0.5");
  args.option("hmm-transitions", "HOW",
              "how the MOVE steps are sampled: 'paths' (ours: consecutive positions along shortest paths between "
              "random free labelled cells, --hmm-paths per map) or 'random' (Rottmann et al.: --hmm-runs independent "
              "steps from random poses)",
              "paths");
  args.option("hmm-paths", "N", "paths per map with --hmm-transitions paths", "100");
  args.option("hmm-move-step", "M",
              "metres of travel per MOVE prediction at run time (stored as hmm.move_step_m); 'auto' = the mean of "
              "--hmm-step; 0 = one MOVE per update that moved more than --move-threshold (Rottmann et al.)",
              "auto");
  args.option("hmm-observation-samples", "N",
              "fresh scans simulated on the maps (same settings, another seed) whose confusion gives P(z | xi)",
              "10000");
  args.option("hmm-pseudocount", "C", "Laplace pseudocount added to every cell of the counted matrices", "1");
  args.option("hmm-stay-leak", "P", "STAY transition: 1 - P on the diagonal, P / (K - 1) elsewhere", "0.01");
  args.option("move-threshold", "M", "odometry step (m) above which the filter uses MOVE (stored in the model)",
              "0.05");
  args.option("move-threshold-rad", "RAD", "odometry turn (rad) above which the filter uses MOVE", "0.05");
  args.option("note", "TEXT", "free text recorded in the model's training section (e.g. how the maps were made)");
  int code = 0;
  if (!args.parse(argc, argv, &code))
  {
    return code;
  }
  const auto bad = [](const std::string& msg)
  {
    std::cerr << "train: error: " << msg << "\n";
    return tools::EXIT_BAD_INPUT;
  };
  auto maps = args.getAll("maps");
  const auto scan_files = args.getAll("scans");
  if (maps.empty() && scan_files.empty())
  {
    return bad("give --maps and/or --scans");
  }
  // --polygons: label the one map in a private folder (removed on exit) and train on that labelled map.
  struct TempDir
  {
    std::string path;
    ~TempDir()
    {
      std::error_code ec;
      if (!path.empty())
      {
        std::filesystem::remove_all(path, ec);
      }
    }
  } polygon_dir;
  if (args.has("polygons"))
  {
    if (maps.size() != 1)
    {
      return bad("--polygons labels exactly one map: give one --maps MAP.yaml");
    }
    std::string perr;
    LabelledMap unlabelled, labelled;
    PolygonLabels polygons;
    if (!LabelledMap::load(maps[0], &unlabelled, &perr) || !loadPolygonLabels(args.get("polygons"), &polygons, &perr) ||
        !rasterisePolygonLabels(unlabelled, polygons, args.get("polygons"), &labelled, &perr))
    {
      return bad(perr);
    }
    std::string pattern = (std::filesystem::temp_directory_path() / "semantic_places_train.XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr)
    {
      std::cerr << "train: error: cannot create a temporary folder\n";
      return tools::EXIT_FAILURE_OTHER;
    }
    polygon_dir.path = pattern;
    if (!saveLabelledMapAs(labelled, polygon_dir.path + "/labelled.yaml", &perr))
    {
      std::cerr << "train: error: " << perr << "\n";
      return tools::EXIT_FAILURE_OTHER;
    }
    maps[0] = polygon_dir.path + "/labelled.yaml";
    std::cerr << "labelled " << args.get("maps") << " with " << polygons.polygons.size() << " polygon(s) from "
              << args.get("polygons") << std::endl;
  }
  long long seed = 0, samples = 0, beams = 0, rounds = 0, threads = 0, realisations = 0;
  double fov_deg = 0, max_range = 0, noise = 0, radius = 0, vfrac = 0, clutter = 0, dropout = 0;
  if (!args.getInt("seed", &seed) || !args.getInt("samples", &samples) || !args.getInt("beams", &beams) ||
      !args.getInt("rounds", &rounds) || !args.getInt("threads", &threads) || !args.getDouble("fov", &fov_deg) ||
      !args.getDouble("max-range", &max_range) || !args.getDouble("noise", &noise) ||
      !args.getDouble("robot-radius", &radius) || !args.getDouble("validation-fraction", &vfrac) ||
      !args.getDouble("clutter", &clutter) || !args.getDouble("dropout", &dropout) ||
      !args.getInt("clutter-realisations", &realisations))
  {
    return tools::EXIT_BAD_INPUT;
  }
  if (samples < 0 || beams < 2 || rounds < 1 || threads < 1 || !(fov_deg > 0 && fov_deg <= 360) || !(max_range > 0) ||
      !(noise >= 0) || !(radius >= 0) || !(vfrac >= 0 && vfrac < 1))
  {
    return bad(
        "out of range: need samples >= 0, beams >= 2, rounds >= 1, threads >= 1, 0 < fov <= 360, "
        "max-range > 0, noise >= 0, robot-radius >= 0, 0 <= validation-fraction < 1");
  }
  std::string err;
  ClassMap class_map;
  if (args.has("class-map") && !ClassMap::fromArgument(args.get("class-map"), &class_map, &err))
  {
    return bad("--class-map: " + err);
  }

  // The scanner to simulate, and the matching beam rules.
  MapSamplingSettings settings;
  settings.sensor.fov = fov_deg * M_PI / 180.0;
  settings.sensor.beams = static_cast<int>(beams);
  settings.sensor.max_range = max_range;
  settings.sensor.range_noise_sigma = noise;
  settings.sensor.no_return = NoReturnEncoding::POSITIVE_INFINITY;
  settings.sampling.robot_radius = radius;
  settings.sampling.balance_classes = args.has("balance");
  settings.samples = static_cast<std::size_t>(samples);
  settings.threads = static_cast<int>(threads);
  if (!settings.sensor.validate(&err))
  {
    return bad(err);
  }
  AugmentationOptions& aug = settings.augmentation;
  aug.clutter_density = clutter;
  aug.clutter_classes = tools::splitList(args.get("clutter-classes"));
  aug.clutter_realisations = static_cast<int>(std::clamp<long long>(realisations, 0, 1001));
  aug.dropout = dropout;
  {
    const auto sizes = tools::splitList(args.get("clutter-size"));
    std::size_t used_a = 0, used_b = 0;
    try
    {
      if (sizes.size() != 2)
      {
        throw std::invalid_argument("two values");
      }
      aug.clutter_min_size = std::stod(sizes[0], &used_a);
      aug.clutter_max_size = std::stod(sizes[1], &used_b);
      if (used_a != sizes[0].size() || used_b != sizes[1].size())
      {
        throw std::invalid_argument("trailing characters");
      }
    }
    catch (const std::exception&)
    {
      return bad("--clutter-size wants MIN,MAX in metres, not '" + args.get("clutter-size") + "'");
    }
  }
  if (!aug.validate(&err))
  {
    return bad("--clutter/--dropout: " + err);
  }
  ScanPolicy policy;
  policy.max_range = max_range;
  const LaserFeatureExtractor extractor;

  // Classes: given, or everything the data has after the class map.
  Dataset data;
  std::vector<ScanSequence> sequences(scan_files.size());
  for (std::size_t i = 0; i < scan_files.size(); ++i)
  {
    if (!readScanSequence(scan_files[i], &sequences[i], &err))
    {
      return bad(err);
    }
  }
  if (args.has("classes"))
  {
    data.class_names = tools::splitList(args.get("classes"));
  }
  else
  {
    if (!maps.empty() && !classesOfMaps(maps, class_map, &data.class_names, &err))
    {
      return bad(err);
    }
    for (const auto& seq : sequences)
    {
      for (const auto& kv : seq.labelCounts())
      {
        const std::string& name = class_map.apply(kv.first);
        if (name != UNLABELLED_CLASS &&
            std::find(data.class_names.begin(), data.class_names.end(), name) == data.class_names.end())
        {
          data.class_names.push_back(name);
        }
      }
    }
  }
  if (data.class_names.size() < 2)
  {
    return bad("need at least two classes, have '" + joined(data.class_names) + "'");
  }
  std::cout << "train: classes " << joined(data.class_names, ", ") << "; " << extractor.size() << " features ("
            << extractor.featureSetId() << ")\n";

  const auto t0 = std::chrono::steady_clock::now();
  SkipCounts skipped;
  auto progress = [](const std::string& msg) { std::cout << "  " << msg << std::endl; };
  if (!maps.empty())
  {
    std::cout << "train: simulating " << samples << " scans (" << fov_deg << " deg, " << beams << " beams, "
              << max_range << " m) on " << maps.size() << " map(s)" << std::endl;
    if (!datasetFromMaps(maps, class_map, settings, extractor, policy, static_cast<uint64_t>(seed), &data, &skipped,
                         &err, progress))
    {
      return bad(err);
    }
  }
  for (std::size_t i = 0; i < sequences.size(); ++i)
  {
    const std::size_t before = data.size();
    if (!datasetFromSequence(sequences[i], class_map, extractor, policy, &data, &skipped, &err))
    {
      return bad(scan_files[i] + ": " + err);
    }
    std::cout << "  " << scan_files[i] << ": " << data.size() - before << " labelled real scans" << std::endl;
  }
  if (args.has("dump-features"))
  {
    std::ostringstream csv;
    csv.precision(9);
    csv << "label";
    for (const auto& name : data.feature_names)
    {
      csv << "," << name;
    }
    csv << "\n";
    for (std::size_t i = 0; i < data.size(); ++i)
    {
      csv << data.class_names[static_cast<std::size_t>(data.labels[i])];
      const float* x = data.row(i);
      for (std::size_t f = 0; f < data.numFeatures(); ++f)
      {
        csv << "," << x[f];
      }
      csv << "\n";
    }
    if (!writeFileAtomic(args.get("dump-features"), csv.str(), &err))
    {
      std::cerr << "train: error: " << err << "\n";
      return tools::EXIT_FAILURE_OTHER;
    }
    std::cout << "train: wrote " << data.size() << " examples to " << args.get("dump-features") << std::endl;
  }
  std::vector<std::size_t> per_class(data.class_names.size(), 0);
  for (int l : data.labels)
  {
    ++per_class[static_cast<std::size_t>(l)];
  }
  std::cout << "train: " << data.size() << " examples in " << std::fixed << std::setprecision(1) << secondsSince(t0)
            << " s (";
  for (std::size_t k = 0; k < per_class.size(); ++k)
  {
    std::cout << (k ? ", " : "") << data.class_names[k] << " " << per_class[k];
    if (per_class[k] < 2)
    {
      std::cout << ")\n";
      return bad("class '" + data.class_names[k] + "' has fewer than 2 examples; drop it with --classes or map it");
    }
  }
  std::cout << "); skipped: " << skipped.unlabelled << " unlabelled, " << skipped.unknown_class << " other classes, "
            << skipped.invalid_scan << " invalid" << std::endl;

  if (!args.get("exclude-features").empty())
  {
    const std::size_t n_masked = maskFeatures(tools::splitList(args.get("exclude-features")), &data);
    std::cout << "train: " << n_masked << " features left out of training (" << args.get("exclude-features") << ")\n";
    if (n_masked == 0)
    {
      return bad("--exclude-features matches no feature name");
    }
  }

  DecisionListConfig config;
  config.boosting.max_rounds = static_cast<int>(rounds);
  config.boosting.select_rounds_by_validation = !args.has("fixed-rounds");
  config.boosting.threads = static_cast<int>(threads);
  long long bins = 0;
  if (!args.getInt("histogram-bins", &bins))
  {
    return tools::EXIT_BAD_INPUT;
  }
  if (bins != 0 && (bins < 2 || bins > 256))
  {
    return bad("--histogram-bins must be 0 or 2..256");
  }
  config.boosting.histogram_bins = static_cast<int>(bins);
  config.boosting.validation_fraction = vfrac;
  config.boosting.seed = static_cast<uint64_t>(seed);
  config.boosting.progress_every = 100;
  const std::string weak = args.get("weak");
  if (weak == "interval")
  {
    config.boosting.interval_all_features = true;
  }
  else if (weak != "threshold")
  {
    return bad("--weak must be 'threshold' or 'interval', not '" + weak + "'");
  }
  const std::string order = args.get("order");
  if (!parseOrderSelection(order, &config.order_selection) || config.order_selection == OrderSelection::GIVEN)
  {
    config.order_selection = OrderSelection::GIVEN;
    config.order = tools::splitList(order);
  }

  PlaceModel model;
  DecisionListReport report;
  const auto t1 = std::chrono::steady_clock::now();
  try
  {
    model.classifier = DecisionList::train(data, Dataset(), config, progress, &report);
  }
  catch (const std::invalid_argument& e)
  {
    return bad(e.what());
  }
  const double train_seconds = secondsSince(t1);

  model.created_by = "semantic_places train";
  model.classes = model.classifier.classes();
  model.feature_set_id = extractor.featureSetId();
  model.feature_version = LaserFeatureExtractor::VERSION;
  model.feature_names = extractor.names();
  model.feature_config = extractor.config().toKeyValues();
  model.scanner = scannerToModel(settings.sensor, radius);
  std::ostringstream va;
  va.precision(6);
  va << report.validation_accuracy;
  model.training = {
      {"note", args.get("note")},
      {"maps", joined(args.getAll("maps")) +
                   (args.has("polygons") ? " (labelled by the polygons of " + args.get("polygons") + ")" : "")},
      {"scans", joined(scan_files)},
      {"class_map", class_map.toString()},
      {"seed", std::to_string(seed)},
      {"examples", std::to_string(data.size())},
      {"training_examples", std::to_string(report.num_training)},
      {"validation_examples", std::to_string(report.num_validation)},
      {"order_selection", orderSelectionName(config.order_selection)},
      {"weak_classifiers", weak},
      {"histogram_bins", std::to_string(bins)},
      {"max_rounds", std::to_string(rounds)},
      {"clutter_density", args.get("clutter")},
      {"clutter_size", args.get("clutter-size")},
      {"clutter_classes", args.get("clutter-classes")},
      {"clutter_realisations", std::to_string(realisations)},
      {"dropout", args.get("dropout")},
      {"exclude_features", args.get("exclude-features")},
      {"validation_accuracy", va.str()},
  };
  // The HMM (Rottmann et al. 2005, Eq. 4): P(z | xi) and P(xi_t | xi_{t-1}, MOVE) estimated on the maps.
  long long hmm_runs = 0, hmm_obs = 0, hmm_paths = 0;
  double pseudocount = 0, leak = 0, move_m = 0, move_rad = 0;
  if (!args.getInt("hmm-runs", &hmm_runs) || !args.getInt("hmm-observation-samples", &hmm_obs) ||
      !args.getInt("hmm-paths", &hmm_paths) || !args.getDouble("hmm-pseudocount", &pseudocount) ||
      !args.getDouble("hmm-stay-leak", &leak) || !args.getDouble("move-threshold", &move_m) ||
      !args.getDouble("move-threshold-rad", &move_rad))
  {
    return tools::EXIT_BAD_INPUT;
  }
  TransitionSimulation tsim;
  {
    const auto steps = tools::splitList(args.get("hmm-step"));
    std::size_t ua = 0, ub = 0;
    bool ok = steps.size() == 2;
    try
    {
      if (ok)
      {
        tsim.min_step = std::stod(steps[0], &ua);
        tsim.max_step = std::stod(steps[1], &ub);
        ok = ua == steps[0].size() && ub == steps[1].size();
      }
    }
    catch (const std::exception&)
    {
      ok = false;
    }
    if (!ok || !(tsim.min_step >= 0 && tsim.max_step >= tsim.min_step))
    {
      return bad("--hmm-step wants MIN,MAX in metres with 0 <= MIN <= MAX, not '" + args.get("hmm-step") + "'");
    }
  }
  const std::string transitions = args.get("hmm-transitions");
  if (transitions != "paths" && transitions != "random")
  {
    return bad("--hmm-transitions must be 'paths' or 'random', not '" + transitions + "'");
  }
  if (transitions == "paths" && (hmm_paths < 1 || !(tsim.min_step > 0)))
  {
    return bad("--hmm-transitions paths needs --hmm-paths >= 1 and a --hmm-step MIN > 0");
  }
  double move_step = 0.5 * (tsim.min_step + tsim.max_step);
  if (args.get("hmm-move-step") != "auto" && (!args.getDouble("hmm-move-step", &move_step) || !(move_step >= 0)))
  {
    return bad("--hmm-move-step must be 'auto' or a number of metres >= 0, not '" + args.get("hmm-move-step") + "'");
  }
  if (hmm_runs < 0 || hmm_obs < 1 || !(pseudocount >= 0) || !(leak >= 0 && leak < 1) || !(move_m >= 0) ||
      !(move_rad >= 0))
  {
    return bad(
        "out of range: need hmm-runs >= 0, hmm-observation-samples >= 1, hmm-pseudocount >= 0, 0 <= hmm-stay-leak "
        "< 1, move thresholds >= 0");
  }
  if (hmm_runs > 0 && maps.empty())
  {
    std::cout << "train: no --maps: the model gets no hmm section (its transitions are simulated on maps)\n";
  }
  else if (hmm_runs > 0)
  {
    const std::size_t k = model.classes.size();
    const auto t2 = std::chrono::steady_clock::now();
    // Observation model: the confusion of the trained list on fresh simulated scans (same maps and settings,
    // another seed), i.e. held-out data from the training distribution; the validation rows of train() are internal.
    Dataset fresh;
    fresh.class_names = model.classes;
    MapSamplingSettings obs_settings = settings;
    obs_settings.samples = static_cast<std::size_t>(hmm_obs);
    SkipCounts obs_skipped;
    const uint64_t obs_seed = static_cast<uint64_t>(seed) + 0x9E3779B97F4A7C15ULL;
    if (!datasetFromMaps(maps, class_map, obs_settings, extractor, policy, obs_seed, &fresh, &obs_skipped, &err))
    {
      return bad("hmm observation scans: " + err);
    }
    std::vector<double> confusion(k * k, 0.0);
    for (std::size_t i = 0; i < fresh.size(); ++i)
    {
      const int truth = fresh.labels[i];
      const int predicted = model.classifier.classify(fresh.row(i));
      if (truth >= 0 && predicted >= 0 && static_cast<std::size_t>(truth) < k &&
          static_cast<std::size_t>(predicted) < k)
      {
        confusion[static_cast<std::size_t>(truth) * k + static_cast<std::size_t>(predicted)] += 1.0;
      }
    }
    // MOVE: tsim.runs forward steps per map (random), or steps along tsim.runs paths per map (paths); class ->
    // class after the class map.
    const bool paths = transitions == "paths";
    tsim.runs = static_cast<std::size_t>(paths ? hmm_paths : hmm_runs);
    tsim.robot_radius = radius;
    std::vector<double> moves(k * k, 0.0);
    for (std::size_t m = 0; m < maps.size(); ++m)
    {
      LabelledMap map;
      ScanSimulator sim;
      if (!LabelledMap::load(maps[m], &map, &err) || !sim.setup(map, settings.sensor, &err))
      {
        return bad(maps[m] + ": " + err);
      }
      std::mt19937_64 rng(static_cast<uint64_t>(seed) * 1000003ULL + 7919ULL * m + 17ULL);
      std::vector<double> counts(k * k, 0.0);
      if (!(paths ? simulatePathTransitions(map, sim, class_map, model.classes, tsim, &rng, &counts, &err)
                  : simulateMoveTransitions(map, sim, class_map, model.classes, tsim, &rng, &counts, &err)))
      {
        std::cout << "  " << maps[m] << ": no transitions (" << err << ")\n";
        continue;
      }
      for (std::size_t c = 0; c < counts.size(); ++c)
      {
        moves[c] += counts[c];
      }
    }
    HmmModel h;
    h.classes = model.classes;
    h.observation = rowNormalised(confusion, k, pseudocount);
    h.transition_move = rowNormalised(moves, k, pseudocount);
    h.transition_stay = stayTransition(k, leak);
    h.move_threshold_m = move_m;
    h.move_threshold_rad = move_rad;
    h.move_step_m = move_step;
    if (!h.validate(&err))
    {
      return bad("hmm: " + err);
    }
    const auto countsText = [k](const std::vector<double>& c)
    {
      std::ostringstream t;
      for (std::size_t i = 0; i < c.size(); ++i)
      {
        t << (i == 0 ? "" : (i % k == 0 ? "; " : " ")) << static_cast<long long>(c[i]);
      }
      return t.str();
    };
    model.hmm = h;
    model.hmm_notes = {
        {"observation", "confusion of the decision list on " + std::to_string(fresh.size()) +
                            " fresh scans simulated on the training maps (seed " + std::to_string(obs_seed) +
                            "), rows truth, + pseudocount per cell, row-normalised"},
        {"observation_counts", countsText(confusion)},
        {"transition_move",
         paths ? "steps of " + args.get("hmm-step") + " m along " + std::to_string(hmm_paths) +
                     " shortest paths per map between uniform free labelled cells with clearance >= robot radius, + "
                     "pseudocount per cell, row-normalised"
               : std::to_string(hmm_runs) + " simulated forward steps of " + args.get("hmm-step") +
                     " m per map from uniform free labelled poses with clearance >= robot radius, collision-free, + "
                     "pseudocount per cell, row-normalised"},
        {"transition_move_counts", countsText(moves)},
        {"transition_stay", "identity with leak " + args.get("hmm-stay-leak") + " spread evenly"},
        {"pseudocount", args.get("hmm-pseudocount")},
    };
    std::cout << "train: hmm estimated in " << std::setprecision(1) << secondsSince(t2) << " s: observation from "
              << fresh.size() << " fresh scans, MOVE from " << countsText(moves) << " (rows " << joined(model.classes)
              << ")\n";
  }
  if (!savePlaceModel(args.get("out"), model, &err))
  {
    std::cerr << "train: error: " << err << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  std::cout << "train: decision list";
  for (int k : report.order)
  {
    std::cout << " " << model.classes[static_cast<std::size_t>(k)];
  }
  std::cout << "; rounds per stage";
  for (const auto& s : model.classifier.stages())
  {
    std::cout << " " << s.booster.rounds();
  }
  std::cout << "; validation accuracy " << std::setprecision(2) << 100.0 * report.validation_accuracy << " % on "
            << report.num_validation << " held-out examples; trained in " << train_seconds << " s\n";
  std::cout << "train: wrote " << args.get("out") << "\n";
  return tools::EXIT_OK;
}
