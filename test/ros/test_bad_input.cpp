// rostest node: bad scans on /scan (empty, all NaN, zero increment, a changed beam count) make the nodelets warn and
// skip, never crash: both keep answering the good scans sent before, between and after them. Also calls ~reset.
//
// The good scan is a 360-beam scan of a 4 m x 6 m rectangular room from its centre (what the model was trained on).
// Every scan carries its own stamp, so each /place and /features message names the scan it answers.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <semantic_places/LaserFeatures.h>
#include <semantic_places/PlaceClassification.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace
{
/// A scan of an axis-aligned w x h rectangle from its centre: M beams over 360 degrees starting at -pi.
sensor_msgs::LaserScan roomScan(int beams, double w, double h)
{
  sensor_msgs::LaserScan s;
  s.header.frame_id = "laser";
  s.angle_min = static_cast<float>(-M_PI);
  s.angle_increment = static_cast<float>(2.0 * M_PI / beams);
  s.angle_max = s.angle_min + s.angle_increment * static_cast<float>(beams - 1);
  s.range_min = 0.05f;
  s.range_max = 20.0f;
  for (int i = 0; i < beams; ++i)
  {
    const double a = s.angle_min + i * s.angle_increment;
    const double c = std::abs(std::cos(a));
    const double sn = std::abs(std::sin(a));
    const double rx = c > 1e-12 ? (w / 2) / c : std::numeric_limits<double>::infinity();
    const double ry = sn > 1e-12 ? (h / 2) / sn : std::numeric_limits<double>::infinity();
    s.ranges.push_back(static_cast<float>(std::min(rx, ry)));
  }
  return s;
}

class BadInput : public ::testing::Test
{
protected:
  void SetUp() override
  {
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("/scan", 100);
    place_sub_ = nh_.subscribe("/place", 100, &BadInput::placeCb, this);
    // Subscribing to /features wakes the lazy LaserFeatures nodelet, so it gets the bad scans too.
    features_sub_ = nh_.subscribe("/features", 100, &BadInput::featuresCb, this);
  }

  void placeCb(const semantic_places::PlaceClassification::ConstPtr& msg)
  {
    places_[msg->header.stamp.toNSec()] = ros::Time::now();
    place_msgs_[msg->header.stamp.toNSec()] = msg;
    EXPECT_GE(msg->raw_label, 0);
    EXPECT_EQ(msg->probabilities.size(), msg->class_names.size());
  }
  void featuresCb(const semantic_places::LaserFeatures::ConstPtr& msg)
  {
    features_.insert(msg->header.stamp.toNSec());
    last_features_ = msg;
    for (float v : msg->values)
    {
      EXPECT_TRUE(std::isfinite(v));
    }
  }

  /// Publishes scan with the next stamp and returns that stamp in ns.
  uint64_t send(sensor_msgs::LaserScan scan)
  {
    scan.header.stamp = ros::Time(1000.0 + 0.1 * static_cast<double>(sent_++));
    scan_pub_.publish(scan);
    return scan.header.stamp.toNSec();
  }

  /// Sends good scans until both nodelets answer one (both subscriptions are up, the model is loaded).
  bool handshake(const sensor_msgs::LaserScan& good)
  {
    for (int i = 0; i < 300; ++i)
    {
      const uint64_t t = send(good);
      if (spinUntil([&] { return places_.count(t) > 0 && features_.count(t) > 0; }, 0.1))
      {
        return true;
      }
    }
    return false;
  }

  /// Spins until pred() holds or timeout wall seconds pass.
  bool spinUntil(const std::function<bool()>& pred, double timeout)
  {
    const ros::WallTime start = ros::WallTime::now();
    while (ros::ok() && (ros::WallTime::now() - start).toSec() < timeout)
    {
      ros::spinOnce();
      if (pred())
      {
        return true;
      }
      ros::WallDuration(0.01).sleep();
    }
    return pred();
  }

  ros::NodeHandle nh_;
  ros::Publisher scan_pub_;
  ros::Subscriber place_sub_;
  ros::Subscriber features_sub_;
  std::map<uint64_t, ros::Time> places_;  ///< stamp -> receive time (wall: this test runs without /use_sim_time)
  std::set<uint64_t> features_;
  std::map<uint64_t, semantic_places::PlaceClassification::ConstPtr> place_msgs_;
  semantic_places::LaserFeatures::ConstPtr last_features_;
  int sent_ = 0;
};

TEST_F(BadInput, NodeletsSkipBadScansAndKeepAnsweringGoodOnes)
{
  const sensor_msgs::LaserScan good = roomScan(360, 4.0, 6.0);
  ASSERT_TRUE(handshake(good)) << "no /place and /features answer to a good scan within 30 s";

  sensor_msgs::LaserScan empty = good;
  empty.ranges.clear();
  sensor_msgs::LaserScan all_nan = good;
  all_nan.ranges.assign(good.ranges.size(), std::numeric_limits<float>::quiet_NaN());
  sensor_msgs::LaserScan zero_increment = good;
  zero_increment.angle_increment = 0.0f;
  const sensor_msgs::LaserScan more_beams = roomScan(720, 4.0, 6.0);  // same field of view, twice the beams
  const sensor_msgs::LaserScan fewer_beams = roomScan(90, 4.0, 6.0);

  std::vector<uint64_t> good_stamps;
  std::vector<uint64_t> bad_stamps;
  for (int round = 0; round < 3; ++round)
  {
    good_stamps.push_back(send(good));
    bad_stamps.push_back(send(empty));
    bad_stamps.push_back(send(all_nan));
    bad_stamps.push_back(send(zero_increment));
    send(more_beams);  // a changed beam count is usable: answered or not, it must not stop the nodelets
    send(fewer_beams);
    ros::WallDuration(0.05).sleep();
  }
  good_stamps.push_back(send(good));

  const auto all_answered = [&]
  {
    for (uint64_t t : good_stamps)
    {
      if (places_.count(t) == 0 || features_.count(t) == 0)
      {
        return false;
      }
    }
    return true;
  };
  EXPECT_TRUE(spinUntil(all_answered, 10.0)) << "a good scan after bad ones got no /place or /features answer";

  // ~reset (std_srvs/Empty) answers, and the classifier keeps working after it.
  ASSERT_TRUE(ros::service::waitForService("/place_classifier/reset", ros::Duration(10.0)));
  std_srvs::Empty reset;
  EXPECT_TRUE(ros::service::call("/place_classifier/reset", reset));
  const uint64_t after_reset = send(good);
  EXPECT_TRUE(spinUntil([&] { return places_.count(after_reset) > 0; }, 10.0)) << "no /place after ~reset";
  for (uint64_t t : bad_stamps)
  {
    EXPECT_EQ(places_.count(t), 0u) << "a /place answer to an unusable scan (stamp " << t << " ns)";
    EXPECT_EQ(features_.count(t), 0u) << "a /features answer to an unusable scan (stamp " << t << " ns)";
  }
  // The LaserFeatures diagnostics count the skipped scans (3 rounds of 3 unusable scans) and warn about them.
  long skipped_since_start = -1;
  bool warned = false;
  ros::Subscriber diag_sub = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100,
      [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg)
      {
        for (const auto& status : msg->status)
        {
          if (status.name.find("laser features") == std::string::npos)
          {
            continue;
          }
          warned = warned || status.level == diagnostic_msgs::DiagnosticStatus::WARN;
          for (const auto& kv : status.values)
          {
            if (kv.key == "scans skipped since start")
            {
              skipped_since_start = std::max(skipped_since_start, std::stol(kv.value));
            }
          }
        }
      });
  EXPECT_TRUE(spinUntil([&] { return skipped_since_start >= 9 && warned; }, 5.0))
      << "LaserFeatures diagnostics: skipped " << skipped_since_start << ", warned " << warned;
}

// The LaserFeatures nodelet -> place_classifier_node (use_scan false) path gives the labels and probabilities of the
// direct scan path, and a features message of another feature set is refused.
TEST_F(BadInput, FeaturesPathMatchesScanPathAndRefusesOtherSets)
{
  std::map<uint64_t, semantic_places::PlaceClassification::ConstPtr> from_features;
  ros::Subscriber sub =
      nh_.subscribe<semantic_places::PlaceClassification>("/place_from_features", 100,
                                                          [&](const semantic_places::PlaceClassification::ConstPtr& msg)
                                                          { from_features[msg->header.stamp.toNSec()] = msg; });
  ros::Publisher features_pub = nh_.advertise<semantic_places::LaserFeatures>("/features", 10);
  const std::vector<sensor_msgs::LaserScan> scans = {roomScan(360, 4.0, 6.0), roomScan(360, 2.0, 30.0),
                                                     roomScan(360, 1.0, 3.0)};
  bool connected = false;
  for (int i = 0; i < 300 && !connected; ++i)
  {
    const uint64_t t = send(scans[0]);
    connected = spinUntil([&] { return place_msgs_.count(t) > 0 && from_features.count(t) > 0; }, 0.1);
  }
  ASSERT_TRUE(connected) << "no /place and /place_from_features answer to a good scan within 30 s";

  std::vector<uint64_t> stamps;
  for (const auto& scan : scans)
  {
    stamps.push_back(send(scan));
  }
  ASSERT_TRUE(spinUntil(
      [&]
      {
        for (uint64_t t : stamps)
        {
          if (place_msgs_.count(t) == 0 || from_features.count(t) == 0)
          {
            return false;
          }
        }
        return true;
      },
      10.0));
  for (uint64_t t : stamps)
  {
    const auto& direct = *place_msgs_[t];
    const auto& via = *from_features[t];
    EXPECT_EQ(direct.raw_label, via.raw_label);
    EXPECT_EQ(direct.class_names, via.class_names);
    ASSERT_EQ(direct.probabilities.size(), via.probabilities.size());
    for (std::size_t k = 0; k < direct.probabilities.size(); ++k)
    {
      EXPECT_FLOAT_EQ(direct.probabilities[k], via.probabilities[k]);
    }
  }

  // On this test's own /features link (in order): copies of a good message until one is answered (the node has
  // connected), then a message of another set, then a good one.
  ASSERT_TRUE(last_features_);
  semantic_places::LaserFeatures same = *last_features_;
  bool linked = false;
  for (int i = 0; i < 100 && !linked; ++i)
  {
    same.header.stamp = ros::Time(5000.0 + 0.1 * i);
    features_pub.publish(same);
    linked = spinUntil([&] { return from_features.count(same.header.stamp.toNSec()) > 0; }, 0.1);
  }
  ASSERT_TRUE(linked) << "place_from_features never answered this test's /features messages";
  semantic_places::LaserFeatures other = *last_features_;
  other.header.stamp = ros::Time(6000.0);
  other.feature_set_id = "another_set/v0/00000000";
  features_pub.publish(other);
  same.header.stamp = ros::Time(6000.1);
  features_pub.publish(same);
  EXPECT_TRUE(spinUntil([&] { return from_features.count(same.header.stamp.toNSec()) > 0; }, 10.0))
      << "a good features message after a refused one got no answer";
  EXPECT_EQ(from_features.count(other.header.stamp.toNSec()), 0u) << "features of another set were classified";
}

// Scan -> place latency through the manager (publish here, classify there, receive here: two loopback hops), with
// /features subscribed too, at 40 Hz for 5 s. Every scan must be answered (the queues of 10 never overflow); the
// latency figures are printed and recorded, not asserted (the test machine is shared).
TEST_F(BadInput, AnswersEveryScanAt40Hz)
{
  const sensor_msgs::LaserScan good = roomScan(360, 4.0, 6.0);
  std::vector<diagnostic_msgs::DiagnosticStatus> processing;  // the classifier's processing-time reports
  ros::Subscriber diag_sub = nh_.subscribe<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics", 100,
      [&](const diagnostic_msgs::DiagnosticArray::ConstPtr& msg)
      {
        for (const auto& status : msg->status)
        {
          if (status.name.find("place_classifier") != std::string::npos &&
              status.name.find("processing") != std::string::npos)
          {
            processing.push_back(status);
          }
        }
      });
  ASSERT_TRUE(handshake(good)) << "no /place and /features answer to a good scan within 30 s";
  std::map<uint64_t, ros::Time> sent;
  const ros::WallTime start = ros::WallTime::now();
  for (int i = 0; i < 200; ++i)
  {
    sensor_msgs::LaserScan scan = good;
    scan.header.stamp = ros::Time::now();
    scan_pub_.publish(scan);
    sent[scan.header.stamp.toNSec()] = scan.header.stamp;
    // Spin in 0.2 ms steps until the next 25 ms slot, so a reply is timed when it arrives, not at the next slot.
    const ros::WallTime next = start + ros::WallDuration(0.025 * (i + 1));
    while (ros::WallTime::now() < next)
    {
      ros::spinOnce();
      ros::WallDuration(0.0002).sleep();
    }
  }
  const auto all_answered = [&]
  {
    for (const auto& kv : sent)
    {
      if (places_.count(kv.first) == 0)
      {
        return false;
      }
    }
    return true;
  };
  EXPECT_TRUE(spinUntil(all_answered, 10.0));
  std::vector<double> latency_ms;
  for (const auto& kv : sent)
  {
    const auto it = places_.find(kv.first);
    if (it != places_.end())
    {
      latency_ms.push_back((it->second - kv.second).toSec() * 1000.0);
    }
  }
  ASSERT_FALSE(latency_ms.empty());
  std::sort(latency_ms.begin(), latency_ms.end());
  const double median = latency_ms[latency_ms.size() / 2];
  const double p95 = latency_ms[latency_ms.size() * 95 / 100];
  std::printf("scan -> place latency at 40 Hz over %zu scans: median %.2f ms, p95 %.2f ms, max %.2f ms\n",
              latency_ms.size(), median, p95, latency_ms.back());
  RecordProperty("latency_median_ms", std::to_string(median));
  RecordProperty("latency_p95_ms", std::to_string(p95));
  RecordProperty("latency_max_ms", std::to_string(latency_ms.back()));

  // The diagnostics report the processing time of these scans (one report per second at least).
  ASSERT_TRUE(spinUntil([&] { return !processing.empty(); }, 5.0)) << "no processing diagnostics on /diagnostics";
  bool counted = false;
  for (const auto& status : processing)
  {
    for (const auto& kv : status.values)
    {
      counted = counted || (kv.key == "inputs since last report" && kv.value != "0");
    }
  }
  EXPECT_TRUE(counted) << "the processing diagnostics never counted an input";
}

}  // namespace

// dynamic_reconfigure of the classifier's HMM knobs: values within range are taken, out-of-range ones clamped to
// cfg/PlaceClassifier.cfg, and the classifier keeps answering scans.
TEST_F(BadInput, ReconfigureTakesAndClampsTheHmmKnobs)
{
  const sensor_msgs::LaserScan good = roomScan(360, 4.0, 6.0);
  ASSERT_TRUE(handshake(good)) << "no /place and /features answer to a good scan within 30 s";
  ASSERT_TRUE(ros::service::waitForService("/place_classifier/set_parameters", ros::Duration(10.0)));
  const auto set = [](const std::string& name, double value, double* echoed)
  {
    dynamic_reconfigure::Reconfigure srv;
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
    if (!ros::service::call("/place_classifier/set_parameters", srv))
    {
      return false;
    }
    for (const auto& d : srv.response.config.doubles)
    {
      if (d.name == name)
      {
        *echoed = d.value;
        return true;
      }
    }
    return false;
  };
  double echoed = 0.0;
  ASSERT_TRUE(set("move_step", 0.5, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.5);
  ASSERT_TRUE(set("move_step", 100.0, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 10.0);  // clamped to the .cfg maximum
  ASSERT_TRUE(set("move_threshold", -5.0, &echoed));
  EXPECT_DOUBLE_EQ(echoed, -1.0);  // clamped to the minimum: the model's value
  const uint64_t t = send(good);
  EXPECT_TRUE(spinUntil([&] { return places_.count(t) > 0; }, 10.0)) << "no /place after reconfiguring";
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_bad_input");
  return RUN_ALL_TESTS();
}
