/**
 * @file world_generator.cpp
 * @brief Procedural office buildings: layout, walls, doors, furniture and objects (see world_generator.h).
 *
 * Everything is laid out on the building grid: integer cells (gx, gy), gx to the right, gy upwards, cell (gx, gy)
 * covering [gx*res, (gx+1)*res] x [gy*res, (gy+1)*res] in the world frame, whose origin is the lower-left outer
 * corner of the building. Rectangles are half-open cell ranges whose edges are grid lines, so tiles abut exactly.
 *
 * Walls. A cell of region r is wall when the window [gx - b, gx + a] x [gy - b, gy + a] (a = ceil(t/2),
 * b = floor(t/2), t the wall thickness in cells) holds a cell of another region: this puts a wall of exactly t
 * cells centred on every boundary line (a cells on the low side, b on the high side), closed at corners. Cells
 * within outer_wall_thickness of the outside are facade. A room's free floor is then exactly its interior
 * rectangle (a room side that touches the facade anywhere is set back by the facade thickness along its length).
 */
#include "semantic_places/core/world_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace semantic_places
{
namespace
{
constexpr double PI = 3.14159265358979323846;
constexpr int REGION_OUTSIDE = -1;
constexpr int REGION_CORRIDOR = 0;
constexpr int MAX_ATTEMPTS = 20;

/// Cell states on the building grid while building.
enum Cell : uint8_t
{
  CELL_OUTSIDE = 0,
  CELL_WALL,
  CELL_FREE,
  CELL_FURNITURE,
  CELL_LEAF,        ///< open or half-open door leaf
  CELL_LEAF_CLOSED  ///< closed door leaf (passable for the reachability check)
};

/// mt19937_64 with hand-written distributions (std:: distributions differ between standard libraries).
class Rng
{
public:
  explicit Rng(uint64_t seed) : engine_(seed)
  {
  }
  /// Uniform in [0, 1), 53 random bits.
  double uniform()
  {
    return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);
  }
  double uniform(double lo, double hi)
  {
    return lo + (hi - lo) * uniform();
  }
  double uniform(const WorldRange& r)
  {
    return uniform(r.min, r.max);
  }
  /// Uniform integer in [lo, hi] (lo when hi < lo).
  int integer(int lo, int hi)
  {
    if (hi <= lo)
    {
      return lo;
    }
    return lo + static_cast<int>(engine_() % static_cast<uint64_t>(hi - lo + 1));
  }
  bool chance(double p)
  {
    return uniform() < p;
  }
  /// Fisher-Yates shuffle.
  template <class T>
  void shuffle(std::vector<T>* v)
  {
    for (int i = static_cast<int>(v->size()) - 1; i > 0; --i)
    {
      std::swap((*v)[static_cast<std::size_t>(i)], (*v)[static_cast<std::size_t>(integer(0, i))]);
    }
  }
  /// Index drawn with probability proportional to weights[i]; -1 when all weights are 0.
  int pick(const std::vector<double>& weights)
  {
    double total = 0.0;
    for (double w : weights)
    {
      total += std::max(0.0, w);
    }
    if (!(total > 0.0))
    {
      return -1;
    }
    double u = uniform() * total;
    for (std::size_t i = 0; i < weights.size(); ++i)
    {
      const double w = std::max(0.0, weights[i]);
      if (u < w)
      {
        return static_cast<int>(i);
      }
      u -= w;
    }
    for (std::size_t i = weights.size(); i-- > 0;)
    {
      if (weights[i] > 0.0)
      {
        return static_cast<int>(i);
      }
    }
    return -1;
  }

private:
  std::mt19937_64 engine_;
};

/// Half-open rectangle of cells [x0, x1) x [y0, y1) on the building grid.
struct IRect
{
  int x0 = 0;
  int y0 = 0;
  int x1 = 0;
  int y1 = 0;

  int w() const
  {
    return x1 - x0;
  }
  int h() const
  {
    return y1 - y0;
  }
  bool empty() const
  {
    return x1 <= x0 || y1 <= y0;
  }
  bool contains(int x, int y) const
  {
    return x >= x0 && x < x1 && y >= y0 && y < y1;
  }
  bool containsRect(const IRect& o) const
  {
    return o.x0 >= x0 && o.x1 <= x1 && o.y0 >= y0 && o.y1 <= y1;
  }
  bool overlaps(const IRect& o) const
  {
    return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1;
  }
  IRect expanded(int m) const
  {
    return IRect{x0 - m, y0 - m, x1 + m, y1 + m};
  }
};

/// Sides of a rectangle; a block's front is the side facing its corridor.
enum Side
{
  SIDE_BOTTOM = 0,
  SIDE_TOP = 1,
  SIDE_LEFT = 2,
  SIDE_RIGHT = 3
};

/// A rectangle of rooms facing a corridor on its front side.
struct Block
{
  IRect r;
  Side front = SIDE_BOTTOM;
};

/// A corridor rectangle or a room, with its free interior.
struct Tile
{
  IRect r;
  int region = 0;  ///< 0 corridor, else room id
  IRect in;        ///< interior (free floor inside the walls)
};

/// A wall segment shared by two tiles, where a door may go.
struct Segment
{
  bool vertical = false;  ///< a vertical wall line x = line (normal along x), else horizontal y = line
  int line = 0;
  int s0 = 0;  ///< usable along-range [s0, s1) (interior overlap minus clearances)
  int s1 = 0;
  int lo = 0;  ///< tile index on the low side (x < line or y < line)
  int hi = 0;  ///< tile index on the high side
};

/// A door while building, in cells.
struct CellDoor
{
  Segment seg;
  int d0 = 0;  ///< along-range of the opening [d0, d1)
  int d1 = 0;
  bool b_is_hi = true;  ///< room_b lies on the high side
  int room_a = 0;
  int room_b = 0;
};

/// Furniture kinds along walls: size ranges (m), top height (m), chairs per metre of front.
struct FurnitureKind
{
  const char* name;
  WorldRange length;
  WorldRange depth;
  WorldRange height;
  double chairs_per_metre;
};

const FurnitureKind FURNITURE_KINDS[] = {{"bench", {1.6, 2.8}, {0.75, 0.9}, {0.9, 0.9}, 0.9},
                                         {"cabinet", {0.8, 1.2}, {0.4, 0.5}, {1.0, 2.0}, 0.0},
                                         {"counter", {1.5, 3.0}, {0.6, 0.65}, {0.9, 0.9}, 0.0},
                                         {"desk", {1.2, 1.6}, {0.7, 0.8}, {0.75, 0.75}, 0.7},
                                         {"shelf", {0.8, 1.6}, {0.3, 0.4}, {1.8, 2.2}, 0.0}};

const FurnitureKind* furnitureKind(const std::string& name)
{
  for (const auto& k : FURNITURE_KINDS)
  {
    if (name == k.name)
    {
      return &k;
    }
  }
  return nullptr;
}

/// Direction (unit vector) a side's inward normal points to, as yaw.
double inwardYaw(Side s)
{
  switch (s)
  {
    case SIDE_BOTTOM:
      return PI / 2.0;
    case SIDE_TOP:
      return -PI / 2.0;
    case SIDE_LEFT:
      return 0.0;
    case SIDE_RIGHT:
      return PI;
  }
  return 0.0;
}

}  // namespace

bool WorldRoom::contains(double x, double y, double margin) const
{
  for (const auto& r : interior)
  {
    if (r.contains(x, y, margin))
    {
      return true;
    }
  }
  return false;
}

bool World::worldToCell(double x, double y, int* col, int* row) const
{
  *col = static_cast<int>(std::floor((x - origin_x) / resolution));
  *row = occupancy.rows - 1 - static_cast<int>(std::floor((y - origin_y) / resolution));
  return *col >= 0 && *row >= 0 && *col < occupancy.cols && *row < occupancy.rows;
}

void World::cellToWorld(int col, int row, double* x, double* y) const
{
  *x = origin_x + (col + 0.5) * resolution;
  *y = origin_y + (occupancy.rows - 1 - row + 0.5) * resolution;
}

namespace
{
/// One generation attempt. All state lives here; the random stream continues across attempts.
class Builder
{
public:
  Builder(const WorldConfig& config, Rng* rng);
  /// Builds the building into *world; false with a reason when this attempt cannot be completed.
  bool run(World* world, std::string* error);

private:
  const WorldConfig& c_;
  Rng& rng_;
  double res_;
  int width_ = 0;  ///< building extent in cells
  int height_ = 0;
  int wall_ = 0;    ///< interior wall thickness t in cells
  int wall_a_ = 0;  ///< cells of an interior wall on the low side of its line (ceil(t/2))
  int wall_b_ = 0;  ///< cells on the high side (floor(t/2))
  int facade_ = 0;  ///< facade thickness in cells

  std::vector<IRect> corridors_;
  std::vector<Block> blocks_;
  std::vector<Tile> tiles_;  ///< corridor tiles first, then rooms in id order
  int corridor_tiles_ = 0;
  std::vector<int> region_;  ///< per building cell: REGION_OUTSIDE, REGION_CORRIDOR or a room id
  std::vector<uint8_t> cell_;
  std::vector<const RoomTypeConfig*> room_type_;  ///< per room id (index 0 unused)
  std::vector<CellDoor> doors_;
  std::vector<WorldDoor> world_doors_;
  std::vector<std::vector<int>> room_doors_;  ///< door indices per room id (0 = corridor)
  std::vector<std::vector<IRect>> keepout_;   ///< per room id: door swing zones, table zone
  std::vector<std::vector<IRect>> wall_objects_;
  std::vector<int> free_count_;  ///< free cells per region
  std::vector<int> seed_cell_;   ///< per region: a cell that is never occupied (BFS start)
  std::vector<WorldFurniture> furniture_;
  std::vector<WorldObject> objects_;
  std::vector<uint32_t> stamp_;
  uint32_t stamp_value_ = 0;
  std::vector<int> queue_;

  int cells(double metres) const
  {
    return static_cast<int>(std::lround(metres / res_));
  }
  int index(int x, int y) const
  {
    return y * width_ + x;
  }
  bool inGrid(int x, int y) const
  {
    return x >= 0 && y >= 0 && x < width_ && y < height_;
  }
  int regionAt(int x, int y) const
  {
    return inGrid(x, y) ? region_[index(x, y)] : REGION_OUTSIDE;
  }
  int roomCount() const
  {
    return static_cast<int>(tiles_.size()) - corridor_tiles_;
  }
  const Tile& roomTile(int room) const
  {
    return tiles_[corridor_tiles_ + room - 1];
  }
  WorldRect toMetres(const IRect& r) const
  {
    return WorldRect{r.x0 * res_, r.y0 * res_, r.x1 * res_, r.y1 * res_};
  }
  template <class T>
  void shuffle(std::vector<T>* v)
  {
    rng_.shuffle(v);
  }
  int drawEnd()
  {
    return rng_.chance(c_.end_room_probability) ? cells(rng_.uniform(c_.room_depth)) : 0;
  }

  void layoutStraight();
  void layoutLShape();
  void layoutTJunction();
  void layoutLoop();
  void layoutRing();
  std::vector<int> splitLength(int length);
  void splitBlock(const Block& block);
  void rasterRegions();
  void computeWalls();
  int sideInset(const IRect& r, Side side, int region) const;
  void assignRoomTypes();
  bool segmentBetween(int i, int j, Segment* seg) const;
  void doorZones(const CellDoor& d, IRect* lo_zone, IRect* hi_zone) const;
  bool placeDoor(const Segment& seg, int room_a, int room_b);
  bool connectRooms(std::string* error);
  void rasterDoors();
  IRect regionBounds(int region) const;
  int countRegionFree(int region) const;
  int reachable(int region, std::vector<int>* unreached);
  bool sealSlivers(std::string* error);
  bool cellsFree(const IRect& r) const;
  bool hitsKeepout(const IRect& r, int region) const;
  bool wallBehind(const IRect& r, Side side) const;
  bool tryOccupy(const IRect& r, int region, const IRect& area);
  bool tryDisc(double cx, double cy, double radius, int region, const IRect& area, IRect* box);
  bool wallSpot(const IRect& area, int length, int depth, IRect* rect, Side* side);
  void addFurniture(const std::string& kind, const IRect& r, double height, double yaw, int room, bool round,
                    bool legs_only);
  void addObject(const std::string& type, double x, double y, double z, double yaw, int room);
  void placeTable(int room);
  void placeChairs(const IRect& piece, Side side, double chairs_per_metre, int room, const IRect& area);
  void placeWallFurniture(int room);
  bool placeLegs(const IRect& r, Side side, int room, const IRect& area);
  std::vector<IRect> areaOf(int region) const;
  void placeObjectRule(const ObjectRule& rule, int region);
  void placeDoorRecesses();
  void placeCorridorPiers();
  void roughenWalls();
  bool bumpKeepsRegionConnected(int x, int y) const;
  void furnish();
  void fillWorld(World* world) const;
};

Builder::Builder(const WorldConfig& config, Rng* rng) : c_(config), rng_(*rng), res_(config.resolution)
{
  width_ = cells(c_.width);
  height_ = cells(c_.height);
  wall_ = std::max(1, cells(c_.wall_thickness));
  wall_a_ = (wall_ + 1) / 2;
  wall_b_ = wall_ / 2;
  facade_ = std::max(wall_a_, cells(c_.outer_wall_thickness));
}

void Builder::layoutStraight()
{
  const int cw = cells(rng_.uniform(c_.corridor_width));
  int end_l = drawEnd();
  int end_r = drawEnd();
  if (width_ - end_l - end_r < 2 * cells(c_.room_width.max))
  {
    end_l = end_r = 0;
  }
  const int span = height_ - cw;
  const int dmin = cells(c_.room_depth.min);
  const int lo = std::max(dmin, span / 2 - cells(1.0));
  const int hi = std::min(span - dmin, span / 2 + cells(1.0));
  const int yc = lo <= hi ? rng_.integer(lo, hi) : span / 2;
  corridors_.push_back({end_l, yc, width_ - end_r, yc + cw});
  blocks_.push_back({{end_l, 0, width_ - end_r, yc}, SIDE_TOP});
  blocks_.push_back({{end_l, yc + cw, width_ - end_r, height_}, SIDE_BOTTOM});
  if (end_l > 0)
  {
    blocks_.push_back({{0, 0, end_l, height_}, SIDE_RIGHT});
  }
  if (end_r > 0)
  {
    blocks_.push_back({{width_ - end_r, 0, width_, height_}, SIDE_LEFT});
  }
}

void Builder::layoutLShape()
{
  // A horizontal wing along the bottom (depth d1) and a vertical wing on the left (depth d2).
  const int cw = cells(rng_.uniform(c_.corridor_width));
  const int d1 = cells(rng_.uniform(c_.wing_depth));
  const int d2 = cells(rng_.uniform(c_.wing_depth));
  const int h0 = (d1 - cw) / 2;
  const int v0 = (d2 - cw) / 2;
  int end_r = drawEnd();
  int end_t = drawEnd();
  if (width_ - end_r - d2 < cells(c_.room_width.max))
  {
    end_r = 0;
  }
  if (height_ - end_t - d1 < cells(c_.room_width.max))
  {
    end_t = 0;
  }
  corridors_.push_back({v0, h0, width_ - end_r, h0 + cw});
  corridors_.push_back({v0, h0 + cw, v0 + cw, height_ - end_t});
  blocks_.push_back({{0, 0, width_ - end_r, h0}, SIDE_TOP});
  blocks_.push_back({{0, h0, v0, height_ - end_t}, SIDE_RIGHT});
  blocks_.push_back({{v0 + cw, h0 + cw, width_ - end_r, d1}, SIDE_BOTTOM});
  blocks_.push_back({{v0 + cw, d1, d2, height_ - end_t}, SIDE_LEFT});
  if (end_r > 0)
  {
    blocks_.push_back({{width_ - end_r, 0, width_, d1}, SIDE_LEFT});
  }
  if (end_t > 0)
  {
    blocks_.push_back({{0, height_ - end_t, d2, height_}, SIDE_BOTTOM});
  }
}

void Builder::layoutTJunction()
{
  // A top wing of depth d1 over the full width and a centred stem of width d2 below it.
  const int cw = cells(rng_.uniform(c_.corridor_width));
  const int d1 = cells(rng_.uniform(c_.wing_depth));
  const int d2 = cells(rng_.uniform(c_.wing_depth));
  const int top = height_ - d1;
  const int h0 = top + (d1 - cw) / 2;
  const int sx0 = (width_ - d2) / 2;
  const int v0 = sx0 + (d2 - cw) / 2;
  int end_l = drawEnd();
  int end_r = drawEnd();
  int end_b = drawEnd();
  if (sx0 - end_l < cells(c_.room_width.max) || width_ - sx0 - d2 - end_r < cells(c_.room_width.max))
  {
    end_l = end_r = 0;
  }
  if (top - end_b < cells(c_.room_width.max))
  {
    end_b = 0;
  }
  corridors_.push_back({end_l, h0, width_ - end_r, h0 + cw});
  corridors_.push_back({v0, end_b, v0 + cw, h0});
  blocks_.push_back({{end_l, h0 + cw, width_ - end_r, height_}, SIDE_BOTTOM});
  blocks_.push_back({{end_l, top, v0, h0}, SIDE_TOP});
  blocks_.push_back({{v0 + cw, top, width_ - end_r, h0}, SIDE_TOP});
  blocks_.push_back({{sx0, end_b, v0, top}, SIDE_RIGHT});
  blocks_.push_back({{v0 + cw, end_b, sx0 + d2, top}, SIDE_LEFT});
  if (end_l > 0)
  {
    blocks_.push_back({{0, top, end_l, height_}, SIDE_RIGHT});
  }
  if (end_r > 0)
  {
    blocks_.push_back({{width_ - end_r, top, width_, height_}, SIDE_LEFT});
  }
  if (end_b > 0)
  {
    blocks_.push_back({{sx0, 0, sx0 + d2, end_b}, SIDE_TOP});
  }
}

void Builder::layoutLoop()
{
  const int cw = cells(rng_.uniform(c_.corridor_width));
  const int db = cells(rng_.uniform(c_.room_depth));
  const int dt = cells(rng_.uniform(c_.room_depth));
  const int dl = cells(rng_.uniform(c_.room_depth));
  const int dr = cells(rng_.uniform(c_.room_depth));
  // Ring corridor between the facade rooms and the core.
  corridors_.push_back({dl, db, width_ - dr, db + cw});
  corridors_.push_back({dl, height_ - dt - cw, width_ - dr, height_ - dt});
  corridors_.push_back({dl, db + cw, dl + cw, height_ - dt - cw});
  corridors_.push_back({width_ - dr - cw, db + cw, width_ - dr, height_ - dt - cw});
  blocks_.push_back({{0, 0, width_, db}, SIDE_TOP});
  blocks_.push_back({{0, height_ - dt, width_, height_}, SIDE_BOTTOM});
  blocks_.push_back({{0, db, dl, height_ - dt}, SIDE_RIGHT});
  blocks_.push_back({{width_ - dr, db, width_, height_ - dt}, SIDE_LEFT});
  const IRect core{dl + cw, db + cw, width_ - dr - cw, height_ - dt - cw};
  const bool long_x = core.w() >= core.h();
  const int short_side = long_x ? core.h() : core.w();
  const int dmin = cells(c_.room_depth.min);
  if (short_side < 2 * dmin)
  {
    blocks_.push_back({core, long_x ? SIDE_BOTTOM : SIDE_LEFT});
  }
  else if (short_side <= 2 * cells(c_.room_depth.max))
  {
    // Two rows of core rooms, one facing each long ring side.
    const int jitter = std::min(cells(0.5), short_side / 2 - dmin);
    const int m = short_side / 2 + rng_.integer(-jitter, jitter);
    if (long_x)
    {
      blocks_.push_back({{core.x0, core.y0, core.x1, core.y0 + m}, SIDE_BOTTOM});
      blocks_.push_back({{core.x0, core.y0 + m, core.x1, core.y1}, SIDE_TOP});
    }
    else
    {
      blocks_.push_back({{core.x0, core.y0, core.x0 + m, core.y1}, SIDE_LEFT});
      blocks_.push_back({{core.x0 + m, core.y0, core.x1, core.y1}, SIDE_RIGHT});
    }
  }
  else
  {
    // A deep core gets a cross corridor along its long axis.
    const int m = (short_side - cw) / 2;
    if (long_x)
    {
      corridors_.push_back({core.x0, core.y0 + m, core.x1, core.y0 + m + cw});
      blocks_.push_back({{core.x0, core.y0, core.x1, core.y0 + m}, SIDE_BOTTOM});
      blocks_.push_back({{core.x0, core.y0 + m + cw, core.x1, core.y1}, SIDE_TOP});
    }
    else
    {
      corridors_.push_back({core.x0 + m, core.y0, core.x0 + m + cw, core.y1});
      blocks_.push_back({{core.x0, core.y0, core.x0 + m, core.y1}, SIDE_LEFT});
      blocks_.push_back({{core.x0 + m + cw, core.y0, core.x1, core.y1}, SIDE_RIGHT});
    }
  }
}

void Builder::layoutRing()
{
  // Every size is its range's minimum, so that no draw breaks the symmetry; the side is rounded down to whole rooms.
  const int cw = cells(c_.corridor_width.min);
  const int d = cells(c_.room_depth.min);
  const int rw = cells(c_.room_width.min);
  const int rooms_per_side = std::max(1, (width_ - 2 * (d + cw)) / rw);
  const int side = 2 * (d + cw) + rooms_per_side * rw;
  width_ = side;
  height_ = side;
  // Each corridor tile spans the ring's full outer edge on its side; the room blocks face only the straight part
  // between the corners, so every room touches exactly one corridor tile (one candidate door wall).
  corridors_.push_back({d, d, side - d, d + cw});
  corridors_.push_back({d, side - d - cw, side - d, side - d});
  corridors_.push_back({d, d + cw, d + cw, side - d - cw});
  corridors_.push_back({side - d - cw, d + cw, side - d, side - d - cw});
  const int a = d + cw;
  const int b = side - d - cw;
  blocks_.push_back({{a, 0, b, d}, SIDE_TOP});
  blocks_.push_back({{a, side - d, b, side}, SIDE_BOTTOM});
  blocks_.push_back({{0, a, d, b}, SIDE_RIGHT});
  blocks_.push_back({{side - d, a, side, b}, SIDE_LEFT});
}

std::vector<int> Builder::splitLength(int length)
{
  if (c_.layout == WorldLayout::RING)
  {
    // layoutRing() made every block a whole number of rooms long.
    const int rw = cells(c_.room_width.min);
    return std::vector<int>(static_cast<std::size_t>(std::max(1, length / rw)), rw);
  }
  std::vector<int> widths;
  const int wmin = cells(c_.room_width.min);
  const int wmax = cells(c_.room_width.max);
  int pos = 0;
  while (pos < length)
  {
    const int rem = length - pos;
    int w = rng_.chance(c_.large_room_probability) ? cells(rng_.uniform(c_.large_room_width))
                                                   : cells(rng_.uniform(c_.room_width));
    if (rem < w + wmin)
    {
      // Too little would be left for another room: take the rest, or halve it when that is too wide.
      w = rem <= std::max(w, wmax) ? rem : rem / 2;
    }
    w = std::max(1, w);
    widths.push_back(w);
    pos += w;
  }
  return widths;
}

void Builder::splitBlock(const Block& b)
{
  const bool along_x = b.front == SIDE_BOTTOM || b.front == SIDE_TOP;
  const int length = along_x ? b.r.w() : b.r.h();
  const int depth = along_x ? b.r.h() : b.r.w();
  if (length <= 0 || depth <= 0)
  {
    return;
  }
  // Rows parallel to the front: deeper blocks get rows behind the front row (reached through a neighbour).
  const int dmin = cells(c_.room_depth.min);
  const int dmax = cells(c_.room_depth.max);
  int rows = 1;
  if (depth > dmax)
  {
    rows = (depth + dmax - 1) / dmax;
    while (rows > 1 && depth / rows < dmin)
    {
      --rows;
    }
  }
  std::vector<int> depths;
  if (rows == 2)
  {
    const int lo = std::max(dmin, depth - dmax);
    const int hi = std::min(dmax, depth - dmin);
    const int front = lo <= hi ? rng_.integer(lo, hi) : depth / 2;
    depths = {front, depth - front};
  }
  else
  {
    for (int k = 0; k < rows; ++k)
    {
      depths.push_back(depth / rows + (k == rows - 1 ? depth % rows : 0));
    }
  }
  int offset = 0;
  for (int d : depths)
  {
    int pos = 0;
    for (int w : splitLength(length))
    {
      IRect r;
      switch (b.front)
      {
        case SIDE_BOTTOM:
          r = {b.r.x0 + pos, b.r.y0 + offset, b.r.x0 + pos + w, b.r.y0 + offset + d};
          break;
        case SIDE_TOP:
          r = {b.r.x0 + pos, b.r.y1 - offset - d, b.r.x0 + pos + w, b.r.y1 - offset};
          break;
        case SIDE_LEFT:
          r = {b.r.x0 + offset, b.r.y0 + pos, b.r.x0 + offset + d, b.r.y0 + pos + w};
          break;
        case SIDE_RIGHT:
          r = {b.r.x1 - offset - d, b.r.y0 + pos, b.r.x1 - offset, b.r.y0 + pos + w};
          break;
      }
      Tile t;
      t.r = r;
      t.region = roomCount() + 1;
      tiles_.push_back(t);
      pos += w;
    }
    offset += d;
  }
}

void Builder::rasterRegions()
{
  region_.assign(static_cast<std::size_t>(width_) * height_, REGION_OUTSIDE);
  for (const auto& t : tiles_)
  {
    for (int y = std::max(0, t.r.y0); y < std::min(height_, t.r.y1); ++y)
    {
      for (int x = std::max(0, t.r.x0); x < std::min(width_, t.r.x1); ++x)
      {
        region_[index(x, y)] = t.region;
      }
    }
  }
}

/// Box minimum / maximum over the window [x - lo, x + hi] x [y - lo, y + hi]; cells off the grid count as outside.
void boxMinMax(const std::vector<int>& in, int width, int height, int lo, int hi, std::vector<int>* out_min,
               std::vector<int>* out_max)
{
  std::vector<int> tmin(in.size());
  std::vector<int> tmax(in.size());
  for (int y = 0; y < height; ++y)
  {
    const int* row = &in[static_cast<std::size_t>(y) * width];
    for (int x = 0; x < width; ++x)
    {
      int mn = std::numeric_limits<int>::max();
      int mx = std::numeric_limits<int>::lowest();
      for (int k = x - lo; k <= x + hi; ++k)
      {
        const int v = (k < 0 || k >= width) ? REGION_OUTSIDE : row[k];
        mn = std::min(mn, v);
        mx = std::max(mx, v);
      }
      tmin[static_cast<std::size_t>(y) * width + x] = mn;
      tmax[static_cast<std::size_t>(y) * width + x] = mx;
    }
  }
  out_min->assign(in.size(), 0);
  out_max->assign(in.size(), 0);
  for (int y = 0; y < height; ++y)
  {
    for (int x = 0; x < width; ++x)
    {
      int mn = std::numeric_limits<int>::max();
      int mx = std::numeric_limits<int>::lowest();
      for (int k = y - lo; k <= y + hi; ++k)
      {
        const bool off = k < 0 || k >= height;
        const std::size_t i = static_cast<std::size_t>(k) * width + x;
        mn = std::min(mn, off ? REGION_OUTSIDE : tmin[i]);
        mx = std::max(mx, off ? REGION_OUTSIDE : tmax[i]);
      }
      (*out_min)[static_cast<std::size_t>(y) * width + x] = mn;
      (*out_max)[static_cast<std::size_t>(y) * width + x] = mx;
    }
  }
}

int Builder::sideInset(const IRect& r, Side side, int region) const
{
  bool same = true;
  bool outside = false;
  const bool horizontal = side == SIDE_BOTTOM || side == SIDE_TOP;
  const int n = horizontal ? r.w() : r.h();
  for (int k = 0; k < n; ++k)
  {
    int x = 0;
    int y = 0;
    switch (side)
    {
      case SIDE_BOTTOM:
        x = r.x0 + k, y = r.y0 - 1;
        break;
      case SIDE_TOP:
        x = r.x0 + k, y = r.y1;
        break;
      case SIDE_LEFT:
        x = r.x0 - 1, y = r.y0 + k;
        break;
      case SIDE_RIGHT:
        x = r.x1, y = r.y0 + k;
        break;
    }
    const int v = regionAt(x, y);
    same = same && v == region;
    outside = outside || v == REGION_OUTSIDE;
  }
  if (same)
  {
    return 0;  // an open side between two corridor tiles
  }
  if (outside)
  {
    return facade_;
  }
  // The wall of a line: wall_a_ cells below / left of it, wall_b_ above / right of it.
  return (side == SIDE_BOTTOM || side == SIDE_LEFT) ? wall_b_ : wall_a_;
}

void Builder::computeWalls()
{
  std::vector<int> mn;
  std::vector<int> mx;
  boxMinMax(region_, width_, height_, wall_b_, wall_a_, &mn, &mx);
  std::vector<int> fmin;
  std::vector<int> fmax;
  boxMinMax(region_, width_, height_, facade_, facade_, &fmin, &fmax);
  cell_.assign(region_.size(), CELL_OUTSIDE);
  for (std::size_t i = 0; i < region_.size(); ++i)
  {
    if (region_[i] != REGION_OUTSIDE)
    {
      const bool wall = mn[i] != mx[i] || fmin[i] == REGION_OUTSIDE;
      cell_[i] = wall ? CELL_WALL : CELL_FREE;
    }
  }
  for (auto& t : tiles_)
  {
    t.in = IRect{t.r.x0 + sideInset(t.r, SIDE_LEFT, t.region), t.r.y0 + sideInset(t.r, SIDE_BOTTOM, t.region),
                 t.r.x1 - sideInset(t.r, SIDE_RIGHT, t.region), t.r.y1 - sideInset(t.r, SIDE_TOP, t.region)};
    if (t.region == REGION_CORRIDOR)
    {
      continue;
    }
    // A room's free floor is exactly its interior rectangle.
    for (int y = t.r.y0; y < t.r.y1; ++y)
    {
      for (int x = t.r.x0; x < t.r.x1; ++x)
      {
        if (!t.in.contains(x, y))
        {
          cell_[index(x, y)] = CELL_WALL;
        }
      }
    }
  }
}

void Builder::assignRoomTypes()
{
  const int n = roomCount();
  room_type_.assign(static_cast<std::size_t>(n) + 1, nullptr);
  std::vector<double> area(static_cast<std::size_t>(n) + 1, 0.0);
  for (int r = 1; r <= n; ++r)
  {
    const IRect& in = roomTile(r).in;
    area[r] = std::max(0, in.w()) * std::max(0, in.h()) * res_ * res_;
  }
  std::vector<int> count(c_.room_types.size(), 0);
  auto fits = [&](std::size_t t, int r)
  { return area[r] >= c_.room_types[t].area.min && area[r] <= c_.room_types[t].area.max; };
  // Minimum counts first, on random fitting rooms.
  for (std::size_t t = 0; t < c_.room_types.size(); ++t)
  {
    for (int k = 0; k < c_.room_types[t].min_count; ++k)
    {
      std::vector<int> candidates;
      for (int r = 1; r <= n; ++r)
      {
        if (room_type_[r] == nullptr && fits(t, r))
        {
          candidates.push_back(r);
        }
      }
      if (candidates.empty())
      {
        break;
      }
      const int r = candidates[rng_.integer(0, static_cast<int>(candidates.size()) - 1)];
      room_type_[r] = &c_.room_types[t];
      ++count[t];
    }
  }
  for (int r = 1; r <= n; ++r)
  {
    if (room_type_[r] != nullptr)
    {
      continue;
    }
    std::vector<double> weights(c_.room_types.size(), 0.0);
    for (std::size_t t = 0; t < c_.room_types.size(); ++t)
    {
      if (fits(t, r) && count[t] < c_.room_types[t].max_count)
      {
        weights[t] = c_.room_types[t].weight;
      }
    }
    int pick = rng_.pick(weights);
    if (pick < 0)
    {
      // No type accepts this size: the weighted type whose area range is nearest.
      double best = std::numeric_limits<double>::max();
      for (std::size_t t = 0; t < c_.room_types.size(); ++t)
      {
        const auto& a = c_.room_types[t].area;
        const double d = area[r] < a.min ? a.min - area[r] : (area[r] > a.max ? area[r] - a.max : 0.0);
        if (c_.room_types[t].weight > 0.0 && d < best)
        {
          best = d;
          pick = static_cast<int>(t);
        }
      }
    }
    room_type_[r] = &c_.room_types[static_cast<std::size_t>(pick)];
    ++count[static_cast<std::size_t>(pick)];
  }
}

bool Builder::segmentBetween(int i, int j, Segment* seg) const
{
  const Tile& a = tiles_[i];
  const Tile& b = tiles_[j];
  Segment s;
  int o0 = 0;
  int o1 = 0;
  if (a.r.x1 == b.r.x0 || b.r.x1 == a.r.x0)
  {
    s.vertical = true;
    const bool a_low = a.r.x1 == b.r.x0;
    s.line = a_low ? a.r.x1 : b.r.x1;
    s.lo = a_low ? i : j;
    s.hi = a_low ? j : i;
    o0 = std::max(a.in.y0, b.in.y0);
    o1 = std::min(a.in.y1, b.in.y1);
    if (std::max(a.r.y0, b.r.y0) >= std::min(a.r.y1, b.r.y1))
    {
      return false;
    }
  }
  else if (a.r.y1 == b.r.y0 || b.r.y1 == a.r.y0)
  {
    s.vertical = false;
    const bool a_low = a.r.y1 == b.r.y0;
    s.line = a_low ? a.r.y1 : b.r.y1;
    s.lo = a_low ? i : j;
    s.hi = a_low ? j : i;
    o0 = std::max(a.in.x0, b.in.x0);
    o1 = std::min(a.in.x1, b.in.x1);
    if (std::max(a.r.x0, b.r.x0) >= std::min(a.r.x1, b.r.x1))
    {
      return false;
    }
  }
  else
  {
    return false;
  }
  const int clearance = cells(c_.door_clearance);
  s.s0 = o0 + clearance;
  s.s1 = o1 - clearance;
  *seg = s;
  return s.s1 - s.s0 >= std::max(2, cells(c_.door_width.min));
}

/// The swing / passage zones of a door on the low and high side of its wall (furniture keeps out of them).
void Builder::doorZones(const CellDoor& d, IRect* lo_zone, IRect* hi_zone) const
{
  const int margin = cells(0.3);
  const bool v = d.seg.vertical;
  const int na = v ? tiles_[d.seg.lo].in.x1 : tiles_[d.seg.lo].in.y1;
  const int nb = v ? tiles_[d.seg.hi].in.x0 : tiles_[d.seg.hi].in.y0;
  const int reach = d.d1 - d.d0 + margin;
  const int a0 = d.d0 - margin;
  const int a1 = d.d1 + margin;
  *lo_zone = v ? IRect{na - reach, a0, na, a1} : IRect{a0, na - reach, a1, na};
  *hi_zone = v ? IRect{nb, a0, nb + reach, a1} : IRect{a0, nb, a1, nb + reach};
}

bool Builder::placeDoor(const Segment& seg, int room_a, int room_b)
{
  const int wmin = std::max(2, cells(c_.door_width.min));
  const int avail = seg.s1 - seg.s0;
  if (avail < wmin)
  {
    return false;
  }
  const bool ring = c_.layout == WorldLayout::RING;
  int wc = std::max(wmin, std::min(avail, ring ? cells(c_.door_width.min) : cells(rng_.uniform(c_.door_width))));
  if (ring && (avail - wc) % 2 != 0 && wc < avail)
  {
    // A centred door needs an even margin: otherwise it sits half a cell off-centre, and a room whose twin is
    // walled the other way round (the end rooms beside a cut corner) gets its door one cell off its twin's.
    ++wc;
  }
  const int gap = 2 * cells(c_.door_clearance) + cells(0.3);
  for (int trial = 0; trial < 8; ++trial)
  {
    // RING: centred, so that the doors turn with the walls.
    const int d0 = ring ? seg.s0 + (avail - wc) / 2 : rng_.integer(seg.s0, seg.s1 - wc);
    bool clash = false;
    for (const auto& d : doors_)
    {
      clash = clash ||
              (d.seg.vertical == seg.vertical && d.seg.line == seg.line && d0 - gap < d.d1 && d.d0 < d0 + wc + gap);
    }
    if (clash)
    {
      continue;
    }
    CellDoor door;
    door.seg = seg;
    door.d0 = d0;
    door.d1 = d0 + wc;
    door.room_a = room_a;
    door.room_b = room_b;
    door.b_is_hi = tiles_[seg.hi].region == room_b;
    // Inside a room no two door zones may overlap: a leaf would otherwise swing across another door's passage
    // (two doors near one corner) and could close off a pocket. Leaves never swing into the corridor.
    IRect lo_zone;
    IRect hi_zone;
    doorZones(door, &lo_zone, &hi_zone);
    for (const auto& d : doors_)
    {
      IRect dlo;
      IRect dhi;
      doorZones(d, &dlo, &dhi);
      const int rl = tiles_[d.seg.lo].region;
      const int rh = tiles_[d.seg.hi].region;
      const int nl = tiles_[seg.lo].region;
      const int nh = tiles_[seg.hi].region;
      auto hit = [&](int region, const IRect& zone) {
        return region != REGION_CORRIDOR &&
               ((rl == region && dlo.overlaps(zone)) || (rh == region && dhi.overlaps(zone)));
      };
      clash = clash || hit(nl, lo_zone) || hit(nh, hi_zone);
    }
    if (clash)
    {
      continue;
    }
    doors_.push_back(door);
    return true;
  }
  return false;
}

bool Builder::connectRooms(std::string* error)
{
  const int n = roomCount();
  std::vector<bool> connected(static_cast<std::size_t>(n) + 1, false);
  connected[0] = true;
  Segment seg;
  const int wmin = std::max(2, cells(c_.door_width.min));
  // Corridor doors.
  for (int r = 1; r <= n; ++r)
  {
    const int ti = corridor_tiles_ + r - 1;
    std::vector<Segment> options;
    for (int k = 0; k < corridor_tiles_; ++k)
    {
      if (segmentBetween(ti, k, &seg))
      {
        options.push_back(seg);
      }
    }
    if (options.empty())
    {
      continue;
    }
    shuffle(&options);
    for (const auto& s : options)
    {
      connected[r] = connected[r] || placeDoor(s, REGION_CORRIDOR, r);
    }
    if (connected[r] && rng_.chance(c_.second_door_probability))
    {
      // A second door only on a wall long enough for two doors well apart.
      const Segment& s2 = options[rng_.integer(0, static_cast<int>(options.size()) - 1)];
      if (s2.s1 - s2.s0 >= 3 * wmin + 2 * cells(c_.door_width.max))
      {
        placeDoor(s2, REGION_CORRIDOR, r);
      }
    }
  }
  // Rooms without a usable corridor wall open into a connected neighbour (repeated for rooms behind rooms).
  bool changed = true;
  while (changed)
  {
    changed = false;
    for (int r = 1; r <= n; ++r)
    {
      if (connected[r])
      {
        continue;
      }
      const int ti = corridor_tiles_ + r - 1;
      std::vector<std::pair<Segment, int>> options;
      for (int q = 1; q <= n; ++q)
      {
        if (connected[q] && segmentBetween(ti, corridor_tiles_ + q - 1, &seg))
        {
          options.emplace_back(seg, q);
        }
      }
      if (options.empty())
      {
        continue;
      }
      shuffle(&options);
      for (const auto& o : options)
      {
        if (!connected[r] && placeDoor(o.first, o.second, r))
        {
          connected[r] = true;
          changed = true;
        }
      }
    }
  }
  for (int r = 1; r <= n; ++r)
  {
    if (!connected[r])
    {
      const IRect& t = roomTile(r).r;
      *error = "room " + std::to_string(r) + " (" + std::to_string(t.w() * res_) + " x " +
               std::to_string(t.h() * res_) + " m) has no wall where a door fits";
      return false;
    }
  }
  // Extra doors between neighbouring rooms.
  for (int r = 1; r <= n; ++r)
  {
    for (int q = r + 1; q <= n; ++q)
    {
      if (!segmentBetween(corridor_tiles_ + r - 1, corridor_tiles_ + q - 1, &seg))
      {
        continue;
      }
      bool exists = false;
      for (const auto& d : doors_)
      {
        exists = exists || (d.room_a == r && d.room_b == q) || (d.room_a == q && d.room_b == r);
      }
      if (!exists && rng_.chance(c_.neighbour_door_probability))
      {
        placeDoor(seg, r, q);
      }
    }
  }
  return true;
}

void Builder::rasterDoors()
{
  world_doors_.clear();
  room_doors_.assign(static_cast<std::size_t>(roomCount()) + 1, {});
  keepout_.assign(static_cast<std::size_t>(roomCount()) + 1, {});
  // Builds a rectangle from along / normal ranges of a door's wall.
  auto make = [](bool vertical, int a0, int a1, int n0, int n1) {
    return vertical ? IRect{n0, a0, n1, a1} : IRect{a0, n0, a1, n1};
  };
  for (std::size_t k = 0; k < doors_.size(); ++k)
  {
    const CellDoor& d = doors_[k];
    const bool v = d.seg.vertical;
    const Tile& lo = tiles_[d.seg.lo];
    const Tile& hi = tiles_[d.seg.hi];
    const int na = v ? lo.in.x1 : lo.in.y1;  // low-side interior face
    const int nb = v ? hi.in.x0 : hi.in.y0;  // high-side interior face
    const int wc = d.d1 - d.d0;
    const IRect gap = make(v, d.d0, d.d1, na, nb);
    for (int y = gap.y0; y < gap.y1; ++y)
    {
      for (int x = gap.x0; x < gap.x1; ++x)
      {
        cell_[index(x, y)] = CELL_FREE;
      }
    }
    WorldDoor w;
    w.id = static_cast<int>(k);
    w.room_a = d.room_a;
    w.room_b = d.room_b;
    w.width = wc * res_;
    const double along_c = 0.5 * (d.d0 + d.d1) * res_;
    w.x = v ? d.seg.line * res_ : along_c;
    w.y = v ? along_c : d.seg.line * res_;
    const int vs = d.b_is_hi ? 1 : -1;  // normal sign from room_a into room_b
    w.yaw = v ? (vs > 0 ? 0.0 : PI) : (vs > 0 ? PI / 2.0 : -PI / 2.0);
    const double u = rng_.uniform();
    w.state =
        u < c_.door_open_probability
            ? DoorState::OPEN
            : (u < c_.door_open_probability + c_.door_half_open_probability ? DoorState::HALF_OPEN : DoorState::CLOSED);
    w.hinge_side = rng_.chance(0.5) ? 1 : -1;
    if (c_.layout == WorldLayout::RING)
    {
      // A turn keeps the handedness, so one side for all keeps the leaves symmetric. The draw above still happens,
      // so the random stream, and with it the objects placed later, stays as measured.
      w.hinge_side = 1;
    }
    w.opening_angle = w.state == DoorState::OPEN
                          ? PI / 2.0
                          : (w.state == DoorState::HALF_OPEN ? rng_.uniform(c_.half_open_angle) : 0.0);
    if (w.state == DoorState::CLOSED)
    {
      // A leaf one cell thick across the opening, on the wall line: the first cell row past the line (the last
      // before it when the high side has no wall cells), so the gap cells on either side of the leaf stay
      // connected to their own region.
      const int row = nb > d.seg.line ? d.seg.line : d.seg.line - 1;
      const IRect leaf = make(v, d.d0, d.d1, row, row + 1);
      for (int y = leaf.y0; y < leaf.y1; ++y)
      {
        for (int x = leaf.x0; x < leaf.x1; ++x)
        {
          cell_[index(x, y)] = CELL_LEAF_CLOSED;
        }
      }
    }
    else
    {
      // Hinge half a cell outside the jamb on the room_b face; "left of yaw" is +along for a vertical wall
      // crossed towards +x, and -along for a horizontal wall crossed towards +y.
      const int along_sign = w.hinge_side * (v ? vs : -vs);
      const double hinge = along_sign > 0 ? d.d1 + 0.5 : d.d0 - 0.5;
      const double dir = along_sign > 0 ? -1.0 : 1.0;
      const double face = d.b_is_hi ? nb : na;
      const double c = std::cos(w.opening_angle);
      const double s = std::sin(w.opening_angle);
      for (double t = 0.0; t <= wc; t += 0.25)
      {
        const int ai = static_cast<int>(std::floor(hinge + dir * t * c));
        const int ni = static_cast<int>(std::floor(face + vs * (0.5 + t * s)));
        const int x = v ? ni : ai;
        const int y = v ? ai : ni;
        if (inGrid(x, y) && cell_[index(x, y)] == CELL_FREE)
        {
          cell_[index(x, y)] = CELL_LEAF;
        }
      }
    }
    world_doors_.push_back(w);
    // Swing / passage zones kept clear of furniture on both sides.
    IRect lo_zone;
    IRect hi_zone;
    doorZones(d, &lo_zone, &hi_zone);
    keepout_[lo.region].push_back(lo_zone);
    keepout_[hi.region].push_back(hi_zone);
    room_doors_[d.room_a].push_back(static_cast<int>(k));
    room_doors_[d.room_b].push_back(static_cast<int>(k));
  }
  // BFS seeds: the middle of a door opening on the region's interior face (never furnished).
  seed_cell_.assign(static_cast<std::size_t>(roomCount()) + 1, -1);
  for (const auto& d : doors_)
  {
    const bool v = d.seg.vertical;
    const int mid = (d.d0 + d.d1) / 2;
    const int na = v ? tiles_[d.seg.lo].in.x1 : tiles_[d.seg.lo].in.y1;
    const int nb = v ? tiles_[d.seg.hi].in.x0 : tiles_[d.seg.hi].in.y0;
    const int lo_region = tiles_[d.seg.lo].region;
    const int hi_region = tiles_[d.seg.hi].region;
    if (seed_cell_[lo_region] < 0)
    {
      seed_cell_[lo_region] = v ? index(na - 1, mid) : index(mid, na - 1);
    }
    if (seed_cell_[hi_region] < 0)
    {
      seed_cell_[hi_region] = v ? index(nb, mid) : index(mid, nb);
    }
  }
}

IRect Builder::regionBounds(int region) const
{
  if (region == REGION_CORRIDOR)
  {
    return IRect{0, 0, width_, height_};
  }
  return roomTile(region).r;
}

int Builder::countRegionFree(int region) const
{
  const IRect b = regionBounds(region);
  int n = 0;
  for (int y = b.y0; y < b.y1; ++y)
  {
    for (int x = b.x0; x < b.x1; ++x)
    {
      const int i = index(x, y);
      n += (region_[i] == region && cell_[i] == CELL_FREE) ? 1 : 0;
    }
  }
  return n;
}

/// Number of free cells of a region reached from its seed (4-connected, inside the region).
int Builder::reachable(int region, std::vector<int>* unreached)
{
  const int seed = seed_cell_[region];
  if (seed < 0 || cell_[seed] != CELL_FREE)
  {
    return -1;
  }
  if (stamp_.size() != cell_.size())
  {
    stamp_.assign(cell_.size(), 0);
  }
  ++stamp_value_;
  queue_.clear();
  queue_.push_back(seed);
  stamp_[seed] = stamp_value_;
  for (std::size_t head = 0; head < queue_.size(); ++head)
  {
    const int i = queue_[head];
    const int x = i % width_;
    const int y = i / width_;
    const int nx[4] = {x - 1, x + 1, x, x};
    const int ny[4] = {y, y, y - 1, y + 1};
    for (int k = 0; k < 4; ++k)
    {
      if (!inGrid(nx[k], ny[k]))
      {
        continue;
      }
      const int j = index(nx[k], ny[k]);
      if (stamp_[j] != stamp_value_ && region_[j] == region && cell_[j] == CELL_FREE)
      {
        stamp_[j] = stamp_value_;
        queue_.push_back(j);
      }
    }
  }
  if (unreached != nullptr)
  {
    unreached->clear();
    const IRect b = regionBounds(region);
    for (int y = b.y0; y < b.y1; ++y)
    {
      for (int x = b.x0; x < b.x1; ++x)
      {
        const int i = index(x, y);
        if (region_[i] == region && cell_[i] == CELL_FREE && stamp_[i] != stamp_value_)
        {
          unreached->push_back(i);
        }
      }
    }
  }
  return static_cast<int>(queue_.size());
}

bool Builder::sealSlivers(std::string* error)
{
  // A half-open leaf can cut off a cell or two next to its hinge: they become part of the leaf, so that every
  // free cell of a region is reachable from its doors before the furniture goes in.
  free_count_.assign(static_cast<std::size_t>(roomCount()) + 1, 0);
  std::vector<int> unreached;
  for (int r = 0; r <= roomCount(); ++r)
  {
    if (reachable(r, &unreached) < 0)
    {
      *error = "region " + std::to_string(r) + " has no door";
      return false;
    }
    if (unreached.size() > 20)
    {
      *error = "region " + std::to_string(r) + " is split into parts (" + std::to_string(unreached.size()) +
               " cells unreachable)";
      return false;
    }
    for (int i : unreached)
    {
      cell_[i] = CELL_LEAF;
    }
    free_count_[r] = countRegionFree(r);
  }
  return true;
}

bool Builder::cellsFree(const IRect& r) const
{
  for (int y = r.y0; y < r.y1; ++y)
  {
    for (int x = r.x0; x < r.x1; ++x)
    {
      if (!inGrid(x, y) || cell_[index(x, y)] != CELL_FREE)
      {
        return false;
      }
    }
  }
  return true;
}

bool Builder::hitsKeepout(const IRect& r, int region) const
{
  for (const auto& k : keepout_[region])
  {
    if (k.overlaps(r))
    {
      return true;
    }
  }
  return false;
}

/// True when the strip of cells just beyond the side of r is all wall (r stands against a real wall).
bool Builder::wallBehind(const IRect& r, Side side) const
{
  IRect strip;
  switch (side)
  {
    case SIDE_BOTTOM:
      strip = {r.x0, r.y0 - 1, r.x1, r.y0};
      break;
    case SIDE_TOP:
      strip = {r.x0, r.y1, r.x1, r.y1 + 1};
      break;
    case SIDE_LEFT:
      strip = {r.x0 - 1, r.y0, r.x0, r.y1};
      break;
    case SIDE_RIGHT:
      strip = {r.x1, r.y0, r.x1 + 1, r.y1};
      break;
  }
  for (int y = strip.y0; y < strip.y1; ++y)
  {
    for (int x = strip.x0; x < strip.x1; ++x)
    {
      if (!inGrid(x, y) || cell_[index(x, y)] != CELL_WALL)
      {
        return false;
      }
    }
  }
  return true;
}

/// Occupies r when it lies in area, on free cells, outside the keep-out zones, and leaves the region connected.
bool Builder::tryOccupy(const IRect& r, int region, const IRect& area)
{
  if (r.empty() || !area.containsRect(r) || !cellsFree(r) || hitsKeepout(r, region))
  {
    return false;
  }
  for (int y = r.y0; y < r.y1; ++y)
  {
    for (int x = r.x0; x < r.x1; ++x)
    {
      cell_[index(x, y)] = CELL_FURNITURE;
    }
  }
  const int placed = r.w() * r.h();
  if (reachable(region, nullptr) == free_count_[region] - placed)
  {
    free_count_[region] -= placed;
    return true;
  }
  for (int y = r.y0; y < r.y1; ++y)
  {
    for (int x = r.x0; x < r.x1; ++x)
    {
      cell_[index(x, y)] = CELL_FREE;
    }
  }
  return false;
}

/// As tryOccupy() for a disc (centre and radius in cells); *box gets its bounding cells.
bool Builder::tryDisc(double cx, double cy, double radius, int region, const IRect& area, IRect* box)
{
  const IRect b{static_cast<int>(std::floor(cx - radius)), static_cast<int>(std::floor(cy - radius)),
                static_cast<int>(std::ceil(cx + radius)), static_cast<int>(std::ceil(cy + radius))};
  if (!area.containsRect(b) || hitsKeepout(b, region))
  {
    return false;
  }
  std::vector<int> disc;
  for (int y = b.y0; y < b.y1; ++y)
  {
    for (int x = b.x0; x < b.x1; ++x)
    {
      const double dx = x + 0.5 - cx;
      const double dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= radius * radius)
      {
        if (cell_[index(x, y)] != CELL_FREE)
        {
          return false;
        }
        disc.push_back(index(x, y));
      }
    }
  }
  if (disc.empty())
  {
    return false;
  }
  for (int i : disc)
  {
    cell_[i] = CELL_FURNITURE;
  }
  const int placed = static_cast<int>(disc.size());
  if (reachable(region, nullptr) == free_count_[region] - placed)
  {
    free_count_[region] -= placed;
    *box = b;
    return true;
  }
  for (int i : disc)
  {
    cell_[i] = CELL_FREE;
  }
  return false;
}

/// A rectangle of length x depth cells against a random side of area; false when it does not fit.
bool Builder::wallSpot(const IRect& area, int length, int depth, IRect* rect, Side* side)
{
  const std::vector<double> weights = {static_cast<double>(area.w()), static_cast<double>(area.w()),
                                       static_cast<double>(area.h()), static_cast<double>(area.h())};
  const Side s = static_cast<Side>(rng_.pick(weights));
  const bool horizontal = s == SIDE_BOTTOM || s == SIDE_TOP;
  const int side_length = horizontal ? area.w() : area.h();
  const int across = horizontal ? area.h() : area.w();
  if (length > side_length || depth > across - cells(0.9) || length <= 0 || depth <= 0)
  {
    return false;
  }
  const int p = rng_.integer(0, side_length - length);
  switch (s)
  {
    case SIDE_BOTTOM:
      *rect = {area.x0 + p, area.y0, area.x0 + p + length, area.y0 + depth};
      break;
    case SIDE_TOP:
      *rect = {area.x0 + p, area.y1 - depth, area.x0 + p + length, area.y1};
      break;
    case SIDE_LEFT:
      *rect = {area.x0, area.y0 + p, area.x0 + depth, area.y0 + p + length};
      break;
    case SIDE_RIGHT:
      *rect = {area.x1 - depth, area.y0 + p, area.x1, area.y0 + p + length};
      break;
  }
  *side = s;
  return true;
}

void Builder::addFurniture(const std::string& kind, const IRect& r, double height, double yaw, int room, bool round,
                           bool legs_only)
{
  WorldFurniture f;
  f.kind = kind;
  f.rect = toMetres(r);
  f.round = round;
  f.legs_only = legs_only;
  f.height = height;
  f.yaw = yaw;
  f.room_id = room;
  furniture_.push_back(f);
}

void Builder::addObject(const std::string& type, double x, double y, double z, double yaw, int room)
{
  WorldObject o;
  o.id = static_cast<int>(objects_.size());
  o.type = type;
  o.x = x;
  o.y = y;
  o.z = z;
  o.yaw = yaw;
  o.room_id = room;
  objects_.push_back(o);
}

void Builder::placeTable(int room)
{
  const IRect in = roomTile(room).in;
  const int m = cells(0.9);
  const int aw = in.w() - 2 * m;
  const int ah = in.h() - 2 * m;
  if (aw < cells(1.0) || ah < cells(0.8))
  {
    return;
  }
  const bool long_x = aw >= ah;
  // A few sizes and positions: the table and 0.3 m around it must stay clear of the door zones; the 0.6 m zone
  // around it (chairs) is then kept clear of wall furniture.
  IRect top;
  IRect zone;
  int len = 0;
  bool found = false;
  for (int trial = 0; trial < 8 && !found; ++trial)
  {
    len = std::min(long_x ? aw : ah, cells(rng_.uniform(1.6, 6.0) * (1.0 - 0.1 * trial)));
    const int wid = std::min(long_x ? ah : aw, cells(rng_.uniform(0.9, 1.5)));
    const int tw = long_x ? len : wid;
    const int th = long_x ? wid : len;
    const int jx = std::max(0, (in.w() - tw) / 2 - m);
    const int jy = std::max(0, (in.h() - th) / 2 - m);
    const int x0 = in.x0 + (in.w() - tw) / 2 + rng_.integer(-jx, jx);
    const int y0 = in.y0 + (in.h() - th) / 2 + rng_.integer(-jy, jy);
    top = IRect{x0, y0, x0 + tw, y0 + th};
    zone = top.expanded(cells(0.6));
    found = in.containsRect(zone) && !hitsKeepout(top.expanded(cells(0.3)), room);
  }
  if (!found)
  {
    return;
  }
  // A table shows in a laser map as four leg blobs.
  const int leg = std::max(1, cells(0.06));
  const IRect legs[4] = {{top.x0 + 1, top.y0 + 1, top.x0 + 1 + leg, top.y0 + 1 + leg},
                         {top.x1 - 1 - leg, top.y0 + 1, top.x1 - 1, top.y0 + 1 + leg},
                         {top.x0 + 1, top.y1 - 1 - leg, top.x0 + 1 + leg, top.y1 - 1},
                         {top.x1 - 1 - leg, top.y1 - 1 - leg, top.x1 - 1, top.y1 - 1}};
  for (const auto& l : legs)
  {
    tryOccupy(l, room, in);
  }
  addFurniture("table", top, 0.75, long_x ? 0.0 : PI / 2.0, room, false, true);
  // Chairs along both long sides, facing the table.
  const int n = std::max(1, len / cells(0.65));
  for (int side = -1; side <= 1; side += 2)
  {
    for (int i = 0; i < n; ++i)
    {
      if (!rng_.chance(c_.chair_probability))
      {
        continue;
      }
      const double r = rng_.uniform(c_.chair_radius) / res_;
      const double off = rng_.uniform(0.0, 0.15) / res_ + r;
      const double along = (long_x ? top.x0 : top.y0) + (i + 0.5) * len / n;
      double cx = along;
      double cy = along;
      double yaw = 0.0;
      if (long_x)
      {
        cy = side < 0 ? top.y0 - off : top.y1 + off;
        yaw = side < 0 ? PI / 2.0 : -PI / 2.0;
      }
      else
      {
        cx = side < 0 ? top.x0 - off : top.x1 + off;
        yaw = side < 0 ? 0.0 : PI;
      }
      IRect box;
      if (tryDisc(cx, cy, r, room, in, &box))
      {
        addFurniture("chair", box, 0.45, yaw, room, true, false);
      }
    }
  }
  keepout_[room].push_back(zone);
}

void Builder::placeChairs(const IRect& piece, Side side, double chairs_per_metre, int room, const IRect& area)
{
  const bool horizontal = side == SIDE_BOTTOM || side == SIDE_TOP;
  const int len = horizontal ? piece.w() : piece.h();
  const int n = std::max(1, static_cast<int>(std::lround(len * res_ * chairs_per_metre)));
  for (int i = 0; i < n; ++i)
  {
    if (!rng_.chance(c_.chair_probability))
    {
      continue;
    }
    const double r = rng_.uniform(c_.chair_radius) / res_;
    const double gap = rng_.uniform(0.05, 0.3) / res_;
    const double along = (horizontal ? piece.x0 : piece.y0) + (i + 0.5) * len / n + rng_.uniform(-0.15, 0.15) / res_;
    double cx = along;
    double cy = along;
    switch (side)
    {
      case SIDE_BOTTOM:
        cy = piece.y1 + gap + r;
        break;
      case SIDE_TOP:
        cy = piece.y0 - gap - r;
        break;
      case SIDE_LEFT:
        cx = piece.x1 + gap + r;
        break;
      case SIDE_RIGHT:
        cx = piece.x0 - gap - r;
        break;
    }
    IRect box;
    if (tryDisc(cx, cy, r, room, area, &box))
    {
      addFurniture("chair", box, 0.45, inwardYaw(side) + PI, room, true, false);
    }
  }
}

/// A see-through desk: the top r must lie on free cells outside the keep-out zones; four leg blobs (and with
/// pedestal_probability a drawer pedestal at one end, against the wall) are occupied, and r becomes keep-out so no
/// other piece goes under the top. False (nothing placed) when r does not fit.
bool Builder::placeLegs(const IRect& r, Side side, int room, const IRect& area)
{
  if (r.empty() || !area.containsRect(r) || !cellsFree(r) || hitsKeepout(r, room) || r.w() < 3 || r.h() < 3)
  {
    return false;
  }
  const int leg = std::max(1, cells(0.05));
  const IRect legs[4] = {{r.x0, r.y0, r.x0 + leg, r.y0 + leg},
                         {r.x1 - leg, r.y0, r.x1, r.y0 + leg},
                         {r.x0, r.y1 - leg, r.x0 + leg, r.y1},
                         {r.x1 - leg, r.y1 - leg, r.x1, r.y1}};
  for (const auto& l : legs)
  {
    tryOccupy(l, room, area);
  }
  if (rng_.chance(c_.pedestal_probability))
  {
    // 0.4 m wide, 80 % of the depth, at a random end, flush with the wall.
    const bool horizontal = side == SIDE_BOTTOM || side == SIDE_TOP;
    const int along = std::min(horizontal ? r.w() : r.h(), cells(0.4));
    const int across = std::max(1, (horizontal ? r.h() : r.w()) * 4 / 5);
    const bool low_end = rng_.chance(0.5);
    IRect p = r;
    if (horizontal)
    {
      p.x0 = low_end ? r.x0 : r.x1 - along;
      p.x1 = p.x0 + along;
      p.y0 = side == SIDE_BOTTOM ? r.y0 : r.y1 - across;
      p.y1 = p.y0 + across;
    }
    else
    {
      p.y0 = low_end ? r.y0 : r.y1 - along;
      p.y1 = p.y0 + along;
      p.x0 = side == SIDE_LEFT ? r.x0 : r.x1 - across;
      p.x1 = p.x0 + across;
    }
    // The pedestal may overlap a leg cell: occupy only what is still free.
    IRect q = p;
    bool ok = true;
    for (int y = q.y0; y < q.y1 && ok; ++y)
    {
      for (int x = q.x0; x < q.x1 && ok; ++x)
      {
        ok = cell_[index(x, y)] == CELL_FREE || cell_[index(x, y)] == CELL_FURNITURE;
      }
    }
    if (ok)
    {
      std::vector<int> placed;
      for (int y = q.y0; y < q.y1; ++y)
      {
        for (int x = q.x0; x < q.x1; ++x)
        {
          if (cell_[index(x, y)] == CELL_FREE)
          {
            cell_[index(x, y)] = CELL_FURNITURE;
            placed.push_back(index(x, y));
          }
        }
      }
      const int n = static_cast<int>(placed.size());
      if (reachable(room, nullptr) == free_count_[room] - n)
      {
        free_count_[room] -= n;
        addFurniture("pedestal", q, 0.6, inwardYaw(side), room, false, false);
      }
      else
      {
        for (int i : placed)
        {
          cell_[i] = CELL_FREE;
        }
      }
    }
  }
  keepout_[room].push_back(r);
  return true;
}

void Builder::placeWallFurniture(int room)
{
  const RoomTypeConfig& type = *room_type_[room];
  std::vector<const FurnitureKind*> kinds;
  std::vector<double> weights;
  for (const auto& f : type.furniture)
  {
    kinds.push_back(furnitureKind(f.first));
    weights.push_back(f.second);
  }
  const IRect in = roomTile(room).in;
  const double target = c_.clutter_density * 2.0 * (in.w() + in.h());
  double lined = 0.0;
  for (int trial = 0; trial < 40 && lined < target; ++trial)
  {
    const int k = rng_.pick(weights);
    if (k < 0 || kinds[k] == nullptr)
    {
      return;
    }
    const FurnitureKind& kind = *kinds[k];
    const int length = std::max(1, cells(rng_.uniform(kind.length)));
    const int depth = std::max(1, cells(rng_.uniform(kind.depth)));
    IRect r;
    Side side = SIDE_BOTTOM;
    const bool has_legs = kind.chairs_per_metre > 0.0;  // desks and benches stand on legs; the rest are solid
    if (!wallSpot(in, length, depth, &r, &side))
    {
      continue;
    }
    if (has_legs && c_.desk_legs_probability > 0.0 && rng_.chance(c_.desk_legs_probability))
    {
      if (!placeLegs(r, side, room, in))
      {
        continue;
      }
      addFurniture(kind.name, r, rng_.uniform(kind.height), inwardYaw(side), room, false, true);
    }
    else
    {
      if (!tryOccupy(r, room, in))
      {
        continue;
      }
      addFurniture(kind.name, r, rng_.uniform(kind.height), inwardYaw(side), room, false, false);
    }
    lined += length;
    if (kind.chairs_per_metre > 0.0)
    {
      placeChairs(r, side, kind.chairs_per_metre, room, in);
    }
  }
}

std::vector<IRect> Builder::areaOf(int region) const
{
  std::vector<IRect> areas;
  if (region != REGION_CORRIDOR)
  {
    areas.push_back(roomTile(region).in);
    return areas;
  }
  for (int k = 0; k < corridor_tiles_; ++k)
  {
    if (!tiles_[k].in.empty())
    {
      areas.push_back(tiles_[k].in);
    }
  }
  return areas;
}

void Builder::placeObjectRule(const ObjectRule& rule, int region)
{
  const std::vector<IRect> areas = areaOf(region);
  if (areas.empty())
  {
    return;
  }
  std::vector<double> area_weights;
  for (const auto& a : areas)
  {
    area_weights.push_back(static_cast<double>(a.w()) * a.h());
  }
  const int length = std::max(1, cells(rule.width));
  const int depth = std::max(1, cells(rule.depth));
  for (int k = 0; k < rule.max_count; ++k)
  {
    if (!rng_.chance(rule.probability))
    {
      continue;
    }
    for (int trial = 0; trial < 20; ++trial)
    {
      const IRect& area = areas[static_cast<std::size_t>(rng_.pick(area_weights))];
      if (rule.placement == ObjectPlacement::WALL || rule.placement == ObjectPlacement::FLOOR_WALL)
      {
        IRect r;
        Side side = SIDE_BOTTOM;
        if (!wallSpot(area, length, depth, &r, &side) || !wallBehind(r, side))
        {
          continue;
        }
        if (rule.placement == ObjectPlacement::FLOOR_WALL)
        {
          if (!tryOccupy(r, region, area))
          {
            continue;
          }
          addFurniture(rule.type, r, 2.0 * rule.z, inwardYaw(side), region, false, false);
        }
        else
        {
          bool clash = !cellsFree(r) || hitsKeepout(r, region);
          for (const auto& o : wall_objects_[region])
          {
            clash = clash || o.overlaps(r);
          }
          if (clash)
          {
            continue;
          }
          wall_objects_[region].push_back(r);
        }
        addObject(rule.type, 0.5 * (r.x0 + r.x1) * res_, 0.5 * (r.y0 + r.y1) * res_, rule.z, inwardYaw(side), region);
        break;
      }
      if (rule.placement == ObjectPlacement::SURFACE)
      {
        std::vector<std::size_t> candidates;
        for (std::size_t f = 0; f < furniture_.size(); ++f)
        {
          const auto& piece = furniture_[f];
          // Without an `on` list any table or wall piece will do (not chairs or floor-standing objects).
          const bool allowed = rule.on.empty() ? piece.kind == "table" || furnitureKind(piece.kind) != nullptr
                                               : std::find(rule.on.begin(), rule.on.end(), piece.kind) != rule.on.end();
          if (piece.room_id == region && region != REGION_CORRIDOR && allowed)
          {
            candidates.push_back(f);
          }
        }
        if (candidates.empty())
        {
          break;
        }
        const WorldFurniture& piece = furniture_[candidates[rng_.integer(0, static_cast<int>(candidates.size()) - 1)]];
        const double half = 0.5 * std::max(rule.width, rule.depth);
        const double mx = std::min(half, 0.5 * piece.rect.width());
        const double my = std::min(half, 0.5 * piece.rect.height());
        const double x = rng_.uniform(piece.rect.x_min + mx, piece.rect.x_max - mx);
        const double y = rng_.uniform(piece.rect.y_min + my, piece.rect.y_max - my);
        bool clash = false;
        for (const auto& o : objects_)
        {
          clash = clash || (o.room_id == region && std::hypot(o.x - x, o.y - y) < half + 0.1);
        }
        if (clash)
        {
          continue;
        }
        addObject(rule.type, x, y, piece.height + rule.z, piece.yaw, region);
        break;
      }
      if (rule.placement == ObjectPlacement::FLOOR)
      {
        const double rad = 0.5 * std::max(rule.width, rule.depth) / res_;
        if (area.w() <= 2.0 * rad + 1.0 || area.h() <= 2.0 * rad + 1.0)
        {
          break;
        }
        const double cx = rng_.uniform(area.x0 + rad, area.x1 - rad);
        const double cy = rng_.uniform(area.y0 + rad, area.y1 - rad);
        bool ok = true;
        for (int y = static_cast<int>(std::floor(cy - rad)); ok && y < static_cast<int>(std::ceil(cy + rad)); ++y)
        {
          for (int x = static_cast<int>(std::floor(cx - rad)); ok && x < static_cast<int>(std::ceil(cx + rad)); ++x)
          {
            ok = inGrid(x, y) && cell_[index(x, y)] == CELL_FREE;
          }
        }
        if (!ok)
        {
          continue;
        }
        addObject(rule.type, cx * res_, cy * res_, rule.z, rng_.uniform(-PI, PI), region);
        break;
      }
      // CEILING: near the middle of the area, facing the first wall object of the room if there is one.
      const double cx = 0.5 * (area.x0 + area.x1) * res_ + rng_.uniform(-0.5, 0.5) * std::min(1.0, area.w() * res_);
      const double cy = 0.5 * (area.y0 + area.y1) * res_ + rng_.uniform(-0.5, 0.5) * std::min(1.0, area.h() * res_);
      double yaw = 0.0;
      if (!wall_objects_[region].empty())
      {
        const IRect& w = wall_objects_[region].front();
        yaw = std::atan2(0.5 * (w.y0 + w.y1) * res_ - cy, 0.5 * (w.x0 + w.x1) * res_ - cx);
      }
      addObject(rule.type, cx, cy, rule.z, yaw, region);
      break;
    }
  }
}

/// Door niches: two piers on the corridor face either side of the door's passage zone, so that the opening sits in
/// a recess as real office doors often do (seen from the corridor: a notch in the wall at every door).
void Builder::placeDoorRecesses()
{
  if (c_.door_recess_probability <= 0.0)
  {
    return;  // draws nothing, so buildings without recesses keep their random stream
  }
  for (const auto& d : doors_)
  {
    const Tile& lo = tiles_[d.seg.lo];
    const Tile& hi = tiles_[d.seg.hi];
    const bool lo_corridor = lo.region == REGION_CORRIDOR;
    if ((lo_corridor == (hi.region == REGION_CORRIDOR)) || !rng_.chance(c_.door_recess_probability))
    {
      continue;
    }
    const bool v = d.seg.vertical;
    const Tile& corridor = lo_corridor ? lo : hi;
    const int face = lo_corridor ? (v ? lo.in.x1 : lo.in.y1) : (v ? hi.in.x0 : hi.in.y0);
    const int depth = std::max(1, cells(rng_.uniform(c_.door_recess_depth)));
    const int n0 = lo_corridor ? face - depth : face;
    const int n1 = lo_corridor ? face : face + depth;
    const int margin = cells(0.3);  // as doorZones(): the passage in front of the opening stays clear
    for (int side = 0; side < 2; ++side)
    {
      const int w = std::max(1, cells(rng_.uniform(c_.door_recess_width)));
      const int a0 = side == 0 ? d.d0 - margin - w : d.d1 + margin;
      const int a1 = a0 + w;
      const IRect r = v ? IRect{n0, a0, n1, a1} : IRect{a0, n0, a1, n1};
      const Side wall_side = v ? (lo_corridor ? SIDE_RIGHT : SIDE_LEFT) : (lo_corridor ? SIDE_TOP : SIDE_BOTTOM);
      if (wallBehind(r, wall_side) && tryOccupy(r, REGION_CORRIDOR, corridor.in))
      {
        addFurniture("pier", r, 2.6, inwardYaw(wall_side), REGION_CORRIDOR, false, false);
      }
    }
  }
}

/// Columns and wall piers along the corridor walls, corridor_pier_density per metre of wall face.
void Builder::placeCorridorPiers()
{
  if (c_.corridor_pier_density <= 0.0)
  {
    return;
  }
  for (const IRect& area : areaOf(REGION_CORRIDOR))
  {
    const double perimeter = 2.0 * (area.w() + area.h()) * res_;
    const int count = static_cast<int>(std::lround(c_.corridor_pier_density * perimeter));
    for (int k = 0; k < count; ++k)
    {
      const int length = std::max(1, cells(rng_.uniform(c_.corridor_pier_width)));
      const int depth = std::max(1, cells(rng_.uniform(c_.corridor_pier_depth)));
      IRect r;
      Side side = SIDE_BOTTOM;
      // Only against a real wall (a side of one corridor rectangle can open into another one).
      if (wallSpot(area, length, depth, &r, &side) && wallBehind(r, side) && tryOccupy(r, REGION_CORRIDOR, area))
      {
        addFurniture("pier", r, 2.6, inwardYaw(side), REGION_CORRIDOR, false, false);
      }
    }
  }
}

/// True when occupying free cell (x, y) cannot disconnect the free cells around it: its free 8-neighbours form one
/// 4-connected group within the 3 x 3 window (a "simple point"), so global connectivity is preserved too.
bool Builder::bumpKeepsRegionConnected(int x, int y) const
{
  bool free[3][3] = {};
  int n_free = 0;
  for (int dy = -1; dy <= 1; ++dy)
  {
    for (int dx = -1; dx <= 1; ++dx)
    {
      const bool f = (dx != 0 || dy != 0) && inGrid(x + dx, y + dy) && cell_[index(x + dx, y + dy)] == CELL_FREE;
      free[dy + 1][dx + 1] = f;
      n_free += f ? 1 : 0;
    }
  }
  if (n_free == 0)
  {
    return false;
  }
  bool seen[3][3] = {};
  int stack[9][2];
  int top = 0;
  int reached = 0;
  for (int i = 0; i < 9 && top == 0 && reached == 0; ++i)
  {
    if (free[i / 3][i % 3])
    {
      stack[top][0] = i / 3;
      stack[top][1] = i % 3;
      ++top;
      seen[i / 3][i % 3] = true;
    }
  }
  while (top > 0)
  {
    --top;
    const int r = stack[top][0];
    const int c = stack[top][1];
    ++reached;
    const int nr[4] = {r - 1, r + 1, r, r};
    const int nc[4] = {c, c, c - 1, c + 1};
    for (int k = 0; k < 4; ++k)
    {
      if (nr[k] >= 0 && nr[k] < 3 && nc[k] >= 0 && nc[k] < 3 && free[nr[k]][nc[k]] && !seen[nr[k]][nc[k]])
      {
        seen[nr[k]][nc[k]] = true;
        stack[top][0] = nr[k];
        stack[top][1] = nc[k];
        ++top;
      }
    }
  }
  return reached == n_free;
}

/// Small bumps on the free wall faces of rooms and corridor (skirting, radiators, door frames, sockets, plaster):
/// about wall_roughness of the face length is covered. Runs after the furniture; each cell only goes when it keeps
/// its neighbourhood connected and lies outside the door zones, so reachability is unchanged.
void Builder::roughenWalls()
{
  if (c_.wall_roughness <= 0.0)
  {
    return;
  }
  const double mean_length = 0.5 * (c_.wall_bump_length.min + c_.wall_bump_length.max) / res_;
  const double start_p = std::min(1.0, c_.wall_roughness / std::max(1.0, mean_length));
  for (int region = 0; region <= roomCount(); ++region)
  {
    for (const IRect& area : areaOf(region))
    {
      for (int s = 0; s < 4; ++s)
      {
        const Side side = static_cast<Side>(s);
        const bool horizontal = side == SIDE_BOTTOM || side == SIDE_TOP;
        const int n = horizontal ? area.w() : area.h();
        for (int p = 0; p < n; ++p)
        {
          if (!rng_.chance(start_p))
          {
            continue;
          }
          const int length = std::max(1, cells(rng_.uniform(c_.wall_bump_length)));
          const int depth = std::max(1, cells(rng_.uniform(c_.wall_bump_depth)));
          for (int a = p; a < std::min(n, p + length); ++a)
          {
            for (int t = 0; t < depth; ++t)
            {
              int x = 0;
              int y = 0;
              switch (side)
              {
                case SIDE_BOTTOM:
                  x = area.x0 + a;
                  y = area.y0 + t;
                  break;
                case SIDE_TOP:
                  x = area.x0 + a;
                  y = area.y1 - 1 - t;
                  break;
                case SIDE_LEFT:
                  x = area.x0 + t;
                  y = area.y0 + a;
                  break;
                case SIDE_RIGHT:
                  x = area.x1 - 1 - t;
                  y = area.y0 + a;
                  break;
              }
              // The cell behind (towards the wall) must already be solid: bumps grow out of the wall face.
              const int bx = side == SIDE_LEFT ? x - 1 : (side == SIDE_RIGHT ? x + 1 : x);
              const int by = side == SIDE_BOTTOM ? y - 1 : (side == SIDE_TOP ? y + 1 : y);
              if (!inGrid(bx, by) || !inGrid(x, y))
              {
                break;
              }
              const uint8_t behind = cell_[index(bx, by)];
              const IRect cell{x, y, x + 1, y + 1};
              if (cell_[index(x, y)] != CELL_FREE || region_[index(x, y)] != region ||
                  !(behind == CELL_WALL || (t > 0 && behind == CELL_FURNITURE)) || hitsKeepout(cell, region) ||
                  index(x, y) == seed_cell_[region] || !bumpKeepsRegionConnected(x, y))
              {
                break;
              }
              cell_[index(x, y)] = CELL_FURNITURE;
              --free_count_[region];
            }
          }
        }
      }
    }
  }
}

void Builder::furnish()
{
  const int n = roomCount();
  wall_objects_.assign(static_cast<std::size_t>(n) + 1, {});
  auto rules = [&](const std::vector<ObjectRule>& list, bool floor_wall, int region)
  {
    for (const auto& rule : list)
    {
      const bool fw = rule.placement == ObjectPlacement::FLOOR_WALL;
      if (fw == floor_wall && !(region == REGION_CORRIDOR && rule.placement == ObjectPlacement::SURFACE))
      {
        placeObjectRule(rule, region);
      }
    }
  };
  placeDoorRecesses();
  placeCorridorPiers();
  for (int room = 1; room <= n; ++room)
  {
    const RoomTypeConfig& type = *room_type_[room];
    if (rng_.chance(type.centre_table_probability))
    {
      placeTable(room);
    }
    // Floor-standing objects first (a toilet room needs its toilets more than a cabinet), then furniture.
    rules(type.objects, true, room);
    rules(c_.common_objects, true, room);
    placeWallFurniture(room);
    rules(type.objects, false, room);
    rules(c_.common_objects, false, room);
  }
  rules(c_.corridor_objects, true, REGION_CORRIDOR);
  rules(c_.common_objects, true, REGION_CORRIDOR);
  rules(c_.corridor_objects, false, REGION_CORRIDOR);
  rules(c_.common_objects, false, REGION_CORRIDOR);
  roughenWalls();
}

void Builder::fillWorld(World* world) const
{
  const int m = cells(c_.margin);
  const int cols = width_ + 2 * m;
  const int rows = height_ + 2 * m;
  world->occupancy =
      cv::Mat(rows, cols, CV_8UC1, cv::Scalar(c_.outside_unknown ? OCCUPANCY_UNKNOWN : OCCUPANCY_OCCUPIED));
  world->labels = cv::Mat::zeros(rows, cols, CV_8UC1);
  world->resolution = res_;
  world->origin_x = -m * res_;
  world->origin_y = -m * res_;
  std::vector<int> class_of(static_cast<std::size_t>(roomCount()) + 1, CLASS_CORRIDOR);
  for (int r = 1; r <= roomCount(); ++r)
  {
    class_of[r] = placeClassId(room_type_[r]->name);
  }
  // Doorway labels: the wall gap widened by doorway_label_depth beyond both wall faces.
  std::vector<uint8_t> doorway(cell_.size(), 0);
  const int dep = cells(c_.doorway_label_depth);
  for (const auto& d : doors_)
  {
    const bool v = d.seg.vertical;
    const int na = (v ? tiles_[d.seg.lo].in.x1 : tiles_[d.seg.lo].in.y1) - dep;
    const int nb = (v ? tiles_[d.seg.hi].in.x0 : tiles_[d.seg.hi].in.y0) + dep;
    for (int a = d.d0; a < d.d1; ++a)
    {
      for (int nn = na; nn < nb; ++nn)
      {
        const int x = v ? nn : a;
        const int y = v ? a : nn;
        if (inGrid(x, y))
        {
          doorway[index(x, y)] = 1;
        }
      }
    }
  }
  for (int gy = 0; gy < height_; ++gy)
  {
    uint8_t* occ = world->occupancy.ptr<uint8_t>(rows - 1 - (gy + m));
    uint8_t* lab = world->labels.ptr<uint8_t>(rows - 1 - (gy + m));
    for (int gx = 0; gx < width_; ++gx)
    {
      const int i = index(gx, gy);
      const uint8_t c = cell_[i];
      if (c == CELL_OUTSIDE)
      {
        continue;
      }
      if (c == CELL_FREE)
      {
        occ[gx + m] = OCCUPANCY_FREE;
        lab[gx + m] = static_cast<uint8_t>(doorway[i] != 0 ? CLASS_DOORWAY : class_of[region_[i]]);
      }
      else
      {
        occ[gx + m] = OCCUPANCY_OCCUPIED;
      }
    }
  }
  std::vector<int> histogram(256, 0);
  for (int r = 0; r < rows; ++r)
  {
    const uint8_t* lab = world->labels.ptr<uint8_t>(r);
    for (int c = 0; c < cols; ++c)
    {
      ++histogram[lab[c]];
    }
  }
  world->classes.clear();
  for (const auto& entry : placeClasses())
  {
    if (histogram[entry.first] > 0)
    {
      world->classes[entry.first] = entry.second;
    }
  }
  world->rooms.clear();
  WorldRoom corridor;
  corridor.id = 0;
  corridor.class_id = CLASS_CORRIDOR;
  corridor.type = "corridor";
  IRect box{width_, height_, 0, 0};
  for (int k = 0; k < corridor_tiles_; ++k)
  {
    const IRect& r = tiles_[k].r;
    box = IRect{std::min(box.x0, r.x0), std::min(box.y0, r.y0), std::max(box.x1, r.x1), std::max(box.y1, r.y1)};
    if (!tiles_[k].in.empty())
    {
      corridor.interior.push_back(toMetres(tiles_[k].in));
    }
  }
  corridor.outline = toMetres(box);
  corridor.door_ids = room_doors_[0];
  world->rooms.push_back(corridor);
  for (int r = 1; r <= roomCount(); ++r)
  {
    WorldRoom room;
    room.id = r;
    room.class_id = class_of[r];
    room.type = room_type_[r]->name;
    room.outline = toMetres(roomTile(r).r);
    room.interior.push_back(toMetres(roomTile(r).in));
    room.door_ids = room_doors_[r];
    world->rooms.push_back(room);
  }
  world->doors = world_doors_;
  world->objects = objects_;
  world->furniture = furniture_;
  world->wall_thickness = wall_ * res_;
}

bool Builder::run(World* world, std::string* error)
{
  switch (c_.layout)
  {
    case WorldLayout::STRAIGHT:
      layoutStraight();
      break;
    case WorldLayout::L_SHAPE:
      layoutLShape();
      break;
    case WorldLayout::T_JUNCTION:
      layoutTJunction();
      break;
    case WorldLayout::LOOP:
      layoutLoop();
      break;
    case WorldLayout::RING:
      layoutRing();
      break;
  }
  for (const auto& r : corridors_)
  {
    Tile t;
    t.r = r;
    t.region = REGION_CORRIDOR;
    tiles_.push_back(t);
  }
  corridor_tiles_ = static_cast<int>(tiles_.size());
  for (const auto& b : blocks_)
  {
    splitBlock(b);
  }
  rasterRegions();
  computeWalls();
  const int min_side = cells(1.0);
  for (const auto& t : tiles_)
  {
    if (t.in.w() < min_side || t.in.h() < min_side)
    {
      *error = "a room or corridor narrower than 1 m";
      return false;
    }
  }
  assignRoomTypes();
  if (!connectRooms(error))
  {
    return false;
  }
  rasterDoors();
  if (!sealSlivers(error))
  {
    return false;
  }
  furnish();
  // Every free cell must be reachable from the corridor when closed leaves are passable.
  std::vector<uint8_t> seen(cell_.size(), 0);
  std::vector<int> queue{seed_cell_[REGION_CORRIDOR]};
  seen[queue[0]] = 1;
  for (std::size_t head = 0; head < queue.size(); ++head)
  {
    const int i = queue[head];
    const int x = i % width_;
    const int y = i / width_;
    const int nx[4] = {x - 1, x + 1, x, x};
    const int ny[4] = {y, y, y - 1, y + 1};
    for (int k = 0; k < 4; ++k)
    {
      if (inGrid(nx[k], ny[k]))
      {
        const int j = index(nx[k], ny[k]);
        if (seen[j] == 0 && (cell_[j] == CELL_FREE || cell_[j] == CELL_LEAF_CLOSED))
        {
          seen[j] = 1;
          queue.push_back(j);
        }
      }
    }
  }
  for (std::size_t i = 0; i < cell_.size(); ++i)
  {
    if (cell_[i] == CELL_FREE && seen[i] == 0)
    {
      *error = "free cells not reachable from the corridor (region " + std::to_string(region_[i]) + ")";
      return false;
    }
  }
  fillWorld(world);
  return true;
}

}  // namespace

bool generateWorld(const WorldConfig& config, uint64_t seed, World* world, std::string* error)
{
  std::string local;
  std::string* err = error != nullptr ? error : &local;
  std::string why;
  if (!validateWorldConfig(config, &why))
  {
    *err = "invalid world config: " + why;
    return false;
  }
  Rng rng(seed);
  for (int attempt = 0; attempt < MAX_ATTEMPTS; ++attempt)
  {
    Builder builder(config, &rng);
    World w;
    if (builder.run(&w, &why))
    {
      w.seed = seed;
      w.style = config.style;
      w.layout = config.layout;
      *world = std::move(w);
      return true;
    }
  }
  *err = "could not lay out a building in " + std::to_string(MAX_ATTEMPTS) + " attempts (last problem: " + why + ")";
  return false;
}

World generateWorld(const WorldConfig& config, uint64_t seed)
{
  World world;
  std::string error;
  if (!generateWorld(config, seed, &world, &error))
  {
    throw std::invalid_argument(error);
  }
  return world;
}

const char* const FURNITURE_OBJECT_KINDS[4] = {"bench", "counter", "desk", "table"};

bool addFurnitureObjects(const std::vector<std::string>& kinds, World* world, std::size_t* added, std::string* error)
{
  std::set<std::string> wanted;
  for (const auto& k : kinds)
  {
    const bool known = std::any_of(std::begin(FURNITURE_OBJECT_KINDS), std::end(FURNITURE_OBJECT_KINDS),
                                   [&k](const char* name) { return k == name; });
    if (!known)
    {
      *error = "furniture objects: unknown kind '" + k + "' (bench, counter, desk, table)";
      return false;
    }
    if (!wanted.insert(k).second)
    {
      *error = "furniture objects: kind '" + k + "' given twice";
      return false;
    }
  }
  std::size_t n = 0;
  for (const WorldFurniture& f : world->furniture)
  {
    if (wanted.count(f.kind) == 0)
    {
      continue;
    }
    WorldObject o;
    o.id = static_cast<int>(world->objects.size());
    o.type = f.kind;
    o.x = 0.5 * (f.rect.x_min + f.rect.x_max);
    o.y = 0.5 * (f.rect.y_min + f.rect.y_max);
    o.z = f.height;
    o.yaw = f.yaw;
    o.room_id = f.room_id;
    world->objects.push_back(o);
    ++n;
  }
  if (added != nullptr)
  {
    *added = n;
  }
  return true;
}

}  // namespace semantic_places
