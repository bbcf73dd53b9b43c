/**
 * @file world_config.cpp
 * @brief The world generator's configuration: names, built-in defaults, validation and the style-file reader.
 *
 * The built-in defaults (WorldConfig::WorldConfig()) are the `defaults:` section of config/world_styles.yaml;
 * test_world_generator checks that the two agree.
 */
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "semantic_places/core/class_map.h"
#include "semantic_places/core/world_generator.h"

namespace semantic_places
{
namespace
{
/// Furniture kinds that may be named in RoomTypeConfig::furniture ("table" is the centre table, not a wall piece).
const std::set<std::string>& wallFurnitureKinds()
{
  static const std::set<std::string> kinds = {"bench", "cabinet", "counter", "desk", "shelf"};
  return kinds;
}

ObjectRule makeRule(const std::string& type, ObjectPlacement placement, double probability, int max_count, double z,
                    double width, double depth, std::vector<std::string> on = {})
{
  ObjectRule rule;
  rule.type = type;
  rule.placement = placement;
  rule.probability = probability;
  rule.max_count = max_count;
  rule.z = z;
  rule.width = width;
  rule.depth = depth;
  rule.on = std::move(on);
  return rule;
}

RoomTypeConfig makeType(const std::string& name, double weight, int min_count, int max_count, WorldRange area,
                        std::map<std::string, double> furniture, double centre_table_probability,
                        std::vector<ObjectRule> objects)
{
  RoomTypeConfig type;
  type.name = name;
  type.weight = weight;
  type.min_count = min_count;
  type.max_count = max_count;
  type.area = area;
  type.furniture = std::move(furniture);
  type.centre_table_probability = centre_table_probability;
  type.objects = std::move(objects);
  return type;
}

std::string num(double v)
{
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

const std::map<int, std::string>& placeClasses()
{
  static const std::map<int, std::string> classes = {
      {CLASS_CORRIDOR, "corridor"}, {CLASS_DOORWAY, "doorway"}, {CLASS_ROOM, "room"}, {CLASS_OFFICE, "office"},
      {CLASS_KITCHEN, "kitchen"},   {CLASS_TOILET, "toilet"},   {CLASS_LAB, "lab"},   {CLASS_MEETING, "meeting"},
      {CLASS_PRINTER, "printer"},   {CLASS_STAIRS, "stairs"}};
  return classes;
}

int placeClassId(const std::string& name)
{
  for (const auto& entry : placeClasses())
  {
    if (entry.second == name)
    {
      return entry.first;
    }
  }
  return -1;
}

const char* worldLayoutName(WorldLayout layout)
{
  switch (layout)
  {
    case WorldLayout::STRAIGHT:
      return "straight";
    case WorldLayout::L_SHAPE:
      return "l_shape";
    case WorldLayout::T_JUNCTION:
      return "t_junction";
    case WorldLayout::LOOP:
      return "loop";
    case WorldLayout::RING:
      return "ring";
  }
  return "unknown";
}

bool parseWorldLayout(const std::string& name, WorldLayout* layout)
{
  if (name == "straight" || name == "office_corridor")
  {
    *layout = WorldLayout::STRAIGHT;
  }
  else if (name == "l_shape")
  {
    *layout = WorldLayout::L_SHAPE;
  }
  else if (name == "t_junction")
  {
    *layout = WorldLayout::T_JUNCTION;
  }
  else if (name == "loop")
  {
    *layout = WorldLayout::LOOP;
  }
  else if (name == "ring")
  {
    *layout = WorldLayout::RING;
  }
  else
  {
    return false;
  }
  return true;
}

const char* doorStateName(DoorState state)
{
  switch (state)
  {
    case DoorState::OPEN:
      return "open";
    case DoorState::HALF_OPEN:
      return "half_open";
    case DoorState::CLOSED:
      return "closed";
  }
  return "unknown";
}

const char* objectPlacementName(ObjectPlacement placement)
{
  switch (placement)
  {
    case ObjectPlacement::SURFACE:
      return "surface";
    case ObjectPlacement::WALL:
      return "wall";
    case ObjectPlacement::FLOOR_WALL:
      return "floor_wall";
    case ObjectPlacement::FLOOR:
      return "floor";
    case ObjectPlacement::CEILING:
      return "ceiling";
  }
  return "unknown";
}

WorldConfig::WorldConfig()
{
  using P = ObjectPlacement;
  // Keep in step with the `defaults:` section of config/world_styles.yaml (checked by a unit test).
  room_types.push_back(makeType("office", 6.0, 0, 1000, {8.0, 32.0}, {{"desk", 3.0}, {"cabinet", 1.5}, {"shelf", 1.0}},
                                0.1,
                                {makeRule("monitor", P::SURFACE, 0.8, 3, 0.25, 0.55, 0.2, {"desk"}),
                                 makeRule("laptop", P::SURFACE, 0.3, 2, 0.02, 0.35, 0.25, {"desk", "table"}),
                                 makeRule("plant", P::FLOOR_WALL, 0.25, 1, 0.5, 0.4, 0.4)}));
  room_types.push_back(makeType("kitchen", 1.0, 1, 3, {8.0, 35.0}, {{"counter", 4.0}, {"cabinet", 1.0}}, 0.6,
                                {makeRule("coffee_machine", P::SURFACE, 0.9, 1, 0.2, 0.3, 0.35, {"counter"}),
                                 makeRule("sink", P::SURFACE, 1.0, 1, 0.0, 0.6, 0.45, {"counter"}),
                                 makeRule("microwave", P::SURFACE, 0.6, 1, 0.15, 0.5, 0.35, {"counter"}),
                                 makeRule("fridge", P::FLOOR_WALL, 0.9, 1, 0.9, 0.6, 0.65)}));
  room_types.push_back(makeType("toilet", 1.0, 1, 4, {2.5, 16.0}, {}, 0.0,
                                {makeRule("toilet", P::FLOOR_WALL, 1.0, 3, 0.4, 0.4, 0.7),
                                 makeRule("washbasin", P::WALL, 1.0, 2, 0.85, 0.5, 0.4)}));
  room_types.push_back(makeType("lab", 1.5, 0, 1000, {14.0, 80.0}, {{"bench", 3.0}, {"shelf", 1.0}, {"cabinet", 1.0}},
                                0.2,
                                {makeRule("monitor", P::SURFACE, 0.7, 4, 0.25, 0.55, 0.2, {"bench", "desk"}),
                                 makeRule("oscilloscope", P::SURFACE, 0.4, 2, 0.15, 0.4, 0.3, {"bench"}),
                                 makeRule("fire_extinguisher", P::WALL, 0.3, 1, 0.5, 0.2, 0.2)}));
  room_types.push_back(makeType(
      "meeting", 1.0, 1, 3, {14.0, 60.0}, {{"cabinet", 1.0}}, 1.0,
      {makeRule("whiteboard", P::WALL, 0.9, 1, 1.4, 1.8, 0.05), makeRule("screen", P::WALL, 0.4, 1, 1.8, 2.0, 0.05),
       makeRule("projector", P::CEILING, 0.7, 1, 2.6, 0.35, 0.3),
       makeRule("laptop", P::SURFACE, 0.5, 3, 0.02, 0.35, 0.25, {"table"})}));
  room_types.push_back(makeType("printer", 0.6, 0, 2, {4.0, 15.0}, {{"cabinet", 1.0}, {"shelf", 1.0}}, 0.0,
                                {makeRule("printer", P::FLOOR_WALL, 1.0, 2, 0.5, 0.9, 0.7)}));
  room_types.push_back(makeType("stairs", 0.3, 0, 2, {8.0, 30.0}, {}, 0.0, {}));
  common_objects.push_back(makeRule("person", P::FLOOR, 0.25, 2, 0.9, 0.5, 0.3));
  corridor_objects.push_back(makeRule("fire_extinguisher", P::WALL, 0.8, 3, 0.5, 0.2, 0.2));
  corridor_objects.push_back(makeRule("plant", P::FLOOR_WALL, 0.5, 3, 0.5, 0.4, 0.4));
  // Corridor-side furniture (real corridors are lined with it; generator_gap.md): occupied in the map.
  corridor_objects.push_back(makeRule("cabinet", P::FLOOR_WALL, 0.8, 30, 0.6, 1.0, 0.45));
  corridor_objects.push_back(makeRule("shelf", P::FLOOR_WALL, 0.6, 20, 0.9, 1.2, 0.35));
}

namespace
{
bool checkRange(const WorldRange& r, const std::string& name, double lowest, double highest, std::string* error)
{
  if (!(std::isfinite(r.min) && std::isfinite(r.max) && r.min >= lowest && r.min <= r.max && r.max <= highest))
  {
    *error = name + ": expected " + num(lowest) + " <= min <= max <= " + num(highest) + " (got [" + num(r.min) + ", " +
             num(r.max) + "])";
    return false;
  }
  return true;
}

bool checkValue(double v, const std::string& name, double lowest, double highest, std::string* error)
{
  if (!(std::isfinite(v) && v >= lowest && v <= highest))
  {
    *error = name + ": expected a value in [" + num(lowest) + ", " + num(highest) + "] (got " + num(v) + ")";
    return false;
  }
  return true;
}

bool checkRule(const ObjectRule& rule, const std::string& where, std::string* error)
{
  const std::string name = where + "." + rule.type;
  if (rule.type.empty() || !isValidClassName(rule.type))
  {
    *error = where + ": object type '" + rule.type + "' must be a non-empty name of letters, digits, '_' and '-'";
    return false;
  }
  if (!checkValue(rule.probability, name + ".probability", 0.0, 1.0, error) ||
      !checkValue(rule.max_count, name + ".max_count", 0, 100, error) ||
      !checkValue(rule.z, name + ".z", 0.0, 10.0, error) ||
      !checkValue(rule.width, name + ".width", 0.01, 5.0, error) ||
      !checkValue(rule.depth, name + ".depth", 0.01, 5.0, error))
  {
    return false;
  }
  for (const auto& kind : rule.on)
  {
    if (kind != "table" && wallFurnitureKinds().count(kind) == 0)
    {
      *error = name + ".on: unknown furniture kind '" + kind + "' (bench, cabinet, counter, desk, shelf, table)";
      return false;
    }
  }
  if (!rule.on.empty() && rule.placement != ObjectPlacement::SURFACE)
  {
    *error = name + ".on: only objects with placement 'surface' stand on furniture";
    return false;
  }
  return true;
}

}  // namespace

bool validateWorldConfig(const WorldConfig& c, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  if (!checkValue(c.resolution, "resolution", 0.01, 0.5, err) || !checkValue(c.width, "width", 1.0, 1000.0, err) ||
      !checkValue(c.height, "height", 1.0, 1000.0, err) || !checkValue(c.margin, "margin", 0.0, 100.0, err) ||
      !checkRange(c.corridor_width, "corridor_width", 0.5, 20.0, err) ||
      !checkRange(c.wing_depth, "wing_depth", 2.0, 200.0, err) ||
      !checkRange(c.room_width, "room_width", 1.0, 100.0, err) ||
      !checkRange(c.room_depth, "room_depth", 1.0, 100.0, err) ||
      !checkValue(c.large_room_probability, "large_room_probability", 0.0, 1.0, err) ||
      !checkRange(c.large_room_width, "large_room_width", 1.0, 200.0, err) ||
      !checkValue(c.end_room_probability, "end_room_probability", 0.0, 1.0, err) ||
      !checkValue(c.wall_thickness, "wall_thickness", c.resolution, 1.0, err) ||
      !checkValue(c.outer_wall_thickness, "outer_wall_thickness", c.wall_thickness, 2.0, err) ||
      !checkRange(c.door_width, "door_width", 2.0 * c.resolution, 5.0, err) ||
      !checkValue(c.door_clearance, "door_clearance", 0.0, 5.0, err) ||
      !checkValue(c.door_open_probability, "door_open_probability", 0.0, 1.0, err) ||
      !checkValue(c.door_half_open_probability, "door_half_open_probability", 0.0, 1.0, err) ||
      !checkValue(c.door_closed_probability, "door_closed_probability", 0.0, 1.0, err) ||
      !checkRange(c.half_open_angle, "half_open_angle", 0.1, 1.5, err) ||
      !checkValue(c.doorway_label_depth, "doorway_label_depth", 0.0, 5.0, err) ||
      !checkValue(c.second_door_probability, "second_door_probability", 0.0, 1.0, err) ||
      !checkValue(c.neighbour_door_probability, "neighbour_door_probability", 0.0, 1.0, err) ||
      !checkValue(c.clutter_density, "clutter_density", 0.0, 1.0, err) ||
      !checkValue(c.chair_probability, "chair_probability", 0.0, 1.0, err) ||
      !checkValue(c.corridor_pier_density, "corridor_pier_density", 0.0, 5.0, err) ||
      !checkRange(c.corridor_pier_width, "corridor_pier_width", c.resolution, 10.0, err) ||
      !checkRange(c.corridor_pier_depth, "corridor_pier_depth", c.resolution, 2.0, err) ||
      !checkValue(c.door_recess_probability, "door_recess_probability", 0.0, 1.0, err) ||
      !checkRange(c.door_recess_depth, "door_recess_depth", c.resolution, 2.0, err) ||
      !checkRange(c.door_recess_width, "door_recess_width", c.resolution, 5.0, err) ||
      !checkValue(c.wall_roughness, "wall_roughness", 0.0, 1.0, err) ||
      !checkValue(c.desk_legs_probability, "desk_legs_probability", 0.0, 1.0, err) ||
      !checkValue(c.pedestal_probability, "pedestal_probability", 0.0, 1.0, err) ||
      !checkRange(c.chair_radius, "chair_radius", c.resolution, 1.0, err) ||
      !checkRange(c.wall_bump_length, "wall_bump_length", c.resolution, 5.0, err) ||
      !checkRange(c.wall_bump_depth, "wall_bump_depth", c.resolution, 1.0, err))
  {
    return false;
  }
  const double door_sum = c.door_open_probability + c.door_half_open_probability + c.door_closed_probability;
  if (std::fabs(door_sum - 1.0) > 1e-6)
  {
    *err = "door_open_probability + door_half_open_probability + door_closed_probability must be 1 (got " +
           num(door_sum) + ")";
    return false;
  }
  const double total_w = c.width + 2.0 * c.margin;
  const double total_h = c.height + 2.0 * c.margin;
  if (total_w / c.resolution > 8000.0 || total_h / c.resolution > 8000.0)
  {
    *err = "width/height/margin/resolution: the map would exceed 8000 cells on a side";
    return false;
  }
  // A door and its clearances must fit into the narrowest room wall.
  if (c.door_width.max + 2.0 * c.door_clearance + c.wall_thickness > c.room_width.min)
  {
    *err = "door_width.max + 2 * door_clearance + wall_thickness (" +
           num(c.door_width.max + 2.0 * c.door_clearance + c.wall_thickness) + " m) must not exceed room_width.min (" +
           num(c.room_width.min) + " m)";
    return false;
  }
  if (c.corridor_width.min < c.door_width.min + 2.0 * c.door_clearance + c.wall_thickness)
  {
    *err = "corridor_width.min must be at least door_width.min + 2 * door_clearance + wall_thickness";
    return false;
  }
  // Feasibility of the layout (worst-case draws).
  const double depth_need = c.corridor_width.max + 2.0 * c.room_depth.min;
  switch (c.layout)
  {
    case WorldLayout::STRAIGHT:
      if (c.height < depth_need || c.width < 2.0 * c.room_width.max)
      {
        *err = "layout straight: height must be >= corridor_width.max + 2 * room_depth.min (" + num(depth_need) +
               " m) and width >= 2 * room_width.max";
        return false;
      }
      break;
    case WorldLayout::L_SHAPE:
    case WorldLayout::T_JUNCTION:
      if (c.wing_depth.min < depth_need)
      {
        *err = std::string("layout ") + worldLayoutName(c.layout) +
               ": wing_depth.min must be >= corridor_width.max + 2 * room_depth.min (" + num(depth_need) + " m)";
        return false;
      }
      if (c.width < c.wing_depth.max + 2.0 * c.room_width.max || c.height < c.wing_depth.max + 2.0 * c.room_width.max)
      {
        *err = std::string("layout ") + worldLayoutName(c.layout) +
               ": width and height must be >= wing_depth.max + 2 * room_width.max (" +
               num(c.wing_depth.max + 2.0 * c.room_width.max) + " m)";
        return false;
      }
      break;
    case WorldLayout::LOOP:
    {
      const double need = 2.0 * c.room_depth.max + 2.0 * c.corridor_width.max + c.room_depth.min;
      if (c.width < need || c.height < need)
      {
        *err =
            "layout loop: width and height must be >= 2 * room_depth.max + 2 * corridor_width.max + "
            "room_depth.min (" +
            num(need) + " m)";
        return false;
      }
      break;
    }
    case WorldLayout::RING:
    {
      const double need = 2.0 * (c.room_depth.min + c.corridor_width.min) + c.room_width.min;
      if (c.width < need)
      {
        *err = "layout ring: width must be >= 2 * (room_depth.min + corridor_width.min) + room_width.min (" +
               num(need) + " m)";
        return false;
      }
      if (c.height != c.width)
      {
        *err = "layout ring: the building is square, so height must equal width";
        return false;
      }
      if (static_cast<int>(std::lround(c.wall_thickness / c.resolution)) % 2 != 0)
      {
        *err = "layout ring: wall_thickness must be an even number of cells (" + num(c.resolution) +
               " m each), or an odd wall would sit one cell off-centre and break the 90 deg symmetry";
        return false;
      }
      // Random walls, doors and furniture would break the symmetry the layout exists for (floor_wall objects are
      // the style's job: ambiguous_ring gives them probability 0).
      const std::pair<double, const char*> random_geometry[] = {
          {c.second_door_probability, "second_door_probability"},
          {c.neighbour_door_probability, "neighbour_door_probability"},
          {c.clutter_density, "clutter_density"},
          {c.wall_roughness, "wall_roughness"},
          {c.corridor_pier_density, "corridor_pier_density"},
          {c.door_recess_probability, "door_recess_probability"},
          {c.door_half_open_probability, "door_half_open_probability"}};
      for (const auto& g : random_geometry)
      {
        if (g.first != 0.0)
        {
          *err = std::string("layout ring: ") + g.second + " must be 0 (it would make the quarters differ)";
          return false;
        }
      }
      if (c.door_open_probability != 0.0 && c.door_open_probability != 1.0)
      {
        *err = "layout ring: door_open_probability must be 0 or 1 (all doors open or all closed)";
        return false;
      }
      for (const auto& t : c.room_types)
      {
        if (t.centre_table_probability != 0.0)
        {
          *err = "layout ring: room type " + t.name + ": centre_table_probability must be 0";
          return false;
        }
      }
      break;
    }
  }
  if (c.room_types.empty())
  {
    *err = "room_types: at least one room type is needed";
    return false;
  }
  std::set<std::string> names;
  double weight_sum = 0.0;
  for (const auto& t : c.room_types)
  {
    const std::string where = "room_types." + t.name;
    const int id = placeClassId(t.name);
    if (id < CLASS_ROOM)
    {
      *err = "room_types: '" + t.name + "' is not a room class (room, office, kitchen, toilet, lab, meeting, " +
             "printer, stairs)";
      return false;
    }
    if (!names.insert(t.name).second)
    {
      *err = "room_types: '" + t.name + "' is listed twice";
      return false;
    }
    if (!checkValue(t.weight, where + ".weight", 0.0, 1e6, err) ||
        !checkValue(t.min_count, where + ".min_count", 0, 1000, err) ||
        !checkValue(t.max_count, where + ".max_count", t.min_count, 1e6, err) ||
        !checkRange(t.area, where + ".area", 0.0, 1e9, err) ||
        !checkValue(t.centre_table_probability, where + ".centre_table_probability", 0.0, 1.0, err))
    {
      return false;
    }
    weight_sum += t.weight;
    for (const auto& f : t.furniture)
    {
      if (wallFurnitureKinds().count(f.first) == 0)
      {
        *err = where + ".furniture: unknown kind '" + f.first + "' (bench, cabinet, counter, desk, shelf)";
        return false;
      }
      if (!checkValue(f.second, where + ".furniture." + f.first, 0.0, 1e6, err))
      {
        return false;
      }
    }
    for (const auto& rule : t.objects)
    {
      if (!checkRule(rule, where + ".objects", err))
      {
        return false;
      }
    }
  }
  if (!(weight_sum > 0.0))
  {
    *err = "room_types: at least one weight must be positive";
    return false;
  }
  for (const auto& rule : c.common_objects)
  {
    if (!checkRule(rule, "common_objects", err))
    {
      return false;
    }
  }
  for (const auto& rule : c.corridor_objects)
  {
    if (!checkRule(rule, "corridor_objects", err))
    {
      return false;
    }
    if (rule.placement == ObjectPlacement::SURFACE)
    {
      *err = "corridor_objects." + rule.type + ": the corridor has no furniture to put 'surface' objects on";
      return false;
    }
  }
  return true;
}

namespace
{
/// A problem in a style file, with the key path it was found at.
struct ConfigError : std::runtime_error
{
  explicit ConfigError(const std::string& what) : std::runtime_error(what)
  {
  }
};

/// Deep merge: mappings key by key (base order first, then keys new in over), anything else replaced by over.
YAML::Node mergeNodes(const YAML::Node& base, const YAML::Node& over)
{
  if (!over.IsDefined() || over.IsNull())
  {
    return YAML::Clone(base);
  }
  if (!base.IsDefined() || !base.IsMap() || !over.IsMap())
  {
    return YAML::Clone(over);
  }
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& kv : base)
  {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node o = over[key];
    out[key] = o.IsDefined() ? mergeNodes(kv.second, o) : YAML::Clone(kv.second);
  }
  for (const auto& kv : over)
  {
    const std::string key = kv.first.as<std::string>();
    if (!base[key].IsDefined())
    {
      out[key] = YAML::Clone(kv.second);
    }
  }
  return out;
}

double readDouble(const YAML::Node& n, const std::string& path)
{
  double v = 0.0;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v) || !std::isfinite(v))
  {
    throw ConfigError(path + ": expected a number");
  }
  return v;
}

int readInt(const YAML::Node& n, const std::string& path)
{
  int v = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, v))
  {
    throw ConfigError(path + ": expected an integer");
  }
  return v;
}

bool readBool(const YAML::Node& n, const std::string& path)
{
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v))
  {
    throw ConfigError(path + ": expected true or false");
  }
  return v;
}

std::string readString(const YAML::Node& n, const std::string& path)
{
  if (!n.IsScalar())
  {
    throw ConfigError(path + ": expected a string");
  }
  return n.Scalar();
}

WorldRange readRange(const YAML::Node& n, const std::string& path)
{
  if (!n.IsSequence() || n.size() != 2)
  {
    throw ConfigError(path + ": expected [min, max]");
  }
  return WorldRange{readDouble(n[0], path + "[0]"), readDouble(n[1], path + "[1]")};
}

void requireMap(const YAML::Node& n, const std::string& path)
{
  if (!n.IsMap())
  {
    throw ConfigError(path + ": expected a mapping");
  }
}

void readRule(const YAML::Node& n, const std::string& path, ObjectRule* rule)
{
  requireMap(n, path);
  for (const auto& kv : n)
  {
    const std::string key = kv.first.as<std::string>();
    const std::string p = path + "." + key;
    if (key == "placement")
    {
      const std::string name = readString(kv.second, p);
      const std::map<std::string, ObjectPlacement> placements = {{"surface", ObjectPlacement::SURFACE},
                                                                 {"wall", ObjectPlacement::WALL},
                                                                 {"floor_wall", ObjectPlacement::FLOOR_WALL},
                                                                 {"floor", ObjectPlacement::FLOOR},
                                                                 {"ceiling", ObjectPlacement::CEILING}};
      const auto it = placements.find(name);
      if (it == placements.end())
      {
        throw ConfigError(p + ": unknown placement '" + name + "' (surface, wall, floor_wall, floor, ceiling)");
      }
      rule->placement = it->second;
    }
    else if (key == "probability")
      rule->probability = readDouble(kv.second, p);
    else if (key == "max_count")
      rule->max_count = readInt(kv.second, p);
    else if (key == "z")
      rule->z = readDouble(kv.second, p);
    else if (key == "width")
      rule->width = readDouble(kv.second, p);
    else if (key == "depth")
      rule->depth = readDouble(kv.second, p);
    else if (key == "on")
    {
      if (!kv.second.IsSequence())
      {
        throw ConfigError(p + ": expected a list of furniture kinds");
      }
      rule->on.clear();
      for (std::size_t i = 0; i < kv.second.size(); ++i)
      {
        rule->on.push_back(readString(kv.second[i], p + "[" + std::to_string(i) + "]"));
      }
    }
    else
      throw ConfigError(p + ": unknown key");
  }
}

/// Merges a mapping `type: {rule keys}` into rules, matching existing rules by type.
void readRules(const YAML::Node& n, const std::string& path, std::vector<ObjectRule>* rules)
{
  requireMap(n, path);
  for (const auto& kv : n)
  {
    const std::string type = kv.first.as<std::string>();
    ObjectRule* rule = nullptr;
    for (auto& r : *rules)
    {
      if (r.type == type)
      {
        rule = &r;
      }
    }
    if (rule == nullptr)
    {
      rules->emplace_back();
      rule = &rules->back();
      rule->type = type;
    }
    readRule(kv.second, path + "." + type, rule);
  }
}

void readRoomType(const YAML::Node& n, const std::string& path, RoomTypeConfig* t)
{
  requireMap(n, path);
  for (const auto& kv : n)
  {
    const std::string key = kv.first.as<std::string>();
    const std::string p = path + "." + key;
    if (key == "weight")
      t->weight = readDouble(kv.second, p);
    else if (key == "min_count")
      t->min_count = readInt(kv.second, p);
    else if (key == "max_count")
      t->max_count = readInt(kv.second, p);
    else if (key == "area")
      t->area = readRange(kv.second, p);
    else if (key == "centre_table_probability")
      t->centre_table_probability = readDouble(kv.second, p);
    else if (key == "furniture")
    {
      requireMap(kv.second, p);
      for (const auto& f : kv.second)
      {
        const std::string kind = f.first.as<std::string>();
        t->furniture[kind] = readDouble(f.second, p + "." + kind);
      }
    }
    else if (key == "objects")
      readRules(kv.second, p, &t->objects);
    else
      throw ConfigError(p + ": unknown key");
  }
}

void applyNode(const YAML::Node& n, const std::string& path, WorldConfig* c)
{
  requireMap(n, path);
  const std::map<std::string, double*> doubles = {{"width", &c->width},
                                                  {"height", &c->height},
                                                  {"margin", &c->margin},
                                                  {"resolution", &c->resolution},
                                                  {"large_room_probability", &c->large_room_probability},
                                                  {"end_room_probability", &c->end_room_probability},
                                                  {"wall_thickness", &c->wall_thickness},
                                                  {"outer_wall_thickness", &c->outer_wall_thickness},
                                                  {"door_clearance", &c->door_clearance},
                                                  {"door_open_probability", &c->door_open_probability},
                                                  {"door_half_open_probability", &c->door_half_open_probability},
                                                  {"door_closed_probability", &c->door_closed_probability},
                                                  {"doorway_label_depth", &c->doorway_label_depth},
                                                  {"second_door_probability", &c->second_door_probability},
                                                  {"neighbour_door_probability", &c->neighbour_door_probability},
                                                  {"clutter_density", &c->clutter_density},
                                                  {"chair_probability", &c->chair_probability},
                                                  {"corridor_pier_density", &c->corridor_pier_density},
                                                  {"door_recess_probability", &c->door_recess_probability},
                                                  {"wall_roughness", &c->wall_roughness},
                                                  {"desk_legs_probability", &c->desk_legs_probability},
                                                  {"pedestal_probability", &c->pedestal_probability}};
  const std::map<std::string, WorldRange*> ranges = {{"corridor_width", &c->corridor_width},
                                                     {"wing_depth", &c->wing_depth},
                                                     {"room_width", &c->room_width},
                                                     {"room_depth", &c->room_depth},
                                                     {"large_room_width", &c->large_room_width},
                                                     {"door_width", &c->door_width},
                                                     {"half_open_angle", &c->half_open_angle},
                                                     {"corridor_pier_width", &c->corridor_pier_width},
                                                     {"corridor_pier_depth", &c->corridor_pier_depth},
                                                     {"door_recess_depth", &c->door_recess_depth},
                                                     {"door_recess_width", &c->door_recess_width},
                                                     {"wall_bump_length", &c->wall_bump_length},
                                                     {"wall_bump_depth", &c->wall_bump_depth},
                                                     {"chair_radius", &c->chair_radius}};
  for (const auto& kv : n)
  {
    const std::string key = kv.first.as<std::string>();
    const std::string p = path + key;
    if (doubles.count(key) != 0)
      *doubles.at(key) = readDouble(kv.second, p);
    else if (ranges.count(key) != 0)
      *ranges.at(key) = readRange(kv.second, p);
    else if (key == "layout")
    {
      const std::string name = readString(kv.second, p);
      if (!parseWorldLayout(name, &c->layout))
      {
        throw ConfigError(p + ": unknown layout '" + name + "' (straight, l_shape, t_junction, loop, ring)");
      }
    }
    else if (key == "outside_unknown")
      c->outside_unknown = readBool(kv.second, p);
    else if (key == "description")
      readString(kv.second, p);  // documentation only
    else if (key == "room_types")
    {
      requireMap(kv.second, p);
      for (const auto& t : kv.second)
      {
        const std::string name = t.first.as<std::string>();
        RoomTypeConfig* type = nullptr;
        for (auto& existing : c->room_types)
        {
          if (existing.name == name)
          {
            type = &existing;
          }
        }
        if (type == nullptr)
        {
          c->room_types.emplace_back();
          type = &c->room_types.back();
          type->name = name;
        }
        readRoomType(t.second, p + "." + name, type);
      }
    }
    else if (key == "common_objects")
      readRules(kv.second, p, &c->common_objects);
    else if (key == "corridor_objects")
      readRules(kv.second, p, &c->corridor_objects);
    else
      throw ConfigError(p + ": unknown key");
  }
}

bool loadRoot(const std::string& text, const std::string& source, YAML::Node* root, std::string* err)
{
  try
  {
    *root = YAML::Load(text);
  }
  catch (const YAML::Exception& e)
  {
    *err = source + ": YAML error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  if (!root->IsMap())
  {
    *err = source + ": expected a mapping with the keys default_style, defaults and styles";
    return false;
  }
  for (const auto& kv : *root)
  {
    const std::string key = kv.first.as<std::string>();
    if (key != "default_style" && key != "defaults" && key != "styles")
    {
      *err = source + ": " + key + ": unknown key (default_style, defaults, styles)";
      return false;
    }
  }
  const YAML::Node styles = (*root)["styles"];
  if (styles.IsDefined() && !styles.IsNull() && !styles.IsMap())
  {
    *err = source + ": styles: expected a mapping name -> settings";
    return false;
  }
  return true;
}

bool parseImpl(const std::string& text, const std::string& source, const std::string& style, WorldConfig* config,
               std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  YAML::Node root;
  if (!loadRoot(text, source, &root, err))
  {
    return false;
  }
  std::string name = style;
  try
  {
    if (name.empty() && root["default_style"].IsDefined())
    {
      name = readString(root["default_style"], "default_style");
    }
    const YAML::Node styles = root["styles"];
    YAML::Node merged = root["defaults"].IsDefined() ? YAML::Clone(root["defaults"]) : YAML::Node(YAML::NodeType::Map);
    if (merged.IsNull())
    {
      merged = YAML::Node(YAML::NodeType::Map);
    }
    std::string path = "defaults.";
    if (!name.empty())
    {
      const YAML::Node s = styles.IsDefined() && styles.IsMap() ? styles[name] : YAML::Node();
      if (!s.IsDefined())
      {
        std::string known;
        if (styles.IsDefined() && styles.IsMap())
        {
          for (const auto& kv : styles)
          {
            known += (known.empty() ? "" : ", ") + kv.first.as<std::string>();
          }
        }
        throw ConfigError("unknown style '" + name + "' (known: " + (known.empty() ? "none" : known) + ")");
      }
      merged = mergeNodes(merged, s);
      path = "style " + name + ": ";
    }
    WorldConfig c;
    c.style = name.empty() ? "default" : name;
    applyNode(merged, path, &c);
    std::string why;
    if (!validateWorldConfig(c, &why))
    {
      throw ConfigError((name.empty() ? std::string("defaults: ") : path) + why);
    }
    *config = c;
  }
  catch (const ConfigError& e)
  {
    *err = source + ": " + e.what();
    return false;
  }
  catch (const YAML::Exception& e)
  {
    *err = source + ": " + e.what();
    return false;
  }
  return true;
}

bool readText(const std::string& path, std::string* text, std::string* err)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    *err = path + ": cannot open file";
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  return true;
}

}  // namespace

bool parseWorldConfig(const std::string& yaml_text, const std::string& style, WorldConfig* config, std::string* error)
{
  return parseImpl(yaml_text, "<yaml>", style, config, error);
}

bool loadWorldConfig(const std::string& path, const std::string& style, WorldConfig* config, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  std::string text;
  return readText(path, &text, err) && parseImpl(text, path, style, config, err);
}

bool listWorldStyles(const std::string& path, std::vector<std::string>* names, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  std::string text;
  YAML::Node root;
  if (!readText(path, &text, err) || !loadRoot(text, path, &root, err))
  {
    return false;
  }
  names->clear();
  const YAML::Node styles = root["styles"];
  if (styles.IsDefined() && styles.IsMap())
  {
    for (const auto& kv : styles)
    {
      names->push_back(kv.first.as<std::string>());
    }
  }
  return true;
}

}  // namespace semantic_places
