/**
 * @file world_writer.cpp
 * @brief Writing a generated world: the labelled map, objects.yaml, doors.yaml, rooms.yaml and preview.png.
 *
 * All numbers are printed with fixed precision (metres to 1 mm, radians to 1e-4) so that the same world gives
 * byte-identical files.
 */
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <string>
#include <vector>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/world_generator.h"

namespace semantic_places
{
namespace fs = std::filesystem;

namespace
{
std::string fmt(const char* format, double v)
{
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v == 0.0 ? 0.0 : v);  // no "-0.000"
  return buf;
}

std::string m3(double v)
{
  std::string s = fmt("%.3f", v);
  return s == "-0.000" ? "0.000" : s;
}

std::string r4(double v)
{
  std::string s = fmt("%.4f", v);
  return s == "-0.0000" ? "0.0000" : s;
}

std::string rectText(const WorldRect& r)
{
  return "[" + m3(r.x_min) + ", " + m3(r.y_min) + ", " + m3(r.x_max) + ", " + m3(r.y_max) + "]";
}

std::string header(const World& world, const std::string& what)
{
  return "# " + what + " of a world made by semantic_places generateWorld(); metres and radians in the map frame.\n" +
         "style: \"" + world.style + "\"\nlayout: " + worldLayoutName(world.layout) +
         "\nseed: " + std::to_string(world.seed) + "\n";
}

}  // namespace

std::string objectsYaml(const World& world)
{
  std::string s = header(world, "Objects") +
                  "# z: height of the object's centre above the floor; yaw: the direction it faces; room: room id "
                  "(0 = corridor).\nobjects:\n";
  if (world.objects.empty())
  {
    s = s.substr(0, s.size() - 1) + " []\n";
  }
  for (const auto& o : world.objects)
  {
    s += "  - {id: " + std::to_string(o.id) + ", type: " + o.type + ", x: " + m3(o.x) + ", y: " + m3(o.y) +
         ", z: " + m3(o.z) + ", yaw: " + r4(o.yaw) + ", room: " + std::to_string(o.room_id) + "}\n";
  }
  return s;
}

std::string doorsYaml(const World& world)
{
  std::string s = header(world, "Doors") +
                  "# x, y: centre of the opening on the wall centre line; yaw: wall normal from room_a into room_b;\n"
                  "# width: clear opening; state: open | half_open | closed (a closed leaf is occupied in map.png);\n"
                  "# opening_angle: leaf angle from closed; hinge_side: +1 hinge left of yaw, -1 right; the leaf\n"
                  "# swings into room_b. Room 0 is the corridor.\n"
                  "wall_thickness: " +
                  m3(world.wall_thickness) + "\ndoors:\n";
  if (world.doors.empty())
  {
    s = s.substr(0, s.size() - 1) + " []\n";
  }
  for (const auto& d : world.doors)
  {
    s += "  - {id: " + std::to_string(d.id) + ", x: " + m3(d.x) + ", y: " + m3(d.y) + ", yaw: " + r4(d.yaw) +
         ", width: " + m3(d.width) + ", state: " + doorStateName(d.state) + ", opening_angle: " + r4(d.opening_angle) +
         ", hinge_side: " + std::to_string(d.hinge_side) + ", room_a: " + std::to_string(d.room_a) +
         ", room_b: " + std::to_string(d.room_b) + "}\n";
  }
  return s;
}

std::string roomsYaml(const World& world)
{
  std::string s = header(world, "Rooms and furniture") +
                  "# Rectangles are [x_min, y_min, x_max, y_max]; outline: wall centre lines; interior: free floor.\n"
                  "rooms:\n";
  for (const auto& r : world.rooms)
  {
    s += "  - id: " + std::to_string(r.id) + "\n    type: " + r.type + "\n    class_id: " + std::to_string(r.class_id) +
         "\n    outline: " + rectText(r.outline) + "\n    interior: [";
    for (std::size_t i = 0; i < r.interior.size(); ++i)
    {
      s += (i == 0 ? "" : ", ") + rectText(r.interior[i]);
    }
    s += "]\n    doors: [";
    for (std::size_t i = 0; i < r.door_ids.size(); ++i)
    {
      s += (i == 0 ? "" : ", ") + std::to_string(r.door_ids[i]);
    }
    s += "]\n";
  }
  s += "# Furniture is occupied in map.png (a table only at its four legs, a chair as a disc in its rect).\n";
  s += world.furniture.empty() ? "furniture: []\n" : "furniture:\n";
  for (const auto& f : world.furniture)
  {
    s += "  - {kind: " + f.kind + ", rect: " + rectText(f.rect) + ", height: " + m3(f.height) + ", yaw: " + r4(f.yaw) +
         ", round: " + (f.round ? "true" : "false") + ", legs_only: " + (f.legs_only ? "true" : "false") +
         ", room: " + std::to_string(f.room_id) + "}\n";
  }
  return s;
}

namespace
{
constexpr double PI = 3.14159265358979323846;

cv::Scalar classColour(int id)
{
  switch (id)
  {
    case CLASS_CORRIDOR:
      return {150, 230, 250};
    case CLASS_DOORWAY:
      return {200, 110, 230};
    case CLASS_ROOM:
      return {215, 215, 215};
    case CLASS_OFFICE:
      return {240, 205, 165};
    case CLASS_KITCHEN:
      return {150, 225, 150};
    case CLASS_TOILET:
      return {225, 225, 120};
    case CLASS_LAB:
      return {140, 185, 245};
    case CLASS_MEETING:
      return {205, 175, 240};
    case CLASS_PRINTER:
      return {175, 175, 175};
    case CLASS_STAIRS:
      return {120, 155, 205};
    default:
      return {255, 255, 255};
  }
}

cv::Scalar doorColour(DoorState s)
{
  switch (s)
  {
    case DoorState::OPEN:
      return {0, 160, 0};
    case DoorState::HALF_OPEN:
      return {0, 140, 255};
    case DoorState::CLOSED:
      return {0, 0, 220};
  }
  return {0, 0, 0};
}

const cv::Scalar OBJECT_PALETTE[] = {{200, 0, 0},  {0, 120, 200}, {0, 150, 0},   {160, 0, 160},
                                     {0, 90, 160}, {130, 130, 0}, {60, 60, 200}, {200, 80, 80},
                                     {0, 0, 130},  {100, 0, 60},  {0, 100, 60},  {150, 60, 0}};

}  // namespace

cv::Mat renderWorldPreview(const World& world)
{
  const int scale = world.occupancy.cols < 700 ? 2 : 1;
  const int map_w = world.occupancy.cols * scale;
  const int map_h = world.occupancy.rows * scale;
  const int legend_w = 230;
  std::set<std::string> types;
  for (const auto& o : world.objects)
  {
    types.insert(o.type);
  }
  const int legend_rows = static_cast<int>(world.classes.size() + types.size()) + 9;
  cv::Mat img(std::max(map_h, 20 + 18 * legend_rows), map_w + legend_w, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat map_part = img(cv::Rect(0, 0, map_w, map_h));
  for (int r = 0; r < world.occupancy.rows; ++r)
  {
    const uint8_t* occ = world.occupancy.ptr<uint8_t>(r);
    const uint8_t* lab = world.labels.ptr<uint8_t>(r);
    for (int c = 0; c < world.occupancy.cols; ++c)
    {
      cv::Scalar colour(205, 205, 205);
      if (occ[c] == OCCUPANCY_OCCUPIED)
      {
        colour = cv::Scalar(0, 0, 0);
      }
      else if (occ[c] == OCCUPANCY_FREE)
      {
        colour = classColour(lab[c]);
      }
      cv::rectangle(map_part, cv::Rect(c * scale, r * scale, scale, scale), colour, cv::FILLED);
    }
  }
  // World point -> pixel centre.
  auto px = [&](double x, double y)
  {
    const double gx = (x - world.origin_x) / world.resolution;
    const double gy = world.occupancy.rows - (y - world.origin_y) / world.resolution;
    return cv::Point(static_cast<int>(std::lround(gx * scale)), static_cast<int>(std::lround(gy * scale)));
  };
  const cv::Scalar furniture_grey(80, 80, 80);
  for (const auto& f : world.furniture)
  {
    const cv::Point a = px(f.rect.x_min, f.rect.y_max);
    const cv::Point b = px(f.rect.x_max, f.rect.y_min);
    if (f.round)
    {
      cv::circle(img, (a + b) / 2, std::max(1, (b.x - a.x) / 2), furniture_grey, cv::FILLED);
    }
    else if (f.legs_only)
    {
      cv::rectangle(img, a, b - cv::Point(1, 1), cv::Scalar(120, 120, 120), 1);
    }
    else
    {
      cv::rectangle(img, a, b - cv::Point(1, 1), furniture_grey, cv::FILLED);
    }
  }
  for (const auto& d : world.doors)
  {
    const double nx = std::cos(d.yaw);
    const double ny = std::sin(d.yaw);
    const double lx = -ny * d.hinge_side;  // towards the hinge jamb
    const double ly = nx * d.hinge_side;
    const double face = 0.5 * world.wall_thickness;
    const double hx = d.x + lx * 0.5 * d.width + (d.state == DoorState::CLOSED ? 0.0 : nx * face);
    const double hy = d.y + ly * 0.5 * d.width + (d.state == DoorState::CLOSED ? 0.0 : ny * face);
    const double ca = std::cos(d.opening_angle);
    const double sa = std::sin(d.opening_angle);
    const double ex = hx + d.width * (-lx * ca + nx * sa);
    const double ey = hy + d.width * (-ly * ca + ny * sa);
    cv::line(img, px(hx, hy), px(ex, ey), doorColour(d.state), 2 * scale);
  }
  std::map<std::string, cv::Scalar> type_colour;
  int k = 0;
  for (const auto& t : types)
  {
    type_colour[t] = OBJECT_PALETTE[k++ % 12];
  }
  for (const auto& o : world.objects)
  {
    const cv::Point p = px(o.x, o.y);
    const cv::Scalar col = type_colour[o.type];
    cv::circle(img, p, 3 * scale, col, cv::FILLED);
    const cv::Point tip = p + cv::Point(static_cast<int>(std::lround(6 * scale * std::cos(o.yaw))),
                                        static_cast<int>(std::lround(-6 * scale * std::sin(o.yaw))));
    cv::line(img, p, tip, col, 1);
  }
  // Legend.
  const int x0 = map_w + 10;
  int y = 18;
  auto text = [&](const std::string& s, int x, int yy)
  { cv::putText(img, s, cv::Point(x, yy), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_8); };
  text(std::string("style ") + world.style + ", seed " + std::to_string(world.seed), x0, y);
  y += 22;
  for (const auto& c : world.classes)
  {
    cv::rectangle(img, cv::Rect(x0, y - 10, 14, 12), classColour(c.first), cv::FILLED);
    text(c.second, x0 + 22, y);
    y += 18;
  }
  cv::rectangle(img, cv::Rect(x0, y - 10, 14, 12), cv::Scalar(0, 0, 0), cv::FILLED);
  text("wall / occupied", x0 + 22, y);
  y += 18;
  cv::rectangle(img, cv::Rect(x0, y - 10, 14, 12), furniture_grey, cv::FILLED);
  text("furniture", x0 + 22, y);
  y += 22;
  const DoorState states[3] = {DoorState::OPEN, DoorState::HALF_OPEN, DoorState::CLOSED};
  for (DoorState s : states)
  {
    cv::line(img, cv::Point(x0, y - 4), cv::Point(x0 + 14, y - 4), doorColour(s), 2);
    text(std::string("door ") + doorStateName(s), x0 + 22, y);
    y += 18;
  }
  y += 4;
  for (const auto& t : type_colour)
  {
    cv::circle(img, cv::Point(x0 + 7, y - 4), 4, t.second, cv::FILLED);
    text(t.first, x0 + 22, y);
    y += 18;
  }
  return img;
}

bool worldToLabelledMap(const World& world, LabelledMap* map, std::string* error)
{
  if (world.occupancy.empty() || world.occupancy.size() != world.labels.size())
  {
    *error = "the world is empty or its label grid has another size";
    return false;
  }
  cv::Mat states(world.occupancy.size(), CV_8UC1);
  for (int r = 0; r < states.rows; ++r)
  {
    const uint8_t* occ = world.occupancy.ptr<uint8_t>(r);
    uint8_t* st = states.ptr<uint8_t>(r);
    for (int c = 0; c < states.cols; ++c)
    {
      st[c] = static_cast<uint8_t>(occ[c] == OCCUPANCY_FREE
                                       ? CellState::FREE
                                       : (occ[c] == OCCUPANCY_OCCUPIED ? CellState::OCCUPIED : CellState::UNKNOWN));
    }
  }
  return LabelledMap::create(states, world.labels, world.resolution, world.origin_x, world.origin_y, 0.0, world.classes,
                             map, error);
}

bool writeWorld(const World& world, const std::string& dir, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  if (world.occupancy.empty() || world.occupancy.size() != world.labels.size())
  {
    *err = dir + ": cannot write an empty world";
    return false;
  }
  LabelledMap map;
  if (!worldToLabelledMap(world, &map, err))
  {
    *err = dir + ": " + *err;
    return false;
  }
  map.setSource("semantic_places generateWorld: style " + world.style + ", layout " + worldLayoutName(world.layout) +
                ", seed " + std::to_string(world.seed) + " (procedural, exact ground truth)");
  map.setLicense("BSD (generated by the semantic_places package; no third-party data)");

  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
  {
    *err = dir + ": cannot create folder (" + ec.message() + ")";
    return false;
  }
  std::string pattern = (fs::path(dir) / ".world_staging.XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr)
  {
    *err = dir + ": cannot create a staging folder";
    return false;
  }
  const fs::path staging(pattern);
  auto fail = [&](const std::string& why)
  {
    *err = why;
    fs::remove_all(staging, ec);
    return false;
  };
  std::vector<uchar> png;
  if (!map.save(staging.string(), err))
  {
    return fail(*err);
  }
  if (!cv::imencode(".png", renderWorldPreview(world), png))
  {
    return fail(dir + "/preview.png: PNG encoding failed");
  }
  const std::pair<const char*, std::string> texts[] = {
      {"objects.yaml", objectsYaml(world)}, {"doors.yaml", doorsYaml(world)}, {"rooms.yaml", roomsYaml(world)}};
  for (const auto& t : texts)
  {
    if (!writeFileAtomic((staging / t.first).string(), t.second, err))
    {
      return fail(*err);
    }
  }
  if (!writeFileAtomic((staging / "preview.png").string(), png.data(), png.size(), err))
  {
    return fail(*err);
  }
  // Move everything into place, map.yaml last (it is what readers open first). A target that is a folder would
  // make its rename fail half-way, so that is checked before anything is moved.
  const char* names[] = {"map.png",    "labels.png",  "objects.yaml", "doors.yaml",
                         "rooms.yaml", "preview.png", "map.yaml"};
  for (const char* name : names)
  {
    if (fs::is_directory(fs::path(dir) / name, ec))
    {
      return fail((fs::path(dir) / name).string() + ": is a folder, cannot replace it");
    }
  }
  for (const char* name : names)
  {
    fs::rename(staging / name, fs::path(dir) / name, ec);
    if (ec)
    {
      return fail((fs::path(dir) / name).string() + ": cannot move into place (" + ec.message() + ")");
    }
  }
  fs::remove_all(staging, ec);
  return true;
}

}  // namespace semantic_places
