// rostest node for the SemanticLocalization nodelet on a played simulated bag: the final map -> base_link of tf
// (the nodelet's map -> odom composed with the bag's odom -> base_link) and the final amcl_pose lie within
// ~max_error_xy / ~max_error_yaw of the bag's /ground_truth/pose (frame map) at the same stamp.
//
// ~global true: calls /global_localization first (particles uniform over the free space, checked on
// /particlecloud) and then expects convergence by the end of the bag. ~nomotion true: also calls
// /request_nomotion_update once and expects a new amcl_pose soon after. The per-step update time reported on
// /diagnostics is printed (and bounded by ~max_mean_update_ms).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_srvs/Empty.h>
#include <tf2/exceptions.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace
{
struct Pose
{
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

double yawOf(const geometry_msgs::Quaternion& q)
{
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

class Collector
{
public:
  void truth(const geometry_msgs::PoseStamped::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    truth_[msg->header.stamp.toSec()] = Pose{msg->pose.position.x, msg->pose.position.y, yawOf(msg->pose.orientation)};
    last_truth_wall_ = ros::WallTime::now();
  }
  void pose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    last_pose_ = msg;
    ++poses_;
    estimates_.push_back(msg);
  }
  void cloud(const geometry_msgs::PoseArray::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clouds_.push_back(msg);
  }
  void diagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& status : msg->status)
    {
      if (status.name.find("localization") == std::string::npos)
      {
        continue;
      }
      for (const auto& kv : status.values)
      {
        values_[kv.key] = kv.value;
        if (kv.key == "max update time (ms)")
        {
          max_update_ms_ = std::max(max_update_ms_, std::stod(kv.value));
        }
        if (kv.key == "max scan-to-pose time (ms)")
        {
          max_total_ms_ = std::max(max_total_ms_, std::stod(kv.value));
        }
        if (kv.key == "mean scan-to-pose time (ms)" && std::stod(kv.value) > 0.0)
        {
          total_means_.push_back(std::stod(kv.value));
        }
      }
      summary_ = status.message;
    }
  }
  /// Ground truth nearest to t (s); false when none within 0.05 s.
  bool truthAt(double t, Pose* out)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return truthAtLocked(t, out);
  }
  bool truthAtLocked(double t, Pose* out) const
  {
    auto it = truth_.lower_bound(t);
    double best = 1e9;
    for (auto c : {it, it == truth_.begin() ? it : std::prev(it)})
    {
      if (c != truth_.end() && std::abs(c->first - t) < best)
      {
        best = std::abs(c->first - t);
        *out = c->second;
      }
    }
    return best <= 0.05;
  }

  std::mutex mutex_;
  std::map<double, Pose> truth_;
  ros::WallTime last_truth_wall_;
  geometry_msgs::PoseWithCovarianceStamped::ConstPtr last_pose_;
  std::size_t poses_ = 0;
  std::vector<geometry_msgs::PoseArray::ConstPtr> clouds_;
  std::vector<geometry_msgs::PoseWithCovarianceStamped::ConstPtr> estimates_;  ///< every amcl_pose, in order
  std::map<std::string, std::string> values_;
  std::string summary_;
  double max_update_ms_ = 0.0;
  double max_total_ms_ = 0.0;
  std::vector<double> total_means_;  ///< mean scan-to-pose time of each report with steps
};

double spread(const geometry_msgs::PoseArray& cloud)
{
  double mx = 0.0;
  double my = 0.0;
  for (const auto& p : cloud.poses)
  {
    mx += p.position.x;
    my += p.position.y;
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, cloud.poses.size()));
  mx /= n;
  my /= n;
  double v = 0.0;
  for (const auto& p : cloud.poses)
  {
    v += (p.position.x - mx) * (p.position.x - mx) + (p.position.y - my) * (p.position.y - my);
  }
  return std::sqrt(v / n);
}

void expectClose(const char* what, const Pose& estimate, const Pose& truth, double max_xy, double max_yaw)
{
  const double exy = std::hypot(estimate.x - truth.x, estimate.y - truth.y);
  const double eyaw = std::abs(std::remainder(estimate.yaw - truth.yaw, 2.0 * M_PI));
  std::printf("%s: estimate (%.3f, %.3f, %.3f), truth (%.3f, %.3f, %.3f): error %.3f m, %.2f deg\n", what, estimate.x,
              estimate.y, estimate.yaw, truth.x, truth.y, truth.yaw, exy, eyaw * 180.0 / M_PI);
  EXPECT_LE(exy, max_xy) << what;
  EXPECT_LE(eyaw, max_yaw) << what;
}

TEST(SemanticLocalization, FinalPoseMatchesGroundTruth)
{
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const bool global = pnh.param("global", false);
  const bool nomotion = pnh.param("nomotion", false);
  const double max_xy = pnh.param("max_error_xy", 0.3);
  const double max_yaw = pnh.param("max_error_yaw", 0.15);
  const double timeout = pnh.param("timeout", 55.0);
  const double max_mean_update_ms = pnh.param("max_mean_update_ms", 100.0);
  // false: the errors to the ground truth are printed, not asserted (global localization on the shipped bag's
  // building picks the right one of its look-alike wings in 40-90 % of the runs: localization_global.test); the
  // filter must then still have converged, to one tight cluster.
  const bool check_truth = pnh.param("check_truth", true);
  // -1: not checked; 0: no step may take the lean path; 1: every step must (~semantic_fast_path in mode semantic).
  const int expect_lean = pnh.param("expect_lean_steps", -1);

  Collector c;
  tf2_ros::Buffer buffer(ros::Duration(30.0));
  tf2_ros::TransformListener listener(buffer);
  ros::Subscriber s1 = nh.subscribe("/ground_truth/pose", 1000, &Collector::truth, &c);
  ros::Subscriber s2 = nh.subscribe("/amcl_pose", 10, &Collector::pose, &c);
  ros::Subscriber s3 = nh.subscribe("/particlecloud", 10, &Collector::cloud, &c);
  ros::Subscriber s4 = nh.subscribe("/diagnostics", 10, &Collector::diagnostics, &c);
  ros::AsyncSpinner spinner(2);
  spinner.start();

  // amcl_pose is latched and published from the start. In about 1 of 6 runs of the global test nothing arrived in
  // 20 s although the nodelet had published it at the end of its onInit, apparently while this subscriber's connection
  // was being set up (a roscpp race, our reading; not reproduced in isolation). So a subscription that has a
  // publisher but no message after 4 s is made anew; the assertion stays "within 20 s".
  const ros::WallTime start = ros::WallTime::now();
  ros::WallTime subscribed = start;
  int resubscriptions = 0;
  while (ros::ok() && (ros::WallTime::now() - start).toSec() < 20.0)
  {
    {
      std::lock_guard<std::mutex> lock(c.mutex_);
      if (c.poses_ > 0)
      {
        break;
      }
    }
    if (s2.getNumPublishers() > 0 && (ros::WallTime::now() - subscribed).toSec() > 4.0)
    {
      s2.shutdown();
      s2 = nh.subscribe("/amcl_pose", 10, &Collector::pose, &c);
      subscribed = ros::WallTime::now();
      ++resubscriptions;
    }
    ros::WallDuration(0.05).sleep();
  }
  if (resubscriptions > 0)
  {
    std::printf("latched /amcl_pose: subscribed %d more time(s)\n", resubscriptions);
  }
  std::size_t poses_at_start = 0;
  {
    std::lock_guard<std::mutex> lock(c.mutex_);
    poses_at_start = c.poses_;
  }
  ASSERT_GT(poses_at_start, 0u) << "no latched /amcl_pose within 20 s";
  EXPECT_EQ(c.last_pose_->header.frame_id, "map");

  if (global)
  {
    ASSERT_TRUE(ros::service::waitForService("/global_localization", ros::Duration(10.0)));
    // The latched cloud of the initial pose first, so that the next one is the service's.
    const ros::WallTime c0 = ros::WallTime::now();
    while ((ros::WallTime::now() - c0).toSec() < 10.0)
    {
      {
        std::lock_guard<std::mutex> lock(c.mutex_);
        if (!c.clouds_.empty())
        {
          break;
        }
      }
      ros::WallDuration(0.02).sleep();
    }
    std::size_t clouds_before = 0;
    {
      std::lock_guard<std::mutex> lock(c.mutex_);
      clouds_before = c.clouds_.size();
    }
    std_srvs::Empty srv;
    ASSERT_TRUE(ros::service::call("/global_localization", srv));
    // A cloud after the call covers the building (metres of spread), not the initial pose. (Not necessarily the first
    // cloud after the call: the initial pose's cloud can come twice, latched and from the start-up reconfigure.)
    const ros::WallTime t0 = ros::WallTime::now();
    double s = 0.0;
    while ((ros::WallTime::now() - t0).toSec() < 5.0 && s <= 3.0)
    {
      {
        std::lock_guard<std::mutex> lock(c.mutex_);
        for (std::size_t i = clouds_before; i < c.clouds_.size(); ++i)
        {
          s = std::max(s, spread(*c.clouds_[i]));
        }
      }
      ros::WallDuration(0.02).sleep();
    }
    std::printf("particle spread after global_localization: %.2f m\n", s);
    EXPECT_GT(s, 3.0) << "global_localization did not spread the particles";
  }

  bool nomotion_checked = false;
  // Play until the bag ends: no new ground truth for 3 s of wall time after it started.
  while (ros::ok() && (ros::WallTime::now() - start).toSec() < timeout)
  {
    ros::WallDuration(0.1).sleep();
    std::lock_guard<std::mutex> lock(c.mutex_);
    if (nomotion && !nomotion_checked && c.truth_.size() > 200)
    {
      nomotion_checked = true;
      const std::size_t before = c.poses_;
      std_srvs::Empty srv;
      c.mutex_.unlock();
      EXPECT_TRUE(ros::service::call("/request_nomotion_update", srv));
      ros::WallDuration(1.0).sleep();
      c.mutex_.lock();
      EXPECT_GT(c.poses_, before) << "no amcl_pose within 1 s of request_nomotion_update";
    }
    if (!c.truth_.empty() && (ros::WallTime::now() - c.last_truth_wall_).toSec() > 3.0)
    {
      break;
    }
  }
  ASSERT_FALSE(c.truth_.empty()) << "no /ground_truth/pose: is the bag playing?";
  EXPECT_LT((ros::WallTime::now() - start).toSec(), timeout) << "the bag did not end within ~timeout";
  if (nomotion)
  {
    EXPECT_TRUE(nomotion_checked);
  }

  // tf: map -> base_link at the latest common time, against the ground truth then.
  geometry_msgs::TransformStamped t;
  ASSERT_NO_THROW(t = buffer.lookupTransform("map", "base_link", ros::Time(0)));
  Pose truth;
  ASSERT_TRUE(c.truthAt(t.header.stamp.toSec(), &truth)) << "no ground truth near " << t.header.stamp;
  if (!check_truth)
  {
    const double exy = std::hypot(t.transform.translation.x - truth.x, t.transform.translation.y - truth.y);
    const double eyaw = std::abs(std::remainder(yawOf(t.transform.rotation) - truth.yaw, 2.0 * M_PI));
    std::lock_guard<std::mutex> lock(c.mutex_);
    std::printf("tf map -> base_link error to the ground truth (not asserted): %.3f m, %.1f deg; %s\n", exy,
                eyaw * 180.0 / M_PI, exy <= max_xy && eyaw <= max_yaw ? "the right place" : "a look-alike place");
    ASSERT_FALSE(c.values_.empty()) << "no localization diagnostics";
    EXPECT_EQ(c.summary_, "converged") << "the cloud did not collapse into one cluster";
    EXPECT_GT(std::stod(c.values_["filter steps (total)"]), 10.0);
    EXPECT_LE(std::stod(c.values_["median update time, all steps (ms)"]), max_mean_update_ms);
    return;
  }
  expectClose("tf map -> base_link",
              Pose{t.transform.translation.x, t.transform.translation.y, yawOf(t.transform.rotation)}, truth, max_xy,
              max_yaw);

  geometry_msgs::PoseWithCovarianceStamped::ConstPtr last;
  {
    std::lock_guard<std::mutex> lock(c.mutex_);
    last = c.last_pose_;
  }
  ASSERT_TRUE(c.truthAt(last->header.stamp.toSec(), &truth));
  expectClose("amcl_pose",
              Pose{last->pose.pose.position.x, last->pose.pose.position.y, yawOf(last->pose.pose.orientation)}, truth,
              max_xy, max_yaw);
  for (std::size_t i : {0u, 7u, 35u})
  {
    EXPECT_TRUE(std::isfinite(last->pose.covariance[i]) && last->pose.covariance[i] >= 0.0) << "covariance " << i;
  }

  std::lock_guard<std::mutex> lock(c.mutex_);
  // Convergence (issue 5's criterion): the first amcl_pose after which every estimate stays within the tolerances;
  // the distance the robot travelled (ground truth) until then.
  std::size_t converged_at = c.estimates_.size();
  for (std::size_t i = c.estimates_.size(); i-- > 0;)
  {
    const auto& e = *c.estimates_[i];
    Pose g;
    if (!c.truthAtLocked(e.header.stamp.toSec(), &g))
    {
      continue;  // before the bag (the initial or the global_localization estimate)
    }
    const double exy = std::hypot(e.pose.pose.position.x - g.x, e.pose.pose.position.y - g.y);
    const double eyaw = std::abs(std::remainder(yawOf(e.pose.pose.orientation) - g.yaw, 2.0 * M_PI));
    if (exy > max_xy || eyaw > max_yaw)
    {
      break;
    }
    converged_at = i;
  }
  ASSERT_LT(converged_at, c.estimates_.size()) << "the last amcl_pose is not within the tolerances";
  const double t_converged = c.estimates_[converged_at]->header.stamp.toSec();
  double travelled = 0.0;
  const Pose* previous = nullptr;
  for (const auto& kv : c.truth_)
  {
    if (kv.first > t_converged)
    {
      break;
    }
    if (previous != nullptr)
    {
      travelled += std::hypot(kv.second.x - previous->x, kv.second.y - previous->y);
    }
    previous = &kv.second;
  }
  std::printf(
      "within %.2f m / %.1f deg from amcl_pose %zu of %zu on (t = %.2f s, %.2f m travelled since the start of "
      "the bag)\n",
      max_xy, max_yaw * 180.0 / M_PI, converged_at + 1, c.estimates_.size(), t_converged - c.truth_.begin()->first,
      travelled);
  ASSERT_FALSE(c.values_.empty()) << "no localization diagnostics";
  std::printf("diagnostics: %s; steps %s; update time median %s ms, p90 %s ms, max %.2f ms; particles %s\n",
              c.summary_.c_str(), c.values_["filter steps (total)"].c_str(),
              c.values_["median update time, all steps (ms)"].c_str(),
              c.values_["p90 update time, all steps (ms)"].c_str(), c.max_update_ms_, c.values_["particles"].c_str());
  std::vector<double> means = c.total_means_;
  std::sort(means.begin(), means.end());
  std::printf("scan -> amcl_pose per step: median of the reports' means %.2f ms, max %.2f ms\n",
              means.empty() ? 0.0 : means[means.size() / 2], c.max_total_ms_);
  EXPECT_GT(std::stod(c.values_["filter steps (total)"]), 10.0);
  EXPECT_LE(std::stod(c.values_["median update time, all steps (ms)"]), max_mean_update_ms);
  if (expect_lean >= 0)
  {
    ASSERT_EQ(c.values_.count("lean filter steps (total)"), 1u);
    EXPECT_EQ(c.values_["lean filter steps (total)"], expect_lean == 1 ? c.values_["filter steps (total)"] : "0");
  }
  EXPECT_EQ(c.summary_, "converged");
}

/// Sets double parameters of the node's dynamic_reconfigure server `service`; the echoed value of `echo_name`.
bool reconfigure(const std::string& service, const std::map<std::string, double>& values, const std::string& echo_name,
                 double* echoed)
{
  dynamic_reconfigure::Reconfigure srv;
  for (const auto& [name, value] : values)
  {
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
  }
  if (!ros::service::call(service, srv))
  {
    return false;
  }
  for (const auto& d : srv.response.config.doubles)
  {
    if (d.name == echo_name)
    {
      *echoed = d.value;
      return true;
    }
  }
  return false;
}

// dynamic_reconfigure of the motion noise, the tempering exponents and the update thresholds
// (cfg/SemanticLocalization.cfg), run by localization_interface.test on the good node (no bag): it starts with
// config/localization.yaml's values, takes values within range, clamps others silently, and re-initialises the
// filter around the current estimate (a new amcl_pose at the initial pose).
TEST(SemanticLocalization, ReconfigureTakesClampsAndReinitialisesAroundTheEstimate)
{
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string service;
  if (!pnh.getParam("reconfigure_service", service))
  {
    GTEST_SKIP() << "~reconfigure_service not set: run by localization_interface.test only";
  }
  double x0 = 9.075, y0 = 5.375;
  pnh.param("initial_pose_x", x0, x0);
  pnh.param("initial_pose_y", y0, y0);
  Collector c;
  const auto poses = [&c]()
  {
    std::lock_guard<std::mutex> lock(c.mutex_);
    return c.poses_;
  };
  ros::Subscriber pose_sub = nh.subscribe("/good/amcl_pose", 10, &Collector::pose, &c);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(ros::service::waitForService(service, ros::Duration(20.0)));
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(20.0);
  while (poses() == 0 && ros::WallTime::now() < end)
  {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(poses(), 0u) << "no latched /good/amcl_pose";
  double echoed = 0.0;
  ASSERT_TRUE(reconfigure(service, {}, "odom_alpha1", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.1);  // config/localization.yaml
  ASSERT_TRUE(reconfigure(service, {}, "update_min_a", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.5236);
  ASSERT_TRUE(reconfigure(service, {}, "semantic_epsilon", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.1);

  const std::size_t before = poses();
  ASSERT_TRUE(reconfigure(service, {{"odom_alpha3", 0.3}}, "odom_alpha3", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.3);
  ASSERT_TRUE(reconfigure(service, {{"laser_alpha", 5.0}}, "laser_alpha", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 1.0);  // clamped to the .cfg maximum
  ASSERT_TRUE(reconfigure(service, {{"semantic_alpha", 0.0}}, "semantic_alpha", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.001);  // clamped to the minimum: (0, 1] excludes 0
  ASSERT_TRUE(reconfigure(service, {{"semantic_epsilon", -1.0}}, "semantic_epsilon", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.0);
  ASSERT_TRUE(reconfigure(service, {{"update_min_d", 0.5}}, "update_min_d", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.5);
  // The augmented-MCL rates (the good node of localization_interface.test: semantic, 0.05, 0.5, 0.1).
  ASSERT_TRUE(reconfigure(service, {}, "recovery_max_fraction", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.1);
  ASSERT_TRUE(reconfigure(service, {{"recovery_alpha_fast", 0.6}}, "recovery_alpha_fast", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.6);
  // fast <= slow with the recovery on: refused (validate()), the echo keeps the value in use, no re-initialisation.
  ASSERT_TRUE(reconfigure(service, {{"recovery_alpha_fast", 0.01}}, "recovery_alpha_fast", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.6);
  ASSERT_TRUE(reconfigure(service, {{"recovery_max_fraction", 2.0}}, "recovery_max_fraction", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 1.0);  // clamped
  // Each change re-initialised the filter and published the estimate (six: laser_alpha clamped to its value 1.0
  // is no change, the refused rate none), still at the initial pose.
  const ros::WallTime end2 = ros::WallTime::now() + ros::WallDuration(10.0);
  while (poses() < before + 6 && ros::WallTime::now() < end2)
  {
    ros::WallDuration(0.05).sleep();
  }
  EXPECT_GE(poses(), before + 6);
  geometry_msgs::PoseWithCovarianceStamped::ConstPtr last;
  {
    std::lock_guard<std::mutex> lock(c.mutex_);
    last = c.last_pose_;
  }
  ASSERT_NE(last, nullptr);
  EXPECT_NEAR(last->pose.pose.position.x, x0, 0.5);
  EXPECT_NEAR(last->pose.pose.position.y, y0, 0.5);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_localization");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
