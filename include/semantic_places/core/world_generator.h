/**
 * @file world_generator.h
 * @brief Procedural office buildings with exact ground truth: occupancy, place labels, rooms, doors, furniture
 *        and objects, generated deterministically from a seed.
 *
 * The package owns its test worlds this way (the shared real maps are research-only). A building is a set of
 * axis-aligned tiles (corridor rectangles and rooms) that abut exactly on grid lines; a wall of
 * WorldConfig::wall_thickness is centred on every boundary between two different regions (the corridor rectangles
 * form one region, so there is no wall between them), and the outline gets WorldConfig::outer_wall_thickness.
 * Every room is connected by a doorway to the corridor or, when it has no usable corridor wall, to a neighbouring
 * room that is already connected, so every room is reachable when closed doors are treated as passable. Inside a
 * room no two door swing zones overlap; furniture and floor-standing objects stay out of them and are only kept
 * when a flood fill shows that the room's free floor is still in one piece, so every free cell of the map is
 * reachable from the corridor (a cell or two that a half-open leaf encloses at its hinge becomes part of the leaf).
 * Doorway labels cover the wall gap widened by WorldConfig::doorway_label_depth beyond both wall faces.
 *
 * Grids (World::occupancy, World::labels) follow the labelled-map format (../shared/data/README.md): row 0 at the
 * top, pixel (c, r) covers x in [x0 + c*res, x0 + (c+1)*res], y in [y0 + (H-1-r)*res, y0 + (H-r)*res].
 * Occupancy values are those of map_saver: OCCUPANCY_OCCUPIED (0) for walls, furniture, floor-standing objects
 * and door leaves; OCCUPANCY_FREE (254); OCCUPANCY_UNKNOWN (205) outside the building (or 0 when
 * WorldConfig::outside_unknown is false). Labels are class ids (placeClasses()) on free cells only, 0 elsewhere.
 *
 * Determinism: the only source of randomness is a std::mt19937_64 seeded with the seed (its output sequence is
 * fixed by the C++ standard; no std:: distributions are used, their output is implementation-defined), all
 * containers are ordered, and the files are written with fixed-precision formatting, so the same config and seed
 * give byte-identical output.
 */
#ifndef SEMANTIC_PLACES_CORE_WORLD_GENERATOR_H
#define SEMANTIC_PLACES_CORE_WORLD_GENERATOR_H

#include <cstdint>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"

namespace semantic_places
{
/// Occupancy values of World::occupancy (map_saver's trinary values).
constexpr uint8_t OCCUPANCY_OCCUPIED = 0;
constexpr uint8_t OCCUPANCY_FREE = 254;
constexpr uint8_t OCCUPANCY_UNKNOWN = 205;

/// Class ids of the labelled-map format (../shared/data/README.md "Class ids").
constexpr int CLASS_UNLABELLED = 0;
constexpr int CLASS_CORRIDOR = 1;
constexpr int CLASS_DOORWAY = 2;
constexpr int CLASS_ROOM = 3;
constexpr int CLASS_OFFICE = 4;
constexpr int CLASS_KITCHEN = 5;
constexpr int CLASS_TOILET = 6;
constexpr int CLASS_LAB = 7;
constexpr int CLASS_MEETING = 8;
constexpr int CLASS_PRINTER = 9;
constexpr int CLASS_STAIRS = 10;

/// The full class table id -> name (1 corridor ... 10 stairs), id 0 not listed.
const std::map<int, std::string>& placeClasses();
/// Class id of a class name, or -1 when the name is not in placeClasses().
int placeClassId(const std::string& name);

/// A closed interval [min, max].
struct WorldRange
{
  double min = 0.0;
  double max = 0.0;
};

/// Axis-aligned rectangle in metres (map frame).
struct WorldRect
{
  double x_min = 0.0;
  double y_min = 0.0;
  double x_max = 0.0;
  double y_max = 0.0;

  double width() const
  {
    return x_max - x_min;
  }
  double height() const
  {
    return y_max - y_min;
  }
  double area() const
  {
    return width() * height();
  }
  /// True when (x, y) lies inside the rectangle or within margin of it.
  bool contains(double x, double y, double margin = 0.0) const
  {
    return x >= x_min - margin && x <= x_max + margin && y >= y_min - margin && y <= y_max + margin;
  }
};

/// Corridor layouts.
enum class WorldLayout
{
  STRAIGHT,    ///< one straight double-loaded corridor along the long axis (style "office_corridor")
  L_SHAPE,     ///< an L-shaped building of two wings, each with a central corridor
  T_JUNCTION,  ///< a T-shaped building: a long top wing and a stem, corridors meeting in a T junction
  LOOP,        ///< a ring corridor around a core of rooms, with rooms between the ring and the facade
  /// A square ring corridor around a solid core, one row of rooms of equal size outside each side (corners cut),
  /// every door centred on its room's corridor wall with the same width and hinge side: the walls and doors are
  /// invariant under a 90 deg turn about the centre, cell for cell, so only the room types tell the four quarters
  /// apart. The side is width, rounded down to whole rooms: 2 (room_depth.min + corridor_width.min) +
  /// n room_width.min. Doors are door_width.min wide (one cell more where that centres them exactly). The config
  /// must have no random walls, doors or furniture (validateWorldConfig() names what is not 0); floor_wall objects
  /// occupy map cells and are not checked, so the style must give them probability 0. For the localization experiment
  /// (issue 5: "geometrically ambiguous" buildings).
  RING
};

/// Name of a layout ("straight", "l_shape", "t_junction", "loop", "ring").
const char* worldLayoutName(WorldLayout layout);
/// Parses a layout name; also accepts "office_corridor" for STRAIGHT. Returns false for unknown names.
bool parseWorldLayout(const std::string& name, WorldLayout* layout);

/// State of a door leaf.
enum class DoorState
{
  OPEN,       ///< leaf at 90 degrees against the jamb, inside the room
  HALF_OPEN,  ///< leaf rotated by WorldDoor::opening_angle from the closed position, into the room
  CLOSED      ///< leaf across the opening: the doorway is occupied in the map (not passable for planning)
};

/// "open", "half_open" or "closed".
const char* doorStateName(DoorState state);

/// Where an object of an ObjectRule is put.
enum class ObjectPlacement
{
  SURFACE,     ///< on a furniture top (desk, bench, counter, table): z is above the surface
  WALL,        ///< against a wall (whiteboard, washbasin): z above the floor, not in the map
  FLOOR_WALL,  ///< floor-standing against a wall (toilet, printer, fridge): its footprint is occupied in the map
  FLOOR,       ///< anywhere on free floor (people): not in the map
  CEILING      ///< on the ceiling near the room centre (projector)
};

/// "surface", "wall", "floor_wall", "floor", "ceiling".
const char* objectPlacementName(ObjectPlacement placement);

/// One kind of object that may appear in a room (or in the corridor).
struct ObjectRule
{
  std::string type;                                    ///< e.g. "monitor", "person"
  ObjectPlacement placement = ObjectPlacement::FLOOR;  ///< where it goes
  double probability = 0.0;                            ///< chance of each of max_count trials to place one
  int max_count = 1;                                   ///< number of trials per room
  double z = 0.0;               ///< m, height of the object's centre above the floor (above the surface for SURFACE)
  double width = 0.3;           ///< m, footprint along the wall (FLOOR_WALL footprints are occupied in the map)
  double depth = 0.3;           ///< m, footprint away from the wall
  std::vector<std::string> on;  ///< SURFACE only: furniture kinds allowed (empty: any surface)
};

/// One room type: its class, how often it occurs, its sizes, furniture and objects.
struct RoomTypeConfig
{
  std::string name;           ///< a class name of placeClasses() with id >= CLASS_ROOM (e.g. "office")
  double weight = 1.0;        ///< relative frequency among the types that fit a room
  int min_count = 0;          ///< at least this many rooms of this type (when rooms of a fitting size exist)
  int max_count = 1000;       ///< at most this many rooms of this type
  WorldRange area{0.0, 1e9};  ///< m^2, interior floor area this type accepts
  /// Furniture kind -> relative weight for the pieces along the walls. Kinds: desk, cabinet, shelf, counter,
  /// bench (see the furniture table in world_generator.cpp and config/world_styles.yaml).
  std::map<std::string, double> furniture;
  double centre_table_probability = 0.0;  ///< chance of a table with chairs in the middle of the room
  std::vector<ObjectRule> objects;        ///< objects specific to this type
};

/// Everything the generator can be told. The default constructor gives the built-in default building: a 60 x 40 m
/// "loop" office floor at 0.05 m/px with the room types, furniture and objects of config/world_styles.yaml.
struct WorldConfig
{
  WorldConfig();

  std::string style = "default";           ///< style name, recorded in the output (provenance only)
  WorldLayout layout = WorldLayout::LOOP;  ///< corridor layout
  double width = 60.0;                     ///< m, building extent along x (outer wall to outer wall)
  double height = 40.0;                    ///< m, building extent along y
  double margin = 1.0;                     ///< m, border around the building in the map
  double resolution = 0.05;                ///< m per cell
  WorldRange corridor_width{1.6, 3.0};     ///< m, corridor width (wall centre to wall centre)
  WorldRange wing_depth{13.0, 16.0};       ///< m, depth of one wing of the L and T layouts (facade to facade)
  WorldRange room_width{3.0, 5.5};         ///< m, room extent along the corridor
  WorldRange room_depth{4.0, 6.5};         ///< m, room extent away from the corridor (deeper blocks get rows)
  double large_room_probability = 0.15;    ///< chance that a room along the corridor is drawn from large_room_width
  WorldRange large_room_width{6.0, 10.0};  ///< m
  double end_room_probability = 0.5;       ///< chance of a room block across each corridor end (not LOOP)
  double wall_thickness = 0.15;            ///< m, interior walls (rounded to whole cells)
  double outer_wall_thickness = 0.3;       ///< m, facade walls (>= wall_thickness)
  WorldRange door_width{0.7, 1.2};         ///< m, clear opening width
  double door_clearance = 0.2;             ///< m, minimum distance from an opening to a room corner
  double door_open_probability = 0.5;      ///< door states: the three probabilities must sum to 1
  double door_half_open_probability = 0.3;
  double door_closed_probability = 0.2;
  WorldRange half_open_angle{0.6981, 1.3090};  ///< rad, leaf angle from the closed position (40..75 deg)
  double doorway_label_depth = 0.3;            ///< m, the doorway label extends this far either side of the wall
  double second_door_probability = 0.3;        ///< chance of a second corridor door for a room with a long wall
  double neighbour_door_probability = 0.1;     ///< chance of an extra door between two adjacent rooms
  double clutter_density = 0.35;               ///< fraction of a room's wall length lined with furniture
  double chair_probability = 0.8;              ///< chance of a chair at each desk / bench / table side
  // Realism of the corridor walls and wall faces (dev/experiments/generator_gap.md): real corridors are lined with
  // columns, wall piers and door niches, and real wall faces are not ruler-straight; without these the classifier
  // learns "straight = corridor, jagged = room" and calls real corridors rooms.
  double corridor_pier_density = 0.0;        ///< piers / columns per metre of corridor wall face (0 = none)
  WorldRange corridor_pier_width{0.3, 1.0};  ///< m, pier extent along the wall
  WorldRange corridor_pier_depth{0.1, 0.5};  ///< m, how far a pier juts into the corridor
  double door_recess_probability = 0.0;      ///< chance that a corridor door sits in a niche between two piers
  WorldRange door_recess_depth{0.2, 0.5};    ///< m, niche depth (the flanking piers jut this far)
  WorldRange door_recess_width{0.2, 0.6};    ///< m, width of each flanking pier along the wall
  double wall_roughness = 0.3;               ///< fraction of free wall-face cells covered by small bumps
  /// Chance that a desk or bench along a wall shows at laser height as it does to a real scanner: four legs and
  /// sometimes a drawer pedestal, not a solid block (beams pass under the top and reach the wall behind).
  double desk_legs_probability = 0.0;
  double pedestal_probability = 0.5;         ///< chance of a drawer pedestal under such a see-through desk
  WorldRange chair_radius{0.06, 0.12};       ///< m, a chair's footprint at laser height (its column / base)
  WorldRange wall_bump_length{0.05, 0.3};    ///< m, bump extent along the wall
  WorldRange wall_bump_depth{0.05, 0.1};     ///< m, bump extent away from the wall
  bool outside_unknown = true;               ///< outside cells are OCCUPANCY_UNKNOWN (else OCCUPANCY_OCCUPIED)
  std::vector<RoomTypeConfig> room_types;    ///< at least one
  std::vector<ObjectRule> common_objects;    ///< tried in every room and in the corridor (people)
  std::vector<ObjectRule> corridor_objects;  ///< tried in the corridor only
};

/// A room, or the corridor (id 0, type "corridor").
struct WorldRoom
{
  int id = 0;                       ///< 0 is the corridor; rooms are numbered from 1
  int class_id = CLASS_CORRIDOR;    ///< placeClasses() id
  std::string type;                 ///< class name
  WorldRect outline;                ///< wall centre lines (bounding box of all parts for the corridor)
  std::vector<WorldRect> interior;  ///< free floor inside the walls: one rectangle for a room, the (possibly
                                    ///< overlapping) corridor rectangles for the corridor
  std::vector<int> door_ids;        ///< doors of this room

  /// True when (x, y) lies in one of the interior rectangles (within margin).
  bool contains(double x, double y, double margin = 0.0) const;
};

/// A doorway with its door.
struct WorldDoor
{
  int id = 0;
  double x = 0.0;                     ///< m, centre of the opening (middle of the wall)
  double y = 0.0;                     ///< m
  double yaw = 0.0;                   ///< rad, wall normal pointing from room_a into room_b
  double width = 0.0;                 ///< m, clear opening width
  DoorState state = DoorState::OPEN;  ///< leaf state
  double opening_angle = 0.0;         ///< rad, leaf angle from closed: 0 closed, pi/2 open, in between half-open
  int hinge_side = 1;                 ///< +1: hinge on the left of yaw (looking along yaw), -1 on the right
  int room_a = 0;                     ///< the side the room was reached from (0 = corridor)
  int room_b = 0;                     ///< the room the leaf swings into
};

/// A piece of furniture (occupied in the map).
struct WorldFurniture
{
  std::string kind;        ///< desk, cabinet, shelf, counter, bench, table, chair, or a FLOOR_WALL object type
  WorldRect rect;          ///< m, footprint (bounding box of the disc for a chair)
  bool round = false;      ///< a disc inscribed in rect (chairs)
  bool legs_only = false;  ///< only four leg blobs at the corners are occupied (tables); rect is the top
  double height = 0.0;     ///< m, top surface height
  double yaw = 0.0;        ///< rad, the direction its front faces (into the room for pieces along a wall)
  int room_id = 0;
};

/// An object for the camera simulation.
struct WorldObject
{
  int id = 0;
  std::string type;
  double x = 0.0;    ///< m
  double y = 0.0;    ///< m
  double z = 0.0;    ///< m, height of its centre above the floor
  double yaw = 0.0;  ///< rad, the direction it faces (into the room for wall objects)
  int room_id = 0;   ///< 0 = corridor
};

/// A generated building.
struct World
{
  cv::Mat occupancy;  ///< CV_8UC1, OCCUPANCY_* values
  cv::Mat labels;     ///< CV_8UC1 class ids, non-zero only on free cells
  double resolution = 0.05;
  double origin_x = 0.0;               ///< m, world x of the left edge of column 0
  double origin_y = 0.0;               ///< m, world y of the bottom edge of the last row
  std::map<int, std::string> classes;  ///< ids used in labels -> name
  std::vector<WorldRoom> rooms;        ///< rooms[i].id == i; rooms[0] is the corridor
  std::vector<WorldDoor> doors;        ///< doors[i].id == i
  std::vector<WorldObject> objects;    ///< objects[i].id == i
  std::vector<WorldFurniture> furniture;
  double wall_thickness = 0.0;  ///< m, interior wall thickness as rasterised (whole cells)
  uint64_t seed = 0;
  std::string style;
  WorldLayout layout = WorldLayout::LOOP;

  /// Cell containing a world point; false when outside the grid (*col, *row still set).
  bool worldToCell(double x, double y, int* col, int* row) const;
  /// World coordinates of the centre of cell (col, row).
  void cellToWorld(int col, int row, double* x, double* y) const;
};

/// Checks ranges, probabilities, names and geometric feasibility; false with a reason in *error.
bool validateWorldConfig(const WorldConfig& config, std::string* error);

/**
 * Reads a style file (format: config/world_styles.yaml): `defaults:` holds keys for every style, `styles: {name:
 * {...}}` the per-style keys (merged over the defaults, mappings key by key), `default_style:` the style used when
 * style is empty. Keys not given keep the WorldConfig() defaults. Unknown keys and malformed values are errors.
 * @return false with "<path>: <problem>" in *error; *config is then unchanged.
 */
bool loadWorldConfig(const std::string& path, const std::string& style, WorldConfig* config, std::string* error);

/// As loadWorldConfig(), from YAML text (messages start with "<yaml>").
bool parseWorldConfig(const std::string& yaml_text, const std::string& style, WorldConfig* config, std::string* error);

/// The style names of a style file, in file order.
bool listWorldStyles(const std::string& path, std::vector<std::string>* names, std::string* error);

/**
 * Generates a building. A layout that cannot be completed (a room where no door fits) is drawn again from the
 * same random stream, up to 20 times, so the result still depends on the seed alone. Takes about 0.3-0.5 s of one
 * core for the default 60 x 40 m building.
 * @return false with a reason in *error when the config is invalid (validateWorldConfig()) or the building
 *         cannot be laid out; *world is then left unspecified.
 */
bool generateWorld(const WorldConfig& config, uint64_t seed, World* world, std::string* error);

/// As above; throws std::invalid_argument with the reason on failure.
World generateWorld(const WorldConfig& config, uint64_t seed);

/// Furniture kinds addFurnitureObjects() accepts: the work surfaces (a desk, a lab bench, a kitchen counter, a
/// centre table), whose names are no object type of the styles.
extern const char* const FURNITURE_OBJECT_KINDS[4];

/**
 * Furniture as camera objects (ours, not in Siemiatkowska et al., whose future work names "a wider range of
 * objects"): appends one WorldObject per furniture piece of the listed kinds, of type = the kind, at the centre of
 * its top (z = its height), in its room, with ids continuing World::objects. The camera simulation and
 * learn_masses then treat a desk or a bench like any other object; this stands for a detector that reports
 * them (a DNN of the ObjectDetector whose classes config/objects.yaml maps to desk, bench, ...).
 * @return false with a reason in *error for a kind outside FURNITURE_OBJECT_KINDS or a kind given twice;
 *         *world is then unchanged. *added (optional) gets the number of objects appended.
 */
bool addFurnitureObjects(const std::vector<std::string>& kinds, World* world, std::size_t* added, std::string* error);

/**
 * The world's occupancy and labels as a LabelledMap (occupancy values mapped to CellState), e.g. to ray-cast in it
 * without writing files. False with a reason in *error for an empty or inconsistent world.
 */
bool worldToLabelledMap(const World& world, LabelledMap* map, std::string* error);

/**
 * Writes dir/map.yaml (with the labels section), map.png, labels.png (via LabelledMap), objects.yaml, doors.yaml,
 * rooms.yaml and preview.png. All files are first written into a staging folder inside dir and then renamed into
 * place, so a failure leaves none of them behind (files of an earlier run are only replaced on success).
 * Creates dir if needed.
 */
bool writeWorld(const World& world, const std::string& dir, std::string* error);

/// The preview image (BGR): labels in colour, walls black, furniture dark grey, doors by state, objects as glyphs,
/// and a legend panel on the right.
cv::Mat renderWorldPreview(const World& world);

/// Text of objects.yaml / doors.yaml / rooms.yaml (as written by writeWorld()).
std::string objectsYaml(const World& world);
std::string doorsYaml(const World& world);
std::string roomsYaml(const World& world);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_WORLD_GENERATOR_H
