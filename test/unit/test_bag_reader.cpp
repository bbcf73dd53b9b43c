// Reads the real bags of ../shared/data/scans (when present) and a bag written here with rosbag's own writer.
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <semantic_places/core/scan_sequence.h>
#include <semantic_places/ros/bag_reader.h>
#include <sensor_msgs/LaserScan.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <string>

namespace
{
std::string dataDir()
{
  const char* d = std::getenv("SEMANTIC_PLACES_DATA");
  return d ? d : "/work/shared/data";
}

bool exists(const std::string& p)
{
  return access(p.c_str(), R_OK) == 0;
}

TEST(BagReader, ReadsScansWrittenByRosbag)
{
  const std::string path = testing::TempDir() + "bag_reader_test.bag";
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    for (int i = 0; i < 5; ++i)
    {
      sensor_msgs::LaserScan msg;
      msg.header.stamp = ros::Time(100.0 + 0.1 * i);
      msg.header.frame_id = "laser";
      msg.angle_min = -1.0f;
      msg.angle_increment = 0.5f;
      msg.range_min = 0.1f;
      msg.range_max = 10.0f;
      msg.ranges = {1.0f, 2.0f, static_cast<float>(i), 4.0f, 5.0f};
      bag.write("/scan", msg.header.stamp, msg);
    }
  }
  std::vector<semantic_places::StampedScan> scans;
  std::string err;
  ASSERT_TRUE(semantic_places::readScansFromBag(path, "/scan", &scans, &err)) << err;
  ASSERT_EQ(scans.size(), 5u);
  EXPECT_NEAR(scans[3].stamp, 100.3, 1e-6);
  EXPECT_EQ(scans[3].frame_id, "laser");
  EXPECT_FLOAT_EQ(scans[3].scan.ranges[2], 3.0f);
  EXPECT_FLOAT_EQ(scans[3].scan.angle_increment, 0.5f);

  EXPECT_FALSE(semantic_places::readScansFromBag(path, "/other", &scans, &err));
  EXPECT_NE(err.find("/other"), std::string::npos) << err;
  std::remove(path.c_str());
}

TEST(BagReader, OdometryFromTfMatchesTheSideCar)
{
  // simulate_run writes the same run twice: the bag (/tf odom -> base_link at the odometry rate) and the JSONL
  // side-car (odom at each scan). The interpolated tf pose at each scan stamp must equal the side-car's.
  const std::string dir = PACKAGE_DIR "/test/data/";
  std::vector<semantic_places::StampedScan> scans;
  std::string error;
  ASSERT_TRUE(semantic_places::readScansFromBag(dir + "sim_run.bag", "/scan", &scans, &error)) << error;
  ASSERT_EQ(semantic_places::readOdometryFromBag(dir + "sim_run.bag", "odom", "base_link", &scans, &error),
            static_cast<long>(scans.size()))
      << error;
  semantic_places::ScanSequence seq;
  ASSERT_TRUE(semantic_places::readScanSequence(dir + "sim_run.scans.jsonl", &seq, &error)) << error;
  ASSERT_EQ(seq.entries.size(), scans.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < scans.size(); ++i)
  {
    ASSERT_TRUE(scans[i].odom && seq.entries[i].odom) << i;
    for (int k = 0; k < 2; ++k)
    {
      worst = std::max(worst, std::abs((*scans[i].odom)[k] - (*seq.entries[i].odom)[k]));
    }
    worst = std::max(worst, std::abs(std::remainder((*scans[i].odom)[2] - (*seq.entries[i].odom)[2], 2.0 * M_PI)));
  }
  // The odometry runs at 50 Hz and is smooth: linear interpolation is within a millimetre / milliradian.
  EXPECT_LT(worst, 1e-3);
  // Other frames: no odometry, no error.
  EXPECT_EQ(semantic_places::readOdometryFromBag(dir + "sim_run.bag", "odom", "nowhere", &scans, &error), 0);
  EXPECT_FALSE(scans.front().odom);
  EXPECT_EQ(semantic_places::readOdometryFromBag("/nonexistent.bag", "odom", "base_link", &scans, &error), -1);
  EXPECT_NE(error.find("/nonexistent.bag"), std::string::npos) << error;
}

TEST(BagReader, MissingFileIsAClearError)
{
  std::vector<semantic_places::StampedScan> scans;
  std::string err;
  EXPECT_FALSE(semantic_places::readScansFromBag("/nonexistent/x.bag", "", &scans, &err));
  EXPECT_NE(err.find("/nonexistent/x.bag"), std::string::npos) << err;
}

TEST(BagReader, ReadsRealIntelBag)
{
  const std::string path = dataDir() + "/scans/intel.bag";
  if (!exists(path))
  {
    GTEST_SKIP() << "real data not present: " << path << " (set SEMANTIC_PLACES_DATA to ../shared/data)";
  }
  std::vector<semantic_places::StampedScan> scans;
  std::string err;
  ASSERT_TRUE(semantic_places::readScansFromBag(path, "/scan", &scans, &err)) << err;
  EXPECT_EQ(scans.size(), 910u);  // data README: 910 scans, 180 beams, 1 degree apart
  EXPECT_EQ(scans.front().scan.size(), 180u);
  EXPECT_NEAR(scans.front().scan.angle_increment, M_PI / 180.0, 1e-6);
}

TEST(BagReader, ReadsRealScanToolsBagWithLeadingSlashFrame)
{
  const std::string path = dataDir() + "/scans/scan_tools_demo.bag";
  if (!exists(path))
  {
    GTEST_SKIP() << "real data not present: " << path;
  }
  std::vector<semantic_places::StampedScan> scans;
  std::string err;
  ASSERT_TRUE(semantic_places::readScansFromBag(path, "", &scans, &err)) << err;
  EXPECT_EQ(scans.size(), 360u);
  EXPECT_EQ(scans.front().scan.size(), 681u);
  EXPECT_EQ(scans.front().frame_id, "/laser");
}

}  // namespace
