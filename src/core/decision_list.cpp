/**
 * @file decision_list.cpp
 * @brief Sequential multi-class AdaBoost (Rottmann et al. 2005; Martinez Mozos et al. 2005).
 */
#include "semantic_places/core/decision_list.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <stdexcept>
#include <utility>

namespace semantic_places
{
namespace
{
using ClassMask = std::uint32_t;

ClassMask bit(int c)
{
  return ClassMask{1} << static_cast<unsigned>(c);
}

std::string joinClasses(const std::vector<std::string>& names, const std::vector<int>& classes)
{
  std::string out;
  for (std::size_t i = 0; i < classes.size(); ++i)
  {
    out += (i > 0 ? "," : "") + names[static_cast<std::size_t>(classes[i])];
  }
  return out;
}

std::vector<int> classesOf(ClassMask mask, int num_classes)
{
  std::vector<int> out;
  for (int c = 0; c < num_classes; ++c)
  {
    if ((mask & bit(c)) != 0)
    {
      out.push_back(c);
    }
  }
  return out;
}

/// Everything train() needs about its data.
struct TrainingData
{
  const Dataset* train = nullptr;
  std::vector<std::uint32_t> train_rows;  ///< rows of *train used for training
  const Dataset* validation = nullptr;    ///< null: no validation
  std::vector<std::uint32_t> validation_rows;
  const Dataset* scoring = nullptr;  ///< validation, or the training data when there is none
  std::vector<std::uint32_t> scoring_rows;
};

/// Trains and memoises the binary classifier of (positive class, set of classes still in the list).
class BinaryCache
{
public:
  BinaryCache(const TrainingData& data, const SortedFeatures& sorted, const DecisionListConfig& config,
              const ProgressCallback& progress)
      : data_(data), sorted_(sorted), config_(config), progress_(progress)
  {
  }

  const BinaryBooster& get(int positive, ClassMask remaining)
  {
    const auto key = std::make_pair(positive, remaining);
    auto it = cache_.find(key);
    if (it != cache_.end())
    {
      return it->second;
    }
    const Dataset& train = *data_.train;
    const int num_classes = static_cast<int>(train.class_names.size());
    std::vector<int> negatives = classesOf(remaining & ~bit(positive), num_classes);
    BinaryProblem problem;
    problem.name =
        train.class_names[static_cast<std::size_t>(positive)] + " vs " + joinClasses(train.class_names, negatives);
    for (std::uint32_t r : data_.train_rows)
    {
      const int label = train.labels[r];
      if ((remaining & bit(label)) != 0)
      {
        problem.rows.push_back(r);
        problem.labels.push_back(label == positive ? 1 : -1);
      }
    }
    if (data_.validation != nullptr)
    {
      problem.validation = data_.validation;
      for (std::uint32_t r : data_.validation_rows)
      {
        const int label = data_.validation->labels[r];
        if ((remaining & bit(label)) != 0)
        {
          problem.validation_rows.push_back(r);
          problem.validation_labels.push_back(label == positive ? 1 : -1);
        }
      }
    }
    if (progress_)
    {
      progress_("decision list: training binary " + std::to_string(cache_.size() + 1) + ": " + problem.name + " (" +
                std::to_string(problem.rows.size()) + " training, " + std::to_string(problem.validation_rows.size()) +
                " validation rows)");
    }
    BinaryBooster booster = BinaryBooster::train(sorted_, problem, config_.boosting, progress_);
    return cache_.emplace(key, std::move(booster)).first->second;
  }

  /// Hard decisions (F > 0) of a cached binary on the scoring rows, computed once.
  const std::vector<std::uint8_t>& decisions(int positive, ClassMask remaining)
  {
    const auto key = std::make_pair(positive, remaining);
    auto it = decisions_.find(key);
    if (it != decisions_.end())
    {
      return it->second;
    }
    const BinaryBooster& b = get(positive, remaining);
    std::vector<std::uint8_t> out(data_.scoring_rows.size());
    for (std::size_t i = 0; i < out.size(); ++i)
    {
      out[i] = b.margin(data_.scoring->row(data_.scoring_rows[i])) > 0.0 ? 1 : 0;
    }
    return decisions_.emplace(key, std::move(out)).first->second;
  }

  std::size_t size() const
  {
    return cache_.size();
  }

private:
  const TrainingData& data_;
  const SortedFeatures& sorted_;
  const DecisionListConfig& config_;
  const ProgressCallback& progress_;
  std::map<std::pair<int, ClassMask>, BinaryBooster> cache_;
  std::map<std::pair<int, ClassMask>, std::vector<std::uint8_t>> decisions_;
};

/// Number of scoring rows the list with this order labels correctly.
std::size_t scoreOrder(const std::vector<int>& order, BinaryCache* cache, const TrainingData& data)
{
  const std::size_t k_minus_1 = order.size() - 1;
  std::vector<const std::vector<std::uint8_t>*> stage(k_minus_1);
  ClassMask remaining = 0;
  for (int c : order)
  {
    remaining |= bit(c);
  }
  for (std::size_t k = 0; k < k_minus_1; ++k)
  {
    stage[k] = &cache->decisions(order[k], remaining);
    remaining &= ~bit(order[k]);
  }
  std::size_t correct = 0;
  for (std::size_t i = 0; i < data.scoring_rows.size(); ++i)
  {
    int label = order.back();
    for (std::size_t k = 0; k < k_minus_1; ++k)
    {
      if ((*stage[k])[i] != 0)
      {
        label = order[k];
        break;
      }
    }
    correct += label == data.scoring->labels[data.scoring_rows[i]] ? 1 : 0;
  }
  return correct;
}

double rate(std::size_t count, std::size_t total)
{
  return total == 0 ? 0.0 : static_cast<double>(count) / static_cast<double>(total);
}

}  // namespace

const char* orderSelectionName(OrderSelection selection)
{
  switch (selection)
  {
    case OrderSelection::EXHAUSTIVE:
      return "exhaustive";
    case OrderSelection::GIVEN:
      return "given";
    case OrderSelection::HEURISTIC:
    default:
      return "heuristic";
  }
}

bool parseOrderSelection(const std::string& name, OrderSelection* selection)
{
  if (name == "exhaustive")
  {
    *selection = OrderSelection::EXHAUSTIVE;
  }
  else if (name == "heuristic")
  {
    *selection = OrderSelection::HEURISTIC;
  }
  else if (name == "given")
  {
    *selection = OrderSelection::GIVEN;
  }
  else
  {
    return false;
  }
  return true;
}

DecisionList::DecisionList(std::vector<std::string> classes, std::vector<DecisionStage> stages)
    : classes_(std::move(classes)), stages_(std::move(stages))
{
  const int num_classes = static_cast<int>(classes_.size());
  if (num_classes < 2)
  {
    throw std::invalid_argument("decision list needs at least 2 classes, got " + std::to_string(num_classes));
  }
  if (num_classes > 32)
  {
    throw std::invalid_argument("decision list supports at most 32 classes");
  }
  for (int a = 0; a < num_classes; ++a)
  {
    for (int b = a + 1; b < num_classes; ++b)
    {
      if (classes_[static_cast<std::size_t>(a)] == classes_[static_cast<std::size_t>(b)])
      {
        throw std::invalid_argument("class '" + classes_[static_cast<std::size_t>(a)] + "' is listed twice");
      }
    }
  }
  if (stages_.size() != static_cast<std::size_t>(num_classes - 1))
  {
    throw std::invalid_argument("decision list with " + std::to_string(num_classes) + " classes needs " +
                                std::to_string(num_classes - 1) + " stages, got " + std::to_string(stages_.size()));
  }
  std::vector<int> seen(static_cast<std::size_t>(num_classes), 0);
  for (const DecisionStage& s : stages_)
  {
    if (s.positive < 0 || s.positive >= num_classes)
    {
      throw std::invalid_argument("stage positive class index " + std::to_string(s.positive) + " is out of range");
    }
    if (seen[static_cast<std::size_t>(s.positive)]++ != 0)
    {
      throw std::invalid_argument("class '" + classes_[static_cast<std::size_t>(s.positive)] +
                                  "' is the positive class of two stages");
    }
    order_.push_back(s.positive);
  }
  for (int c = 0; c < num_classes; ++c)
  {
    if (seen[static_cast<std::size_t>(c)] == 0)
    {
      order_.push_back(c);
    }
  }
  for (std::size_t k = 0; k < stages_.size(); ++k)
  {
    const std::vector<int> expected(order_.begin() + static_cast<std::ptrdiff_t>(k) + 1, order_.end());
    if (stages_[k].negatives != expected)
    {
      throw std::invalid_argument(
          "stage " + std::to_string(k) + " (" + classes_[static_cast<std::size_t>(stages_[k].positive)] +
          ") must have the later classes as negatives, in order: [" + joinClasses(classes_, expected) + "]");
    }
  }
  rebuildFlat();
}

void DecisionList::rebuildFlat()
{
  flat_.clear();
  stage_end_.clear();
  calib_a_.clear();
  calib_b_.clear();
  for (const DecisionStage& s : stages_)
  {
    for (const WeakClassifier& w : s.booster.stumps())
    {
      flat_.push_back(BinaryBooster::flatten(w));
    }
    stage_end_.push_back(flat_.size());
    calib_a_.push_back(s.booster.calibrationA());
    calib_b_.push_back(s.booster.calibrationB());
  }
}

int DecisionList::classify(const float* x) const
{
  std::size_t begin = 0;
  for (std::size_t k = 0; k < stage_end_.size(); ++k)
  {
    const double f = BinaryBooster::flatMargin(flat_.data() + begin, flat_.data() + stage_end_[k], x);
    if (f > 0.0)
    {
      return order_[k];
    }
    begin = stage_end_[k];
  }
  return order_.empty() ? -1 : order_.back();
}

void DecisionList::margins(const float* x, double* out) const
{
  std::size_t begin = 0;
  for (std::size_t k = 0; k < stage_end_.size(); ++k)
  {
    out[k] = BinaryBooster::flatMargin(flat_.data() + begin, flat_.data() + stage_end_[k], x);
    begin = stage_end_[k];
  }
}

void DecisionList::probabilities(const float* x, double* out, bool calibrated) const
{
  // P(c_k|x) = P_k(x) prod_{j<k} (1 - P_j(x)); the last class gets the remainder (boosting.md section 1).
  double rest = 1.0;
  std::size_t begin = 0;
  for (std::size_t k = 0; k < stage_end_.size(); ++k)
  {
    const double f = BinaryBooster::flatMargin(flat_.data() + begin, flat_.data() + stage_end_[k], x);
    const double z = calibrated ? calib_a_[k] * f + calib_b_[k] : f;
    const double p = 1.0 / (1.0 + std::exp(-2.0 * z));
    out[order_[k]] = rest * p;
    rest *= 1.0 - p;
    begin = stage_end_[k];
  }
  if (!order_.empty())
  {
    out[order_.back()] = rest;
  }
}

int DecisionList::requiredFeatures() const
{
  int required = 0;
  for (const DecisionStage& s : stages_)
  {
    required = std::max(required, s.booster.requiredFeatures());
  }
  return required;
}

DecisionList DecisionList::train(const Dataset& train, const Dataset& validation, const DecisionListConfig& config,
                                 const ProgressCallback& progress, DecisionListReport* report)
{
  const auto start = std::chrono::steady_clock::now();
  const int num_classes = static_cast<int>(train.class_names.size());
  if (num_classes < 2)
  {
    throw std::invalid_argument("DecisionList::train: need at least 2 classes, got " + std::to_string(num_classes));
  }
  if (num_classes > 32)
  {
    throw std::invalid_argument("DecisionList::train: at most 32 classes are supported");
  }
  if (train.numFeatures() == 0 || train.values.size() != train.size() * train.numFeatures())
  {
    throw std::invalid_argument("DecisionList::train: training set has no features or a malformed value matrix");
  }
  std::vector<std::size_t> per_class(static_cast<std::size_t>(num_classes), 0);
  for (int label : train.labels)
  {
    if (label < 0 || label >= num_classes)
    {
      throw std::invalid_argument("DecisionList::train: training label " + std::to_string(label) + " out of range");
    }
    ++per_class[static_cast<std::size_t>(label)];
  }
  for (int c = 0; c < num_classes; ++c)
  {
    if (per_class[static_cast<std::size_t>(c)] == 0)
    {
      throw std::invalid_argument("DecisionList::train: class '" + train.class_names[static_cast<std::size_t>(c)] +
                                  "' has no training rows");
    }
  }
  const bool given_validation = validation.size() > 0;
  if (given_validation)
  {
    if (validation.feature_names != train.feature_names)
    {
      throw std::invalid_argument("DecisionList::train: validation features differ from the training features");
    }
    if (validation.class_names != train.class_names)
    {
      throw std::invalid_argument("DecisionList::train: validation classes differ from the training classes");
    }
    if (validation.values.size() != validation.size() * validation.numFeatures())
    {
      throw std::invalid_argument("DecisionList::train: validation set has a malformed value matrix");
    }
    for (int label : validation.labels)
    {
      if (label < 0 || label >= num_classes)
      {
        throw std::invalid_argument("DecisionList::train: validation label " + std::to_string(label) + " out of range");
      }
    }
  }

  // Which rows train and which validate.
  TrainingData data;
  data.train = &train;
  if (given_validation)
  {
    data.validation = &validation;
    for (std::size_t i = 0; i < train.size(); ++i)
    {
      data.train_rows.push_back(static_cast<std::uint32_t>(i));
    }
    for (std::size_t i = 0; i < validation.size(); ++i)
    {
      data.validation_rows.push_back(static_cast<std::uint32_t>(i));
    }
  }
  else
  {
    // Hold out validation_fraction of every class (stratified), by a seeded Fisher-Yates shuffle.
    const double fraction = std::min(std::max(config.boosting.validation_fraction, 0.0), 1.0);
    std::mt19937_64 rng(config.boosting.seed);
    std::vector<std::uint8_t> held_out(train.size(), 0);
    for (int c = 0; c < num_classes; ++c)
    {
      std::vector<std::uint32_t> rows;
      for (std::size_t i = 0; i < train.size(); ++i)
      {
        if (train.labels[i] == c)
        {
          rows.push_back(static_cast<std::uint32_t>(i));
        }
      }
      for (std::size_t i = rows.size(); i > 1; --i)
      {
        std::swap(rows[i - 1], rows[static_cast<std::size_t>(rng() % i)]);
      }
      std::size_t hold = static_cast<std::size_t>(std::floor(fraction * static_cast<double>(rows.size())));
      hold = std::min(hold, rows.size() - 1);  // keep at least one training row per class
      for (std::size_t i = 0; i < hold; ++i)
      {
        held_out[rows[i]] = 1;
      }
    }
    for (std::size_t i = 0; i < train.size(); ++i)
    {
      (held_out[i] != 0 ? data.validation_rows : data.train_rows).push_back(static_cast<std::uint32_t>(i));
    }
    if (!data.validation_rows.empty())
    {
      data.validation = &train;
    }
  }
  if (data.validation != nullptr)
  {
    data.scoring = data.validation;
    data.scoring_rows = data.validation_rows;
  }
  else
  {
    data.scoring = &train;
    data.scoring_rows = data.train_rows;
  }
  if (progress)
  {
    progress("decision list: " + std::to_string(num_classes) + " classes, " + std::to_string(train.numFeatures()) +
             " features, " + std::to_string(data.train_rows.size()) + " training and " +
             std::to_string(data.validation_rows.size()) + " validation rows, order selection " +
             orderSelectionName(config.order_selection));
  }

  SortedFeatures sorted(train, config.boosting.threads);
  BinaryCache cache(data, sorted, config, progress);
  const ClassMask all = num_classes == 32 ? ~ClassMask{0} : bit(num_classes) - 1;
  std::vector<int> order;
  std::vector<double> one_vs_rest;
  std::size_t orders_evaluated = 1;

  if (config.order_selection == OrderSelection::GIVEN)
  {
    if (config.order.size() != static_cast<std::size_t>(num_classes) &&
        config.order.size() != static_cast<std::size_t>(num_classes - 1))
    {
      throw std::invalid_argument("DecisionList::train: the given order names " + std::to_string(config.order.size()) +
                                  " classes, expected " + std::to_string(num_classes) + " (or " +
                                  std::to_string(num_classes - 1) + ")");
    }
    std::vector<int> used(static_cast<std::size_t>(num_classes), 0);
    for (const std::string& name : config.order)
    {
      const auto it = std::find(train.class_names.begin(), train.class_names.end(), name);
      if (it == train.class_names.end())
      {
        throw std::invalid_argument("DecisionList::train: the given order names unknown class '" + name + "'");
      }
      const int c = static_cast<int>(it - train.class_names.begin());
      if (used[static_cast<std::size_t>(c)]++ != 0)
      {
        throw std::invalid_argument("DecisionList::train: the given order names '" + name + "' twice");
      }
      order.push_back(c);
    }
    for (int c = 0; c < num_classes; ++c)
    {
      if (used[static_cast<std::size_t>(c)] == 0)
      {
        order.push_back(c);
      }
    }
  }
  else if (config.order_selection == OrderSelection::HEURISTIC)
  {
    // One-vs-rest classifier per class; increasing error (best-recognised class first). The error is the balanced
    // one, (false-negative rate + false-positive rate) / 2 on the scoring rows: the plain error rate of a rare class
    // (doorways are a few % of the scans) is small however badly it is recognised, and would put it first, the
    // order that Mozos et al. (RAS 2007) and Rottmann's Table 3 found worst.
    for (int c = 0; c < num_classes; ++c)
    {
      const BinaryBooster& booster = cache.get(c, all);
      std::size_t pos = 0, neg = 0, fn = 0, fp = 0;
      for (std::uint32_t r : data.scoring_rows)
      {
        const bool positive = data.scoring->labels[r] == c;
        const bool said_positive = booster.classify(data.scoring->row(r)) > 0;
        (positive ? pos : neg) += 1;
        if (positive && !said_positive)
        {
          ++fn;
        }
        else if (!positive && said_positive)
        {
          ++fp;
        }
      }
      const double err = (pos == 0 || neg == 0) ? 1.0
                                                : 0.5 * (static_cast<double>(fn) / static_cast<double>(pos) +
                                                         static_cast<double>(fp) / static_cast<double>(neg));
      one_vs_rest.push_back(err);
    }
    order.resize(static_cast<std::size_t>(num_classes));
    for (int c = 0; c < num_classes; ++c)
    {
      order[static_cast<std::size_t>(c)] = c;
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b)
                     { return one_vs_rest[static_cast<std::size_t>(a)] < one_vs_rest[static_cast<std::size_t>(b)]; });
    if (progress)
    {
      std::string line = "decision list: one-vs-rest errors";
      for (int c : order)
      {
        char buf[32];
        std::snprintf(buf, sizeof(buf), "%.4f", one_vs_rest[static_cast<std::size_t>(c)]);
        line += " " + train.class_names[static_cast<std::size_t>(c)] + "=" + buf;
      }
      progress(line);
    }
  }
  else
  {
    if (num_classes > config.max_exhaustive_classes || num_classes > 10)
    {
      throw std::invalid_argument(
          "DecisionList::train: exhaustive order search over " + std::to_string(num_classes) +
          "! orders refused (max_exhaustive_classes = " + std::to_string(config.max_exhaustive_classes) + ")");
    }
    // Train every binary once, in a fixed order (by class set, then positive class).
    for (ClassMask mask = 1; mask <= all; ++mask)
    {
      if ((mask & (mask - 1)) == 0)
      {
        continue;  // a single class needs no stage
      }
      for (int c = 0; c < num_classes; ++c)
      {
        if ((mask & bit(c)) != 0)
        {
          cache.decisions(c, mask);
        }
      }
    }
    std::vector<int> perm(static_cast<std::size_t>(num_classes));
    for (int c = 0; c < num_classes; ++c)
    {
      perm[static_cast<std::size_t>(c)] = c;
    }
    std::size_t best_correct = 0;
    bool first = true;
    orders_evaluated = 0;
    do
    {
      const std::size_t correct = scoreOrder(perm, &cache, data);
      ++orders_evaluated;
      if (first || correct > best_correct)
      {
        best_correct = correct;
        order = perm;
        first = false;
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
  }

  // Assemble the stages of the chosen order.
  std::vector<DecisionStage> stages;
  ClassMask remaining = all;
  for (std::size_t k = 0; k + 1 < order.size(); ++k)
  {
    DecisionStage stage;
    stage.positive = order[k];
    stage.negatives.assign(order.begin() + static_cast<std::ptrdiff_t>(k) + 1, order.end());
    stage.booster = cache.get(order[k], remaining);
    remaining &= ~bit(order[k]);
    stages.push_back(std::move(stage));
  }
  DecisionList list(train.class_names, std::move(stages));

  std::size_t correct = 0;
  for (std::uint32_t r : data.scoring_rows)
  {
    correct += list.classify(data.scoring->row(r)) == data.scoring->labels[r] ? 1 : 0;
  }
  const double accuracy = rate(correct, data.scoring_rows.size());
  if (progress)
  {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.4f", accuracy);
    progress("decision list: order " + joinClasses(train.class_names, order) + ", " +
             (data.validation != nullptr ? "validation" : "training") + " accuracy " + buf + " (" +
             std::to_string(cache.size()) + " binaries, " + std::to_string(orders_evaluated) + " orders scored)");
  }
  if (report != nullptr)
  {
    report->order = order;
    report->validation_accuracy = accuracy;
    report->scored_on_training_data = data.validation == nullptr;
    report->num_training = data.train_rows.size();
    report->num_validation = data.validation_rows.size();
    report->binaries_trained = cache.size();
    report->orders_evaluated = orders_evaluated;
    report->one_vs_rest_error = one_vs_rest;
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return list;
}

}  // namespace semantic_places
