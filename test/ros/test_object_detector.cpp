// rostest node: the ObjectDetector nodelet (launch/object_detection.launch, HOG) on real images. At test
// time the package tool make_image_bag writes frames of Debian's opencv-doc vtest.avi (walking pedestrians) into a
// bag in a temporary folder; this node plays its images and camera_info at 10 Hz (wall time) and checks that
// /objects answers with people at plausible bearings, and that a slow detector never works through a queue: after
// each answer the next frame processed is at most one frame older than the newest frame published by then.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <semantic_places/ObjectDetections.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace
{
const char* const VTEST = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

struct Answer
{
  ros::Time stamp;           // of the image answered
  ros::WallTime received;    // when the answer arrived
  int newest_published = 0;  // index of the newest image published when it arrived
  std::size_t people = 0;
  bool bearings_ok = true;
  bool positions_valid = false;
};

TEST(ObjectDetectorNodelet, DetectsPedestriansAndNeverQueuesFrames)
{
  if (!std::ifstream(VTEST).good())
  {
    GTEST_SKIP() << VTEST << " missing (Debian package opencv-doc)";
  }
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const std::string tool = MAKE_IMAGE_BAG;  // the package tool, from the devel space (CMakeLists.txt)
  int frames = 60;
  pnh.param("frames", frames, frames);
  const std::string bag_path = std::string(std::getenv("ROS_HOME") ? std::getenv("ROS_HOME") : "/tmp") +
                               "/object_detector_vtest_" + std::to_string(::getpid()) + ".bag";
  const std::string cmd = tool + " --input " + VTEST + " --out " + bag_path + " --frames " + std::to_string(frames) +
                          " --every 5 --hfov 60 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;

  std::vector<sensor_msgs::Image> images;
  std::vector<sensor_msgs::CameraInfo> infos;
  {
    rosbag::Bag bag(bag_path, rosbag::bagmode::Read);
    for (const rosbag::MessageInstance& m : rosbag::View(bag))
    {
      if (auto i = m.instantiate<sensor_msgs::Image>())
      {
        images.push_back(*i);
      }
      if (auto c = m.instantiate<sensor_msgs::CameraInfo>())
      {
        infos.push_back(*c);
      }
    }
  }
  std::remove(bag_path.c_str());
  ASSERT_EQ(images.size(), static_cast<std::size_t>(frames));
  ASSERT_EQ(infos.size(), images.size());

  std::mutex mutex;
  std::map<ros::Time, int> index_of;
  int newest = -1;
  std::vector<Answer> answers;
  ros::Subscriber sub = nh.subscribe<semantic_places::ObjectDetections>(
      "/objects", 100,
      [&](const semantic_places::ObjectDetections::ConstPtr& msg)
      {
        std::lock_guard<std::mutex> lock(mutex);
        Answer a;
        a.stamp = msg->header.stamp;
        a.received = ros::WallTime::now();
        a.newest_published = newest;
        for (const auto& d : msg->detections)
        {
          a.people += d.type == "full_body" ? 1 : 0;
          a.bearings_ok = a.bearings_ok && std::fabs(d.bearing) <= 0.5236f + 1e-4f && std::isnan(d.range);
          a.positions_valid = a.positions_valid || d.position_valid;
        }
        answers.push_back(a);
      });
  ros::Publisher image_pub = nh.advertise<sensor_msgs::Image>("/camera/image_raw", 1);
  ros::Publisher info_pub = nh.advertise<sensor_msgs::CameraInfo>("/camera/camera_info", 1);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::WallTime wait_until = ros::WallTime::now() + ros::WallDuration(20.0);
  while ((image_pub.getNumSubscribers() == 0 || sub.getNumPublishers() == 0) && ros::WallTime::now() < wait_until)
  {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(image_pub.getNumSubscribers(), 0u) << "the lazy detector subscribes once /objects has a subscriber";
  ros::WallDuration(0.5).sleep();
  // Stamps near now, so ~max_age does not drop them.
  const ros::Time t0 = ros::Time::now();
  for (std::size_t i = 0; i < images.size(); ++i)
  {
    const ros::Time stamp = t0 + ros::Duration(0.1 * static_cast<double>(i));
    images[i].header.stamp = stamp;
    infos[i].header.stamp = stamp;
    {
      std::lock_guard<std::mutex> lock(mutex);
      index_of[stamp] = static_cast<int>(i);
      newest = static_cast<int>(i);
    }
    info_pub.publish(infos[i]);
    image_pub.publish(images[i]);
    ros::WallDuration(0.1).sleep();
  }
  ros::WallDuration(2.0).sleep();
  spinner.stop();

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GE(answers.size(), 5u) << "answers to " << images.size() << " frames";
  std::size_t with_people = 0;
  for (std::size_t k = 0; k < answers.size(); ++k)
  {
    const Answer& a = answers[k];
    ASSERT_EQ(index_of.count(a.stamp), 1u) << "an answer names an image that was published";
    const int idx = index_of[a.stamp];
    EXPECT_TRUE(a.bearings_ok) << "bearings within the 60 deg field of view, no range without depth";
    EXPECT_FALSE(a.positions_valid) << "no tf to map here";
    with_people += a.people > 0 ? 1 : 0;
    if (k > 0)
    {
      EXPECT_GT(idx, index_of[answers[k - 1].stamp]) << "answers in stamp order";
      EXPECT_GE(idx, answers[k - 1].newest_published - 1)
          << "answer " << k << " is frame " << idx << " but frame " << answers[k - 1].newest_published
          << " was already published when the previous answer came: a queue built up";
    }
  }
  EXPECT_GE(with_people, answers.size() / 2) << "vtest.avi shows pedestrians in every frame";
  std::printf("object_detector rostest: %zu frames published, %zu answered, %zu with people\n", images.size(),
              answers.size(), with_people);
}

}  // namespace

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_object_detector");
  return RUN_ALL_TESTS();
}
