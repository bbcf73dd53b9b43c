/**
 * @file evaluate_fusion.cpp
 * @brief `evaluate_fusion (--worlds DIR... | --seeds A:B) --masses F [...]`: room labelling by the Dempster-Shafer
 *        fusion on generated worlds. For each world a robot run is simulated in memory (RunSimulator, camera on, as
 *        `simulate_run --camera`), its object detections are placed in the map frame at the true pose and fused
 *        (SemanticMap), optionally with the place classifier's output on the simulated scans (--model), and every
 *        ground-truth room is compared with the class of the segment that overlaps it most. Prints the accuracy over
 *        the visited rooms, how many unvisited rooms kept m_uh = 1, and a confusion table; --json for one object.
 *        Exit codes: 0 success, 2 bad arguments or bad input, 1 other failures.
 */
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "semantic_places/core/atomic_file.h"
#include "semantic_places/core/ds_fusion.h"
#include "semantic_places/core/place_classifier.h"
#include "semantic_places/core/room_segmentation.h"
#include "semantic_places/core/run_simulator.h"
#include "semantic_places/core/semantic_map.h"
#include "semantic_places/core/world_generator.h"
#include "tool_common.h"

namespace sp = semantic_places;
namespace tools = semantic_places::tools;

namespace
{
/// Feeds a run into a SemanticMap.
class FusionSink : public sp::RunSink
{
public:
  FusionSink(sp::SemanticMap* map, const sp::RunConfig& config, const sp::PlaceClassifier* classifier,
             const sp::World* world, bool views)
      : map_(map), config_(config), classifier_(classifier), world_(world), views_(views)
  {
  }
  bool onOdometry(const sp::OdometrySample& /*sample*/, std::string* /*error*/) override
  {
    return true;
  }
  bool onScan(const sp::ScanSample& s, std::string* /*error*/) override
  {
    if (s.room_id >= 0)
    {
      visited.insert(s.room_id);
    }
    if (classifier_ == nullptr)
    {
      return true;
    }
    sp::PlaceEstimate est;
    std::string why;
    if (classifier_->classify(s.scan, &est, &why))
    {
      sp::PlaceEvidence p;
      p.x = s.truth.x;
      p.y = s.truth.y;
      p.classes = classifier_->classes();
      p.probabilities = est.probabilities;
      map_->addPlace(p);
    }
    return true;
  }
  bool onCamera(const sp::CameraSample& s, std::string* /*error*/) override
  {
    const auto& m = config_.camera_mount;
    const double c = std::cos(s.truth.theta), sn = std::sin(s.truth.theta);
    const double cx = s.truth.x + c * m.x - sn * m.y;
    const double cy = s.truth.y + sn * m.x + c * m.y;
    if (views_)
    {
      const auto& cc = config_.camera_config;
      map_->addCameraView(cx, cy, s.truth.theta + m.yaw, cc.fov, cc.min_range, cc.max_range);
    }
    for (const auto& d : s.detections)
    {
      if (d.object_id >= 0 && static_cast<std::size_t>(d.object_id) < world_->objects.size())
      {
        observed.insert(world_->objects[static_cast<std::size_t>(d.object_id)].room_id);
        seen.insert(d.object_id);
      }
      const double a = s.truth.theta + m.yaw + d.bearing;
      sp::ObjectObservation o;
      o.type = d.type;
      o.score = d.score;
      o.x = cx + d.range * std::cos(a);
      o.y = cy + d.range * std::sin(a);
      o.has_sensor = true;
      o.sensor_x = cx;
      o.sensor_y = cy;
      const auto t0 = std::chrono::steady_clock::now();
      map_->addObject(o);
      update_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++updates;
    }
    return true;
  }
  std::set<int> visited;   ///< world room ids (0 = corridor) the robot was in
  std::set<int> observed;  ///< world room ids of which an object was detected
  std::set<int> seen;      ///< world object ids detected at least once
  double update_seconds = 0.0;
  std::size_t updates = 0;

private:
  sp::SemanticMap* map_;
  sp::RunConfig config_;
  const sp::PlaceClassifier* classifier_;
  const sp::World* world_;
  bool views_;  ///< feed the camera views (coverage for --absence-weight)
};

bool parseRange(const std::string& text, long long* a, long long* b)
{
  const auto colon = text.find(':');
  try
  {
    std::size_t used = 0;
    *a = std::stoll(text.substr(0, colon), &used);
    if (colon == std::string::npos)
    {
      *b = *a;
      return used == text.size() && *a >= 0;
    }
    const std::string rest = text.substr(colon + 1);
    std::size_t used2 = 0;
    *b = std::stoll(rest, &used2);
    return used == colon && used2 == rest.size() && *a >= 0 && *b >= *a;
  }
  catch (const std::exception&)
  {
    return false;
  }
}

/// Ground-truth room image: world room id + 1 on the free cells of each room's interior.
cv::Mat truthRooms(const sp::World& w)
{
  cv::Mat l(w.occupancy.size(), CV_32SC1, cv::Scalar(0));
  for (const auto& room : w.rooms)
  {
    for (const auto& rect : room.interior)
    {
      int c0 = 0, r0 = 0, c1 = 0, r1 = 0;
      w.worldToCell(rect.x_min, rect.y_max, &c0, &r0);
      w.worldToCell(rect.x_max, rect.y_min, &c1, &r1);
      for (int r = std::max(0, r0); r <= std::min(l.rows - 1, r1); ++r)
      {
        for (int c = std::max(0, c0); c <= std::min(l.cols - 1, c1); ++c)
        {
          double x = 0.0, y = 0.0;
          w.cellToWorld(c, r, &x, &y);
          if (w.occupancy.at<uint8_t>(r, c) == sp::OCCUPANCY_FREE && room.contains(x, y))
          {
            l.at<int32_t>(r, c) = room.id + 1;
          }
        }
      }
    }
  }
  return l;
}
}  // namespace

int main(int argc, char** argv)
{
  tools::ArgParser args("evaluate_fusion",
                        "Room labelling by Dempster-Shafer fusion of simulated object detections (and optionally\n"
                        "the place classifier) on generated worlds: accuracy over visited rooms, confusion table.");
  args.option("worlds", "DIR", "world folders written by generate_world", "", true);
  args.option("seeds", "A:B", "generate the worlds of seeds A..B in memory (default building)");
  args.option("masses", "F", "ds_masses.yaml (learn_masses)", "", false, true);
  args.option("duration", "S", "seconds of simulated run per world", "300");
  args.option("run-seed", "N", "seed of the runs", "1");
  args.option("segmentation", "M", "truth | doors | morphological | distance (doors: the world's doors as detections)",
              "truth");
  args.option("rule", "R", "dempster | yager", "dempster");
  args.option("decision", "D", "belief | pignistic | full_frame", "belief");
  args.option("min-sightings", "N", "sightings before an object instance is fused", "2");
  args.option("absence-weight", "W", "evidence from absent objects, weighted by the room's camera coverage (0: off)",
              "0");
  args.option("min-object-mass", "M", "object types whose largest mass is below M give no evidence (0: paper)", "0");
  args.option("model", "F", "place model: also fuse the classifier's output on the simulated scans");
  args.option("place-class-map", "SPEC",
              "fusion class -> classifier class for a coarse model (office=room,...; ~place_class_map)", "");
  args.option("sight-line-search", "D",
              "m: an object on furniture (outside every room) takes the first room along its line of sight within D "
              "(0: off, the lookup of the README's earlier rows; the shipped config: 1.5)",
              "0");
  args.option("area-weight", "W", "evidence from the room's floor area (the masses' room_area section; 0: off)", "0");
  args.flag("require-support",
            "leave a room unknown when its best class has m_nh >= m_h (default: the paper's argmax)");
  args.flag("no-corridor-rules", "do not fuse the segmentation's corridor flag");
  args.option("corridor-mass", "C", "mass c of the corridor rules (~corridor_mass), in [0, 1)", "0.6");
  args.option("furniture-objects", "a,b",
              "the camera also reports these furniture kinds as objects (ours: bench, counter, desk, table; the masses "
              "need them: learn_masses --furniture-objects)");
  args.flag("look-around",
            "the robot turns a full circle at its first goal in each room (motion.look_around; default: it does not)");
  args.flag("verbose", "print every visited room's decision and masses");
  args.flag("json", "print one JSON object instead of the tables");
  args.option("json-out", "F", "also write the JSON object to this file");
  int code = 0;
  if (!args.parse(argc, argv, &code))
  {
    return code;
  }
  auto bad = [](const std::string& msg)
  {
    std::cerr << "evaluate_fusion: " << msg << "\n";
    return tools::EXIT_BAD_INPUT;
  };
  if (args.has("worlds") == args.has("seeds"))
  {
    return bad("give exactly one of --worlds or --seeds");
  }
  std::string error;
  sp::MassTable masses;
  if (!sp::loadMassTable(args.get("masses"), &masses, &error))
  {
    return bad(error);
  }
  sp::FusionConfig fc;
  if (!sp::parseCombinationRule(args.get("rule"), &fc.rule))
  {
    return bad("--rule: expected dempster or yager");
  }
  if (!sp::parseFusionDecision(args.get("decision"), &fc.decision))
  {
    return bad("--decision: expected belief, pignistic or full_frame");
  }
  long long min_sightings = 2, run_seed = 1;
  double duration = 300.0;
  if (!args.getInt("min-sightings", &min_sightings) || min_sightings < 1)
  {
    return bad("--min-sightings must be >= 1");
  }
  if (!args.getInt("run-seed", &run_seed) || run_seed < 0)
  {
    return bad("--run-seed must be >= 0");
  }
  if (!args.getDouble("duration", &duration) || !(duration > 0.0))
  {
    return bad("--duration must be > 0");
  }
  fc.min_sightings = static_cast<int>(min_sightings);
  if (!args.getDouble("absence-weight", &fc.absence_weight) || !(fc.absence_weight >= 0.0) || fc.absence_weight > 1.0)
  {
    return bad("--absence-weight must be in [0, 1]");
  }
  if (!args.getDouble("min-object-mass", &fc.min_object_mass) || !(fc.min_object_mass >= 0.0) ||
      fc.min_object_mass > 1.0)
  {
    return bad("--min-object-mass must be in [0, 1]");
  }
  fc.use_corridor_rules = !args.has("no-corridor-rules");
  if (!args.getDouble("corridor-mass", &fc.corridor_mass) || !(fc.corridor_mass >= 0.0 && fc.corridor_mass < 1.0))
  {
    return bad("--corridor-mass must be in [0, 1)");
  }
  fc.require_support = args.has("require-support");
  if (!args.getDouble("sight-line-search", &fc.sight_line_search) || !(fc.sight_line_search >= 0.0) ||
      fc.sight_line_search > 10.0)
  {
    return bad("--sight-line-search must be in [0, 10] (m)");
  }
  if (!args.getDouble("area-weight", &fc.area_weight) || !(fc.area_weight >= 0.0) || fc.area_weight > 1.0)
  {
    return bad("--area-weight must be in [0, 1]");
  }
  if (fc.area_weight > 0.0 && masses.area.empty())
  {
    return bad(args.get("masses") + ": --area-weight needs a room_area section (learn_masses --area-edges)");
  }
  if (!sp::ClassMap::fromArgument(args.get("place-class-map"), &fc.place_class_map, &error))
  {
    return bad("--place-class-map: " + error);
  }
  const std::vector<std::string> furniture_objects = tools::splitList(args.get("furniture-objects"));
  {
    sp::World probe;  // checks the kinds once
    if (!sp::addFurnitureObjects(furniture_objects, &probe, nullptr, &error))
    {
      return bad("--" + error);
    }
  }
  for (const auto& kind : furniture_objects)
  {
    if (masses.objects.count(kind) == 0)
    {
      return bad("--furniture-objects: " + args.get("masses") + " has no masses for '" + kind +
                 "' (learn_masses --furniture-objects)");
    }
  }
  const std::string seg_name = args.get("segmentation");
  sp::SegmentationMethod method = sp::SegmentationMethod::kDoors;
  if (seg_name != "truth" && !sp::parseSegmentationMethod(seg_name, &method))
  {
    return bad("--segmentation: expected truth, doors, morphological or distance");
  }
  sp::PlaceClassifier classifier;
  const bool use_model = args.has("model");
  if (use_model && !sp::PlaceClassifier::load(args.get("model"), &classifier, &error))
  {
    return bad(error);
  }
  fc.use_place = use_model;

  std::vector<std::string> names;
  long long a = 0, b = -1;
  if (args.has("worlds"))
  {
    names = args.getAll("worlds");
  }
  else
  {
    if (!parseRange(args.get("seeds"), &a, &b))
    {
      return bad("--seeds: expected A:B");
    }
    for (long long s = a; s <= b; ++s)
    {
      names.push_back("seed " + std::to_string(s));
    }
  }
  const std::size_t m = masses.classes.size();
  std::vector<std::vector<int>> confusion(m, std::vector<int>(m + 1, 0));  // last column: unknown
  int visited_rooms = 0, correct = 0, unvisited = 0, seen_only = 0, unvisited_vacuous = 0, skipped_classes = 0;
  int unvisited_false_alarm_evidence = 0;  // unobserved rooms whose evidence is only from false-alarm instances
  double update_seconds = 0.0;
  std::size_t updates = 0;
  nlohmann::json per_world = nlohmann::json::array();
  for (std::size_t wi = 0; wi < names.size(); ++wi)
  {
    sp::World world;
    if (args.has("worlds"))
    {
      if (!sp::readWorld(names[wi], &world, &error))
      {
        return bad(error);
      }
    }
    else if (!sp::generateWorld(sp::WorldConfig(), static_cast<uint64_t>(a + static_cast<long long>(wi)), &world,
                                &error))
    {
      return bad(names[wi] + ": " + error);
    }
    static_cast<void>(sp::addFurnitureObjects(furniture_objects, &world, nullptr, &error));  // kinds checked above
    // Segmentation.
    sp::OccupancyGridInput grid;
    grid.free = world.occupancy == sp::OCCUPANCY_FREE;
    grid.resolution = world.resolution;
    grid.origin_x = world.origin_x;
    grid.origin_y = world.origin_y;
    sp::SegmentationConfig sc;
    const cv::Mat truth = truthRooms(world);
    sp::RoomSegmentation seg;
    if (seg_name == "truth")
    {
      seg = sp::RoomSegmentation::fromLabels(truth, grid, sc);
    }
    else
    {
      sc.method = method;
      std::vector<sp::DoorSegment> doors;
      if (method == sp::SegmentationMethod::kDoors)
      {
        for (const auto& d : world.doors)
        {
          const double lx = -std::sin(d.yaw) * 0.5 * d.width, ly = std::cos(d.yaw) * 0.5 * d.width;
          doors.push_back(sp::DoorSegment{d.x - lx, d.y - ly, d.x + lx, d.y + ly});
        }
      }
      if (!sp::segmentRooms(grid, sc, doors, cv::Mat(), &seg, &error))
      {
        std::cerr << "evaluate_fusion: " << names[wi] << ": segmentation failed: " << error << "\n";
        return tools::EXIT_FAILURE_OTHER;
      }
    }
    cv::Mat seg_labels = seg.labels().empty() ? truth : seg.labels();
    std::vector<int> corridors;
    for (const auto& r : seg.rooms())
    {
      if (r.is_corridor)
      {
        corridors.push_back(r.id);
      }
    }
    sp::SemanticMap map(masses, fc);
    if (!map.setRooms(seg_labels, corridors, world.resolution, world.origin_x, world.origin_y, 0.0, &error))
    {
      std::cerr << "evaluate_fusion: " << names[wi] << ": " << error << "\n";
      return tools::EXIT_FAILURE_OTHER;
    }
    sp::RunConfig rc;
    rc.duration = duration;
    rc.seed = static_cast<uint64_t>(run_seed);
    rc.camera = true;
    rc.motion.look_around = args.has("look-around");
    sp::RunSimulator sim;
    if (!sim.setup(world, rc, &error))
    {
      return bad(names[wi] + ": " + error);
    }
    FusionSink sink(&map, rc, use_model ? &classifier : nullptr, &world, fc.absence_weight > 0.0);
    if (!sim.run(&sink, &error))
    {
      std::cerr << "evaluate_fusion: " << names[wi] << ": run failed: " << error << "\n";
      return tools::EXIT_FAILURE_OTHER;
    }
    update_seconds += sink.update_seconds;
    updates += sink.updates;
    // Each ground-truth room against the segment overlapping it most.
    std::map<int, std::map<int, int>> overlap;
    for (int r = 0; r < truth.rows; ++r)
    {
      for (int c = 0; c < truth.cols; ++c)
      {
        const int t = truth.at<int32_t>(r, c);
        if (t > 0)
        {
          ++overlap[t][seg_labels.at<int32_t>(r, c)];
        }
      }
    }
    if (args.has("verbose"))
    {
      for (const auto& lm : map.landmarks())
      {
        std::cout << "  instance " << lm.type << " at (" << std::setprecision(3) << lm.x << ", " << lm.y << "), "
                  << lm.sightings << " sightings, segment " << lm.room;
        if (lm.has_sensor)
        {
          std::cout << ", first seen from (" << lm.sensor_x << ", " << lm.sensor_y << ")";
        }
        std::cout << "\n";
      }
    }
    int w_visited = 0, w_correct = 0;
    for (const auto& room : world.rooms)
    {
      const int k = masses.classIndex(room.type);
      if (k < 0)
      {
        ++skipped_classes;
        continue;
      }
      int best_seg = 0, best_n = -1;
      for (const auto& o : overlap[room.id + 1])
      {
        if (o.first > 0 && o.second > best_n)
        {
          best_n = o.second;
          best_seg = o.first;
        }
      }
      const sp::RoomState* st = map.room(best_seg);
      if (sink.visited.count(room.id) == 0u && sink.observed.count(room.id) != 0u)
      {
        ++seen_only;
        continue;
      }
      if (sink.visited.count(room.id) == 0u)
      {
        ++unvisited;
        bool vacuous = true;
        if (st != nullptr)
        {
          for (const auto& t : st->total)
          {
            vacuous = vacuous && t.uh == 1.0;
          }
        }
        unvisited_vacuous += vacuous ? 1 : 0;
        // Where the evidence came from: an instance with no world object of its type within 1 m is the
        // simulated detector's false alarm (seen min_sightings times), not a true object fused across a wall.
        bool false_alarms_only = !vacuous;
        for (const auto& lm : map.landmarks())
        {
          for (const auto& o : world.objects)
          {
            false_alarms_only = false_alarms_only &&
                                !(lm.room == best_seg && o.type == lm.type && std::hypot(o.x - lm.x, o.y - lm.y) < 1.0);
          }
        }
        unvisited_false_alarm_evidence += false_alarms_only ? 1 : 0;
        if (!vacuous && args.has("verbose"))
        {
          std::cout << "  room " << room.id << " (segment " << best_seg << ") " << room.type
                    << ": neither visited nor seen, but has evidence"
                    << (false_alarms_only ? " from false alarms only" : "") << " (see the instances of its segment)\n";
        }
        continue;
      }
      ++w_visited;
      const int label = st != nullptr ? st->label : -1;
      if (args.has("verbose"))
      {
        std::cout << "  room " << room.id << " (segment " << best_seg << ") " << room.type << " -> "
                  << (label >= 0 ? masses.classes[static_cast<std::size_t>(label)] : std::string("unknown"));
        if (st != nullptr)
        {
          std::cout << " (" << st->instances << " instances, " << st->place_samples << " scans; m_h";
          for (std::size_t q = 0; q < m; ++q)
          {
            std::cout << " " << masses.classes[q].substr(0, 4) << "=" << std::setprecision(2) << st->total[q].h;
          }
          std::cout << ")";
        }
        std::cout << "; objects in the world:";
        for (const auto& o : world.objects)
        {
          if (o.room_id == room.id)
          {
            std::cout << " " << o.type << "@" << std::setprecision(2) << o.z << (sink.seen.count(o.id) ? "+" : "-")
                      << "(" << std::setprecision(3) << o.x << "," << o.y << ")";
          }
        }
        std::cout << "\n";
      }
      ++confusion[static_cast<std::size_t>(k)][label >= 0 ? static_cast<std::size_t>(label) : m];
      w_correct += label == k ? 1 : 0;
    }
    visited_rooms += w_visited;
    correct += w_correct;
    per_world.push_back({{"world", names[wi]},
                         {"rooms", world.rooms.size()},
                         {"visited", w_visited},
                         {"correct", w_correct},
                         {"instances", map.counters().fused},
                         {"detections", map.counters().detections}});
    if (!args.has("json"))
    {
      std::cout << "[" << wi + 1 << "/" << names.size() << "] " << names[wi] << ": " << w_correct << "/" << w_visited
                << " visited rooms right (" << world.rooms.size() << " rooms, " << map.counters().detections
                << " detections, " << map.counters().fused << " instances fused)\n";
    }
  }
  const double accuracy = visited_rooms > 0 ? static_cast<double>(correct) / visited_rooms : 0.0;
  nlohmann::json j;
  j["accuracy"] = accuracy;
  j["visited_rooms"] = visited_rooms;
  j["correct"] = correct;
  j["unobserved_rooms"] = unvisited;
  j["seen_not_visited_rooms"] = seen_only;
  j["unvisited_vacuous"] = unvisited_vacuous;
  j["unvisited_false_alarm_evidence"] = unvisited_false_alarm_evidence;
  j["classes"] = masses.classes;
  j["confusion"] = confusion;
  j["mean_update_us"] = updates > 0 ? 1e6 * update_seconds / updates : 0.0;
  j["worlds"] = per_world;
  j["settings"] = {{"segmentation", seg_name},
                   {"rule", args.get("rule")},
                   {"decision", args.get("decision")},
                   {"min_sightings", min_sightings},
                   {"min_object_mass", fc.min_object_mass},
                   {"absence_weight", fc.absence_weight},
                   {"place_model", use_model ? args.get("model") : ""},
                   {"corridor_rules", fc.use_corridor_rules},
                   {"corridor_mass", fc.corridor_mass},
                   {"require_support", fc.require_support},
                   {"area_weight", fc.area_weight},
                   {"sight_line_search", fc.sight_line_search},
                   {"look_around", args.has("look-around")},
                   {"place_class_map", fc.place_class_map.toString()},
                   {"duration", duration}};
  if (args.has("json"))
  {
    std::cout << j.dump() << "\n";
  }
  else
  {
    std::cout << std::fixed << std::setprecision(1) << "visited rooms labelled right: " << correct << "/"
              << visited_rooms << " = " << 100.0 * accuracy << " %\n"
              << "rooms neither visited nor seen with m_uh = 1 for every class: " << unvisited_vacuous << "/"
              << unvisited << " (of the others, evidence from false alarms only: " << unvisited_false_alarm_evidence
              << ")\n"
              << "rooms seen through a door, not visited (not scored): " << seen_only << "\n"
              << "mean object update: " << std::setprecision(2) << j["mean_update_us"].get<double>() << " us\n"
              << "confusion (rows: truth, columns: decided; ? = unknown)\n"
              << std::setw(12) << "";
    for (const auto& c : masses.classes)
    {
      std::cout << std::setw(10) << c.substr(0, 9);
    }
    std::cout << std::setw(10) << "?"
              << "\n";
    for (std::size_t k = 0; k < m; ++k)
    {
      std::cout << std::setw(12) << masses.classes[k];
      for (int v : confusion[k])
      {
        std::cout << std::setw(10) << v;
      }
      std::cout << "\n";
    }
  }
  if (args.has("json-out") && !sp::writeFileAtomic(args.get("json-out"), j.dump(2) + "\n", &error))
  {
    std::cerr << "evaluate_fusion: " << error << "\n";
    return tools::EXIT_FAILURE_OTHER;
  }
  return tools::EXIT_OK;
}
