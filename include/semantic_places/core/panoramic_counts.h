/**
 * @file panoramic_counts.h
 * @brief Vision features of Rottmann et al. (AAAI 2005, "Features from Vision and Laser Data"): for each object type
 *        the number of objects of that type detected in one panoramic vision observation (their robot: 8 images over
 *        360 deg from a pan/tilt unit). ROS-free.
 *
 * PanoramaAccumulator gathers per-frame detections either over the last N images (a pan unit sweeping N images over
 * 360 deg) or over a sliding time window (a fixed camera on a moving robot) and reports the per-type counts in a
 * fixed type order: the vision feature vector that is appended to the laser features (feature names
 * visionFeatureName(type), see place_model.h). simulatePanorama() draws the same counts from a generated world, for
 * training and for the paper's experiment.
 */
#ifndef SEMANTIC_PLACES_CORE_PANORAMIC_COUNTS_H
#define SEMANTIC_PLACES_CORE_PANORAMIC_COUNTS_H

#include <cstddef>
#include <deque>
#include <random>
#include <string>
#include <vector>

#include "semantic_places/core/run_simulator.h"
#include "semantic_places/core/world_generator.h"

namespace semantic_places
{
/// How detections are gathered into one vision observation.
struct PanoramaConfig
{
  enum class Mode
  {
    IMAGES,      ///< the last `images` frames form one panorama (pan unit)
    TIME_WINDOW  ///< the frames of the last `window` seconds (fixed camera)
  };
  Mode mode = Mode::IMAGES;
  int images = 8;                  ///< frames per panorama (Rottmann et al.: 8 over 360 deg)
  double window = 2.0;             ///< s, TIME_WINDOW only
  double min_score = 0.0;          ///< detections below this score are not counted
  std::vector<std::string> types;  ///< object types counted, in feature order

  /// False with "<key>: <problem>" when images < 1, window <= 0, min_score outside [0, 1] or types empty/duplicated.
  bool validate(std::string* error) const;
};

/// "images" / "time_window"; parse returns false for anything else.
const char* panoramaModeName(PanoramaConfig::Mode mode);
bool parsePanoramaMode(const std::string& name, PanoramaConfig::Mode* mode);

/// One detection as the accumulator needs it.
struct CountedDetection
{
  std::string type;
  double score = 1.0;
};

/// Accumulates per-frame detections into per-type counts (see the file comment).
class PanoramaAccumulator
{
public:
  PanoramaAccumulator() = default;
  explicit PanoramaAccumulator(PanoramaConfig config) : config_(std::move(config))
  {
  }
  /**
   * Adds one camera frame with stamp t (s). A stamp older than the newest one (bag loop, clock reset) clears the
   * history first. Types not in config().types and detections below min_score are ignored.
   */
  void addFrame(double t, const std::vector<CountedDetection>& detections);
  /// True once a full observation is available: `images` frames, or frames spanning `window` seconds.
  bool ready() const;
  /// Per-type counts over the current observation, in config().types order (counts so far when not ready()).
  std::vector<float> counts() const;
  /// Frames in the current observation.
  std::size_t frames() const
  {
    return frames_.size();
  }
  void reset()
  {
    frames_.clear();
  }
  const PanoramaConfig& config() const
  {
    return config_;
  }

private:
  struct Frame
  {
    double t = 0.0;
    std::vector<int> type_index;
  };
  PanoramaConfig config_;
  std::deque<Frame> frames_;
  double first_t_ = 0.0;  ///< stamp of the first frame since the last reset
  bool have_first_ = false;
};

/// Settings of a simulated panoramic vision observation in a generated world.
struct PanoramaSimulation
{
  int images = 8;             ///< images over 360 deg (their centres 2 pi / images apart)
  CameraMount mount;          ///< camera on the robot (z = height); yaw is the first image's direction
  CameraConfig camera;        ///< fov, vertical_fov, min/max range, miss_rate, false_alarm_rate, false types
  ExtrusionConfig extrusion;  ///< heights for the line of sight
};

/**
 * Simulates one panorama at robot pose (x, y, theta) (map frame): for each of the `images` images (direction theta +
 * mount.yaw + k 2 pi / images), every object of world inside its horizontal field of view, horizontal range
 * [min_range, max_range] and vertical field of view with a free line of sight (ExtrudedWorld::lineOfSight, ignoring
 * the last occlusion_tolerance m) is detected unless missed (probability miss_rate), plus Poisson(false_alarm_rate)
 * false alarms per image of a type drawn uniformly from camera.false_alarm_types (or the world's object types). An
 * object in the overlap of two images is counted in both, as with a real pan unit. Draws from *rng per image: one
 * uniform per visible object, then the Poisson count and one uniform per false alarm. Returns per-type counts in
 * types order (other types are ignored).
 */
std::vector<float> simulatePanorama(const World& world, const ExtrudedWorld& extruded, double x, double y, double theta,
                                    const PanoramaSimulation& sim, const std::vector<std::string>& types,
                                    std::mt19937_64* rng);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_PANORAMIC_COUNTS_H
