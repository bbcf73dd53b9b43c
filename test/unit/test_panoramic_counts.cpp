// Panoramic vision features (Rottmann et al. 2005: number of detected objects per type in one panoramic view):
// accumulation over N images or a time window, and the simulated panorama of a hand-built world.
#include <gtest/gtest.h>
#include <semantic_places/core/panoramic_counts.h>

#include <cmath>

namespace semantic_places
{
namespace
{
PanoramaConfig config(PanoramaConfig::Mode mode)
{
  PanoramaConfig c;
  c.mode = mode;
  c.images = 3;
  c.window = 1.0;
  c.types = {"monitor", "person"};
  return c;
}

TEST(PanoramaAccumulator, CountsTheLastNImages)
{
  PanoramaAccumulator acc(config(PanoramaConfig::Mode::IMAGES));
  acc.addFrame(0.0, {{"monitor", 0.9}, {"monitor", 0.8}});
  acc.addFrame(0.1, {{"person", 0.9}, {"sink", 0.9}});  // sink is not counted
  EXPECT_FALSE(acc.ready());
  acc.addFrame(0.2, {});
  ASSERT_TRUE(acc.ready());
  EXPECT_EQ(acc.counts(), (std::vector<float>{2.0f, 1.0f}));
  acc.addFrame(0.3, {{"person", 0.5}});  // the first image leaves the panorama
  EXPECT_EQ(acc.counts(), (std::vector<float>{0.0f, 2.0f}));
  EXPECT_EQ(acc.frames(), 3u);
}

TEST(PanoramaAccumulator, CountsASlidingTimeWindow)
{
  PanoramaAccumulator acc(config(PanoramaConfig::Mode::TIME_WINDOW));
  acc.addFrame(10.0, {{"monitor", 1.0}});
  acc.addFrame(10.5, {{"monitor", 1.0}});
  EXPECT_FALSE(acc.ready()) << "0.5 s of a 1 s window";
  acc.addFrame(11.0, {{"person", 1.0}});
  EXPECT_TRUE(acc.ready());
  EXPECT_EQ(acc.counts(), (std::vector<float>{2.0f, 1.0f})) << "t - window = 10.0 is still inside";
  acc.addFrame(11.6, {});
  EXPECT_EQ(acc.counts(), (std::vector<float>{0.0f, 1.0f})) << "10.0 and 10.5 are older than 10.6";
}

TEST(PanoramaAccumulator, RestartsWhenTimeGoesBackAndFiltersScores)
{
  PanoramaConfig c = config(PanoramaConfig::Mode::TIME_WINDOW);
  c.min_score = 0.5;
  PanoramaAccumulator acc(c);
  acc.addFrame(5.0, {{"monitor", 0.9}});
  acc.addFrame(6.0, {{"monitor", 0.9}});
  ASSERT_TRUE(acc.ready());
  acc.addFrame(1.0, {{"person", 0.4}, {"person", 0.6}});  // bag loop
  EXPECT_FALSE(acc.ready());
  EXPECT_EQ(acc.counts(), (std::vector<float>{0.0f, 1.0f}));
}

TEST(PanoramaConfig, ValidatesItsKeys)
{
  PanoramaConfig c = config(PanoramaConfig::Mode::IMAGES);
  std::string err;
  EXPECT_TRUE(c.validate(&err)) << err;
  c.images = 0;
  EXPECT_FALSE(c.validate(&err));
  EXPECT_NE(err.find("images"), std::string::npos);
  c = config(PanoramaConfig::Mode::IMAGES);
  c.types = {"a", "a"};
  EXPECT_FALSE(c.validate(&err));
  EXPECT_NE(err.find("types"), std::string::npos);
  PanoramaConfig::Mode m;
  EXPECT_TRUE(parsePanoramaMode("time_window", &m));
  EXPECT_EQ(m, PanoramaConfig::Mode::TIME_WINDOW);
  EXPECT_FALSE(parsePanoramaMode("sweep", &m));
}

// A 10 x 10 m free square (0.05 m cells) with a wall across x in [6, 6.2] m; robot at (3, 5) facing +x.
World squareWorld()
{
  World w;
  w.resolution = 0.05;
  w.occupancy = cv::Mat(200, 200, CV_8UC1, cv::Scalar(OCCUPANCY_FREE));
  w.labels = cv::Mat(200, 200, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < 200; ++r)
  {
    for (int c = 120; c < 124; ++c)
    {
      w.occupancy.at<uint8_t>(r, c) = OCCUPANCY_OCCUPIED;
    }
  }
  auto add = [&](const std::string& type, double x, double y)
  {
    WorldObject o;
    o.id = static_cast<int>(w.objects.size());
    o.type = type;
    o.x = x;
    o.y = y;
    o.z = 1.0;
    w.objects.push_back(o);
  };
  add("monitor", 5.0, 5.0);                                                    // bearing 0: image 0 only
  add("monitor", 3.0 + 2.0 * std::cos(0.3927), 5.0 + 2.0 * std::sin(0.3927));  // 22.5 deg: images 0 and 1
  add("person", 1.0, 5.0);                                                     // behind: image 4 only
  add("person", 8.0, 5.0);                                                     // behind the wall: never
  add("person", 3.0, 9.9);                                                     // 4.9 m > max_range 4 m: never
  add("sink", 3.0, 4.0);                                                       // not a counted type
  return w;
}

TEST(SimulatePanorama, CountsVisibleObjectsPerImage)
{
  const World w = squareWorld();
  ExtrudedWorld ex;
  std::string err;
  ASSERT_TRUE(ex.setup(w, ExtrusionConfig(), &err)) << err;
  PanoramaSimulation sim;
  sim.images = 8;
  sim.mount.x = 0.0;
  sim.mount.z = 1.0;
  sim.camera.fov = 60.0 * M_PI / 180.0;
  sim.camera.max_range = 4.0;
  const std::vector<float> c = simulatePanorama(w, ex, 3.0, 5.0, 0.0, sim, {"monitor", "person"}, nullptr);
  EXPECT_EQ(c, (std::vector<float>{3.0f, 1.0f}));
  sim.images = 1;  // one image straight ahead: the monitors only, each once
  EXPECT_EQ(simulatePanorama(w, ex, 3.0, 5.0, 0.0, sim, {"monitor", "person"}, nullptr),
            (std::vector<float>{2.0f, 0.0f}));
}

TEST(SimulatePanorama, MissesAndFalseAlarmsAreSeeded)
{
  const World w = squareWorld();
  ExtrudedWorld ex;
  std::string err;
  ASSERT_TRUE(ex.setup(w, ExtrusionConfig(), &err)) << err;
  PanoramaSimulation sim;
  sim.mount.z = 1.0;
  sim.camera.max_range = 4.0;
  sim.camera.miss_rate = 1.0;
  sim.camera.false_alarm_rate = 0.0;
  std::mt19937_64 rng(7);
  EXPECT_EQ(simulatePanorama(w, ex, 3.0, 5.0, 0.0, sim, {"monitor", "person"}, &rng), (std::vector<float>{0.0f, 0.0f}));
  sim.camera.miss_rate = 0.0;
  sim.camera.false_alarm_rate = 2.0;
  sim.camera.false_alarm_types = {"person"};
  std::mt19937_64 a(3);
  std::mt19937_64 b(3);
  const auto ca = simulatePanorama(w, ex, 3.0, 5.0, 0.0, sim, {"monitor", "person"}, &a);
  EXPECT_EQ(ca, simulatePanorama(w, ex, 3.0, 5.0, 0.0, sim, {"monitor", "person"}, &b));
  EXPECT_EQ(ca[0], 3.0f) << "false alarms are persons only";
  EXPECT_GT(ca[1], 4.0f) << "8 images x 2 false alarms on average, plus the real one";
}

}  // namespace
}  // namespace semantic_places
