/**
 * @file learn_masses.cpp
 * @brief `learn_masses (--worlds DIR... | --seeds A:B | --counts F) --out ds_masses.yaml`: Dempster-Shafer masses per
 *        object type and class (Siemiatkowska et al. Eq. 10-13) from object incidence: in how many of the training
 *        places (rooms, and the corridor) of each class each object type occurs. Places come from generated worlds
 *        (folders written by generate_world: rooms.yaml + objects.yaml, or generated in-process from seeds) or from a
 *        counts file (`places: {class: n}`, `seen_in: {object: {class: n}}`).
 *        Exit codes: 0 success, 2 bad arguments or bad input (naming the file), 1 write failure.
 */
#include <algorithm>
#include <iostream>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/ds_fusion.h"
#include "semantic_places/core/run_simulator.h"
#include "semantic_places/core/world_generator.h"
#include "tool_common.h"

namespace sp = semantic_places;
namespace tools = semantic_places::tools;

namespace
{
/// Adds the places of a world: every room (and the corridor, room 0) is one place of its type.
void countWorld(const sp::World& world, sp::IncidenceCounts* counts, std::vector<sp::AreaSample>* areas)
{
  // Room areas for --area-edges: rooms of one interior rectangle (all 2304 rooms behind the shipped masses). A room
  // of several rectangles is left out: the sum of its rectangles is not the run-time area (the smallest rectangle
  // around its cells, SemanticMap::setRooms()).
  for (const auto& room : world.rooms)
  {
    if (room.id != 0 && room.interior.size() == 1)
    {
      areas->push_back(sp::AreaSample{room.type, room.interior.front().area()});
    }
  }
  std::vector<std::set<std::string>> seen(world.rooms.size());
  for (const auto& o : world.objects)
  {
    if (o.room_id >= 0 && static_cast<std::size_t>(o.room_id) < seen.size())
    {
      seen[static_cast<std::size_t>(o.room_id)].insert(o.type);
    }
  }
  for (std::size_t r = 0; r < world.rooms.size(); ++r)
  {
    const std::string& cls = world.rooms[r].type;
    ++counts->places[cls];
    for (const auto& t : seen[r])
    {
      ++counts->seen_in[t][cls];
    }
  }
}

bool parseRange(const std::string& text, long long* a, long long* b)
{
  const auto colon = text.find(':');
  try
  {
    std::size_t used = 0;
    if (colon == std::string::npos)
    {
      *a = *b = std::stoll(text, &used);
      return used == text.size() && *a >= 0;
    }
    *a = std::stoll(text.substr(0, colon), &used);
    if (used != colon)
    {
      return false;
    }
    const std::string rest = text.substr(colon + 1);
    *b = std::stoll(rest, &used);
    return used == rest.size() && *a >= 0 && *b >= *a;
  }
  catch (const std::exception&)
  {
    return false;
  }
}

std::vector<std::string> splitComma(const std::string& s)
{
  std::vector<std::string> out;
  std::string cur;
  for (char c : s)
  {
    if (c == ',')
    {
      if (!cur.empty())
      {
        out.push_back(cur);
      }
      cur.clear();
    }
    else
    {
      cur += c;
    }
  }
  if (!cur.empty())
  {
    out.push_back(cur);
  }
  return out;
}
}  // namespace

int main(int argc, char** argv)
{
  tools::ArgParser args("learn_masses",
                        "Learns Dempster-Shafer masses per object type and place class from object incidence\n"
                        "(Siemiatkowska et al. Eq. 10-13) and writes them as a ds_masses.yaml (see README).");
  args.option("worlds", "DIR", "world folders written by generate_world (rooms.yaml, objects.yaml)", "", true);
  args.option("seeds", "A:B", "generate the worlds of seeds A..B in memory (default building or --style)");
  args.option("style", "NAME", "style of config/world_styles.yaml for --seeds (several: a,b,c, used in turn)");
  args.option("counts", "F", "incidence counts file instead of worlds (places / seen_in)");
  args.option("classes", "a,b,c", "the frame (default: every class with training places, in class-id order)");
  args.option("discount-n0", "N", "discount masses by n / (n + N), n the places containing the object (0: paper)", "0");
  args.option("counts-out", "F", "also write the incidence counts here");
  args.option("area-edges", "e1,e2,...",
              "also learn room-area masses (our addition) over the bins [0, e1), [e1, e2), ... m^2 (worlds or seeds)");
  args.option("furniture-objects", "a,b",
              "also count these furniture kinds as objects (ours: bench, counter, desk, table; worlds or seeds)");
  args.option("out", "F", "output ds_masses.yaml", "", false, true);
  int code = 0;
  if (!args.parse(argc, argv, &code))
  {
    return code;
  }
  auto bad = [](const std::string& msg)
  {
    std::cerr << "learn_masses: " << msg << "\n";
    return tools::EXIT_BAD_INPUT;
  };
  const int sources = (args.has("worlds") ? 1 : 0) + (args.has("seeds") ? 1 : 0) + (args.has("counts") ? 1 : 0);
  if (sources != 1)
  {
    return bad("give exactly one of --worlds, --seeds or --counts");
  }
  double n0 = 0.0;
  if (!args.getDouble("discount-n0", &n0) || n0 < 0.0)
  {
    return bad("--discount-n0 must be a number >= 0");
  }
  sp::IncidenceCounts counts;
  std::vector<sp::AreaSample> areas;
  std::vector<double> area_edges;
  for (const auto& e : splitComma(args.get("area-edges")))
  {
    try
    {
      std::size_t used = 0;
      area_edges.push_back(std::stod(e, &used));
      if (used != e.size())
      {
        throw std::invalid_argument(e);
      }
    }
    catch (const std::exception&)
    {
      return bad("--area-edges: expected numbers separated by commas (m^2), got '" + e + "'");
    }
  }
  const std::vector<std::string> furniture_objects = splitComma(args.get("furniture-objects"));
  if (!furniture_objects.empty() && args.has("counts"))
  {
    return bad("--furniture-objects needs worlds: use --worlds or --seeds");
  }
  {
    sp::World probe;  // checks the kinds once
    std::string kind_error;
    if (!sp::addFurnitureObjects(furniture_objects, &probe, nullptr, &kind_error))
    {
      return bad("--" + kind_error);
    }
  }
  if (!area_edges.empty() && args.has("counts"))
  {
    return bad("--area-edges needs room areas: use --worlds or --seeds");
  }
  std::string source;
  std::string error;
  if (args.has("counts"))
  {
    if (!sp::loadIncidenceCounts(args.get("counts"), &counts, &error))
    {
      return bad(error);
    }
    source = "counts " + args.get("counts");
  }
  else if (args.has("worlds"))
  {
    const auto dirs = args.getAll("worlds");
    for (std::size_t i = 0; i < dirs.size(); ++i)
    {
      sp::World world;
      if (!sp::readWorld(dirs[i], &world, &error))
      {
        return bad(error);
      }
      static_cast<void>(sp::addFurnitureObjects(furniture_objects, &world, nullptr, &error));  // kinds checked above
      countWorld(world, &counts, &areas);
      std::cout << "[" << i + 1 << "/" << dirs.size() << "] " << dirs[i] << ": " << world.rooms.size() << " places, "
                << world.objects.size() << " objects\n";
    }
    source = std::to_string(dirs.size()) + " world folders";
  }
  else
  {
    long long a = 0, b = 0;
    if (!parseRange(args.get("seeds"), &a, &b) || b - a > 100000)
    {
      return bad("--seeds: expected A:B with 0 <= A <= B (e.g. 1000:1039)");
    }
    std::vector<std::string> styles = splitComma(args.get("style"));
    std::vector<sp::WorldConfig> configs;
    const std::string styles_file = tools::packageConfigFile("world_styles.yaml");
    if (styles.empty())
    {
      configs.emplace_back();
      styles.push_back("built-in");
    }
    for (const auto& s : styles)
    {
      if (s == "built-in")
      {
        continue;
      }
      sp::WorldConfig c;
      if (styles_file.empty() || !sp::loadWorldConfig(styles_file, s, &c, &error))
      {
        return bad(styles_file.empty() ? "config/world_styles.yaml not found" : error);
      }
      configs.push_back(c);
    }
    for (long long seed = a; seed <= b; ++seed)
    {
      const std::size_t k = static_cast<std::size_t>(seed - a) % configs.size();
      sp::World world;
      if (!sp::generateWorld(configs[k], static_cast<uint64_t>(seed), &world, &error))
      {
        return bad("seed " + std::to_string(seed) + ": " + error);
      }
      static_cast<void>(sp::addFurnitureObjects(furniture_objects, &world, nullptr, &error));  // kinds checked above
      countWorld(world, &counts, &areas);
      if ((seed - a + 1) % 10 == 0 || seed == b)
      {
        std::cout << "[" << seed - a + 1 << "/" << b - a + 1 << "] worlds generated\n";
      }
    }
    source = "generated worlds, seeds " + std::to_string(a) + ".." + std::to_string(b) + ", style " +
             (args.get("style").empty() ? std::string("built-in") : args.get("style"));
  }
  std::vector<std::string> classes = splitComma(args.get("classes"));
  if (classes.empty())
  {
    for (const auto& c : sp::placeClasses())
    {
      if (counts.places.count(c.second) != 0u && counts.places.at(c.second) > 0)
      {
        classes.push_back(c.second);
      }
    }
    for (const auto& p : counts.places)
    {
      if (p.second > 0 && std::find(classes.begin(), classes.end(), p.first) == classes.end())
      {
        classes.push_back(p.first);
      }
    }
  }
  sp::MassTable table;
  if (!sp::learnMasses(counts, classes, n0, &table, &error))
  {
    return bad((args.has("counts") ? args.get("counts") + ": " : std::string()) + error);
  }
  if (!furniture_objects.empty())
  {
    source += ", furniture objects " + args.get("furniture-objects");
  }
  table.source = source;
  if (!area_edges.empty() && !sp::learnAreaMasses(areas, area_edges, table, n0, &table.area, &error))
  {
    return bad(error);
  }
  if (args.has("counts-out") && !sp::writeFileAtomic(args.get("counts-out"), sp::incidenceCountsYaml(counts), &error))
  {
    std::cerr << "learn_masses: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  if (!sp::writeFileAtomic(args.get("out"), sp::massTableYaml(table), &error))
  {
    std::cerr << "learn_masses: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  std::cout << "classes:";
  for (const auto& c : classes)
  {
    std::cout << " " << c << " (" << table.places[c] << " places)";
  }
  std::cout << "\n" << table.objects.size() << " object types";
  if (!table.area.empty())
  {
    std::cout << ", " << table.area.per_bin.size() << " room-area bins (" << areas.size() << " rooms)";
  }
  std::cout << " -> " << args.get("out") << "\n";
  return tools::EXIT_OK;
}
