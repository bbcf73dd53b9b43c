/**
 * @file ds_fusion.cpp
 * @brief Dempster-Shafer engine (Siemiatkowska et al. Eq. 2-13), full-frame Dempster and Yager rules.
 */
#include "semantic_places/core/ds_fusion.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace semantic_places
{
namespace
{
constexpr double TOTAL_CONFLICT_EPS = 1e-12;

std::string num(double v)
{
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

int popcount(uint32_t x)
{
  int n = 0;
  while (x != 0u)
  {
    x &= x - 1u;
    ++n;
  }
  return n;
}

/// S, S_n and K of Eq. 7-9.
void conjunctiveTerms(const BinaryMass& s, const BinaryMass& e, double* big_s, double* big_sn, double* k)
{
  *big_s = s.h * e.h + e.h * s.uh + e.uh * s.h;       // Eq. 7
  *big_sn = s.nh * e.nh + e.nh * s.uh + e.uh * s.nh;  // Eq. 8
  *k = s.h * e.nh + s.nh * e.h;                       // Eq. 9 (the conflict; the printed 1 - ... is a misprint)
}
}  // namespace

BinaryMass BinaryMass::fromSupport(double h, double nh)
{
  BinaryMass m;
  m.h = h;
  m.nh = nh;
  m.uh = 1.0 - h - nh;  // Eq. 3
  return m;
}

BinaryMass BinaryMass::vacuous()
{
  return BinaryMass{0.0, 0.0, 1.0};  // Eq. 4
}

bool BinaryMass::valid(double tol) const
{
  auto in01 = [tol](double v) { return std::isfinite(v) && v >= -tol && v <= 1.0 + tol; };
  return in01(h) && in01(nh) && in01(uh) && std::fabs(h + nh + uh - 1.0) <= tol;  // Eq. 2-3
}

bool parseCombinationRule(const std::string& text, CombinationRule* rule)
{
  if (text == "dempster")
  {
    *rule = CombinationRule::DEMPSTER;
    return true;
  }
  if (text == "yager")
  {
    *rule = CombinationRule::YAGER;
    return true;
  }
  return false;
}

std::string combinationRuleName(CombinationRule rule)
{
  return rule == CombinationRule::YAGER ? "yager" : "dempster";
}

BinaryMass combineDempster(const BinaryMass& s, const BinaryMass& e, double* conflict)
{
  double big_s = 0.0, big_sn = 0.0, k = 0.0;
  conjunctiveTerms(s, e, &big_s, &big_sn, &k);
  const double norm = 1.0 - k;
  if (norm <= TOTAL_CONFLICT_EPS)
  {
    if (conflict != nullptr)
    {
      *conflict = 1.0;
    }
    return s;
  }
  if (conflict != nullptr)
  {
    *conflict = k;
  }
  BinaryMass out;
  out.h = big_s / norm;         // Eq. 5
  out.nh = big_sn / norm;       // Eq. 6
  out.uh = s.uh * e.uh / norm;  // the Theta cell of Dempster's rule (no printed equation)
  return out;
}

BinaryMass combineYager(const BinaryMass& s, const BinaryMass& e, double* conflict)
{
  double big_s = 0.0, big_sn = 0.0, k = 0.0;
  conjunctiveTerms(s, e, &big_s, &big_sn, &k);
  if (conflict != nullptr)
  {
    *conflict = k;
  }
  return BinaryMass{big_s, big_sn, s.uh * e.uh + k};
}

BinaryMass combine(CombinationRule rule, const BinaryMass& s, const BinaryMass& e, double* conflict)
{
  return rule == CombinationRule::YAGER ? combineYager(s, e, conflict) : combineDempster(s, e, conflict);
}

double belief(const BinaryMass& m)
{
  return m.h;
}

double plausibility(const BinaryMass& m)
{
  return m.h + m.uh;
}

double pignistic(const BinaryMass& m)
{
  return m.h + 0.5 * m.uh;
}

BinaryMass discount(const BinaryMass& m, double alpha)
{
  return BinaryMass{alpha * m.h, alpha * m.nh, 1.0 - alpha * (m.h + m.nh)};
}

// ---------------------------------------------------------------------------------------------------------------------
FrameMass::FrameMass(int num_classes) : num_classes_(num_classes)
{
  if (num_classes < 1 || num_classes > 31)
  {
    throw std::invalid_argument("FrameMass: the frame needs 1..31 classes");
  }
  focal_[theta()] = 1.0;
}

int FrameMass::numClasses() const
{
  return num_classes_;
}

uint32_t FrameMass::theta() const
{
  return (1u << num_classes_) - 1u;
}

double FrameMass::mass(uint32_t set) const
{
  const auto it = focal_.find(set);
  return it == focal_.end() ? 0.0 : it->second;
}

void FrameMass::setMass(uint32_t set, double value)
{
  if ((set & ~theta()) != 0u)
  {
    throw std::invalid_argument("FrameMass::setMass: set outside the frame");
  }
  if (value == 0.0)
  {
    focal_.erase(set);
  }
  else
  {
    focal_[set] = value;
  }
}

const std::map<uint32_t, double>& FrameMass::focal() const
{
  return focal_;
}

namespace
{
/// The unnormalised conjunctive combination; returns the conflict (mass of the empty set), not stored.
std::map<uint32_t, double> conjunctive(const std::map<uint32_t, double>& a, const std::map<uint32_t, double>& b,
                                       double* k)
{
  std::map<uint32_t, double> out;
  *k = 0.0;
  for (const auto& fa : a)
  {
    for (const auto& fb : b)
    {
      const uint32_t c = fa.first & fb.first;
      const double v = fa.second * fb.second;
      if (c == 0u)
      {
        *k += v;
      }
      else
      {
        out[c] += v;
      }
    }
  }
  return out;
}
}  // namespace

FrameMass FrameMass::combineDempster(const FrameMass& other, double* conflict) const
{
  if (other.num_classes_ != num_classes_)
  {
    throw std::invalid_argument("FrameMass::combineDempster: frames differ");
  }
  double k = 0.0;
  std::map<uint32_t, double> c = conjunctive(focal_, other.focal_, &k);
  if (conflict != nullptr)
  {
    *conflict = k >= 1.0 - TOTAL_CONFLICT_EPS ? 1.0 : k;
  }
  if (k >= 1.0 - TOTAL_CONFLICT_EPS)
  {
    return *this;
  }
  FrameMass out(num_classes_);
  out.focal_.clear();
  for (const auto& f : c)
  {
    if (f.second > 0.0)
    {
      out.focal_[f.first] = f.second / (1.0 - k);
    }
  }
  return out;
}

FrameMass FrameMass::combineYager(const FrameMass& other, double* conflict) const
{
  if (other.num_classes_ != num_classes_)
  {
    throw std::invalid_argument("FrameMass::combineYager: frames differ");
  }
  double k = 0.0;
  std::map<uint32_t, double> c = conjunctive(focal_, other.focal_, &k);
  if (conflict != nullptr)
  {
    *conflict = k;
  }
  FrameMass out(num_classes_);
  out.focal_.clear();
  for (const auto& f : c)
  {
    if (f.second > 0.0)
    {
      out.focal_[f.first] = f.second;
    }
  }
  if (k > 0.0)
  {
    out.focal_[theta()] += k;
  }
  return out;
}

double FrameMass::belief(uint32_t set) const
{
  double b = 0.0;
  for (const auto& f : focal_)
  {
    if (f.first != 0u && (f.first & ~set) == 0u)
    {
      b += f.second;
    }
  }
  return b;
}

double FrameMass::plausibility(uint32_t set) const
{
  double p = 0.0;
  for (const auto& f : focal_)
  {
    if ((f.first & set) != 0u)
    {
      p += f.second;
    }
  }
  return p;
}

std::vector<double> FrameMass::pignistic() const
{
  std::vector<double> p(static_cast<std::size_t>(num_classes_), 0.0);
  double empty = 0.0;
  for (const auto& f : focal_)
  {
    if (f.first == 0u)
    {
      empty += f.second;
      continue;
    }
    const double share = f.second / popcount(f.first);
    for (int k = 0; k < num_classes_; ++k)
    {
      if ((f.first >> k) & 1u)
      {
        p[static_cast<std::size_t>(k)] += share;
      }
    }
  }
  if (empty > 0.0 && empty < 1.0)
  {
    for (double& v : p)
    {
      v /= 1.0 - empty;
    }
  }
  return p;
}

FrameMass FrameMass::fromBinary(const std::vector<BinaryMass>& per_class, double* conflict)
{
  const int m = static_cast<int>(per_class.size());
  FrameMass out(m);
  double keep = 1.0;
  for (int k = 0; k < m; ++k)
  {
    const BinaryMass& b = per_class[static_cast<std::size_t>(k)];
    if (b.h == 0.0 && b.nh == 0.0)
    {
      continue;
    }
    FrameMass simple(m);
    simple.focal_.clear();
    const uint32_t single = 1u << k;
    simple.setMass(single, b.h);
    if (m > 1)
    {
      simple.setMass(out.theta() & ~single, b.nh);
    }
    simple.focal_[out.theta()] += b.uh;
    double kk = 0.0;
    out = out.combineDempster(simple, &kk);
    keep *= 1.0 - kk;
  }
  if (conflict != nullptr)
  {
    *conflict = 1.0 - keep;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------------------------
int MassTable::classIndex(const std::string& name) const
{
  const auto it = std::find(classes.begin(), classes.end(), name);
  return it == classes.end() ? -1 : static_cast<int>(it - classes.begin());
}

const ObjectMasses* MassTable::find(const std::string& type) const
{
  const auto it = objects.find(type);
  return it == objects.end() ? nullptr : &it->second;
}

bool learnMasses(const IncidenceCounts& counts, const std::vector<std::string>& classes, double discount_n0,
                 MassTable* table, std::string* error)
{
  if (classes.empty())
  {
    *error = "no classes";
    return false;
  }
  if (!(discount_n0 >= 0.0) || !std::isfinite(discount_n0))
  {
    *error = "discount_n0 must be finite and >= 0";
    return false;
  }
  MassTable t;
  t.classes = classes;
  t.discount_n0 = discount_n0;
  for (const auto& c : classes)
  {
    const auto it = counts.places.find(c);
    if (it == counts.places.end() || it->second <= 0)
    {
      *error = "class '" + c + "' has no training places";
      return false;
    }
    t.places[c] = it->second;
  }
  const double big_m = static_cast<double>(classes.size());
  for (const auto& obj : counts.seen_in)
  {
    std::vector<double> a(classes.size(), 0.0);
    int support = 0;
    for (std::size_t k = 0; k < classes.size(); ++k)
    {
      const auto it = obj.second.find(classes[k]);
      const int n = it == obj.second.end() ? 0 : it->second;
      if (n < 0 || n > t.places[classes[k]])
      {
        *error = "object '" + obj.first + "': count " + std::to_string(n) + " in class '" + classes[k] +
                 "' is outside [0, places]";
        return false;
      }
      a[k] = static_cast<double>(n) / t.places[classes[k]];  // a_i^k: incidence
      support += n;
    }
    double s = 0.0;
    for (double v : a)
    {
      s += v;
    }
    s /= big_m;  // Eq. 10
    ObjectMasses om;
    om.support = support;
    const double alpha = discount_n0 > 0.0 ? support / (support + discount_n0) : 1.0;
    for (std::size_t k = 0; k < classes.size(); ++k)
    {
      BinaryMass bm;
      if (a[k] - s > 0.0)  // Eq. 11
      {
        bm = BinaryMass::fromSupport(a[k] - s, 0.0);  // Eq. 12
      }
      else
      {
        bm = BinaryMass::fromSupport(0.0, s - a[k]);  // Eq. 13
      }
      om.per_class.push_back(discount_n0 > 0.0 ? discount(bm, alpha) : bm);
    }
    t.objects[obj.first] = om;
    t.incidence[obj.first] = a;
  }
  *table = std::move(t);
  return true;
}

std::size_t AreaMasses::bin(double area) const
{
  return static_cast<std::size_t>(std::upper_bound(edges.begin(), edges.end(), area) - edges.begin());
}

namespace
{
bool checkEdges(const std::vector<double>& edges, std::string* error)
{
  if (edges.empty() || edges.size() > 100)
  {
    *error = "room area edges: 1 to 100 values are required";
    return false;
  }
  for (std::size_t i = 0; i < edges.size(); ++i)
  {
    if (!std::isfinite(edges[i]) || edges[i] <= 0.0 || (i > 0 && edges[i] <= edges[i - 1]))
    {
      *error = "room area edges must be finite, > 0 and strictly ascending (m^2)";
      return false;
    }
  }
  return true;
}
}  // namespace

bool learnAreaMasses(const std::vector<AreaSample>& rooms, const std::vector<double>& edges, const MassTable& table,
                     double discount_n0, AreaMasses* area, std::string* error)
{
  if (!checkEdges(edges, error))
  {
    return false;
  }
  AreaMasses out;
  out.edges = edges;
  // Each bin is a pseudo-object "contained" by the rooms whose area falls in it (Eq. 10-13 unchanged).
  IncidenceCounts counts;
  for (const auto& r : rooms)
  {
    if (r.cls == "corridor" || table.classIndex(r.cls) < 0)
    {
      continue;
    }
    if (!(std::isfinite(r.area) && r.area >= 0.0))
    {
      *error = "room of class '" + r.cls + "': area must be finite and >= 0";
      return false;
    }
    ++counts.places[r.cls];
    ++counts.seen_in["bin" + std::to_string(out.bin(r.area))][r.cls];
  }
  std::vector<std::string> room_classes;
  for (const auto& c : table.classes)
  {
    if (counts.places.count(c) != 0u)
    {
      room_classes.push_back(c);
    }
  }
  if (room_classes.size() < 2)
  {
    *error = "room areas: at least two room classes (other than corridor) with training rooms are required";
    return false;
  }
  MassTable learned;
  if (!learnMasses(counts, room_classes, discount_n0, &learned, error))
  {
    return false;
  }
  const std::size_t m = table.classes.size();
  for (std::size_t b = 0; b <= edges.size(); ++b)
  {
    std::vector<BinaryMass> per_class(m, BinaryMass::vacuous());
    std::vector<double> inc(m, 0.0);
    // A bin without training rooms has a = 0 for every class, s = 0: Eq. 10-13 give (0, 0, 1), left vacuous.
    const std::string key = "bin" + std::to_string(b);
    const ObjectMasses* om = learned.find(key);
    for (std::size_t j = 0; om != nullptr && j < room_classes.size(); ++j)
    {
      const auto k = static_cast<std::size_t>(table.classIndex(room_classes[j]));
      per_class[k] = om->per_class[j];
      inc[k] = learned.incidence.at(key)[j];
    }
    out.per_bin.push_back(per_class);
    out.incidence.push_back(inc);
  }
  out.places = counts.places;
  *area = std::move(out);
  return true;
}

// ---------------------------------------------------------------------------------------------------------------------
namespace
{
bool parseMassTableNode(const YAML::Node& root, const std::string& where, MassTable* table, std::string* error)
{
  auto fail = [&](const std::string& why)
  {
    *error = where + ": " + why;
    return false;
  };
  try
  {
    if (!root.IsMap() || !root["format"] || root["format"].as<std::string>() != "semantic_places/ds_masses")
    {
      return fail("not a semantic_places/ds_masses file (format key)");
    }
    if (!root["format_version"] || root["format_version"].as<int>() != 1)
    {
      return fail("unsupported format_version (expected 1)");
    }
    MassTable t;
    if (!root["classes"] || !root["classes"].IsSequence() || root["classes"].size() == 0)
    {
      return fail("classes: a non-empty list is required");
    }
    t.classes = root["classes"].as<std::vector<std::string>>();
    if (root["places"])
    {
      t.places = root["places"].as<std::map<std::string, int>>();
    }
    if (root["incidence"])
    {
      t.incidence = root["incidence"].as<std::map<std::string, std::vector<double>>>();
    }
    if (root["discount_n0"])
    {
      t.discount_n0 = root["discount_n0"].as<double>();
    }
    if (root["source"])
    {
      t.source = root["source"].as<std::string>();
    }
    const YAML::Node masses = root["masses"];
    if (!masses || !masses.IsMap())
    {
      return fail("masses: a mapping object -> {class: [m_h, m_nh, m_uh]} is required");
    }
    for (const auto& obj : masses)
    {
      const std::string type = obj.first.as<std::string>();
      if (!obj.second.IsMap())
      {
        return fail("masses." + type + ": a mapping class -> [m_h, m_nh, m_uh] is required");
      }
      ObjectMasses om;
      om.per_class.assign(t.classes.size(), BinaryMass::vacuous());
      for (const auto& cm : obj.second)
      {
        const std::string cls = cm.first.as<std::string>();
        const int k = t.classIndex(cls);
        if (k < 0)
        {
          return fail("masses." + type + "." + cls + ": class not in classes");
        }
        const auto v = cm.second.as<std::vector<double>>();
        if (v.size() != 3)
        {
          return fail("masses." + type + "." + cls + ": expected [m_h, m_nh, m_uh]");
        }
        BinaryMass bm{v[0], v[1], v[2]};
        if (!bm.valid(1e-4))
        {
          return fail("masses." + type + "." + cls + ": masses must be in [0, 1] and sum to 1 (Eq. 2-3)");
        }
        om.per_class[static_cast<std::size_t>(k)] = bm;
      }
      if (root["support"] && root["support"][type])
      {
        om.support = root["support"][type].as<int>();
      }
      t.objects[type] = om;
    }
    if (const YAML::Node ra = root["room_area"])
    {
      if (!ra.IsMap() || !ra["edges"] || !ra["masses"] || !ra["masses"].IsSequence())
      {
        return fail("room_area: a mapping with edges: [m^2, ...] and masses: [{class: [m_h, m_nh, m_uh]}, ...]");
      }
      AreaMasses area;
      area.edges = ra["edges"].as<std::vector<double>>();
      std::string why;
      if (!checkEdges(area.edges, &why))
      {
        return fail("room_area." + why);
      }
      if (ra["masses"].size() != area.edges.size() + 1)
      {
        return fail("room_area.masses: expected " + std::to_string(area.edges.size() + 1) +
                    " bins (one more than edges), got " + std::to_string(ra["masses"].size()));
      }
      if (ra["places"])
      {
        area.places = ra["places"].as<std::map<std::string, int>>();
      }
      if (ra["incidence"])
      {
        area.incidence = ra["incidence"].as<std::vector<std::vector<double>>>();
        const bool bins_ok = area.incidence.empty() || area.incidence.size() == area.edges.size() + 1;
        const std::size_t classes = t.classes.size();
        if (!bins_ok || std::any_of(area.incidence.begin(), area.incidence.end(),
                                    [classes](const std::vector<double>& inc) { return inc.size() != classes; }))
        {
          return fail("room_area.incidence: one list per bin with one value per class is required");
        }
      }
      std::size_t b = 0;
      for (const auto& bin : ra["masses"])
      {
        const std::string at = "room_area.masses[" + std::to_string(b++) + "]";
        if (!bin.IsMap())
        {
          return fail(at + ": a mapping class -> [m_h, m_nh, m_uh] is required");
        }
        std::vector<BinaryMass> per_class(t.classes.size(), BinaryMass::vacuous());
        for (const auto& cm : bin)
        {
          const std::string cls = cm.first.as<std::string>();
          const int k = t.classIndex(cls);
          const auto v = cm.second.as<std::vector<double>>();
          if (k < 0)
          {
            return fail(at + "." + cls + ": class not in classes");
          }
          if (v.size() != 3 || !BinaryMass{v[0], v[1], v[2]}.valid(1e-4))
          {
            return fail(at + "." + cls + ": expected [m_h, m_nh, m_uh] in [0, 1] summing to 1");
          }
          per_class[static_cast<std::size_t>(k)] = BinaryMass{v[0], v[1], v[2]};
        }
        area.per_bin.push_back(per_class);
      }
      t.area = std::move(area);
    }
    *table = std::move(t);
    return true;
  }
  catch (const YAML::Exception& e)
  {
    return fail(std::string("YAML error: ") + e.what());
  }
}
}  // namespace

bool parseMassTable(const std::string& yaml_text, MassTable* table, std::string* error)
{
  try
  {
    return parseMassTableNode(YAML::Load(yaml_text), "<yaml>", table, error);
  }
  catch (const YAML::Exception& e)
  {
    *error = std::string("<yaml>: YAML error: ") + e.what();
    return false;
  }
}

bool loadMassTable(const std::string& path, MassTable* table, std::string* error)
{
  std::ifstream in(path);
  if (!in)
  {
    *error = path + ": cannot open";
    return false;
  }
  try
  {
    return parseMassTableNode(YAML::LoadFile(path), path, table, error);
  }
  catch (const YAML::Exception& e)
  {
    *error = path + ": YAML error: " + e.what();
    return false;
  }
}

std::string massTableYaml(const MassTable& t)
{
  std::ostringstream os;
  os << "# Dempster-Shafer masses per object type and class (Siemiatkowska et al. Eq. 10-13), written by\n"
        "# learn_masses. incidence[object][k] = a_i^k, the fraction of the training places of class k in which the\n"
        "# object was seen; s_i = mean over the classes (Eq. 10); a - s > 0 gives m_h = a - s (Eq. 11-12), else\n"
        "# m_nh = s - a (Eq. 13); m_uh = 1 - m_h - m_nh. With discount_n0 > 0 the masses of an object seen in n\n"
        "# places are discounted by n / (n + discount_n0) (not in the paper). Object types absent here give no\n"
        "# evidence.\n";
  os << "format: semantic_places/ds_masses\nformat_version: 1\n";
  os << "source: \"" << t.source << "\"\n";
  os << "discount_n0: " << num(t.discount_n0) << "\n";
  os << "classes: [";
  for (std::size_t k = 0; k < t.classes.size(); ++k)
  {
    os << (k == 0 ? "" : ", ") << t.classes[k];
  }
  os << "]\n# Training places (rooms) per class.\nplaces: {";
  bool first = true;
  for (const auto& c : t.classes)
  {
    const auto it = t.places.find(c);
    os << (first ? "" : ", ") << c << ": " << (it == t.places.end() ? 0 : it->second);
    first = false;
  }
  os << "}\n# a_i^k per object, in the order of classes.\nincidence:" << (t.incidence.empty() ? " {}" : "") << "\n";
  for (const auto& inc : t.incidence)
  {
    os << "  " << inc.first << ": [";
    for (std::size_t k = 0; k < inc.second.size(); ++k)
    {
      os << (k == 0 ? "" : ", ") << num(inc.second[k]);
    }
    os << "]\n";
  }
  os << "# Places (over all classes) that contained each object.\nsupport:" << (t.objects.empty() ? " {}" : "") << "\n";
  for (const auto& o : t.objects)
  {
    os << "  " << o.first << ": " << o.second.support << "\n";
  }
  os << "# [m_h, m_nh, m_uh] per object and class.\nmasses:" << (t.objects.empty() ? " {}" : "") << "\n";
  for (const auto& o : t.objects)
  {
    os << "  " << o.first << ":\n";
    for (std::size_t k = 0; k < t.classes.size() && k < o.second.per_class.size(); ++k)
    {
      const BinaryMass& m = o.second.per_class[k];
      os << "    " << t.classes[k] << ": [" << num(m.h) << ", " << num(m.nh) << ", " << num(m.uh) << "]\n";
    }
  }
  if (!t.area.empty())
  {
    os << "# Our addition: masses from the room's floor area (Eq. 10-13 with each bin as a pseudo-object), learned "
          "over\n"
          "# the room classes in places (corridor excluded: vacuous). Bins [0, e0), [e0, e1), ..., [e_last, inf) m^2.\n"
          "room_area:\n  edges: [";
    for (std::size_t i = 0; i < t.area.edges.size(); ++i)
    {
      os << (i == 0 ? "" : ", ") << num(t.area.edges[i]);
    }
    os << "]\n  places: {";
    bool first_place = true;
    for (const auto& p : t.area.places)
    {
      os << (first_place ? "" : ", ") << p.first << ": " << p.second;
      first_place = false;
    }
    os << "}\n  incidence:\n";
    for (const auto& inc : t.area.incidence)
    {
      os << "    - [";
      for (std::size_t k = 0; k < inc.size(); ++k)
      {
        os << (k == 0 ? "" : ", ") << num(inc[k]);
      }
      os << "]\n";
    }
    os << "  masses:\n";
    for (const auto& bin : t.area.per_bin)
    {
      os << "    - {";
      for (std::size_t k = 0; k < t.classes.size() && k < bin.size(); ++k)
      {
        os << (k == 0 ? "" : ", ") << t.classes[k] << ": [" << num(bin[k].h) << ", " << num(bin[k].nh) << ", "
           << num(bin[k].uh) << "]";
      }
      os << "}\n";
    }
  }
  return os.str();
}

bool loadIncidenceCounts(const std::string& path, IncidenceCounts* counts, std::string* error)
{
  try
  {
    std::ifstream in(path);
    if (!in)
    {
      *error = path + ": cannot open";
      return false;
    }
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap() || !root["places"] || !root["seen_in"])
    {
      *error = path + ": expected keys places: {class: n} and seen_in: {object: {class: n}}";
      return false;
    }
    IncidenceCounts c;
    c.places = root["places"].as<std::map<std::string, int>>();
    c.seen_in = root["seen_in"].as<std::map<std::string, std::map<std::string, int>>>();
    *counts = std::move(c);
    return true;
  }
  catch (const YAML::Exception& e)
  {
    *error = path + ": YAML error: " + e.what();
    return false;
  }
}

std::string incidenceCountsYaml(const IncidenceCounts& counts)
{
  std::ostringstream os;
  os << "# Object incidence: places per class, and per object the places of each class that contained it.\n";
  os << "places: {";
  bool first = true;
  for (const auto& p : counts.places)
  {
    os << (first ? "" : ", ") << p.first << ": " << p.second;
    first = false;
  }
  os << "}\nseen_in:" << (counts.seen_in.empty() ? " {}" : "") << "\n";
  for (const auto& o : counts.seen_in)
  {
    os << "  " << o.first << ": {";
    first = true;
    for (const auto& c : o.second)
    {
      os << (first ? "" : ", ") << c.first << ": " << c.second;
      first = false;
    }
    os << "}\n";
  }
  return os.str();
}

}  // namespace semantic_places
