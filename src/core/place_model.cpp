/**
 * @file place_model.cpp
 * @brief YAML model file of the place classifier (see place_model.h for the layout).
 */
#include "semantic_places/core/place_model.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <locale>
#include <set>
#include <sstream>
#include <stdexcept>

#include "semantic_places/core/atomic_file.h"

namespace semantic_places
{
namespace
{
/// A problem in a model file: "<where>: <what>".
class ModelError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& where, const std::string& what)
{
  throw ModelError(where + ": " + what);
}

/// "where (line N)" for a node from a parsed file.
std::string at(const std::string& where, const YAML::Node& node)
{
  if (node.IsDefined() && node.Mark().line >= 0)
  {
    return where + " (line " + std::to_string(node.Mark().line + 1) + ")";
  }
  return where;
}

/// The shortest decimal text that reads back to exactly v (at most max_digits10 digits), YAML-friendly.
std::string formatDouble(double v)
{
  if (std::isnan(v))
  {
    return ".nan";
  }
  if (std::isinf(v))
  {
    return v > 0 ? ".inf" : "-.inf";
  }
  std::string text;
  for (int digits = 15; digits <= std::numeric_limits<double>::max_digits10; ++digits)
  {
    std::ostringstream s;
    s.imbue(std::locale::classic());
    s << std::setprecision(digits) << v;
    text = s.str();
    std::istringstream back(text);
    back.imbue(std::locale::classic());
    double r = 0.0;
    back >> r;
    if (r == v && std::signbit(r) == std::signbit(v))
    {
      break;
    }
  }
  // YAML 1.1 readers (PyYAML) need a '.' in the mantissa of an exponent form.
  const std::size_t e = text.find('e');
  if (e != std::string::npos && text.find('.') == std::string::npos)
  {
    text.insert(e, ".0");
  }
  return text;
}

const YAML::Node& requireMap(const YAML::Node& node, const std::string& where)
{
  if (!node.IsDefined() || node.IsNull())
  {
    fail(where, "missing");
  }
  if (!node.IsMap())
  {
    fail(at(where, node), "must be a mapping");
  }
  return node;
}

const YAML::Node& requireSequence(const YAML::Node& node, const std::string& where)
{
  if (!node.IsDefined() || node.IsNull())
  {
    fail(where, "missing");
  }
  if (!node.IsSequence())
  {
    fail(at(where, node), "must be a sequence");
  }
  return node;
}

/// A mapping's child; fails when absent.
YAML::Node child(const YAML::Node& map, const std::string& key, const std::string& where)
{
  const YAML::Node c = map[key];
  if (!c.IsDefined() || c.IsNull())
  {
    fail(where + "." + key, "missing");
  }
  return c;
}

std::string readString(const YAML::Node& node, const std::string& where)
{
  if (!node.IsScalar())
  {
    fail(at(where, node), "must be a scalar");
  }
  return node.Scalar();
}

double readDouble(const YAML::Node& node, const std::string& where)
{
  const std::string text = readString(node, where);
  if (text == ".inf" || text == ".Inf" || text == ".INF" || text == "+.inf")
  {
    return std::numeric_limits<double>::infinity();
  }
  if (text == "-.inf" || text == "-.Inf" || text == "-.INF")
  {
    return -std::numeric_limits<double>::infinity();
  }
  if (text == ".nan" || text == ".NaN" || text == ".NAN")
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  std::istringstream s(text);
  s.imbue(std::locale::classic());
  double v = 0.0;
  s >> v;
  if (s.fail() || !(s >> std::ws).eof())
  {
    fail(at(where, node), "'" + text + "' is not a number");
  }
  return v;
}

double readFinite(const YAML::Node& node, const std::string& where)
{
  const double v = readDouble(node, where);
  if (!std::isfinite(v))
  {
    fail(at(where, node), "'" + node.Scalar() + "' is not a finite number");
  }
  return v;
}

long long readInt(const YAML::Node& node, const std::string& where)
{
  const std::string text = readString(node, where);
  std::istringstream s(text);
  s.imbue(std::locale::classic());
  long long v = 0;
  s >> v;
  if (s.fail() || !(s >> std::ws).eof())
  {
    fail(at(where, node), "'" + text + "' is not an integer");
  }
  return v;
}

std::vector<std::string> readStrings(const YAML::Node& node, const std::string& where)
{
  requireSequence(node, where);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < node.size(); ++i)
  {
    out.push_back(readString(node[i], where + "[" + std::to_string(i) + "]"));
  }
  return out;
}

/// A mapping of scalars, in file order; duplicate keys fail.
std::vector<std::pair<std::string, std::string>> readPairs(const YAML::Node& node, const std::string& where)
{
  std::vector<std::pair<std::string, std::string>> out;
  if (!node.IsDefined() || node.IsNull())
  {
    return out;
  }
  requireMap(node, where);
  std::set<std::string> seen;
  for (const auto& kv : node)
  {
    const std::string key = readString(kv.first, where + " key");
    if (!seen.insert(key).second)
    {
      fail(at(where + "." + key, kv.first), "duplicate key");
    }
    out.emplace_back(key, readString(kv.second, where + "." + key));
  }
  return out;
}

int classIndex(const std::vector<std::string>& classes, const std::string& name, const YAML::Node& node,
               const std::string& where)
{
  for (std::size_t c = 0; c < classes.size(); ++c)
  {
    if (classes[c] == name)
    {
      return static_cast<int>(c);
    }
  }
  fail(at(where, node), "unknown class '" + name + "' (not in classes)");
}

/// A K x K matrix written as K rows of K numbers.
std::vector<double> readMatrix(const YAML::Node& node, std::size_t k, const std::string& where)
{
  requireSequence(node, where);
  if (node.size() != k)
  {
    fail(at(where, node),
         "has " + std::to_string(node.size()) + " rows, " + std::to_string(k) + " classes need " + std::to_string(k));
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < k; ++i)
  {
    const std::string rw = where + "[" + std::to_string(i) + "]";
    const YAML::Node row = requireSequence(node[i], rw);
    if (row.size() != k)
    {
      fail(at(rw, row), "has " + std::to_string(row.size()) + " entries, " + std::to_string(k) + " classes need " +
                            std::to_string(k));
    }
    for (std::size_t j = 0; j < k; ++j)
    {
      out.push_back(readFinite(row[j], rw + "[" + std::to_string(j) + "]"));
    }
  }
  return out;
}

/// The optional hmm section (hmm_filter.h); its classes must be the model's, in the same order.
HmmModel parseHmm(const YAML::Node& node, const std::vector<std::string>& classes)
{
  HmmModel h;
  const YAML::Node cnode = child(node, "classes", "hmm");
  h.classes = readStrings(cnode, "hmm.classes");
  if (h.classes != classes)
  {
    fail(at("hmm.classes", cnode), "must equal classes, in the same order");
  }
  const std::size_t k = h.classes.size();
  h.observation = readMatrix(child(node, "observation", "hmm"), k, "hmm.observation");
  h.transition_move = readMatrix(child(node, "transition_move", "hmm"), k, "hmm.transition_move");
  h.transition_stay = readMatrix(child(node, "transition_stay", "hmm"), k, "hmm.transition_stay");
  if (node["move_threshold_m"].IsDefined() && !node["move_threshold_m"].IsNull())
  {
    h.move_threshold_m = readFinite(node["move_threshold_m"], "hmm.move_threshold_m");
  }
  if (node["move_threshold_rad"].IsDefined() && !node["move_threshold_rad"].IsNull())
  {
    h.move_threshold_rad = readFinite(node["move_threshold_rad"], "hmm.move_threshold_rad");
  }
  if (node["move_step_m"].IsDefined() && !node["move_step_m"].IsNull())  // absent in older files: 0, per update
  {
    h.move_step_m = readFinite(node["move_step_m"], "hmm.move_step_m");
  }
  std::string problem;
  if (!h.validate(&problem))
  {
    fail(at("hmm", node), problem);
  }
  return h;
}

void emitMatrix(YAML::Emitter* out, const char* key, const std::vector<double>& m, std::size_t k)
{
  *out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (std::size_t i = 0; i < k; ++i)
  {
    *out << YAML::Flow << YAML::BeginSeq;
    for (std::size_t j = 0; j < k; ++j)
    {
      *out << formatDouble(m[i * k + j]);
    }
    *out << YAML::EndSeq;
  }
  *out << YAML::EndSeq;
}

PlaceModel parseModel(const YAML::Node& root)
{
  if (!root.IsDefined() || root.IsNull())
  {
    fail("file", "is empty");
  }
  if (!root.IsMap())
  {
    fail("file", "is not a YAML mapping (not a place model)");
  }
  const YAML::Node format = root["format"];
  if (!format.IsDefined() || !format.IsScalar() || format.Scalar() != PLACE_MODEL_FORMAT)
  {
    fail("format", std::string("is not '") + PLACE_MODEL_FORMAT + "'" +
                       (format.IsDefined() && format.IsScalar() ? " but '" + format.Scalar() + "'" : "") +
                       ": not a place model file");
  }
  const long long version = readInt(child(root, "format_version", "file"), "format_version");
  if (version != PLACE_MODEL_FORMAT_VERSION)
  {
    fail("format_version", "unsupported version " + std::to_string(version) + " (this build reads version " +
                               std::to_string(PLACE_MODEL_FORMAT_VERSION) + ")");
  }

  PlaceModel m;
  if (root["created_by"].IsDefined() && !root["created_by"].IsNull())
  {
    m.created_by = readString(root["created_by"], "created_by");
  }
  m.classes = readStrings(child(root, "classes", "file"), "classes");
  if (m.classes.size() < 2)
  {
    fail("classes", "needs at least 2 classes, has " + std::to_string(m.classes.size()));
  }
  {
    std::set<std::string> unique;
    for (const std::string& c : m.classes)
    {
      if (c.empty())
      {
        fail("classes", "a class name is empty");
      }
      if (!unique.insert(c).second)
      {
        fail("classes", "class '" + c + "' is listed twice");
      }
    }
  }

  const YAML::Node features = requireMap(child(root, "features", "file"), "features");
  m.feature_set_id = readString(child(features, "set_id", "features"), "features.set_id");
  const long long fversion = readInt(child(features, "version", "features"), "features.version");
  if (fversion < std::numeric_limits<int>::min() || fversion > std::numeric_limits<int>::max())
  {
    fail("features.version", "out of range");
  }
  m.feature_version = static_cast<int>(fversion);
  const YAML::Node count_node = child(features, "count", "features");
  const long long count = readInt(count_node, "features.count");
  if (count < 1 || count > 10000000)
  {
    fail(at("features.count", count_node), std::to_string(count) + " is not a valid feature count");
  }
  m.feature_names = readStrings(child(features, "names", "features"), "features.names");
  if (static_cast<long long>(m.feature_names.size()) != count)
  {
    fail("features.names",
         "has " + std::to_string(m.feature_names.size()) + " names but features.count is " + std::to_string(count));
  }
  {
    const YAML::Node config = features["config"];
    if (config.IsDefined() && !config.IsNull())
    {
      requireMap(config, "features.config");
      std::set<std::string> seen;
      for (const auto& kv : config)
      {
        const std::string key = readString(kv.first, "features.config key");
        if (!seen.insert(key).second)
        {
          fail(at("features.config." + key, kv.first), "duplicate key");
        }
        m.feature_config.emplace_back(key, readDouble(kv.second, "features.config." + key));
      }
    }
  }
  m.scanner = readPairs(root["scanner"], "scanner");
  m.training = readPairs(root["training"], "training");

  const YAML::Node list = requireMap(child(root, "decision_list", "file"), "decision_list");
  const YAML::Node order_node = child(list, "order", "decision_list");
  const std::vector<std::string> order_names = readStrings(order_node, "decision_list.order");
  std::vector<int> order;
  for (std::size_t i = 0; i < order_names.size(); ++i)
  {
    order.push_back(classIndex(m.classes, order_names[i], order_node[i], "decision_list.order"));
  }
  if (std::set<int>(order.begin(), order.end()).size() != m.classes.size() || order.size() != m.classes.size())
  {
    fail(at("decision_list.order", order_node), "must list every class exactly once");
  }
  const YAML::Node stages_node = requireSequence(child(list, "stages", "decision_list"), "decision_list.stages");
  if (stages_node.size() != m.classes.size() - 1)
  {
    fail(at("decision_list.stages", stages_node), "has " + std::to_string(stages_node.size()) + " stages, " +
                                                      std::to_string(m.classes.size()) + " classes need " +
                                                      std::to_string(m.classes.size() - 1));
  }
  std::vector<DecisionStage> stages;
  for (std::size_t k = 0; k < stages_node.size(); ++k)
  {
    const std::string sw = "decision_list.stages[" + std::to_string(k) + "]";
    const YAML::Node sn = requireMap(stages_node[k], sw);
    DecisionStage stage;
    const YAML::Node pos = child(sn, "positive", sw);
    stage.positive = classIndex(m.classes, readString(pos, sw + ".positive"), pos, sw + ".positive");
    if (stage.positive != order[k])
    {
      fail(at(sw + ".positive", pos),
           "is '" + pos.Scalar() + "' but decision_list.order has '" + order_names[k] + "' at this position");
    }
    const YAML::Node neg = child(sn, "negatives", sw);
    const std::vector<std::string> neg_names = readStrings(neg, sw + ".negatives");
    for (std::size_t i = 0; i < neg_names.size(); ++i)
    {
      stage.negatives.push_back(classIndex(m.classes, neg_names[i], neg[i], sw + ".negatives"));
    }
    if (stage.negatives != std::vector<int>(order.begin() + static_cast<std::ptrdiff_t>(k) + 1, order.end()))
    {
      fail(at(sw + ".negatives", neg), "must be the classes after '" + order_names[k] + "' in decision_list.order");
    }
    const YAML::Node cal = requireMap(child(sn, "calibration", sw), sw + ".calibration");
    const double a = readFinite(child(cal, "a", sw + ".calibration"), sw + ".calibration.a");
    const double b = readFinite(child(cal, "b", sw + ".calibration"), sw + ".calibration.b");
    if (!(a > 0.0))
    {
      fail(at(sw + ".calibration.a", cal["a"]), "must be > 0");
    }
    const YAML::Node rounds_node = child(sn, "rounds", sw);
    const long long rounds = readInt(rounds_node, sw + ".rounds");
    const YAML::Node stumps_node = requireSequence(child(sn, "stumps", sw), sw + ".stumps");
    if (rounds < 0 || static_cast<std::size_t>(rounds) != stumps_node.size())
    {
      fail(at(sw + ".rounds", rounds_node),
           std::to_string(rounds) + " does not match the " + std::to_string(stumps_node.size()) + " stumps");
    }
    std::vector<WeakClassifier> stumps;
    for (std::size_t t = 0; t < stumps_node.size(); ++t)
    {
      const std::string tw = sw + ".stumps[" + std::to_string(t) + "]";
      const YAML::Node tn = requireMap(stumps_node[t], tw);
      WeakClassifier w;
      const YAML::Node fnode = child(tn, "feature", tw);
      const long long f = readInt(fnode, tw + ".feature");
      if (f < 0 || f >= count)
      {
        fail(at(tw + ".feature", fnode), std::to_string(f) + " is out of range [0, " + std::to_string(count) + ")");
      }
      w.feature = static_cast<int>(f);
      const YAML::Node name = tn["name"];
      if (name.IsDefined() && !name.IsNull() &&
          readString(name, tw + ".name") != m.feature_names[static_cast<std::size_t>(f)])
      {
        fail(at(tw + ".name", name), "'" + name.Scalar() + "' but feature " + std::to_string(f) + " is '" +
                                         m.feature_names[static_cast<std::size_t>(f)] + "'");
      }
      const YAML::Node kind = child(tn, "kind", tw);
      if (!parseWeakLearnerKind(readString(kind, tw + ".kind"), &w.kind))
      {
        fail(at(tw + ".kind", kind), "'" + kind.Scalar() + "' is neither 'threshold' nor 'interval'");
      }
      const YAML::Node pol = child(tn, "polarity", tw);
      const long long p = readInt(pol, tw + ".polarity");
      if (p != 1 && p != -1)
      {
        fail(at(tw + ".polarity", pol), std::to_string(p) + " is not +1 or -1");
      }
      w.polarity = static_cast<int>(p);
      if (w.kind == WeakLearnerKind::THRESHOLD)
      {
        w.theta = readFinite(child(tn, "theta", tw), tw + ".theta");
      }
      else
      {
        w.theta_lo = readFinite(child(tn, "theta_lo", tw), tw + ".theta_lo");
        w.theta_hi = readFinite(child(tn, "theta_hi", tw), tw + ".theta_hi");
        if (!(w.theta_lo < w.theta_hi))
        {
          fail(at(tw, tn), "theta_lo must be < theta_hi");
        }
      }
      const YAML::Node alpha = child(tn, "alpha", tw);
      w.alpha = readFinite(alpha, tw + ".alpha");
      if (w.alpha < 0.0)
      {
        fail(at(tw + ".alpha", alpha), "must be >= 0");
      }
      stumps.push_back(w);
    }
    stage.booster = BinaryBooster(std::move(stumps), a, b);
    // Optional training statistics at T (kept in the record; NaN for the other rounds).
    BinaryTrainingRecord* rec = stage.booster.mutableRecord();
    for (const char* key : {"training_error", "validation_error"})
    {
      const YAML::Node e = sn[key];
      if (e.IsDefined() && !e.IsNull() && rounds > 0)
      {
        std::vector<double>& curve = std::string(key) == "training_error" ? rec->training_error : rec->validation_error;
        curve.assign(static_cast<std::size_t>(rounds), std::numeric_limits<double>::quiet_NaN());
        curve.back() = readDouble(e, sw + "." + key);
      }
    }
    stages.push_back(std::move(stage));
  }
  try
  {
    m.classifier = DecisionList(m.classes, std::move(stages));
  }
  catch (const std::invalid_argument& e)
  {
    fail("decision_list", e.what());
  }
  const YAML::Node hmm = root["hmm"];
  if (hmm.IsDefined() && !hmm.IsNull())
  {
    m.hmm = parseHmm(requireMap(hmm, "hmm"), m.classes);
    m.hmm_notes = readPairs(hmm["notes"], "hmm.notes");
  }
  const YAML::Node vision = root["vision"];
  if (vision.IsDefined() && !vision.IsNull())
  {
    const YAML::Node types = child(requireMap(vision, "vision"), "types", "vision");
    m.vision_types = readStrings(types, "vision.types");
    if (m.vision_types.size() > m.feature_names.size())
    {
      fail(at("vision.types", types), "more vision types than features");
    }
    const std::size_t first = m.feature_names.size() - m.vision_types.size();
    for (std::size_t i = 0; i < m.vision_types.size(); ++i)
    {
      if (m.feature_names[first + i] != visionFeatureName(m.vision_types[i]))
      {
        fail(at("vision.types", types),
             "feature " + std::to_string(first + i) + " should be '" + visionFeatureName(m.vision_types[i]) + "'");
      }
    }
  }
  return m;
}

void emitPairs(YAML::Emitter* out, const char* key, const std::vector<std::pair<std::string, std::string>>& pairs)
{
  *out << YAML::Key << key << YAML::Value;
  if (pairs.empty())
  {
    *out << YAML::Flow;
  }
  *out << YAML::BeginMap;
  for (const auto& kv : pairs)
  {
    *out << YAML::Key << kv.first << YAML::Value << kv.second;
  }
  *out << YAML::EndMap;
}

template <typename Pair>
bool uniqueKeys(const std::vector<Pair>& pairs, const char* what, std::string* error)
{
  std::set<std::string> seen;
  for (const auto& kv : pairs)
  {
    if (kv.first.empty() || !seen.insert(kv.first).second)
    {
      *error = std::string(what) + ": key '" + kv.first + "' is empty or repeated";
      return false;
    }
  }
  return true;
}

void setError(std::string* error, const std::string& text)
{
  if (error != nullptr)
  {
    *error = text;
  }
}

}  // namespace

bool placeModelToYaml(const PlaceModel& model, std::string* yaml, std::string* error)
{
  std::string problem;
  const DecisionList& list = model.classifier;
  if (!list.valid())
  {
    problem = "the classifier is empty (not trained)";
  }
  else if (model.classes != list.classes())
  {
    problem = "classes differ from the classifier's classes";
  }
  else if (model.feature_names.empty())
  {
    problem = "no feature names";
  }
  else if (list.requiredFeatures() > static_cast<int>(model.feature_names.size()))
  {
    problem = "the classifier uses feature " + std::to_string(list.requiredFeatures() - 1) + " but only " +
              std::to_string(model.feature_names.size()) + " feature names are given";
  }
  if (problem.empty())
  {
    for (const DecisionStage& s : list.stages())
    {
      bool finite = std::isfinite(s.booster.calibrationA()) && std::isfinite(s.booster.calibrationB());
      for (const WeakClassifier& w : s.booster.stumps())
      {
        finite = finite && std::isfinite(w.alpha) && std::isfinite(w.theta) && std::isfinite(w.theta_lo) &&
                 std::isfinite(w.theta_hi);
      }
      if (!finite)
      {
        problem = "stage '" + list.classes()[static_cast<std::size_t>(s.positive)] + "' has a non-finite number";
        break;
      }
    }
  }
  if (problem.empty())
  {
    uniqueKeys(model.feature_config, "features.config", &problem);
  }
  if (problem.empty())
  {
    uniqueKeys(model.scanner, "scanner", &problem);
  }
  if (problem.empty())
  {
    uniqueKeys(model.training, "training", &problem);
  }
  if (problem.empty() && model.hmm)
  {
    if (model.hmm->classes != model.classes)
    {
      problem = "hmm: classes differ from the model's classes";
    }
    else if (!model.hmm->validate(&problem))
    {
      problem = "hmm: " + problem;
    }
  }
  if (problem.empty())
  {
    uniqueKeys(model.hmm_notes, "hmm.notes", &problem);
  }
  if (problem.empty() && !model.vision_types.empty())
  {
    if (model.vision_types.size() > model.feature_names.size())
    {
      problem = "vision: more vision types than features";
    }
    else
    {
      const std::size_t first = model.feature_names.size() - model.vision_types.size();
      for (std::size_t i = 0; i < model.vision_types.size() && problem.empty(); ++i)
      {
        if (model.feature_names[first + i] != visionFeatureName(model.vision_types[i]))
        {
          problem = "vision: feature " + std::to_string(first + i) + " should be '" +
                    visionFeatureName(model.vision_types[i]) + "'";
        }
      }
    }
  }
  if (!problem.empty())
  {
    setError(error, problem);
    return false;
  }

  YAML::Emitter out;
  out << YAML::Comment(
      "semantic_places place model: a decision list of binary AdaBoost classifiers (Rottmann et al. 2005).\n"
      "Stage k: F(x) = sum alpha h(x) over its stumps; positive when F > 0, else the next stage; the last class\n"
      "in order is the default. threshold: h = +1 if polarity*f < polarity*theta else -1 (Eq. 1);\n"
      "interval: h = polarity if theta_lo < f < theta_hi else -polarity (Eq. 2).\n"
      "P_k = 1/(1+exp(-2(a F + b))); P(c_k|x) = P_k prod_{j<k} (1 - P_j), the last class gets the rest.");
  out << YAML::BeginMap;
  out << YAML::Key << "format" << YAML::Value << PLACE_MODEL_FORMAT;
  out << YAML::Key << "format_version" << YAML::Value << PLACE_MODEL_FORMAT_VERSION;
  out << YAML::Key << "created_by" << YAML::Value << model.created_by;
  out << YAML::Key << "classes" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& c : model.classes)
  {
    out << c;
  }
  out << YAML::EndSeq;

  out << YAML::Key << "features" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "set_id" << YAML::Value << model.feature_set_id;
  out << YAML::Key << "version" << YAML::Value << model.feature_version;
  out << YAML::Key << "count" << YAML::Value << model.feature_names.size();
  out << YAML::Key << "names" << YAML::Value << YAML::BeginSeq;
  for (const std::string& n : model.feature_names)
  {
    out << n;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "config" << YAML::Value;
  if (model.feature_config.empty())
  {
    out << YAML::Flow;
  }
  out << YAML::BeginMap;
  for (const auto& kv : model.feature_config)
  {
    out << YAML::Key << kv.first << YAML::Value << formatDouble(kv.second);
  }
  out << YAML::EndMap;
  out << YAML::EndMap;

  emitPairs(&out, "scanner", model.scanner);
  emitPairs(&out, "training", model.training);

  out << YAML::Key << "decision_list" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "order" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int c : list.order())
  {
    out << list.classes()[static_cast<std::size_t>(c)];
  }
  out << YAML::EndSeq;
  out << YAML::Key << "stages" << YAML::Value << YAML::BeginSeq;
  for (const DecisionStage& s : list.stages())
  {
    const BinaryBooster& b = s.booster;
    out << YAML::BeginMap;
    out << YAML::Key << "positive" << YAML::Value << list.classes()[static_cast<std::size_t>(s.positive)];
    out << YAML::Key << "negatives" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int c : s.negatives)
    {
      out << list.classes()[static_cast<std::size_t>(c)];
    }
    out << YAML::EndSeq;
    out << YAML::Key << "calibration" << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "a" << YAML::Value << formatDouble(b.calibrationA());
    out << YAML::Key << "b" << YAML::Value << formatDouble(b.calibrationB());
    out << YAML::EndMap;
    out << YAML::Key << "rounds" << YAML::Value << b.rounds();
    const double train_err = b.record().selectedTrainingError();
    const double val_err = b.record().selectedValidationError();
    if (std::isfinite(train_err))
    {
      out << YAML::Key << "training_error" << YAML::Value << formatDouble(train_err);
    }
    if (std::isfinite(val_err))
    {
      out << YAML::Key << "validation_error" << YAML::Value << formatDouble(val_err);
    }
    out << YAML::Key << "stumps" << YAML::Value << YAML::BeginSeq;
    for (const WeakClassifier& w : b.stumps())
    {
      out << YAML::Flow << YAML::BeginMap;
      out << YAML::Key << "feature" << YAML::Value << w.feature;
      out << YAML::Key << "name" << YAML::Value << model.feature_names[static_cast<std::size_t>(w.feature)];
      out << YAML::Key << "kind" << YAML::Value << weakLearnerKindName(w.kind);
      out << YAML::Key << "polarity" << YAML::Value << w.polarity;
      if (w.kind == WeakLearnerKind::THRESHOLD)
      {
        out << YAML::Key << "theta" << YAML::Value << formatDouble(w.theta);
      }
      else
      {
        out << YAML::Key << "theta_lo" << YAML::Value << formatDouble(w.theta_lo);
        out << YAML::Key << "theta_hi" << YAML::Value << formatDouble(w.theta_hi);
      }
      out << YAML::Key << "alpha" << YAML::Value << formatDouble(w.alpha);
      out << YAML::EndMap;
    }
    out << YAML::EndSeq;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  if (model.hmm)
  {
    const HmmModel& h = *model.hmm;
    out << YAML::Key << "hmm" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "classes" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const std::string& c : h.classes)
    {
      out << c;
    }
    out << YAML::EndSeq;
    out << YAML::Key << "move_threshold_m" << YAML::Value << formatDouble(h.move_threshold_m);
    out << YAML::Key << "move_threshold_rad" << YAML::Value << formatDouble(h.move_threshold_rad);
    out << YAML::Key << "move_step_m" << YAML::Value << formatDouble(h.move_step_m);
    emitMatrix(&out, "observation", h.observation, h.size());
    emitMatrix(&out, "transition_move", h.transition_move, h.size());
    emitMatrix(&out, "transition_stay", h.transition_stay, h.size());
    emitPairs(&out, "notes", model.hmm_notes);
    out << YAML::EndMap;
  }
  if (!model.vision_types.empty())
  {
    out << YAML::Key << "vision" << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "types" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const std::string& t : model.vision_types)
    {
      out << t;
    }
    out << YAML::EndSeq;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  if (!out.good())
  {
    setError(error, std::string("YAML emitter failed: ") + out.GetLastError());
    return false;
  }
  *yaml = std::string(out.c_str()) + "\n";
  return true;
}

bool placeModelFromYaml(const std::string& yaml, const std::string& source, PlaceModel* model, std::string* error)
{
  try
  {
    const YAML::Node root = YAML::Load(yaml);
    PlaceModel parsed = parseModel(root);
    *model = std::move(parsed);
    return true;
  }
  catch (const ModelError& e)
  {
    setError(error, source + ": " + e.what());
  }
  catch (const YAML::ParserException& e)
  {
    setError(error, source + ": not valid YAML: " + e.msg + " (line " + std::to_string(e.mark.line + 1) + ", column " +
                        std::to_string(e.mark.column + 1) + ")");
  }
  catch (const YAML::Exception& e)
  {
    setError(error, source + ": malformed model: " + e.what());
  }
  catch (const std::exception& e)
  {
    setError(error, source + ": cannot read model: " + e.what());
  }
  catch (...)
  {
    setError(error, source + ": cannot read model: unknown error");
  }
  return false;
}

bool loadPlaceModel(const std::string& path, PlaceModel* model, std::string* error)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
  {
    setError(error, path + ": cannot open (" + std::strerror(errno) + ")");
    return false;
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
  {
    setError(error, path + ": not a regular file");
    return false;
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > MAX_PLACE_MODEL_BYTES)
  {
    setError(error, path + ": " + std::to_string(bytes) + " bytes, larger than the limit of " +
                        std::to_string(MAX_PLACE_MODEL_BYTES >> 20) +
                        " MiB for a place model (corrupt or not a model)");
    return false;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
  {
    setError(error, path + ": read error");
    return false;
  }
  const std::string contents = text.str();
  if (contents.find('\0') != std::string::npos)
  {
    setError(error, path + ": not a text (YAML) file");
    return false;
  }
  return placeModelFromYaml(contents, path, model, error);
}

bool savePlaceModel(const std::string& path, const PlaceModel& model, std::string* error)
{
  std::string yaml;
  std::string problem;
  try
  {
    if (!placeModelToYaml(model, &yaml, &problem))
    {
      setError(error, path + ": " + problem);
      return false;
    }
  }
  catch (const std::exception& e)
  {
    setError(error, path + ": cannot write model: " + e.what());
    return false;
  }
  return writeFileAtomic(path, yaml, error);
}

bool checkFeatureCompatibility(const PlaceModel& model, const std::string& set_id,
                               const std::vector<std::string>& names, std::string* error)
{
  if (model.feature_set_id != set_id)
  {
    setError(error, "the model was trained with feature set '" + model.feature_set_id + "', the extractor provides '" +
                        set_id + "'");
    return false;
  }
  if (model.feature_names.size() != names.size())
  {
    setError(error, "the model expects " + std::to_string(model.feature_names.size()) +
                        " features, the extractor provides " + std::to_string(names.size()));
    return false;
  }
  for (std::size_t f = 0; f < names.size(); ++f)
  {
    if (model.feature_names[f] != names[f])
    {
      setError(error, "feature " + std::to_string(f) + " is '" + model.feature_names[f] + "' in the model but '" +
                          names[f] + "' in the extractor");
      return false;
    }
  }
  if (model.classifier.requiredFeatures() > static_cast<int>(names.size()))
  {
    setError(error, "the classifier uses more features than the extractor provides");
    return false;
  }
  return true;
}

}  // namespace semantic_places
