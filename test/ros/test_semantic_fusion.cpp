// Tester of test/rostest/semantic_fusion.test: the SemanticFusion nodelet on the shipped bag (test/data/sim_run.bag,
// world seed 1, run seed 20, camera on; world_map_publisher publishes the world's /map and map -> odom). Checks: the
// latched layers (size, -1 outside rooms, vacuous rooms 0 / 100 / 100), partial updates inside the grid, labels
// markers, ~get_place, ~save_map -> ~load_map.
#include <dynamic_reconfigure/Reconfigure.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <map_msgs/OccupancyGridUpdate.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <ros/topic.h>
#include <semantic_places/GetPlace.h>
#include <semantic_places/LoadMap.h>
#include <semantic_places/SaveMap.h>
#include <unistd.h>
#include <visualization_msgs/MarkerArray.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>

namespace
{
std::mutex g_mutex;
nav_msgs::OccupancyGrid::ConstPtr g_belief, g_uncertainty;
std::size_t g_updates = 0;
bool g_update_inside = true;
visualization_msgs::MarkerArray::ConstPtr g_labels;
bool g_have_pose = false;
// Set once a test case has seen the bag's last /clock: a later case (a new node, no clock any more) need not wait.
bool g_bag_ended = false;
geometry_msgs::PoseStamped g_first_pose;

void onPose(const geometry_msgs::PoseStamped::ConstPtr& p)
{
  std::lock_guard<std::mutex> lock(g_mutex);
  if (!g_have_pose)
  {
    g_have_pose = true;
    g_first_pose = *p;
  }
}

void onBelief(const nav_msgs::OccupancyGrid::ConstPtr& m)
{
  std::lock_guard<std::mutex> lock(g_mutex);
  g_belief = m;
}

void onUncertainty(const nav_msgs::OccupancyGrid::ConstPtr& m)
{
  std::lock_guard<std::mutex> lock(g_mutex);
  g_uncertainty = m;
}

void onLabels(const visualization_msgs::MarkerArray::ConstPtr& m)
{
  std::lock_guard<std::mutex> lock(g_mutex);
  g_labels = m;
}

bool waitFor(const std::function<bool()>& cond, double wall_seconds)
{
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(wall_seconds);
  while (ros::ok() && ros::WallTime::now() < end)
  {
    {
      std::lock_guard<std::mutex> lock(g_mutex);
      if (cond())
      {
        return true;
      }
    }
    ros::WallDuration(0.05).sleep();
  }
  return false;
}
}  // namespace

TEST(SemanticFusion, FusesTheShippedBagIntoLayersLabelsAndServices)
{
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::string cls;
  pnh.param<std::string>("layer_class", cls, "office");
  double bag_end = 1059.9;
  pnh.param("bag_end", bag_end, bag_end);

  nav_msgs::OccupancyGrid::ConstPtr map =
      ros::topic::waitForMessage<nav_msgs::OccupancyGrid>("/map", nh, ros::Duration(20.0));
  ASSERT_NE(map, nullptr) << "no /map from world_map_publisher";
  ros::Subscriber pose_sub = nh.subscribe("/ground_truth/pose", 10, &onPose);
  const std::string layer = "/layers/" + cls + "/";
  ros::Subscriber bel_sub = nh.subscribe(layer + "belief", 1, &onBelief);
  ros::Subscriber unc_sub = nh.subscribe(layer + "uncertainty", 1, &onUncertainty);
  const uint32_t gw = map->info.width, gh = map->info.height;
  ros::Subscriber upd_sub = nh.subscribe<map_msgs::OccupancyGridUpdate>(
      layer + "belief_updates", 100,
      [gw, gh](const map_msgs::OccupancyGridUpdate::ConstPtr& u)
      {
        std::lock_guard<std::mutex> lock(g_mutex);
        ++g_updates;
        g_update_inside = g_update_inside && u->x >= 0 && u->y >= 0 && u->x + u->width <= gw &&
                          u->y + u->height <= gh && u->data.size() == u->width * u->height;
      });
  ros::Subscriber labels_sub = nh.subscribe("/labels", 1, &onLabels);
  ros::AsyncSpinner spinner(2);
  spinner.start();

  // 1. The latched layers after the segmentation: grid size, rooms vacuous or fused, -1 outside rooms.
  ASSERT_TRUE(waitFor([] { return g_belief != nullptr && g_uncertainty != nullptr; }, 30.0))
      << "no latched layer on " << layer;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    EXPECT_EQ(g_belief->info.width, gw);
    EXPECT_EQ(g_belief->info.height, gh);
    EXPECT_EQ(g_belief->header.frame_id, "map");
    std::size_t outside = 0, vacuous = 0;
    for (std::size_t i = 0; i < g_uncertainty->data.size(); ++i)
    {
      outside += g_uncertainty->data[i] == -1 ? 1u : 0u;
      vacuous += g_uncertainty->data[i] == 100 ? 1u : 0u;
    }
    EXPECT_GT(outside, 0u);                               // walls
    EXPECT_GT(vacuous, g_uncertainty->data.size() / 10);  // most rooms never observed
  }
  // 2. The bag plays to its end.
  ASSERT_TRUE(waitFor([&] { return ros::Time::now().toSec() >= bag_end; }, 50.0))
      << "the bag did not reach t = " << bag_end << " (now " << ros::Time::now().toSec() << ")";
  // The last messages of the bag may still be in the fusion's queue: let them land, so that the room state compared
  // across save_map -> load_map below no longer changes.
  ros::WallDuration(1.0).sleep();
  g_bag_ended = true;
  ASSERT_TRUE(g_have_pose);
  // 3. Partial updates, inside the grid.
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    EXPECT_GT(g_updates, 0u);
    EXPECT_TRUE(g_update_inside);
  }
  // 4. Labels: at least one room decided, with a text "<class> <n>%".
  ASSERT_TRUE(waitFor(
      []
      {
        if (g_labels == nullptr)
        {
          return false;
        }
        for (const auto& m : g_labels->markers)
        {
          if (m.ns == "text" && m.text != "unknown")
          {
            return true;
          }
        }
        return false;
      },
      10.0))
      << "no labelled room in /labels";
  // 5. get_place at the start pose (the robot's own room: it received place samples) and outside the building.
  ros::ServiceClient get_place = nh.serviceClient<semantic_places::GetPlace>("/semantic_fusion/get_place");
  ASSERT_TRUE(get_place.waitForExistence(ros::Duration(5.0)));
  semantic_places::GetPlace q;
  q.request.point.point = g_first_pose.pose.position;
  ASSERT_TRUE(get_place.call(q));
  ASSERT_TRUE(q.response.success) << q.response.message;
  EXPECT_GT(q.response.room_id, 0);
  ASSERT_EQ(q.response.belief.size(), q.response.class_names.size());
  for (std::size_t k = 0; k < q.response.belief.size(); ++k)
  {
    EXPECT_NEAR(q.response.belief[k] + q.response.disbelief[k] + q.response.uncertainty[k], 1.0, 1e-5);
    EXPECT_NEAR(q.response.plausibility[k], 1.0 - q.response.disbelief[k], 1e-5);
  }
  EXPECT_GT(q.response.place_samples + q.response.instances, 0);
  semantic_places::GetPlace out;
  out.request.point.point.x = map->info.origin.position.x - 5.0;
  ASSERT_TRUE(get_place.call(out));
  EXPECT_TRUE(out.response.success);
  EXPECT_EQ(out.response.room_id, 0);
  EXPECT_EQ(out.response.label, "unknown");
  // 6. save_map -> load_map gives the same room state.
  char dir[] = "/tmp/test_semantic_fusion.XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  ros::ServiceClient save = nh.serviceClient<semantic_places::SaveMap>("/semantic_fusion/save_map");
  ros::ServiceClient load = nh.serviceClient<semantic_places::LoadMap>("/semantic_fusion/load_map");
  semantic_places::SaveMap s;
  s.request.path = std::string(dir) + "/semantic_map.yaml";
  ASSERT_TRUE(save.call(s));
  ASSERT_TRUE(s.response.success) << s.response.message;
  semantic_places::LoadMap l;
  l.request.path = s.request.path;
  ASSERT_TRUE(load.call(l));
  ASSERT_TRUE(l.response.success) << l.response.message;
  semantic_places::GetPlace again;
  again.request.point.point = g_first_pose.pose.position;
  ASSERT_TRUE(get_place.call(again));
  EXPECT_EQ(again.response.label, q.response.label);
  ASSERT_EQ(again.response.belief.size(), q.response.belief.size());
  for (std::size_t k = 0; k < q.response.belief.size(); ++k)
  {
    EXPECT_NEAR(again.response.belief[k], q.response.belief[k], 1e-5);
  }
  l.request.path = std::string(dir) + "/missing.yaml";
  ASSERT_TRUE(load.call(l));
  EXPECT_FALSE(l.response.success);
  EXPECT_NE(l.response.message.find("missing.yaml"), std::string::npos);
  std::remove(s.request.path.c_str());
  rmdir(dir);
}

/// Sets one double (or, with is_int, int) parameter of the fusion through dynamic_reconfigure (none: only reads);
/// the echoed value of `name`.
bool reconfigure(const std::string& name, double value, bool is_int, bool set, double* echoed)
{
  dynamic_reconfigure::Reconfigure srv;
  if (set && is_int)
  {
    dynamic_reconfigure::IntParameter p;
    p.name = name;
    p.value = static_cast<int>(value);
    srv.request.config.ints.push_back(p);
  }
  else if (set)
  {
    dynamic_reconfigure::DoubleParameter p;
    p.name = name;
    p.value = value;
    srv.request.config.doubles.push_back(p);
  }
  if (!ros::service::call("/semantic_fusion/set_parameters", srv))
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
  for (const auto& i : srv.response.config.ints)
  {
    if (i.name == name)
    {
      *echoed = i.value;
      return true;
    }
  }
  return false;
}

// dynamic_reconfigure of the DS discounting of the place evidence and of the object thresholds
// (cfg/SemanticFusion.cfg): starts with config/semantic_fusion.yaml's values, clamps silently, and re-fuses the
// evidence gathered so far under the new settings (nothing lost: the same place samples and instances).
TEST(SemanticFusion, ReconfigureTakesClampsAndRefusesTheEvidence)
{
  ros::NodeHandle nh;
  ASSERT_TRUE(ros::service::waitForService("/semantic_fusion/set_parameters", ros::Duration(10.0)));
  double echoed = 0.0;
  ASSERT_TRUE(reconfigure("place_weight", 0.0, false, false, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.5);  // config/semantic_fusion.yaml
  ASSERT_TRUE(reconfigure("min_object_mass", 0.0, false, false, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.1);
  ASSERT_TRUE(reconfigure("min_sightings", 0.0, true, false, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 2.0);

  ros::ServiceClient get_place = nh.serviceClient<semantic_places::GetPlace>("/semantic_fusion/get_place");
  ASSERT_TRUE(get_place.waitForExistence(ros::Duration(5.0)));
  // The evidence must not change under the test: wait for the end of the bag (its last /clock), then until two
  // answers 1 s apart agree (the last messages processed).
  ros::NodeHandle pnh("~");
  double bag_last = 1059.9;
  pnh.param("bag_last", bag_last, bag_last);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(g_bag_ended || waitFor([&] { return ros::Time::now().toSec() >= bag_last; }, 20.0))
      << "the bag did not reach its end t = " << bag_last << " (now " << ros::Time::now().toSec() << ")";
  semantic_places::GetPlace before;
  before.request.point.point = g_first_pose.pose.position;
  ASSERT_TRUE(get_place.call(before));
  for (int i = 0; i < 10; ++i)
  {
    ros::WallDuration(1.0).sleep();
    semantic_places::GetPlace now = before;
    ASSERT_TRUE(get_place.call(now));
    const bool same = now.response.place_samples == before.response.place_samples &&
                      now.response.instances == before.response.instances;
    before = now;
    if (same)
    {
      break;
    }
  }
  ASSERT_TRUE(before.response.success) << before.response.message;

  // place_weight 0: the classifier's evidence is fully discounted (vacuous); the evidence is kept (re-fused).
  ASSERT_TRUE(reconfigure("place_weight", 0.0, false, true, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.0);
  semantic_places::GetPlace after;
  after.request.point.point = g_first_pose.pose.position;
  ASSERT_TRUE(get_place.call(after));
  ASSERT_TRUE(after.response.success) << after.response.message;
  EXPECT_EQ(after.response.room_id, before.response.room_id);
  EXPECT_EQ(after.response.place_samples, before.response.place_samples);
  EXPECT_EQ(after.response.instances, before.response.instances);
  ASSERT_TRUE(reconfigure("place_weight", 5.0, false, true, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.99);  // clamped to the .cfg maximum (the fusion needs w < 1)
  ASSERT_TRUE(reconfigure("min_sightings", 0.0, true, true, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 1.0);  // clamped to the minimum
  ASSERT_TRUE(reconfigure("min_object_mass", -3.0, false, true, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.0);

  // Back to the YAML values: the room's masses are the ones before.
  ASSERT_TRUE(reconfigure("place_weight", 0.5, false, true, &echoed));
  ASSERT_TRUE(reconfigure("min_sightings", 2.0, true, true, &echoed));
  ASSERT_TRUE(reconfigure("min_object_mass", 0.1, false, true, &echoed));
  EXPECT_DOUBLE_EQ(echoed, 0.1);
  semantic_places::GetPlace again;
  again.request.point.point = g_first_pose.pose.position;
  ASSERT_TRUE(get_place.call(again));
  ASSERT_EQ(again.response.belief.size(), before.response.belief.size());
  for (std::size_t k = 0; k < before.response.belief.size(); ++k)
  {
    EXPECT_NEAR(again.response.belief[k], before.response.belief[k], 1e-5);
  }
  EXPECT_EQ(again.response.label, before.response.label);
}

int main(int argc, char** argv)
{
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_semantic_fusion");
  return RUN_ALL_TESTS();
}
