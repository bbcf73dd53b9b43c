// The DoorDetector nodelet (launch/door_detection.launch) on a simulated Kinect run generated at build time by the
// package's own tools (generate_world --seed 44, simulate_run --kinect --closed-leaf-centred, 30 s): the test plays
// the bag itself, cloud by cloud, so that it can check the lazy subscription and compare every online result with
// the offline detector on the same cloud.
#include <dynamic_reconfigure/Reconfigure.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <semantic_places/DoorDetections.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "semantic_places/core/door_detector.h"
#include "semantic_places/ros/door_conversions.h"

namespace
{
const std::vector<std::string> NODELET_KEYS = {"map_frame", "use_depth_image", "min_rate",       "max_rate",
                                               "max_delay", "tf_timeout",      "marker_lifetime"};

struct Received
{
  std::mutex mutex;
  std::map<double, semantic_places::DoorDetections> doors;  ///< by stamp
  std::size_t marker_arrays = 0;
  std::size_t markers_deleteall = 0;
  std::size_t door_markers = 0;
};

bool waitFor(const std::function<bool()>& done, double seconds)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(seconds);
  while (ros::WallTime::now() < end)
  {
    if (done())
    {
      return true;
    }
    ros::WallDuration(0.01).sleep();
  }
  return done();
}

}  // namespace

TEST(DoorDetectorNodelet, DetectsOnlineWhatTheCoreDetectsOfflineInTheOdomFrame)
{
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const std::string bag_path = DOOR_TEST_BAG;  // generated at build time (CMakeLists.txt)
  std::string config_path;
  ASSERT_TRUE(pnh.getParam("config", config_path));
  semantic_places::DoorDetectorConfig config;
  std::string error;
  ASSERT_TRUE(semantic_places::loadDoorDetectorConfig(config_path, NODELET_KEYS, &config, &error)) << error;
  const semantic_places::DoorDetector detector(config);

  ros::Publisher cloud_pub = nh.advertise<sensor_msgs::PointCloud2>("/camera/depth/points", 5);
  ros::Publisher tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  ros::Publisher tf_static_pub = nh.advertise<tf2_msgs::TFMessage>("/tf_static", 1, true);
  // Lazy: without a subscriber to its outputs the nodelet does not subscribe to the clouds.
  ASSERT_TRUE(waitFor(
      [&]()
      {
        ros::master::V_TopicInfo topics;
        ros::master::getTopics(topics);
        for (const auto& t : topics)
        {
          if (t.name == "/doors")
          {
            return true;
          }
        }
        return false;
      },
      20.0))
      << "/doors is not advertised";
  ros::WallDuration(0.5).sleep();
  EXPECT_EQ(cloud_pub.getNumSubscribers(), 0u) << "subscribed to the clouds before anyone wanted doors";

  Received rx;
  ros::Subscriber doors_sub =
      nh.subscribe<semantic_places::DoorDetections>("/doors", 100,
                                                    [&rx](const semantic_places::DoorDetections::ConstPtr& m)
                                                    {
                                                      std::lock_guard<std::mutex> lock(rx.mutex);
                                                      rx.doors[m->header.stamp.toSec()] = *m;
                                                    });
  ros::Subscriber markers_sub = nh.subscribe<visualization_msgs::MarkerArray>(
      "/door_markers", 100,
      [&rx](const visualization_msgs::MarkerArray::ConstPtr& m)
      {
        std::lock_guard<std::mutex> lock(rx.mutex);
        ++rx.marker_arrays;
        for (const auto& mk : m->markers)
        {
          rx.markers_deleteall += mk.action == visualization_msgs::Marker::DELETEALL ? 1 : 0;
          rx.door_markers += mk.type == visualization_msgs::Marker::LINE_STRIP ? 1 : 0;
        }
      });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  ASSERT_TRUE(waitFor([&]() { return cloud_pub.getNumSubscribers() > 0; }, 10.0)) << "never subscribed to points";

  rosbag::Bag bag;
  ASSERT_NO_THROW(bag.open(bag_path, rosbag::bagmode::Read)) << bag_path;
  std::map<double, std::vector<semantic_places::DetectedDoor>> offline;
  std::size_t clouds = 0;
  for (const rosbag::MessageInstance& m :
       rosbag::View(bag, rosbag::TopicQuery(std::vector<std::string>{"/tf_static", "/tf", "/camera/depth/points"})))
  {
    if (m.getTopic() == "/tf_static")
    {
      tf_static_pub.publish(m.instantiate<tf2_msgs::TFMessage>());
    }
    else if (m.getTopic() == "/tf")
    {
      tf_pub.publish(m.instantiate<tf2_msgs::TFMessage>());
    }
    else
    {
      const sensor_msgs::PointCloud2::ConstPtr cloud = m.instantiate<sensor_msgs::PointCloud2>();
      ASSERT_TRUE(cloud);
      semantic_places::CloudView view;
      ASSERT_TRUE(semantic_places::cloudViewOf(*cloud, &view, &error)) << error;
      const double stamp = cloud->header.stamp.toSec();
      offline[stamp] = detector.detect(view);
      ros::WallDuration(0.02).sleep();  // the odometry tf of this stamp reaches the nodelet first
      cloud_pub.publish(cloud);
      ++clouds;
      EXPECT_TRUE(waitFor(
          [&]()
          {
            std::lock_guard<std::mutex> lock(rx.mutex);
            return rx.doors.count(stamp) > 0;
          },
          5.0))
          << "no doors message for the cloud at " << stamp;
    }
  }
  ASSERT_EQ(clouds, 60u);
  EXPECT_TRUE(waitFor(
      [&]()
      {
        std::lock_guard<std::mutex> lock(rx.mutex);
        return rx.marker_arrays >= clouds;
      },
      5.0));
  std::unique_lock<std::mutex> lock(rx.mutex);
  ASSERT_EQ(rx.doors.size(), clouds);
  std::size_t doors_total = 0, in_odom = 0;
  for (const auto& [stamp, msg] : rx.doors)
  {
    const std::vector<semantic_places::DetectedDoor>& expected = offline.at(stamp);
    in_odom += msg.header.frame_id == "odom" ? 1 : 0;
    ASSERT_EQ(msg.doors.size(), expected.size()) << "at " << stamp;
    for (std::size_t i = 0; i < expected.size(); ++i)
    {
      EXPECT_EQ(msg.doors[i].state, static_cast<std::uint8_t>(expected[i].state)) << "at " << stamp;
      EXPECT_NEAR(msg.doors[i].width, expected[i].width, 1e-5) << "at " << stamp;
      EXPECT_NEAR(msg.doors[i].confidence, expected[i].confidence, 1e-5) << "at " << stamp;
      if (msg.header.frame_id == "odom")
      {
        // Doors stand on the floor: the odom frame's z = 0 plane (REP 105), x axis horizontal.
        EXPECT_NEAR(msg.doors[i].pose.position.z, 0.0, 0.02) << "at " << stamp;
        EXPECT_NEAR(msg.doors[i].left_edge.z, 0.0, 0.02) << "at " << stamp;
        const auto& q = msg.doors[i].pose.orientation;
        EXPECT_NEAR(q.x * q.x + q.y * q.y, 0.0, 1e-6) << "a rotation about z only, at " << stamp;
      }
    }
    doors_total += msg.doors.size();
  }
  EXPECT_GE(doors_total, 5u) << "the run passes doors: the nodelet should see some";
  EXPECT_GE(in_odom, clouds - 2) << "tf odom <- camera_depth_optical_frame was there for (almost) every cloud";
  EXPECT_EQ(rx.markers_deleteall, rx.marker_arrays);
  EXPECT_EQ(rx.door_markers, doors_total);
  lock.unlock();
  // Nobody listening any more: the nodelet drops its cloud subscription.
  doors_sub.shutdown();
  markers_sub.shutdown();
  EXPECT_TRUE(waitFor([&]() { return cloud_pub.getNumSubscribers() == 0; }, 10.0));
}

/// Sets double parameters of the door detector through dynamic_reconfigure; the echoed value of `echo_name`.
bool reconfigure(const std::map<std::string, double>& values, const std::string& echo_name, double* echoed)
{
  dynamic_reconfigure::Reconfigure srv;
  for (const auto& [name, value] : values)
  {
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
  }
  if (!ros::service::call("/door_detector/set_parameters", srv))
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

// dynamic_reconfigure of the door widths and thresholds (cfg/DoorDetectorReconfigure.cfg): the server starts with
// config/door_detector.yaml's values, takes values within range, clamps others silently, and refuses (keeps the
// previous settings) a min_width that is not below max_width.
TEST(DoorDetectorNodelet, ReconfigureTakesClampsAndCrossChecksTheWidths)
{
  ros::NodeHandle nh;  // (re)starts the node: the previous test's last NodeHandle shut it down
  ASSERT_TRUE(ros::service::waitForService("/door_detector/set_parameters", ros::Duration(10.0)));
  double echoed = 0.0;
  ASSERT_TRUE(reconfigure({}, "min_width", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.7);  // config/door_detector.yaml
  ASSERT_TRUE(reconfigure({}, "max_front_fraction", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.15);
  ASSERT_TRUE(reconfigure({{"min_width", 0.8}}, "min_width", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.8);
  ASSERT_TRUE(reconfigure({{"max_width", 10.0}}, "max_width", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 3.0);  // clamped to the .cfg maximum
  ASSERT_TRUE(reconfigure({{"min_confidence", -1.0}}, "min_confidence", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.0);  // clamped to the minimum
  // min_width 1.0 > max_width 0.9: refused, both stay.
  ASSERT_TRUE(reconfigure({{"min_width", 1.0}, {"max_width", 0.9}}, "max_width", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 3.0);
  ASSERT_TRUE(reconfigure({}, "min_width", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.8);
  // Back to the YAML values.
  ASSERT_TRUE(reconfigure({{"min_width", 0.7}, {"max_width", 1.2}, {"min_confidence", 0.5}}, "max_width", &echoed));
  EXPECT_DOUBLE_EQ(echoed, 1.2);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_door_detector");
  return RUN_ALL_TESTS();
}
