/**
 * @file semantic_map.cpp
 * @brief Room labelling by Dempster-Shafer fusion (Siemiatkowska et al. Eq. 5-13) with grid layers.
 */
#include "semantic_places/core/semantic_map.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>

#include "semantic_places/core/atomic_file.h"

namespace semantic_places
{
namespace
{
int8_t percent(double p)
{
  const long v = std::lround(100.0 * std::min(1.0, std::max(0.0, p)));
  return static_cast<int8_t>(v);
}

std::string num(double v)
{
  std::ostringstream os;
  os.precision(9);
  os << v;
  return os.str();
}
}  // namespace

bool parseFusionDecision(const std::string& text, FusionDecision* decision)
{
  if (text == "belief")
  {
    *decision = FusionDecision::BELIEF;
  }
  else if (text == "pignistic")
  {
    *decision = FusionDecision::PIGNISTIC;
  }
  else if (text == "full_frame")
  {
    *decision = FusionDecision::FULL_FRAME;
  }
  else
  {
    return false;
  }
  return true;
}

std::string fusionDecisionName(FusionDecision decision)
{
  switch (decision)
  {
    case FusionDecision::PIGNISTIC:
      return "pignistic";
    case FusionDecision::FULL_FRAME:
      return "full_frame";
    default:
      return "belief";
  }
}

bool FusionConfig::validate(std::string* error) const
{
  auto bad = [error](const std::string& why)
  {
    *error = why;
    return false;
  };
  if (!(min_belief >= 0.0 && min_belief <= 1.0))
  {
    return bad("min_belief must be in [0, 1]");
  }
  if (!(min_object_mass >= 0.0 && min_object_mass <= 1.0))
  {
    return bad("min_object_mass must be in [0, 1]");
  }
  if (!(min_score >= 0.0 && min_score <= 1.0))
  {
    return bad("min_score must be in [0, 1]");
  }
  if (!(association_radius >= 0.0) || !std::isfinite(association_radius))
  {
    return bad("association_radius must be finite and >= 0 (m)");
  }
  if (min_sightings < 1)
  {
    return bad("min_sightings must be >= 1");
  }
  if (!(absence_weight >= 0.0 && absence_weight <= 1.0))
  {
    return bad("absence_weight must be in [0, 1] (0: off)");
  }
  if (!(area_weight >= 0.0 && area_weight <= 1.0))
  {
    return bad("area_weight must be in [0, 1] (0: off)");
  }
  if (!(wall_margin >= 0.0) || !std::isfinite(wall_margin))
  {
    return bad("wall_margin must be finite and >= 0 (m)");
  }
  if (!(sight_line_search >= 0.0) || !(sight_line_search <= 10.0))
  {
    return bad("sight_line_search must be in [0, 10] (m)");
  }
  if (!(snap_radius >= 0.0) || !(snap_radius <= 10.0))
  {
    return bad("snap_radius must be in [0, 10] (m)");
  }
  if (!(place_weight >= 0.0 && place_weight < 1.0))
  {
    return bad("place_weight must be in [0, 1)");
  }
  if (!(place_n0 >= 0.0) || !std::isfinite(place_n0))
  {
    return bad("place_n0 must be finite and >= 0");
  }
  if (!(corridor_mass >= 0.0 && corridor_mass < 1.0))
  {
    return bad("corridor_mass must be in [0, 1)");
  }
  if (max_place_samples < 1)
  {
    return bad("max_place_samples must be >= 1");
  }
  return true;
}

DirtyRect DirtyRect::unite(const DirtyRect& o) const
{
  if (empty())
  {
    return o;
  }
  if (o.empty())
  {
    return *this;
  }
  DirtyRect r;
  r.x = std::min(x, o.x);
  r.y = std::min(y, o.y);
  r.width = std::max(x + width, o.x + o.width) - r.x;
  r.height = std::max(y + height, o.y + o.height) - r.y;
  return r;
}

SemanticMap::SemanticMap(const MassTable& masses, const FusionConfig& config) : masses_(masses), config_(config)
{
  std::string error;
  if (!config_.validate(&error))
  {
    throw std::invalid_argument("FusionConfig: " + error);
  }
  if (masses_.classes.empty() || masses_.classes.size() > 31)
  {
    throw std::invalid_argument("SemanticMap: the mass table needs 1..31 classes");
  }
  for (auto it = masses_.objects.begin(); it != masses_.objects.end();)
  {
    it->second.per_class.resize(masses_.classes.size(), BinaryMass::vacuous());
    double largest = 0.0;
    for (const BinaryMass& b : it->second.per_class)
    {
      largest = std::max(largest, std::max(b.h, b.nh));
    }
    // Near-uninformative types (e.g. a person, seen everywhere) are dropped when asked (not in the paper).
    it = largest < config_.min_object_mass ? masses_.objects.erase(it) : std::next(it);
  }
  for (const auto& c : masses_.classes)
  {
    const auto it = masses_.places.find(c);
    prior_.push_back(it == masses_.places.end() ? 0.0 : it->second);
  }
}

void SemanticMap::resetRoom(RoomState* room) const
{
  const std::size_t m = masses_.classes.size();
  room->objects.assign(m, BinaryMass::vacuous());
  room->place.assign(m, BinaryMass::vacuous());
  room->corridor.assign(m, BinaryMass::vacuous());
  room->absence.assign(m, BinaryMass::vacuous());
  room->size.assign(m, BinaryMass::vacuous());
  room->fused_types.clear();
  room->total.assign(m, BinaryMass::vacuous());
  room->conflict.assign(m, 0.0);
  room->label = -1;
  room->label_score = 0.0;
  room->instances = 0;
  room->place_samples = 0;
  room->place_sum.assign(place_classes_.size(), 0.0);
}

bool SemanticMap::setRooms(const cv::Mat& labels, const std::vector<int>& corridor_ids, double resolution,
                           double origin_x, double origin_y, double origin_yaw, std::string* error)
{
  if (labels.empty() || labels.type() != CV_32SC1)
  {
    *error = "the room image must be a non-empty CV_32SC1 image";
    return false;
  }
  if (!(resolution > 0.0) || !std::isfinite(resolution) || !std::isfinite(origin_x) || !std::isfinite(origin_y) ||
      !std::isfinite(origin_yaw))
  {
    *error = "the resolution must be > 0 and the origin finite";
    return false;
  }
  labels_ = labels.clone();
  width_ = labels.cols;
  height_ = labels.rows;
  resolution_ = resolution;
  origin_x_ = origin_x;
  origin_y_ = origin_y;
  origin_yaw_ = origin_yaw;
  cos_yaw_ = std::cos(origin_yaw);
  sin_yaw_ = std::sin(origin_yaw);
  rooms_.clear();
  spans_.clear();
  seen_ = cv::Mat::zeros(labels.rows, labels.cols, CV_8UC1);
  room_cells_.clear();
  seen_cells_.clear();
  coverage_used_.clear();
  const std::size_t cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  layers_.assign(masses_.classes.size() * 3, std::vector<int8_t>(cells, -1));
  std::map<int, cv::Vec2d> sums;
  std::map<int, std::size_t> counts;
  for (int r = 0; r < height_; ++r)
  {
    const int32_t* row = labels_.ptr<int32_t>(r);
    const int j = height_ - 1 - r;  // layer row (OccupancyGrid order)
    int c = 0;
    while (c < width_)
    {
      const int id = row[c];
      int e = c + 1;
      while (e < width_ && row[e] == id)
      {
        ++e;
      }
      if (id > 0)
      {
        spans_[id].push_back(cv::Vec3i(j, c, e));
        auto it = rooms_.find(id);
        if (it == rooms_.end())
        {
          RoomState s;
          s.id = id;
          s.bbox = cv::Rect(c, j, e - c, 1);
          it = rooms_.emplace(id, s).first;
        }
        else
        {
          it->second.bbox |= cv::Rect(c, j, e - c, 1);
        }
        sums[id] += cv::Vec2d((c + e) * 0.5 * (e - c), (j + 0.5) * (e - c));
        counts[id] += static_cast<std::size_t>(e - c);
      }
      c = e;
    }
  }
  for (auto& r : rooms_)
  {
    resetRoom(&r.second);
    r.second.is_corridor = std::find(corridor_ids.begin(), corridor_ids.end(), r.first) != corridor_ids.end();
    const double gx = sums[r.first][0] / counts[r.first] * resolution_;
    const double gy = sums[r.first][1] / counts[r.first] * resolution_;
    r.second.centroid_x = origin_x_ + cos_yaw_ * gx - sin_yaw_ * gy;
    r.second.centroid_y = origin_y_ + sin_yaw_ * gx + cos_yaw_ * gy;
    room_cells_[r.first] = counts[r.first];
    // Floor area as the smallest rectangle around the cells (the training rooms' areas are their wall-to-wall
    // interiors; furniture along a wall removes free cells but not the rectangle).
    std::vector<cv::Point2f> corners;
    for (const auto& span : spans_[r.first])
    {
      for (const int row : {span[0], span[0] + 1})
      {
        corners.emplace_back(static_cast<float>(span[1]), static_cast<float>(row));
        corners.emplace_back(static_cast<float>(span[2]), static_cast<float>(row));
      }
    }
    r.second.area = static_cast<double>(cv::minAreaRect(corners).size.area()) * resolution_ * resolution_;
  }
  refuseAll();
  return true;
}

int SemanticMap::roomAt(double x, double y) const
{
  if (width_ == 0)
  {
    return 0;
  }
  const double dx = x - origin_x_;
  const double dy = y - origin_y_;
  const double gx = cos_yaw_ * dx + sin_yaw_ * dy;
  const double gy = -sin_yaw_ * dx + cos_yaw_ * dy;
  const double c = std::floor(gx / resolution_);
  const double j = std::floor(gy / resolution_);
  if (!(c >= 0.0 && c < width_ && j >= 0.0 && j < height_))
  {
    return 0;
  }
  return labels_.at<int32_t>(height_ - 1 - static_cast<int>(j), static_cast<int>(c));
}

const RoomState* SemanticMap::room(int id) const
{
  const auto it = rooms_.find(id);
  return it == rooms_.end() ? nullptr : &it->second;
}

int SemanticMap::roomOfObject(double x, double y, bool has_sensor, double sx, double sy) const
{
  const double dx = x - sx;
  const double dy = y - sy;
  const double d = has_sensor ? std::hypot(dx, dy) : 0.0;
  // The first room cell on the line of sight back towards the camera, from t0 up to sight_line_search from the
  // object (0: none). The camera saw the object, so that is the room it stands in.
  auto alongSightLine = [&](double t0)
  {
    if (!(d > 1e-6) || !(config_.sight_line_search > 0.0))
    {
      return 0;
    }
    const double reach = std::min(config_.sight_line_search, d);
    const double step = 0.5 * resolution_;
    for (double t = t0 + step; t <= reach; t += step)
    {
      const int on_line = roomAt(x - dx / d * t, y - dy / d * t);
      if (on_line > 0)
      {
        return on_line;
      }
    }
    return 0;
  };
  if (d > 1e-6 && config_.wall_margin > 0.0)
  {
    // Range noise puts an object on a wall behind it: look a little back towards the camera first.
    const double back = std::min(config_.wall_margin, d);
    const int id = roomAt(x - dx / d * back, y - dy / d * back);
    if (id > 0)
    {
      return id;
    }
    // In front of the object is a wall or furniture (a bench 0.9 m deep: its cells are no room's). The estimate's
    // own cell may be the neighbour's behind the thin wall at the back of the bench, so the line of sight comes
    // first.
    const int on_line = alongSightLine(back);
    if (on_line > 0)
    {
      return on_line;
    }
  }
  const int id = roomAt(x, y);
  if (id > 0)
  {
    return id;
  }
  if (!(config_.wall_margin > 0.0))
  {
    const int on_line = alongSightLine(0.0);
    if (on_line > 0)
    {
      return on_line;
    }
  }
  if (config_.snap_radius <= 0.0)
  {
    return 0;
  }
  // Nearest room cell within snap_radius.
  const int n = static_cast<int>(std::ceil(config_.snap_radius / resolution_));
  double best = config_.snap_radius * config_.snap_radius;
  int best_id = 0;
  for (int dj = -n; dj <= n; ++dj)
  {
    for (int di = -n; di <= n; ++di)
    {
      const double ox = di * resolution_;
      const double oy = dj * resolution_;
      const double d2 = ox * ox + oy * oy;
      if (d2 <= best)
      {
        const int r = roomAt(x + ox, y + oy);
        if (r > 0 && (d2 < best || best_id == 0))
        {
          best = d2;
          best_id = r;
        }
      }
    }
  }
  return best_id;
}

void SemanticMap::fuseLandmark(Landmark* lm)
{
  const ObjectMasses* om = masses_.find(lm->type);
  lm->room = roomOfObject(lm->x, lm->y, lm->has_sensor, lm->sensor_x, lm->sensor_y);
  if (om == nullptr || lm->room <= 0)
  {
    ++counters_.outside_rooms;
    lm->room = 0;
    return;
  }
  RoomState& room = rooms_.at(lm->room);
  for (std::size_t k = 0; k < masses_.classes.size(); ++k)
  {
    double conflict = 0.0;
    room.objects[k] = combine(config_.rule, room.objects[k], om->per_class[k], &conflict);  // Eq. 5-9
    room.conflict[k] = std::max(room.conflict[k], conflict);
  }
  ++room.instances;
  ++counters_.fused;
  if (std::find(room.fused_types.begin(), room.fused_types.end(), lm->type) == room.fused_types.end())
  {
    room.fused_types.push_back(lm->type);
  }
}

bool SemanticMap::accumulatePlace(const PlaceSample& s, int* room_id)
{
  const int id = roomAt(s.x, s.y);
  *room_id = id;
  if (id <= 0)
  {
    return false;
  }
  RoomState& room = rooms_.at(id);
  room.place_sum.resize(place_classes_.size(), 0.0);
  for (std::size_t j = 0; j < s.p.size() && j < room.place_sum.size(); ++j)
  {
    room.place_sum[j] += s.p[j];
  }
  ++room.place_samples;
  return true;
}

void SemanticMap::updateRoom(RoomState* room)
{
  const std::size_t m = masses_.classes.size();
  // Place classifier evidence from the mean probabilities of the room's scans (recomputed, not fused per scan).
  room->place.assign(m, BinaryMass::vacuous());
  if (config_.use_place && room->place_samples > 0)
  {
    const double n = room->place_samples;
    const double w = config_.place_weight * n / (n + config_.place_n0);
    // The classifier class covering each fusion class: its place_class_map target when the classifier has that
    // class, else the class's own name (so one map serves a coarse and a fine classifier); npos when neither.
    std::vector<std::size_t> cover(m, std::string::npos);
    for (std::size_t k = 0; k < m; ++k)
    {
      for (const std::string& name : {config_.place_class_map.apply(masses_.classes[k]), masses_.classes[k]})
      {
        const auto j = std::find(place_classes_.begin(), place_classes_.end(), name);
        if (j != place_classes_.end())
        {
          cover[k] = static_cast<std::size_t>(j - place_classes_.begin());
          break;
        }
      }
    }
    for (std::size_t k = 0; k < m; ++k)
    {
      const std::size_t j = cover[k];
      if (j == std::string::npos)
      {
        continue;  // no classifier class covers k: no evidence
      }
      const double p = room->place_sum[j] / n;
      // fusion classes covered by the same classifier class
      const auto sharing = static_cast<std::size_t>(std::count(cover.begin(), cover.end(), j));
      // A singleton focal set {k} supports k; a coarse one {k, ...} only its complement speaks (against k).
      room->place[k] = sharing == 1 ? BinaryMass{w * p, w * (1.0 - p), 1.0 - w}
                                    : BinaryMass{0.0, w * (1.0 - p), 1.0 - w * (1.0 - p)};
    }
  }
  // Corridor rules, only for observed rooms.
  room->corridor.assign(m, BinaryMass::vacuous());
  const int corridor_k = masses_.classIndex("corridor");
  if (config_.use_corridor_rules && room->observed() && corridor_k >= 0)
  {
    const double c = config_.corridor_mass;
    for (std::size_t k = 0; k < m; ++k)
    {
      if (static_cast<int>(k) == corridor_k)
      {
        room->corridor[k] = room->is_corridor ? BinaryMass{c, 0.0, 1.0 - c} : BinaryMass{0.0, c, 1.0 - c};
      }
      else if (room->is_corridor)
      {
        room->corridor[k] = BinaryMass{0.0, c, 1.0 - c};
      }
    }
  }
  // Absence of objects (our addition): (0, w q m_h(i, k), 1 - w q m_h(i, k)) per absent type i, Eq. 5-9 over i.
  room->absence.assign(m, BinaryMass::vacuous());
  const double wq = config_.absence_weight * room->coverage;
  if (wq > 0.0 && room->observed())
  {
    for (const auto& [type, om] : masses_.objects)
    {
      if (std::find(room->fused_types.begin(), room->fused_types.end(), type) != room->fused_types.end())
      {
        continue;
      }
      for (std::size_t k = 0; k < m; ++k)
      {
        const double x = wq * om.per_class[k].h;
        if (x > 0.0)
        {
          room->absence[k] = combine(config_.rule, room->absence[k], BinaryMass{0.0, x, 1.0 - x}, nullptr);
        }
      }
    }
  }
  // Room area (our addition): the learned masses of the room's area bin, discounted by area_weight.
  room->size.assign(m, BinaryMass::vacuous());
  if (config_.area_weight > 0.0 && !masses_.area.empty() && room->observed() && !room->is_corridor)
  {
    const auto& bin = masses_.area.per_bin[masses_.area.bin(room->area)];
    for (std::size_t k = 0; k < m && k < bin.size(); ++k)
    {
      room->size[k] = discount(bin[k], config_.area_weight);
    }
  }
  coverage_used_[room->id] = room->coverage;
  for (std::size_t k = 0; k < m; ++k)
  {
    double k1 = 0.0, k2 = 0.0, k3 = 0.0, k4 = 0.0;
    const BinaryMass a = combine(config_.rule, room->objects[k], room->place[k], &k1);
    const BinaryMass b = combine(config_.rule, a, room->corridor[k], &k2);
    const BinaryMass c = combine(config_.rule, b, room->absence[k], &k3);
    room->total[k] = combine(config_.rule, c, room->size[k], &k4);
    room->conflict[k] = std::max(room->conflict[k], std::max(std::max(k1, k2), std::max(k3, k4)));
  }
  // Decision.
  room->label = -1;
  room->label_score = 0.0;
  bool any = false;
  for (const auto& t : room->total)
  {
    any = any || t.h > 0.0 || t.nh > 0.0;
  }
  if (!any)
  {
    return;
  }
  std::vector<double> score(m, 0.0);
  if (config_.decision == FusionDecision::FULL_FRAME)
  {
    score = FrameMass::fromBinary(room->total).pignistic();
  }
  for (std::size_t k = 0; k < m; ++k)
  {
    if (config_.decision == FusionDecision::BELIEF)
    {
      score[k] = belief(room->total[k]);
    }
    else if (config_.decision == FusionDecision::PIGNISTIC)
    {
      score[k] = pignistic(room->total[k]);
    }
  }
  int best = 0;
  for (std::size_t k = 1; k < m; ++k)
  {
    const double d = score[k] - score[static_cast<std::size_t>(best)];
    const double dp = pignistic(room->total[k]) - pignistic(room->total[static_cast<std::size_t>(best)]);
    if (d > 1e-12 || (std::fabs(d) <= 1e-12 && (dp > 1e-12 || (std::fabs(dp) <= 1e-12 && prior_[k] > prior_[best]))))
    {
      best = static_cast<int>(k);
    }
  }
  if (config_.decision == FusionDecision::BELIEF && score[static_cast<std::size_t>(best)] < config_.min_belief)
  {
    return;
  }
  const BinaryMass& chosen = room->total[static_cast<std::size_t>(best)];
  if (config_.require_support && config_.decision != FusionDecision::FULL_FRAME && !(chosen.h > chosen.nh))
  {
    return;  // the evidence speaks against the best class more than for it: unknown
  }
  room->label = best;
  room->label_score = score[static_cast<std::size_t>(best)];
}

DirtyRect SemanticMap::paintRoom(const RoomState& room)
{
  const auto it = spans_.find(room.id);
  if (it == spans_.end())
  {
    return DirtyRect();
  }
  for (std::size_t k = 0; k < masses_.classes.size(); ++k)
  {
    const BinaryMass& t = room.total[k];
    const int8_t values[3] = {percent(belief(t)), percent(plausibility(t)), percent(t.uh)};
    for (int kind = 0; kind < 3; ++kind)
    {
      int8_t* data = layers_[k * 3 + static_cast<std::size_t>(kind)].data();
      for (const cv::Vec3i& s : it->second)
      {
        int8_t* row = data + static_cast<std::size_t>(s[0]) * static_cast<std::size_t>(width_);
        std::fill(row + s[1], row + s[2], values[kind]);
      }
    }
  }
  return DirtyRect{room.bbox.x, room.bbox.y, room.bbox.width, room.bbox.height};
}

DirtyRect SemanticMap::addObject(const ObjectObservation& o)
{
  ++counters_.detections;
  if (!(o.score >= config_.min_score) || !std::isfinite(o.x) || !std::isfinite(o.y))
  {
    ++counters_.low_score;
    return DirtyRect();
  }
  if (masses_.find(o.type) == nullptr)
  {
    ++counters_.unknown_type;
    return DirtyRect();
  }
  std::vector<std::size_t>& same = landmarks_by_type_[o.type];
  const double r2 = config_.association_radius * config_.association_radius;
  Landmark* lm = nullptr;
  double best = r2;
  for (std::size_t i : same)
  {
    const double d2 = std::pow(landmarks_[i].x - o.x, 2) + std::pow(landmarks_[i].y - o.y, 2);
    if (d2 <= best)
    {
      best = d2;
      lm = &landmarks_[i];
    }
  }
  if (lm == nullptr)
  {
    Landmark n;
    n.type = o.type;
    n.x = o.x;
    n.y = o.y;
    n.has_sensor = o.has_sensor;
    n.sensor_x = o.has_sensor ? o.sensor_x : o.x;
    n.sensor_y = o.has_sensor ? o.sensor_y : o.y;
    same.push_back(landmarks_.size());
    landmarks_.push_back(n);
    lm = &landmarks_.back();
    ++counters_.instances;
  }
  else
  {
    lm->x += (o.x - lm->x) / (lm->sightings + 1);
    lm->y += (o.y - lm->y) / (lm->sightings + 1);
  }
  ++lm->sightings;
  lm->score = std::max(lm->score, o.score);
  if (lm->sightings != config_.min_sightings || width_ == 0)
  {
    return DirtyRect();
  }
  fuseLandmark(lm);
  if (lm->room <= 0)
  {
    return DirtyRect();
  }
  RoomState& room = rooms_.at(lm->room);
  updateRoom(&room);
  return paintRoom(room);
}

DirtyRect SemanticMap::addCameraView(double x, double y, double yaw, double hfov, double min_range, double max_range)
{
  if (width_ == 0 || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw) || !(hfov > 0.0) ||
      !(max_range > min_range) || !std::isfinite(max_range))
  {
    return DirtyRect();
  }
  const int id = roomAt(x, y);
  if (id <= 0)
  {
    return DirtyRect();
  }
  // Rays every half cell of arc at max_range, marching half a cell at a time until the room ends.
  const double step = 0.5 * resolution_;
  const int rays = std::max(2, static_cast<int>(std::ceil(hfov * max_range / step)) + 1);
  std::size_t& seen = seen_cells_[id];
  for (int i = 0; i < rays; ++i)
  {
    const double a = yaw - 0.5 * hfov + hfov * i / (rays - 1);
    const double ca = std::cos(a), sa = std::sin(a);
    for (double d = 0.0; d <= max_range; d += step)
    {
      const double px = x + d * ca, py = y + d * sa;
      const double dx = px - origin_x_, dy = py - origin_y_;
      const double c = std::floor((cos_yaw_ * dx + sin_yaw_ * dy) / resolution_);
      const double j = std::floor((-sin_yaw_ * dx + cos_yaw_ * dy) / resolution_);
      if (!(c >= 0.0 && c < width_ && j >= 0.0 && j < height_))
      {
        break;
      }
      const int r = height_ - 1 - static_cast<int>(j);
      if (labels_.at<int32_t>(r, static_cast<int>(c)) != id)
      {
        break;  // a wall, a door or another room
      }
      uint8_t& s = seen_.at<uint8_t>(r, static_cast<int>(c));
      if (d >= min_range && s == 0)
      {
        s = 1;
        ++seen;
      }
    }
  }
  RoomState& room = rooms_.at(id);
  room.coverage = static_cast<double>(seen) / static_cast<double>(std::max<std::size_t>(1, room_cells_[id]));
  if (config_.absence_weight <= 0.0 || !room.observed() || room.coverage - coverage_used_[id] < 0.01)
  {
    return DirtyRect();
  }
  updateRoom(&room);
  return paintRoom(room);
}

DirtyRect SemanticMap::addPlace(const PlaceEvidence& o)
{
  if (o.classes.empty() || o.classes.size() != o.probabilities.size() || !std::isfinite(o.x) || !std::isfinite(o.y))
  {
    ++counters_.place_rejected;
    return DirtyRect();
  }
  if (place_classes_.empty())
  {
    place_classes_ = o.classes;
    for (auto& r : rooms_)
    {
      r.second.place_sum.assign(place_classes_.size(), 0.0);
    }
  }
  if (o.classes != place_classes_)
  {
    ++counters_.place_rejected;
    return DirtyRect();
  }
  const std::size_t top = static_cast<std::size_t>(std::max_element(o.probabilities.begin(), o.probabilities.end()) -
                                                   o.probabilities.begin());
  if (std::find(config_.place_ignore.begin(), config_.place_ignore.end(), o.classes[top]) != config_.place_ignore.end())
  {
    ++counters_.place_rejected;
    return DirtyRect();
  }
  ++counters_.place_samples;
  PlaceSample s{o.x, o.y, o.probabilities};
  if (place_samples_.size() >= config_.max_place_samples)
  {
    place_samples_.erase(place_samples_.begin());
  }
  place_samples_.push_back(s);
  if (width_ == 0 || !config_.use_place)
  {
    return DirtyRect();
  }
  int id = 0;
  if (!accumulatePlace(s, &id))
  {
    ++counters_.place_rejected;
    return DirtyRect();
  }
  RoomState& room = rooms_.at(id);
  const int old_label = room.label;
  const std::vector<BinaryMass> old_total = room.total;
  updateRoom(&room);
  // Repaint only when a layer value changes (percent resolution).
  bool changed = room.label != old_label;
  for (std::size_t k = 0; k < room.total.size() && !changed; ++k)
  {
    changed = percent(room.total[k].h) != percent(old_total[k].h) ||
              percent(room.total[k].uh) != percent(old_total[k].uh) ||
              percent(plausibility(room.total[k])) != percent(plausibility(old_total[k]));
  }
  return changed ? paintRoom(room) : DirtyRect();
}

void SemanticMap::refuseAll()
{
  for (auto& r : rooms_)
  {
    resetRoom(&r.second);
  }
  if (width_ == 0)
  {
    return;
  }
  for (auto& lm : landmarks_)
  {
    if (lm.sightings >= config_.min_sightings)
    {
      fuseLandmark(&lm);
    }
  }
  if (config_.use_place)
  {
    for (const auto& s : place_samples_)
    {
      int id = 0;
      accumulatePlace(s, &id);
    }
  }
  for (auto& r : rooms_)
  {
    updateRoom(&r.second);
    paintRoom(r.second);
  }
}

const std::vector<int8_t>& SemanticMap::layer(int class_index, LayerKind kind) const
{
  return layers_.at(static_cast<std::size_t>(class_index) * 3 + static_cast<std::size_t>(kind));
}

void SemanticMap::copyRect(int class_index, LayerKind kind, const DirtyRect& rect, std::vector<int8_t>* out) const
{
  const std::vector<int8_t>& l = layer(class_index, kind);
  out->resize(static_cast<std::size_t>(rect.width) * static_cast<std::size_t>(rect.height));
  for (int j = 0; j < rect.height; ++j)
  {
    const int8_t* src = l.data() + static_cast<std::size_t>(rect.y + j) * width_ + rect.x;
    std::copy(src, src + rect.width, out->data() + static_cast<std::size_t>(j) * rect.width);
  }
}

DirtyRect SemanticMap::fullRect() const
{
  return DirtyRect{0, 0, width_, height_};
}

std::vector<cv::Rect> SemanticMap::roomRects(int id) const
{
  std::vector<cv::Rect> out;
  const auto it = spans_.find(id);
  if (it == spans_.end())
  {
    return out;
  }
  // Spans are in increasing layer row order within each image row scan (rows descending); merge by (c0, c1).
  std::map<std::pair<int, int>, std::size_t> open;  // (c0, c1) -> index in out of the rectangle ending last row
  std::vector<cv::Vec3i> spans = it->second;
  std::sort(spans.begin(), spans.end(),
            [](const cv::Vec3i& a, const cv::Vec3i& b) { return a[0] != b[0] ? a[0] < b[0] : a[1] < b[1]; });
  for (const cv::Vec3i& s : spans)
  {
    const auto key = std::make_pair(s[1], s[2]);
    const auto o = open.find(key);
    if (o != open.end() && out[o->second].y + out[o->second].height == s[0])
    {
      ++out[o->second].height;
    }
    else
    {
      open[key] = out.size();
      out.emplace_back(s[1], s[0], s[2] - s[1], 1);
    }
  }
  return out;
}

void SemanticMap::clear()
{
  landmarks_.clear();
  landmarks_by_type_.clear();
  place_samples_.clear();
  place_classes_.clear();
  counters_ = FusionCounters();
  refuseAll();
}

bool SemanticMap::save(const std::string& path, std::string* error) const
{
  std::ostringstream os;
  os << "# Semantic map of the SemanticFusion nodelet: the evidence (object instances and place-classifier samples,\n"
        "# map frame, m) from which the rooms are re-fused after loading, and the rooms' states (for reading).\n";
  os << "format: semantic_places/semantic_map\nformat_version: 1\n";
  os << "classes: [";
  for (std::size_t k = 0; k < masses_.classes.size(); ++k)
  {
    os << (k == 0 ? "" : ", ") << masses_.classes[k];
  }
  os << "]\nmasses_source: \"" << masses_.source << "\"\n";
  os << "landmarks:" << (landmarks_.empty() ? " []" : "") << "\n";
  for (const auto& l : landmarks_)
  {
    os << "  - {type: " << l.type << ", x: " << num(l.x) << ", y: " << num(l.y) << ", sightings: " << l.sightings
       << ", score: " << num(l.score) << ", has_sensor: " << (l.has_sensor ? "true" : "false")
       << ", sensor_x: " << num(l.sensor_x) << ", sensor_y: " << num(l.sensor_y) << ", room: " << l.room << "}\n";
  }
  os << "place_classes: [";
  for (std::size_t k = 0; k < place_classes_.size(); ++k)
  {
    os << (k == 0 ? "" : ", ") << place_classes_[k];
  }
  os << "]\n# [x, y, probability per place class]\nplace_samples:" << (place_samples_.empty() ? " []" : "") << "\n";
  for (const auto& s : place_samples_)
  {
    os << "  - [" << num(s.x) << ", " << num(s.y);
    for (double p : s.p)
    {
      os << ", " << num(p);
    }
    os << "]\n";
  }
  os << "# Rooms at save time: label (class or unknown) and [m_h, m_nh, m_uh] per class; not read back.\n";
  os << "rooms:" << (rooms_.empty() ? " []" : "") << "\n";
  for (const auto& r : rooms_)
  {
    os << "  - id: " << r.first << "\n    label: "
       << (r.second.label >= 0 ? masses_.classes[static_cast<std::size_t>(r.second.label)] : "unknown")
       << "\n    corridor_rule: " << (r.second.is_corridor ? "true" : "false")
       << "\n    instances: " << r.second.instances << "\n    place_samples: " << r.second.place_samples
       << "\n    masses: {";
    for (std::size_t k = 0; k < r.second.total.size(); ++k)
    {
      const BinaryMass& t = r.second.total[k];
      os << (k == 0 ? "" : ", ") << masses_.classes[k] << ": [" << num(t.h) << ", " << num(t.nh) << ", " << num(t.uh)
         << "]";
    }
    os << "}\n";
  }
  return writeFileAtomic(path, os.str(), error);
}

bool SemanticMap::load(const std::string& path, std::string* error)
{
  auto fail = [&](const std::string& why)
  {
    *error = path + ": " + why;
    return false;
  };
  std::ifstream in(path);
  if (!in)
  {
    return fail("cannot open");
  }
  std::vector<Landmark> landmarks;
  std::vector<std::string> place_classes;
  std::vector<PlaceSample> samples;
  try
  {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap() || !root["format"] || root["format"].as<std::string>() != "semantic_places/semantic_map")
    {
      return fail("not a semantic_places/semantic_map file (format key)");
    }
    if (!root["format_version"] || root["format_version"].as<int>() != 1)
    {
      return fail("unsupported format_version (expected 1)");
    }
    if (!root["classes"] || root["classes"].as<std::vector<std::string>>() != masses_.classes)
    {
      return fail("classes differ from the mass table's");
    }
    for (const auto& n : root["landmarks"])
    {
      Landmark l;
      l.type = n["type"].as<std::string>();
      l.x = n["x"].as<double>();
      l.y = n["y"].as<double>();
      l.sightings = n["sightings"].as<int>();
      l.score = n["score"].as<double>();
      l.has_sensor = n["has_sensor"] ? n["has_sensor"].as<bool>() : false;
      l.sensor_x = n["sensor_x"] ? n["sensor_x"].as<double>() : l.x;
      l.sensor_y = n["sensor_y"] ? n["sensor_y"].as<double>() : l.y;
      if (!std::isfinite(l.x) || !std::isfinite(l.y) || l.sightings < 1)
      {
        return fail("landmark " + std::to_string(landmarks.size()) + ": bad position or sightings");
      }
      landmarks.push_back(l);
    }
    if (root["place_classes"])
    {
      place_classes = root["place_classes"].as<std::vector<std::string>>();
    }
    for (const auto& n : root["place_samples"])
    {
      const auto v = n.as<std::vector<double>>();
      if (v.size() != place_classes.size() + 2)
      {
        return fail("place sample " + std::to_string(samples.size()) + ": expected [x, y] and one value per class");
      }
      samples.push_back(PlaceSample{v[0], v[1], std::vector<double>(v.begin() + 2, v.end())});
    }
  }
  catch (const YAML::Exception& e)
  {
    return fail(std::string("YAML error: ") + e.what());
  }
  landmarks_ = std::move(landmarks);
  landmarks_by_type_.clear();
  for (std::size_t i = 0; i < landmarks_.size(); ++i)
  {
    landmarks_by_type_[landmarks_[i].type].push_back(i);
  }
  place_classes_ = std::move(place_classes);
  place_samples_ = std::move(samples);
  refuseAll();
  return true;
}

}  // namespace semantic_places
