// segment_rooms: splits the free space of an occupancy map (map_server YAML) into rooms and writes a colour picture,
// the room-id image and optionally a JSON summary of the rooms and the doors between them.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/room_segmentation.h"
#include "tool_common.h"

using namespace semantic_places;

namespace
{
/// Reads doors from a YAML file: a list `doors:` of either {x, y, yaw, width} (generate_world's doors.yaml; the
/// segment across the opening) or {x1, y1, x2, y2} (the two jambs), map frame, metres.
bool loadDoors(const std::string& path, std::vector<DoorSegment>* doors, std::string* error)
{
  YAML::Node doc;
  try
  {
    doc = YAML::LoadFile(path);
  }
  catch (const std::exception& e)
  {
    *error = path + ": cannot read as YAML (" + e.what() + ")";
    return false;
  }
  const YAML::Node list = doc["doors"];
  if (!list || !list.IsSequence())
  {
    *error = path + ": expected a list 'doors:'";
    return false;
  }
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const YAML::Node d = list[i];
    try
    {
      if (d["x1"] && d["y1"] && d["x2"] && d["y2"])
      {
        DoorSegment s;
        s.x1 = d["x1"].as<double>();
        s.y1 = d["y1"].as<double>();
        s.x2 = d["x2"].as<double>();
        s.y2 = d["y2"].as<double>();
        doors->push_back(s);
      }
      else if (d["x"] && d["y"] && d["yaw"] && d["width"])
      {
        doors->push_back(doorAcrossOpening(d["x"].as<double>(), d["y"].as<double>(), d["yaw"].as<double>(),
                                           d["width"].as<double>()));
      }
      else
      {
        *error = path + ": door " + std::to_string(i) + " needs x, y, yaw, width or x1, y1, x2, y2";
        return false;
      }
    }
    catch (const std::exception& e)
    {
      *error = path + ": door " + std::to_string(i) + ": " + e.what();
      return false;
    }
  }
  return true;
}

/// free = luma grey > threshold of the image named by the map YAML (already validated by LabelledMap::load).
bool loadFreeAbove(const std::string& yaml_path, int threshold, cv::Mat* free, std::string* error)
{
  std::string image;
  try
  {
    image = YAML::LoadFile(yaml_path)["image"].as<std::string>();
  }
  catch (const std::exception& e)
  {
    *error = yaml_path + ": " + e.what();
    return false;
  }
  if (!image.empty() && image[0] != '/')
  {
    const auto slash = yaml_path.rfind('/');
    image = (slash == std::string::npos ? std::string() : yaml_path.substr(0, slash + 1)) + image;
  }
  const cv::Mat grey = cv::imread(image, cv::IMREAD_GRAYSCALE);  // luma weights, alpha ignored
  if (grey.empty() || grey.size() != free->size())
  {
    *error = image + ": cannot read the map image as grey";
    return false;
  }
  *free = grey > threshold;
  return true;
}

std::string defaultLabelsPath(const std::string& out)
{
  const auto dot = out.rfind('.');
  const auto slash = out.rfind('/');
  const std::string stem =
      (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ? out.substr(0, dot) : out;
  return stem + "_labels.png";
}
}  // namespace

int main(int argc, char** argv)
{
  tools::ArgParser args(
      "segment_rooms",
      "Segments the free space of an occupancy map into rooms (morphological, distance transform, or doors) and\n"
      "flags corridors by the Siemiatkowska polygon rules. Writes a colour PNG (--out), the room-id image\n"
      "(--labels: 16-bit PNG, 0 = no room; read by evaluate_segmentation) and with --rooms a JSON room list.");
  args.option("map", "M.yaml", "map_server YAML of the occupancy map (required)");
  args.option("out", "SEG.png", "colour picture of the rooms (required)");
  args.option("labels", "L.png", "room-id image, 16-bit PNG (default: SEG_labels.png beside --out)");
  args.option("rooms", "R.json", "also write the rooms (id, area, centroid, shape, corridor, neighbours) and doors");
  args.option("method", "NAME", "morphological | distance | doors", "doors");
  args.option("doors", "D.yaml", "doors to close first: 'doors:' list of {x, y, yaw, width} or {x1, y1, x2, y2} (m)");
  args.option("door-width", "M", "doors method without --doors: passages narrower than this are doorways (m)", "1.3");
  args.option("room-area-min", "M2", "smallest room seed (m^2)", "1.0");
  args.option("room-area-max", "M2", "largest room seed, morphological / distance (m^2)", "47.0");
  args.option("free-above", "V",
              "free = luma grey of the map image > V (0-255; ipa's convention for its maps is 250); default: the "
              "YAML's thresholds, as map_server (which averages alpha into grey on LA / RGBA images)");
  args.option("merge-area", "M2", "merge segments smaller than this into their neighbour (m^2, 0 = off)", "0");
  args.option("fill-obstacle-area", "M2",
              "obstacles smaller than this (furniture legs, posts) do not split rooms (m^2, 0 = off)", "0.1");
  args.option("furniture-area", "M2",
              "obstacles up to this area that only one room surrounds belong to that room in the result (m^2, 0 = "
              "off)",
              "1.0");
  int exit_code = tools::EXIT_OK;
  if (!args.parse(argc, argv, &exit_code))
  {
    return exit_code;
  }
  const auto bad = [](const std::string& message)
  {
    std::cerr << "segment_rooms: error: " << message << "\n";
    return tools::EXIT_BAD_INPUT;
  };
  if (!args.has("map") || !args.has("out"))
  {
    std::cerr << "segment_rooms: error: --map and --out are required\n\n";
    args.printUsage(std::cerr);
    return tools::EXIT_BAD_INPUT;
  }
  SegmentationConfig config;
  if (!parseSegmentationMethod(args.get("method"), &config.method))
  {
    return bad("--method must be morphological, distance or doors, got '" + args.get("method") + "'");
  }
  if (!args.getDouble("door-width", &config.door_width) || !args.getDouble("room-area-min", &config.room_area_min) ||
      !args.getDouble("room-area-max", &config.room_area_max) || !args.getDouble("merge-area", &config.merge_area) ||
      !args.getDouble("fill-obstacle-area", &config.fill_obstacle_area) ||
      !args.getDouble("furniture-area", &config.furniture_area))
  {
    return tools::EXIT_BAD_INPUT;
  }
  std::string error;
  if (!config.validate(&error))
  {
    return bad(error);
  }
  LabelledMap map;
  if (!LabelledMap::load(args.get("map"), &map, &error))
  {
    return bad(error);
  }
  OccupancyGridInput grid;
  grid.free = map.states() == static_cast<int>(CellState::FREE);
  if (args.has("free-above"))
  {
    long long above = 0;
    if (!args.getInt("free-above", &above))
    {
      return tools::EXIT_BAD_INPUT;
    }
    if (above < 0 || above > 255)
    {
      return bad("--free-above must lie in 0..255");
    }
    if (!loadFreeAbove(args.get("map"), static_cast<int>(above), &grid.free, &error))
    {
      return bad(error);
    }
  }
  std::vector<DoorSegment> doors;
  if (args.has("doors") && !loadDoors(args.get("doors"), &doors, &error))
  {
    return bad(error);
  }
  grid.resolution = map.resolution();
  grid.origin_x = map.originX();
  grid.origin_y = map.originY();
  grid.origin_yaw = map.originYaw();
  std::cerr << "segment_rooms: " << args.get("map") << ": " << map.width() << " x " << map.height() << " cells, "
            << cv::countNonZero(grid.free) << " free; method " << segmentationMethodName(config.method) << " ...\n";
  const auto t0 = std::chrono::steady_clock::now();
  RoomSegmentation seg;
  if (!segmentRooms(grid, config, doors, cv::Mat(), &seg, &error))
  {
    return bad(args.get("map") + ": " + error);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Encode everything first, then write: a failure leaves no output file behind.
  cv::Mat ids;
  seg.labels().convertTo(ids, CV_16UC1);
  cv::Mat picture = colouriseLabels(seg.labels());
  picture.setTo(cv::Scalar(255, 255, 255), (seg.labels() == 0) & grid.free);
  for (const RoomDoor& d : seg.doors())
  {
    for (const cv::Point& p : d.cells)
    {
      picture.at<cv::Vec3b>(p) = cv::Vec3b(40, 40, 40);
    }
  }
  for (const Room& r : seg.rooms())
  {
    int c = 0;
    int row = 0;
    seg.worldToCell(r.centroid_x, r.centroid_y, &c, &row);
    const std::string text = std::to_string(r.id) + (r.is_corridor ? "C" : "");
    cv::putText(picture, text, cv::Point(c - 6, row + 4), cv::FONT_HERSHEY_PLAIN, 0.8, cv::Scalar(0, 0, 0), 1);
  }
  std::vector<uchar> png_ids;
  std::vector<uchar> png_picture;
  if (!cv::imencode(".png", ids, png_ids) || !cv::imencode(".png", picture, png_picture))
  {
    std::cerr << "segment_rooms: error: cannot encode the PNG images\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  std::string rooms_json;
  if (args.has("rooms"))
  {
    nlohmann::json j;
    j["map"] = args.get("map");
    j["method"] = segmentationMethodName(config.method);
    j["resolution"] = seg.resolution();
    j["rooms"] = nlohmann::json::array();
    for (const Room& r : seg.rooms())
    {
      j["rooms"].push_back({{"id", r.id},
                            {"area", r.area},
                            {"centroid", {r.centroid_x, r.centroid_y}},
                            {"eccentricity", r.shape.span_ratio},
                            {"compactness", r.shape.compactness},
                            {"max_side", r.shape.max_side},
                            {"is_corridor", r.is_corridor},
                            {"neighbours", r.neighbours}});
    }
    j["doors"] = nlohmann::json::array();
    for (const RoomDoor& d : seg.doors())
    {
      j["doors"].push_back({{"rooms", {d.room_a, d.room_b}}, {"position", {d.x, d.y}}, {"cells", d.cells.size()}});
    }
    rooms_json = j.dump(2) + "\n";
  }
  const std::string labels_path = args.has("labels") ? args.get("labels") : defaultLabelsPath(args.get("out"));
  if (!writeFileAtomic(labels_path, png_ids.data(), png_ids.size(), &error) ||
      !writeFileAtomic(args.get("out"), png_picture.data(), png_picture.size(), &error) ||
      (args.has("rooms") && !writeFileAtomic(args.get("rooms"), rooms_json, &error)))
  {
    std::cerr << "segment_rooms: error: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  std::size_t corridors = 0;
  for (const Room& r : seg.rooms())
  {
    corridors += r.is_corridor ? 1 : 0;
  }
  std::cout << "segment_rooms: " << seg.rooms().size() << " rooms (" << corridors << " corridors), "
            << seg.doors().size() << " doors in " << seconds << " s; wrote " << args.get("out") << ", " << labels_path
            << (args.has("rooms") ? ", " + args.get("rooms") : std::string()) << "\n";
  return tools::EXIT_OK;
}
