// localization_experiment: global localization from a uniform particle set over free space, repeated over seeds,
// per mode (semantic, laser, semantic_laser, odometry): success rate, distance / updates until convergence, final
// error, update time (issue 5). Input: a labelled map (a generated world folder or a map.yaml) and a scan sequence
// with true poses (the *.scans.jsonl side-car of a bag written by simulate_run, or a real one with poses).
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/class_map.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/place_model.h"
#include "semantic_places/core/pose_clusters.h"
#include "semantic_places/core/scan_sequence.h"
#include "semantic_places/core/semantic_localizer.h"
#include "tool_common.h"

using namespace semantic_places;
using tools::ArgParser;

namespace
{
constexpr double PI = 3.14159265358979323846;

bool fileExists(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

double wrap(double a)
{
  return std::atan2(std::sin(a), std::cos(a));
}

/// b relative to a: the odometry increment a^-1 (+) b in a's frame.
Pose2D relative(const PoseArray& a, const PoseArray& b)
{
  const double dx = b[0] - a[0];
  const double dy = b[1] - a[1];
  const double c = std::cos(a[2]);
  const double s = std::sin(a[2]);
  return Pose2D{c * dx + s * dy, -s * dx + c * dy, wrap(b[2] - a[2])};
}

double quantile(std::vector<double> v, double q)
{
  if (v.empty())
    return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(v.size() - 1, i + 1);
  return v[i] + (pos - static_cast<double>(i)) * (v[j] - v[i]);
}

nlohmann::json number(double v)
{
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

struct RunResult
{
  bool success = false;
  double distance_to_convergence = std::nan("");  ///< m of true path until the error stays within tolerance
  double updates_to_convergence = std::nan("");
  double final_error_xy = std::nan("");
  double final_error_theta = std::nan("");
  double distance_total = 0.0;
  std::size_t updates = 0;
  std::vector<double> update_seconds;
  double mean_particles = 0.0;
  std::size_t injected = 0;  ///< particles replaced by the recovery over the run
};

struct Observation
{
  bool valid = false;
  PlaceObservation z;
};
}  // namespace

int main(int argc, char** argv)
{
  ArgParser args("localization_experiment",
                 "Global localization from a uniform particle set over free space, repeated over --runs seeds, per "
                 "mode. Success: the final error is < --max-error m and < --max-error-deg and stays so from the "
                 "convergence update to the end. Place observations: true labels drawn through a symmetric "
                 "confusion matrix (--labels simulated, --accuracy) or the PlaceClassifier on each scan "
                 "(--labels classifier --model M.yaml, observation model from the model's hmm section).");
  args.option("world", "DIR", "generated world folder (uses DIR/map.yaml)");
  args.option("map", "M.yaml", "labelled map (map_server YAML + labels)");
  args.option("bag", "B.bag", "run recorded by simulate_run; its side-car B.scans.jsonl is read");
  args.option("scans", "S.jsonl", "scan sequence with true poses (instead of --bag)");
  args.option("mode", "MODES", "comma list of semantic, laser, semantic_laser, odometry, or all", "all");
  args.option("particles", "N", "particles", "10000");
  args.option("runs", "N", "seeds per mode", "10");
  args.option("seed", "N", "first seed (run r uses seed + r)", "1");
  args.option("labels", "SOURCE", "simulated | classifier", "simulated");
  args.option("accuracy", "P", "simulated labels: P(z = true class)", "0.8");
  args.option("model", "M.yaml", "classifier model (--labels classifier)");
  args.option("class-map", "MAP", "renaming of map / scan class names, e.g. office=room,kitchen=room");
  args.option("alpha", "A", "semantic tempering exponent in (0, 1]", "1.0");
  args.option("epsilon", "E", "semantic floor in [0, 1)", "0.1");
  args.option("update-min-d", "M", "m of travel between filter updates", "0.2");
  args.option("update-min-a", "DEG", "degrees of turn between filter updates", "30");
  args.option("laser-decimation", "N", "every n-th beam in the likelihood field", "10");
  args.option("laser-sigma", "M", "likelihood-field sigma_hit (m)", "0.2");
  args.option("laser-alpha", "A", "laser tempering exponent in (0, 1] (1 = MRPT's likelihood field)", "1.0");
  args.option("laser-max-corr", "M", "likelihood-field distance cap (m)", "0.3");
  args.option("resample-ess", "F", "resample when ESS < F (fixed-size filter)", "0.5");
  args.option("recovery", "R",
              "none | uniform | semantic: augmented-MCL injection (uniform free space, or "
              "semantic sensor resetting from the place observation)",
              "none");
  args.option("recovery-alpha-slow", "A", "augmented MCL long-term rate (0 = off)", "0.001");
  args.option("recovery-alpha-fast", "A", "augmented MCL short-term rate", "0.1");
  args.option("recovery-max-fraction", "F", "at most this fraction of the set replaced per update", "0.25");
  args.flag("fast-path", "semantic / odometry modes: the lean filter step instead of MRPT's (semantic_fast_path)");
  args.flag("kld", "MRPT KLD adaptive sampling (--particles is the maximum; --min-particles)");
  args.option("min-particles", "N", "KLD minimum set size", "500");
  args.option("laser-pose", "X,Y,YAW", "laser in the base frame (m, m, deg)", "0,0,0");
  args.option("estimate", "E",
              "pose scored: mean (of all particles) | cluster (mean of the heaviest cluster, "
              "0.5 m x 10 deg bins, as amcl_pose and the nodelet)",
              "mean");
  args.option("max-error", "M", "position tolerance of success", "0.5");
  args.option("max-error-deg", "DEG", "heading tolerance of success", "15");
  args.option("max-scans", "N", "use only the first N scans (0 = all)", "0");
  args.option("json-out", "F", "also write the JSON result to F");
  args.flag("json", "print one JSON object instead of the table");
  args.flag("trace", "print every filter update (truth, mean, error, std) to stderr");
  args.flag("tracking", "start from N(true start pose, 0.3 m, 10 deg) instead of uniform (pose tracking check)");
  args.flag("no-occupancy-prior", "leave out p(x | m) (the paper's inverse-occupancy weighting)");
  args.flag("soft-observations", "--labels classifier: use the probabilities instead of the hard label");
  int code = 0;
  if (!args.parse(argc, argv, &code))
    return code;
  auto bad = [](const std::string& msg)
  {
    std::cerr << "localization_experiment: " << msg << "\n";
    return tools::EXIT_BAD_INPUT;
  };

  // ---- inputs
  std::string map_path;
  if (args.has("world") == args.has("map"))
    return bad("give exactly one of --world DIR and --map M.yaml");
  map_path = args.has("world") ? args.get("world") + "/map.yaml" : args.get("map");
  if (!fileExists(map_path))
    return bad(map_path + ": no such file");
  std::string scans_path;
  if (args.has("bag") == args.has("scans"))
    return bad("give exactly one of --bag B.bag and --scans S.jsonl");
  if (args.has("bag"))
  {
    const std::string bag = args.get("bag");
    if (!fileExists(bag))
      return bad(bag + ": no such file");
    std::string stem = bag;
    if (stem.size() > 4 && stem.substr(stem.size() - 4) == ".bag")
      stem = stem.substr(0, stem.size() - 4);
    scans_path = stem + ".scans.jsonl";
    if (!fileExists(scans_path))
      return bad(scans_path + ": no such file (the side-car with true poses that simulate_run writes next to " + bag +
                 ")");
  }
  else
    scans_path = args.get("scans");
  if (!fileExists(scans_path))
    return bad(scans_path + ": no such file");

  std::vector<LocalizationMode> modes;
  for (const std::string& m : tools::splitList(args.get("mode")))
  {
    if (m == "all")
    {
      modes = {LocalizationMode::SEMANTIC_LASER, LocalizationMode::LASER, LocalizationMode::SEMANTIC,
               LocalizationMode::ODOMETRY};
      continue;
    }
    LocalizationMode mode;
    if (!parseLocalizationMode(m, &mode))
      return bad("--mode: unknown mode '" + m + "' (semantic, laser, semantic_laser, odometry, all)");
    modes.push_back(mode);
  }
  if (modes.empty())
    return bad("--mode: no mode given");
  long long particles = 0, runs = 0, seed = 0, decimation = 0, max_scans = 0, min_particles = 0;
  double rec_slow = 0, rec_fast = 0, rec_max = 0;
  if (!args.getDouble("recovery-alpha-slow", &rec_slow) || !args.getDouble("recovery-alpha-fast", &rec_fast) ||
      !args.getDouble("recovery-max-fraction", &rec_max) || !args.getInt("min-particles", &min_particles))
    return tools::EXIT_BAD_INPUT;
  const std::string estimate = args.get("estimate");
  if (estimate != "mean" && estimate != "cluster")
    return bad("--estimate: unknown value '" + estimate + "' (mean, cluster)");
  const bool use_cluster = estimate == "cluster";
  RecoveryMode recovery = RecoveryMode::NONE;
  if (!parseRecoveryMode(args.get("recovery"), &recovery))
    return bad("--recovery: unknown value '" + args.get("recovery") + "' (none, uniform, semantic)");
  double accuracy = 0, alpha = 0, epsilon = 0, min_d = 0, min_a_deg = 0, max_err = 0, max_err_deg = 0, sigma = 0,
         max_corr = 0, resample_ess = 0, laser_alpha = 0;
  if (!args.getInt("particles", &particles) || !args.getInt("runs", &runs) || !args.getInt("seed", &seed) ||
      !args.getInt("laser-decimation", &decimation) || !args.getInt("max-scans", &max_scans) ||
      !args.getDouble("accuracy", &accuracy) || !args.getDouble("alpha", &alpha) ||
      !args.getDouble("epsilon", &epsilon) || !args.getDouble("update-min-d", &min_d) ||
      !args.getDouble("update-min-a", &min_a_deg) || !args.getDouble("max-error", &max_err) ||
      !args.getDouble("max-error-deg", &max_err_deg) || !args.getDouble("laser-sigma", &sigma) ||
      !args.getDouble("laser-max-corr", &max_corr) || !args.getDouble("laser-alpha", &laser_alpha) ||
      !args.getDouble("resample-ess", &resample_ess))
    return tools::EXIT_BAD_INPUT;
  if (particles < 1 || runs < 1 || decimation < 1 || max_scans < 0)
    return bad("--particles, --runs and --laser-decimation must be >= 1, --max-scans >= 0");
  if (!(accuracy > 0.0 && accuracy <= 1.0))
    return bad("--accuracy must be in (0, 1]");
  Pose2D laser_pose;
  {
    const auto parts = tools::splitList(args.get("laser-pose"));
    if (parts.size() != 3)
      return bad("--laser-pose: expected X,Y,YAW");
    try
    {
      laser_pose = Pose2D{std::stod(parts[0]), std::stod(parts[1]), std::stod(parts[2]) * PI / 180.0};
    }
    catch (const std::exception&)
    {
      return bad("--laser-pose: not numbers: " + args.get("laser-pose"));
    }
  }
  ClassMap class_map;
  std::string error;
  if (args.has("class-map") && !ClassMap::fromArgument(args.get("class-map"), &class_map, &error))
    return bad("--class-map: " + error);

  LabelledMap map;
  if (!LabelledMap::load(map_path, &map, &error))
    return bad(error);
  ScanSequence seq;
  if (!readScanSequence(scans_path, &seq, &error))
    return bad(error);
  if (max_scans > 0 && seq.entries.size() > static_cast<std::size_t>(max_scans))
    seq.entries.resize(static_cast<std::size_t>(max_scans));
  std::size_t with_pose = 0;
  for (const auto& e : seq.entries)
    with_pose += e.pose.has_value();
  if (seq.entries.size() < 2 || with_pose < seq.entries.size())
    return bad(scans_path + ": needs >= 2 scans, every one with a true pose (has " + std::to_string(with_pose) +
               " of " + std::to_string(seq.entries.size()) + "); no ground truth, no experiment");
  const bool odom_from_truth =
      std::any_of(seq.entries.begin(), seq.entries.end(), [](const ScanEntry& e) { return !e.odom.has_value(); });

  // ---- observation model and the per-scan place observations' source
  const std::string label_source = args.get("labels");
  PlaceObservationModel obs_model;
  PlaceClassifier classifier;
  std::map<std::string, std::string> loc_class_map = class_map.mapping();
  if (label_source == "simulated")
  {
    std::vector<std::string> sources;
    for (const auto& [id, name] : map.classes())
      sources.push_back(name);
    obs_model = PlaceObservationModel::symmetric(class_map.targetClasses(sources), accuracy);
  }
  else if (label_source == "classifier")
  {
    if (!args.has("model"))
      return bad("--labels classifier needs --model M.yaml");
    if (!PlaceClassifier::load(args.get("model"), &classifier, &error))
      return bad(error);
    if (!classifier.model().hmm)
      return bad(args.get("model") + ": has no hmm section (the confusion statistics P(z | place) are needed)");
    obs_model = PlaceObservationModel::fromHmm(*classifier.model().hmm);
    // Map classes the model does not know count as its "room" (generated worlds: office, kitchen, ...), unless
    // --class-map says otherwise.
    const auto& mc = obs_model.classes;
    const bool has_room = std::find(mc.begin(), mc.end(), "room") != mc.end();
    for (const auto& [id, name] : map.classes())
      if (!loc_class_map.count(name) && std::find(mc.begin(), mc.end(), name) == mc.end() && has_room)
        loc_class_map[name] = "room";
  }
  else
    return bad("--labels: expected simulated or classifier, got '" + label_source + "'");
  if (!obs_model.validate(&error))
    return bad(map_path + ": " + error);
  auto classIndex = [&](const std::string& name) -> int
  {
    auto r = loc_class_map.find(name);
    const std::string& t = r == loc_class_map.end() ? name : r->second;
    auto it = std::find(obs_model.classes.begin(), obs_model.classes.end(), t);
    return it == obs_model.classes.end() ? -1 : static_cast<int>(it - obs_model.classes.begin());
  };
  // Classifier outputs do not depend on the seed: computed once.
  std::vector<Observation> classified;
  if (label_source == "classifier")
  {
    classified.resize(seq.entries.size());
    for (std::size_t i = 0; i < seq.entries.size(); ++i)
    {
      PlaceEstimate est;
      std::string e;
      if (classifier.classify(seq.entries[i].scan, &est, &e))
      {
        classified[i].valid = true;
        if (args.has("soft-observations"))
          classified[i].z.probabilities = est.probabilities;
        else
          classified[i].z.label = est.label;
      }
    }
  }

  SemanticLocalizerConfig base;
  base.particles = static_cast<std::size_t>(particles);
  base.semantic_alpha = alpha;
  base.semantic_epsilon = epsilon;
  base.update_min_d = min_d;
  base.update_min_a = min_a_deg * PI / 180.0;
  base.laser_decimation = static_cast<std::size_t>(decimation);
  base.laser_sigma_hit = sigma;
  base.laser_max_corr_dist = max_corr;
  base.laser_alpha = laser_alpha;
  base.resample_ess = resample_ess;
  base.occupancy_prior = !args.has("no-occupancy-prior");
  base.recovery = recovery;
  base.recovery_alpha_slow = rec_slow;
  base.recovery_alpha_fast = rec_fast;
  base.recovery_max_fraction = rec_max;
  base.kld_adaptive = args.has("kld");
  base.semantic_fast_path = args.has("fast-path");
  base.max_particles = static_cast<std::size_t>(particles);
  base.min_particles = static_cast<std::size_t>(std::max<long long>(1, std::min(min_particles, particles)));
  if (!base.validate(&error))
    return bad(error);
  const bool json = args.has("json");
  const bool trace = args.has("trace");
  const double tol_theta = max_err_deg * PI / 180.0;

  nlohmann::json out;
  out["map"] = map_path;
  out["scans"] = scans_path;
  out["n_scans"] = seq.entries.size();
  out["particles"] = particles;
  out["runs"] = runs;
  out["labels"] = label_source;
  if (label_source == "simulated")
    out["accuracy"] = accuracy;
  else
    out["model"] = args.get("model");
  out["classes"] = obs_model.classes;
  out["odometry"] = odom_from_truth ? "true poses (the sequence has no odometry)" : "recorded odometry";
  out["alpha"] = alpha;
  out["epsilon"] = epsilon;
  out["update_min_d"] = min_d;
  out["laser"] = {
      {"sigma_hit", sigma}, {"max_corr_dist", max_corr}, {"decimation", decimation}, {"alpha", laser_alpha}};
  out["resample_ess"] = resample_ess;
  out["recovery"] = {
      {"mode", toString(recovery)}, {"alpha_slow", rec_slow}, {"alpha_fast", rec_fast}, {"max_fraction", rec_max}};
  out["kld_adaptive"] = base.kld_adaptive;
  out["estimate"] = estimate;
  out["semantic_fast_path"] = base.semantic_fast_path;
  out["start"] = args.has("tracking") ? "gaussian around the true start pose" : "uniform over free space";
  out["tolerance"] = {{"xy", max_err}, {"theta_deg", max_err_deg}};
  double path_length = 0.0;
  for (std::size_t i = 1; i < seq.entries.size(); ++i)
    path_length += std::hypot((*seq.entries[i].pose)[0] - (*seq.entries[i - 1].pose)[0],
                              (*seq.entries[i].pose)[1] - (*seq.entries[i - 1].pose)[1]);
  out["path_length"] = path_length;

  for (LocalizationMode mode : modes)
  {
    std::vector<RunResult> results;
    for (long long r = 0; r < runs; ++r)
    {
      SemanticLocalizerConfig cfg = base;
      cfg.mode = mode;
      cfg.seed = static_cast<uint64_t>(seed + r);
      SemanticLocalizer loc;
      if (!loc.init(map, obs_model, cfg, &error, loc_class_map))
        return bad(map_path + ": " + error);
      if (args.has("tracking"))
      {
        const PoseArray& p0 = *seq.entries.front().pose;
        const double sd = 10.0 * PI / 180.0;
        loc.resetGaussian(Pose2D{p0[0], p0[1], p0[2]}, {0.09, 0, 0, 0, 0.09, 0, 0, 0, sd * sd});
      }
      else
        loc.resetUniformFreeSpace();
      // The same simulated labels for every mode of a seed.
      std::mt19937_64 label_rng(static_cast<uint64_t>(seed + r) * 7919u + 17u);
      std::uniform_real_distribution<double> u01(0.0, 1.0);
      const std::size_t k = obs_model.classes.size();
      RunResult rr;
      std::vector<double> err_xy, err_th, dist_at;
      double dist = 0.0;
      double particle_sum = 0.0;
      for (std::size_t i = 0; i < seq.entries.size(); ++i)
      {
        const ScanEntry& e = seq.entries[i];
        Pose2D inc;
        if (i > 0)
        {
          const ScanEntry& p = seq.entries[i - 1];
          inc = odom_from_truth ? relative(*p.pose, *e.pose) : relative(*p.odom, *e.odom);
          dist += std::hypot((*e.pose)[0] - (*p.pose)[0], (*e.pose)[1] - (*p.pose)[1]);
        }
        Observation ob;
        if (label_source == "simulated")
        {
          const int truth = classIndex(e.label);
          const double draw = u01(label_rng);
          const double other = u01(label_rng);
          if (truth >= 0)
          {
            ob.valid = true;
            int z = truth;
            if (draw >= accuracy)
            {
              int j = static_cast<int>(other * static_cast<double>(k - 1));
              j = std::min(j, static_cast<int>(k) - 2);
              z = j >= truth ? j + 1 : j;
            }
            ob.z.label = z;
          }
        }
        else
          ob = classified[i];
        const LocalizerUpdate up = loc.update(inc, &e.scan, laser_pose, ob.valid ? &ob.z : nullptr, e.t, i == 0);
        if (!up.updated)
          continue;
        rr.update_seconds.push_back(up.seconds);
        particle_sum += static_cast<double>(up.particles);
        rr.injected += up.injected;
        Pose2D m = loc.meanPose();
        if (use_cluster)
        {
          const auto clusters = clusterPoses(loc.particlePoses(), loc.particleWeights(), 0.5, 10.0 * PI / 180.0);
          if (!clusters.empty())
            m = clusters.front().mean;
        }
        err_xy.push_back(std::hypot(m.x - (*e.pose)[0], m.y - (*e.pose)[1]));
        err_th.push_back(std::abs(wrap(m.theta - (*e.pose)[2])));
        dist_at.push_back(dist);
        if (trace)
          std::cerr << "u " << err_xy.size() << " t " << e.t << " truth " << (*e.pose)[0] << " " << (*e.pose)[1] << " "
                    << (*e.pose)[2] << " mean " << m.x << " " << m.y << " " << m.theta << " err " << err_xy.back()
                    << " std " << std::sqrt(loc.covariance()[0]) << " " << std::sqrt(loc.covariance()[4]) << " "
                    << std::sqrt(loc.covariance()[8]) << " n " << up.particles << " log_w_avg " << up.log_w_avg
                    << " p_inject " << loc.recoveryProbability() << " injected " << up.injected << "\n";
      }
      rr.updates = err_xy.size();
      rr.distance_total = dist;
      rr.mean_particles = rr.updates ? particle_sum / static_cast<double>(rr.updates) : 0.0;
      if (rr.updates)
      {
        rr.final_error_xy = err_xy.back();
        rr.final_error_theta = err_th.back();
        // The convergence update: the first from which every later error is within the tolerance.
        std::size_t first_ok = rr.updates;
        for (std::size_t u = rr.updates; u-- > 0;)
        {
          if (err_xy[u] < max_err && err_th[u] < tol_theta)
            first_ok = u;
          else
            break;
        }
        if (first_ok < rr.updates)
        {
          rr.success = true;
          rr.updates_to_convergence = static_cast<double>(first_ok + 1);
          rr.distance_to_convergence = dist_at[first_ok];
        }
      }
      results.push_back(rr);
      if (!json)
        std::cerr << "localization_experiment: " << toString(mode) << " run " << (r + 1) << "/" << runs << ": "
                  << (rr.success ? "converged" : "not converged") << ", final error " << std::fixed
                  << std::setprecision(2) << rr.final_error_xy << " m / " << rr.final_error_theta * 180.0 / PI
                  << " deg, " << rr.updates << " updates\n";
    }
    // ---- summary of the mode
    std::vector<double> d, u, fe, ft, t;
    // Distance to convergence over all runs, a run that never converged counting as infinite (it needed more than
    // the whole path): the comparison of "the distance a mode needs" that does not drop the failed runs.
    std::vector<double> d_all;
    std::size_t ok = 0;
    nlohmann::json per_run = nlohmann::json::array();
    for (const auto& rr : results)
    {
      if (rr.success)
      {
        ++ok;
        d.push_back(rr.distance_to_convergence);
        u.push_back(rr.updates_to_convergence);
      }
      d_all.push_back(rr.success ? rr.distance_to_convergence : std::numeric_limits<double>::infinity());
      fe.push_back(rr.final_error_xy);
      ft.push_back(rr.final_error_theta * 180.0 / PI);
      t.insert(t.end(), rr.update_seconds.begin(), rr.update_seconds.end());
      per_run.push_back({{"success", rr.success},
                         {"distance_to_convergence", number(rr.distance_to_convergence)},
                         {"updates_to_convergence", number(rr.updates_to_convergence)},
                         {"final_error_xy", number(rr.final_error_xy)},
                         {"final_error_theta_deg", number(rr.final_error_theta * 180.0 / PI)},
                         {"updates", rr.updates},
                         {"injected", rr.injected},
                         {"mean_particles", rr.mean_particles},
                         {"distance", rr.distance_total}});
    }
    nlohmann::json m;
    m["success_rate"] = static_cast<double>(ok) / static_cast<double>(results.size());
    m["successes"] = ok;
    m["distance_to_convergence"] = {{"median", number(quantile(d, 0.5))}, {"p90", number(quantile(d, 0.9))}};
    // null when the median run never converged
    m["distance_to_convergence_all_runs"] = {{"median", number(quantile(d_all, 0.5))}};
    m["updates_to_convergence"] = {{"median", number(quantile(u, 0.5))}, {"p90", number(quantile(u, 0.9))}};
    m["final_error_xy"] = {{"median", number(quantile(fe, 0.5))}, {"p90", number(quantile(fe, 0.9))}};
    m["final_error_theta_deg"] = {{"median", number(quantile(ft, 0.5))}, {"p90", number(quantile(ft, 0.9))}};
    m["update_time_ms"] = {{"median", number(1e3 * quantile(t, 0.5))}, {"p90", number(1e3 * quantile(t, 0.9))}};
    m["runs"] = per_run;
    out["modes"][toString(mode)] = m;
  }

  const std::string text = out.dump(2) + "\n";
  if (args.has("json-out") && !writeFileAtomic(args.get("json-out"), text, &error))
  {
    std::cerr << "localization_experiment: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  if (json)
  {
    std::cout << text;
    return tools::EXIT_OK;
  }
  std::cout << "map " << map_path << ", " << seq.entries.size() << " scans, true path " << std::fixed
            << std::setprecision(1) << path_length << " m, " << particles << " particles, " << runs << " runs, labels "
            << label_source << ", odometry " << (odom_from_truth ? "from the true poses" : "recorded") << "\n";
  std::cout << std::left << std::setw(16) << "mode" << std::right << std::setw(9) << "success" << std::setw(12)
            << "dist med" << std::setw(10) << "dist p90" << std::setw(10) << "upd med" << std::setw(9) << "upd p90"
            << std::setw(11) << "err med m" << std::setw(12) << "err med deg" << std::setw(12) << "upd ms med"
            << std::setw(11) << "upd ms p90" << std::setw(13) << "dist all med"
            << "\n";
  for (LocalizationMode mode : modes)
  {
    const auto& m = out["modes"][toString(mode)];
    auto f = [](const nlohmann::json& v, int prec)
    {
      std::ostringstream s;
      if (v.is_null())
        s << "-";
      else
        s << std::fixed << std::setprecision(prec) << v.get<double>();
      return s.str();
    };
    std::cout << std::left << std::setw(16) << toString(mode) << std::right << std::setw(8)
              << f(100.0 * m["success_rate"].get<double>(), 0) << "%" << std::setw(12)
              << f(m["distance_to_convergence"]["median"], 1) << std::setw(10)
              << f(m["distance_to_convergence"]["p90"], 1) << std::setw(10)
              << f(m["updates_to_convergence"]["median"], 0) << std::setw(9) << f(m["updates_to_convergence"]["p90"], 0)
              << std::setw(11) << f(m["final_error_xy"]["median"], 2) << std::setw(12)
              << f(m["final_error_theta_deg"]["median"], 1) << std::setw(12) << f(m["update_time_ms"]["median"], 2)
              << std::setw(11) << f(m["update_time_ms"]["p90"], 2) << std::setw(13)
              << f(m["distance_to_convergence_all_runs"]["median"], 1) << "\n";
  }
  return tools::EXIT_OK;
}
