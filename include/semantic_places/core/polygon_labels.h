/**
 * @file polygon_labels.h
 * @brief Named polygons (class + vertices in map metres) as an alternative to a painted label image.
 *
 * File format (YAML, documented in README "Training on your building"):
 * @code
 * frame: map                        # optional; the REP 103 map frame of the map YAML (only "map" is accepted)
 * overlap: later_wins               # optional: later_wins (default) or error
 * classes: {1: corridor, 2: room}   # id -> class name, as the labels section of a labelled map
 * polygons:
 *   - name: hall                    # optional, used in messages
 *     class: corridor               # one of the names under classes
 *     vertices: [[0.5, 0.5], [10.0, 0.5], [10.0, 2.0], [0.5, 2.0]]   # x, y in metres, map frame, >= 3
 * @endcode
 *
 * Rasterisation: a cell gets a polygon's class when the cell's centre (LabelledMap::cellToWorld) lies inside the
 * polygon by the crossing-number rule with half-open edges (a centre exactly on a left or bottom edge is inside, on
 * a right or top edge outside), so two polygons that share an edge never both claim a cell. Overlaps: with
 * later_wins a later polygon overwrites the cells of an earlier one; with error any cell claimed by two polygons is
 * an error naming both. Cells outside every polygon are unlabelled (id 0); the map's own labels are replaced.
 */
#ifndef SEMANTIC_PLACES_CORE_POLYGON_LABELS_H
#define SEMANTIC_PLACES_CORE_POLYGON_LABELS_H

#include <array>
#include <map>
#include <string>
#include <vector>

#include "semantic_places/core/labelled_map.h"

namespace semantic_places
{
/// One named, classed polygon in map metres (REP 103 map frame, x forward / y left, counter- or clockwise).
struct LabelPolygon
{
  std::string name;                             ///< free text for messages (may be empty)
  std::string class_name;                       ///< one of PolygonLabels::classes
  std::vector<std::array<double, 2>> vertices;  ///< (x, y) in metres, >= 3, not closed (last != first needed)
};

/// What to do where two polygons claim the same cell.
enum class PolygonOverlap
{
  LATER_WINS,  ///< the later polygon in the file labels the cell
  ERROR        ///< a cell claimed by two polygons is an error
};

/// A polygons file.
struct PolygonLabels
{
  std::map<int, std::string> classes;  ///< id (1..255) -> name
  std::vector<LabelPolygon> polygons;
  PolygonOverlap overlap = PolygonOverlap::LATER_WINS;
};

/**
 * @brief Parses a polygons YAML document (see the file comment).
 * @param text the YAML text
 * @param source the file name used in messages
 * @return false with "<source>: polygon <i> ('<name>'): <problem>" (i from 0 in file order) or "<source>: <problem>"
 *         in *error for malformed YAML, missing keys, non-numeric or non-finite vertices, fewer than 3 vertices,
 *         an unknown class, a self-intersecting or zero-area polygon.
 */
bool parsePolygonLabels(const std::string& text, const std::string& source, PolygonLabels* labels, std::string* error);

/// Reads and parses a polygons YAML file (parsePolygonLabels with the path as source; "not found" when missing).
bool loadPolygonLabels(const std::string& path, PolygonLabels* labels, std::string* error);

/// True if point (x, y) is inside the polygon by the crossing-number rule with half-open edges (file comment).
bool pointInPolygon(const std::vector<std::array<double, 2>>& vertices, double x, double y);

/// True if two non-adjacent edges of the closed polygon intersect or touch, or adjacent edges overlap.
bool polygonSelfIntersects(const std::vector<std::array<double, 2>>& vertices);

/**
 * @brief Rasterises the polygons into a copy of @p map's occupancy with a new label image and class list.
 * @param source the polygons file name used in messages
 * @return false with "<source>: polygon <i> ('<name>'): <problem>" in *error when a vertex lies outside the map's
 *         extent, the polygon covers no cell centre, or (overlap: error) a cell is claimed by two polygons.
 */
bool rasterisePolygonLabels(const LabelledMap& map, const PolygonLabels& labels, const std::string& source,
                            LabelledMap* out, std::string* error);

/**
 * @brief Writes a labelled map as <yaml_path>, <stem>.png (occupancy 0 / 205 / 254 as map_saver writes it) and
 *        <stem>_labels.png (class ids) in the YAML's folder, each atomically, the YAML last (no partial output).
 */
bool saveLabelledMapAs(const LabelledMap& map, const std::string& yaml_path, std::string* error);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_POLYGON_LABELS_H
