/**
 * @file training.h
 * @brief Turning labelled maps (through the scan simulator, as Rottmann et al. trained) and labelled scan
 *        sequences into feature datasets for the classifier, and classifying sequences for evaluation.
 */
#ifndef SEMANTIC_PLACES_CORE_TRAINING_H
#define SEMANTIC_PLACES_CORE_TRAINING_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/class_map.h"
#include "semantic_places/core/dataset.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/laser_features.h"
#include "semantic_places/core/laser_scan.h"
#include "semantic_places/core/scan_sequence.h"
#include "semantic_places/core/scan_simulator.h"

namespace semantic_places
{
using ProgressFn = std::function<void(const std::string&)>;

/**
 * Data augmentation of the simulated training scans (ours, not Rottmann et al.'s; every option is off by default,
 * which gives exactly the scans of the plain simulator). The labelled maps are drawings or SLAM grids that lack
 * most furniture, while a real robot sees chairs, tables, cabinets, open doors and glass: at the Intel poses the
 * real room scans have about half the beams on lines and several times the beam-to-beam differences of scans
 * simulated on the drawing (dev/experiments/intel_transfer.md).
 */
struct AugmentationOptions
{
  /// Clutter: obstacles per square metre of FREE cells of clutter_classes, drawn into the map before simulating.
  /// 0 = off. Each obstacle is a rectangle, centred in a random allowed cell, sides uniform in
  /// [clutter_min_size, clutter_max_size], heading uniform; only FREE cells of the allowed classes become OCCUPIED
  /// (doorways stay open unless listed).
  double clutter_density = 0.0;
  double clutter_min_size = 0.1;  ///< m
  double clutter_max_size = 0.6;  ///< m
  /// Target class names (after the class map) whose cells get clutter.
  std::vector<std::string> clutter_classes = {"room"};
  /// Independent clutter draws per map; the map's share of the samples is split evenly among them (>= 1).
  int clutter_realisations = 1;
  /// Probability that a simulated beam reports no return (glass, dark or specular surfaces), in [0, 1). 0 = off.
  double dropout = 0.0;

  /// Checks the ranges; false with a reason in *error.
  bool validate(std::string* error) const;
};

/**
 * Draws clutter (see AugmentationOptions) into the FREE cells of map whose class id is in class_ids. Uses
 * options.clutter_density, clutter_min_size and clutter_max_size; the obstacle count is
 * round(density * allowed area). Draws per obstacle from *rng, in order: cell, x and y offset in the cell, the two
 * sides, the heading. *placed (optional) gets the obstacle count. Deterministic for an rng state.
 * @return false with a reason when the options are invalid or the map cannot be rebuilt.
 */
bool addClutter(const LabelledMap& map, const std::vector<int>& class_ids, const AugmentationOptions& options,
                std::mt19937_64* rng, LabelledMap* out, std::size_t* placed, std::string* error);

/**
 * Replaces each beam of *scan, with probability p, by the no-return value of encoding (one uniform draw per beam
 * from *rng, in beam order). The scan's range_max is the scanner's max range.
 */
void applyDropout(double p, NoReturnEncoding encoding, std::mt19937_64* rng, LaserScan* scan);

/// How examples are drawn from labelled maps.
struct MapSamplingSettings
{
  ScanSimulatorConfig sensor;        ///< the robot's scanner: FOV, beams, max range (= L_max of the ScanPolicy), noise
  SamplingOptions sampling;          ///< robot radius, class balance
  std::size_t samples = 38500;       ///< in total over all maps (Rottmann et al.: 38,500), shared by labelled free area
  int threads = 2;                   ///< feature extraction threads; the result does not depend on it
  AugmentationOptions augmentation;  ///< clutter and beam dropout; off by default
};

/// Counts of what was left out while building a dataset or evaluating a sequence.
struct SkipCounts
{
  std::size_t unlabelled = 0;     ///< no place label (or mapped to "unlabelled")
  std::size_t unknown_class = 0;  ///< a label the class list / model does not have
  std::size_t invalid_scan = 0;   ///< no valid beam or unusable geometry (laser_scan.h rules)
};

/**
 * The target class list of a set of maps: every listed class of every map, renamed by class_map, "unlabelled"
 * dropped, in order of class id then map order. Fails (naming the file) when a map cannot be loaded.
 */
bool classesOfMaps(const std::vector<std::string>& map_paths, const ClassMap& class_map,
                   std::vector<std::string>* classes, std::string* error);

/**
 * Samples settings.samples poses over the labelled free cells of the maps (each map gets a share proportional to
 * its candidate area), simulates the scanner, applies policy and the extractor and appends the examples whose
 * (renamed) class is in out->class_names. out->class_names must be set; feature_names are set here.
 * settings.augmentation (off by default) draws clutter into each map (clutter_realisations maps per input map, with
 * separate seeded streams) and drops beams; with it off the scans are exactly the plain simulator's.
 * Deterministic for a seed, whatever the thread count.
 */
bool datasetFromMaps(const std::vector<std::string>& map_paths, const ClassMap& class_map,
                     const MapSamplingSettings& settings, const LaserFeatureExtractor& extractor,
                     const ScanPolicy& policy, uint64_t seed, Dataset* out, SkipCounts* skipped, std::string* error,
                     const ProgressFn& progress = ProgressFn());

/// Appends the labelled scans of a sequence (renamed by class_map) whose class is in out->class_names.
bool datasetFromSequence(const ScanSequence& sequence, const ClassMap& class_map,
                         const LaserFeatureExtractor& extractor, const ScanPolicy& policy, Dataset* out,
                         SkipCounts* skipped, std::string* error);

/**
 * Takes features out of training (ours): every column of *data whose name starts with one of prefixes is set to 0
 * in every row, so no weak classifier can split on it (a constant column only offers the constant classifier,
 * which every other feature offers too). The model keeps the full feature vector. An empty prefix is ignored.
 * @return the number of columns masked.
 */
std::size_t maskFeatures(const std::vector<std::string>& prefixes, Dataset* data);

/// Extracts features of many scans in parallel; valid[i] = 0 where the scan has no valid beam.
void extractAll(const std::vector<const LaserScan*>& scans, const LaserFeatureExtractor& extractor,
                const ScanPolicy& policy, int threads, std::vector<float>* features, std::vector<uint8_t>* valid);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_TRAINING_H
