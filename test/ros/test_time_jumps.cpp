// rostest node for time going backwards (issue 10, item 1), scenario bag_loop: test/data/sim_run.bag is played
// twice in a loop (`rosbag play -l --clock`, /use_sim_time) through PlaceClassifier and SemanticLocalization.
// Both must report the jump back in /diagnostics ("time jumps back (total)"), the classifier's raw labels of the
// second loop must equal those of the first for every scan stamp received in both, the HMM-filtered ones (the
// filter is back at its prior) all but ~max_filtered_diff of them, and the localizer must track again in the second
// loop (re-initialised at ~initial_pose_*).
//
// Why the filtered labels may differ a little: tf2 loses the first odom transform of the new loop (it arrives
// before /clock goes back and is refused as TF_OLD_DATA, or tf2_ros's listener clears its buffer after it), so the
// first update of the second loop takes one MOVE without a pose and the MOVE steps of the rest of the run are taken
// a few mm of travel later; near a place change that moves a filtered label by one scan. In 5 runs: 0, 1, 1, 1 and
// 13 of 600 labels.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <semantic_places/PlaceClassification.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace
{
/// Stamp key in milliseconds: the bag's scans are 100 ms apart.
int64_t stampKey(const ros::Time& t)
{
  return std::llround(t.toSec() * 1000.0);
}

/// A numeric value of a status in /diagnostics whose name contains `node` and `task`; -1 when not seen.
struct DiagnosticValue
{
  std::string node, task, key;
  double value = -1.0;
};

class Recorder
{
public:
  /// (raw_label, filtered_label) per stamp, for each loop of the bag (a stamp going back > 1 s starts the next).
  std::vector<std::map<int64_t, std::pair<int, int>>> loops_{1};
  double last_stamp_ = 0.0;
  std::vector<DiagnosticValue> watched_;
  geometry_msgs::PoseWithCovarianceStamped::ConstPtr pose_;
  geometry_msgs::PoseStamped::ConstPtr truth_;
  /// amcl_pose error against the ground truth of the same stamp, per loop: (count, max error in m) after 20 s.
  std::vector<std::pair<std::size_t, double>> pose_errors_{std::make_pair(0, 0.0)};
  std::map<int64_t, geometry_msgs::PoseStamped::ConstPtr> truths_;
  double loop_start_ = 0.0;
  double last_pose_stamp_ = 0.0;

  void place(const semantic_places::PlaceClassification::ConstPtr& msg)
  {
    const double t = msg->header.stamp.toSec();
    if (last_stamp_ > 0.0 && t < last_stamp_ - 1.0)
    {
      loops_.emplace_back();
    }
    last_stamp_ = t;
    loops_.back()[stampKey(msg->header.stamp)] = {msg->raw_label, msg->filtered_label};
  }
  void truth(const geometry_msgs::PoseStamped::ConstPtr& msg)
  {
    truths_[stampKey(msg->header.stamp)] = msg;
    while (truths_.size() > 2000)
    {
      truths_.erase(truths_.begin());
    }
  }
  void pose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
  {
    const double t = msg->header.stamp.toSec();
    if (last_pose_stamp_ > 0.0 && t < last_pose_stamp_ - 1.0)
    {
      pose_errors_.emplace_back(0, 0.0);  // the next loop
      loop_start_ = t;
    }
    if (loop_start_ <= 0.0)
    {
      loop_start_ = t;
    }
    last_pose_stamp_ = t;
    const auto it = truths_.find(stampKey(msg->header.stamp));
    if (it == truths_.end() || t - loop_start_ < 20.0)
    {
      return;  // after (re-)initialisation the filter needs a few metres of travel to converge
    }
    const double e = std::hypot(msg->pose.pose.position.x - it->second->pose.position.x,
                                msg->pose.pose.position.y - it->second->pose.position.y);
    auto& pe = pose_errors_.back();
    ++pe.first;
    pe.second = std::max(pe.second, e);
  }
  void diagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg)
  {
    for (const auto& status : msg->status)
    {
      for (DiagnosticValue& w : watched_)
      {
        if (status.name.find(w.node) == std::string::npos || status.name.find(w.task) == std::string::npos)
        {
          continue;
        }
        for (const auto& kv : status.values)
        {
          if (kv.key == w.key)
          {
            w.value = std::stod(kv.value);
          }
        }
      }
    }
  }
};

TEST(TimeJumps, BagLoopResetsClassifierAndLocalizerAndRepeatsTheLabels)
{
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  double timeout = 80.0;
  pnh.param("timeout", timeout, timeout);
  int min_common = 500;
  pnh.param("min_common", min_common, min_common);
  double max_pose_error = 0.5;
  pnh.param("max_pose_error", max_pose_error, max_pose_error);
  double max_filtered_diff = 0.05;  // fraction of the common stamps
  pnh.param("max_filtered_diff", max_filtered_diff, max_filtered_diff);

  Recorder rec;
  rec.watched_ = {{"place_classifier", "processing", "time jumps back (total)"},
                  {"semantic_localization", "localization", "time jumps back (total)"}};
  ros::Subscriber place_sub = nh.subscribe("/place", 2000, &Recorder::place, &rec);
  ros::Subscriber diag_sub = nh.subscribe("/diagnostics", 100, &Recorder::diagnostics, &rec);
  ros::Subscriber truth_sub = nh.subscribe("/ground_truth/pose", 2000, &Recorder::truth, &rec);
  ros::Subscriber pose_sub = nh.subscribe("/amcl_pose", 100, &Recorder::pose, &rec);

  // Until the third loop starts (both loops complete) and both nodelets have reported the jump.
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::ok() && ros::WallTime::now() < end &&
         (rec.loops_.size() < 3 || rec.watched_[0].value < 1.0 || rec.watched_[1].value < 1.0))
  {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GE(rec.loops_.size(), 3u) << "the bag did not loop twice within " << timeout << " s";
  EXPECT_GE(rec.watched_[0].value, 1.0) << "PlaceClassifier reported no time jump in /diagnostics";
  EXPECT_GE(rec.watched_[1].value, 1.0) << "SemanticLocalization reported no time jump in /diagnostics";
  // One jump per loop: at most the two loop starts seen so far (not one per message of the new run).
  EXPECT_LE(rec.watched_[0].value, 2.0);
  EXPECT_LE(rec.watched_[1].value, 2.0);

  const auto& first = rec.loops_[0];
  const auto& second = rec.loops_[1];
  std::size_t common = 0, raw_diff = 0, filtered_diff = 0;
  for (const auto& kv : second)
  {
    const auto it = first.find(kv.first);
    if (it == first.end())
    {
      continue;
    }
    ++common;
    raw_diff += it->second.first != kv.second.first ? 1 : 0;
    filtered_diff += it->second.second != kv.second.second ? 1 : 0;
  }
  std::printf(
      "[time_jumps] loop 1: %zu places, loop 2: %zu, common stamps %zu, raw labels differing %zu, filtered "
      "labels differing %zu; amcl_pose after 20 s of each loop: loop 1 %zu poses, max error %.3f m; loop 2 "
      "%zu poses, max error %.3f m\n",
      first.size(), second.size(), common, raw_diff, filtered_diff, rec.pose_errors_[0].first,
      rec.pose_errors_[0].second, rec.pose_errors_.size() > 1 ? rec.pose_errors_[1].first : 0,
      rec.pose_errors_.size() > 1 ? rec.pose_errors_[1].second : -1.0);
  EXPECT_GE(common, static_cast<std::size_t>(min_common));
  EXPECT_EQ(raw_diff, 0u);
  EXPECT_LE(static_cast<double>(filtered_diff), max_filtered_diff * static_cast<double>(common));
  ASSERT_GE(rec.pose_errors_.size(), 2u) << "no amcl_pose in the second loop";
  EXPECT_GT(rec.pose_errors_[1].first, 10u) << "the localizer published no pose in the second loop";
  EXPECT_LT(rec.pose_errors_[1].second, max_pose_error) << "the localizer did not track again after the reset";
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_time_jumps");
  return RUN_ALL_TESTS();
}
