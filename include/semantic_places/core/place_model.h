/**
 * @file place_model.h
 * @brief The versioned, human-readable YAML model file of a place classifier (decision list of AdaBoost stages)
 *        with everything needed to refuse a model that does not fit the running feature extractor.
 *
 * File layout (format_version 1); unknown keys are ignored, so later versions may add keys:
 * @code{.yaml}
 * format: semantic_places/place_model
 * format_version: 1
 * created_by: train 1.0                  # free text
 * classes: [corridor, doorway, room]     # class index = position
 * features:
 *   set_id: laser_features/v1            # identity of the feature extractor
 *   version: 1
 *   count: 150
 *   names: [...]                         # count names, in feature-vector order
 *   config: {max_range: 30.0, ...}       # numeric extractor settings
 * scanner: {max_range: 30, fov: 6.28, beams: 360}   # free key/values (strings)
 * training: {seed: 1, ...}                           # free key/values (strings)
 * decision_list:
 *   order: [room, corridor, doorway]     # list order; the last class is the default
 *   stages:                              # K - 1 stages
 *     - positive: room
 *       negatives: [corridor, doorway]   # the later classes, in order
 *       calibration: {a: 0.8, b: -0.1}   # P = 1/(1+exp(-2(a F + b)))
 *       rounds: 2                        # T = number of stumps
 *       training_error: 0.01             # optional, at T
 *       validation_error: 0.02           # optional, at T
 *       stumps:                          # F(x) = sum alpha h(x), in this order
 *         - {feature: 3, name: area, kind: threshold, polarity: 1, theta: 2.5, alpha: 0.4}
 *         - {feature: 7, name: n_monitors, kind: interval, polarity: -1, theta_lo: 0.5, theta_hi: 2.5, alpha: 0.2}
 * hmm:                                   # optional (hmm_filter.h, Rottmann et al. Eq. 4); files without it load
 *   classes: [corridor, doorway, room]   # must equal classes
 *   move_threshold_m: 0.05               # odometry step (m) above which the action is MOVE
 *   move_threshold_rad: 0.05             # rad
 *   observation: [[0.9, 0.05, 0.05], ...]      # K rows of K, P(z = j | xi = i), rows sum to 1 (within 1e-6)
 *   transition_move: [[0.95, 0.04, 0.01], ...] # P(xi_t = j | xi_{t-1} = i, MOVE)
 *   transition_stay: [[0.99, 0.005, 0.005], ...]
 *   notes: {observation: "...", ...}     # optional free key/values (how the matrices were estimated)
 * vision:                                # optional (panoramic_counts.h); files without it are laser-only models
 *   types: [monitor, coffee_machine]     # object types of the vision count features, which are the last
 *                                        # features, named vision_count_<type> (Rottmann et al.: counts per type)
 * @endcode
 * threshold: h = +1 if p f < p theta, else -1 (Rottmann et al. 2005, Eq. 1); interval: h = p if
 * theta_lo < f < theta_hi, else -p (Eq. 2). Floating-point numbers are written in the shortest form that reads back
 * to the same double (at most max_digits10 = 17 significant digits), so a reloaded model classifies bit-identically.
 */
#ifndef SEMANTIC_PLACES_CORE_PLACE_MODEL_H
#define SEMANTIC_PLACES_CORE_PLACE_MODEL_H

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "semantic_places/core/decision_list.h"
#include "semantic_places/core/hmm_filter.h"

namespace semantic_places
{
/// Value of the "format" key.
constexpr const char* PLACE_MODEL_FORMAT = "semantic_places/place_model";
/// The format version this build writes and reads.
constexpr int PLACE_MODEL_FORMAT_VERSION = 1;

/// Largest model file loadPlaceModel() reads (32 MiB; the shipped models are under 200 kB). The YAML node tree takes
/// far more memory than the text, so a larger file is refused as corrupt before it is read.
constexpr std::size_t MAX_PLACE_MODEL_BYTES = std::size_t{32} << 20;

/// A place classifier with its provenance.
struct PlaceModel
{
  std::string created_by = "semantic_places";                  ///< free text: tool and version
  std::vector<std::string> classes;                            ///< must equal classifier.classes()
  std::string feature_set_id;                                  ///< identity of the feature extractor
  int feature_version = 0;                                     ///< version of that extractor
  std::vector<std::string> feature_names;                      ///< in feature-vector order
  std::vector<std::pair<std::string, double>> feature_config;  ///< numeric extractor settings
  std::vector<std::pair<std::string, std::string>> scanner;    ///< free key/values the caller fills
  std::vector<std::pair<std::string, std::string>> training;   ///< free key/values: data, seed, sizes, accuracy
  DecisionList classifier;
  std::optional<HmmModel> hmm;                                 ///< the temporal filter's model, when estimated
  std::vector<std::pair<std::string, std::string>> hmm_notes;  ///< free key/values of hmm.notes (provenance)
  /// Object types of the panoramic vision count features (empty: a laser-only model). The last
  /// vision_types.size() feature_names are visionFeatureName(type) of these types, in this order.
  std::vector<std::string> vision_types;
};

/// Prefix of the vision count feature names.
constexpr const char* VISION_FEATURE_PREFIX = "vision_count_";
/// Name of the vision count feature of an object type: "vision_count_<type>".
inline std::string visionFeatureName(const std::string& type)
{
  return VISION_FEATURE_PREFIX + type;
}

/**
 * Writes model as YAML to path atomically (temporary file in the same folder, then rename).
 * @return false with "<path>: <problem>" in *error (if not null) when the model is inconsistent or writing fails.
 */
bool savePlaceModel(const std::string& path, const PlaceModel& model, std::string* error);

/**
 * Reads and checks a model file. Never throws: a missing, truncated, non-YAML, wrong-format, wrong-version or
 * inconsistent file (feature index out of range, names count != count, unknown stage classes, alpha not finite...),
 * a file that is not a regular file or is larger than MAX_PLACE_MODEL_BYTES returns false with "<path>: <where>:
 * <problem>" in *error (if not null); *model is then unchanged.
 */
bool loadPlaceModel(const std::string& path, PlaceModel* model, std::string* error);

/**
 * The YAML text savePlaceModel writes.
 * @return false with "<problem>" in *error when the model is inconsistent.
 */
bool placeModelToYaml(const PlaceModel& model, std::string* yaml, std::string* error);

/// Parses YAML text like loadPlaceModel; source names the text in error messages ("<source>: ...").
bool placeModelFromYaml(const std::string& yaml, const std::string& source, PlaceModel* model, std::string* error);

/**
 * Checks that a feature extractor with this set id and these feature names produces the vectors the model expects.
 * @return false with a message naming the first mismatch in *error (if not null).
 */
bool checkFeatureCompatibility(const PlaceModel& model, const std::string& set_id,
                               const std::vector<std::string>& names, std::string* error);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_PLACE_MODEL_H
