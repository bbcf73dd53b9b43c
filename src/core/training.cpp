#include "semantic_places/core/training.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <thread>

namespace semantic_places
{
namespace
{
int classIndex(const std::vector<std::string>& classes, const std::string& name)
{
  const auto it = std::find(classes.begin(), classes.end(), name);
  return it == classes.end() ? -1 : static_cast<int>(it - classes.begin());
}
constexpr double PI = 3.14159265358979323846;
/// Stream constants, so that the clutter, dropout and extra-realisation draws never disturb the pose draws.
constexpr uint64_t GOLDEN = 0x9E3779B97F4A7C15ULL;
constexpr uint64_t CLUTTER_STREAM = 0xC1A77E4D5EEDULL;
constexpr uint64_t DROPOUT_STREAM = 0xD409B0075EEDULL;
constexpr uint64_t REALISATION_STREAM = 0x4EA1150075EEDULL;
}  // namespace

bool AugmentationOptions::validate(std::string* error) const
{
  if (!(clutter_density >= 0.0) || !std::isfinite(clutter_density))
  {
    *error = "augmentation: clutter density must be >= 0 obstacles per m^2";
    return false;
  }
  if (!(clutter_min_size > 0.0) || !(clutter_max_size >= clutter_min_size) || !std::isfinite(clutter_max_size))
  {
    *error = "augmentation: clutter sizes need 0 < min <= max (m)";
    return false;
  }
  if (clutter_realisations < 1 || clutter_realisations > 1000)
  {
    *error = "augmentation: clutter realisations must be between 1 and 1000";
    return false;
  }
  if (!(dropout >= 0.0 && dropout < 1.0))
  {
    *error = "augmentation: dropout must lie in [0, 1)";
    return false;
  }
  return true;
}

bool addClutter(const LabelledMap& map, const std::vector<int>& class_ids, const AugmentationOptions& options,
                std::mt19937_64* rng, LabelledMap* out, std::size_t* placed, std::string* error)
{
  if (!options.validate(error))
  {
    return false;
  }
  const cv::Mat& states = map.states();
  const cv::Mat& labels = map.labels();
  std::vector<uint8_t> allowed_id(256, 0);
  for (int id : class_ids)
  {
    if (id > 0 && id < 256)
    {
      allowed_id[static_cast<std::size_t>(id)] = 1;
    }
  }
  // Allowed cells in row-major order (a fixed order, so the cell draw is deterministic).
  cv::Mat allowed(states.size(), CV_8UC1, cv::Scalar(0));
  std::vector<cv::Point> cells;
  for (int r = 0; r < states.rows; ++r)
  {
    for (int c = 0; c < states.cols; ++c)
    {
      if (states.at<uint8_t>(r, c) == static_cast<uint8_t>(CellState::FREE) && allowed_id[labels.at<uint8_t>(r, c)])
      {
        allowed.at<uint8_t>(r, c) = 1;
        cells.emplace_back(c, r);
      }
    }
  }
  const double res = map.resolution();
  const double area = static_cast<double>(cells.size()) * res * res;
  const std::size_t n = cells.empty() ? 0 : static_cast<std::size_t>(std::llround(options.clutter_density * area));
  cv::Mat obstacles(states.size(), CV_8UC1, cv::Scalar(0));
  constexpr int SHIFT = 4;  // fillConvexPoly sub-pixel bits
  constexpr double SCALE = 1 << SHIFT;
  for (std::size_t k = 0; k < n; ++k)
  {
    const cv::Point& cell = cells[uniformIndex(rng, cells.size())];
    // Pixel coordinates with the pixel centre at (c + 0.5, r + 0.5); fillConvexPoly puts pixel centres at integers.
    const double cx = cell.x + uniform01(rng) - 0.5;
    const double cy = cell.y + uniform01(rng) - 0.5;
    const double span = options.clutter_max_size - options.clutter_min_size;
    const double half_a = 0.5 * (options.clutter_min_size + span * uniform01(rng)) / res;
    const double half_b = 0.5 * (options.clutter_min_size + span * uniform01(rng)) / res;
    const double heading = PI * uniform01(rng);
    const double ca = std::cos(heading), sa = std::sin(heading);
    std::vector<cv::Point> corners;
    for (const auto& s : {std::make_pair(1, 1), std::make_pair(-1, 1), std::make_pair(-1, -1), std::make_pair(1, -1)})
    {
      const double u = s.first * half_a, v = s.second * half_b;
      corners.emplace_back(static_cast<int>(std::lround((cx + ca * u - sa * v) * SCALE)),
                           static_cast<int>(std::lround((cy + sa * u + ca * v) * SCALE)));
    }
    cv::fillConvexPoly(obstacles, corners, cv::Scalar(1), cv::LINE_8, SHIFT);
  }
  cv::Mat new_states = states.clone();
  new_states.setTo(static_cast<int>(CellState::OCCUPIED), obstacles & allowed);
  if (placed != nullptr)
  {
    *placed = n;
  }
  LabelledMap result;
  if (!LabelledMap::create(new_states, labels, res, map.originX(), map.originY(), map.originYaw(), map.classes(),
                           &result, error))
  {
    return false;
  }
  result.setSource(map.source());
  result.setLicense(map.license());
  *out = std::move(result);
  return true;
}

void applyDropout(double p, NoReturnEncoding encoding, std::mt19937_64* rng, LaserScan* scan)
{
  if (!(p > 0.0))
  {
    return;
  }
  float no_return = std::numeric_limits<float>::infinity();
  if (encoding == NoReturnEncoding::RANGE_MAX_PLUS_1_83)
  {
    no_return = static_cast<float>(scan->range_max + 1.83);
  }
  else if (encoding == NoReturnEncoding::RANGE_MAX)
  {
    no_return = static_cast<float>(scan->range_max);
  }
  for (auto& r : scan->ranges)
  {
    if (uniform01(rng) < p)
    {
      r = no_return;
    }
  }
}

std::size_t maskFeatures(const std::vector<std::string>& prefixes, Dataset* data)
{
  const std::size_t nf = data->feature_names.size();
  std::vector<std::size_t> masked;
  for (std::size_t f = 0; f < nf; ++f)
  {
    const std::string& name = data->feature_names[f];
    for (const auto& p : prefixes)
    {
      if (!p.empty() && name.compare(0, p.size(), p) == 0)
      {
        masked.push_back(f);
        break;
      }
    }
  }
  const std::size_t rows = data->size();
  for (std::size_t i = 0; i < rows; ++i)
  {
    for (std::size_t f : masked)
    {
      data->values[i * nf + f] = 0.0f;
    }
  }
  return masked.size();
}

bool classesOfMaps(const std::vector<std::string>& map_paths, const ClassMap& class_map,
                   std::vector<std::string>* classes, std::string* error)
{
  std::map<int, std::vector<std::string>> by_id;  // class id -> source names in map order
  for (const auto& path : map_paths)
  {
    LabelledMap map;
    if (!LabelledMap::load(path, &map, error))
    {
      return false;
    }
    for (const auto& kv : map.classes())
    {
      by_id[kv.first].push_back(kv.second);
    }
  }
  std::vector<std::string> sources;
  for (const auto& kv : by_id)
  {
    sources.insert(sources.end(), kv.second.begin(), kv.second.end());
  }
  *classes = class_map.targetClasses(sources);
  return true;
}

void extractAll(const std::vector<const LaserScan*>& scans, const LaserFeatureExtractor& extractor,
                const ScanPolicy& policy, int threads, std::vector<float>* features, std::vector<uint8_t>* valid)
{
  const std::size_t n = scans.size();
  const std::size_t f = extractor.size();
  features->assign(n * f, 0.0f);
  valid->assign(n, 0);
  const int workers = std::max(1, std::min<int>(threads, static_cast<int>(n / 64 + 1)));
  // Each worker fills a fixed stride of rows, so the result does not depend on the thread count.
  auto work = [&](int w)
  {
    std::string err;
    for (std::size_t i = static_cast<std::size_t>(w); i < n; i += static_cast<std::size_t>(workers))
    {
      (*valid)[i] = extractor.extract(*scans[i], policy, features->data() + i * f, &err) ? 1 : 0;
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w)
  {
    pool.emplace_back(work, w);
  }
  work(0);
  for (auto& t : pool)
  {
    t.join();
  }
}

bool datasetFromMaps(const std::vector<std::string>& map_paths, const ClassMap& class_map,
                     const MapSamplingSettings& settings, const LaserFeatureExtractor& extractor,
                     const ScanPolicy& policy, uint64_t seed, Dataset* out, SkipCounts* skipped, std::string* error,
                     const ProgressFn& progress)
{
  if (out->class_names.empty())
  {
    *error = "datasetFromMaps: no target classes";
    return false;
  }
  if (!settings.sensor.validate(error))
  {
    return false;
  }
  out->feature_names = extractor.names();

  // Pass 1: load every map, keep the class ids that map into the class list, and count candidate cells so that
  // each map gets a share of the samples proportional to its usable labelled area.
  const AugmentationOptions& aug = settings.augmentation;
  if (!aug.validate(error))
  {
    return false;
  }
  struct MapJob
  {
    std::string path;
    LabelledMap map;
    std::vector<ScanSimulator> sims;  ///< one per clutter realisation (one without clutter)
    std::size_t obstacles = 0;        ///< clutter obstacles drawn, over all realisations
    SamplingOptions options;
    std::size_t candidates = 0;
    std::size_t share = 0;
  };
  std::vector<MapJob> jobs(map_paths.size());
  std::size_t total_candidates = 0;
  for (std::size_t m = 0; m < map_paths.size(); ++m)
  {
    MapJob& job = jobs[m];
    job.path = map_paths[m];
    if (!LabelledMap::load(job.path, &job.map, error))
    {
      return false;
    }
    job.options = settings.sampling;
    job.options.class_ids.clear();
    for (const auto& kv : job.map.classes())
    {
      if (classIndex(out->class_names, class_map.apply(kv.second)) >= 0)
      {
        job.options.class_ids.push_back(kv.first);
      }
    }
    if (job.options.class_ids.empty())
    {
      continue;
    }
    // Clutter ids: the map's classes whose target name is listed in the augmentation options.
    std::vector<int> clutter_ids;
    for (const auto& kv : job.map.classes())
    {
      const std::string target = class_map.apply(kv.second);
      if (std::find(aug.clutter_classes.begin(), aug.clutter_classes.end(), target) != aug.clutter_classes.end())
      {
        clutter_ids.push_back(kv.first);
      }
    }
    const bool clutter = aug.clutter_density > 0.0 && !clutter_ids.empty();
    const int realisations = clutter ? aug.clutter_realisations : 1;
    job.sims.resize(static_cast<std::size_t>(realisations));
    for (int k = 0; k < realisations; ++k)
    {
      LabelledMap cluttered;
      const LabelledMap* source = &job.map;
      if (clutter)
      {
        std::mt19937_64 clutter_rng(seed ^ (CLUTTER_STREAM + GOLDEN * (m + 1) + REALISATION_STREAM * k));
        std::size_t placed = 0;
        if (!addClutter(job.map, clutter_ids, aug, &clutter_rng, &cluttered, &placed, error))
        {
          *error = job.path + ": " + *error;
          return false;
        }
        job.obstacles += placed;
        source = &cluttered;
      }
      if (!job.sims[static_cast<std::size_t>(k)].setup(*source, settings.sensor, error))
      {
        *error = job.path + ": " + *error;
        return false;
      }
    }
    for (const auto& kv : job.sims.front().candidateCounts(job.options))
    {
      job.candidates += kv.second;
    }
    total_candidates += job.candidates;
  }
  if (total_candidates == 0)
  {
    *error = "no labelled free cell with enough clearance in any map for the classes requested";
    return false;
  }
  // Largest-remainder apportionment, so the shares add up to exactly settings.samples.
  std::size_t assigned = 0;
  std::vector<std::pair<double, std::size_t>> remainders;
  for (std::size_t m = 0; m < jobs.size(); ++m)
  {
    const double exact = static_cast<double>(settings.samples) * static_cast<double>(jobs[m].candidates) /
                         static_cast<double>(total_candidates);
    jobs[m].share = static_cast<std::size_t>(std::floor(exact));
    assigned += jobs[m].share;
    remainders.emplace_back(exact - std::floor(exact), m);
  }
  std::stable_sort(remainders.begin(), remainders.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  for (std::size_t i = 0; assigned < settings.samples && i < remainders.size(); ++i, ++assigned)
  {
    ++jobs[remainders[i].second].share;
  }

  // Pass 2: sample and simulate each map (one seeded generator per map), then extract features in parallel.
  for (std::size_t m = 0; m < jobs.size(); ++m)
  {
    MapJob& job = jobs[m];
    if (job.share == 0)
    {
      continue;
    }
    // Realisation 0 uses the generator of the plain simulation, so augmentation off gives the plain scans.
    std::vector<SimulatedSample> samples;
    const std::size_t k_count = job.sims.size();
    for (std::size_t k = 0; k < k_count; ++k)
    {
      const std::size_t n_k = job.share / k_count + (k < job.share % k_count ? 1 : 0);
      if (n_k == 0)
      {
        continue;
      }
      std::mt19937_64 rng(seed + GOLDEN * (m + 1) + REALISATION_STREAM * k);
      std::vector<SimulatedSample> part;
      if (!job.sims[k].sampleLabelled(n_k, job.options, &rng, &part, error))
      {
        *error = job.path + ": " + *error;
        return false;
      }
      samples.insert(samples.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
    }
    if (aug.dropout > 0.0)
    {
      std::mt19937_64 dropout_rng(seed ^ (DROPOUT_STREAM + GOLDEN * (m + 1)));
      for (auto& s : samples)
      {
        applyDropout(aug.dropout, settings.sensor.no_return, &dropout_rng, &s.scan);
      }
    }
    std::vector<const LaserScan*> scans;
    scans.reserve(samples.size());
    for (const auto& s : samples)
    {
      scans.push_back(&s.scan);
    }
    std::vector<float> features;
    std::vector<uint8_t> valid;
    extractAll(scans, extractor, policy, settings.threads, &features, &valid);
    std::map<std::string, std::size_t> per_class;
    for (std::size_t i = 0; i < samples.size(); ++i)
    {
      if (!valid[i])
      {
        ++skipped->invalid_scan;
        continue;
      }
      const int label = classIndex(out->class_names, class_map.apply(samples[i].class_name));
      if (label < 0)
      {
        ++skipped->unknown_class;
        continue;
      }
      out->add(features.data() + i * extractor.size(), label);
      ++per_class[out->class_names[static_cast<std::size_t>(label)]];
    }
    if (progress)
    {
      std::string msg = job.path + ": " + std::to_string(samples.size()) + " simulated scans (";
      bool first = true;
      for (const auto& kv : per_class)
      {
        msg += (first ? "" : ", ") + kv.first + " " + std::to_string(kv.second);
        first = false;
      }
      progress(msg + ")" + (job.obstacles ? "; " + std::to_string(job.obstacles) + " clutter obstacles" : ""));
    }
  }
  return true;
}

bool datasetFromSequence(const ScanSequence& sequence, const ClassMap& class_map,
                         const LaserFeatureExtractor& extractor, const ScanPolicy& policy, Dataset* out,
                         SkipCounts* skipped, std::string* error)
{
  if (out->class_names.empty())
  {
    *error = "datasetFromSequence: no target classes";
    return false;
  }
  out->feature_names = extractor.names();
  std::vector<float> x(extractor.size());
  std::string err;
  for (const auto& e : sequence.entries)
  {
    const std::string name = class_map.apply(e.label);
    if (name == UNLABELLED_CLASS)
    {
      ++skipped->unlabelled;
      continue;
    }
    const int label = classIndex(out->class_names, name);
    if (label < 0)
    {
      ++skipped->unknown_class;
      continue;
    }
    if (!extractor.extract(e.scan, policy, x.data(), &err))
    {
      ++skipped->invalid_scan;
      continue;
    }
    out->add(x.data(), label);
  }
  return true;
}

}  // namespace semantic_places
