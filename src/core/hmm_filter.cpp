/**
 * @file hmm_filter.cpp
 * @brief HMM filter of the place label (Rottmann et al. 2005, Eq. 4) and the estimation of its transition model.
 */
#include "semantic_places/core/hmm_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <set>
#include <sstream>

#include "semantic_places/core/class_map.h"
#include "semantic_places/core/labelled_map.h"
#include "semantic_places/core/scan_simulator.h"

namespace semantic_places
{
namespace
{
void setError(std::string* error, const std::string& text)
{
  if (error != nullptr)
  {
    *error = text;
  }
}

bool checkStochastic(const std::vector<double>& m, std::size_t k, const char* name, std::string* error)
{
  if (m.size() != k * k)
  {
    setError(error, std::string(name) + " has " + std::to_string(m.size()) + " entries, " + std::to_string(k) +
                        " classes need " + std::to_string(k * k));
    return false;
  }
  for (std::size_t i = 0; i < k; ++i)
  {
    double sum = 0.0;
    for (std::size_t j = 0; j < k; ++j)
    {
      const double v = m[i * k + j];
      if (!std::isfinite(v) || v < 0.0)
      {
        std::ostringstream s;
        s << name << " row " << i << " column " << j << " is " << v << ", not a probability";
        setError(error, s.str());
        return false;
      }
      sum += v;
    }
    if (std::abs(sum - 1.0) > HMM_ROW_SUM_TOLERANCE)
    {
      std::ostringstream s;
      s.precision(10);
      s << name << " row " << i << " sums to " << sum << ", not 1";
      setError(error, s.str());
      return false;
    }
  }
  return true;
}
/// Per cell (row-major), the index in classes of its class after class_map when it is FREE, labelled with one of
/// classes and has the robot's clearance, else -1: where simulated steps may start and end.
std::vector<int> candidateClasses(const LabelledMap& map, const ScanSimulator& simulator, const ClassMap& class_map,
                                  const std::vector<std::string>& classes, double robot_radius)
{
  std::vector<int> out(static_cast<std::size_t>(map.width()) * static_cast<std::size_t>(map.height()), -1);
  for (int row = 0; row < map.height(); ++row)
  {
    for (int col = 0; col < map.width(); ++col)
    {
      if (map.state(col, row) != CellState::FREE)
      {
        continue;
      }
      const std::string& name = class_map.apply(map.className(col, row));
      const auto it = std::find(classes.begin(), classes.end(), name);
      if (it == classes.end())
      {
        continue;
      }
      double x = 0.0, y = 0.0;
      map.cellToWorld(col, row, &x, &y);
      const double c = simulator.clearance(x, y);
      if (std::isfinite(c) && c >= robot_radius)
      {
        out[static_cast<std::size_t>(row) * static_cast<std::size_t>(map.width()) + static_cast<std::size_t>(col)] =
            static_cast<int>(it - classes.begin());
      }
    }
  }
  return out;
}

/**
 * Shortest 8-connected path from start to goal (cell indices) through cells with allowed[i] >= 0, no corner cutting
 * (a diagonal move needs both orthogonal neighbours allowed); A* with the octile-distance heuristic. Scratch buffers
 * are passed in to be reused across calls. Returns the cells from start to goal, empty when unreachable.
 */
std::vector<std::size_t> shortestPath(const std::vector<int>& allowed, int width, int height, std::size_t start,
                                      std::size_t goal, std::vector<float>* cost, std::vector<int64_t>* parent)
{
  const float inf = std::numeric_limits<float>::infinity();
  cost->assign(allowed.size(), inf);
  parent->assign(allowed.size(), -1);
  const int gc = static_cast<int>(goal % static_cast<std::size_t>(width));
  const int gr = static_cast<int>(goal / static_cast<std::size_t>(width));
  const auto heuristic = [gc, gr](int c, int r)
  {
    const float dx = static_cast<float>(std::abs(c - gc));
    const float dy = static_cast<float>(std::abs(r - gr));
    return std::max(dx, dy) + (static_cast<float>(M_SQRT2) - 1.0f) * std::min(dx, dy);
  };
  using Entry = std::pair<float, std::size_t>;  // (f = g + h, cell)
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  (*cost)[start] = 0.0f;
  open.emplace(heuristic(static_cast<int>(start % static_cast<std::size_t>(width)),
                         static_cast<int>(start / static_cast<std::size_t>(width))),
               start);
  const auto ok = [&](int c, int r)
  { return c >= 0 && r >= 0 && c < width && r < height && allowed[static_cast<std::size_t>(r) * width + c] >= 0; };
  while (!open.empty())
  {
    const auto [f, cell] = open.top();
    open.pop();
    const int c = static_cast<int>(cell % static_cast<std::size_t>(width));
    const int r = static_cast<int>(cell / static_cast<std::size_t>(width));
    const float g = (*cost)[cell];
    if (f > g + heuristic(c, r) + 1e-3f)
    {
      continue;  // a stale entry
    }
    if (cell == goal)
    {
      break;
    }
    for (int dr = -1; dr <= 1; ++dr)
    {
      for (int dc = -1; dc <= 1; ++dc)
      {
        if ((dr == 0 && dc == 0) || !ok(c + dc, r + dr) || (dr != 0 && dc != 0 && (!ok(c + dc, r) || !ok(c, r + dr))))
        {
          continue;
        }
        const std::size_t next = static_cast<std::size_t>(r + dr) * width + static_cast<std::size_t>(c + dc);
        const float ng = g + (dr != 0 && dc != 0 ? static_cast<float>(M_SQRT2) : 1.0f);
        if (ng < (*cost)[next])
        {
          (*cost)[next] = ng;
          (*parent)[next] = static_cast<int64_t>(cell);
          open.emplace(ng + heuristic(c + dc, r + dr), next);
        }
      }
    }
  }
  std::vector<std::size_t> path;
  if (!std::isfinite((*cost)[goal]))
  {
    return path;
  }
  for (int64_t at = static_cast<int64_t>(goal); at >= 0; at = (*parent)[static_cast<std::size_t>(at)])
  {
    path.push_back(static_cast<std::size_t>(at));
  }
  std::reverse(path.begin(), path.end());
  return path;
}
}  // namespace

bool HmmModel::validate(std::string* error) const
{
  const std::size_t k = size();
  if (k < 2)
  {
    setError(error, "needs at least 2 classes, has " + std::to_string(k));
    return false;
  }
  std::set<std::string> unique;
  for (const std::string& c : classes)
  {
    if (c.empty() || !unique.insert(c).second)
    {
      setError(error, "class '" + c + "' is empty or repeated");
      return false;
    }
  }
  if (!checkStochastic(observation, k, "observation", error) ||
      !checkStochastic(transition_move, k, "transition_move", error) ||
      !checkStochastic(transition_stay, k, "transition_stay", error))
  {
    return false;
  }
  if (!std::isfinite(move_threshold_m) || move_threshold_m < 0.0 || !std::isfinite(move_threshold_rad) ||
      move_threshold_rad < 0.0 || !std::isfinite(move_step_m) || move_step_m < 0.0)
  {
    setError(error, "move thresholds and move_step_m must be finite and >= 0");
    return false;
  }
  return true;
}

HmmFilter::HmmFilter(const HmmModel& model) : model_(model)
{
  const std::size_t k = model_.size();
  valid_ = k >= 2 && model_.observation.size() == k * k && model_.transition_move.size() == k * k &&
           model_.transition_stay.size() == k * k;
  reset();
}

void HmmFilter::reset()
{
  if (!valid_)
  {
    belief_.clear();
    return;
  }
  const std::size_t k = model_.size();
  belief_.assign(k, 1.0 / static_cast<double>(k));
  predicted_.assign(k, 0.0);
  travelled_ = 0.0;
}

void HmmFilter::predict(HmmAction action)
{
  // Eq. 4, the sum: predicted(j) = sum_i P(xi_t = j | xi_{t-1} = i, u) Bel(i).
  const std::vector<double>& t = action == HmmAction::MOVE ? model_.transition_move : model_.transition_stay;
  const std::size_t k = model_.size();
  std::fill(predicted_.begin(), predicted_.end(), 0.0);
  for (std::size_t i = 0; i < k; ++i)
  {
    for (std::size_t j = 0; j < k; ++j)
    {
      predicted_[j] += t[i * k + j] * belief_[i];
    }
  }
}

void HmmFilter::correct(const std::vector<double>& likelihood)
{
  // Eq. 4: Bel(j) = alpha P(z | j) predicted(j); both factors floored so that no state dies out, then alpha.
  const std::size_t k = model_.size();
  double sum = 0.0;
  for (std::size_t j = 0; j < k; ++j)
  {
    const double l = std::isfinite(likelihood[j]) ? std::max(likelihood[j], HMM_PROBABILITY_FLOOR) : 1.0;
    const double p = std::isfinite(predicted_[j]) ? std::max(predicted_[j], HMM_PROBABILITY_FLOOR) : 1.0;
    belief_[j] = l * p;
    sum += belief_[j];
  }
  if (!(sum > 0.0) || !std::isfinite(sum))
  {
    reset();
    return;
  }
  for (double& b : belief_)
  {
    b /= sum;
  }
}

std::vector<double> HmmFilter::hardLikelihood(int observed_label) const
{
  const std::size_t k = model_.size();
  std::vector<double> likelihood(k, 1.0);  // no observation: prediction only
  if (observed_label >= 0 && static_cast<std::size_t>(observed_label) < k)
  {
    for (std::size_t i = 0; i < k; ++i)
    {
      likelihood[i] = model_.observation[i * k + static_cast<std::size_t>(observed_label)];
    }
  }
  return likelihood;
}

std::vector<double> HmmFilter::softLikelihood(const double* probabilities) const
{
  const std::size_t k = model_.size();
  std::vector<double> likelihood(k, 1.0);
  if (probabilities != nullptr)
  {
    std::vector<double> p(k, 0.0);
    double total = 0.0;
    for (std::size_t j = 0; j < k; ++j)
    {
      p[j] = std::isfinite(probabilities[j]) && probabilities[j] > 0.0 ? probabilities[j] : 0.0;
      total += p[j];
    }
    if (total > 0.0 && std::isfinite(total))
    {
      // likelihood(i) = sum_j P(z = j | xi = i) p_j (p normalised; alpha absorbs the scale anyway).
      for (std::size_t i = 0; i < k; ++i)
      {
        double l = 0.0;
        for (std::size_t j = 0; j < k; ++j)
        {
          l += model_.observation[i * k + j] * (p[j] / total);
        }
        likelihood[i] = l;
      }
    }
  }
  return likelihood;
}

void HmmFilter::update(HmmAction action, int observed_label)
{
  if (!valid_)
  {
    return;
  }
  predict(action);
  correct(hardLikelihood(observed_label));
}

void HmmFilter::updateSoft(HmmAction action, const double* probabilities)
{
  if (!valid_)
  {
    return;
  }
  predict(action);
  correct(softLikelihood(probabilities));
}

void HmmFilter::predictSteps(std::size_t moves)
{
  if (moves == 0)
  {
    predict(HmmAction::STAY);
    return;
  }
  for (std::size_t m = 0; m < moves; ++m)
  {
    if (m > 0)
    {
      belief_ = predicted_;  // chain the MOVE predictions: T^moves
    }
    predict(HmmAction::MOVE);
  }
}

void HmmFilter::updateSteps(std::size_t moves, int observed_label)
{
  if (!valid_)
  {
    return;
  }
  predictSteps(moves);
  correct(hardLikelihood(observed_label));
}

void HmmFilter::updateSoftSteps(std::size_t moves, const double* probabilities)
{
  if (!valid_)
  {
    return;
  }
  predictSteps(moves);
  correct(softLikelihood(probabilities));
}

bool HmmFilter::setMotion(double move_threshold_m, double move_threshold_rad, double move_step_m)
{
  for (double v : {move_threshold_m, move_threshold_rad, move_step_m})
  {
    if (!std::isfinite(v) || v < 0.0)
    {
      return false;
    }
  }
  model_.move_threshold_m = move_threshold_m;
  model_.move_threshold_rad = move_threshold_rad;
  if (model_.move_step_m != move_step_m)
  {
    travelled_ = 0.0;  // the remainder was counted in other steps
  }
  model_.move_step_m = move_step_m;
  return true;
}

std::size_t HmmFilter::movesFromMotion(double dx, double dy, double dtheta)
{
  if (!std::isfinite(dx) || !std::isfinite(dy) || !std::isfinite(dtheta))
  {
    return 1;  // unknown motion: the robot may have moved
  }
  if (!(model_.move_step_m > 0.0))
  {
    return actionFromMotion(dx, dy, dtheta, model_) == HmmAction::MOVE ? 1 : 0;
  }
  travelled_ += std::hypot(dx, dy);
  // A bound on the MOVEs of one update: a jump of kilometres (a tf reset) must not loop for ever.
  constexpr double MAX_MOVES = 1000.0;
  const double whole = std::min(std::floor(travelled_ / model_.move_step_m), MAX_MOVES);
  travelled_ = whole >= MAX_MOVES ? 0.0 : travelled_ - whole * model_.move_step_m;
  return static_cast<std::size_t>(whole);
}

int HmmFilter::mostLikely() const
{
  if (!valid_ || belief_.empty())
  {
    return -1;
  }
  return static_cast<int>(std::max_element(belief_.begin(), belief_.end()) - belief_.begin());
}

HmmAction actionFromMotion(double dx, double dy, double dtheta, const HmmModel& model)
{
  if (!std::isfinite(dx) || !std::isfinite(dy) || !std::isfinite(dtheta))
  {
    return HmmAction::MOVE;  // unknown motion: the robot may have moved
  }
  const double turn = std::abs(std::remainder(dtheta, 2.0 * M_PI));
  return std::hypot(dx, dy) > model.move_threshold_m || turn > model.move_threshold_rad ? HmmAction::MOVE
                                                                                        : HmmAction::STAY;
}

std::vector<double> rowNormalised(const std::vector<double>& counts, std::size_t k, double pseudocount)
{
  std::vector<double> out(k * k, 0.0);
  for (std::size_t i = 0; i < k; ++i)
  {
    double sum = 0.0;
    for (std::size_t j = 0; j < k; ++j)
    {
      sum += counts[i * k + j] + pseudocount;
    }
    for (std::size_t j = 0; j < k; ++j)
    {
      out[i * k + j] = sum > 0.0 ? (counts[i * k + j] + pseudocount) / sum : 1.0 / static_cast<double>(k);
    }
  }
  return out;
}

std::vector<double> stayTransition(std::size_t k, double leak)
{
  std::vector<double> out(k * k, k > 1 ? leak / static_cast<double>(k - 1) : 0.0);
  for (std::size_t i = 0; i < k; ++i)
  {
    out[i * k + i] = k > 1 ? 1.0 - leak : 1.0;
  }
  return out;
}

bool simulateMoveTransitions(const LabelledMap& map, const ScanSimulator& simulator, const ClassMap& class_map,
                             const std::vector<std::string>& classes, const TransitionSimulation& settings,
                             std::mt19937_64* rng, std::vector<double>* counts, std::string* error)
{
  const std::size_t k = classes.size();
  if (counts->size() != k * k)
  {
    counts->assign(k * k, 0.0);
  }
  if (!simulator.ready() || !(settings.min_step >= 0.0) || !(settings.max_step >= settings.min_step))
  {
    setError(error, "simulator not set up or bad step range");
    return false;
  }
  const auto classOf = [&](double x, double y) -> int
  {
    int col = 0, row = 0;
    if (!map.worldToCell(x, y, &col, &row) || map.state(col, row) != CellState::FREE)
    {
      return -1;
    }
    const std::string& name = class_map.apply(map.className(col, row));
    const auto it = std::find(classes.begin(), classes.end(), name);
    return it == classes.end() ? -1 : static_cast<int>(it - classes.begin());
  };
  // Candidate start cells: FREE, of a target class, with the robot's clearance.
  std::vector<std::pair<int, int>> cells;
  for (int row = 0; row < map.height(); ++row)
  {
    for (int col = 0; col < map.width(); ++col)
    {
      double x = 0.0, y = 0.0;
      map.cellToWorld(col, row, &x, &y);
      const double c = simulator.clearance(x, y);
      if (classOf(x, y) >= 0 && std::isfinite(c) && c >= settings.robot_radius)
      {
        cells.emplace_back(col, row);
      }
    }
  }
  if (cells.empty())
  {
    setError(error,
             "no FREE labelled cell of the classes with clearance >= " + std::to_string(settings.robot_radius) + " m");
    return false;
  }
  const double res = map.resolution();
  const std::size_t max_tries = 100 * std::max<std::size_t>(settings.runs, 1);
  std::size_t done = 0;
  for (std::size_t tries = 0; done < settings.runs; ++tries)
  {
    if (tries >= max_tries)
    {
      setError(error, "only " + std::to_string(done) + " of " + std::to_string(settings.runs) +
                          " collision-free steps in " + std::to_string(max_tries) + " tries");
      return false;
    }
    // Draws per try, in order: cell, x and y offset in the cell, heading, distance.
    const auto& cell = cells[uniformIndex(rng, cells.size())];
    double cx = 0.0, cy = 0.0;
    map.cellToWorld(cell.first, cell.second, &cx, &cy);
    const double x0 = cx + (uniform01(rng) - 0.5) * res;
    const double y0 = cy + (uniform01(rng) - 0.5) * res;
    const double theta = -M_PI + 2.0 * M_PI * uniform01(rng);
    const double d = settings.min_step + (settings.max_step - settings.min_step) * uniform01(rng);
    const int from = classOf(x0, y0);
    if (from < 0)
    {
      continue;
    }
    // Collision-free: the straight path is free and the end pose keeps the robot's clearance.
    if (simulator.castRay(x0, y0, theta, d + 1e-6) <= d)
    {
      continue;
    }
    const double x1 = x0 + d * std::cos(theta);
    const double y1 = y0 + d * std::sin(theta);
    const double c1 = simulator.clearance(x1, y1);
    const int to = classOf(x1, y1);
    if (to < 0 || !std::isfinite(c1) || c1 < settings.robot_radius)
    {
      continue;
    }
    (*counts)[static_cast<std::size_t>(from) * k + static_cast<std::size_t>(to)] += 1.0;
    ++done;
  }
  return true;
}

bool simulatePathTransitions(const LabelledMap& map, const ScanSimulator& simulator, const ClassMap& class_map,
                             const std::vector<std::string>& classes, const TransitionSimulation& settings,
                             std::mt19937_64* rng, std::vector<double>* counts, std::string* error)
{
  const std::size_t k = classes.size();
  if (counts->size() != k * k)
  {
    counts->assign(k * k, 0.0);
  }
  if (!simulator.ready() || !(settings.min_step > 0.0) || !(settings.max_step >= settings.min_step))
  {
    setError(error, "simulator not set up or bad step range (path steps need min_step > 0)");
    return false;
  }
  const std::vector<int> allowed = candidateClasses(map, simulator, class_map, classes, settings.robot_radius);
  std::vector<std::size_t> cells;
  for (std::size_t i = 0; i < allowed.size(); ++i)
  {
    if (allowed[i] >= 0)
    {
      cells.push_back(i);
    }
  }
  if (cells.empty())
  {
    setError(error,
             "no FREE labelled cell of the classes with clearance >= " + std::to_string(settings.robot_radius) + " m");
    return false;
  }
  const double res = map.resolution();
  const std::size_t max_tries = 20 * std::max<std::size_t>(settings.runs, 1);
  std::vector<float> cost;
  std::vector<int64_t> parent;
  std::size_t done = 0;
  for (std::size_t tries = 0; done < settings.runs; ++tries)
  {
    if (tries >= max_tries)
    {
      setError(error, "only " + std::to_string(done) + " of " + std::to_string(settings.runs) + " paths in " +
                          std::to_string(max_tries) + " tries (start and goal unconnected)");
      return false;
    }
    const std::size_t start = cells[uniformIndex(rng, cells.size())];
    const std::size_t goal = cells[uniformIndex(rng, cells.size())];
    const std::vector<std::size_t> path = shortestPath(allowed, map.width(), map.height(), start, goal, &cost, &parent);
    if (path.size() < 2)
    {
      continue;
    }
    // Walk the path; a position every min_step..max_step metres of arc length, its class the class of the cell
    // reached there.
    double next = settings.min_step + (settings.max_step - settings.min_step) * uniform01(rng);
    double along = 0.0;
    int from = allowed[path.front()];
    std::size_t steps = 0;
    for (std::size_t i = 1; i < path.size(); ++i)
    {
      const bool diagonal =
          path[i] % static_cast<std::size_t>(map.width()) != path[i - 1] % static_cast<std::size_t>(map.width()) &&
          path[i] / static_cast<std::size_t>(map.width()) != path[i - 1] / static_cast<std::size_t>(map.width());
      along += (diagonal ? M_SQRT2 : 1.0) * res;
      if (along < next)
      {
        continue;
      }
      const int to = allowed[path[i]];
      (*counts)[static_cast<std::size_t>(from) * k + static_cast<std::size_t>(to)] += 1.0;
      ++steps;
      from = to;
      next = along + settings.min_step + (settings.max_step - settings.min_step) * uniform01(rng);
    }
    if (steps > 0)
    {
      ++done;
    }
  }
  return true;
}

}  // namespace semantic_places
