/**
 * @file door_detector.h
 * @brief Doors in one organized depth cloud (Kinect-like): pairs of vertical edges of door width, with their state.
 *
 * Siemiatkowska et al. (Sec. 4, Fig. 8) find doors as pairs of vertical edges with metric position and tell open
 * from closed doors, without giving formulas. This detector makes that concrete for a camera that is level within a
 * few degrees (image columns are vertical lines in the world; DoorDetectorConfig::camera_pitch corrects heights):
 *
 *  1. **Column profile.** Every valid point (finite, min_range <= z <= max_range) is turned into the level frame
 *     (X right, F forward, h height above the floor). Per image column the median forward distance F of the points
 *     with h in [band_low, band_high] gives one point of a horizontal profile (a virtual laser scan across the door
 *     height); the same is done for the lower and the upper half of the band. The median makes the profile robust
 *     to missing returns and to the axial noise sigma_z = noise_coefficient z^2 (Khoshelham & Oude Elberink,
 *     Sensors 12(2), 2012: 1.425e-3 z^2), whose median over n rows has sigma ~ 1.2533 sigma_z / sqrt(n).
 *  2. **Vertical edges and wall lines.** The profile is split into straight segments (iterative end-point fit with
 *     a tolerance of line_tolerance + 3 sigma of the median + half a quantisation step): the segment ends are the
 * vertical edges, at depth discontinuities (a jamb against the room behind) and at wall-plane boundaries (a wall
 * against a leaf set back a few cm).
 *  3. **Pairing.** Two segments at least min_wall_length long, collinear (angle <= collinear_angle, offset <=
 *     collinear_offset), whose facing ends are min_width..max_width apart along their common wall line (total least
 *     squares fit of both), are a door candidate; its edges are those two ends.
 *  4. **State.** Each column between the edges casts its ray through the wall line: the signed offset n of its
 *     point beyond the line (n > 0 behind the wall) and where it crosses the line classify the opening: a closed
 *     leaf covers >= closed_min_fraction of it with a plane parallel to the wall and set back 0 < n <=
 *     closed_max_recess; a half-open leaf is a line from one edge (the hinge) at half_open_min_angle..
 *     half_open_max_angle to the wall (behind it, or in front when seen from the side it swings into); otherwise
 *     the opening is open when >= open_min_fraction of it lies beyond through_depth (or has no return: the room
 *     behind is out of range). Anything else in front of the wall line rejects the candidate (an occluder).
 *  5. **Height.** The lower and upper halves of the band must both show the walls and the same state (the edges are
 *     vertical over the band); above the band, the first rows where the opening returns to the wall plane are the
 *     lintel: when seen, its height must lie in min_height..max_height. A closed door needs its lintel seen
 *     (closed_requires_lintel): otherwise it is the same as a recess between two bumps of the wall face. Above the
 *     band the walls beside both edges must stay on the wall line, seen up to min_wall_top at least (furniture
 *     with a gap between two pieces ends lower).
 *
 * Output in the sensor's optical frame (REP 103: x right, y down, z forward): per door the centre and both edges at
 * floor height, centre_depth behind the wall face, the horizontal wall normal pointing to the sensor, width, height,
 * state and a confidence in [0, 1]. Overlapping candidates keep the most confident. Deterministic, no global state, no
 * ROS.
 */
#ifndef SEMANTIC_PLACES_CORE_DOOR_DETECTOR_H
#define SEMANTIC_PLACES_CORE_DOOR_DETECTOR_H

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace semantic_places
{
/// State of a detected door; the values equal semantic_places/DoorDetection's STATE_* constants.
enum class DetectedDoorState : std::uint8_t
{
  CLOSED = 0,
  OPEN = 1,
  HALF_OPEN = 2,
  UNKNOWN = 3
};

/// "closed", "open", "half_open" or "unknown" (the names of doors.yaml).
const char* detectedDoorStateName(DetectedDoorState state);

/// Pinhole intrinsics of a depth image, px.
struct DepthIntrinsics
{
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
};

/**
 * A non-owning view of an organized cloud of float32 x, y, z (optical frame, m; NaN = no return): a
 * sensor_msgs/PointCloud2 buffer, a pcl::PointCloud<pcl::PointXYZ> or an OrganizedCloud, without a copy.
 */
struct CloudView
{
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::size_t point_step = 12;  ///< bytes between two points of a row
  std::size_t row_step = 0;     ///< bytes between two rows
  std::size_t x_offset = 0;     ///< byte offsets of the float32 fields in a point
  std::size_t y_offset = 4;
  std::size_t z_offset = 8;
  bool big_endian = false;  ///< data in big-endian byte order (swapped on read)

  /// Checks sizes and offsets (a point must hold its three floats); false with the problem in *error.
  bool valid(std::size_t data_size, std::string* error) const;
};

/// An owned organized cloud: 3 floats per pixel, row-major; NaN for no return.
struct OrganizedCloud
{
  int width = 0;
  int height = 0;
  std::vector<float> xyz;

  /// A view of this cloud (valid while the cloud lives and is not resized).
  CloudView view() const;
  /// Sets pixel (u, v).
  void set(int u, int v, float x, float y, float z)
  {
    const std::size_t k = 3 * (static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + u);
    xyz[k] = x;
    xyz[k + 1] = y;
    xyz[k + 2] = z;
  }
};

/**
 * Back-projects a depth image (CV_16UC1 in mm, 0 = no return, or CV_32FC1 in m, NaN / 0 = no return) with the
 * pinhole intrinsics into an organized cloud (x = (u - cx) z / fx, y = (v - cy) z / fy).
 * @return false with the problem in *error (empty image, other type, fx or fy not > 0).
 */
bool depthImageToCloud(const cv::Mat& depth, const DepthIntrinsics& intrinsics, OrganizedCloud* cloud,
                       std::string* error);

/// Parameters of DoorDetector (lengths in m, angles in rad).
struct DoorDetectorConfig
{
  double min_width = 0.7;  ///< clear opening width range
  double max_width = 1.2;
  double width_tolerance = 0.05;  ///< measured widths this far outside the range are still accepted
  double min_height = 1.8;        ///< lintel height range (checked when the lintel is seen)
  double max_height = 2.4;
  double camera_height = 1.0;  ///< optical centre above the floor
  double camera_pitch = 0.0;   ///< downward tilt of the optical axis (small; columns are taken as vertical)
  double band_low = 0.3;       ///< heights of the profile band above the floor
  double band_high = 1.9;
  double min_range = 0.4;  ///< optical z range of the points used
  double max_range = 6.0;
  double noise_coefficient = 1.425e-3;  ///< sigma_z = noise_coefficient z^2 (Khoshelham & Oude Elberink 2012)
  /// Depth quantisation step q = quantisation_coefficient z^2 (disparity sensors: 1 / (8 f b) = 2.87e-3 for a
  /// Kinect v1 with f = 580 px, b = 7.5 cm and 1/8 px disparity steps); 0 for unquantised depth (the simulator's).
  double quantisation_coefficient = 0.0;
  double line_tolerance = 0.01;         ///< base tolerance of a point to its segment line
  int min_column_points = 5;            ///< a column needs this many points in the band for a profile point
  double min_wall_length = 0.15;        ///< each edge needs a wall segment at least this long beside it
  double collinear_angle = 0.14;        ///< max angle between the two wall segments (8 deg)
  double collinear_offset = 0.05;       ///< max offset of one wall segment from the other's line
  double closed_max_recess = 0.22;      ///< a closed leaf is at most this far behind the wall line
  double closed_min_fraction = 0.7;     ///< share of the opening a closed leaf covers
  double closed_max_angle = 0.1;        ///< max angle of the closed leaf's plane to the wall (6 deg)
  double through_depth = 0.3;           ///< open: the opening's points lie at least this far behind the wall line
  double open_min_fraction = 0.6;       ///< share of the opening that must be "through" for an open door
  double half_open_min_angle = 0.1745;  ///< leaf angle range of a half-open door (10..80 deg)
  double half_open_max_angle = 1.3963;
  double half_open_min_fraction = 0.3;  ///< length of leaf seen from the hinge, in door widths
  double max_front_fraction = 0.15;     ///< share of the opening allowed in front of the wall (not a leaf)
  bool vertical_check = true;           ///< require the walls and the state in both halves of the band
  /// Report a closed door only when its lintel is seen: without it a closed leaf set back a few cm looks exactly
  /// like the wall between two pilasters or bumps of the wall face (no colour, no handle in a depth image).
  bool closed_requires_lintel = true;
  /// The walls beside both edges must be seen on the wall line up to at least this height above the floor (walls
  /// reach the ceiling; the sides of a gap between two cabinets do not): 1.95 m rejects furniture up to that height
  /// and needs the camera (1 m high, 45 deg vertical field of view) 2.3 m or more away. 0 = no requirement.
  double min_wall_top = 1.95;
  /// The centre and the edges are reported this far behind the wall face: half the wall thickness puts them in the
  /// middle of the opening (doors.yaml's centre; 0.075 for the generated worlds' 15 cm walls), 0 on the face.
  double centre_depth = 0.075;
  double min_confidence = 0.5;  ///< doors below are dropped
  int row_step = 1;             ///< use every row_step-th row (2 halves the work on 640 x 480)

  /// Checks ranges and consistency; false with "<field>: <problem>" in *error.
  bool validate(std::string* error) const;
};

/**
 * The names of DoorDetectorConfig's fields (the keys of config/door_detector.yaml and of the nodelet's private
 * parameters), in declaration order.
 */
const std::vector<std::string>& doorDetectorConfigKeys();

/**
 * Sets one field by its name (doorDetectorConfigKeys()); integers and booleans are given as doubles (0 / 1).
 * @return false for an unknown key or a non-integer value of an integer field.
 */
bool setDoorDetectorConfigValue(const std::string& key, double value, DoorDetectorConfig* config);

/**
 * Reads a flat YAML map of DoorDetectorConfig fields (other keys listed in ignore_keys are skipped, any other
 * unknown key is an error) over *config, then validates it.
 * @return false with "<path>: <problem>" in *error; *config is then unchanged.
 */
bool loadDoorDetectorConfig(const std::string& path, const std::vector<std::string>& ignore_keys,
                            DoorDetectorConfig* config, std::string* error);

/// One detected door, in the sensor's optical frame (x right, y down, z forward; m).
struct DetectedDoor
{
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();      ///< middle of the opening at floor height
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();      ///< horizontal unit wall normal, towards the sensor
  Eigen::Vector3d left_edge = Eigen::Vector3d::Zero();   ///< edge seen left (smaller image column), floor height
  Eigen::Vector3d right_edge = Eigen::Vector3d::Zero();  ///< edge seen right, floor height
  double width = 0.0;                                    ///< distance between the edges
  double height = 0.0;       ///< lintel height when seen (lintel_seen), else the top of the opening seen
  bool lintel_seen = false;  ///< the lintel was in view
  DetectedDoorState state = DetectedDoorState::UNKNOWN;
  double leaf_angle = std::numeric_limits<double>::quiet_NaN();  ///< half-open: leaf angle to the wall, rad
  double confidence = 0.0;                                       ///< in [0, 1]
  int left_column = 0;                                           ///< image columns of the two edges
  int right_column = 0;
};

/// Counters of one DoorDetector::detect() call.
struct DoorDetectorStats
{
  std::size_t valid_points = 0;     ///< points in range
  std::size_t profile_columns = 0;  ///< columns with a profile point
  std::size_t segments = 0;         ///< straight profile segments
  std::size_t candidates = 0;       ///< collinear wall pairs of door width
  std::size_t rejected = 0;         ///< candidates refused (state, occluder, height, vertical check, confidence)
};

/// The detector (see the file comment). Thread-safe for concurrent detect() calls.
class DoorDetector
{
public:
  /// Throws std::invalid_argument with the validate() message on a bad config.
  explicit DoorDetector(const DoorDetectorConfig& config = DoorDetectorConfig());

  const DoorDetectorConfig& config() const
  {
    return config_;
  }

  /// Doors in one organized cloud (an invalid view gives none). stats may be null.
  std::vector<DetectedDoor> detect(const CloudView& cloud, DoorDetectorStats* stats = nullptr) const;

private:
  DoorDetectorConfig config_;
};

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_DOOR_DETECTOR_H
