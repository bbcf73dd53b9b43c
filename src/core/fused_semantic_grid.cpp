// The fused semantic map as the localizer's semantic grid (fused_semantic_grid.h).
#include "semantic_places/core/fused_semantic_grid.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace semantic_places
{
bool FusedRoomGrid::validate(std::string* error) const
{
  const auto fail = [error](const std::string& why)
  {
    if (error)
      *error = why;
    return false;
  };
  if (!(std::isfinite(resolution) && resolution > 0.0) || !std::isfinite(origin_x) || !std::isfinite(origin_y))
    return fail("fused grid: resolution must be > 0 and the origin finite");
  if (width <= 0 || height <= 0)
    return fail("fused grid: empty (width or height 0)");
  if (classes.empty())
    return fail("fused grid: no classes");
  if (room_ids.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height))
    return fail("fused grid: room_ids has " + std::to_string(room_ids.size()) + " cells, width * height is " +
                std::to_string(static_cast<std::size_t>(width) * static_cast<std::size_t>(height)));
  if (probabilities.size() != rooms() * classes.size())
    return fail("fused grid: probabilities has " + std::to_string(probabilities.size()) +
                " values, rooms * classes is " + std::to_string(rooms() * classes.size()));
  for (float p : probabilities)
    if (!std::isfinite(p) || p < 0.0f)
      return fail("fused grid: a probability is negative or not finite");
  for (uint16_t id : room_ids)
    if (id > rooms())
      return fail("fused grid: room id " + std::to_string(id) + " beyond the " + std::to_string(rooms()) + " rooms");
  return true;
}

std::vector<int> modelClassOf(const std::vector<std::string>& fusion_classes,
                              const std::vector<std::string>& model_classes,
                              const std::map<std::string, std::string>& class_map)
{
  std::vector<int> out;
  out.reserve(fusion_classes.size());
  for (const std::string& name : fusion_classes)
  {
    const auto renamed = class_map.find(name);
    const std::string& target = renamed == class_map.end() ? name : renamed->second;
    const auto it = std::find(model_classes.begin(), model_classes.end(), target);
    out.push_back(it == model_classes.end() ? -1 : static_cast<int>(it - model_classes.begin()));
  }
  return out;
}

std::vector<double> modelDistribution(const float* betp, const std::vector<int>& model_class_of,
                                      std::size_t num_model_classes)
{
  std::vector<double> w(num_model_classes, 0.0);
  if (num_model_classes == 0)
    return w;
  double unmapped = 0.0;
  for (std::size_t k = 0; k < model_class_of.size(); ++k)
  {
    const double p = std::isfinite(betp[k]) && betp[k] > 0.0f ? static_cast<double>(betp[k]) : 0.0;
    const int c = model_class_of[k];
    if (c >= 0 && static_cast<std::size_t>(c) < num_model_classes)
      w[static_cast<std::size_t>(c)] += p;  // sum over k with g(k) = c
    else
      unmapped += p;
  }
  double sum = 0.0;
  for (double& v : w)
  {
    v += unmapped / static_cast<double>(num_model_classes);  // classes the classifier does not know: spread evenly
    sum += v;
  }
  for (double& v : w)
    v = sum > 0.0 ? v / sum : 1.0 / static_cast<double>(num_model_classes);
  return w;
}

bool fusedToSemanticLayer(const FusedRoomGrid& fused, const GridGeometry& target,
                          const std::vector<std::string>& model_classes,
                          const std::map<std::string, std::string>& class_map, SemanticLayer* layer, std::string* error)
{
  if (!fused.validate(error))
    return false;
  if (target.width <= 0 || target.height <= 0 || !(std::isfinite(target.resolution) && target.resolution > 0.0) ||
      !std::isfinite(target.origin_x) || !std::isfinite(target.origin_y))
  {
    if (error)
      *error = "target grid: empty, or resolution not > 0, or origin not finite";
    return false;
  }
  if (model_classes.empty())
  {
    if (error)
      *error = "target grid: the observation model has no classes";
    return false;
  }
  const std::size_t k_model = model_classes.size();
  const std::size_t k_fused = fused.classes.size();
  const std::vector<int> g = modelClassOf(fused.classes, model_classes, class_map);
  SemanticLayer out;
  // One row per observed room; -1 for the others.
  std::vector<int32_t> row_of_room(fused.rooms() + 1, -1);
  for (std::size_t r = 0; r < fused.rooms(); ++r)
  {
    if (!fused.observed[r])
    {
      ++out.rooms_unknown;
      continue;
    }
    const std::vector<double> w = modelDistribution(&fused.probabilities[r * k_fused], g, k_model);
    row_of_room[r + 1] = static_cast<int32_t>(out.distributions.size() / k_model);
    out.distributions.insert(out.distributions.end(), w.begin(), w.end());
    ++out.rooms_applied;
  }
  const std::size_t n = static_cast<std::size_t>(target.width) * static_cast<std::size_t>(target.height);
  out.cell_distribution.assign(n, -1);
  const bool same = target.width == fused.width && target.height == fused.height &&
                    std::abs(target.resolution - fused.resolution) < 1e-9 &&
                    std::abs(target.origin_x - fused.origin_x) < 1e-6 &&
                    std::abs(target.origin_y - fused.origin_y) < 1e-6;
  for (int cy = 0; cy < target.height; ++cy)
  {
    int fy = cy;
    if (!same)
      fy = static_cast<int>(
          std::floor((target.origin_y + (cy + 0.5) * target.resolution - fused.origin_y) / fused.resolution));
    if (fy < 0 || fy >= fused.height)
      continue;
    for (int cx = 0; cx < target.width; ++cx)
    {
      int fx = cx;
      if (!same)
        fx = static_cast<int>(
            std::floor((target.origin_x + (cx + 0.5) * target.resolution - fused.origin_x) / fused.resolution));
      if (fx < 0 || fx >= fused.width)
        continue;
      const uint16_t id = fused.room_ids[static_cast<std::size_t>(fy) * fused.width + fx];
      const int32_t row = row_of_room[id];
      if (row < 0)
        continue;
      out.cell_distribution[static_cast<std::size_t>(cy) * target.width + cx] = row;
      ++out.labelled_cells;
    }
  }
  *layer = std::move(out);
  return true;
}

}  // namespace semantic_places
