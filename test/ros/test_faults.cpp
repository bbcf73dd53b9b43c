// rostest node for fault injection (issue 10, item 4) on the whole system (launch/semantic_places.launch, one
// manager) playing the shipped bag: test/rostest/faults_nodelets.test and test/rostest/faults_input.test.
//
// - UnloadAndReloadEveryNodelet: each of the six nodelets in turn is unloaded through the manager's unload_nodelet
//   service (what `rosrun nodelet nodelet unload` does) and loaded again with load_nodelet and the launch files'
//   remappings; the others keep publishing while it is gone, its own output resumes, the manager stays the same
//   process.
// - KilledNodeIsRespawnedAndResumes: kill -9 of the standalone place_classifier_node (respawn="true"): the manager's
//   classifier keeps publishing, the node comes back with a new pid and publishes again.
// - TfDropOutRecovers: the bag's /tf is played on /tf_bag and relayed to /tf by this node; the relay pauses for a
//   few seconds: the classifier keeps publishing, the localizer resumes after tf returns.
// - ScanFloodIsSurvivedAndLatencyRecovers / PlaceFloodIsSurvived: ~1.5 kHz of scans into the classifier and
//   localizer, of place messages into the fusion and localizer, for a few seconds: no crash, memory bounded, the
//   detectors keep their rates, latency scan -> place recovers afterwards.
//
// The door and object detectors get no input from the bag: this node publishes a small organized cloud (a wall 2 m
// ahead) and a small grey image at 5 Hz, so every nodelet has an output to watch. Which cases run is the parameter
// ~cases ("nodelets" or "input").
#include <execinfo.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <gtest/gtest.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <semantic_places/DoorDetections.h>
#include <semantic_places/GetPlace.h>
#include <semantic_places/LaserFeatures.h>
#include <semantic_places/ObjectDetections.h>
#include <semantic_places/PlaceClassification.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/LaserScan.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <sys/types.h>
#include <tf2_msgs/TFMessage.h>
#include <unistd.h>
#include <xmlrpcpp/XmlRpcClient.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace
{
const char* const MANAGER = "/semantic_places_manager";

/// Count and wall time of the last message of one topic.
struct Watch
{
  std::atomic<int> count{0};
  std::atomic<double> last{0.0};
  void tick()
  {
    ++count;
    last = ros::WallTime::now().toSec();
  }
};

/// Waits (wall time) until pred() or timeout; true when pred() became true.
bool waitFor(const std::function<bool()>& pred, double timeout)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::WallTime::now() < end)
  {
    if (pred())
    {
      return true;
    }
    ros::WallDuration(0.05).sleep();
  }
  return pred();
}

/// pid of a ROS node through the master (lookupNode) and the node's getPid XML-RPC call; -1 when not up.
int nodePid(const std::string& node)
{
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, false))
  {
    return -1;
  }
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port))
  {
    return -1;
  }
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue req, res;
  req[0] = ros::this_node::getName();
  if (!client.execute("getPid", req, res) || res.getType() != XmlRpc::XmlRpcValue::TypeArray || res.size() != 3 ||
      static_cast<int>(res[0]) != 1)
  {
    return -1;
  }
  return static_cast<int>(res[2]);
}

/// VmRSS of a process in KiB (0 when it is gone).
long rssKib(int pid)
{
  std::ifstream f("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(f, line))
  {
    if (line.rfind("VmRSS:", 0) == 0)
    {
      std::istringstream is(line.substr(6));
      long kib = 0;
      is >> kib;
      return kib;
    }
  }
  return 0;
}

/// One nodelet of launch/semantic_places.launch as the launch files load it.
struct NodeletSpec
{
  std::string name;
  std::string type;
  std::vector<std::pair<std::string, std::string>> remaps;  // resolved source -> target, as the loader sends them
  std::string output;                                       // topic that shows it works (empty: fusion's service)
};

std::vector<NodeletSpec> systemNodelets()
{
  return {
      {"/laser_features", "semantic_places/LaserFeatures", {{"/scan", "/scan"}}, "/features"},
      {"/place_classifier", "semantic_places/PlaceClassifier", {{"/scan", "/scan"}}, "/place"},
      {"/semantic_localization", "semantic_places/SemanticLocalization", {{"/scan", "/scan"}}, "/amcl_pose"},
      {"/door_detector",
       "semantic_places/DoorDetector",
       {{"/points", "/camera/depth/points"},
        {"/depth/image_raw", "/camera/depth/image_raw"},
        {"/doors", "/doors"},
        {"/door_markers", "/door_markers"}},
       "/doors"},
      {"/object_detector",
       "semantic_places/ObjectDetector",
       {{"/image", "/camera/image_raw"},
        {"/camera_info", "/camera/camera_info"},
        {"/depth", "/camera/depth_registered/image_raw"},
        {"/objects", "/objects"}},
       "/objects"},
      {"/semantic_fusion",
       "semantic_places/SemanticFusion",
       {{"/map", "/map"}, {"/objects", "/camera/objects"}, {"/doors", "/doors"}, {"/place", "/place"}},
       ""},
  };
}

class Faults : public ::testing::Test
{
protected:
  void SetUp() override
  {
    place_sub_ = nh_.subscribe("/place", 1000, &Faults::placeCb, this);
    standalone_sub_ = nh_.subscribe<semantic_places::PlaceClassification>(
        "/standalone/place", 100,
        [this](const semantic_places::PlaceClassification::ConstPtr&) { standalone_.tick(); });
    features_sub_ = nh_.subscribe<semantic_places::LaserFeatures>(
        "/features", 100, [this](const semantic_places::LaserFeatures::ConstPtr&) { features_.tick(); });
    pose_sub_ = nh_.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
        "/amcl_pose", 100, [this](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr&) { pose_.tick(); });
    doors_sub_ = nh_.subscribe<semantic_places::DoorDetections>(
        "/doors", 100, [this](const semantic_places::DoorDetections::ConstPtr&) { doors_.tick(); });
    objects_sub_ = nh_.subscribe<semantic_places::ObjectDetections>(
        "/objects", 100, [this](const semantic_places::ObjectDetections::ConstPtr&) { objects_.tick(); });
    scan_sub_ = nh_.subscribe("/scan", 1000, &Faults::scanCb, this);
    tf_bag_sub_ = nh_.subscribe("/tf_bag", 1000, &Faults::tfCb, this);
    tf_sub_ = nh_.subscribe("/tf", 1000, &Faults::mapToOdomCb, this);
    tf_pub_ = nh_.advertise<tf2_msgs::TFMessage>("/tf", 1000);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("/camera/depth/points", 2);
    image_pub_ = nh_.advertise<sensor_msgs::Image>("/camera/image_raw", 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("/camera/camera_info", 2);
    scan_pub_ = nh_.advertise<sensor_msgs::LaserScan>("/scan", 1000);
    place_pub_ = nh_.advertise<semantic_places::PlaceClassification>("/place", 1000);
    camera_timer_ = nh_.createWallTimer(ros::WallDuration(0.2), [this](const ros::WallTimerEvent&) { camera(); });
    ASSERT_TRUE(waitFor([] { return nodePid(MANAGER) > 0; }, 30.0)) << "manager not up";
    manager_pid_ = nodePid(MANAGER);
    // Everything answers before the faults.
    ASSERT_TRUE(waitFor([this] { return place_.count > 0 && features_.count > 0; }, 30.0)) << "no /place, /features";
    ASSERT_TRUE(waitFor([this] { return pose_.count > 0 && map_odom_.count > 0; }, 20.0))
        << "no /amcl_pose or map -> odom";
    ASSERT_TRUE(waitFor([this] { return doors_.count > 0 && objects_.count > 0; }, 20.0)) << "no /doors, /objects";
    ASSERT_TRUE(waitFor([this] { return fusionAnswers(); }, 20.0)) << "fusion get_place does not succeed";
  }

  void TearDown() override
  {
    EXPECT_EQ(nodePid(MANAGER), manager_pid_) << "the manager crashed or was restarted";
    EXPECT_GT(rssKib(manager_pid_), 0) << "the manager process is gone";
  }

  /// The AsyncSpinner outlives every test, so its threads may be inside one of our callbacks while the fixture is
  /// destroyed. Subscriber::shutdown() and WallTimer::stop() wait for a callback in flight, so they go first, before
  /// the publishers and the state those callbacks use. Without this, tfCb could publish on the unadvertised /tf
  /// (the SIGABRT of a boost::shared_ptr assertion in TopicManager::publish, seen in CI at the start of the test after
  /// TfDropOutRecovers) and scanCb could write into a destroyed map.
  ~Faults() override
  {
    camera_timer_.stop();
    for (ros::Subscriber* sub : {&place_sub_, &standalone_sub_, &features_sub_, &pose_sub_, &doors_sub_, &objects_sub_,
                                 &scan_sub_, &tf_bag_sub_, &tf_sub_})
    {
      sub->shutdown();
    }
  }

  void placeCb(const semantic_places::PlaceClassification::ConstPtr& msg)
  {
    place_.tick();
    std::lock_guard<std::mutex> lock(mutex_);
    last_place_ = msg;
    const auto it = scan_wall_.find(msg->header.stamp.toNSec());
    if (it != scan_wall_.end())
    {
      latencies_.emplace_back(it->second, ros::WallTime::now().toSec() - it->second);
    }
  }
  void scanCb(const sensor_msgs::LaserScan::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!flooding_)
    {
      scan_wall_[msg->header.stamp.toNSec()] = ros::WallTime::now().toSec();
      last_scan_ = msg;
    }
  }
  /// The localizer sends map -> odom on every scan it gets through its tf filter (amcl_pose only on filter steps).
  void mapToOdomCb(const tf2_msgs::TFMessage::ConstPtr& msg)
  {
    for (const auto& t : msg->transforms)
    {
      if (t.header.frame_id == "map" && t.child_frame_id == "odom")
      {
        map_odom_.tick();
      }
    }
  }
  void tfCb(const tf2_msgs::TFMessage::ConstPtr& msg)
  {
    if (!tf_paused_)
    {
      tf_pub_.publish(*msg);
    }
  }

  /// A 32 x 24 organized cloud of a wall 2 m ahead (optical frame) and a 160 x 120 grey bgr8 image, stamped now.
  void camera()
  {
    sensor_msgs::PointCloud2 cloud;
    cloud.header.stamp = ros::Time::now();
    cloud.header.frame_id = "camera_depth_optical_frame";
    sensor_msgs::PointCloud2Modifier mod(cloud);
    mod.setPointCloud2FieldsByString(1, "xyz");
    cloud.width = 32;
    cloud.height = 24;
    cloud.is_dense = true;
    mod.resize(32 * 24);
    cloud.width = 32;  // resize() makes the cloud unorganized
    cloud.height = 24;
    cloud.row_step = cloud.point_step * cloud.width;
    sensor_msgs::PointCloud2Iterator<float> x(cloud, "x"), y(cloud, "y"), z(cloud, "z");
    for (int r = 0; r < 24; ++r)
    {
      for (int c = 0; c < 32; ++c, ++x, ++y, ++z)
      {
        *x = static_cast<float>((c - 16) * 0.05);
        *y = static_cast<float>((r - 12) * 0.05);
        *z = 2.0f;
      }
    }
    cloud_pub_.publish(cloud);
    sensor_msgs::Image img;
    img.header.stamp = cloud.header.stamp;
    img.header.frame_id = "camera_optical_frame";
    img.width = 160;
    img.height = 120;
    img.encoding = "bgr8";
    img.step = 160 * 3;
    img.data.assign(img.step * img.height, 128);
    image_pub_.publish(img);
    sensor_msgs::CameraInfo info;
    info.header = img.header;
    info.width = img.width;
    info.height = img.height;
    info.K = {100.0, 0.0, 80.0, 0.0, 100.0, 60.0, 0.0, 0.0, 1.0};
    info_pub_.publish(info);
  }

  bool fusionAnswers()
  {
    // Only call a service the master lists (a cheap check; an earlier guess blamed these calls for the CI crashes of
    // this process, which ~Faults() now explains: both died at the end of a test).
    const std::string name = "/semantic_fusion/get_place";
    if (!ros::service::exists(name, false))
    {
      return false;
    }
    semantic_places::GetPlace srv;
    return ros::service::call(name, srv) && srv.response.success;
  }

  /// Counts of the watched outputs.
  std::map<std::string, int> counts() const
  {
    return {{"/place", place_.count},       {"/features", features_.count}, {"/amcl_pose", pose_.count},
            {"map->odom", map_odom_.count}, {"/doors", doors_.count},       {"/objects", objects_.count}};
  }

  // The state the callbacks touch is declared first, so that it is destroyed last.
  Watch place_, standalone_, features_, pose_, doors_, objects_, map_odom_;
  std::atomic<bool> tf_paused_{false};
  std::atomic<bool> flooding_{false};
  std::mutex mutex_;
  std::map<uint64_t, double> scan_wall_;              // bag scan stamp -> wall time we got it
  std::vector<std::pair<double, double>> latencies_;  // (wall time of the scan, scan -> place latency)
  sensor_msgs::LaserScan::ConstPtr last_scan_;
  semantic_places::PlaceClassification::ConstPtr last_place_;
  int manager_pid_ = -1;
  ros::NodeHandle nh_;
  ros::Publisher tf_pub_, cloud_pub_, image_pub_, info_pub_, scan_pub_, place_pub_;
  ros::WallTimer camera_timer_;
  ros::Subscriber place_sub_, standalone_sub_, features_sub_, pose_sub_, doors_sub_, objects_sub_, scan_sub_,
      tf_bag_sub_, tf_sub_;
};

TEST_F(Faults, UnloadAndReloadEveryNodelet)
{
  for (const NodeletSpec& spec : systemNodelets())
  {
    SCOPED_TRACE(spec.name);
    nodelet::NodeletUnload unload;
    unload.request.name = spec.name;
    ASSERT_TRUE(ros::service::call(std::string(MANAGER) + "/unload_nodelet", unload));
    ASSERT_TRUE(unload.response.success);
    // While it is gone, the others keep publishing (2 s; every watched output runs at >= 5 Hz on this bag, but
    // amcl_pose comes only with filter steps, about 1 Hz and none while the robot stands: not checked here).
    const std::map<std::string, int> before = counts();
    ros::WallDuration(2.0).sleep();
    const std::map<std::string, int> during = counts();
    for (const auto& kv : before)
    {
      const bool own = kv.first == spec.output || (spec.output == "/amcl_pose" && kv.first == "map->odom");
      if (!own && kv.first != "/amcl_pose")
      {
        EXPECT_GT(during.at(kv.first), kv.second) << kv.first << " stopped while " << spec.name << " was unloaded";
      }
    }
    if (spec.output.empty())
    {
      EXPECT_FALSE(fusionAnswers()) << "get_place answered with the fusion unloaded";
    }
    nodelet::NodeletLoad load;
    load.request.name = spec.name;
    load.request.type = spec.type;
    for (const auto& r : spec.remaps)
    {
      load.request.remap_source_args.push_back(r.first);
      load.request.remap_target_args.push_back(r.second);
    }
    ASSERT_TRUE(ros::service::call(std::string(MANAGER) + "/load_nodelet", load));
    ASSERT_TRUE(load.response.success);
    // Its output resumes.
    if (spec.output.empty())
    {
      EXPECT_TRUE(waitFor([this] { return fusionAnswers(); }, 15.0)) << "fusion does not answer after the reload";
    }
    else
    {
      const int at_load = counts().at(spec.output);
      EXPECT_TRUE(waitFor([&] { return counts().at(spec.output) > at_load + 2; }, 15.0))
          << spec.output << " did not resume after the reload";
    }
    EXPECT_EQ(nodePid(MANAGER), manager_pid_);
  }
}

TEST_F(Faults, KilledNodeIsRespawnedAndResumes)
{
  ASSERT_TRUE(waitFor([this] { return standalone_.count > 0; }, 20.0)) << "no /standalone/place";
  const int pid = nodePid("/standalone/place_classifier");
  ASSERT_GT(pid, 0);
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  const int place_before = place_.count;
  EXPECT_TRUE(waitFor(
      [&]
      {
        const int p = nodePid("/standalone/place_classifier");
        return p > 0 && p != pid;
      },
      20.0))
      << "/standalone/place_classifier was not respawned";
  const int at_respawn = standalone_.count;
  EXPECT_TRUE(waitFor([&] { return standalone_.count > at_respawn + 2; }, 15.0))
      << "the respawned node does not publish";
  EXPECT_GT(place_.count, place_before + 5) << "the manager's classifier stopped while the node was down";
}

TEST_F(Faults, TfDropOutRecovers)
{
  const int tf_before = map_odom_.count;
  EXPECT_TRUE(waitFor([&] { return map_odom_.count > tf_before + 5; }, 10.0));
  tf_paused_ = true;
  const int place_at_pause = place_.count;
  const int tf_at_pause = map_odom_.count;
  ros::WallDuration(4.0).sleep();
  const int tf_at_resume = map_odom_.count;
  EXPECT_GT(place_.count, place_at_pause + 10) << "the classifier stopped without tf";
  tf_paused_ = false;
  EXPECT_TRUE(waitFor([&] { return map_odom_.count > tf_at_resume + 10; }, 10.0))
      << "the localizer did not resume after tf returned";
  ROS_INFO("tf drop-out: %d map -> odom during the 4 s pause, %d in the 10 s after", tf_at_resume - tf_at_pause,
           map_odom_.count - tf_at_resume);
  EXPECT_GT(place_.count, place_at_pause + 20);
}

/// Publishes copies of msg (stamped now) on pub at ~rate Hz for seconds.
template <class M>
int flood(const ros::Publisher& pub, M msg, double rate, double seconds)
{
  int sent = 0;
  const ros::WallTime start = ros::WallTime::now();
  const ros::WallTime end = start + ros::WallDuration(seconds);
  while (ros::WallTime::now() < end)
  {
    msg.header.stamp = ros::Time::now();
    pub.publish(msg);
    ++sent;
    const ros::WallTime next = start + ros::WallDuration(sent / rate);
    const ros::WallDuration wait = next - ros::WallTime::now();
    if (wait > ros::WallDuration(0))
    {
      wait.sleep();
    }
  }
  return sent;
}

TEST_F(Faults, ScanFloodIsSurvivedAndLatencyRecovers)
{
  sensor_msgs::LaserScan scan;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSERT_TRUE(last_scan_ != nullptr);
    scan = *last_scan_;
  }
  const long rss_before = rssKib(manager_pid_);
  const std::map<std::string, int> before = counts();
  flooding_ = true;
  const int sent = flood(scan_pub_, scan, 1500.0, 3.0);
  flooding_ = false;
  const std::map<std::string, int> after = counts();
  const long rss_after = rssKib(manager_pid_);
  ROS_INFO("scan flood: %d scans in 3 s; manager RSS %ld -> %ld KiB; /doors %d, /objects %d in the flood", sent,
           rss_before, rss_after, after.at("/doors") - before.at("/doors"),
           after.at("/objects") - before.at("/objects"));
  EXPECT_GT(sent, 1500);
  // Memory bounded: queues of 10 scans (~3 kB each) and no per-message growth.
  EXPECT_LT(rss_after, rss_before + 50 * 1024);
  // The camera nodelets keep their rate (5 Hz of input: 15 in 3 s; allow the shared CPU a third of it).
  EXPECT_GE(after.at("/doors") - before.at("/doors"), 5);
  EXPECT_GE(after.at("/objects") - before.at("/objects"), 5);
  // Latency recovers: bag scans received 2-5 s after the flood get their /place within 0.25 s (median).
  const double t_end = ros::WallTime::now().toSec();
  ros::WallDuration(5.0).sleep();
  std::vector<double> late;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& l : latencies_)
    {
      if (l.first > t_end + 2.0)
      {
        late.push_back(l.second);
      }
    }
  }
  ASSERT_GE(late.size(), 10u) << "too few bag scans answered after the flood";
  std::nth_element(late.begin(), late.begin() + static_cast<long>(late.size() / 2), late.end());
  const double median = late[late.size() / 2];
  ROS_INFO("scan -> place latency after the flood: median %.3f s over %zu scans", median, late.size());
  EXPECT_LT(median, 0.25);
  EXPECT_TRUE(waitFor([&] { return map_odom_.count > after.at("map->odom") + 10; }, 10.0))
      << "localizer silent after it";
}

TEST_F(Faults, PlaceFloodIsSurvived)
{
  semantic_places::PlaceClassification place;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSERT_TRUE(last_place_ != nullptr);
    place = *last_place_;
  }
  const long rss_before = rssKib(manager_pid_);
  const std::map<std::string, int> before = counts();
  const int sent = flood(place_pub_, place, 1500.0, 3.0);
  const std::map<std::string, int> after = counts();
  const long rss_after = rssKib(manager_pid_);
  ROS_INFO("place flood: %d messages in 3 s; manager RSS %ld -> %ld KiB", sent, rss_before, rss_after);
  EXPECT_GT(sent, 1500);
  EXPECT_LT(rss_after, rss_before + 50 * 1024);
  EXPECT_GE(after.at("/doors") - before.at("/doors"), 5);
  EXPECT_GE(after.at("/features") - before.at("/features"), 10);
  EXPECT_TRUE(waitFor([this] { return fusionAnswers(); }, 5.0)) << "fusion does not answer after the flood";
}

/// This test process once died of SIGABRT in the scan flood with nothing in its log (one CI run; not reproduced
/// in 5 local runs): print the stack to stdout and stderr (the rostest log keeps stdout) before dying, so that a
/// recurrence says where. main() calls backtrace() once first, so that the handler does not load libgcc.
void printStackAndDie(int sig)
{
  const char msg[] = "\ntest_faults: fatal signal, stack:\n";
  void* frames[64];
  const int n = backtrace(frames, 64);
  for (const int fd : {STDOUT_FILENO, STDERR_FILENO})
  {
    (void)!write(fd, msg, sizeof(msg) - 1);
    backtrace_symbols_fd(frames, n, fd);
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}
}  // namespace

int main(int argc, char** argv)
{
  void* warm_up[1];
  (void)backtrace(warm_up, 1);
  std::signal(SIGABRT, printStackAndDie);
  std::signal(SIGSEGV, printStackAndDie);
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_faults");
  ros::NodeHandle pnh("~");
  const std::string cases = pnh.param<std::string>("cases", "nodelets");
  if (cases == "nodelets")
  {
    testing::GTEST_FLAG(filter) = "Faults.UnloadAndReloadEveryNodelet:Faults.KilledNodeIsRespawnedAndResumes";
  }
  else
  {
    testing::GTEST_FLAG(filter) =
        "Faults.TfDropOutRecovers:Faults.ScanFloodIsSurvivedAndLatencyRecovers:"
        "Faults.PlaceFloodIsSurvived";
  }
  ros::AsyncSpinner spinner(4);
  spinner.start();
  const int rc = RUN_ALL_TESTS();
  spinner.stop();
  ros::shutdown();
  return rc;
}
