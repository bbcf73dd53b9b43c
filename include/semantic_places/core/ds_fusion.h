/**
 * @file ds_fusion.h
 * @brief Dempster-Shafer evidence engine of Siemiatkowska et al. ("Semantic place labelling method", Eq. 2-13).
 *
 * Two representations:
 *  - the paper's: one binary frame {A_k, not A_k} per class k, a state (m_h, m_nh, m_uh) per class (Eq. 2-4),
 *    updated by Eq. 5-9 (Dempster's rule on the binary frame, with Eq. 9 read as the conflict K itself: the printed
 *    K = 1 - ... divides by zero from the vacuous start; see ../shared/reference/dempster_shafer.md section 2);
 *  - the classic one: a mass function on the full frame of M mutually exclusive classes (focal sets as bit masks),
 *    with Dempster's and Yager's rules, belief, plausibility, conflict and the pignistic probability.
 * Masses per object type are learned from object-incidence data by Eq. 10-13 (learnMasses()).
 * Pure C++, no ROS. All functions are deterministic and free of global state.
 */
#ifndef SEMANTIC_PLACES_CORE_DS_FUSION_H
#define SEMANTIC_PLACES_CORE_DS_FUSION_H

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace semantic_places
{
/// Masses of one binary frame {A, not A}: m_h on {A}, m_nh on {not A}, m_uh on the whole frame (Eq. 2-3).
struct BinaryMass
{
  double h = 0.0;   ///< m_h: mass committed to the hypothesis
  double nh = 0.0;  ///< m_nh: mass committed against it
  double uh = 1.0;  ///< m_uh = 1 - m_h - m_nh, the uncertainty mass (Eq. 3)

  /// A triple from m_h and m_nh, m_uh = 1 - m_h - m_nh (Eq. 3).
  static BinaryMass fromSupport(double h, double nh);
  /// Eq. 4: the vacuous state (0, 0, 1), total initial uncertainty.
  static BinaryMass vacuous();
  /// True when every mass is in [0, 1] and they sum to 1 within tol (Eq. 2-3).
  bool valid(double tol = 1e-9) const;
};

/// Combination rules offered on the binary frames.
enum class CombinationRule
{
  DEMPSTER,  ///< Eq. 5-9 (normalised conjunctive): the paper's rule
  YAGER,     ///< conjunctive, the conflict moved onto the whole frame (commutative, not associative)
};

/// Parses "dempster" / "yager"; false for anything else.
bool parseCombinationRule(const std::string& text, CombinationRule* rule);
/// "dempster" / "yager".
std::string combinationRuleName(CombinationRule rule);

/**
 * Eq. 5-9: combines the state s with the evidence e by Dempster's rule on {A, not A}.
 *   S   = m_h m_h^i + m_h^i m_uh + m_uh^i m_h      (Eq. 7)
 *   S_n = m_nh m_nh^i + m_nh^i m_uh + m_uh^i m_nh  (Eq. 8)
 *   K   = m_h m_nh^i + m_nh m_h^i                  (Eq. 9, read as the conflict)
 *   m_h = S / (1 - K) (Eq. 5), m_nh = S_n / (1 - K) (Eq. 6), m_uh = m_uh m_uh^i / (1 - K).
 * @param conflict receives K when not null.
 * @return the combined state; total conflict (1 - K <= 1e-12, only (1,0,0) with (0,1,0)) returns s unchanged and
 *         sets *conflict to 1.
 */
BinaryMass combineDempster(const BinaryMass& s, const BinaryMass& e, double* conflict = nullptr);

/// Yager's rule on {A, not A}: (S, S_n, m_uh m_uh^i + K), S and S_n of Eq. 7-8, K of Eq. 9.
BinaryMass combineYager(const BinaryMass& s, const BinaryMass& e, double* conflict = nullptr);

/// combineDempster() or combineYager().
BinaryMass combine(CombinationRule rule, const BinaryMass& s, const BinaryMass& e, double* conflict = nullptr);

/// Bel(A) = m_h.
double belief(const BinaryMass& m);
/// Pl(A) = m_h + m_uh = 1 - m_nh.
double plausibility(const BinaryMass& m);
/// BetP(A) = m_h + m_uh / 2.
double pignistic(const BinaryMass& m);
/// Shafer discounting by reliability alpha in [0, 1]: (alpha m_h, alpha m_nh, 1 - alpha (m_h + m_nh)).
BinaryMass discount(const BinaryMass& m, double alpha);

/**
 * A mass function on the full frame of up to 31 mutually exclusive classes; focal sets are bit masks (bit k =
 * class k). m(empty) is kept only by the unnormalised steps; after normalise() it is 0.
 */
class FrameMass
{
public:
  /// The vacuous mass function m(Theta) = 1 on a frame of num_classes classes (1..31).
  explicit FrameMass(int num_classes = 1);

  int numClasses() const;
  /// The bit mask of the whole frame.
  uint32_t theta() const;
  /// Mass of focal set `set` (0 when not focal).
  double mass(uint32_t set) const;
  /// Sets m(set) (no normalisation); set must be a subset of theta().
  void setMass(uint32_t set, double value);
  /// The focal sets and their masses (m > 0), in increasing mask order.
  const std::map<uint32_t, double>& focal() const;

  /**
   * Dempster's rule m(C) = sum_{A cap B = C} m1(A) m2(B) / (1 - K), K = sum_{A cap B = empty} m1(A) m2(B).
   * @param conflict receives K. Total conflict (K = 1) returns *this unchanged with *conflict = 1.
   */
  FrameMass combineDempster(const FrameMass& other, double* conflict = nullptr) const;
  /// Yager's rule: the conjunctive combination with the conflict K moved onto Theta.
  FrameMass combineYager(const FrameMass& other, double* conflict = nullptr) const;

  /// Bel(A) = sum of m(B) over non-empty B subset of A.
  double belief(uint32_t set) const;
  /// Pl(A) = sum of m(B) over B intersecting A.
  double plausibility(uint32_t set) const;
  /// BetP(x) = sum_{B contains x} m(B) / |B| (m(empty) = 0), one value per class; sums to 1.
  std::vector<double> pignistic() const;

  /**
   * The full-frame image of per-class binary evidence: the Dempster combination over k of the simple functions
   * m({k}) = m_h^k, m(Theta \ {k}) = m_nh^k, m(Theta) = m_uh^k (the coarsening of each class frame, refined).
   * @param conflict receives the conflict of the whole combination (1 - prod(1 - K_step)).
   */
  static FrameMass fromBinary(const std::vector<BinaryMass>& per_class, double* conflict = nullptr);

private:
  int num_classes_;
  std::map<uint32_t, double> focal_;
};

/// The masses of one object type for every class (the order of MassTable::classes).
struct ObjectMasses
{
  std::vector<BinaryMass> per_class;
  int support = 0;  ///< training places that contained the type (0 when unknown)
};

/**
 * Our addition (not in the paper): masses from the room's floor area, learned by the same Eq. 10-13 with each area
 * bin as a pseudo-object that a room "contains" when its area falls in the bin. Learned over the room classes only
 * (the corridor is one place per building, its size says nothing about rooms): the corridor's entries are vacuous.
 * Bins: [0, edges[0]), [edges[0], edges[1]), ..., [edges.back(), inf), m^2.
 */
struct AreaMasses
{
  std::vector<double> edges;                     ///< m^2, ascending, > 0
  std::vector<std::vector<BinaryMass>> per_bin;  ///< edges.size() + 1 bins, per class of MassTable::classes
  std::map<std::string, int> places;             ///< training rooms per class the bins were learned from
  std::vector<std::vector<double>> incidence;    ///< per bin, per class: fraction of the class's rooms in the bin

  bool empty() const
  {
    return per_bin.empty();
  }
  /// The bin of an area (m^2).
  std::size_t bin(double area) const;
};

/**
 * Learned object masses: for each object type i and class k the triple (m_h^i, m_nh^i, m_uh^i) of Eq. 10-13.
 * File format (config/ds_masses.yaml): `format: semantic_places/ds_masses`, `format_version: 1`, `classes: [...]`,
 * `places: {class: number of training places}`, `incidence: {object: [a per class]}`, `masses: {object: {class:
 * [m_h, m_nh, m_uh]}}`, `source`, `discount_n0`; optionally `room_area` (AreaMasses: `edges`, `places`,
 * `incidence` and `masses`, one `{class: [m_h, m_nh, m_uh]}` per bin).
 */
struct MassTable
{
  std::vector<std::string> classes;                      ///< the frame, in order
  std::map<std::string, ObjectMasses> objects;           ///< by object type
  std::map<std::string, int> places;                     ///< training places per class
  std::map<std::string, std::vector<double>> incidence;  ///< a_i^k, as learned
  double discount_n0 = 0.0;                              ///< 0: plain Eq. 10-13; > 0: discounted by n / (n + n0)
  std::string source;                                    ///< free text: what the table was learned from
  AreaMasses area;                                       ///< room-area masses (optional `room_area` section)

  /// Index of a class name, -1 when absent.
  int classIndex(const std::string& name) const;
  /// The masses of an object type, or nullptr when the type is unknown.
  const ObjectMasses* find(const std::string& type) const;
};

/**
 * Object-incidence counts: for each class the number of training places (rooms) of that class and, per object
 * type, in how many of them the type was seen at least once.
 */
struct IncidenceCounts
{
  std::map<std::string, int> places;                          ///< class -> number of places
  std::map<std::string, std::map<std::string, int>> seen_in;  ///< object -> class -> places containing it
};

/**
 * Eq. 10-13. a_i^k = seen_in[i][k] / places[k] (the fraction of class-k places containing object i),
 * s_i = (1/M) sum_k a_i^k (Eq. 10); if a_i^k - s_i > 0 (Eq. 11): m_h = a_i^k - s_i, m_nh = 0 (Eq. 12), else
 * m_nh = s_i - a_i^k, m_h = 0 (Eq. 13); m_uh = 1 - m_h - m_nh.
 * @param classes the frame (M classes, in order); every class must have places > 0.
 * @param discount_n0 0 for the paper's masses; > 0 discounts each object's masses by alpha = n / (n + n0), n the
 *        number of training places containing it (our addition for small data, not the paper's).
 * @return false with a reason in *error (no classes, a class without places, counts above places).
 */
bool learnMasses(const IncidenceCounts& counts, const std::vector<std::string>& classes, double discount_n0,
                 MassTable* table, std::string* error);

/// A training room: its class and floor area (m^2).
struct AreaSample
{
  std::string cls;
  double area = 0.0;
};

/**
 * Room-area masses (AreaMasses): Eq. 10-13 over the area bins as pseudo-objects, for the classes of `table` other
 * than "corridor" that have rooms in `rooms` (M = their number in Eq. 10); rooms of other classes are ignored.
 * @param discount_n0 as learnMasses() (n: the rooms in the bin).
 * @return false with a reason (edges not ascending and > 0, no room of a table class, ...).
 */
bool learnAreaMasses(const std::vector<AreaSample>& rooms, const std::vector<double>& edges, const MassTable& table,
                     double discount_n0, AreaMasses* area, std::string* error);

/// Reads a ds_masses.yaml; false with "<path>: <problem>" in *error (bad format, masses not summing to 1, ...).
bool loadMassTable(const std::string& path, MassTable* table, std::string* error);
/// As loadMassTable() from YAML text (messages start with "<yaml>").
bool parseMassTable(const std::string& yaml_text, MassTable* table, std::string* error);
/// The YAML text of a table (documented, stable key order).
std::string massTableYaml(const MassTable& table);

/**
 * Reads incidence counts (format: `places: {class: n}`, `seen_in: {object: {class: n}}`); false with "<path>:
 * <problem>".
 */
bool loadIncidenceCounts(const std::string& path, IncidenceCounts* counts, std::string* error);
/// The YAML text of counts (the format loadIncidenceCounts() reads).
std::string incidenceCountsYaml(const IncidenceCounts& counts);

}  // namespace semantic_places

#endif  // SEMANTIC_PLACES_CORE_DS_FUSION_H
