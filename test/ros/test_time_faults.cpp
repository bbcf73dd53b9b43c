// rostest node for issue 10, item 1 with wall time (no /use_sim_time): the node plays the first 14 s of
// test/data/sim_run.bag itself at 1x (/scan, /tf, /tf_static; stamps = wall time of publishing) through
// PlaceClassifier and SemanticLocalization, and injects the faults:
//  (b) one scan and one place message stamped 1 h in the future: skipped and counted ("future stamps skipped
//      (total)"), no reset, no /place with that stamp;
//  (c) no odom -> base_link for 1.5 s (bag 6-7.5 s; less than the 2 s of scans the localizer's tf MessageFilter
//      keeps waiting) while scans go on: the classifier keeps publishing (one MOVE per
//      update, counted in "updates without odom tf (total)"), the localizer skips the scans (counted in "scans
//      dropped without tf (total)") and both recover without a restart: amcl_pose tracks the ground truth again;
//  (d) the same 14 s played again with the same stamps (time jumps back 14 s while the wall clock goes on, as a bag
//      looped without --clock): both reset once, the localizer clears its stale tf (static transforms kept) and
//      tracks again.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <semantic_places/PlaceClassification.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace
{
struct Watched
{
  std::string node, task, key;
  double value = -1.0;
};

class Observer
{
public:
  std::vector<Watched> watched_;
  std::vector<semantic_places::PlaceClassification::ConstPtr> places_;
  std::vector<geometry_msgs::PoseWithCovarianceStamped::ConstPtr> poses_;

  void diagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& msg)
  {
    for (const auto& status : msg->status)
    {
      for (Watched& w : watched_)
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
  void place(const semantic_places::PlaceClassification::ConstPtr& msg)
  {
    places_.push_back(msg);
  }
  void pose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
  {
    poses_.push_back(msg);
  }
  double get(const std::string& node, const std::string& key) const
  {
    for (const Watched& w : watched_)
    {
      if (w.node == node && w.key == key)
      {
        return w.value;
      }
    }
    return -1.0;
  }
};

void spinFor(double seconds)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::ok() && ros::WallTime::now() < end)
  {
    ros::spinOnce();
    ros::WallDuration(0.005).sleep();
  }
}

TEST(TimeFaults, FutureStampsTfGapsAndLoopedStampsAreHandledWithoutRestart)
{
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string bag_path;
  ASSERT_TRUE(pnh.getParam("bag", bag_path)) << "~bag is required";
  const double rate = 1.0, play_s = 24.0, gap_from = 6.0, gap_to = 7.5, future_at = 3.0;

  struct Item
  {
    double t;  // bag time - bag start, s
    sensor_msgs::LaserScan::ConstPtr scan;
    tf2_msgs::TFMessage::ConstPtr tf;
  };
  std::vector<Item> items;
  tf2_msgs::TFMessage::ConstPtr tf_static;
  std::map<double, geometry_msgs::PoseStamped::ConstPtr> truth;  // bag time offset -> ground-truth pose
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    rosbag::View view(bag);
    const double t0 = view.getBeginTime().toSec();
    for (const rosbag::MessageInstance& m : view)
    {
      const double t = m.getTime().toSec() - t0;
      if (m.getTopic() == "/tf_static")
      {
        tf_static = m.instantiate<tf2_msgs::TFMessage>();
      }
      if (t >= play_s)
      {
        continue;
      }
      if (m.getTopic() == "/scan")
      {
        items.push_back({t, m.instantiate<sensor_msgs::LaserScan>(), nullptr});
      }
      else if (m.getTopic() == "/tf")
      {
        items.push_back({t, nullptr, m.instantiate<tf2_msgs::TFMessage>()});
      }
      else if (m.getTopic() == "/ground_truth/pose")
      {
        const auto p = m.instantiate<geometry_msgs::PoseStamped>();
        truth[p->header.stamp.toSec() - t0] = p;
      }
    }
  }
  ASSERT_TRUE(tf_static != nullptr);
  ASSERT_GT(items.size(), 300u);

  Observer obs;
  obs.watched_ = {{"place_classifier", "processing", "time jumps back (total)"},
                  {"place_classifier", "processing", "future stamps skipped (total)"},
                  {"place_classifier", "processing", "updates without odom tf (total)"},
                  {"semantic_localization", "localization", "time jumps back (total)"},
                  {"semantic_localization", "localization", "future stamps skipped (total)"},
                  {"semantic_localization", "localization", "scans dropped without tf (total)"}};
  ros::Subscriber diag_sub = nh.subscribe("/diagnostics", 100, &Observer::diagnostics, &obs);
  ros::Subscriber place_sub = nh.subscribe("/place", 1000, &Observer::place, &obs);
  ros::Subscriber pose_sub = nh.subscribe("/amcl_pose", 1000, &Observer::pose, &obs);
  ros::Publisher scan_pub = nh.advertise<sensor_msgs::LaserScan>("/scan", 50);
  ros::Publisher tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  ros::Publisher static_pub = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  ros::Publisher place_pub = nh.advertise<semantic_places::PlaceClassification>("/place", 10);
  static_pub.publish(*tf_static);

  // The manager subscribed to /scan and /tf (one connection per process, whatever the number of nodelets) and the
  // localizer has its map (latched amcl_pose).
  const ros::WallTime ready_by = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::ok() && (scan_pub.getNumSubscribers() < 1 || obs.poses_.empty() || tf_pub.getNumSubscribers() < 1) &&
         ros::WallTime::now() < ready_by)
  {
    spinFor(0.1);
  }
  ASSERT_GE(scan_pub.getNumSubscribers(), 1u);
  ASSERT_FALSE(obs.poses_.empty()) << "the localizer never published amcl_pose";
  spinFor(1.0);

  const ros::Time start = ros::Time::now();
  auto stampOf = [&](double t) { return start + ros::Duration(t / rate); };
  const ros::Time future_stamp = start + ros::Duration(3600.0);
  std::size_t places_before_gap = 0, places_in_gap = 0;  // places while tf is withheld
  for (int pass = 0; pass < 2; ++pass)
  {
    const ros::WallTime pass_start = ros::WallTime::now();
    bool injected = false;
    for (const Item& it : items)
    {
      while (ros::ok() && (ros::WallTime::now() - pass_start).toSec() < it.t / rate)
      {
        ros::spinOnce();
        ros::WallDuration(0.002).sleep();
      }
      const bool in_gap = pass == 0 && it.t >= gap_from && it.t < gap_to;
      if (it.scan)
      {
        sensor_msgs::LaserScan s = *it.scan;
        s.header.stamp = stampOf(it.t);
        scan_pub.publish(s);
        if (pass == 0 && !injected && it.t >= future_at)
        {
          injected = true;
          s.header.stamp = future_stamp;  // (b)
          scan_pub.publish(s);
          semantic_places::PlaceClassification p;
          p.header = s.header;
          place_pub.publish(p);
        }
      }
      else if (!in_gap)
      {
        tf2_msgs::TFMessage m = *it.tf;
        for (auto& t : m.transforms)
        {
          t.header.stamp = stampOf(it.t);
        }
        tf_pub.publish(m);
      }
      if (pass == 0 && it.t < gap_from)
      {
        places_before_gap = obs.places_.size();
      }
      if (in_gap)
      {
        places_in_gap = obs.places_.size() - places_before_gap;
      }
    }
    spinFor(3.0);  // the last places and poses, a diagnostics report
    if (pass == 0)
    {
      // (b) and (c), before the second pass.
      EXPECT_GE(obs.get("place_classifier", "future stamps skipped (total)"), 1.0);
      EXPECT_GE(obs.get("semantic_localization", "future stamps skipped (total)"), 2.0) << "scan and place";
      EXPECT_EQ(obs.get("place_classifier", "time jumps back (total)"), 0.0) << "a future stamp must not reset";
      EXPECT_EQ(obs.get("semantic_localization", "time jumps back (total)"), 0.0);
      for (const auto& p : obs.places_)
      {
        if (p->class_names.empty())
        {
          continue;  // the one injected above
        }
        EXPECT_NE(p->header.stamp, future_stamp) << "a place was published for the future scan";
      }
      EXPECT_GT(places_in_gap, 10u) << "the classifier stopped during the tf gap";
      EXPECT_GE(obs.get("place_classifier", "updates without odom tf (total)"), 5.0) << "older than ~tf_max_age";
      // The localizer's tf MessageFilter keeps the scans (up to 20) until their tf comes: none dropped, all used.
      EXPECT_EQ(obs.get("semantic_localization", "scans dropped without tf (total)"), 0.0);
    }
  }
  // (d) and the recovery: poses after the gap of pass 1 and at the end of pass 2 near the ground truth.
  EXPECT_EQ(obs.get("place_classifier", "time jumps back (total)"), 1.0);
  EXPECT_EQ(obs.get("semantic_localization", "time jumps back (total)"), 1.0);
  std::printf("[time_faults] %zu amcl_pose, %zu place messages\n", obs.poses_.size(), obs.places_.size());
  std::size_t after_gap = 0, pass2 = 0;
  double max_error_after_gap = 0.0, max_error_pass2 = 0.0;
  bool in_pass2 = false;
  double last = 0.0;
  for (const auto& p : obs.poses_)
  {
    const double s = p->header.stamp.toSec();
    if (s < start.toSec())
    {
      continue;
    }
    in_pass2 = in_pass2 || s < last - 1.0;
    last = s;
    const double t = (s - start.toSec()) * rate;
    const auto tr = truth.lower_bound(t - 1e-3);
    if (tr == truth.end() || std::abs(tr->first - t) > 0.06)
    {
      continue;
    }
    const double e = std::hypot(p->pose.pose.position.x - tr->second->pose.position.x,
                                p->pose.pose.position.y - tr->second->pose.position.y);
    if (!in_pass2 && t > gap_to + 1.0)
    {
      ++after_gap;
      max_error_after_gap = std::max(max_error_after_gap, e);
    }
    if (in_pass2 && t > 8.0)
    {
      ++pass2;
      max_error_pass2 = std::max(max_error_pass2, e);
    }
  }
  std::printf(
      "[time_faults] places in the 1.5 s tf gap %zu; amcl_pose after the gap %zu (max error %.3f m), in pass 2 "
      "after 8 s %zu (max error %.3f m)\n",
      places_in_gap, after_gap, max_error_after_gap, pass2, max_error_pass2);
  EXPECT_GT(after_gap, 3u) << "no amcl_pose after the tf gap";
  EXPECT_LT(max_error_after_gap, 0.5);
  EXPECT_GT(pass2, 3u) << "no amcl_pose after the jump back";
  EXPECT_LT(max_error_pass2, 0.5);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_time_faults");
  return RUN_ALL_TESTS();
}
