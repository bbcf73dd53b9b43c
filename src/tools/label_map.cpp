// label_map: labels a map_server map from a YAML of named polygons (class + vertices in map metres) and writes a
// labelled map (YAML + occupancy PNG + label PNG), the input train --maps takes. The polygons replace the map's own
// labels; see include/semantic_places/core/polygon_labels.h for the file format and the rasterisation rule.
#include <iostream>

#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/polygon_labels.h"
#include "tool_common.h"

using namespace semantic_places;
using tools::ArgParser;

int main(int argc, char** argv)
{
  ArgParser args("label_map",
                 "Labels a map_server map with named polygons (class + vertices in map metres, REP 103 map frame) and "
                 "writes a labelled map: --out OUT.yaml, OUT.png (occupancy) and OUT_labels.png (class ids), "
                 "atomically, the YAML last.");
  args.option("map", "MAP.yaml", "map_server map YAML (a labels section, if any, is replaced)", "", false, true);
  args.option("polygons", "ROOMS.yaml", "polygons file: classes {id: name}, polygons [{name, class, vertices}]", "",
              false, true);
  args.option("out", "OUT.yaml", "labelled map YAML to write", "", false, true);
  int code = 0;
  if (!args.parse(argc, argv, &code))
  {
    return code;
  }
  std::string error;
  LabelledMap map;
  if (!LabelledMap::load(args.get("map"), &map, &error))
  {
    std::cerr << "label_map: error: " << error << "\n";
    return tools::EXIT_BAD_INPUT;
  }
  PolygonLabels polygons;
  LabelledMap labelled;
  if (!loadPolygonLabels(args.get("polygons"), &polygons, &error) ||
      !rasterisePolygonLabels(map, polygons, args.get("polygons"), &labelled, &error))
  {
    std::cerr << "label_map: error: " << error << "\n";
    return tools::EXIT_BAD_INPUT;
  }
  if (!saveLabelledMapAs(labelled, args.get("out"), &error))
  {
    std::cerr << "label_map: error: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  const auto counts = labelled.labelCounts();
  std::cout << "labelled " << polygons.polygons.size() << " polygon(s) into " << args.get("out") << ":";
  for (const auto& kv : labelled.classes())
  {
    const auto it = counts.find(kv.first);
    std::cout << " " << kv.second << " " << (it == counts.end() ? 0 : it->second) << " cells;";
  }
  std::cout << "\n";
  return tools::EXIT_OK;
}
