/**
 * @file semantic_map.h
 * @brief Rooms labelled by Dempster-Shafer fusion of object detections, place-classifier output and the corridor
 *        rules (Siemiatkowska et al.), with per-class belief / plausibility / uncertainty grid layers.
 *
 * Evidence sources and their masses (one binary frame per class, ds_fusion.h):
 *  - objects: each object *instance* is fused once (Dempster's rule assumes distinct sources): detections of the
 *    same type within association_radius are one instance, fused into its room with the learned masses of its type
 *    (Eq. 10-13) once it has been seen min_sightings times. The room is the segmentation's room at the object's
 *    position (pulled back wall_margin towards the sensor, so that an object on a wall is not put behind it, and,
 *    for an object on furniture, the first room cell along its line of sight within sight_line_search), so
 *    objects seen through an open door vote for the room behind the door, not for the robot's room;
 *  - the place classifier: per room the mean class probabilities p of the scans taken in it give, for every fusion
 *    class with the same name, (w p, w (1 - p), 1 - w) with w = place_weight n / (n + place_n0) (n scans); this is
 *    recomputed, not fused per scan, so that thousands of correlated scans do not saturate the masses;
 *  - the corridor rules (room shape: eccentricity, compactness, longest side; RoomSegmentation::is_corridor): a
 *    corridor gets (c, 0, 1 - c) for class corridor and (0, c, 1 - c) for every other class; a room (0, c, 1 - c)
 *    for corridor. Applied only to rooms with at least one observation, so that a room never observed keeps
 *    m_uh = 1 for every class.
 * A room's state per class is objects (+) place (+) corridor (+) absence (absence_weight > 0) (+) size
 * (area_weight > 0; both our additions) under the chosen rule (Eq. 5-9 or Yager).
 *
 * Grids: the room-id image follows the image convention of room_segmentation.h (row 0 at the top); the layers are
 * in nav_msgs/OccupancyGrid order (row 0 at the bottom, y increasing), int8 round(100 p), -1 outside every room.
 * Pure C++ (OpenCV, yaml-cpp), no ROS.
 */
#ifndef SEMANTIC_PLACES_CORE_SEMANTIC_MAP_H
#define SEMANTIC_PLACES_CORE_SEMANTIC_MAP_H

#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semantic_places/core/class_map.h"
#include "semantic_places/core/ds_fusion.h"

namespace semantic_places
{
/// How a room's class is decided from its per-class states.
enum class FusionDecision
{
  BELIEF,      ///< argmax Bel = m_h; ties by BetP, then by the class's number of training places
  PIGNISTIC,   ///< argmax BetP = m_h + m_uh / 2 per class frame
  FULL_FRAME,  ///< argmax BetP of the full-frame refinement (FrameMass::fromBinary(), Dempster on all classes)
};

/// Parses "belief" / "pignistic" / "full_frame".
bool parseFusionDecision(const std::string& text, FusionDecision* decision);
/// "belief" / "pignistic" / "full_frame".
std::string fusionDecisionName(FusionDecision decision);

/// Settings of SemanticMap (defaults: config/semantic_fusion.yaml).
struct FusionConfig
{
  CombinationRule rule = CombinationRule::DEMPSTER;  ///< Eq. 5-9 (paper) or Yager
  FusionDecision decision = FusionDecision::BELIEF;
  double min_belief = 0.0;          ///< below it (BELIEF) a room is "unknown"
  double min_object_mass = 0.0;     ///< object types whose largest m_h / m_nh is below this give no evidence (0: paper)
  double min_score = 0.5;           ///< detections with a lower detector score are ignored
  double association_radius = 0.6;  ///< m, same-type detections closer than this are one object instance
  int min_sightings = 2;            ///< sightings before an instance is fused (false alarms rarely repeat)
  double wall_margin = 0.3;         ///< m, the object's room is looked up this far back towards the sensor
  /**
   * m, an object whose wall_margin point is no room's (a wall, or deep furniture: its cells are no room's) is looked
   * up further back along its line of sight, up to this distance from it, before its own cell (which may be the
   * neighbour's behind the thin wall at the back of a bench) and snap_radius; the camera saw it, so the cells between
   * them are in its room. 0: off (own cell, then the snap, as before this option). 2 m crosses a 0.9 m bench seen at
   * 27 deg or more from the wall.
   */
  double sight_line_search = 2.0;
  double snap_radius = 0.5;   ///< m, an object outside every room goes to the nearest room cell within this
  bool use_place = true;      ///< fuse the place classifier's output
  double place_weight = 0.5;  ///< w of the place evidence (reliability of the classifier)
  double place_n0 = 20.0;     ///< scans for half the weight
  std::vector<std::string> place_ignore = {"doorway"};  ///< scans whose top class is one of these are skipped
  /**
   * Fusion class -> place classifier class, for a classifier coarser than the fusion (e.g. office=room,
   * kitchen=room: the classifier's "room" covers both). Fusion class k is covered by its target when the classifier
   * has that class, else by the classifier class of k's own name (so one map serves coarse and fine classifiers).
   * The mean probability p of the covering class gives k (w p, w (1 - p), 1 - w) when k is the only fusion class it
   * covers, and (0, w (1 - p), 1 - w (1 - p)) when it covers several (the coarse focal set {k, ...} projected on k's
   * binary frame: it cannot single k out, only its complement speaks against k). Uncovered classes get no place
   * evidence. Empty: names must match (as before).
   */
  ClassMap place_class_map;
  /**
   * Decision (BELIEF and PIGNISTIC), our option: the best class is only taken when its belief exceeds its disbelief
   * (m_h > m_nh); otherwise the room stays unknown. Off (the paper's argmax, ties by training places): a room with
   * no support for any class then gets the most frequent class that nothing speaks against, which is right more
   * often than not in the generated buildings (75.8 % of the visited rooms vs 64.2 % with this on, README).
   */
  bool require_support = false;
  bool use_corridor_rules = true;  ///< fuse the segmentation's corridor flag
  double corridor_mass = 0.6;      ///< c of the corridor-rule evidence
  /**
   * Our addition (0 = off, the paper's variant): evidence from the absence of objects. For every object type i
   * with masses that has no instance fused in an observed room, each class k gets (0, w q m_h(i, k), 1 - w q m_h)
   * with q the room's camera coverage (addCameraView()) and w this weight: the support i would have given k had it
   * been there, turned against k and discounted by the chance it would have been seen.
   */
  double absence_weight = 0.0;
  /**
   * Our addition (0 = off, the paper's variant): weight w of the room-area evidence (MassTable::area, learned by
   * learn_masses --area-edges): an observed room not flagged as a corridor gets its area bin's masses discounted by
   * w. The area is that of the smallest rectangle around the room's cells (furniture along a wall does not shrink
   * it). Needs a mass table with a room_area section.
   */
  double area_weight = 0.0;
  std::size_t max_place_samples = 200000;  ///< oldest place samples are dropped beyond this

  /// False with a reason naming the field when a value is out of range.
  bool validate(std::string* error) const;
};

/// One object detection in the map frame.
struct ObjectObservation
{
  std::string type;
  double score = 1.0;
  double x = 0.0;  ///< m, map frame
  double y = 0.0;
  bool has_sensor = false;  ///< sensor_x / sensor_y valid (used for the wall margin)
  double sensor_x = 0.0;    ///< m, camera position in the map frame
  double sensor_y = 0.0;
};

/// The place classifier's output at a robot position, as fusion evidence. (Not semantic_localizer.h's
/// PlaceObservation: both libraries are loaded into one manager, so the names must differ.)
struct PlaceEvidence
{
  double x = 0.0;  ///< m, robot position in the map frame
  double y = 0.0;
  std::vector<std::string> classes;   ///< the classifier's class names
  std::vector<double> probabilities;  ///< one per class
};

/// A fused object instance.
struct Landmark
{
  std::string type;
  double x = 0.0;  ///< m, mean of its sightings
  double y = 0.0;
  double sensor_x = 0.0;  ///< m, sensor position of the first sighting (has_sensor false: = x, y)
  double sensor_y = 0.0;
  bool has_sensor = false;
  int sightings = 0;
  double score = 0.0;  ///< best detector score
  int room = 0;        ///< room id it was fused into (0: none yet / outside every room)
};

/// The fused state of one room.
struct RoomState
{
  int id = 0;  ///< room id of the label image (>= 1)
  bool is_corridor = false;
  std::vector<BinaryMass> objects;       ///< per class: Dempster/Yager combination of the fused instances
  std::vector<BinaryMass> place;         ///< per class: place classifier evidence
  std::vector<BinaryMass> corridor;      ///< per class: corridor-rule evidence
  std::vector<BinaryMass> absence;       ///< per class: evidence from absent objects (absence_weight > 0)
  std::vector<BinaryMass> size;          ///< per class: room-area evidence (area_weight > 0)
  double area = 0.0;                     ///< m^2, the smallest rectangle around the room's cells
  double coverage = 0.0;                 ///< fraction of the room's cells inside a camera view so far (addCameraView())
  std::vector<std::string> fused_types;  ///< object types with an instance fused into the room
  std::vector<BinaryMass> total;         ///< per class: objects (+) place (+) corridor (+) absence (+) size
  std::vector<double> conflict;          ///< per class: largest conflict K of any combination so far
  int label = -1;                        ///< decided class index, -1 unknown
  double label_score = 0.0;              ///< the decision's value (Bel, BetP or full-frame BetP)
  int instances = 0;                     ///< object instances fused
  int place_samples = 0;                 ///< classifier scans used
  std::vector<double> place_sum;         ///< sum of the classifier probabilities per classifier class
  cv::Rect bbox;                         ///< layer cells (OccupancyGrid order) of the room
  double centroid_x = 0.0;               ///< m
  double centroid_y = 0.0;
  bool observed() const
  {
    return instances > 0 || place_samples > 0;
  }
};

/// A rectangle of layer cells (OccupancyGrid order) that changed; empty when nothing did.
struct DirtyRect
{
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  bool empty() const
  {
    return width <= 0 || height <= 0;
  }
  /// The union of two rectangles.
  DirtyRect unite(const DirtyRect& other) const;
};

/// Which layer of a class.
enum class LayerKind
{
  BELIEF = 0,
  PLAUSIBILITY = 1,
  UNCERTAINTY = 2
};

/// Counters of SemanticMap.
struct FusionCounters
{
  std::size_t detections = 0;
  std::size_t low_score = 0;
  std::size_t unknown_type = 0;
  std::size_t outside_rooms = 0;  ///< instances fused nowhere (no room near the object)
  std::size_t instances = 0;      ///< landmarks created
  std::size_t fused = 0;          ///< instances fused into a room
  std::size_t place_samples = 0;
  std::size_t place_rejected = 0;  ///< wrong class list, ignored class or outside rooms
};

/**
 * The semantic map. Evidence (landmarks and place samples, map frame) is stored, so a new segmentation (setRooms())
 * re-fuses everything, and save() / load() keep a map across restarts.
 */
class SemanticMap
{
public:
  SemanticMap() = default;
  /// Throws std::invalid_argument when the config does not validate or the table has no classes.
  SemanticMap(const MassTable& masses, const FusionConfig& config);

  /**
   * Sets the rooms: labels CV_32SC1 room ids (0 = no room), image convention (row 0 at the top), corridor_ids the
   * rooms the corridor rules call corridors; the grid's lower-left corner is at (origin_x, origin_y), rotated by
   * origin_yaw. Re-fuses all stored evidence. False with a reason for a bad image or resolution.
   */
  bool setRooms(const cv::Mat& labels, const std::vector<int>& corridor_ids, double resolution, double origin_x,
                double origin_y, double origin_yaw, std::string* error);
  bool hasRooms() const
  {
    return width_ > 0;
  }

  /// Adds one detection; returns the layer cells that changed (empty unless an instance was fused).
  DirtyRect addObject(const ObjectObservation& observation);
  /// Adds one classifier output; returns the layer cells that changed.
  DirtyRect addPlace(const PlaceEvidence& observation);
  /**
   * Marks the cells of the camera's room inside its horizontal field of view hfov (rad) between min_range and
   * max_range (m) from (x, y) looking along yaw (map frame), rays stopping where the room ends; updates the room's
   * coverage. The vertical field of view is not modelled. Coverage is not saved and restarts with setRooms().
   * Returns the layer cells that changed (only with absence_weight > 0, when the coverage grew by 1 % or more).
   */
  DirtyRect addCameraView(double x, double y, double yaw, double hfov, double min_range, double max_range);

  /// Room id at a map-frame point (0: none).
  int roomAt(double x, double y) const;
  /// The state of a room, nullptr when unknown.
  const RoomState* room(int id) const;
  /// All rooms by id.
  const std::map<int, RoomState>& rooms() const
  {
    return rooms_;
  }

  const std::vector<std::string>& classes() const
  {
    return masses_.classes;
  }
  const MassTable& masses() const
  {
    return masses_;
  }
  const FusionConfig& config() const
  {
    return config_;
  }
  const std::vector<Landmark>& landmarks() const
  {
    return landmarks_;
  }
  const FusionCounters& counters() const
  {
    return counters_;
  }
  /// Layer width and height in cells (OccupancyGrid order), resolution (m), lower-left corner, yaw.
  int width() const
  {
    return width_;
  }
  int height() const
  {
    return height_;
  }
  double resolution() const
  {
    return resolution_;
  }
  double originX() const
  {
    return origin_x_;
  }
  double originY() const
  {
    return origin_y_;
  }
  double originYaw() const
  {
    return origin_yaw_;
  }
  /// The layer of a class (index into classes()): width() * height() int8, OccupancyGrid order.
  const std::vector<int8_t>& layer(int class_index, LayerKind kind) const;
  /// Copies a rectangle of a layer, row by row, into *out.
  void copyRect(int class_index, LayerKind kind, const DirtyRect& rect, std::vector<int8_t>* out) const;
  /// The whole grid as a DirtyRect.
  DirtyRect fullRect() const;
  /**
   * The cells of a room as rectangles (layer cells, OccupancyGrid order): its row spans, vertically merged where
   * consecutive rows have the same span (one rectangle for a rectangular room). Empty for an unknown id.
   */
  std::vector<cv::Rect> roomRects(int id) const;

  /**
   * Saves the evidence (landmarks, place samples) and, for reading, the rooms' states, as YAML (format
   * semantic_places/semantic_map, version 1; README), atomically (atomic_file.h).
   */
  bool save(const std::string& path, std::string* error) const;
  /**
   * Loads evidence saved by save(); the file's classes must equal the mass table's. Replaces the current evidence
   * and re-fuses it into the current rooms. False with "<path>: <problem>"; the map is then unchanged.
   */
  bool load(const std::string& path, std::string* error);
  /// Forgets all evidence (rooms back to vacuous).
  void clear();

private:
  struct PlaceSample
  {
    double x = 0.0;
    double y = 0.0;
    std::vector<double> p;
  };
  MassTable masses_;
  FusionConfig config_;
  std::vector<double> prior_;  ///< training places per class, for ties

  cv::Mat labels_;                         ///< CV_32SC1, image convention
  cv::Mat seen_;                           ///< CV_8UC1, image convention: 1 where a camera view covered the cell
  std::map<int, std::size_t> room_cells_;  ///< cells per room
  std::map<int, std::size_t> seen_cells_;  ///< covered cells per room
  std::map<int, double> coverage_used_;    ///< coverage at the room's last update
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  double origin_x_ = 0.0;
  double origin_y_ = 0.0;
  double origin_yaw_ = 0.0;
  double cos_yaw_ = 1.0;
  double sin_yaw_ = 0.0;
  std::map<int, RoomState> rooms_;
  std::map<int, std::vector<cv::Vec3i>> spans_;  ///< per room: (layer row, first col, last col + 1)
  std::vector<std::vector<int8_t>> layers_;      ///< class * 3 + kind

  std::vector<Landmark> landmarks_;
  std::map<std::string, std::vector<std::size_t>> landmarks_by_type_;
  std::vector<std::string> place_classes_;
  std::vector<PlaceSample> place_samples_;
  FusionCounters counters_;

  void resetRoom(RoomState* room) const;
  int roomOfObject(double x, double y, bool has_sensor, double sx, double sy) const;
  void fuseLandmark(Landmark* landmark);
  bool accumulatePlace(const PlaceSample& sample, int* room_id);
  void updateRoom(RoomState* room);
  DirtyRect paintRoom(const RoomState& room);
  void refuseAll();
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_SEMANTIC_MAP_H
