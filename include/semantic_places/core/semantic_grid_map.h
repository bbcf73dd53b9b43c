/**
 * @file semantic_grid_map.h
 * @brief CSemanticGridMap2D: an MRPT metric map holding a place class (or a class distribution) per cell and the
 *        semantic observation model of Rottmann et al. 2005, Eq. 5: p(z_t | m, x_t) = p(z_t | xi(x_t)), times the
 *        occupancy prior p(x_t | m) (particles weighted inversely to the occupancy probability at x_t).
 *
 * Log-likelihood of a CObservationPlaceClass z at robot pose x (returned by computeObservationLikelihood()):
 *   alpha * log(eps + (1 - eps) * L(z | x))  +  [occupancy prior]  log(max(floor, P(free at x)))
 * with L(z | x) = sum_c w_x(c) P(z | c): w_x the cell's class distribution (one-hot for a class-id cell, uniform
 * over the K classes for an unlabelled cell), P(z = j | c) the classifier's confusion matrix for a hard label j,
 * and sum_j P(z = j | c) p_j for a probability vector p (the soft form of HmmFilter::updateSoft). Every term is
 * finite (eps > 0 or a finite floor on the likelihood). The prior is added once per observation of this class, so
 * it is applied once per update when the sensory frame holds one CObservationPlaceClass. Any other observation
 * class scores 0 (neutral), as CMultiMetricMap sums its maps' log-likelihoods.
 *
 * Registered with MRPT's map factory as "semantic_places::CSemanticGridMap2D" and "semanticGrid": a
 * CMultiMetricMap INI section `semanticGrid_count=1` with [MetricMap_semanticGrid_00_creationOpts] (min_x, max_x,
 * min_y, max_y, resolution, num_classes) and [MetricMap_semanticGrid_00_likelihoodOpts] (epsilon, alpha,
 * occupancy_prior, occupancy_prior_floor, accuracy or confusion: K*K numbers row-major) creates it.
 */
#ifndef SEMANTIC_PLACES_CORE_SEMANTIC_GRID_MAP_H
#define SEMANTIC_PLACES_CORE_SEMANTIC_GRID_MAP_H

#include <mrpt/config/CLoadableOptions.h>
#include <mrpt/maps/CMetricMap.h>
#include <mrpt/maps/COccupancyGridMap2D.h>
#include <mrpt/serialization/CSerializable.h>

#include <cstdint>
#include <string>
#include <vector>

namespace semantic_places
{
class LabelledMap;
class CObservationPlaceClass;

/// Class index stored in cells without a class.
constexpr uint8_t SEMANTIC_CELL_UNLABELLED = 255;

/// A 2D grid of place classes with the semantic observation model of Rottmann et al. Eq. 5.
class CSemanticGridMap2D : public mrpt::maps::CMetricMap
{
  DEFINE_SERIALIZABLE(CSemanticGridMap2D, semantic_places)

public:
  /// An empty grid covering [x_min, x_max] x [y_min, y_max] with num_classes classes, every cell unlabelled.
  CSemanticGridMap2D(double x_min = -10, double x_max = 10, double y_min = -10, double y_max = 10,
                     double resolution = 0.1, std::size_t num_classes = 2);

  /// Parameters of the observation model.
  struct TLikelihoodOptions : public mrpt::config::CLoadableOptions
  {
    double epsilon = 0.1;                 ///< floor: eps + (1 - eps) L, in [0, 1)
    double alpha = 1.0;                   ///< tempering exponent of the class term, in (0, 1]
    bool occupancy_prior = true;          ///< add log(max(floor, P(free))) once per place observation
    double occupancy_prior_floor = 1e-3;  ///< > 0
    /// P(z = j | c), K*K row-major; empty = symmetric with `accuracy` (INI key) on the diagonal.
    std::vector<double> confusion;

    void loadFromConfigFile(const mrpt::config::CConfigFileBase& source, const std::string& section) override;
    void dumpToTextStream(std::ostream& out) const override;
  } likelihoodOptions;

  /// Smallest finite log-likelihood a term may return (used when eps = 0 and L = 0).
  static constexpr double MIN_LOG_LIKELIHOOD = -50.0;

  /**
   * Resizes to the labelled map and copies its classes: class_of_id[id] is the class index (0..K-1) of class id
   * `id` (1..255), SEMANTIC_CELL_UNLABELLED for ids to ignore (ids beyond the vector's size too). The occupancy
   * prior is taken from the map's cell states (FREE 1, UNKNOWN 0.5, OCCUPIED 0). Requires origin yaw 0.
   * @return false with a reason in *error.
   */
  bool loadFromLabelledMap(const LabelledMap& map, const std::vector<uint8_t>& class_of_id, std::string* error);
  /// Takes P(free) per cell from an occupancy grid of the same geometry (cells outside it get 0.5).
  void setOccupancyPrior(const mrpt::maps::COccupancyGridMap2D& grid);

  /// Number of classes K.
  std::size_t numClasses() const
  {
    return num_classes_;
  }
  int sizeX() const
  {
    return size_x_;
  }
  int sizeY() const
  {
    return size_y_;
  }
  double resolution() const
  {
    return resolution_;
  }
  double xMin() const
  {
    return x_min_;
  }
  double yMin() const
  {
    return y_min_;
  }
  /// Class index of cell (cx, cy); SEMANTIC_CELL_UNLABELLED outside or unlabelled.
  uint8_t cellClass(int cx, int cy) const;
  /// Sets the class index of a cell (ignored outside); a class >= K is stored as unlabelled.
  void setCellClass(int cx, int cy, uint8_t class_index);
  /// Gives a cell a class distribution (K values, normalised here) instead of a single class.
  void setCellDistribution(int cx, int cy, const std::vector<double>& distribution);
  /**
   * Replaces every cell's class by a distribution (issue 8, the fused map): cell_distribution (size_x * size_y, y
   * up) holds -1 (unlabelled: uniform) or a row of distributions (K values per row, each normalised here; a row
   * summing to 0 is uniform). The single-class cells are cleared. False (grid unchanged) on a size mismatch or a
   * row index out of range.
   */
  bool setDistributions(const std::vector<int32_t>& cell_distribution, const std::vector<double>& distributions);
  /// P(free) used by the prior at cell (cx, cy) (1 until set).
  float cellFree(int cx, int cy) const;
  void setCellFree(int cx, int cy, float p_free);
  /// Cell containing world point (x, y); false outside the grid.
  bool worldToCell(double x, double y, int* cx, int* cy) const;

  /**
   * L(z | x) of the class term (before the floor) for cell (cx, cy) and observation z, as in the file comment;
   * 1 / K-weighted for unlabelled and out-of-grid cells. Returns 1 for an observation without class information.
   */
  double classLikelihood(const CObservationPlaceClass& z, int cx, int cy) const;
  /// The class terms alpha * log(eps + (1 - eps) L(z | c)) of z for c = 0..K-1, then [K] for unlabelled and
  /// out-of-grid cells (all 0 without class information); the table logLikelihoodAt() looks up.
  const std::vector<double>& classLogTerms(const CObservationPlaceClass& z) const
  {
    return tableFor(z).log_term;
  }
  /// True when cell (cx, cy) holds a class distribution (setCellDistribution) rather than a single class.
  bool cellHasDistribution(int cx, int cy) const;
  /// The full log-likelihood of z with the robot at (x, y) (what the particle filter adds), always finite.
  double logLikelihoodAt(const CObservationPlaceClass& z, double x, double y) const;

  bool isEmpty() const override;
  void saveMetricMapRepresentationToFile(const std::string& file_prefix) const override;
  void getVisualizationInto(mrpt::opengl::CSetOfObjects& out) const override;
  std::string asString() const override;

protected:
  void internal_clear() override;
  bool internal_insertObservation(const mrpt::obs::CObservation& obs,
                                  const std::optional<const mrpt::poses::CPose3D>& robot_pose) override;
  double internal_computeObservationLikelihood(const mrpt::obs::CObservation& obs,
                                               const mrpt::poses::CPose3D& taken_from) const override;
  bool internal_canComputeObservationLikelihood(const mrpt::obs::CObservation& obs) const override;

  // clang-format off
  MAP_DEFINITION_START(CSemanticGridMap2D)
  double min_x = -10.0, max_x = 10.0, min_y = -10.0, max_y = 10.0, resolution = 0.1;
  uint64_t num_classes = 2;
  semantic_places::CSemanticGridMap2D::TLikelihoodOptions likelihoodOpts;
  MAP_DEFINITION_END(CSemanticGridMap2D)
  // clang-format on

private:
  double x_min_ = 0.0;
  double y_min_ = 0.0;
  double resolution_ = 0.1;
  int size_x_ = 0;
  int size_y_ = 0;
  std::size_t num_classes_ = 2;
  std::vector<uint8_t> classes_;             ///< size_x_ * size_y_ class indices (y up, row-major)
  std::vector<float> free_;                  ///< size_x_ * size_y_ P(free) of the prior
  std::vector<int32_t> distribution_index_;  ///< -1, or an index into distributions_ (/ K)
  std::vector<double> distributions_;        ///< K values per distribution cell

  /// Per-observation table (K + 1 entries: the classes, then "unlabelled") of the floored, tempered class term.
  struct Cache
  {
    const void* observation = nullptr;
    int32_t label = -2;
    std::vector<double> probabilities;
    double epsilon = -1.0;
    double alpha = -1.0;
    std::vector<double> confusion;
    std::vector<double> log_term;  ///< alpha * log(eps + (1 - eps) L) per class, [K] = unlabelled
    std::vector<double> l_term;    ///< L per class, [K] = unlabelled
  };
  mutable Cache cache_;

  const Cache& tableFor(const CObservationPlaceClass& z) const;
  double confusionAt(std::size_t c, std::size_t j) const;
  double flooredLog(double l) const;
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_SEMANTIC_GRID_MAP_H
