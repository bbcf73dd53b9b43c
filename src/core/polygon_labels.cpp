#include "semantic_places/core/polygon_labels.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "semantic_places/core/atomic_file.h"

namespace semantic_places
{
namespace
{
namespace fs = std::filesystem;
using Point = std::array<double, 2>;

std::string polygonPrefix(const std::string& source, std::size_t i, const std::string& name)
{
  return source + ": polygon " + std::to_string(i) + (name.empty() ? "" : " ('" + name + "')") + ": ";
}

/// Sign of the cross product (b - a) x (c - a): 1 left turn, -1 right turn, 0 collinear (relative tolerance).
int orientation(const Point& a, const Point& b, const Point& c)
{
  const double v = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  const double scale =
      std::max({std::abs(b[0] - a[0]), std::abs(b[1] - a[1]), std::abs(c[0] - a[0]), std::abs(c[1] - a[1]), 1e-300});
  if (std::abs(v) <= 1e-12 * scale * scale)
  {
    return 0;
  }
  return v > 0.0 ? 1 : -1;
}

/// c lies on segment ab, given that the three are collinear.
bool onSegment(const Point& a, const Point& b, const Point& c)
{
  return std::min(a[0], b[0]) <= c[0] && c[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= c[1] &&
         c[1] <= std::max(a[1], b[1]);
}

/// Closed segments ab and cd share at least one point.
bool segmentsIntersect(const Point& a, const Point& b, const Point& c, const Point& d)
{
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d), o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4 && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0)
  {
    return true;
  }
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) || (o3 == 0 && onSegment(c, d, a)) ||
         (o4 == 0 && onSegment(c, d, b));
}

double signedArea(const std::vector<Point>& v)
{
  double a = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i)
  {
    const Point& p = v[i];
    const Point& q = v[(i + 1) % v.size()];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * a;
}

bool readDouble(const YAML::Node& node, double* value)
{
  if (!node.IsScalar())
  {
    return false;
  }
  const std::string s = node.Scalar();
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == s.c_str() || *end != '\0' || !std::isfinite(v))
  {
    return false;
  }
  *value = v;
  return true;
}
}  // namespace

bool pointInPolygon(const std::vector<Point>& vertices, double x, double y)
{
  // Crossing number: a horizontal ray to +x; an edge counts when it straddles y with the half-open rule
  // (a.y > y) != (b.y > y), and when its crossing lies strictly right of the point.
  bool inside = false;
  const std::size_t n = vertices.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++)
  {
    const Point& a = vertices[j];
    const Point& b = vertices[i];
    if ((a[1] > y) != (b[1] > y))
    {
      const double xi = a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
      if (x < xi)
      {
        inside = !inside;
      }
    }
  }
  return inside;
}

bool polygonSelfIntersects(const std::vector<Point>& v)
{
  const std::size_t n = v.size();
  for (std::size_t i = 0; i < n; ++i)
  {
    const Point& a = v[i];
    const Point& b = v[(i + 1) % n];
    for (std::size_t j = i + 1; j < n; ++j)
    {
      const Point& c = v[j];
      const Point& d = v[(j + 1) % n];
      const bool adjacent_next = j == i + 1;            // b == c
      const bool adjacent_prev = i == 0 && j == n - 1;  // d == a
      if (adjacent_next || adjacent_prev)
      {
        // Adjacent edges share one vertex; they are bad only when they fold back onto each other.
        const Point& shared = adjacent_next ? b : a;
        const Point& p = adjacent_next ? a : b;  // other end of edge i
        const Point& q = adjacent_next ? d : c;  // other end of edge j
        if (orientation(p, shared, q) == 0 &&
            (p[0] - shared[0]) * (q[0] - shared[0]) + (p[1] - shared[1]) * (q[1] - shared[1]) > 0.0)
        {
          return true;
        }
        continue;
      }
      if (segmentsIntersect(a, b, c, d))
      {
        return true;
      }
    }
  }
  return false;
}

bool parsePolygonLabels(const std::string& text, const std::string& source, PolygonLabels* labels, std::string* error)
{
  YAML::Node doc;
  try
  {
    doc = YAML::Load(text);
  }
  catch (const YAML::ParserException& e)
  {
    *error = source + ": bad YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg;
    return false;
  }
  if (!doc.IsMap())
  {
    *error = source + ": not a YAML map with 'classes' and 'polygons'";
    return false;
  }
  PolygonLabels out;
  if (doc["frame"])
  {
    if (!doc["frame"].IsScalar() || doc["frame"].Scalar() != "map")
    {
      *error = source + ": frame: only 'map' (the frame of the map YAML, REP 103) is supported";
      return false;
    }
  }
  if (doc["overlap"])
  {
    const std::string o = doc["overlap"].IsScalar() ? doc["overlap"].Scalar() : "";
    if (o == "later_wins")
    {
      out.overlap = PolygonOverlap::LATER_WINS;
    }
    else if (o == "error")
    {
      out.overlap = PolygonOverlap::ERROR;
    }
    else
    {
      *error = source + ": overlap: '" + o + "' is neither 'later_wins' nor 'error'";
      return false;
    }
  }
  const YAML::Node classes = doc["classes"];
  if (!classes || !classes.IsMap() || classes.size() == 0)
  {
    *error = source + ": 'classes' must be a non-empty map {id: name} (ids 1..255)";
    return false;
  }
  std::set<std::string> names;
  for (const auto& kv : classes)
  {
    double id_value = 0.0;
    const bool id_ok =
        readDouble(kv.first, &id_value) && id_value == std::floor(id_value) && id_value >= 1.0 && id_value <= 255.0;
    if (!id_ok)
    {
      *error = source + ": classes: id '" + (kv.first.IsScalar() ? kv.first.Scalar() : "?") + "' is not in 1..255";
      return false;
    }
    const std::string name = kv.second.IsScalar() ? kv.second.Scalar() : "";
    if (name.empty() || !names.insert(name).second)
    {
      *error = source + ": classes: id " + kv.first.Scalar() + ": empty or repeated class name '" + name + "'";
      return false;
    }
    out.classes[static_cast<int>(id_value)] = name;
  }
  const YAML::Node polygons = doc["polygons"];
  if (!polygons || !polygons.IsSequence() || polygons.size() == 0)
  {
    *error = source + ": 'polygons' must be a non-empty list";
    return false;
  }
  for (std::size_t i = 0; i < polygons.size(); ++i)
  {
    const YAML::Node p = polygons[i];
    LabelPolygon poly;
    if (p.IsMap() && p["name"] && p["name"].IsScalar())
    {
      poly.name = p["name"].Scalar();
    }
    const std::string prefix = polygonPrefix(source, i, poly.name);
    if (!p.IsMap())
    {
      *error = prefix + "not a map with 'class' and 'vertices'";
      return false;
    }
    if (!p["class"] || !p["class"].IsScalar())
    {
      *error = prefix + "missing 'class'";
      return false;
    }
    poly.class_name = p["class"].Scalar();
    if (names.count(poly.class_name) == 0)
    {
      *error = prefix + "unknown class '" + poly.class_name + "' (not listed under classes)";
      return false;
    }
    const YAML::Node vs = p["vertices"];
    if (!vs || !vs.IsSequence())
    {
      *error = prefix + "missing 'vertices' (a list of [x, y] in metres)";
      return false;
    }
    for (std::size_t k = 0; k < vs.size(); ++k)
    {
      Point pt{};
      if (!vs[k].IsSequence() || vs[k].size() != 2 || !readDouble(vs[k][0], &pt[0]) || !readDouble(vs[k][1], &pt[1]))
      {
        *error = prefix + "vertex " + std::to_string(k) + " is not [x, y] with two finite numbers";
        return false;
      }
      poly.vertices.push_back(pt);
    }
    if (poly.vertices.size() >= 2 && poly.vertices.front() == poly.vertices.back())
    {
      poly.vertices.pop_back();  // an explicitly closed ring
    }
    if (poly.vertices.size() < 3)
    {
      *error = prefix + "needs at least 3 distinct vertices";
      return false;
    }
    for (std::size_t k = 0; k < poly.vertices.size(); ++k)
    {
      if (poly.vertices[k] == poly.vertices[(k + 1) % poly.vertices.size()])
      {
        *error = prefix + "vertex " + std::to_string(k) + " repeats the next one";
        return false;
      }
    }
    if (std::abs(signedArea(poly.vertices)) < 1e-12)
    {
      *error = prefix + "has zero area";
      return false;
    }
    if (polygonSelfIntersects(poly.vertices))
    {
      *error = prefix + "is self-intersecting";
      return false;
    }
    out.polygons.push_back(poly);
  }
  *labels = out;
  return true;
}

bool loadPolygonLabels(const std::string& path, PolygonLabels* labels, std::string* error)
{
  std::ifstream in(path);
  if (!in)
  {
    *error = path + ": polygons file not found or not readable";
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parsePolygonLabels(text.str(), path, labels, error);
}

bool rasterisePolygonLabels(const LabelledMap& map, const PolygonLabels& labels, const std::string& source,
                            LabelledMap* out, std::string* error)
{
  if (map.empty())
  {
    *error = source + ": the map is empty";
    return false;
  }
  std::map<std::string, int> id_of;
  for (const auto& kv : labels.classes)
  {
    id_of[kv.second] = kv.first;
  }
  const int w = map.width(), h = map.height();
  cv::Mat ids(h, w, CV_8UC1, cv::Scalar(0));
  cv::Mat owner(h, w, CV_32SC1, cv::Scalar(-1));
  for (std::size_t i = 0; i < labels.polygons.size(); ++i)
  {
    const LabelPolygon& poly = labels.polygons[i];
    const std::string prefix = polygonPrefix(source, i, poly.name);
    const auto it = id_of.find(poly.class_name);
    if (it == id_of.end())
    {
      *error = prefix + "unknown class '" + poly.class_name + "'";
      return false;
    }
    double gx0 = 1e300, gx1 = -1e300, gy0 = 1e300, gy1 = -1e300;
    for (std::size_t k = 0; k < poly.vertices.size(); ++k)
    {
      double gx = 0.0, gy = 0.0;
      map.worldToGrid(poly.vertices[k][0], poly.vertices[k][1], &gx, &gy);
      const double tol = 1e-9;
      if (gx < -tol || gy < -tol || gx > w + tol || gy > h + tol)
      {
        std::ostringstream msg;
        msg << prefix << "vertex " << k << " (" << poly.vertices[k][0] << ", " << poly.vertices[k][1]
            << ") m lies outside the map";
        *error = msg.str();
        return false;
      }
      gx0 = std::min(gx0, gx), gx1 = std::max(gx1, gx), gy0 = std::min(gy0, gy), gy1 = std::max(gy1, gy);
    }
    // Cell centres sit at half-integer grid coordinates; the bounding box of the vertices bounds the candidates.
    const int c0 = std::max(0, static_cast<int>(std::floor(gx0)) - 1);
    const int c1 = std::min(w - 1, static_cast<int>(std::ceil(gx1)) + 1);
    const int b0 = std::max(0, static_cast<int>(std::floor(gy0)) - 1);  // grid rows counted from the bottom
    const int b1 = std::min(h - 1, static_cast<int>(std::ceil(gy1)) + 1);
    std::size_t cells = 0;
    for (int b = b0; b <= b1; ++b)
    {
      const int row = h - 1 - b;
      for (int col = c0; col <= c1; ++col)
      {
        double x = 0.0, y = 0.0;
        map.cellToWorld(col, row, &x, &y);
        if (!pointInPolygon(poly.vertices, x, y))
        {
          continue;
        }
        int& o = owner.at<int>(row, col);
        if (o >= 0 && labels.overlap == PolygonOverlap::ERROR)
        {
          std::ostringstream msg;
          msg << prefix << "overlaps polygon " << o
              << (labels.polygons[static_cast<std::size_t>(o)].name.empty()
                      ? ""
                      : " ('" + labels.polygons[static_cast<std::size_t>(o)].name + "')")
              << " at (" << x << ", " << y << ") m (overlap: error)";
          *error = msg.str();
          return false;
        }
        o = static_cast<int>(i);
        ids.at<uchar>(row, col) = static_cast<uchar>(it->second);
        ++cells;
      }
    }
    if (cells == 0)
    {
      *error = prefix + "covers no cell centre of the map";
      return false;
    }
  }
  LabelledMap result;
  if (!LabelledMap::create(map.states(), ids, map.resolution(), map.originX(), map.originY(), map.originYaw(),
                           labels.classes, &result, error))
  {
    *error = source + ": " + *error;
    return false;
  }
  result.setSource(map.source().empty() ? "labelled from polygons " + source
                                        : map.source() + "; labelled from polygons " + source);
  result.setLicense(map.license());
  *out = result;
  return true;
}

bool saveLabelledMapAs(const LabelledMap& map, const std::string& yaml_path, std::string* error)
{
  const fs::path target(yaml_path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string stem = target.stem().string();
  if (stem.empty())
  {
    *error = yaml_path + ": not a file name";
    return false;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  // LabelledMap::save writes fixed names into a folder: save into a private folder next to the target, then move
  // the images into place (rename is atomic) and write the YAML with the new names last.
  std::string tmp_pattern = (dir / ("." + stem + ".tmpXXXXXX")).string();
  if (mkdtemp(tmp_pattern.data()) == nullptr)
  {
    *error = dir.string() + ": cannot create a temporary folder";
    return false;
  }
  const fs::path tmp(tmp_pattern);
  const auto cleanup = [&]() { fs::remove_all(tmp, ec); };
  if (!map.save(tmp.string(), error))
  {
    cleanup();
    return false;
  }
  YAML::Node doc;
  try
  {
    doc = YAML::LoadFile((tmp / "map.yaml").string());
  }
  catch (const YAML::Exception& e)
  {
    *error = yaml_path + ": " + e.what();
    cleanup();
    return false;
  }
  const std::string map_png = stem + ".png", labels_png = stem + "_labels.png";
  doc["image"] = map_png;
  doc["labels"]["image"] = labels_png;
  fs::rename(tmp / "map.png", dir / map_png, ec);
  if (!ec)
  {
    fs::rename(tmp / "labels.png", dir / labels_png, ec);
  }
  if (ec)
  {
    *error = (dir / map_png).string() + ": cannot move into place (" + ec.message() + ")";
    cleanup();
    return false;
  }
  cleanup();
  YAML::Emitter emitter;
  emitter << doc;
  return writeFileAtomic(yaml_path, std::string(emitter.c_str()) + "\n", error);
}

}  // namespace semantic_places
