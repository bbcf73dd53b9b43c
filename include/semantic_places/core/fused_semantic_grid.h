/**
 * @file fused_semantic_grid.h
 * @brief The fused semantic map (rooms with Dempster-Shafer pignistic class probabilities, issue 8) as the semantic
 *        grid of the localizer (a class distribution per cell, semantic_grid_map.h): item 5 of issue 8.
 *
 * The fusion gives, per room r, the full-frame pignistic probability BetP_r(k) over its classes k (Smets' pignistic
 * transform, dempster_shafer.md; it sums to 1). The localizer's observation model (Rottmann et al. 2005, Eq. 5)
 * needs w_x(c) over the classes c of the place classifier. With g(k) the model class of fusion class k (its own name
 * or its class_map renaming, e.g. office=room; none when neither is a model class), K' model classes:
 *     w_r(c) = sum_{k : g(k) = c} BetP_r(k)  +  (1 / K') sum_{k : g(k) undefined} BetP_r(k)
 * the probability of classes the classifier does not know spread evenly (it does not discriminate). A room without
 * evidence (never observed), a cell outside every room and a cell outside the fused grid stay unlabelled: uniform
 * over the model classes, so they neither help nor hurt a particle.
 * Pure C++, no ROS, no MRPT.
 */
#ifndef SEMANTIC_PLACES_CORE_FUSED_SEMANTIC_GRID_H
#define SEMANTIC_PLACES_CORE_FUSED_SEMANTIC_GRID_H

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace semantic_places
{
/// The fused rooms on a grid (the content of semantic_places/SemanticGrid).
struct FusedRoomGrid
{
  double resolution = 0.05;          ///< m per cell
  int width = 0;                     ///< cells
  int height = 0;                    ///< cells
  double origin_x = 0.0;             ///< m, lower-left corner of cell (0, 0); not rotated
  double origin_y = 0.0;             ///< m
  std::vector<std::string> classes;  ///< fusion classes (the column order of probabilities)
  std::vector<uint16_t> room_ids;    ///< width * height, row 0 at the bottom; 0 = no room, r = room row r - 1
  std::vector<float> probabilities;  ///< rooms * classes, BetP per class of each room
  std::vector<uint8_t> observed;     ///< per room: 1 = has evidence, 0 = never observed

  /// Number of rooms (rows of probabilities).
  std::size_t rooms() const
  {
    return observed.size();
  }
  /// False with a reason when the sizes do not match, a room id has no row, or a value is not finite.
  bool validate(std::string* error) const;
};

/// Geometry of a target grid (the localizer's semantic grid): cell (cx, cy) at index cy * width + cx, y up.
struct GridGeometry
{
  int width = 0;
  int height = 0;
  double resolution = 0.05;  ///< m
  double origin_x = 0.0;     ///< m, lower-left corner
  double origin_y = 0.0;
};

/// A semantic layer for CSemanticGridMap2D::setDistributions(): a distribution index per cell, K values each.
struct SemanticLayer
{
  std::vector<int32_t> cell_distribution;  ///< per target cell: -1 (unlabelled, uniform) or a row of distributions
  std::vector<double> distributions;       ///< rows of K model-class probabilities (each sums to 1)
  std::size_t rooms_applied = 0;           ///< observed rooms that got a row
  std::size_t rooms_unknown = 0;           ///< rooms without evidence (left uniform)
  std::size_t labelled_cells = 0;          ///< target cells with a distribution
};

/**
 * g(k) for every fusion class: the index of its model class (its name, or class_map[name] when renamed), -1 when
 * the model has no such class.
 */
std::vector<int> modelClassOf(const std::vector<std::string>& fusion_classes,
                              const std::vector<std::string>& model_classes,
                              const std::map<std::string, std::string>& class_map);

/**
 * w_r(c) of the file comment from one room's BetP over the fusion classes (betp: one value per entry of
 * model_class_of), for num_model_classes classes; normalised (a row that sums to 0 gives the uniform distribution).
 */
std::vector<double> modelDistribution(const float* betp, const std::vector<int>& model_class_of,
                                      std::size_t num_model_classes);

/**
 * The semantic layer of a target grid from a fused grid: every target cell takes the room of the fused cell under
 * its centre. False with a reason for an invalid fused grid or target (no classes, empty grid).
 */
bool fusedToSemanticLayer(const FusedRoomGrid& fused, const GridGeometry& target,
                          const std::vector<std::string>& model_classes,
                          const std::map<std::string, std::string>& class_map, SemanticLayer* layer,
                          std::string* error);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_FUSED_SEMANTIC_GRID_H
