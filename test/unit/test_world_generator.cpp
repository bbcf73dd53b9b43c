#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <opencv2/core.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/world_generator.h"

namespace sp = semantic_places;
namespace fs = std::filesystem;

namespace
{
/// config/world_styles.yaml of this source tree (found from this file's path, which CMake passes absolute).
std::string stylesPath()
{
  return (fs::path(__FILE__).parent_path().parent_path().parent_path() / "config" / "world_styles.yaml").string();
}

/// A smaller loop building (30 x 24 m) for the tests that need several worlds.
sp::WorldConfig smallConfig()
{
  sp::WorldConfig c;
  c.width = 30.0;
  c.height = 24.0;
  return c;
}

std::string readBytes(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// A fresh, empty scratch folder.
fs::path scratch(const std::string& name)
{
  const fs::path p = fs::temp_directory_path() / ("sp_world_test_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

/// The default building, generated once for the read-only tests.
const sp::World& defaultWorld()
{
  static const sp::World world = sp::generateWorld(sp::WorldConfig(), 42);
  return world;
}

const char* const FILES[] = {"map.yaml",   "map.png",    "labels.png", "objects.yaml",
                             "doors.yaml", "rooms.yaml", "preview.png"};

/// Cells of closed door leaves: the opening rectangle of each closed door.
cv::Mat closedLeafMask(const sp::World& w)
{
  cv::Mat mask = cv::Mat::zeros(w.occupancy.size(), CV_8UC1);
  for (const auto& d : w.doors)
  {
    if (d.state != sp::DoorState::CLOSED)
    {
      continue;
    }
    const double nx = std::cos(d.yaw);
    const double ny = std::sin(d.yaw);
    for (double a = -0.5 * d.width + 0.5 * w.resolution; a < 0.5 * d.width; a += 0.5 * w.resolution)
    {
      for (double n = -w.wall_thickness; n <= w.wall_thickness; n += 0.5 * w.resolution)
      {
        int col = 0;
        int row = 0;
        if (w.worldToCell(d.x - ny * a + nx * n, d.y + nx * a + ny * n, &col, &row))
        {
          mask.at<uint8_t>(row, col) = 1;
        }
      }
    }
  }
  return mask;
}

/// 4-connected BFS from a free corridor cell over free cells and closed leaves; returns the reached mask.
cv::Mat reachFromCorridor(const sp::World& w)
{
  const cv::Mat leaves = closedLeafMask(w);
  cv::Mat reached = cv::Mat::zeros(w.occupancy.size(), CV_8UC1);
  std::vector<cv::Point> queue;
  for (int r = 0; r < w.labels.rows && queue.empty(); ++r)
  {
    for (int c = 0; c < w.labels.cols && queue.empty(); ++c)
    {
      if (w.labels.at<uint8_t>(r, c) == sp::CLASS_CORRIDOR)
      {
        queue.emplace_back(c, r);
        reached.at<uint8_t>(r, c) = 1;
      }
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head)
  {
    const cv::Point p = queue[head];
    const cv::Point nb[4] = {{p.x - 1, p.y}, {p.x + 1, p.y}, {p.x, p.y - 1}, {p.x, p.y + 1}};
    for (const auto& q : nb)
    {
      if (q.x < 0 || q.y < 0 || q.x >= w.occupancy.cols || q.y >= w.occupancy.rows || reached.at<uint8_t>(q) != 0)
      {
        continue;
      }
      if (w.occupancy.at<uint8_t>(q) == sp::OCCUPANCY_FREE || leaves.at<uint8_t>(q) != 0)
      {
        reached.at<uint8_t>(q) = 1;
        queue.push_back(q);
      }
    }
  }
  return reached;
}

}  // namespace

TEST(WorldGenerator, SameSeedGivesByteIdenticalFiles)
{
  const fs::path a = scratch("det_a");
  const fs::path b = scratch("det_b");
  std::string error;
  ASSERT_TRUE(sp::writeWorld(sp::generateWorld(sp::WorldConfig(), 7), a.string(), &error)) << error;
  ASSERT_TRUE(sp::writeWorld(sp::generateWorld(sp::WorldConfig(), 7), b.string(), &error)) << error;
  for (const char* name : FILES)
  {
    const std::string bytes = readBytes(a / name);
    EXPECT_GT(bytes.size(), 100u) << name;
    EXPECT_EQ(bytes, readBytes(b / name)) << name;
  }
  // Only the seven files: the staging folder is gone.
  EXPECT_EQ(std::distance(fs::directory_iterator(a), fs::directory_iterator()), 7);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(WorldGenerator, DifferentSeedsGiveDifferentBuildings)
{
  const sp::World w1 = sp::generateWorld(smallConfig(), 1);
  const sp::World w2 = sp::generateWorld(smallConfig(), 2);
  ASSERT_EQ(w1.occupancy.size(), w2.occupancy.size());
  EXPECT_GT(cv::countNonZero(w1.occupancy != w2.occupancy), 1000);
  EXPECT_NE(sp::doorsYaml(w1), sp::doorsYaml(w2));
}

TEST(WorldGenerator, DefaultBuildingHasTheConfiguredGeometry)
{
  const sp::World& w = defaultWorld();
  // 60 x 40 m plus a 1 m margin at 0.05 m per cell.
  EXPECT_EQ(w.occupancy.cols, 1240);
  EXPECT_EQ(w.occupancy.rows, 840);
  EXPECT_DOUBLE_EQ(w.origin_x, -1.0);
  EXPECT_DOUBLE_EQ(w.origin_y, -1.0);
  EXPECT_NEAR(w.wall_thickness, 0.15, 1e-9);
  EXPECT_EQ(w.occupancy.at<uint8_t>(0, 0), sp::OCCUPANCY_UNKNOWN);  // outside
  // The facade (0.3 m = 6 cells) starts at the building edge x = 0, i.e. column 20.
  const int row = w.occupancy.rows / 2;
  EXPECT_EQ(w.occupancy.at<uint8_t>(row, 19), sp::OCCUPANCY_UNKNOWN);
  for (int c = 20; c < 26; ++c)
  {
    EXPECT_EQ(w.occupancy.at<uint8_t>(row, c), sp::OCCUPANCY_OCCUPIED) << c;
  }
  ASSERT_GT(w.rooms.size(), 20u);
  EXPECT_EQ(w.rooms[0].type, "corridor");
  for (std::size_t i = 0; i < w.rooms.size(); ++i)
  {
    EXPECT_EQ(w.rooms[i].id, static_cast<int>(i));
    EXPECT_EQ(sp::placeClassId(w.rooms[i].type), w.rooms[i].class_id);
    EXPECT_FALSE(w.rooms[i].door_ids.empty()) << "room " << i;
  }
  std::map<std::string, int> count;
  for (const auto& r : w.rooms)
  {
    ++count[r.type];
  }
  // min_count of the default room types.
  EXPECT_GE(count["kitchen"], 1);
  EXPECT_GE(count["toilet"], 1);
  EXPECT_GE(count["meeting"], 1);
  EXPECT_GE(count["office"], 10);
  EXPECT_LE(count["kitchen"], 3);
}

TEST(WorldGenerator, LabelsOnlyOnFreeCellsAndEveryFreeCellLabelled)
{
  const sp::World& w = defaultWorld();
  ASSERT_EQ(w.labels.type(), CV_8UC1);
  const cv::Mat free = w.occupancy == sp::OCCUPANCY_FREE;
  const cv::Mat labelled = w.labels != 0;
  EXPECT_EQ(cv::countNonZero(labelled & ~free), 0);
  EXPECT_EQ(cv::countNonZero(free & ~labelled), 0);
  // The class table lists exactly the ids present.
  std::set<int> present;
  for (int r = 0; r < w.labels.rows; ++r)
  {
    for (int c = 0; c < w.labels.cols; ++c)
    {
      if (w.labels.at<uint8_t>(r, c) != 0)
      {
        present.insert(w.labels.at<uint8_t>(r, c));
      }
    }
  }
  std::set<int> listed;
  for (const auto& e : w.classes)
  {
    listed.insert(e.first);
    EXPECT_EQ(sp::placeClasses().at(e.first), e.second);
  }
  EXPECT_EQ(present, listed);
  EXPECT_EQ(present.count(sp::CLASS_CORRIDOR), 1u);
  EXPECT_EQ(present.count(sp::CLASS_DOORWAY), 1u);
  EXPECT_EQ(present.count(sp::CLASS_OFFICE), 1u);
}

TEST(WorldGenerator, RoomFloorCarriesTheRoomClass)
{
  const sp::World& w = defaultWorld();
  for (const auto& room : w.rooms)
  {
    int own = 0;
    int doorway = 0;
    int other = 0;
    for (const auto& r : room.interior)
    {
      for (double y = r.y_min + 0.5 * w.resolution; y < r.y_max; y += w.resolution)
      {
        for (double x = r.x_min + 0.5 * w.resolution; x < r.x_max; x += w.resolution)
        {
          int col = 0;
          int row = 0;
          ASSERT_TRUE(w.worldToCell(x, y, &col, &row));
          const int label = w.labels.at<uint8_t>(row, col);
          own += label == room.class_id ? 1 : 0;
          doorway += label == sp::CLASS_DOORWAY ? 1 : 0;
          other += (label != 0 && label != room.class_id && label != sp::CLASS_DOORWAY) ? 1 : 0;
        }
      }
    }
    EXPECT_EQ(other, 0) << "room " << room.id;
    EXPECT_GT(own, 10 * doorway) << "room " << room.id;
  }
}

TEST(WorldGenerator, EveryRoomIsReachableFromTheCorridor)
{
  for (uint64_t seed : {42u, 3u})
  {
    const sp::World w = seed == 42u ? defaultWorld() : sp::generateWorld(smallConfig(), seed);
    const cv::Mat reached = reachFromCorridor(w);
    const cv::Mat free = w.occupancy == sp::OCCUPANCY_FREE;
    // Not a single free cell is cut off, by walls, furniture or open / half-open leaves.
    EXPECT_EQ(cv::countNonZero(free & (reached == 0)), 0) << "seed " << seed;
    for (const auto& room : w.rooms)
    {
      const auto& r = room.interior.front();
      int col = 0;
      int row = 0;
      bool hit = false;
      for (double y = r.y_min + 0.025; y < r.y_max && !hit; y += 0.05)
      {
        for (double x = r.x_min + 0.025; x < r.x_max && !hit; x += 0.05)
        {
          hit = w.worldToCell(x, y, &col, &row) && reached.at<uint8_t>(row, col) != 0;
        }
      }
      EXPECT_TRUE(hit) << "room " << room.id << " seed " << seed;
    }
  }
}

TEST(WorldGenerator, DoorsSitInWallsBetweenTheirRooms)
{
  const sp::World& w = defaultWorld();
  const sp::WorldConfig config;
  ASSERT_GT(w.doors.size(), w.rooms.size() - 1);  // every room has a door, some two
  const double res = w.resolution;
  std::map<sp::DoorState, int> states;
  for (const auto& d : w.doors)
  {
    ++states[d.state];
    EXPECT_GE(d.width, config.door_width.min - 0.5 * res) << d.id;
    EXPECT_LE(d.width, config.door_width.max + 0.5 * res) << d.id;
    EXPECT_NE(d.room_a, d.room_b);
    const double nx = std::cos(d.yaw);
    const double ny = std::sin(d.yaw);
    EXPECT_NEAR(std::fabs(nx) + std::fabs(ny), 1.0, 1e-9) << "walls are axis-aligned";
    // Just beyond the wall faces: room_a behind, room_b in front.
    const double off = 0.5 * w.wall_thickness + 0.5 * res;
    EXPECT_TRUE(w.rooms[d.room_a].contains(d.x - nx * off, d.y - ny * off, 1e-6)) << d.id;
    EXPECT_TRUE(w.rooms[d.room_b].contains(d.x + nx * off, d.y + ny * off, 1e-6)) << d.id;
    // The centre lies on the wall line of room_b's outline.
    const auto& o = w.rooms[d.room_b].outline;
    const double line = std::fabs(nx) > 0.5 ? d.x : d.y;
    const double edge = std::fabs(nx) > 0.5 ? (nx > 0 ? o.x_min : o.x_max) : (ny > 0 ? o.y_min : o.y_max);
    EXPECT_NEAR(line, edge, 1e-9) << d.id;
    // Jambs: wall cells just beyond both ends of the opening, on the wall centre line.
    for (int s = -1; s <= 1; s += 2)
    {
      const double a = s * (0.5 * d.width + 0.5 * res);
      int col = 0;
      int row = 0;
      ASSERT_TRUE(w.worldToCell(d.x - ny * a - nx * 0.25 * res, d.y + nx * a - ny * 0.25 * res, &col, &row));
      EXPECT_EQ(w.occupancy.at<uint8_t>(row, col), sp::OCCUPANCY_OCCUPIED) << "door " << d.id << " jamb " << s;
    }
    // Through the middle of the opening: free unless the door is closed, then a leaf blocks it.
    int blocked = 0;
    for (double n = -0.5 * w.wall_thickness + 0.25 * res; n < 0.5 * w.wall_thickness; n += 0.5 * res)
    {
      int col = 0;
      int row = 0;
      ASSERT_TRUE(w.worldToCell(d.x + nx * n, d.y + ny * n, &col, &row));
      blocked += w.occupancy.at<uint8_t>(row, col) == sp::OCCUPANCY_OCCUPIED ? 1 : 0;
    }
    if (d.state == sp::DoorState::CLOSED)
    {
      EXPECT_GT(blocked, 0) << d.id;
      EXPECT_DOUBLE_EQ(d.opening_angle, 0.0);
    }
    else
    {
      EXPECT_EQ(blocked, 0) << d.id;
    }
    if (d.state == sp::DoorState::HALF_OPEN)
    {
      EXPECT_GE(d.opening_angle, config.half_open_angle.min);
      EXPECT_LE(d.opening_angle, config.half_open_angle.max);
    }
    // Registered with both rooms.
    const auto& ida = w.rooms[d.room_a].door_ids;
    const auto& idb = w.rooms[d.room_b].door_ids;
    EXPECT_NE(std::find(ida.begin(), ida.end(), d.id), ida.end());
    EXPECT_NE(std::find(idb.begin(), idb.end(), d.id), idb.end());
  }
  EXPECT_GT(states[sp::DoorState::OPEN], 0);
  EXPECT_GT(states[sp::DoorState::HALF_OPEN], 0);
  EXPECT_GT(states[sp::DoorState::CLOSED], 0);
}

TEST(WorldGenerator, ObjectsAndFurnitureLieInsideTheirRooms)
{
  const sp::World& w = defaultWorld();
  ASSERT_GT(w.objects.size(), 50u);
  std::set<std::string> types;
  for (std::size_t i = 0; i < w.objects.size(); ++i)
  {
    const auto& o = w.objects[i];
    EXPECT_EQ(o.id, static_cast<int>(i));
    ASSERT_GE(o.room_id, 0);
    ASSERT_LT(o.room_id, static_cast<int>(w.rooms.size()));
    EXPECT_TRUE(w.rooms[o.room_id].contains(o.x, o.y, 1e-6)) << o.type << " " << o.id;
    EXPECT_GE(o.z, 0.0);
    EXPECT_LT(o.z, 3.0);
    types.insert(o.type);
  }
  // Toilets and washbasins have probability 1 in the (at least one) toilet room; dozens of offices and people trials.
  for (const char* t : {"monitor", "person", "toilet", "washbasin"})
  {
    EXPECT_EQ(types.count(t), 1u) << t;
  }
  for (const auto& f : w.furniture)
  {
    const auto& room = w.rooms[f.room_id];
    EXPECT_TRUE(room.contains(f.rect.x_min, f.rect.y_min, 1e-6) && room.contains(f.rect.x_max, f.rect.y_max, 1e-6))
        << f.kind;
    if (f.legs_only)
    {
      continue;
    }
    // Furniture is occupied in the map (the centre cell of every piece, chairs included).
    int col = 0;
    int row = 0;
    ASSERT_TRUE(w.worldToCell(0.5 * (f.rect.x_min + f.rect.x_max), 0.5 * (f.rect.y_min + f.rect.y_max), &col, &row));
    EXPECT_EQ(w.occupancy.at<uint8_t>(row, col), sp::OCCUPANCY_OCCUPIED) << f.kind;
  }
}

TEST(WorldGenerator, FurnitureObjectsAreTheWorkSurfacesOfTheListedKinds)
{
  sp::World w = defaultWorld();
  const std::size_t objects_before = w.objects.size();
  std::size_t benches = 0, desks = 0;
  for (const auto& f : w.furniture)
  {
    benches += f.kind == "bench" ? 1 : 0;
    desks += f.kind == "desk" ? 1 : 0;
  }
  ASSERT_GT(benches, 0u);
  ASSERT_GT(desks, 0u);
  std::size_t added = 0;
  std::string error;
  ASSERT_TRUE(sp::addFurnitureObjects({"desk", "bench"}, &w, &added, &error)) << error;
  EXPECT_EQ(added, benches + desks);
  ASSERT_EQ(w.objects.size(), objects_before + added);
  std::size_t k = objects_before;
  for (const auto& f : w.furniture)
  {
    if (f.kind != "bench" && f.kind != "desk")
    {
      continue;
    }
    const auto& o = w.objects[k];
    EXPECT_EQ(o.id, static_cast<int>(k));  // ids continue World::objects
    EXPECT_EQ(o.type, f.kind);
    EXPECT_DOUBLE_EQ(o.x, 0.5 * (f.rect.x_min + f.rect.x_max));
    EXPECT_DOUBLE_EQ(o.y, 0.5 * (f.rect.y_min + f.rect.y_max));
    EXPECT_DOUBLE_EQ(o.z, f.height);  // the top surface
    EXPECT_EQ(o.room_id, f.room_id);
    EXPECT_EQ(w.rooms[o.room_id].type, f.kind == "bench" ? "lab" : "office") << o.id;  // the built-in style's rooms
    ++k;
  }
  // Nothing listed: nothing added. An unknown kind, one that is an object type already (cabinet), or a kind given
  // twice is an error naming it, and the world is left as it was.
  ASSERT_TRUE(sp::addFurnitureObjects({}, &w, &added, &error));
  EXPECT_EQ(added, 0u);
  const std::size_t n = w.objects.size();
  for (const std::vector<std::string>& bad : {std::vector<std::string>{"sofa"}, std::vector<std::string>{"cabinet"},
                                              std::vector<std::string>{"desk", "desk"}})
  {
    error.clear();
    EXPECT_FALSE(sp::addFurnitureObjects(bad, &w, &added, &error));
    EXPECT_NE(error.find("'" + bad.front() + "'"), std::string::npos) << error;
    EXPECT_EQ(w.objects.size(), n);
  }
}

TEST(WorldGenerator, EveryStyleGenerates)
{
  const std::string path = stylesPath();
  if (!fs::exists(path))
  {
    GTEST_SKIP() << "style file not found at " << path;
  }
  std::vector<std::string> names;
  std::string error;
  ASSERT_TRUE(sp::listWorldStyles(path, &names, &error)) << error;
  for (const char* expected : {"office_corridor", "l_shape", "t_junction", "loop"})
  {
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  }
  for (const auto& name : names)
  {
    sp::WorldConfig config;
    ASSERT_TRUE(sp::loadWorldConfig(path, name, &config, &error)) << error;
    EXPECT_EQ(config.style, name);
    sp::World w;
    ASSERT_TRUE(sp::generateWorld(config, 11, &w, &error)) << name << ": " << error;
    EXPECT_EQ(w.style, name);
    EXPECT_GT(w.rooms.size(), 10u) << name;
    EXPECT_EQ(cv::countNonZero((w.labels != 0) & (w.occupancy != sp::OCCUPANCY_FREE)), 0) << name;
    const cv::Mat reached = reachFromCorridor(w);
    EXPECT_EQ(cv::countNonZero((w.occupancy == sp::OCCUPANCY_FREE) & (reached == 0)), 0) << name;
    for (const auto& d : w.doors)
    {
      EXPECT_GE(d.width, config.door_width.min - 0.5 * config.resolution) << name;
      EXPECT_LE(d.width, config.door_width.max + 0.5 * config.resolution) << name;
    }
  }
  sp::WorldConfig straight;
  ASSERT_TRUE(sp::loadWorldConfig(path, "office_corridor", &straight, &error)) << error;
  EXPECT_EQ(straight.layout, sp::WorldLayout::STRAIGHT);
  EXPECT_DOUBLE_EQ(straight.height, 15.0);
}

/// The ring layout exists for the localization experiment: after a quarter turn about the building's centre the
/// occupancy grid must be the same cell for cell (walls, door gaps, open leaves), and so must the corridor and
/// doorway labels; the room types are what differs.
TEST(WorldGenerator, RingLayoutIsTheSameAfterAQuarterTurn)
{
  const std::string path =
      (fs::path(__FILE__).parent_path().parent_path().parent_path() / "config" / "ambiguous_worlds.yaml").string();
  if (!fs::exists(path))
  {
    GTEST_SKIP() << "style file not found at " << path;
  }
  sp::WorldConfig config;
  std::string error;
  ASSERT_TRUE(sp::loadWorldConfig(path, "ambiguous_ring", &config, &error)) << error;
  ASSERT_EQ(config.layout, sp::WorldLayout::RING);
  int differing_types = 0;
  for (uint64_t seed : {1, 2, 3})
  {
    sp::World w;
    ASSERT_TRUE(sp::generateWorld(config, seed, &w, &error)) << error;
    ASSERT_EQ(w.occupancy.rows, w.occupancy.cols);
    EXPECT_EQ(w.rooms.size(), 21u);  // 5 rooms a side (35 m) and the corridor
    EXPECT_EQ(w.doors.size(), 20u);
    cv::Mat turned;
    cv::rotate(w.occupancy, turned, cv::ROTATE_90_CLOCKWISE);
    EXPECT_EQ(cv::countNonZero(turned != w.occupancy), 0) << "seed " << seed;
    const cv::Mat shared = (w.labels == sp::CLASS_CORRIDOR) | (w.labels == sp::CLASS_DOORWAY);
    cv::Mat shared_turned;
    cv::rotate(shared, shared_turned, cv::ROTATE_90_CLOCKWISE);
    EXPECT_EQ(cv::countNonZero(shared_turned != shared), 0) << "seed " << seed;
    // A room's twin a quarter turn on: the room whose interior holds the turned centre.
    const double cx = w.origin_x + 0.5 * w.occupancy.cols * w.resolution;
    const double cy = w.origin_y + 0.5 * w.occupancy.rows * w.resolution;
    for (std::size_t r = 1; r < w.rooms.size(); ++r)
    {
      const sp::WorldRect& in = w.rooms[r].interior.at(0);
      const double x = 0.5 * (in.x_min + in.x_max) - cx;
      const double y = 0.5 * (in.y_min + in.y_max) - cy;
      int twin = -1;
      for (std::size_t q = 1; q < w.rooms.size(); ++q)
      {
        twin = w.rooms[q].contains(cx - y, cy + x) ? static_cast<int>(q) : twin;
      }
      ASSERT_GT(twin, 0) << "room " << r << " has no twin";
      differing_types += w.rooms[r].type != w.rooms[static_cast<std::size_t>(twin)].type ? 1 : 0;
    }
  }
  EXPECT_GT(differing_types, 20) << "the room types should tell the quarters apart";
}

TEST(WorldGenerator, StyleFileDefaultsMatchTheBuiltInDefaults)
{
  const std::string path = stylesPath();
  if (!fs::exists(path))
  {
    GTEST_SKIP() << "style file not found at " << path;
  }
  sp::WorldConfig from_file;
  std::string error;
  ASSERT_TRUE(sp::loadWorldConfig(path, "loop", &from_file, &error)) << error;
  from_file.style = "default";
  const sp::World a = sp::generateWorld(from_file, 5);
  const sp::World b = sp::generateWorld(sp::WorldConfig(), 5);
  EXPECT_EQ(cv::countNonZero(a.occupancy != b.occupancy), 0);
  EXPECT_EQ(cv::countNonZero(a.labels != b.labels), 0);
  EXPECT_EQ(sp::objectsYaml(a), sp::objectsYaml(b));
  EXPECT_EQ(sp::roomsYaml(a), sp::roomsYaml(b));
  // The empty style name picks default_style (loop).
  sp::WorldConfig by_default;
  ASSERT_TRUE(sp::loadWorldConfig(path, "", &by_default, &error)) << error;
  EXPECT_EQ(by_default.style, "loop");
}

TEST(WorldGenerator, WallRoughnessOnlyAddsBumpsOnWallFaces)
{
  // Roughening runs after everything else, so the smooth and the rough building share all other cells.
  sp::WorldConfig smooth = smallConfig();
  smooth.wall_roughness = 0.0;
  sp::WorldConfig rough = smallConfig();
  rough.wall_roughness = 0.5;
  rough.wall_bump_depth = {0.05, 0.1};  // 1..2 cells
  const sp::World a = sp::generateWorld(smooth, 8);
  const sp::World b = sp::generateWorld(rough, 8);
  const cv::Mat added = (a.occupancy == sp::OCCUPANCY_FREE) & (b.occupancy == sp::OCCUPANCY_OCCUPIED);
  const cv::Mat removed = (a.occupancy != sp::OCCUPANCY_FREE) & (b.occupancy == sp::OCCUPANCY_FREE);
  EXPECT_EQ(cv::countNonZero(removed), 0);
  const int n_added = cv::countNonZero(added);
  const int n_free = cv::countNonZero(a.occupancy == sp::OCCUPANCY_FREE);
  EXPECT_GT(n_added, 1000);
  EXPECT_LT(n_added, n_free / 20);  // a thin skin, not clutter
  // Every bump cell touches (4-neighbourhood, up to 2 cells deep) a cell that was solid in the smooth building.
  for (int r = 2; r < added.rows - 2; ++r)
  {
    for (int c = 2; c < added.cols - 2; ++c)
    {
      if (added.at<uint8_t>(r, c) == 0)
      {
        continue;
      }
      bool near_solid = false;
      for (int d = 1; d <= 2 && !near_solid; ++d)
      {
        near_solid = a.occupancy.at<uint8_t>(r - d, c) == sp::OCCUPANCY_OCCUPIED ||
                     a.occupancy.at<uint8_t>(r + d, c) == sp::OCCUPANCY_OCCUPIED ||
                     a.occupancy.at<uint8_t>(r, c - d) == sp::OCCUPANCY_OCCUPIED ||
                     a.occupancy.at<uint8_t>(r, c + d) == sp::OCCUPANCY_OCCUPIED;
      }
      ASSERT_TRUE(near_solid) << "bump cell (" << c << ", " << r << ") floats in free space";
    }
  }
  // Labels follow the free cells, and every free cell stays reachable.
  EXPECT_EQ(cv::countNonZero((b.labels != 0) & (b.occupancy != sp::OCCUPANCY_FREE)), 0);
  EXPECT_EQ(cv::countNonZero((b.occupancy == sp::OCCUPANCY_FREE) & (b.labels == 0)), 0);
  const cv::Mat reached = reachFromCorridor(b);
  EXPECT_EQ(cv::countNonZero((b.occupancy == sp::OCCUPANCY_FREE) & (reached == 0)), 0);
  EXPECT_EQ(a.rooms.size(), b.rooms.size());
  EXPECT_EQ(sp::doorsYaml(a), sp::doorsYaml(b));
}

TEST(WorldGenerator, CorridorPiersDoorNichesAndSeeThroughDesks)
{
  sp::WorldConfig c = smallConfig();
  c.corridor_pier_density = 0.2;
  c.corridor_pier_depth = {0.2, 0.4};
  c.door_recess_probability = 1.0;
  c.desk_legs_probability = 1.0;
  c.pedestal_probability = 0.0;
  const sp::World w = sp::generateWorld(c, 3);
  int piers = 0;
  int desks = 0;
  for (const auto& f : w.furniture)
  {
    if (f.kind == "pier")
    {
      ++piers;
      EXPECT_EQ(f.room_id, 0);
      EXPECT_TRUE(w.rooms[0].contains(0.5 * (f.rect.x_min + f.rect.x_max), 0.5 * (f.rect.y_min + f.rect.y_max)));
      EXPECT_LE(std::min(f.rect.width(), f.rect.height()), 0.5 + 1e-9);  // depth into the corridor
      int col = 0;
      int row = 0;
      ASSERT_TRUE(w.worldToCell(0.5 * (f.rect.x_min + f.rect.x_max), 0.5 * (f.rect.y_min + f.rect.y_max), &col, &row));
      EXPECT_EQ(w.occupancy.at<uint8_t>(row, col), sp::OCCUPANCY_OCCUPIED);
    }
    if (f.kind == "desk" || f.kind == "bench")
    {
      ++desks;
      // Legs only: the middle of the top is free floor at laser height, a corner cell is a leg.
      EXPECT_TRUE(f.legs_only) << f.kind;
      int col = 0;
      int row = 0;
      ASSERT_TRUE(w.worldToCell(0.5 * (f.rect.x_min + f.rect.x_max), 0.5 * (f.rect.y_min + f.rect.y_max), &col, &row));
      EXPECT_EQ(w.occupancy.at<uint8_t>(row, col), sp::OCCUPANCY_FREE) << f.kind;
      ASSERT_TRUE(w.worldToCell(f.rect.x_min + 0.01, f.rect.y_min + 0.01, &col, &row));
      EXPECT_EQ(w.occupancy.at<uint8_t>(row, col), sp::OCCUPANCY_OCCUPIED) << f.kind;
    }
  }
  // The small loop has ~80 m of corridor walls and ~20 corridor doors: dozens of piers (each door gives up to two).
  EXPECT_GT(piers, 20);
  EXPECT_GT(desks, 5);
  const cv::Mat reached = reachFromCorridor(w);
  EXPECT_EQ(cv::countNonZero((w.occupancy == sp::OCCUPANCY_FREE) & (reached == 0)), 0);
  EXPECT_EQ(cv::countNonZero((w.labels != 0) & (w.occupancy != sp::OCCUPANCY_FREE)), 0);
  // Determinism with the new features on.
  const sp::World again = sp::generateWorld(c, 3);
  EXPECT_EQ(cv::countNonZero(w.occupancy != again.occupancy), 0);
  EXPECT_EQ(sp::objectsYaml(w), sp::objectsYaml(again));
}

TEST(WorldConfig, StylesMergeOverDefaultsKeyByKey)
{
  const std::string yaml = R"(
default_style: small
defaults:
  width: 30.0
  room_types:
    office: {weight: 2.0}
styles:
  small:
    height: 25.0
    room_types:
      office: {area: [5.0, 20.0]}
      lab: {objects: {robot: {placement: floor, probability: 0.5, z: 0.4}}}
)";
  sp::WorldConfig c;
  std::string error;
  ASSERT_TRUE(sp::parseWorldConfig(yaml, "", &c, &error)) << error;
  EXPECT_EQ(c.style, "small");
  EXPECT_DOUBLE_EQ(c.width, 30.0);
  EXPECT_DOUBLE_EQ(c.height, 25.0);
  EXPECT_DOUBLE_EQ(c.resolution, 0.05);  // not given: built-in default
  const sp::RoomTypeConfig* office = nullptr;
  const sp::RoomTypeConfig* lab = nullptr;
  for (const auto& t : c.room_types)
  {
    office = t.name == "office" ? &t : office;
    lab = t.name == "lab" ? &t : lab;
  }
  ASSERT_NE(office, nullptr);
  ASSERT_NE(lab, nullptr);
  EXPECT_DOUBLE_EQ(office->weight, 2.0);    // from defaults
  EXPECT_DOUBLE_EQ(office->area.min, 5.0);  // from the style
  EXPECT_DOUBLE_EQ(office->area.max, 20.0);
  EXPECT_EQ(office->furniture.count("desk"), 1u);  // built-in, untouched
  ASSERT_FALSE(lab->objects.empty());
  EXPECT_EQ(lab->objects.back().type, "robot");
  EXPECT_EQ(lab->objects.back().placement, sp::ObjectPlacement::FLOOR);
  EXPECT_DOUBLE_EQ(lab->objects.back().z, 0.4);
  EXPECT_EQ(lab->objects.size(), 4u);  // monitor, oscilloscope, fire_extinguisher + robot
}

TEST(WorldConfig, BadConfigsGiveClearErrors)
{
  struct Case
  {
    const char* yaml;
    const char* style;
    const char* expected;  // substring of the message
  };
  const Case cases[] = {
      {"defaults: {widht: 3}", "", "widht: unknown key"},
      {"defaults: {width: abc}", "", "width: expected a number"},
      {"defaults: {door_width: [1.2, 0.7]}", "", "door_width"},
      {"defaults: {door_width: 0.9}", "", "door_width: expected [min, max]"},
      {"defaults: {door_closed_probability: 0.5}", "", "must be 1"},
      {"defaults: {layout: spiral}", "", "unknown layout 'spiral'"},
      {"styles: {a: {width: 60}}", "b", "unknown style 'b' (known: a)"},
      {"defaults: {room_types: {garage: {weight: 1}}}", "", "'garage' is not a room class"},
      {"defaults: {room_types: {office: {furniture: {sofa: 1}}}}", "", "unknown kind 'sofa'"},
      {"defaults: {room_types: {office: {objects: {cup: {placement: shelf}}}}}", "", "unknown placement 'shelf'"},
      {"defaults: {width: 10}", "", "layout loop: width and height must be >="},
      {"defaults: [1, 2]", "", "expected a mapping"},
      {"defaults: {width: [", "", "YAML error at line"},
      {"colours: {}", "", "colours: unknown key"},
      {"defaults: {wall_roughness: 1.5}", "", "wall_roughness"},
      {"defaults: {corridor_pier_depth: [0.5, 0.1]}", "", "corridor_pier_depth"},
      {"defaults: {chair_radius: 0.1}", "", "chair_radius: expected [min, max]"},
      {"defaults: {layout: ring, width: 30, height: 20}", "", "layout ring: the building is square"},
      {"defaults: {layout: ring, width: 14, height: 14}", "", "layout ring: width must be >="},
      {"defaults: {layout: ring, width: 40, height: 40}", "", "layout ring: wall_thickness must be an even number"},
      {"defaults: {layout: ring, width: 40, height: 40, wall_thickness: 0.1}", "",
       "layout ring: second_door_probability must be 0"},
  };
  for (const auto& c : cases)
  {
    sp::WorldConfig config;
    config.width = 123.0;
    std::string error;
    EXPECT_FALSE(sp::parseWorldConfig(c.yaml, c.style, &config, &error)) << c.yaml;
    EXPECT_NE(error.find(c.expected), std::string::npos) << c.yaml << " -> " << error;
    EXPECT_EQ(error.rfind("<yaml>: ", 0), 0u) << error;
    EXPECT_DOUBLE_EQ(config.width, 123.0) << "config changed on error";
  }
  sp::WorldConfig config;
  std::string error;
  EXPECT_FALSE(sp::loadWorldConfig("/nonexistent/styles.yaml", "", &config, &error));
  EXPECT_EQ(error, "/nonexistent/styles.yaml: cannot open file");
}

TEST(WorldConfig, GenerateRejectsInvalidConfigs)
{
  sp::WorldConfig c;
  c.room_types.clear();
  sp::World w;
  std::string error;
  EXPECT_FALSE(sp::generateWorld(c, 1, &w, &error));
  EXPECT_NE(error.find("invalid world config: room_types"), std::string::npos) << error;
  sp::WorldConfig narrow;
  narrow.door_width = {0.7, 3.5};  // wider than the narrowest room
  EXPECT_FALSE(sp::validateWorldConfig(narrow, &error));
  EXPECT_NE(error.find("room_width.min"), std::string::npos) << error;
  EXPECT_THROW(sp::generateWorld(c, 1), std::invalid_argument);
  EXPECT_TRUE(sp::validateWorldConfig(sp::WorldConfig(), &error)) << error;
}

TEST(WorldConfig, NamesRoundTrip)
{
  for (auto layout : {sp::WorldLayout::STRAIGHT, sp::WorldLayout::L_SHAPE, sp::WorldLayout::T_JUNCTION,
                      sp::WorldLayout::LOOP, sp::WorldLayout::RING})
  {
    sp::WorldLayout parsed = sp::WorldLayout::LOOP;
    ASSERT_TRUE(sp::parseWorldLayout(sp::worldLayoutName(layout), &parsed));
    EXPECT_EQ(parsed, layout);
  }
  sp::WorldLayout parsed = sp::WorldLayout::LOOP;
  EXPECT_TRUE(sp::parseWorldLayout("office_corridor", &parsed));
  EXPECT_EQ(parsed, sp::WorldLayout::STRAIGHT);
  EXPECT_FALSE(sp::parseWorldLayout("spiral", &parsed));
  EXPECT_EQ(sp::placeClassId("printer"), 9);
  EXPECT_EQ(sp::placeClassId("stairs"), 10);
  EXPECT_EQ(sp::placeClassId("garage"), -1);
  EXPECT_EQ(sp::placeClasses().size(), 10u);
  EXPECT_STREQ(sp::doorStateName(sp::DoorState::HALF_OPEN), "half_open");
}

TEST(WorldWriter, WrittenMapLoadsBackWithTheSameCells)
{
  const fs::path dir = scratch("roundtrip");
  const sp::World& w = defaultWorld();
  std::string error;
  ASSERT_TRUE(sp::writeWorld(w, dir.string(), &error)) << error;
  sp::LabelledMap map;
  ASSERT_TRUE(sp::LabelledMap::load((dir / "map.yaml").string(), &map, &error)) << error;
  ASSERT_EQ(map.width(), w.occupancy.cols);
  ASSERT_EQ(map.height(), w.occupancy.rows);
  EXPECT_DOUBLE_EQ(map.resolution(), w.resolution);
  EXPECT_DOUBLE_EQ(map.originX(), w.origin_x);
  EXPECT_EQ(cv::countNonZero(map.labels() != w.labels), 0);
  const cv::Mat free = map.states() == static_cast<uint8_t>(sp::CellState::FREE);
  EXPECT_EQ(cv::countNonZero(free != (w.occupancy == sp::OCCUPANCY_FREE)), 0);
  EXPECT_EQ(map.classes(), w.classes);
  // A cell-centre round trip through both coordinate conversions.
  double x = 0.0;
  double y = 0.0;
  int col = 0;
  int row = 0;
  w.cellToWorld(100, 200, &x, &y);
  map.worldToCell(x, y, &col, &row);
  EXPECT_EQ(col, 100);
  EXPECT_EQ(row, 200);
  // The text files describe the same world.
  const std::string doors = readBytes(dir / "doors.yaml");
  EXPECT_NE(doors.find("- {id: 0, x: "), std::string::npos);
  EXPECT_NE(doors.find("seed: 42"), std::string::npos);
  EXPECT_EQ(readBytes(dir / "objects.yaml"), sp::objectsYaml(w));
  const cv::Mat preview = sp::renderWorldPreview(w);
  EXPECT_EQ(preview.type(), CV_8UC3);
  EXPECT_GT(preview.cols, w.occupancy.cols);  // legend panel
  fs::remove_all(dir);
}

TEST(WorldWriter, FailureLeavesNoPartialOutput)
{
  const fs::path dir = scratch("fail");
  fs::create_directories(dir / "preview.png" / "blocker");  // a folder where a file must go
  const sp::World small = sp::generateWorld(smallConfig(), 9);
  std::string error;
  EXPECT_FALSE(sp::writeWorld(small, dir.string(), &error));
  EXPECT_NE(error.find("preview.png"), std::string::npos) << error;
  // Nothing but the blocker: no map files, no staging folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  // A file where the folder must go.
  const fs::path file = scratch("fail_file");
  std::ofstream(file.string()) << "x";
  EXPECT_FALSE(sp::writeWorld(small, (file / "sub").string(), &error));
  EXPECT_FALSE(sp::writeWorld(sp::World(), dir.string(), &error));
  fs::remove_all(dir);
  fs::remove(file);
}
