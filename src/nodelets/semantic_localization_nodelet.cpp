// semantic_places/SemanticLocalization: Monte-Carlo localization in a labelled map with the semantic observation
// model of Rottmann et al. 2005 (Eq. 5, in the ROS-free SemanticLocalizer facade), behind amcl's ROS interface so it
// can replace amcl: `scan` (through a tf2 MessageFilter on the odom frame), `place`, `initialpose` and `map` (or a
// labelled map YAML in ~map_file, then published on `map`, latched) in; `amcl_pose` (latched, always),
// `particlecloud`, tf global_frame_id -> odom_frame_id (REP 105) and the services `global_localization` and
// `request_nomotion_update` out. The filter steps on scans (update_min_d / update_min_a of odometry, as amcl);
// each step fuses the newest place classification not older than ~place_max_age. With ~semantic_source fusion the
// semantic grid comes from the fusion's `semantic_grid` (semantic_places/SemanticGrid) instead of the map's labels.
#include <diagnostic_updater/diagnostic_updater.h>
#include <dynamic_reconfigure/server.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <message_filters/subscriber.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <semantic_places/PlaceClassification.h>
#include <semantic_places/SemanticGrid.h>
#include <semantic_places/SemanticLocalizationConfig.h>
#include <semantic_places/core/class_map.h>
#include <semantic_places/core/fused_semantic_grid.h>
#include <semantic_places/core/labelled_map.h>
#include <semantic_places/core/place_model.h>
#include <semantic_places/core/pose_clusters.h>
#include <semantic_places/core/semantic_localizer.h>
#include <semantic_places/core/time_jump_detector.h>
#include <semantic_places/ros/scan_conversion.h>
#include <semantic_places/ros/time_jumps.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <array>
#include <boost/thread/recursive_mutex.hpp>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

namespace semantic_places
{
namespace
{
/// a (+) b, SE(2) composition (b expressed in the frame of a).
Pose2D compose(const Pose2D& a, const Pose2D& b)
{
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  return Pose2D{a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, std::remainder(a.theta + b.theta, 2.0 * M_PI)};
}

/// (-) a, the SE(2) inverse.
Pose2D inverse(const Pose2D& a)
{
  const double c = std::cos(a.theta);
  const double s = std::sin(a.theta);
  return Pose2D{-c * a.x - s * a.y, s * a.x - c * a.y, std::remainder(-a.theta, 2.0 * M_PI)};
}

double yawOf(const geometry_msgs::Quaternion& q)
{
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion quaternionOfYaw(double yaw)
{
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

Pose2D poseOf(const geometry_msgs::Transform& t)
{
  return Pose2D{t.translation.x, t.translation.y, yawOf(t.rotation)};
}

bool finitePose(const Pose2D& p)
{
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

/// Percentile (0..1) of unsorted values by nearest rank; 0 for none.
double percentile(std::vector<double> values, double q)
{
  if (values.empty())
  {
    return 0.0;
  }
  const std::size_t k = std::min(values.size() - 1, static_cast<std::size_t>(std::ceil(q * values.size())) - 1);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

/// The settings cfg/SemanticLocalization.cfg exposes: each a field of the core config and of the generated one, under
/// the same ~ parameter name (a change re-initialises the filter around the estimate, see reconfigureCb).
struct ReconfigureField
{
  const char* name;
  double SemanticLocalizerConfig::*core;
  double SemanticLocalizationConfig::*dyn;
};
const ReconfigureField kReconfigureFields[] = {
    {"odom_alpha1", &SemanticLocalizerConfig::odom_alpha1, &SemanticLocalizationConfig::odom_alpha1},
    {"odom_alpha2", &SemanticLocalizerConfig::odom_alpha2, &SemanticLocalizationConfig::odom_alpha2},
    {"odom_alpha3", &SemanticLocalizerConfig::odom_alpha3, &SemanticLocalizationConfig::odom_alpha3},
    {"odom_alpha4", &SemanticLocalizerConfig::odom_alpha4, &SemanticLocalizationConfig::odom_alpha4},
    {"semantic_alpha", &SemanticLocalizerConfig::semantic_alpha, &SemanticLocalizationConfig::semantic_alpha},
    {"semantic_epsilon", &SemanticLocalizerConfig::semantic_epsilon, &SemanticLocalizationConfig::semantic_epsilon},
    {"laser_alpha", &SemanticLocalizerConfig::laser_alpha, &SemanticLocalizationConfig::laser_alpha},
    {"update_min_d", &SemanticLocalizerConfig::update_min_d, &SemanticLocalizationConfig::update_min_d},
    {"update_min_a", &SemanticLocalizerConfig::update_min_a, &SemanticLocalizationConfig::update_min_a},
    {"recovery_alpha_slow", &SemanticLocalizerConfig::recovery_alpha_slow,
     &SemanticLocalizationConfig::recovery_alpha_slow},
    {"recovery_alpha_fast", &SemanticLocalizerConfig::recovery_alpha_fast,
     &SemanticLocalizationConfig::recovery_alpha_fast},
    {"recovery_max_fraction", &SemanticLocalizerConfig::recovery_max_fraction,
     &SemanticLocalizationConfig::recovery_max_fraction},
};
}  // namespace

class SemanticLocalizationNodelet : public nodelet::Nodelet
{
private:
  void onInit() override;
  /// Reads and checks every ~ parameter into config_ and the members; false (after a fatal message) on a bad one.
  bool readParameters(ros::NodeHandle& pnh);
  /// Loads ~model's hmm observation statistics into observation_model_; false (after a fatal message) on failure.
  bool loadObservationModel(const std::string& path);
  /// Initialises the filter on a map (LabelledMap or OccupancyClassGrid) and resets it to the initial pose; false
  /// with a reason in *error (MRPT exceptions included).
  template <typename Map>
  bool startFilter(const Map& map, std::string* error);
  /// dynamic_reconfigure (cfg/SemanticLocalization.cfg): re-initialises the filter with the new settings (the core
  /// has no setter) and redraws the particles around the current estimate.
  void reconfigureCb(semantic_places::SemanticLocalizationConfig& config, uint32_t level);

  void mapCb(const nav_msgs::OccupancyGrid::ConstPtr& msg);
  void scanCb(const sensor_msgs::LaserScan::ConstPtr& msg);
  /// Every scan before the tf MessageFilter: skips one stamped too far in the future; after time jumped back,
  /// re-initialises the filter (~time_jump_reset) and forgets the odometry and tf of the old run first.
  void scanInCb(const sensor_msgs::LaserScan::ConstPtr& msg);
  void placeCb(const semantic_places::PlaceClassification::ConstPtr& msg);
  void initialPoseCb(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg);
  bool globalLocalizationCb(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);
  bool nomotionUpdateCb(std_srvs::Empty::Request& request, std_srvs::Empty::Response& response);

  /// The base_frame -> scan frame pose (static, cached per frame); false without tf.
  bool laserPose(const std::string& frame, Pose2D* pose);
  /// The newest place observation for a scan at stamp (in the model's class order); nullptr when none is usable.
  const PlaceObservation* placeFor(const ros::Time& stamp);
  /// The pose to report: the mean of the heaviest particle cluster (amcl) or of all particles, into estimate_.
  void computeEstimate();
  /// Publishes amcl_pose (estimate_) and particlecloud, stamped stamp; call computeEstimate() first.
  void publishEstimate(const ros::Time& stamp);
  /// The heaviest pose cluster holds at least half of the weight and is within the convergence stds (call locked).
  bool clusterConverged() const;
  /// Recomputes map -> odom from estimate_ and the odom pose of the last step; call computeEstimate() first.
  void updateMapToOdom();
  /// Sends map -> odom stamped stamp + ~transform_tolerance (when ~tf_broadcast and known).
  void sendMapToOdom(const ros::Time& stamp);
  void localizationDiagnostic(diagnostic_updater::DiagnosticStatusWrapper& stat);

  /// ~semantic_source fusion (issue 8): the fused rooms become the semantic grid; the particles are kept.
  void semanticGridCb(const semantic_places::SemanticGrid::ConstPtr& msg);
  /// Applies fused_grid_ (or, before the first one, a uniform grid) to the filter; with mutex_ held. False with a
  /// reason in *error.
  bool applyFusedGrid(std::string* error);
  bool semantic_from_fusion_ = false;  ///< ~semantic_source: map (false) or fusion (true)
  std::shared_ptr<FusedRoomGrid> fused_grid_;
  ros::Subscriber semantic_grid_sub_;
  ros::Publisher semantic_grid_pub_;  ///< ~semantic_grid: the applied grid's most probable class per cell (debug)
  std::size_t fused_grids_applied_ = 0;
  std::size_t fused_grids_refused_ = 0;
  std::size_t fused_rooms_ = 0;  ///< observed rooms of the last applied grid
  std::size_t fused_cells_ = 0;  ///< cells with a fused distribution in the last applied grid

  std::mutex mutex_;  ///< the filter and its state: services and callbacks could run on different threads
  SemanticLocalizer localizer_;
  SemanticLocalizerConfig config_;
  PlaceObservationModel observation_model_;
  std::map<std::string, std::string> class_map_;
  bool filter_ready_ = false;
  /// Re-runs localizer_.init() on the map of the last startFilter() with config_ (for reconfigureCb).
  std::function<bool(std::string*)> reinit_;
  using ReconfigureServer = dynamic_reconfigure::Server<semantic_places::SemanticLocalizationConfig>;
  std::unique_ptr<ReconfigureServer> reconfigure_server_;
  boost::recursive_mutex reconfigure_mutex_;

  // Parameters (names and defaults of amcl where it has them).
  std::string odom_frame_ = "odom";
  std::string base_frame_ = "base_link";
  std::string global_frame_ = "map";
  double transform_tolerance_ = 0.1;
  bool tf_broadcast_ = true;
  Pose2D initial_pose_;
  std::array<double, 9> initial_cov_{};
  std::string place_input_ = "label";
  bool cluster_estimate_ = true;  ///< ~pose_estimate cluster (amcl) or mean
  double cluster_xy_ = 0.5;
  double cluster_a_ = 10.0 * M_PI / 180.0;
  Pose2D estimate_;                       ///< the pose reported (amcl_pose, map -> odom)
  std::array<double, 9> estimate_cov_{};  ///< its covariance
  std::size_t clusters_ = 0;
  double best_cluster_weight_ = 0.0;
  double place_max_age_ = 0.5;
  TimeJumpDetector time_jumps_;                   ///< on the scan stamps; place messages get the future test
  std::string time_jump_reset_ = "initial_pose";  ///< initial_pose, last_estimate or global

  // Odometry and map -> odom.
  bool have_odom_ = false;
  Pose2D last_odom_;  ///< odom -> base at the previous scan
  Pose2D step_odom_;  ///< odom -> base at the last filter step (for map -> odom)
  bool have_map_to_odom_ = false;
  Pose2D map_to_odom_;
  bool force_update_ = true;  ///< the first scan after start or a reset steps the filter (amcl does the same)
  std::map<std::string, Pose2D> laser_poses_;

  // The newest place classification.
  semantic_places::PlaceClassification::ConstPtr place_;
  PlaceObservation place_obs_;
  std::vector<int> place_index_;          ///< message class index -> model class index (-1: not in the model)
  std::vector<std::string> place_names_;  ///< the class names place_index_ was built for

  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf_broadcaster_;
  std::unique_ptr<message_filters::Subscriber<sensor_msgs::LaserScan>> scan_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::LaserScan>> scan_filter_;
  ros::Subscriber place_sub_;
  ros::Subscriber initial_pose_sub_;
  ros::Subscriber map_sub_;
  ros::Publisher pose_pub_;
  ros::Publisher cloud_pub_;
  ros::Publisher map_pub_;
  ros::ServiceServer global_srv_;
  ros::ServiceServer nomotion_srv_;

  // Counters and timing for the diagnostics.
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostic_timer_;
  std::size_t scans_ = 0;
  std::size_t steps_ = 0;
  std::size_t steps_with_place_ = 0;
  std::size_t lean_steps_ = 0;          ///< steps through the lean path (semantic_fast_path)
  std::size_t scans_dropped_ = 0;       ///< by the tf MessageFilter
  std::size_t scans_out_of_order_ = 0;  ///< older than the last scan used (released late by the MessageFilter)
  ros::Time last_scan_stamp_;           ///< of the last scan used; valid while have_odom_
  std::size_t scans_no_laser_tf_ = 0;
  std::size_t places_refused_ = 0;
  std::size_t initial_poses_refused_ = 0;
  std::size_t filter_errors_ = 0;  ///< exceptions out of the filter
  std::vector<double> step_ms_;    ///< wall time of each filter step (the newest 10,000)
  double window_max_ms_ = 0.0;
  std::size_t window_steps_ = 0;
  double window_sum_ms_ = 0.0;
  double window_total_ms_ = 0.0;  ///< whole scan callbacks with a step
  double window_total_max_ms_ = 0.0;
};

void SemanticLocalizationNodelet::onInit()
{
  ros::NodeHandle& nh = getNodeHandle();
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  if (!readParameters(pnh))
  {
    return;
  }

  tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
  tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_, nh);
  tf_broadcaster_ = std::make_unique<tf2_ros::TransformBroadcaster>();

  pose_pub_ = nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("amcl_pose", 2, true);
  cloud_pub_ = nh.advertise<geometry_msgs::PoseArray>("particlecloud", 2, true);

  std::string map_file;
  pnh.param<std::string>("map_file", map_file, "");
  if (!map_file.empty())
  {
    LabelledMap map;
    std::string error;
    std::vector<std::string> warnings;
    if (!LabelledMap::load(map_file, &map, &error, &warnings))
    {
      NODELET_FATAL("parameter ~map_file: %s; not localizing", error.c_str());
      return;
    }
    for (const std::string& w : warnings)
    {
      NODELET_WARN("~map_file: %s", w.c_str());
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!startFilter(map, &error))
    {
      NODELET_FATAL("cannot start the filter on ~map_file %s: %s; not localizing", map_file.c_str(), error.c_str());
      return;
    }
    // The occupancy grid (map_server's trinary values: 0 free, 100 occupied, -1 unknown), row 0 at the bottom.
    auto grid = boost::make_shared<nav_msgs::OccupancyGrid>();
    grid->header.frame_id = global_frame_;
    grid->header.stamp = ros::Time::now();
    grid->info.map_load_time = grid->header.stamp;
    grid->info.resolution = static_cast<float>(map.resolution());
    grid->info.width = static_cast<uint32_t>(map.width());
    grid->info.height = static_cast<uint32_t>(map.height());
    grid->info.origin.position.x = map.originX();
    grid->info.origin.position.y = map.originY();
    grid->info.origin.orientation = quaternionOfYaw(map.originYaw());
    grid->data.resize(static_cast<std::size_t>(map.width()) * static_cast<std::size_t>(map.height()));
    for (int row = 0; row < map.height(); ++row)
    {
      int8_t* out =
          &grid->data[static_cast<std::size_t>(map.height() - 1 - row) * static_cast<std::size_t>(map.width())];
      for (int col = 0; col < map.width(); ++col)
      {
        const CellState s = map.state(col, row);
        out[col] = s == CellState::FREE ? 0 : (s == CellState::OCCUPIED ? 100 : -1);
      }
    }
    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    map_pub_.publish(grid);
    NODELET_INFO("map %s: %d x %d cells of %.3f m, %zu classes", map_file.c_str(), map.width(), map.height(),
                 map.resolution(), map.classes().size());
  }
  else
  {
    if (!semantic_from_fusion_ &&
        (config_.mode == LocalizationMode::SEMANTIC || config_.mode == LocalizationMode::SEMANTIC_LASER))
    {
      NODELET_FATAL(
          "parameter ~mode '%s' needs the place classes of a labelled map: set ~map_file (a map_server YAML with a "
          "labels section); the `map` topic carries no classes; not localizing",
          toString(config_.mode).c_str());
      return;
    }
    map_sub_ = nh.subscribe("map", 1, &SemanticLocalizationNodelet::mapCb, this);
    NODELET_INFO("no ~map_file: waiting for a nav_msgs/OccupancyGrid on %s", map_sub_.getTopic().c_str());
  }

  updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
  updater_->setHardwareID("none");
  updater_->add("localization", this, &SemanticLocalizationNodelet::localizationDiagnostic);
  diagnostic_timer_ =
      nh.createWallTimer(ros::WallDuration(0.5), [this](const ros::WallTimerEvent&) { updater_->update(); });

  scan_sub_ = std::make_unique<message_filters::Subscriber<sensor_msgs::LaserScan>>(nh, "scan", 20);
  scan_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::LaserScan>>(*tf_buffer_, odom_frame_, 20, nh);
  scan_sub_->registerCallback(&SemanticLocalizationNodelet::scanInCb, this);  // time checks, then scan_filter_
  scan_filter_->registerCallback(&SemanticLocalizationNodelet::scanCb, this);
  scan_filter_->registerFailureCallback(
      [this](const sensor_msgs::LaserScan::ConstPtr& msg, tf2_ros::filter_failure_reasons::FilterFailureReason)
      {
        ++scans_dropped_;
        NODELET_WARN_THROTTLE(10.0, "dropping scan in frame '%s': no transform to '%s' in time (%zu dropped)",
                              msg->header.frame_id.c_str(), odom_frame_.c_str(), scans_dropped_);
      });
  place_sub_ = nh.subscribe("place", 10, &SemanticLocalizationNodelet::placeCb, this);
  if (semantic_from_fusion_)
  {
    semantic_grid_sub_ = nh.subscribe("semantic_grid", 1, &SemanticLocalizationNodelet::semanticGridCb, this);
    semantic_grid_pub_ = pnh.advertise<nav_msgs::OccupancyGrid>("semantic_grid", 1, true);
  }
  initial_pose_sub_ = nh.subscribe("initialpose", 2, &SemanticLocalizationNodelet::initialPoseCb, this);
  global_srv_ = nh.advertiseService("global_localization", &SemanticLocalizationNodelet::globalLocalizationCb, this);
  nomotion_srv_ = nh.advertiseService("request_nomotion_update", &SemanticLocalizationNodelet::nomotionUpdateCb, this);
  // The server reads the ~ parameters of cfg/SemanticLocalization.cfg: set them to the values in use (validated
  // above) so that a parameter left at the code's default is not replaced by the .cfg's default.
  for (const ReconfigureField& f : kReconfigureFields)
  {
    pnh.setParam(f.name, config_.*f.core);
  }
  reconfigure_server_ = std::make_unique<ReconfigureServer>(reconfigure_mutex_, pnh);
  reconfigure_server_->setCallback([this](semantic_places::SemanticLocalizationConfig& config, uint32_t level)
                                   { reconfigureCb(config, level); });
  std::lock_guard<std::mutex> lock(mutex_);
  if (filter_ready_)
  {
    computeEstimate();
    publishEstimate(ros::Time::now());  // amcl_pose exists from the start (latched)
  }
  NODELET_INFO("mode %s, %zu particles%s, frames %s -> %s -> %s, place input '%s'", toString(config_.mode).c_str(),
               config_.particles, config_.kld_adaptive ? " (KLD adaptive)" : "", global_frame_.c_str(),
               odom_frame_.c_str(), base_frame_.c_str(), place_input_.c_str());
}

bool SemanticLocalizationNodelet::readParameters(ros::NodeHandle& pnh)
{
  // A finite-number check that names the parameter.
  auto fatal = [this](const std::string& name, const std::string& problem)
  {
    NODELET_FATAL("parameter ~%s: %s; not localizing", name.c_str(), problem.c_str());
    return false;
  };
  auto getDouble = [&pnh](const std::string& name, double* value) { pnh.param(name, *value, *value); };
  auto getSize = [&pnh](const std::string& name, std::size_t* value, int fallback)
  {
    int v = fallback;
    pnh.param(name, v, v);
    *value = v < 0 ? 0 : static_cast<std::size_t>(v);
    return v;
  };

  std::string mode;
  pnh.param<std::string>("mode", mode, "semantic_laser");
  if (!parseLocalizationMode(mode, &config_.mode))
  {
    return fatal("mode", "'" + mode + "' is not one of semantic, laser, semantic_laser, odometry");
  }
  const int min_particles = getSize("min_particles", &config_.min_particles, 100);
  const int max_particles = getSize("max_particles", &config_.max_particles, 5000);
  if (min_particles < 1 || max_particles < min_particles)
  {
    return fatal("min_particles", "must be >= 1 and <= ~max_particles (got " + std::to_string(min_particles) + " and " +
                                      std::to_string(max_particles) + ")");
  }
  pnh.param("kld_adaptive", config_.kld_adaptive, false);
  // Without KLD the filter keeps max_particles; with KLD a reset draws max_particles and KLD then adapts (amcl).
  config_.particles = config_.max_particles;
  double kld_err = 0.01;
  double kld_z = 0.99;
  getDouble("kld_err", &kld_err);
  getDouble("kld_z", &kld_z);
  if (!(kld_err > 0.0 && kld_err < 1.0))
  {
    return fatal("kld_err", "must be in (0, 1), got " + std::to_string(kld_err));
  }
  if (!(kld_z > 0.5 && kld_z < 1.0))
  {
    return fatal("kld_z", "must be in (0.5, 1), got " + std::to_string(kld_z));
  }
  config_.kld_err = kld_err;
  config_.kld_delta = 1.0 - kld_z;  // amcl's kld_z is the upper quantile 1 - delta
  getDouble("kld_bin_xy", &config_.kld_bin_xy);
  getDouble("kld_bin_a", &config_.kld_bin_phi);
  getDouble("resample_ess", &config_.resample_ess);
  std::string recovery = toString(config_.recovery);
  pnh.param<std::string>("recovery", recovery, recovery);
  if (!parseRecoveryMode(recovery, &config_.recovery))
  {
    return fatal("recovery", "'" + recovery + "' is not one of none, uniform, semantic");
  }
  getDouble("recovery_alpha_slow", &config_.recovery_alpha_slow);
  getDouble("recovery_alpha_fast", &config_.recovery_alpha_fast);
  getDouble("recovery_max_fraction", &config_.recovery_max_fraction);
  pnh.param("semantic_fast_path", config_.semantic_fast_path, config_.semantic_fast_path);

  getDouble("odom_alpha1", &config_.odom_alpha1);
  getDouble("odom_alpha2", &config_.odom_alpha2);
  getDouble("odom_alpha3", &config_.odom_alpha3);
  getDouble("odom_alpha4", &config_.odom_alpha4);
  getDouble("odom_std_xy", &config_.odom_additional_std_xy);
  getDouble("odom_std_a", &config_.odom_additional_std_phi);

  getDouble("laser_sigma_hit", &config_.laser_sigma_hit);
  getDouble("laser_z_hit", &config_.laser_z_hit);
  getDouble("laser_z_rand", &config_.laser_z_random);
  getDouble("laser_max_range", &config_.laser_max_range);
  getDouble("laser_likelihood_max_dist", &config_.laser_max_corr_dist);
  getDouble("laser_alpha", &config_.laser_alpha);
  int decimation = static_cast<int>(config_.laser_decimation);
  pnh.param("laser_decimation", decimation, decimation);
  if (decimation < 1)
  {
    return fatal("laser_decimation", "must be >= 1 (every n-th beam), got " + std::to_string(decimation));
  }
  config_.laser_decimation = static_cast<std::size_t>(decimation);

  getDouble("semantic_alpha", &config_.semantic_alpha);
  getDouble("semantic_epsilon", &config_.semantic_epsilon);
  pnh.param("occupancy_prior", config_.occupancy_prior, config_.occupancy_prior);
  getDouble("occupancy_prior_floor", &config_.occupancy_prior_floor);
  getDouble("update_min_d", &config_.update_min_d);
  getDouble("update_min_a", &config_.update_min_a);
  getDouble("free_threshold", &config_.free_threshold);
  getDouble("converged_std_xy", &config_.converged_std_xy);
  getDouble("converged_std_a", &config_.converged_std_theta);
  int seed = static_cast<int>(config_.seed);
  pnh.param("seed", seed, seed);
  if (seed < 0)
  {
    return fatal("seed", "must be >= 0, got " + std::to_string(seed));
  }
  config_.seed = static_cast<uint64_t>(seed);
  std::string error;
  TimeJumpConfig time_config;
  if (!readTimeJumpConfig(pnh, &time_config, &error))
  {
    return fatal(error.find("max_future") != std::string::npos ? "max_future" : "time_jump_tolerance", error);
  }
  time_jumps_ = TimeJumpDetector(time_config);
  pnh.param("time_jump_reset", time_jump_reset_, time_jump_reset_);
  if (time_jump_reset_ != "initial_pose" && time_jump_reset_ != "last_estimate" && time_jump_reset_ != "global")
  {
    return fatal("time_jump_reset", "'" + time_jump_reset_ + "' is not one of initial_pose, last_estimate, global");
  }
  if (!config_.validate(&error))
  {
    return fatal("(filter settings)", error);
  }

  pnh.param<std::string>("odom_frame_id", odom_frame_, odom_frame_);
  pnh.param<std::string>("base_frame_id", base_frame_, base_frame_);
  pnh.param<std::string>("global_frame_id", global_frame_, global_frame_);
  if (odom_frame_.empty() || base_frame_.empty() || global_frame_.empty() || odom_frame_ == base_frame_ ||
      odom_frame_ == global_frame_ || base_frame_ == global_frame_)
  {
    return fatal("odom_frame_id", "~odom_frame_id ('" + odom_frame_ + "'), ~base_frame_id ('" + base_frame_ +
                                      "') and ~global_frame_id ('" + global_frame_ +
                                      "') must be three different non-empty frames");
  }
  getDouble("transform_tolerance", &transform_tolerance_);
  if (!std::isfinite(transform_tolerance_) || transform_tolerance_ < 0.0)
  {
    return fatal("transform_tolerance", "must be a finite time >= 0 s, got " + std::to_string(transform_tolerance_));
  }
  pnh.param("tf_broadcast", tf_broadcast_, tf_broadcast_);

  getDouble("initial_pose_x", &initial_pose_.x);
  getDouble("initial_pose_y", &initial_pose_.y);
  getDouble("initial_pose_a", &initial_pose_.theta);
  double cov_xx = 0.5 * 0.5;
  double cov_yy = 0.5 * 0.5;
  double cov_aa = (M_PI / 12.0) * (M_PI / 12.0);
  getDouble("initial_cov_xx", &cov_xx);
  getDouble("initial_cov_yy", &cov_yy);
  getDouble("initial_cov_aa", &cov_aa);
  if (!finitePose(initial_pose_))
  {
    return fatal("initial_pose_x", "~initial_pose_x, ~initial_pose_y and ~initial_pose_a must be finite");
  }
  for (const auto& c : {std::make_pair("initial_cov_xx", cov_xx), std::make_pair("initial_cov_yy", cov_yy),
                        std::make_pair("initial_cov_aa", cov_aa)})
  {
    if (!std::isfinite(c.second) || c.second <= 0.0)
    {
      return fatal(c.first, "must be a finite variance > 0, got " + std::to_string(c.second));
    }
  }
  initial_cov_ = {cov_xx, 0.0, 0.0, 0.0, cov_yy, 0.0, 0.0, 0.0, cov_aa};

  std::string pose_estimate = "cluster";
  pnh.param<std::string>("pose_estimate", pose_estimate, pose_estimate);
  if (pose_estimate != "cluster" && pose_estimate != "mean")
  {
    return fatal("pose_estimate", "'" + pose_estimate + "' is not one of cluster, mean");
  }
  cluster_estimate_ = pose_estimate == "cluster";
  getDouble("cluster_xy", &cluster_xy_);
  getDouble("cluster_a", &cluster_a_);
  if (!(std::isfinite(cluster_xy_) && cluster_xy_ > 0.0))
  {
    return fatal("cluster_xy", "must be a finite size > 0 m, got " + std::to_string(cluster_xy_));
  }
  if (!(std::isfinite(cluster_a_) && cluster_a_ > 0.0 && cluster_a_ <= 2.0 * M_PI))
  {
    return fatal("cluster_a", "must be in (0, 2 pi] rad, got " + std::to_string(cluster_a_));
  }

  pnh.param<std::string>("place_input", place_input_, place_input_);
  if (place_input_ != "label" && place_input_ != "probabilities" && place_input_ != "filtered")
  {
    return fatal("place_input", "'" + place_input_ + "' is not one of label, probabilities, filtered");
  }
  getDouble("place_max_age", &place_max_age_);
  if (!std::isfinite(place_max_age_) || place_max_age_ <= 0.0)
  {
    return fatal("place_max_age", "must be a finite time > 0 s, got " + std::to_string(place_max_age_));
  }

  std::string semantic_source;
  pnh.param<std::string>("semantic_source", semantic_source, "map");
  if (semantic_source != "map" && semantic_source != "fusion")
  {
    return fatal("semantic_source", "'" + semantic_source + "' is not one of map, fusion");
  }
  semantic_from_fusion_ = semantic_source == "fusion";

  std::string class_map;
  pnh.param<std::string>("class_map", class_map, "");
  ClassMap parsed;
  if (!ClassMap::parse(class_map, &parsed, &error))
  {
    return fatal("class_map", error);
  }
  class_map_ = parsed.mapping();

  std::string model_path;
  pnh.param<std::string>("model", model_path, "");
  if (config_.mode == LocalizationMode::SEMANTIC || config_.mode == LocalizationMode::SEMANTIC_LASER)
  {
    if (model_path.empty())
    {
      return fatal("model", "not set: mode " + toString(config_.mode) +
                                " needs the place model whose classifier publishes `place` (its hmm section "
                                "holds the confusion matrix), e.g. $(find semantic_places)/models/laser_360.yaml");
    }
  }
  if (!model_path.empty())
  {
    return loadObservationModel(model_path);
  }
  // laser / odometry mode without a model: any two classes (the semantic term is not used).
  observation_model_ = PlaceObservationModel::symmetric({"a", "b"}, 0.5);
  return true;
}

bool SemanticLocalizationNodelet::loadObservationModel(const std::string& path)
{
  PlaceModel model;
  std::string error;
  if (!loadPlaceModel(path, &model, &error))
  {
    NODELET_FATAL("parameter ~model: %s; not localizing", error.c_str());
    return false;
  }
  if (!model.hmm)
  {
    NODELET_FATAL(
        "parameter ~model: %s has no hmm section, so no confusion matrix P(z | place) for the semantic term (train "
        "with --hmm-runs > 0); not localizing",
        path.c_str());
    return false;
  }
  observation_model_ = PlaceObservationModel::fromHmm(*model.hmm);
  if (!observation_model_.validate(&error))
  {
    NODELET_FATAL("parameter ~model: %s: unusable confusion matrix: %s; not localizing", path.c_str(), error.c_str());
    return false;
  }
  return true;
}

template <typename Map>
bool SemanticLocalizationNodelet::startFilter(const Map& map, std::string* error)
{
  try
  {
    if (!localizer_.init(map, observation_model_, config_, error, class_map_) || !applyFusedGrid(error))
    {
      return false;
    }
    localizer_.resetGaussian(initial_pose_, initial_cov_);
  }
  catch (const std::exception& e)
  {
    *error = e.what();
    return false;
  }
  auto kept = std::make_shared<const Map>(map);
  reinit_ = [this, kept](std::string* why)
  { return localizer_.init(*kept, observation_model_, config_, why, class_map_) && applyFusedGrid(why); };
  filter_ready_ = true;
  force_update_ = true;
  have_map_to_odom_ = false;
  return true;
}

void SemanticLocalizationNodelet::reconfigureCb(semantic_places::SemanticLocalizationConfig& config, uint32_t /*level*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const SemanticLocalizerConfig previous = config_;
  SemanticLocalizerConfig next = config_;
  bool changed = false;
  for (const ReconfigureField& f : kReconfigureFields)
  {
    next.*f.core = config.*f.dyn;
    changed = changed || next.*f.core != previous.*f.core;
  }
  const auto keep = [&]()
  {
    for (const ReconfigureField& f : kReconfigureFields)
    {
      config.*f.dyn = config_.*f.core;  // the echo shows the settings in use
    }
  };
  if (!changed)
  {
    return;  // the server's first call at start, or nothing changed
  }
  std::string error;
  if (!next.validate(&error))
  {
    NODELET_ERROR("reconfigure refused, filter unchanged: %s", error.c_str());
    keep();
    return;
  }
  config_ = next;
  if (!filter_ready_ || !reinit_)
  {
    NODELET_INFO("reconfigure: settings taken; they apply when the filter starts on a map");
    return;
  }
  // SemanticLocalizer has no setter for its settings: re-initialise it on the same map and redraw the particles from
  // N(current mean, current covariance), diagonal floored so that a collapsed cloud still spreads a little.
  const Pose2D mean = localizer_.meanPose();
  std::array<double, 9> cov = localizer_.covariance();
  cov[0] = std::max(cov[0], 1e-4);
  cov[4] = std::max(cov[4], 1e-4);
  cov[8] = std::max(cov[8], 1e-4);
  bool ok = false;
  try
  {
    ok = reinit_(&error);
  }
  catch (const std::exception& e)
  {
    error = e.what();
  }
  if (!ok)
  {
    NODELET_ERROR("reconfigure: re-initialising the filter failed (%s); back to the previous settings", error.c_str());
    config_ = previous;
    keep();
    std::string again;
    if (!reinit_(&again))
    {
      filter_ready_ = false;
      NODELET_ERROR("reconfigure: the previous settings failed too (%s): filter stopped", again.c_str());
      return;
    }
  }
  localizer_.resetGaussian(mean, cov);
  force_update_ = true;
  NODELET_INFO(
      "reconfigure: filter re-initialised (odom alphas %g %g %g %g, semantic alpha %g eps %g, laser alpha "
      "%g, update %g m / %g rad, recovery rates %g / %g, max fraction %g), %zu particles redrawn around (%.2f, %.2f, "
      "%.2f)",
      config_.odom_alpha1, config_.odom_alpha2, config_.odom_alpha3, config_.odom_alpha4, config_.semantic_alpha,
      config_.semantic_epsilon, config_.laser_alpha, config_.update_min_d, config_.update_min_a,
      config_.recovery_alpha_slow, config_.recovery_alpha_fast, config_.recovery_max_fraction,
      localizer_.particleCount(), mean.x, mean.y, mean.theta);
  computeEstimate();
  publishEstimate(ros::Time::now());
}

void SemanticLocalizationNodelet::mapCb(const nav_msgs::OccupancyGrid::ConstPtr& msg)
{
  OccupancyClassGrid grid;
  grid.width = static_cast<int>(msg->info.width);
  grid.height = static_cast<int>(msg->info.height);
  grid.resolution = msg->info.resolution;
  grid.origin_x = msg->info.origin.position.x;
  grid.origin_y = msg->info.origin.position.y;
  grid.occupancy = msg->data;
  if (std::abs(yawOf(msg->info.origin.orientation)) > 1e-6)
  {
    NODELET_WARN("map: the origin is rotated by %.4f rad; the filter ignores the rotation",
                 yawOf(msg->info.origin.orientation));
  }
  if (msg->header.frame_id != global_frame_)
  {
    NODELET_WARN("map in frame '%s', ~global_frame_id is '%s': using it as '%s'", msg->header.frame_id.c_str(),
                 global_frame_.c_str(), global_frame_.c_str());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  std::string error;
  // A new map: back to the initial pose (amcl does the same).
  if (!startFilter(grid, &error))
  {
    filter_ready_ = false;
    NODELET_ERROR("map (%u x %u): cannot start the filter on it: %s", msg->info.width, msg->info.height, error.c_str());
    return;
  }
  NODELET_INFO("map %u x %u cells of %.3f m received: filter started", msg->info.width, msg->info.height,
               msg->info.resolution);
  computeEstimate();
  publishEstimate(msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp);
}

bool SemanticLocalizationNodelet::laserPose(const std::string& frame, Pose2D* pose)
{
  auto it = laser_poses_.find(frame);
  if (it != laser_poses_.end())
  {
    *pose = it->second;
    return true;
  }
  try
  {
    const geometry_msgs::TransformStamped t = tf_buffer_->lookupTransform(base_frame_, frame, ros::Time(0));
    *pose = poseOf(t.transform);
    laser_poses_[frame] = *pose;
    return true;
  }
  catch (const tf2::TransformException& e)
  {
    ++scans_no_laser_tf_;
    NODELET_WARN_THROTTLE(10.0, "no transform %s -> %s (%s): scan skipped", base_frame_.c_str(), frame.c_str(),
                          e.what());
    return false;
  }
}

void SemanticLocalizationNodelet::placeCb(const semantic_places::PlaceClassification::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (time_jumps_.isFuture(msg->header.stamp.toSec(), clockSeconds()))
  {
    NODELET_WARN_THROTTLE(10.0, "place stamped %.3f s, more than ~max_future (%g s) ahead of ROS time: skipped",
                          msg->header.stamp.toSec(), time_jumps_.config().max_future);
    return;
  }
  const std::size_t n = msg->class_names.size();
  if (msg->class_names != place_names_)
  {
    place_names_ = msg->class_names;
    place_index_.assign(n, -1);
    std::size_t matched = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
      const auto& classes = observation_model_.classes;
      const auto it = std::find(classes.begin(), classes.end(), msg->class_names[i]);
      if (it != classes.end())
      {
        place_index_[i] = static_cast<int>(it - classes.begin());
        ++matched;
      }
    }
    if (matched != observation_model_.classes.size() || matched != n)
    {
      NODELET_WARN("place: its %zu classes are not the %zu classes of ~model (%zu in common); refusing them", n,
                   observation_model_.classes.size(), matched);
    }
  }
  const bool classes_match =
      n == observation_model_.classes.size() && std::count(place_index_.begin(), place_index_.end(), -1) == 0;
  const std::vector<float>& probabilities =
      place_input_ == "filtered" ? msg->filtered_probabilities : msg->probabilities;
  const bool usable =
      classes_match && (place_input_ == "label" ? (msg->raw_label >= 0 && static_cast<std::size_t>(msg->raw_label) < n)
                                                : probabilities.size() == n);
  if (!usable)
  {
    ++places_refused_;
    NODELET_WARN_THROTTLE(10.0, "place: refusing a classification (classes or %s unusable; %zu refused)",
                          place_input_ == "label" ? "raw_label" : "probabilities", places_refused_);
    return;
  }
  PlaceObservation obs;
  if (place_input_ == "label")
  {
    obs.label = place_index_[static_cast<std::size_t>(msg->raw_label)];  // Eq. 5: the hard label z_t
  }
  else
  {
    obs.probabilities.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i)
    {
      obs.probabilities[static_cast<std::size_t>(place_index_[i])] = probabilities[i];
    }
  }
  place_ = msg;
  place_obs_ = obs;
}

const PlaceObservation* SemanticLocalizationNodelet::placeFor(const ros::Time& stamp)
{
  if (!place_)
  {
    return nullptr;
  }
  const double age = (stamp - place_->header.stamp).toSec();
  if (std::abs(age) > place_max_age_)
  {
    NODELET_WARN_THROTTLE(10.0, "newest place classification is %.2f s from the scan (~place_max_age %.2f s): not used",
                          age, place_max_age_);
    return nullptr;
  }
  return &place_obs_;
}

void SemanticLocalizationNodelet::scanInCb(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  bool jumped = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const double now = clockSeconds();
    const StampVerdict verdict = time_jumps_.check(msg->header.stamp.toSec(), now);
    if (verdict == StampVerdict::FUTURE)
    {
      NODELET_WARN_THROTTLE(10.0,
                            "scan stamped %.3f s is more than ~max_future (%g s) ahead of ROS time %.3f s: skipped "
                            "(%zu so far)",
                            msg->header.stamp.toSec(), time_jumps_.config().max_future, now, time_jumps_.future());
      return;
    }
    if (verdict == StampVerdict::JUMP_BACK)
    {
      std::string what = "no map yet";
      if (filter_ready_)
      {
        try
        {
          if (time_jump_reset_ == "global")
          {
            localizer_.resetUniformFreeSpace();
            what = "particles uniform over the free space";
          }
          else
          {
            const Pose2D mean = time_jump_reset_ == "last_estimate" ? estimate_ : initial_pose_;
            localizer_.resetGaussian(mean, initial_cov_);
            what = "particles drawn around the " + time_jump_reset_ + " (" + std::to_string(mean.x) + ", " +
                   std::to_string(mean.y) + ", " + std::to_string(mean.theta) + ")";
          }
          computeEstimate();
        }
        catch (const std::exception& e)
        {
          what = std::string("re-initialisation failed: ") + e.what();
        }
      }
      have_odom_ = false;
      have_map_to_odom_ = false;
      force_update_ = true;
      place_.reset();
      scan_filter_->clear();  // scans of the old run waiting for their tf
      const bool cleared = clearStaleTf(tf_buffer_.get(), odom_frame_, base_frame_, msg->header.stamp,
                                        time_jumps_.config().jump_tolerance);
      NODELET_WARN(
          "%s: time jumped back on 'scan': stamp %.3f s after %.3f s (ROS time %.3f s): filter reset, %s; odometry "
          "forgotten%s (%zu time jumps so far)",
          getName().c_str(), msg->header.stamp.toSec(), time_jumps_.jumpedFrom(), now, what.c_str(),
          cleared ? ", tf buffer cleared" : "", time_jumps_.jumps());
      jumped = true;
    }
  }
  if (jumped)
  {
    // diagnostic_updater waits for ROS time to pass its next report time, in the old run now: report at once
    // (the task takes mutex_ itself), which also schedules the next report in the new run.
    updater_->force_update();
  }
  scan_filter_->add(msg);  // outside the lock: the filter may call scanCb at once
}

void SemanticLocalizationNodelet::scanCb(const sensor_msgs::LaserScan::ConstPtr& msg)
{
  const ros::WallTime start = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(mutex_);
  ++scans_;
  if (!filter_ready_)
  {
    NODELET_WARN_THROTTLE(10.0, "no map yet: scan ignored");
    return;
  }
  Pose2D laser;
  if (!laserPose(msg->header.frame_id, &laser))
  {
    return;
  }
  Pose2D odom;
  try
  {
    odom = poseOf(tf_buffer_->lookupTransform(odom_frame_, base_frame_, msg->header.stamp).transform);
  }
  catch (const tf2::TransformException& e)
  {
    ++scans_dropped_;
    NODELET_WARN_THROTTLE(10.0, "no transform %s -> %s at the scan stamp (%s): scan skipped", odom_frame_.c_str(),
                          base_frame_.c_str(), e.what());
    return;
  }
  // The tf MessageFilter releases a scan as soon as its transform is there: after a tf gap the first new scan can
  // pass before the older ones queued during the gap (found by time_faults.test). A filter step on an older scan
  // would run the odometry backwards and publish an amcl_pose older than the last one: skipped, as out of order.
  if (have_odom_ && msg->header.stamp < last_scan_stamp_)
  {
    ++scans_out_of_order_;
    NODELET_WARN_THROTTLE(10.0, "scan stamped %.3f s is older than the last scan used (%.3f s): skipped (%zu so far)",
                          msg->header.stamp.toSec(), last_scan_stamp_.toSec(), scans_out_of_order_);
    return;
  }
  last_scan_stamp_ = msg->header.stamp;
  // The odometry increment in the robot frame of the previous scan: (-) odom_{t-1} (+) odom_t.
  const Pose2D increment = have_odom_ ? compose(inverse(last_odom_), odom) : Pose2D{};
  last_odom_ = odom;
  have_odom_ = true;

  LaserScan scan;
  fromRosScan(*msg, &scan);
  const PlaceObservation* place = placeFor(msg->header.stamp);
  LocalizerUpdate result;
  try
  {
    result = localizer_.update(increment, &scan, laser, place, msg->header.stamp.toSec(), force_update_);
  }
  catch (const std::exception& e)  // MRPT reports failures as exceptions: never take the manager down
  {
    ++filter_errors_;
    NODELET_ERROR_THROTTLE(5.0, "filter step failed: %s (%zu failures)", e.what(), filter_errors_);
    return;
  }
  if (result.updated)
  {
    force_update_ = false;
    ++steps_;
    lean_steps_ += result.fast_path ? 1 : 0;
    if (place != nullptr)
    {
      ++steps_with_place_;
    }
    const double ms = result.seconds * 1000.0;
    if (step_ms_.size() >= 10000)
    {
      step_ms_.erase(step_ms_.begin(), step_ms_.begin() + 1000);
    }
    step_ms_.push_back(ms);
    window_max_ms_ = std::max(window_max_ms_, ms);
    window_sum_ms_ += ms;
    ++window_steps_;
    step_odom_ = odom;
    computeEstimate();
    updateMapToOdom();
    publishEstimate(msg->header.stamp);
    // Scan in -> amcl_pose, particlecloud out: the filter step plus tf lookups, clustering and messages.
    const double total_ms = (ros::WallTime::now() - start).toSec() * 1000.0;
    window_total_ms_ += total_ms;
    window_total_max_ms_ = std::max(window_total_max_ms_, total_ms);
  }
  else if (!have_map_to_odom_)
  {
    step_odom_ = odom;
    computeEstimate();
    updateMapToOdom();
  }
  sendMapToOdom(msg->header.stamp);  // re-sent on every scan, updated or not
}

void SemanticLocalizationNodelet::updateMapToOdom()
{
  // map -> odom = (map -> base) (+) (-) (odom -> base), both at the time of the last step (REP 105).
  map_to_odom_ = compose(estimate_, inverse(step_odom_));
  have_map_to_odom_ = finitePose(map_to_odom_);
}

void SemanticLocalizationNodelet::sendMapToOdom(const ros::Time& stamp)
{
  if (!tf_broadcast_ || !have_map_to_odom_)
  {
    return;
  }
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp + ros::Duration(transform_tolerance_);  // valid a little into the future, as amcl's
  t.header.frame_id = global_frame_;
  t.child_frame_id = odom_frame_;
  t.transform.translation.x = map_to_odom_.x;
  t.transform.translation.y = map_to_odom_.y;
  t.transform.rotation = quaternionOfYaw(map_to_odom_.theta);
  tf_broadcaster_->sendTransform(t);
}

void SemanticLocalizationNodelet::computeEstimate()
{
  estimate_ = localizer_.meanPose();
  estimate_cov_ = localizer_.covariance();
  clusters_ = 0;
  best_cluster_weight_ = 0.0;
  if (cluster_estimate_)
  {
    const std::vector<PoseCluster> clusters =
        clusterPoses(localizer_.particlePoses(), localizer_.particleWeights(), cluster_xy_, cluster_a_);
    clusters_ = clusters.size();
    if (!clusters.empty())
    {
      estimate_ = clusters.front().mean;
      estimate_cov_ = clusters.front().covariance;
      best_cluster_weight_ = clusters.front().weight;
    }
  }
}

bool SemanticLocalizationNodelet::clusterConverged() const
{
  // With recovery on, up to recovery_max_fraction of the set is re-drawn over the building at an injection, so the
  // spread of all particles says "lost" while the heaviest cluster, amcl_pose, has most of the weight and is tight.
  if (!cluster_estimate_ || clusters_ == 0 || best_cluster_weight_ < 0.5)
  {
    return false;
  }
  return std::sqrt(std::max(0.0, estimate_cov_[0])) < config_.converged_std_xy &&
         std::sqrt(std::max(0.0, estimate_cov_[4])) < config_.converged_std_xy &&
         std::sqrt(std::max(0.0, estimate_cov_[8])) < config_.converged_std_theta;
}

void SemanticLocalizationNodelet::publishEstimate(const ros::Time& stamp)
{
  const Pose2D mean = estimate_;
  const std::array<double, 9> cov = estimate_cov_;
  auto pose = boost::make_shared<geometry_msgs::PoseWithCovarianceStamped>();
  pose->header.stamp = stamp;
  pose->header.frame_id = global_frame_;
  pose->pose.pose.position.x = mean.x;
  pose->pose.pose.position.y = mean.y;
  pose->pose.pose.orientation = quaternionOfYaw(mean.theta);
  // (x, y, yaw) of the 3x3 covariance into the 6x6 (x, y, z, roll, pitch, yaw) one.
  const std::size_t index[3] = {0, 1, 5};
  for (std::size_t r = 0; r < 3; ++r)
  {
    for (std::size_t c = 0; c < 3; ++c)
    {
      pose->pose.covariance[index[r] * 6 + index[c]] = cov[r * 3 + c];
    }
  }
  pose_pub_.publish(pose);

  auto cloud = boost::make_shared<geometry_msgs::PoseArray>();
  cloud->header = pose->header;
  const std::vector<Pose2D> particles = localizer_.particlePoses();
  cloud->poses.resize(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i)
  {
    cloud->poses[i].position.x = particles[i].x;
    cloud->poses[i].position.y = particles[i].y;
    cloud->poses[i].orientation = quaternionOfYaw(particles[i].theta);
  }
  cloud_pub_.publish(cloud);
}

void SemanticLocalizationNodelet::initialPoseCb(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const geometry_msgs::Pose& p = msg->pose.pose;
  const Pose2D mean{p.position.x, p.position.y, yawOf(p.orientation)};
  const auto& c = msg->pose.covariance;
  const std::array<double, 9> cov = {c[0], c[1], c[5], c[6], c[7], c[11], c[30], c[31], c[35]};
  const bool finite =
      finitePose(mean) && std::all_of(cov.begin(), cov.end(), [](double v) { return std::isfinite(v); });
  if (msg->header.frame_id != global_frame_ || !finite || !(cov[0] >= 0.0 && cov[4] >= 0.0 && cov[8] >= 0.0))
  {
    ++initial_poses_refused_;
    NODELET_WARN_THROTTLE(5.0,
                          "initialpose: refused (frame '%s', must be '%s'; pose and covariance finite with variances "
                          ">= 0); %zu refused",
                          msg->header.frame_id.c_str(), global_frame_.c_str(), initial_poses_refused_);
    return;
  }
  if (!filter_ready_)
  {
    initial_pose_ = mean;  // used once the map arrives
    initial_cov_ = cov;
    return;
  }
  try
  {
    localizer_.resetGaussian(mean, cov);
  }
  catch (const std::exception& e)
  {
    NODELET_ERROR("initialpose: cannot reset the filter: %s", e.what());
    return;
  }
  force_update_ = true;
  NODELET_INFO("initialpose (%.3f, %.3f, %.3f): %zu particles drawn around it", mean.x, mean.y, mean.theta,
               localizer_.particleCount());
  computeEstimate();
  if (have_odom_)
  {
    step_odom_ = last_odom_;
    updateMapToOdom();
  }
  publishEstimate(msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp);
}

bool SemanticLocalizationNodelet::globalLocalizationCb(std_srvs::Empty::Request& /*request*/,
                                                       std_srvs::Empty::Response& /*response*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!filter_ready_)
  {
    NODELET_WARN("global_localization: no map yet");
    return false;
  }
  try
  {
    localizer_.resetUniformFreeSpace();
  }
  catch (const std::exception& e)
  {
    NODELET_ERROR("global_localization failed: %s", e.what());
    return false;
  }
  force_update_ = true;
  NODELET_INFO("global_localization: %zu particles uniform over the free space", localizer_.particleCount());
  computeEstimate();
  publishEstimate(ros::Time::now());
  return true;
}

bool SemanticLocalizationNodelet::nomotionUpdateCb(std_srvs::Empty::Request& /*request*/,
                                                   std_srvs::Empty::Response& /*response*/)
{
  std::lock_guard<std::mutex> lock(mutex_);
  force_update_ = true;  // the next scan steps the filter without motion
  NODELET_INFO("request_nomotion_update: the next scan updates the filter");
  return true;
}

void SemanticLocalizationNodelet::localizationDiagnostic(diagnostic_updater::DiagnosticStatusWrapper& stat)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!filter_ready_)
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no map yet");
  }
  else if (filter_errors_ > 0)
  {
    stat.summaryf(diagnostic_msgs::DiagnosticStatus::ERROR, "%zu filter steps failed", filter_errors_);
  }
  else if (!localizer_.converged() && !clusterConverged())
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "not converged (particles spread out: lost or global)");
  }
  else
  {
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "converged");
  }
  if (filter_ready_)
  {
    const std::array<double, 9> cov = localizer_.covariance();
    stat.add("particles", localizer_.particleCount());
    stat.add("std x (m)", std::sqrt(std::max(0.0, cov[0])));
    stat.add("std y (m)", std::sqrt(std::max(0.0, cov[4])));
    stat.add("std yaw (rad)", std::sqrt(std::max(0.0, cov[8])));
  }
  stat.add("mode", toString(config_.mode));
  stat.add("pose estimate", cluster_estimate_ ? "heaviest cluster" : "mean of all particles");
  stat.add("clusters", clusters_);
  stat.add("heaviest cluster weight", best_cluster_weight_);
  stat.add("scans (total)", scans_);
  stat.add("filter steps (total)", steps_);
  stat.add("filter steps with a place observation (total)", steps_with_place_);
  stat.add("lean filter steps (total)", lean_steps_);
  stat.add("steps since last report", window_steps_);
  stat.add("mean update time (ms)", window_steps_ > 0 ? window_sum_ms_ / static_cast<double>(window_steps_) : 0.0);
  stat.add("max update time (ms)", window_max_ms_);
  stat.add("mean scan-to-pose time (ms)",
           window_steps_ > 0 ? window_total_ms_ / static_cast<double>(window_steps_) : 0.0);
  stat.add("max scan-to-pose time (ms)", window_total_max_ms_);
  stat.add("median update time, all steps (ms)", percentile(step_ms_, 0.5));
  stat.add("p90 update time, all steps (ms)", percentile(step_ms_, 0.9));
  stat.add("scans dropped without tf (total)", scans_dropped_ + scans_no_laser_tf_);
  stat.add("scans out of order (total)", scans_out_of_order_);
  stat.add("place messages refused (total)", places_refused_);
  stat.add("initial poses refused (total)", initial_poses_refused_);
  stat.add("filter failures (total)", filter_errors_);
  stat.add("time jumps back (total)", time_jumps_.jumps());
  stat.add("future stamps skipped (total)", time_jumps_.future());
  stat.add("late stamps (total)", time_jumps_.late());
  stat.add("time jump reset", time_jump_reset_);
  stat.add("semantic source", semantic_from_fusion_ ? "fusion" : "map");
  if (semantic_from_fusion_)
  {
    stat.add("fused grids applied (total)", fused_grids_applied_);
    stat.add("fused grids refused (total)", fused_grids_refused_);
    stat.add("fused rooms in use", fused_rooms_);
    stat.add("fused cells in use", fused_cells_);
  }
  window_steps_ = 0;
  window_sum_ms_ = 0.0;
  window_max_ms_ = 0.0;
  window_total_ms_ = 0.0;
  window_total_max_ms_ = 0.0;
}

void SemanticLocalizationNodelet::semanticGridCb(const semantic_places::SemanticGrid::ConstPtr& msg)
{
  auto grid = std::make_shared<FusedRoomGrid>();
  grid->resolution = msg->resolution;
  grid->width = static_cast<int>(msg->width);
  grid->height = static_cast<int>(msg->height);
  grid->origin_x = msg->origin_x;
  grid->origin_y = msg->origin_y;
  grid->classes = msg->classes;
  grid->room_ids = msg->room_ids;
  grid->probabilities = msg->probabilities;
  grid->observed = msg->observed;
  std::string error;
  if (!grid->validate(&error))
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++fused_grids_refused_;
    NODELET_WARN_THROTTLE(10.0, "semantic_grid refused (%zu so far): %s", fused_grids_refused_, error.c_str());
    return;
  }
  if (msg->header.frame_id != global_frame_)
  {
    NODELET_WARN_THROTTLE(10.0, "semantic_grid in frame '%s', ~global_frame_id is '%s': using it as '%s'",
                          msg->header.frame_id.c_str(), global_frame_.c_str(), global_frame_.c_str());
  }
  std::lock_guard<std::mutex> lock(mutex_);
  const std::shared_ptr<FusedRoomGrid> previous = fused_grid_;
  fused_grid_ = grid;
  if (!filter_ready_)
  {
    return;  // applied when the filter starts on a map
  }
  if (!applyFusedGrid(&error))
  {
    ++fused_grids_refused_;
    fused_grid_ = previous;
    NODELET_WARN_THROTTLE(10.0, "semantic_grid not applied (%zu so far): %s", fused_grids_refused_, error.c_str());
  }
}

bool SemanticLocalizationNodelet::applyFusedGrid(std::string* error)
{
  if (!semantic_from_fusion_)
  {
    return true;
  }
  GridGeometry target;
  if (!localizer_.semanticGridGeometry(&target.width, &target.height, &target.resolution, &target.origin_x,
                                       &target.origin_y))
  {
    *error = "the filter has no map";
    return false;
  }
  SemanticLayer layer;
  if (fused_grid_ == nullptr)
  {
    layer.cell_distribution.assign(static_cast<std::size_t>(target.width) * static_cast<std::size_t>(target.height),
                                   -1);  // nothing fused yet: uniform everywhere
  }
  else if (!fusedToSemanticLayer(*fused_grid_, target, observation_model_.classes, class_map_, &layer, error))
  {
    return false;
  }
  if (!localizer_.setSemanticDistributions(layer.cell_distribution, layer.distributions, error))
  {
    return false;
  }
  if (fused_grid_ != nullptr)
  {
    ++fused_grids_applied_;
  }
  fused_rooms_ = layer.rooms_applied;
  fused_cells_ = layer.labelled_cells;
  if (fused_grid_ != nullptr && semantic_grid_pub_)
  {
    // Debug view: the model class index of the largest w(c) per cell, -1 where uniform (unlabelled).
    auto view = boost::make_shared<nav_msgs::OccupancyGrid>();
    view->header.stamp = ros::Time::now();
    view->header.frame_id = global_frame_;
    view->info.resolution = static_cast<float>(target.resolution);
    view->info.width = static_cast<uint32_t>(target.width);
    view->info.height = static_cast<uint32_t>(target.height);
    view->info.origin.position.x = target.origin_x;
    view->info.origin.position.y = target.origin_y;
    view->info.origin.orientation.w = 1.0;
    const std::size_t k = observation_model_.classes.size();
    std::vector<int8_t> best(layer.distributions.size() / std::max<std::size_t>(k, 1), -1);
    for (std::size_t r = 0; r < best.size(); ++r)
    {
      const auto row = layer.distributions.begin() + static_cast<std::ptrdiff_t>(r * k);
      best[r] = static_cast<int8_t>(std::max_element(row, row + static_cast<std::ptrdiff_t>(k)) - row);
    }
    view->data.resize(layer.cell_distribution.size());
    for (std::size_t i = 0; i < layer.cell_distribution.size(); ++i)
    {
      const int32_t d = layer.cell_distribution[i];
      view->data[i] = d < 0 ? int8_t{-1} : best[static_cast<std::size_t>(d)];
    }
    semantic_grid_pub_.publish(view);
  }
  return true;
}

}  // namespace semantic_places

PLUGINLIB_EXPORT_CLASS(semantic_places::SemanticLocalizationNodelet, nodelet::Nodelet)
