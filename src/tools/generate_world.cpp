/**
 * @file generate_world.cpp
 * @brief `generate_world --seed N --out DIR [--config F.yaml] [--style NAME]`: writes a procedural office building
 *        with exact ground truth (map.yaml + map.png + labels.png, objects.yaml, doors.yaml, rooms.yaml,
 *        preview.png). Exit codes: 0 success, 2 bad arguments / config / infeasible layout, 1 write failure.
 *        Nothing is written unless everything succeeds.
 */
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

#include "semantic_places/core/world_generator.h"
#include "tool_common.h"

namespace sp = semantic_places;
namespace tools = semantic_places::tools;

namespace
{
bool parseSeed(const std::string& text, uint64_t* seed)
{
  if (text.empty() || text.size() > 20)
  {
    return false;
  }
  for (char ch : text)
  {
    if (!std::isdigit(static_cast<unsigned char>(ch)))
    {
      return false;
    }
  }
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (errno != 0 || *end != '\0')
  {
    return false;
  }
  *seed = static_cast<uint64_t>(v);
  return true;
}

}  // namespace

int main(int argc, char** argv)
{
  tools::ArgParser args("generate_world",
                        "Generates a procedural office building with exact ground truth (occupancy, place labels,\n"
                        "rooms, doors, furniture, objects), deterministically from a seed: the same config and seed\n"
                        "give byte-identical files. Writes DIR/map.yaml (with labels), map.png, labels.png,\n"
                        "objects.yaml, doors.yaml, rooms.yaml and preview.png, all or nothing.");
  args.option("seed", "N", "random seed, an unsigned 64-bit integer (required)");
  args.option("out", "DIR", "output folder, created if needed; earlier files are replaced only on success (required)");
  const std::string package_styles = tools::packageConfigFile("world_styles.yaml");
  args.option("config", "FILE",
              "style file; with only --style, the package's config/world_styles.yaml; with neither, the built-in "
              "defaults");
  args.option("style", "NAME", "style of the --config file (default: the file's default_style)");
  args.flag("list-styles", "print the style names of --config and exit");
  int exit_code = tools::EXIT_OK;
  if (!args.parse(argc, argv, &exit_code))
  {
    return exit_code;
  }
  auto bad = [&](const std::string& message)
  {
    std::cerr << "generate_world: error: " << message << "\n";
    return tools::EXIT_BAD_INPUT;
  };
  // --style and --list-styles without --config refer to the package's own style file.
  const std::string config_file = args.has("config") ? args.get("config") : package_styles;
  if (args.has("list-styles"))
  {
    if (config_file.empty())
    {
      return bad("--list-styles needs --config (the package's world_styles.yaml was not found)");
    }
    std::vector<std::string> names;
    std::string error;
    if (!sp::listWorldStyles(config_file, &names, &error))
    {
      return bad(error);
    }
    for (const auto& n : names)
    {
      std::cout << n << "\n";
    }
    return tools::EXIT_OK;
  }
  if (!args.has("seed") || !args.has("out"))
  {
    std::cerr << "generate_world: error: --seed and --out are required\n\n";
    args.printUsage(std::cerr);
    return tools::EXIT_BAD_INPUT;
  }
  uint64_t seed = 0;
  if (!parseSeed(args.get("seed"), &seed))
  {
    return bad("--seed expects an unsigned 64-bit integer, got '" + args.get("seed") + "'");
  }
  if (args.get("out").empty())
  {
    return bad("--out must not be empty");
  }
  sp::WorldConfig config;
  if (args.has("config") || args.has("style"))
  {
    if (config_file.empty())
    {
      return bad("--style needs --config (the package's world_styles.yaml was not found)");
    }
    std::string error;
    if (!sp::loadWorldConfig(config_file, args.get("style"), &config, &error))
    {
      return bad(error);
    }
  }

  std::cout << "generate_world: style " << config.style << " (layout " << sp::worldLayoutName(config.layout) << ", "
            << config.width << " x " << config.height << " m at " << config.resolution << " m/cell), seed " << seed
            << "\n"
            << std::flush;
  const auto t0 = std::chrono::steady_clock::now();
  sp::World world;
  std::string error;
  if (!sp::generateWorld(config, seed, &world, &error))
  {
    return bad(error);
  }
  const double gen_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int states[3] = {0, 0, 0};
  for (const auto& d : world.doors)
  {
    ++states[static_cast<int>(d.state)];
  }
  std::cout << "generate_world: " << world.rooms.size() - 1 << " rooms + corridor, " << world.doors.size() << " doors ("
            << states[0] << " open, " << states[1] << " half-open, " << states[2] << " closed), "
            << world.furniture.size() << " furniture pieces, " << world.objects.size() << " objects; "
            << world.occupancy.cols << " x " << world.occupancy.rows << " cells in " << std::fixed
            << std::setprecision(3) << gen_s << " s\n"
            << std::flush;
  const auto t1 = std::chrono::steady_clock::now();
  if (!sp::writeWorld(world, args.get("out"), &error))
  {
    std::cerr << "generate_world: error: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  std::cout << "generate_world: wrote " << args.get("out")
            << "/{map.yaml,map.png,labels.png,objects.yaml,doors.yaml,rooms.yaml,preview.png} in " << write_s << " s\n";
  return tools::EXIT_OK;
}
