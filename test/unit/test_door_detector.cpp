// Door detector on synthetic doorway scenes (each state, ranges, angles, Kinect noise, missing returns), on
// negative scenes, and on the real RGB-D frame of mrpt-common (an office bookshelf, no door).
#include <gtest/gtest.h>
#include <mrpt/obs/CObservation3DRangeScan.h>
#include <mrpt/obs/CRawlog.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>

#include "semantic_places/core/door_detector.h"
#include "semantic_places/core/door_scene.h"

using semantic_places::CloudView;
using semantic_places::DepthIntrinsics;
using semantic_places::DetectedDoor;
using semantic_places::DetectedDoorState;
using semantic_places::DoorDetector;
using semantic_places::DoorDetectorConfig;
using semantic_places::DoorScene;
using semantic_places::DoorSceneFrame;
using semantic_places::OrganizedCloud;
using semantic_places::renderDoorScene;

namespace
{
/// A door seen from `distance` m in front of its centre, the camera moved sideways so that it looks at the door
/// centre at `angle` rad from the wall normal.
DoorScene sceneAt(DetectedDoorState state, double distance, double angle)
{
  DoorScene s;
  s.state = state;
  s.camera_y = -distance;
  s.camera_x = distance * std::tan(angle);
  s.yaw = angle;
  s.leaf_angle = state == DetectedDoorState::OPEN ? 1.5707963 : (state == DetectedDoorState::HALF_OPEN ? 0.9 : 0.0);
  return s;
}

/// Kinect v1 axial noise sigma_z = 1.425e-3 z^2 (Khoshelham & Oude Elberink, Sensors 12(2), 2012), 1 % dropout.
void addKinectNoise(DoorScene* s, std::uint64_t seed)
{
  s->noise_coefficient = 1.425e-3;
  s->dropout = 0.01;
  s->seed = seed;
}

std::string describe(const DoorScene& s)
{
  std::ostringstream os;
  os << semantic_places::detectedDoorStateName(s.state) << " at " << -s.camera_y << " m, " << s.yaw << " rad"
     << (s.swing_towards_camera ? ", leaf towards the camera" : "") << (s.quantise ? ", quantised" : "");
  return os.str();
}

/// Exactly one door, of the scene's state, centre within 10 cm and width within 6 cm.
void expectDoor(const DoorScene& s, const DoorDetector& detector)
{
  const DoorSceneFrame frame = renderDoorScene(s);
  const std::vector<DetectedDoor> doors = detector.detect(frame.cloud.view());
  ASSERT_EQ(doors.size(), 1u) << describe(s);
  const DetectedDoor& d = doors[0];
  EXPECT_EQ(d.state, s.state) << describe(s);
  EXPECT_LT((d.centre - frame.centre).norm(), 0.10) << describe(s);
  EXPECT_NEAR(d.width, s.width, 0.06) << describe(s);
  EXPECT_GT(d.confidence, 0.5) << describe(s);
  EXPECT_LE(d.confidence, 1.0) << describe(s);
  // The normal is horizontal and points back to the sensor.
  EXPECT_NEAR(d.normal.y(), 0.0, 1e-9);
  EXPECT_LT(d.normal.dot(d.centre), 0.0) << describe(s);
  EXPECT_LT(d.left_edge.x(), d.right_edge.x());
}

/// The detector without the checks that need a view up to the lintel (closed doors without their lintel, walls seen
/// up to 1.95 m: the camera at 1 m sees that high only from 2.3-2.5 m on), so that every range can be checked.
DoorDetectorConfig closedWithoutLintel()
{
  DoorDetectorConfig c;
  c.closed_requires_lintel = false;
  c.min_wall_top = 0.0;
  return c;
}

std::size_t countDoors(const DoorScene& s, const DoorDetector& detector)
{
  return detector.detect(renderDoorScene(s).cloud.view()).size();
}

}  // namespace

TEST(DoorDetector, FindsAFrontalClosedDoorWhereItIs)
{
  // Camera 2.5 m in front of the door centre, 1 m high: centre at floor height = (0, 1, 2.5) in the optical frame.
  const DoorScene s = sceneAt(DetectedDoorState::CLOSED, 2.5, 0.0);
  DoorDetector detector(closedWithoutLintel());
  const std::vector<DetectedDoor> doors = detector.detect(renderDoorScene(s).cloud.view());
  ASSERT_EQ(doors.size(), 1u);
  const DetectedDoor& d = doors[0];
  EXPECT_EQ(d.state, DetectedDoorState::CLOSED);
  EXPECT_NEAR(d.centre.x(), 0.0, 0.02);
  EXPECT_NEAR(d.centre.y(), 1.0, 1e-6);
  EXPECT_NEAR(d.centre.z(), 2.575, 0.01);  // centre_depth 0.075 behind the wall face: the middle of the opening
  EXPECT_NEAR(d.width, 0.9, 0.02);         // edges within a column (9 mm at 2.5 m) of the jambs
  EXPECT_NEAR(d.left_edge.x(), -0.45, 0.02);
  EXPECT_NEAR(d.right_edge.x(), 0.45, 0.02);
  EXPECT_NEAR(d.normal.z(), -1.0, 1e-3);
  DoorDetectorConfig on_face = closedWithoutLintel();
  on_face.centre_depth = 0.0;
  const std::vector<DetectedDoor> face = DoorDetector(on_face).detect(renderDoorScene(s).cloud.view());
  ASSERT_EQ(face.size(), 1u);
  EXPECT_NEAR(face[0].centre.z(), 2.5, 0.01);
  // At 2.5 m the image reaches 1 + 2.5 * 119.5 / 285 = 2.05 m: the lintel is just out of view.
  EXPECT_GE(d.height, 1.9);
  EXPECT_LE(d.height, 2.1);
}

TEST(DoorDetector, SeesTheLintelFromFarEnough)
{
  const DoorScene s = sceneAt(DetectedDoorState::OPEN, 3.5, 0.0);
  const std::vector<DetectedDoor> doors = DoorDetector().detect(renderDoorScene(s).cloud.view());  // defaults
  ASSERT_EQ(doors.size(), 1u);
  EXPECT_TRUE(doors[0].lintel_seen);
  EXPECT_NEAR(doors[0].height, 2.05, 0.05);
}

TEST(DoorDetector, ReportsAClosedDoorOnlyWithItsLintelInViewByDefault)
{
  DoorDetector detector;
  EXPECT_EQ(countDoors(sceneAt(DetectedDoorState::CLOSED, 2.0, 0.0), detector), 0u);  // sees up to 1.84 m
  const std::vector<DetectedDoor> far =
      detector.detect(renderDoorScene(sceneAt(DetectedDoorState::CLOSED, 3.5, 0.3)).cloud.view());
  ASSERT_EQ(far.size(), 1u);
  EXPECT_EQ(far[0].state, DetectedDoorState::CLOSED);
  EXPECT_TRUE(far[0].lintel_seen);
  // Why: the wall between two full-height bumps 8 cm deep is a closed door without its lintel.
  DoorScene bumps = sceneAt(DetectedDoorState::CLOSED, 2.0, 0.0);
  bumps.has_door = false;
  bumps.boxes.push_back({-0.7, -0.08, -0.4, 0.0, 2.8});
  bumps.boxes.push_back({0.4, -0.08, 0.7, 0.0, 2.8});
  EXPECT_EQ(countDoors(bumps, detector), 0u);
  bumps.camera_y = -3.5;  // now the view reaches the ceiling: no lintel between the bumps
  EXPECT_EQ(countDoors(bumps, detector), 0u);
  EXPECT_EQ(countDoors(bumps, DoorDetector(closedWithoutLintel())), 0u);
  bumps.camera_y = -2.0;
  EXPECT_EQ(countDoors(bumps, DoorDetector(closedWithoutLintel())), 1u);
}

TEST(DoorDetector, ClassifiesEachStateAtSeveralRangesAndAnglesWithKinectNoise)
{
  DoorDetector detector(closedWithoutLintel());
  std::uint64_t seed = 1;
  for (DetectedDoorState state : {DetectedDoorState::CLOSED, DetectedDoorState::OPEN, DetectedDoorState::HALF_OPEN})
  {
    for (double distance : {1.5, 2.5, 3.5})
    {
      for (double angle : {-0.4, 0.0, 0.4})
      {
        DoorScene s = sceneAt(state, distance, angle);
        addKinectNoise(&s, seed++);
        expectDoor(s, detector);
      }
    }
  }
}

TEST(DoorDetector, FindsAHalfOpenLeafSwingingTowardsTheCamera)
{
  DoorDetector detector(closedWithoutLintel());
  std::uint64_t seed = 100;
  for (double distance : {1.5, 2.5})
  {
    for (double angle : {-0.4, 0.0, 0.4})
    {
      DoorScene s = sceneAt(DetectedDoorState::HALF_OPEN, distance, angle);
      s.swing_towards_camera = true;
      addKinectNoise(&s, seed++);
      const DoorSceneFrame frame = renderDoorScene(s);
      const std::vector<DetectedDoor> doors = detector.detect(frame.cloud.view());
      ASSERT_EQ(doors.size(), 1u) << describe(s);
      EXPECT_EQ(doors[0].state, DetectedDoorState::HALF_OPEN) << describe(s);
      // Seen from the hinge side the leaf hides the hinge jamb: the edge there is where the leaf meets the wall.
      EXPECT_LT((doors[0].centre - frame.centre).norm(), 0.15) << describe(s);
    }
  }
}

TEST(DoorDetector, ToleratesDisparityQuantisationWhenToldAboutIt)
{
  DoorDetectorConfig config = closedWithoutLintel();
  config.quantisation_coefficient = 2.87e-3;  // Kinect v1: 1 / (8 * 580 px * 0.075 m)
  DoorDetector detector(config);
  std::uint64_t seed = 200;
  for (DetectedDoorState state : {DetectedDoorState::CLOSED, DetectedDoorState::OPEN, DetectedDoorState::HALF_OPEN})
  {
    for (double distance : {1.5, 2.5})
    {
      DoorScene s = sceneAt(state, distance, 0.0);
      addKinectNoise(&s, seed++);
      s.quantise = true;
      expectDoor(s, detector);
    }
  }
}

TEST(DoorDetector, ToleratesManyMissingReturns)
{
  DoorDetector detector(closedWithoutLintel());
  for (DetectedDoorState state : {DetectedDoorState::CLOSED, DetectedDoorState::OPEN, DetectedDoorState::HALF_OPEN})
  {
    DoorScene s = sceneAt(state, 2.5, 0.2);
    addKinectNoise(&s, 7);
    s.dropout = 0.3;
    expectDoor(s, detector);
  }
}

TEST(DoorDetector, FindsDoorsOfTheConfiguredWidthsOnly)
{
  DoorDetector detector(closedWithoutLintel());
  for (double width : {0.7, 1.2})
  {
    DoorScene s = sceneAt(DetectedDoorState::OPEN, 2.5, 0.0);
    s.width = width;
    expectDoor(s, detector);
  }
  for (double width : {0.4, 1.6, 2.2})  // a niche, a double door, a corridor junction
  {
    DoorScene s = sceneAt(DetectedDoorState::OPEN, 2.5, 0.0);
    s.width = width;
    EXPECT_EQ(countDoors(s, detector), 0u) << "width " << width;
  }
  DoorDetectorConfig wide = closedWithoutLintel();
  wide.max_width = 1.8;
  DoorScene s = sceneAt(DetectedDoorState::OPEN, 3.0, 0.0);
  s.width = 1.6;
  EXPECT_EQ(countDoors(s, DoorDetector(wide)), 1u);
}

TEST(DoorDetector, FindsNoDoorWhereThereIsNone)
{
  DoorDetector detector;
  // A plain wall, near and far, straight and at an angle.
  for (double distance : {1.0, 2.5, 4.0})
  {
    for (double angle : {0.0, 0.5})
    {
      DoorScene s = sceneAt(DetectedDoorState::CLOSED, distance, angle);
      s.has_door = false;
      addKinectNoise(&s, 300);
      EXPECT_EQ(countDoors(s, detector), 0u) << "plain wall at " << distance << " m, " << angle << " rad";
    }
  }
  // A hatch: a door-wide opening only 1.2 m high (the upper half of the band is wall).
  {
    DoorScene s = sceneAt(DetectedDoorState::OPEN, 2.5, 0.0);
    s.door_height = 1.2;
    s.leaf_angle = 1.5707963;
    EXPECT_EQ(countDoors(s, detector), 0u) << "hatch";
  }
  // Two cabinets 1.2 m high, 0.5 m deep, 0.9 m apart in front of a plain wall: collinear fronts of door spacing,
  // the wall 0.5 m behind between them, but only in the lower part of the band.
  {
    DoorScene s = sceneAt(DetectedDoorState::CLOSED, 3.0, 0.0);
    s.has_door = false;
    s.camera_y = -2.5;
    s.boxes.push_back({-1.45, -0.5, -0.45, 0.0, 1.2});
    s.boxes.push_back({0.45, -0.5, 1.45, 0.0, 1.2});
    addKinectNoise(&s, 301);
    EXPECT_EQ(countDoors(s, detector), 0u) << "cabinets";
  }
  // Two cabinets 1.6 m high seen from 1.2 m: the view ends at 1.5 m, so only min_wall_top (the walls beside a door
  // are seen up to 1.95 m at least) tells the gap from an open door.
  {
    DoorScene s = sceneAt(DetectedDoorState::CLOSED, 1.7, 0.0);
    s.has_door = false;
    s.boxes.push_back({-1.45, -0.5, -0.45, 0.0, 1.6});
    s.boxes.push_back({0.45, -0.5, 1.45, 0.0, 1.6});
    addKinectNoise(&s, 303);
    EXPECT_EQ(countDoors(s, detector), 0u) << "tall cabinets, near";
    EXPECT_EQ(countDoors(s, DoorDetector(closedWithoutLintel())), 1u) << "tall cabinets, near, no min_wall_top";
    s.camera_y = -3.5;  // from afar the view reaches above them
    EXPECT_EQ(countDoors(s, DoorDetector(closedWithoutLintel())), 0u) << "tall cabinets, far";
  }
  // A person-sized box in front of the wall: an occluder, not a leaf.
  {
    DoorScene s = sceneAt(DetectedDoorState::CLOSED, 3.0, 0.0);
    s.has_door = false;
    s.boxes.push_back({-0.25, -1.0, 0.25, -0.7, 1.8});
    addKinectNoise(&s, 302);
    EXPECT_EQ(countDoors(s, detector), 0u) << "occluder";
  }
}

TEST(DoorDetector, GivesNothingForEmptyOrMissingData)
{
  DoorDetector detector;
  EXPECT_TRUE(detector.detect(CloudView()).empty());
  OrganizedCloud nan_cloud;
  nan_cloud.width = 64;
  nan_cloud.height = 48;
  nan_cloud.xyz.assign(3 * 64 * 48, std::numeric_limits<float>::quiet_NaN());
  semantic_places::DoorDetectorStats stats;
  EXPECT_TRUE(detector.detect(nan_cloud.view(), &stats).empty());
  EXPECT_EQ(stats.valid_points, 0u);
}

TEST(DoorDetector, ReadsStridedAndByteSwappedClouds)
{
  const DoorScene s = sceneAt(DetectedDoorState::HALF_OPEN, 2.5, 0.3);
  const OrganizedCloud cloud = renderDoorScene(s).cloud;
  // pcl::PointXYZ layout (16-byte points) in the other byte order.
  std::vector<std::uint8_t> buffer(16 * cloud.xyz.size() / 3, 0);
  for (std::size_t i = 0; i < cloud.xyz.size() / 3; ++i)
  {
    for (int k = 0; k < 3; ++k)
    {
      std::uint8_t b[4];
      std::memcpy(b, &cloud.xyz[3 * i + k], 4);
      for (int j = 0; j < 4; ++j)
      {
        buffer[16 * i + 4 * k + j] = b[3 - j];
      }
    }
  }
  CloudView view = cloud.view();
  view.data = buffer.data();
  view.point_step = 16;
  view.row_step = 16 * static_cast<std::size_t>(cloud.width);
  view.big_endian = !cloud.view().big_endian;
  std::string error;
  ASSERT_TRUE(view.valid(buffer.size(), &error)) << error;
  EXPECT_FALSE(view.valid(buffer.size() - 1, &error));
  const DoorDetector detector(closedWithoutLintel());
  const std::vector<DetectedDoor> a = detector.detect(cloud.view());
  const std::vector<DetectedDoor> b = detector.detect(view);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(a[0].centre, b[0].centre);
  EXPECT_EQ(a[0].state, b[0].state);
}

TEST(DoorDetector, BackProjectsDepthImages)
{
  cv::Mat depth(2, 3, CV_16UC1, cv::Scalar(0));
  depth.at<std::uint16_t>(1, 2) = 2000;  // 2 m at (u, v) = (2, 1)
  DepthIntrinsics k;
  k.fx = 100.0;
  k.fy = 50.0;
  k.cx = 1.0;
  k.cy = 0.5;
  OrganizedCloud cloud;
  std::string error;
  ASSERT_TRUE(semantic_places::depthImageToCloud(depth, k, &cloud, &error)) << error;
  ASSERT_EQ(cloud.xyz.size(), 18u);
  EXPECT_TRUE(std::isnan(cloud.xyz[2]));         // (0, 0): no return
  EXPECT_FLOAT_EQ(cloud.xyz[3 * 5 + 0], 0.02f);  // (2 - 1) * 2 / 100
  EXPECT_FLOAT_EQ(cloud.xyz[3 * 5 + 1], 0.02f);  // (1 - 0.5) * 2 / 50
  EXPECT_FLOAT_EQ(cloud.xyz[3 * 5 + 2], 2.0f);
  cv::Mat metres(2, 2, CV_32FC1, cv::Scalar(1.5f));
  ASSERT_TRUE(semantic_places::depthImageToCloud(metres, k, &cloud, &error));
  EXPECT_FLOAT_EQ(cloud.xyz[2], 1.5f);
  k.fx = 0.0;
  EXPECT_FALSE(semantic_places::depthImageToCloud(metres, k, &cloud, &error));
  EXPECT_FALSE(semantic_places::depthImageToCloud(cv::Mat(2, 2, CV_8UC1), DepthIntrinsics{1, 1, 0, 0}, &cloud, &error));
}

TEST(DoorDetector, RefusesBadConfigurationsNamingTheField)
{
  DoorDetectorConfig c;
  c.min_width = 1.3;  // > max_width
  std::string error;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("min_width"), std::string::npos) << error;
  EXPECT_THROW(DoorDetector{c}, std::invalid_argument);
  DoorDetectorConfig r;
  r.row_step = 0;
  EXPECT_FALSE(r.validate(&error));
  EXPECT_NE(error.find("row_step"), std::string::npos) << error;
  EXPECT_TRUE(DoorDetectorConfig().validate(&error));
}

TEST(DoorDetector, ReadsItsConfigurationFromYaml)
{
  const std::string path = ::testing::TempDir() + "door_detector_test.yaml";
  {
    std::ofstream out(path);
    out << "min_width: 0.6\nrow_step: 2\nvertical_check: false\nmap_frame: map\n";
  }
  DoorDetectorConfig c;
  std::string error;
  ASSERT_TRUE(semantic_places::loadDoorDetectorConfig(path, {"map_frame"}, &c, &error)) << error;
  EXPECT_DOUBLE_EQ(c.min_width, 0.6);
  EXPECT_EQ(c.row_step, 2);
  EXPECT_FALSE(c.vertical_check);
  DoorDetectorConfig d;
  EXPECT_FALSE(semantic_places::loadDoorDetectorConfig(path, {}, &d, &error));  // map_frame is not a detector key
  EXPECT_NE(error.find("map_frame"), std::string::npos) << error;
  EXPECT_DOUBLE_EQ(d.min_width, 0.7);  // unchanged
  {
    std::ofstream out(path);
    out << "row_step: 1.5\n";
  }
  EXPECT_FALSE(semantic_places::loadDoorDetectorConfig(path, {}, &d, &error));
  EXPECT_EQ(semantic_places::doorDetectorConfigKeys().size(), 33u);
}

TEST(DoorDetector, RowStepTwoGivesTheSameDoorsOnVgaFrames)
{
  DoorScene s = sceneAt(DetectedDoorState::CLOSED, 3.0, 0.3);
  s.image_width = 640;
  s.image_height = 480;
  s.fx = s.fy = 570.0;
  s.cx = 319.5;
  s.cy = 239.5;
  addKinectNoise(&s, 400);
  DoorDetectorConfig c;
  c.row_step = 2;
  expectDoor(s, DoorDetector());
  expectDoor(s, DoorDetector(c));
}

TEST(DoorDetector, FindsNoDoorOnTheRealBookshelfFrame)
{
  const std::string path = "/usr/share/mrpt/datasets/tests_rgbd.rawlog";
  if (!std::ifstream(path).good())
  {
    GTEST_SKIP() << path << " not found (Debian package mrpt-common)";
  }
  mrpt::obs::CRawlog rawlog;
  ASSERT_TRUE(rawlog.loadFromRawLogFile(path));
  std::size_t frames = 0;
  for (std::size_t i = 0; i < rawlog.size(); ++i)
  {
    if (rawlog.getType(i) != mrpt::obs::CRawlog::etObservation)
    {
      continue;
    }
    auto obs = std::dynamic_pointer_cast<mrpt::obs::CObservation3DRangeScan>(rawlog.getAsObservation(i));
    if (!obs)
    {
      continue;
    }
    obs->load();
    ASSERT_TRUE(obs->hasRangeImage);
    ASSERT_TRUE(obs->range_is_depth);
    const auto& range = obs->rangeImage;
    cv::Mat depth(static_cast<int>(range.rows()), static_cast<int>(range.cols()), CV_32FC1);
    for (int r = 0; r < depth.rows; ++r)
    {
      for (int c = 0; c < depth.cols; ++c)
      {
        depth.at<float>(r, c) = static_cast<float>(range(r, c) * obs->rangeUnits);
      }
    }
    DepthIntrinsics k;
    k.fx = obs->cameraParams.fx();
    k.fy = obs->cameraParams.fy();
    k.cx = obs->cameraParams.cx();
    k.cy = obs->cameraParams.cy();
    OrganizedCloud cloud;
    std::string error;
    ASSERT_TRUE(semantic_places::depthImageToCloud(depth, k, &cloud, &error)) << error;
    ++frames;
    // The camera height is unknown: try the plausible ones, with and without the quantisation model.
    for (double height : {0.6, 1.0, 1.4})
    {
      for (double q : {0.0, 2.87e-3})
      {
        DoorDetectorConfig config;
        config.camera_height = height;
        config.quantisation_coefficient = q;
        semantic_places::DoorDetectorStats stats;
        EXPECT_TRUE(DoorDetector(config).detect(cloud.view(), &stats).empty())
            << "camera height " << height << ", quantisation " << q;
        EXPECT_GT(stats.valid_points, 200000u);  // the frame really was read (273,225 points)
      }
    }
  }
  EXPECT_EQ(frames, 1u);
}
