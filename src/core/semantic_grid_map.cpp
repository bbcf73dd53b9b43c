#include "semantic_places/core/semantic_grid_map.h"

#include <mrpt/config/CConfigFileBase.h>
#include <mrpt/core/initializer.h>
#include <mrpt/maps/TMetricMapTypesRegistry.h>
#include <mrpt/opengl/CSetOfObjects.h>
#include <mrpt/rtti/CObject.h>
#include <mrpt/serialization/CArchive.h>
#include <mrpt/serialization/stl_serialization.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <utility>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/observation_place_class.h"

namespace semantic_places
{
IMPLEMENTS_SERIALIZABLE(CSemanticGridMap2D, mrpt::maps::CMetricMap, semantic_places)

}  // namespace semantic_places

// The factory name must equal the IMPLEMENTS_SERIALIZABLE name (mrpt_extension.md, section 2).
MAP_DEFINITION_REGISTER("semantic_places::CSemanticGridMap2D,semanticGrid", semantic_places::CSemanticGridMap2D)

// Deserialisation from a CArchive needs the classes registered (the particle filter itself does not).
MRPT_INITIALIZER(registerSemanticPlacesMrptClasses)
{
  mrpt::rtti::registerClass(CLASS_ID(semantic_places::CSemanticGridMap2D));
  mrpt::rtti::registerClass(CLASS_ID(semantic_places::CObservationPlaceClass));
}

namespace semantic_places
{
namespace
{
std::vector<double> parseNumbers(const std::string& text)
{
  std::string t = text;
  std::replace_if(
      t.begin(), t.end(), [](char c) { return c == ',' || c == '[' || c == ']' || c == ';'; }, ' ');
  std::istringstream in(t);
  std::vector<double> v;
  double x;
  while (in >> x)
    v.push_back(x);
  return v;
}
}  // namespace

// ------------------------------------------------------------------------------------------------------------------
// Map definition (INI)

CSemanticGridMap2D::TMapDefinition::TMapDefinition() = default;

void CSemanticGridMap2D::TMapDefinition::loadFromConfigFile_map_specific(const mrpt::config::CConfigFileBase& source,
                                                                         const std::string& prefix)
{
  const std::string s = prefix + "_creationOpts";
  min_x = source.read_double(s, "min_x", min_x);
  max_x = source.read_double(s, "max_x", max_x);
  min_y = source.read_double(s, "min_y", min_y);
  max_y = source.read_double(s, "max_y", max_y);
  resolution = source.read_double(s, "resolution", resolution);
  num_classes = static_cast<uint64_t>(source.read_uint64_t(s, "num_classes", num_classes));
  likelihoodOpts.loadFromConfigFile(source, prefix + "_likelihoodOpts");
  // `accuracy` (symmetric confusion) needs K, known only here.
  const double accuracy = source.read_double(prefix + "_likelihoodOpts", "accuracy", -1.0);
  if (likelihoodOpts.confusion.empty() && accuracy >= 0.0 && num_classes >= 2)
  {
    const std::size_t k = static_cast<std::size_t>(num_classes);
    likelihoodOpts.confusion.assign(k * k, (1.0 - accuracy) / static_cast<double>(k - 1));
    for (std::size_t i = 0; i < k; ++i)
      likelihoodOpts.confusion[i * k + i] = accuracy;
  }
}

void CSemanticGridMap2D::TMapDefinition::dumpToTextStream_map_specific(std::ostream& out) const
{
  out << "min_x = " << min_x << "\nmax_x = " << max_x << "\nmin_y = " << min_y << "\nmax_y = " << max_y
      << "\nresolution = " << resolution << "\nnum_classes = " << num_classes << "\n";
  likelihoodOpts.dumpToTextStream(out);
}

mrpt::maps::CMetricMap* CSemanticGridMap2D::internal_CreateFromMapDefinition(
    const mrpt::maps::TMetricMapInitializer& def)
{
  const auto& d = dynamic_cast<const CSemanticGridMap2D::TMapDefinition&>(def);
  auto* map =
      new CSemanticGridMap2D(d.min_x, d.max_x, d.min_y, d.max_y, d.resolution, static_cast<std::size_t>(d.num_classes));
  map->likelihoodOptions = d.likelihoodOpts;
  return map;
}

void CSemanticGridMap2D::TLikelihoodOptions::loadFromConfigFile(const mrpt::config::CConfigFileBase& source,
                                                                const std::string& section)
{
  epsilon = source.read_double(section, "epsilon", epsilon);
  alpha = source.read_double(section, "alpha", alpha);
  occupancy_prior = source.read_bool(section, "occupancy_prior", occupancy_prior);
  occupancy_prior_floor = source.read_double(section, "occupancy_prior_floor", occupancy_prior_floor);
  const std::string c = source.read_string(section, "confusion", "");
  if (!c.empty())
    confusion = parseNumbers(c);
}

void CSemanticGridMap2D::TLikelihoodOptions::dumpToTextStream(std::ostream& out) const
{
  out << "epsilon = " << epsilon << "\nalpha = " << alpha << "\noccupancy_prior = " << occupancy_prior
      << "\noccupancy_prior_floor = " << occupancy_prior_floor << "\nconfusion =";
  for (double v : confusion)
    out << ' ' << v;
  out << "\n";
}

// ------------------------------------------------------------------------------------------------------------------
// The grid

CSemanticGridMap2D::CSemanticGridMap2D(double x_min, double x_max, double y_min, double y_max, double resolution,
                                       std::size_t num_classes)
    : x_min_(x_min), y_min_(y_min), resolution_(resolution > 0.0 ? resolution : 0.1), num_classes_(num_classes)
{
  size_x_ = std::max(0, static_cast<int>(std::lround((x_max - x_min) / resolution_)));
  size_y_ = std::max(0, static_cast<int>(std::lround((y_max - y_min) / resolution_)));
  internal_clear();
}

void CSemanticGridMap2D::internal_clear()
{
  const std::size_t n = static_cast<std::size_t>(size_x_) * static_cast<std::size_t>(size_y_);
  classes_.assign(n, SEMANTIC_CELL_UNLABELLED);
  free_.assign(n, 1.0f);
  distribution_index_.assign(n, -1);
  distributions_.clear();
  cache_ = Cache();
}

bool CSemanticGridMap2D::loadFromLabelledMap(const LabelledMap& map, const std::vector<uint8_t>& class_of_id,
                                             std::string* error)
{
  if (map.empty())
  {
    if (error)
      *error = "the labelled map is empty";
    return false;
  }
  if (std::abs(map.originYaw()) > 1e-9)
  {
    if (error)
      *error = "the labelled map has a rotated origin (yaw " + std::to_string(map.originYaw()) +
               "); only yaw 0 is supported";
    return false;
  }
  x_min_ = map.originX();
  y_min_ = map.originY();
  resolution_ = map.resolution();
  size_x_ = map.width();
  size_y_ = map.height();
  internal_clear();
  for (int row = 0; row < size_y_; ++row)
    for (int col = 0; col < size_x_; ++col)
    {
      const int cy = size_y_ - 1 - row;  // label image row 0 at the top, grid y up
      const std::size_t i = static_cast<std::size_t>(cy) * size_x_ + col;
      const int id = map.classId(col, row);
      const uint8_t c =
          (id > 0 && static_cast<std::size_t>(id) < class_of_id.size()) ? class_of_id[id] : SEMANTIC_CELL_UNLABELLED;
      classes_[i] = c < num_classes_ ? c : SEMANTIC_CELL_UNLABELLED;
      const CellState s = map.state(col, row);
      free_[i] = s == CellState::FREE ? 1.0f : (s == CellState::OCCUPIED ? 0.0f : 0.5f);
    }
  return true;
}

void CSemanticGridMap2D::setOccupancyPrior(const mrpt::maps::COccupancyGridMap2D& grid)
{
  for (int cy = 0; cy < size_y_; ++cy)
    for (int cx = 0; cx < size_x_; ++cx)
    {
      const double x = x_min_ + (cx + 0.5) * resolution_;
      const double y = y_min_ + (cy + 0.5) * resolution_;
      free_[static_cast<std::size_t>(cy) * size_x_ + cx] = grid.getPos(static_cast<float>(x), static_cast<float>(y));
    }
  cache_ = Cache();
}

bool CSemanticGridMap2D::worldToCell(double x, double y, int* cx, int* cy) const
{
  const double gx = std::floor((x - x_min_) / resolution_);
  const double gy = std::floor((y - y_min_) / resolution_);
  if (!(gx >= 0.0 && gy >= 0.0 && gx < size_x_ && gy < size_y_))
    return false;
  *cx = static_cast<int>(gx);
  *cy = static_cast<int>(gy);
  return true;
}

bool CSemanticGridMap2D::cellHasDistribution(int cx, int cy) const
{
  if (cx < 0 || cy < 0 || cx >= size_x_ || cy >= size_y_)
    return false;
  return distribution_index_[static_cast<std::size_t>(cy) * size_x_ + cx] >= 0;
}

uint8_t CSemanticGridMap2D::cellClass(int cx, int cy) const
{
  if (cx < 0 || cy < 0 || cx >= size_x_ || cy >= size_y_)
    return SEMANTIC_CELL_UNLABELLED;
  return classes_[static_cast<std::size_t>(cy) * size_x_ + cx];
}

void CSemanticGridMap2D::setCellClass(int cx, int cy, uint8_t class_index)
{
  if (cx < 0 || cy < 0 || cx >= size_x_ || cy >= size_y_)
    return;
  const std::size_t i = static_cast<std::size_t>(cy) * size_x_ + cx;
  classes_[i] = class_index < num_classes_ ? class_index : SEMANTIC_CELL_UNLABELLED;
  distribution_index_[i] = -1;
}

void CSemanticGridMap2D::setCellDistribution(int cx, int cy, const std::vector<double>& distribution)
{
  if (cx < 0 || cy < 0 || cx >= size_x_ || cy >= size_y_ || distribution.size() != num_classes_)
    return;
  double sum = 0.0;
  for (double w : distribution)
    sum += (std::isfinite(w) && w > 0.0) ? w : 0.0;
  const std::size_t i = static_cast<std::size_t>(cy) * size_x_ + cx;
  if (!(sum > 0.0))
  {
    setCellClass(cx, cy, SEMANTIC_CELL_UNLABELLED);
    return;
  }
  distribution_index_[i] = static_cast<int32_t>(distributions_.size() / num_classes_);
  for (double w : distribution)
    distributions_.push_back(((std::isfinite(w) && w > 0.0) ? w : 0.0) / sum);
  classes_[i] = SEMANTIC_CELL_UNLABELLED;
}

bool CSemanticGridMap2D::setDistributions(const std::vector<int32_t>& cell_distribution,
                                          const std::vector<double>& distributions)
{
  const std::size_t n = static_cast<std::size_t>(size_x_) * static_cast<std::size_t>(size_y_);
  if (cell_distribution.size() != n || num_classes_ == 0 || distributions.size() % num_classes_ != 0)
    return false;
  const std::size_t rows = distributions.size() / num_classes_;
  for (int32_t d : cell_distribution)
    if (d >= 0 && static_cast<std::size_t>(d) >= rows)
      return false;
  std::vector<double> normalised(distributions.size());
  for (std::size_t r = 0; r < rows; ++r)
  {
    double sum = 0.0;
    for (std::size_t c = 0; c < num_classes_; ++c)
    {
      const double w = distributions[r * num_classes_ + c];
      sum += (std::isfinite(w) && w > 0.0) ? w : 0.0;
    }
    for (std::size_t c = 0; c < num_classes_; ++c)
    {
      const double w = distributions[r * num_classes_ + c];
      normalised[r * num_classes_ + c] =
          sum > 0.0 ? ((std::isfinite(w) && w > 0.0) ? w : 0.0) / sum : 1.0 / static_cast<double>(num_classes_);
    }
  }
  classes_.assign(n, SEMANTIC_CELL_UNLABELLED);
  distribution_index_ = cell_distribution;
  distributions_ = std::move(normalised);
  return true;
}

float CSemanticGridMap2D::cellFree(int cx, int cy) const
{
  if (cx < 0 || cy < 0 || cx >= size_x_ || cy >= size_y_)
    return 0.5f;
  return free_[static_cast<std::size_t>(cy) * size_x_ + cx];
}

void CSemanticGridMap2D::setCellFree(int cx, int cy, float p_free)
{
  if (cx < 0 || cy < 0 || cx >= size_x_ || cy >= size_y_)
    return;
  free_[static_cast<std::size_t>(cy) * size_x_ + cx] = std::clamp(p_free, 0.0f, 1.0f);
}

// ------------------------------------------------------------------------------------------------------------------
// The observation model (Rottmann et al. Eq. 5)

double CSemanticGridMap2D::confusionAt(std::size_t c, std::size_t j) const
{
  const std::size_t k = num_classes_;
  const auto& m = likelihoodOptions.confusion;
  if (m.size() == k * k)
    return m[c * k + j];
  // No matrix: an uninformative classifier (every class alike), so the term is constant.
  return 1.0 / static_cast<double>(k);
}

double CSemanticGridMap2D::flooredLog(double l) const
{
  // alpha * log(eps + (1 - eps) L): the floor keeps a particle alive after one misclassification.
  const double eps = std::clamp(likelihoodOptions.epsilon, 0.0, 1.0);
  const double v = eps + (1.0 - eps) * std::clamp(l, 0.0, 1.0);
  const double lg = v > 0.0 ? std::log(v) : MIN_LOG_LIKELIHOOD;
  return likelihoodOptions.alpha * std::max(lg, MIN_LOG_LIKELIHOOD);
}

const CSemanticGridMap2D::Cache& CSemanticGridMap2D::tableFor(const CObservationPlaceClass& z) const
{
  const bool same = cache_.observation == &z && cache_.label == z.label && cache_.probabilities == z.probabilities &&
                    cache_.epsilon == likelihoodOptions.epsilon && cache_.alpha == likelihoodOptions.alpha &&
                    cache_.confusion == likelihoodOptions.confusion && cache_.l_term.size() == num_classes_ + 1;
  if (same)
    return cache_;
  const std::size_t k = num_classes_;
  cache_.observation = &z;
  cache_.label = z.label;
  cache_.probabilities = z.probabilities;
  cache_.epsilon = likelihoodOptions.epsilon;
  cache_.alpha = likelihoodOptions.alpha;
  cache_.confusion = likelihoodOptions.confusion;
  cache_.l_term.assign(k + 1, 1.0);
  cache_.log_term.assign(k + 1, 0.0);
  if (!z.hasClassInformation(k))
    return cache_;  // no class information: neutral class term (only the prior applies)
  double sum_p = 0.0;
  std::vector<double> p(k, 0.0);
  if (!z.probabilities.empty())
    for (std::size_t j = 0; j < k; ++j)
    {
      const double pj = z.probabilities[j];
      p[j] = (std::isfinite(pj) && pj > 0.0) ? pj : 0.0;
      sum_p += p[j];
    }
  if (z.probabilities.empty() || !(sum_p > 0.0))
  {
    if (!z.probabilities.empty())
      return cache_;  // an all-zero probability vector carries no information
    std::fill(p.begin(), p.end(), 0.0);
    p[static_cast<std::size_t>(z.label)] = 1.0;
    sum_p = 1.0;
  }
  double mean_l = 0.0;
  for (std::size_t c = 0; c < k; ++c)
  {
    // Eq. 5: p(z | xi = c) = P(z = j | c) for a hard label j; sum_j P(z = j | c) p_j for probabilities.
    double l = 0.0;
    for (std::size_t j = 0; j < k; ++j)
      l += confusionAt(c, j) * p[j] / sum_p;
    cache_.l_term[c] = l;
    cache_.log_term[c] = flooredLog(l);
    mean_l += l / static_cast<double>(k);
  }
  cache_.l_term[k] = mean_l;  // unlabelled cell: uniform over the classes
  cache_.log_term[k] = flooredLog(mean_l);
  return cache_;
}

double CSemanticGridMap2D::classLikelihood(const CObservationPlaceClass& z, int cx, int cy) const
{
  const Cache& t = tableFor(z);
  if (cx < 0 || cy < 0 || cx >= size_x_ || cy >= size_y_)
    return t.l_term[num_classes_];
  const std::size_t i = static_cast<std::size_t>(cy) * size_x_ + cx;
  const int32_t d = distribution_index_[i];
  if (d < 0)
  {
    const uint8_t c = classes_[i];
    return t.l_term[c < num_classes_ ? c : num_classes_];
  }
  double l = 0.0;
  for (std::size_t c = 0; c < num_classes_; ++c)
    l += distributions_[static_cast<std::size_t>(d) * num_classes_ + c] * t.l_term[c];
  return l;
}

double CSemanticGridMap2D::logLikelihoodAt(const CObservationPlaceClass& z, double x, double y) const
{
  const Cache& t = tableFor(z);
  int cx = -1;
  int cy = -1;
  const bool inside = worldToCell(x, y, &cx, &cy);
  double ll;
  double p_free = 0.0;
  if (!inside)
    ll = t.log_term[num_classes_];
  else
  {
    const std::size_t i = static_cast<std::size_t>(cy) * size_x_ + cx;
    p_free = free_[i];
    const int32_t d = distribution_index_[i];
    if (d < 0)
    {
      const uint8_t c = classes_[i];
      ll = t.log_term[c < num_classes_ ? c : num_classes_];
    }
    else
      ll = z.hasClassInformation(num_classes_) ? flooredLog(classLikelihood(z, cx, cy)) : 0.0;
  }
  if (likelihoodOptions.occupancy_prior)
  {
    // Rottmann et al.: "we weight the particles inversely proportional to the occupancy probability at x_t";
    // MRPT grids store P(free) = 1 - P(occupied) (mrpt_extension.md, section 5). log(1) = 0 skips the log.
    if (p_free < 1.0)
    {
      const double floor_p = std::max(likelihoodOptions.occupancy_prior_floor, 1e-300);
      ll += std::log(std::max(floor_p, static_cast<double>(p_free)));
    }
  }
  return std::isfinite(ll) ? ll : MIN_LOG_LIKELIHOOD;
}

bool CSemanticGridMap2D::internal_canComputeObservationLikelihood(const mrpt::obs::CObservation& obs) const
{
  return IS_CLASS(obs, CObservationPlaceClass);
}

double CSemanticGridMap2D::internal_computeObservationLikelihood(const mrpt::obs::CObservation& obs,
                                                                 const mrpt::poses::CPose3D& taken_from) const
{
  // Neutral (0) for every other observation class: CMultiMetricMap sums all maps' log-likelihoods.
  if (!IS_CLASS(obs, CObservationPlaceClass))
    return 0.0;
  const auto& z = static_cast<const CObservationPlaceClass&>(obs);
  // The class is the robot's place: the cell at the robot pose (not at the sensor).
  return logLikelihoodAt(z, taken_from.x(), taken_from.y());
}

bool CSemanticGridMap2D::internal_insertObservation(const mrpt::obs::CObservation& /*obs*/,
                                                    const std::optional<const mrpt::poses::CPose3D>& /*robot_pose*/)
{
  return false;  // a static map: built from a labelled map, not from observations
}

bool CSemanticGridMap2D::isEmpty() const
{
  return std::all_of(classes_.begin(), classes_.end(), [](uint8_t c) { return c == SEMANTIC_CELL_UNLABELLED; }) &&
         distributions_.empty();
}

void CSemanticGridMap2D::saveMetricMapRepresentationToFile(const std::string& file_prefix) const
{
  // A plain PGM of class indices (255 unlabelled), row 0 at the top.
  std::ofstream out(file_prefix + "_classes.pgm", std::ios::binary);
  out << "P5\n" << size_x_ << ' ' << size_y_ << "\n255\n";
  for (int cy = size_y_ - 1; cy >= 0; --cy)
    out.write(reinterpret_cast<const char*>(&classes_[static_cast<std::size_t>(cy) * size_x_]), size_x_);
}

void CSemanticGridMap2D::getVisualizationInto(mrpt::opengl::CSetOfObjects& out) const
{
  out.clear();  // no 3D view of the classes (rviz shows them through the ROS side)
}

std::string CSemanticGridMap2D::asString() const
{
  std::ostringstream s;
  s << "CSemanticGridMap2D " << size_x_ << "x" << size_y_ << " cells of " << resolution_ << " m, " << num_classes_
    << " classes";
  return s.str();
}

uint8_t CSemanticGridMap2D::serializeGetVersion() const
{
  return 0;
}

void CSemanticGridMap2D::serializeTo(mrpt::serialization::CArchive& out) const
{
  out << x_min_ << y_min_ << resolution_ << static_cast<int32_t>(size_x_) << static_cast<int32_t>(size_y_)
      << static_cast<uint64_t>(num_classes_) << classes_ << free_ << distribution_index_ << distributions_
      << likelihoodOptions.epsilon << likelihoodOptions.alpha << likelihoodOptions.occupancy_prior
      << likelihoodOptions.occupancy_prior_floor << likelihoodOptions.confusion;
}

void CSemanticGridMap2D::serializeFrom(mrpt::serialization::CArchive& in, uint8_t version)
{
  switch (version)
  {
    case 0:
    {
      int32_t sx = 0;
      int32_t sy = 0;
      uint64_t k = 0;
      in >> x_min_ >> y_min_ >> resolution_ >> sx >> sy >> k >> classes_ >> free_ >> distribution_index_ >>
          distributions_ >> likelihoodOptions.epsilon >> likelihoodOptions.alpha >> likelihoodOptions.occupancy_prior >>
          likelihoodOptions.occupancy_prior_floor >> likelihoodOptions.confusion;
      size_x_ = sx;
      size_y_ = sy;
      num_classes_ = static_cast<std::size_t>(k);
      cache_ = Cache();
      break;
    }
    default:
      MRPT_THROW_UNKNOWN_SERIALIZATION_VERSION(version);
  }
}

}  // namespace semantic_places
