// Unit tests of the Dempster-Shafer engine against the hand-computed examples of
// ../shared/reference/dempster_shafer.md (Siemiatkowska et al. Eq. 2-13).
#include <gtest/gtest.h>

#include <cmath>

#include "semantic_places/core/ds_fusion.h"

using semantic_places::BinaryMass;
using semantic_places::FrameMass;

namespace
{
constexpr double TOL = 1e-4;

void expectMass(const BinaryMass& m, double h, double nh, double uh, double tol = TOL)
{
  EXPECT_NEAR(m.h, h, tol);
  EXPECT_NEAR(m.nh, nh, tol);
  EXPECT_NEAR(m.uh, uh, tol);
}
}  // namespace

TEST(DsFusion, StartsVacuous)
{
  const BinaryMass m = BinaryMass::vacuous();  // Eq. 4
  expectMass(m, 0.0, 0.0, 1.0, 0.0);
  EXPECT_TRUE(m.valid());
  EXPECT_DOUBLE_EQ(semantic_places::belief(m), 0.0);
  EXPECT_DOUBLE_EQ(semantic_places::plausibility(m), 1.0);
  EXPECT_FALSE(BinaryMass::fromSupport(0.7, 0.5).valid());  // Eq. 2 violated
  EXPECT_TRUE(BinaryMass::fromSupport(0.7, 0.2).valid());
  EXPECT_NEAR(BinaryMass::fromSupport(0.7, 0.2).uh, 0.1, 1e-12);  // Eq. 3
}

TEST(DsFusion, CombinesTwoEvidencesAsWorkedByHand)
{
  double k = -1.0;
  const BinaryMass m = semantic_places::combineDempster({0.6, 0.1, 0.3}, {0.2, 0.5, 0.3}, &k);
  EXPECT_NEAR(k, 0.32, 1e-12);  // Eq. 9 (corrected)
  expectMass(m, 0.52941, 0.33824, 0.13235);
  EXPECT_TRUE(m.valid(1e-12));
  EXPECT_NEAR(semantic_places::belief(m), 0.5294, TOL);
  EXPECT_NEAR(semantic_places::plausibility(m), 0.6618, TOL);
  EXPECT_NEAR(semantic_places::pignistic(m), 0.5956, TOL);
}

TEST(DsFusion, VacuousIsTheNeutralElement)
{
  const BinaryMass e{0.2, 0.5, 0.3};
  double k = -1.0;
  expectMass(semantic_places::combineDempster(BinaryMass::vacuous(), e, &k), 0.2, 0.5, 0.3, 1e-15);
  EXPECT_EQ(k, 0.0);
  expectMass(semantic_places::combineDempster(e, BinaryMass::vacuous()), 0.2, 0.5, 0.3, 1e-15);
}

TEST(DsFusion, NoInformationKeepsAllMassOnTheFrame)
{
  // The paper's first limiting case: m_h = m_nh = 0.
  const BinaryMass m = semantic_places::combineDempster(BinaryMass::vacuous(), BinaryMass::vacuous());
  expectMass(m, 0.0, 0.0, 1.0, 0.0);
  EXPECT_DOUBLE_EQ(semantic_places::pignistic(m), 0.5);
  EXPECT_DOUBLE_EQ(semantic_places::plausibility(m) - semantic_places::belief(m), 1.0);
}

TEST(DsFusion, ContradictionTendsToOneHalfEach)
{
  // The paper's second case: m_h = m_nh = 0.5, reached as a limit of (a, 0, 1-a) + (0, a, 1-a).
  double k = 0.0;
  BinaryMass m = semantic_places::combineDempster({0.5, 0.0, 0.5}, {0.0, 0.5, 0.5}, &k);
  expectMass(m, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 3.0);
  EXPECT_NEAR(k, 0.25, 1e-12);
  m = semantic_places::combineDempster({0.9, 0.0, 0.1}, {0.0, 0.9, 0.1}, &k);
  expectMass(m, 0.4737, 0.4737, 0.0526);
  EXPECT_NEAR(k, 0.81, 1e-12);
  m = semantic_places::combineDempster({0.5, 0.5, 0.0}, {0.5, 0.5, 0.0}, &k);  // a fixed point
  expectMass(m, 0.5, 0.5, 0.0, 1e-12);
  EXPECT_NEAR(k, 0.5, 1e-12);
  // Same pignistic as no information; the width of [Bel, Pl] tells them apart.
  EXPECT_DOUBLE_EQ(semantic_places::pignistic(m), 0.5);
  EXPECT_NEAR(semantic_places::plausibility(m) - semantic_places::belief(m), 0.0, 1e-12);
}

TEST(DsFusion, TotalConflictLeavesTheStateUnchanged)
{
  double k = 0.0;
  const BinaryMass m = semantic_places::combineDempster({1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, &k);
  EXPECT_EQ(k, 1.0);
  expectMass(m, 1.0, 0.0, 0.0, 0.0);
}

TEST(DsFusion, DempsterIsCommutativeAndAssociative)
{
  const BinaryMass a{0.6, 0.1, 0.3}, b{0.2, 0.5, 0.3}, c{0.1, 0.3, 0.6};
  using semantic_places::combineDempster;
  const BinaryMass ab_c = combineDempster(combineDempster(a, b), c);
  const BinaryMass a_bc = combineDempster(a, combineDempster(b, c));
  const BinaryMass ba = combineDempster(b, a);
  expectMass(ab_c, a_bc.h, a_bc.nh, a_bc.uh, 1e-12);
  expectMass(ba, combineDempster(a, b).h, combineDempster(a, b).nh, combineDempster(a, b).uh, 1e-12);
}

TEST(DsFusion, YagerMovesConflictToTheFrameAndIsNotAssociative)
{
  double k = 0.0;
  const BinaryMass ab = semantic_places::combineYager({0.6, 0.1, 0.3}, {0.2, 0.5, 0.3}, &k);
  expectMass(ab, 0.36, 0.23, 0.41);
  EXPECT_NEAR(k, 0.32, 1e-12);
  const BinaryMass c{0.1, 0.3, 0.6};
  expectMass(semantic_places::combineYager(ab, c), 0.293, 0.330, 0.377, 1e-3);
  const BinaryMass bc = semantic_places::combineYager({0.2, 0.5, 0.3}, c);
  expectMass(semantic_places::combineYager({0.6, 0.1, 0.3}, bc), 0.327, 0.245, 0.428, 1e-3);
}

TEST(DsFusion, RepeatedEvidenceSaturates)
{
  BinaryMass m = BinaryMass::vacuous();
  for (int i = 0; i < 10; ++i)
  {
    m = semantic_places::combineDempster(m, {0.5, 0.0, 0.5});
  }
  EXPECT_NEAR(m.h, 1.0 - std::pow(0.5, 10), 1e-12);
}

TEST(DsFusion, DiscountingMovesMassToTheFrame)
{
  expectMass(semantic_places::discount({0.6, 0.2, 0.2}, 0.5), 0.3, 0.1, 0.6, 1e-12);
  expectMass(semantic_places::discount({0.6, 0.2, 0.2}, 0.0), 0.0, 0.0, 1.0, 1e-12);
}

TEST(DsFusion, ParsesRuleNames)
{
  semantic_places::CombinationRule r = semantic_places::CombinationRule::DEMPSTER;
  EXPECT_TRUE(semantic_places::parseCombinationRule("yager", &r));
  EXPECT_EQ(r, semantic_places::CombinationRule::YAGER);
  EXPECT_FALSE(semantic_places::parseCombinationRule("pcr5", &r));
  EXPECT_EQ(semantic_places::combinationRuleName(r), "yager");
}

// ---------------------------------------------------------------------------------------------------------------------
// Full frame {T, K, O, C} = bits 0..3.
TEST(FrameMass, DempsterOnTheFullFrameAsWorkedByHand)
{
  FrameMass m1(4), m2(4);
  m1.setMass(0b0011, 0.6);  // {T, K}
  m1.setMass(m1.theta(), 0.4);
  m2.setMass(0b0110, 0.5);  // {K, O}
  m2.setMass(m2.theta(), 0.5);
  double k = -1.0;
  const FrameMass m = m1.combineDempster(m2, &k);
  EXPECT_NEAR(k, 0.0, 1e-15);
  EXPECT_NEAR(m.mass(0b0010), 0.3, 1e-12);
  EXPECT_NEAR(m.mass(0b0011), 0.3, 1e-12);
  EXPECT_NEAR(m.mass(0b0110), 0.2, 1e-12);
  EXPECT_NEAR(m.mass(m.theta()), 0.2, 1e-12);
  EXPECT_NEAR(m.belief(0b0010), 0.3, 1e-12);
  EXPECT_NEAR(m.plausibility(0b0010), 1.0, 1e-12);
  EXPECT_NEAR(m.plausibility(0b1000), 0.2, 1e-12);
  const std::vector<double> p = m.pignistic();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(p[0], 0.2, 1e-12);
  EXPECT_NEAR(p[1], 0.6, 1e-12);
  EXPECT_NEAR(p[2], 0.15, 1e-12);
  EXPECT_NEAR(p[3], 0.05, 1e-12);
}

TEST(FrameMass, ConflictIsNormalisedByDempsterAndMovedToThetaByYager)
{
  FrameMass m1(4), m2(4);
  m1.setMass(0b0001, 0.8);
  m1.setMass(m1.theta(), 0.2);
  m2.setMass(0b0010, 0.5);
  m2.setMass(m2.theta(), 0.5);
  double k = 0.0;
  const FrameMass d = m1.combineDempster(m2, &k);
  EXPECT_NEAR(k, 0.4, 1e-12);
  EXPECT_NEAR(d.mass(0b0001), 0.4 / 0.6, 1e-12);
  EXPECT_NEAR(d.mass(0b0010), 0.1 / 0.6, 1e-12);
  EXPECT_NEAR(d.mass(d.theta()), 0.1 / 0.6, 1e-12);
  const FrameMass y = m1.combineYager(m2, &k);
  EXPECT_NEAR(k, 0.4, 1e-12);
  EXPECT_NEAR(y.mass(0b0001), 0.4, 1e-12);
  EXPECT_NEAR(y.mass(0b0010), 0.1, 1e-12);
  EXPECT_NEAR(y.mass(y.theta()), 0.5, 1e-12);
  EXPECT_NEAR(y.mass(0), 0.0, 0.0);
}

TEST(FrameMass, VacuousHasNoBeliefAndFullPlausibility)
{
  const FrameMass m(3);
  EXPECT_DOUBLE_EQ(m.belief(0b001), 0.0);
  EXPECT_DOUBLE_EQ(m.plausibility(0b001), 1.0);
  EXPECT_DOUBLE_EQ(m.belief(m.theta()), 1.0);
  EXPECT_NEAR(m.pignistic()[2], 1.0 / 3.0, 1e-15);
  EXPECT_THROW(FrameMass(0), std::invalid_argument);
}

TEST(FrameMass, FromBinaryRefinesOneClassFrame)
{
  // A single class with evidence: its coarsening is the binary state itself.
  std::vector<BinaryMass> per_class(4, BinaryMass::vacuous());
  per_class[2] = {0.6, 0.1, 0.3};
  const FrameMass m = FrameMass::fromBinary(per_class);
  EXPECT_NEAR(m.belief(0b0100), 0.6, 1e-12);
  EXPECT_NEAR(m.plausibility(0b0100), 0.9, 1e-12);
  // Two classes supported at once conflict: m1({0}) = 0.5, m2({1}) = 0.5 -> K = 0.25.
  std::vector<BinaryMass> two(4, BinaryMass::vacuous());
  two[0] = {0.5, 0.0, 0.5};
  two[1] = {0.5, 0.0, 0.5};
  double k = 0.0;
  const FrameMass t = FrameMass::fromBinary(two, &k);
  EXPECT_NEAR(k, 0.25, 1e-12);
  EXPECT_NEAR(t.mass(0b0001), 0.25 / 0.75, 1e-12);
  EXPECT_NEAR(t.mass(0b0010), 0.25 / 0.75, 1e-12);
  double sum = 0.0;
  for (double v : t.pignistic())
  {
    sum += v;
  }
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------------------------------
namespace
{
semantic_places::IncidenceCounts workedCounts()
{
  // a(sink) = (1.0, 0.6, 0.2, 0.2), a(monitor) = (0.0, 0.2, 0.9, 0.1) over 10 places per class.
  semantic_places::IncidenceCounts c;
  c.places = {{"toilet", 10}, {"kitchen", 10}, {"office", 10}, {"corridor", 10}};
  c.seen_in["sink"] = {{"toilet", 10}, {"kitchen", 6}, {"office", 2}, {"corridor", 2}};
  c.seen_in["monitor"] = {{"kitchen", 2}, {"office", 9}, {"corridor", 1}};
  return c;
}
const std::vector<std::string> WORKED_CLASSES = {"toilet", "kitchen", "office", "corridor"};
}  // namespace

TEST(MassLearning, LearnsTheWorkedExampleByEq10To13)
{
  semantic_places::MassTable t;
  std::string error;
  ASSERT_TRUE(semantic_places::learnMasses(workedCounts(), WORKED_CLASSES, 0.0, &t, &error)) << error;
  const auto* sink = t.find("sink");
  ASSERT_NE(sink, nullptr);
  expectMass(sink->per_class[0], 0.5, 0.0, 0.5, 1e-12);
  expectMass(sink->per_class[1], 0.1, 0.0, 0.9, 1e-12);
  expectMass(sink->per_class[2], 0.0, 0.3, 0.7, 1e-12);
  expectMass(sink->per_class[3], 0.0, 0.3, 0.7, 1e-12);
  const auto* monitor = t.find("monitor");
  ASSERT_NE(monitor, nullptr);
  expectMass(monitor->per_class[0], 0.0, 0.3, 0.7, 1e-12);
  expectMass(monitor->per_class[1], 0.0, 0.1, 0.9, 1e-12);
  expectMass(monitor->per_class[2], 0.6, 0.0, 0.4, 1e-12);
  expectMass(monitor->per_class[3], 0.0, 0.2, 0.8, 1e-12);
  EXPECT_EQ(t.find("toaster"), nullptr);
  // Fusing the sink then the monitor from the vacuous state (the table of the reference notes).
  const double expect[4][4] = {{0.4118, 0.1765, 0.4118, 0.15},
                               {0.0909, 0.0909, 0.8182, 0.01},
                               {0.5122, 0.1463, 0.3415, 0.18},
                               {0.0, 0.44, 0.56, 0.0}};
  for (int k = 0; k < 4; ++k)
  {
    double conflict = 0.0;
    const BinaryMass m = semantic_places::combineDempster(
        semantic_places::combineDempster(BinaryMass::vacuous(), sink->per_class[k]), monitor->per_class[k], &conflict);
    expectMass(m, expect[k][0], expect[k][1], expect[k][2]);
    EXPECT_NEAR(conflict, expect[k][3], 1e-12);
  }
}

TEST(MassLearning, EveryLearnedMassKeepsAtLeastOneOverMUncertainty)
{
  semantic_places::IncidenceCounts c;
  c.places = {{"a", 4}, {"b", 4}};
  c.seen_in["x"] = {{"a", 4}};  // a = (1, 0): s = 0.5, the tight bound for M = 2
  semantic_places::MassTable t;
  std::string error;
  ASSERT_TRUE(semantic_places::learnMasses(c, {"a", "b"}, 0.0, &t, &error)) << error;
  expectMass(t.find("x")->per_class[0], 0.5, 0.0, 0.5, 1e-12);
  expectMass(t.find("x")->per_class[1], 0.0, 0.5, 0.5, 1e-12);
}

TEST(MassLearning, DiscountsSmallSupportWhenAsked)
{
  semantic_places::MassTable t;
  std::string error;
  ASSERT_TRUE(semantic_places::learnMasses(workedCounts(), WORKED_CLASSES, 20.0, &t, &error)) << error;
  // The sink is in 20 places: alpha = 20 / 40 = 0.5.
  expectMass(t.find("sink")->per_class[0], 0.25, 0.0, 0.75, 1e-12);
  EXPECT_EQ(t.find("sink")->support, 20);
}

TEST(MassLearning, RejectsBadCounts)
{
  semantic_places::IncidenceCounts c = workedCounts();
  semantic_places::MassTable t;
  std::string error;
  EXPECT_FALSE(semantic_places::learnMasses(c, {"toilet", "stairs"}, 0.0, &t, &error));
  EXPECT_NE(error.find("stairs"), std::string::npos);
  c.seen_in["sink"]["toilet"] = 11;
  EXPECT_FALSE(semantic_places::learnMasses(c, WORKED_CLASSES, 0.0, &t, &error));
  EXPECT_NE(error.find("sink"), std::string::npos);
  EXPECT_FALSE(semantic_places::learnMasses(workedCounts(), {}, 0.0, &t, &error));
}

TEST(MassLearning, TableSurvivesAYamlRoundTrip)
{
  semantic_places::MassTable t;
  std::string error;
  ASSERT_TRUE(semantic_places::learnMasses(workedCounts(), WORKED_CLASSES, 0.0, &t, &error)) << error;
  t.source = "worked example";
  semantic_places::MassTable back;
  ASSERT_TRUE(semantic_places::parseMassTable(semantic_places::massTableYaml(t), &back, &error)) << error;
  EXPECT_EQ(back.classes, t.classes);
  EXPECT_EQ(back.source, "worked example");
  EXPECT_EQ(back.places.at("office"), 10);
  ASSERT_NE(back.find("monitor"), nullptr);
  expectMass(back.find("monitor")->per_class[2], 0.6, 0.0, 0.4, 1e-9);
  EXPECT_EQ(back.find("sink")->support, 20);
  EXPECT_NEAR(back.incidence.at("sink")[1], 0.6, 1e-9);
}

TEST(MassLearning, RejectsMalformedTables)
{
  semantic_places::MassTable t;
  std::string error;
  EXPECT_FALSE(semantic_places::parseMassTable("format: other\n", &t, &error));
  EXPECT_NE(error.find("<yaml>"), std::string::npos);
  const std::string head = "format: semantic_places/ds_masses\nformat_version: 1\nclasses: [a, b]\n";
  EXPECT_FALSE(semantic_places::parseMassTable(head + "masses: {x: {a: [0.7, 0.5, 0.0]}}\n", &t, &error));
  EXPECT_NE(error.find("sum to 1"), std::string::npos);
  EXPECT_FALSE(semantic_places::parseMassTable(head + "masses: {x: {c: [0, 0, 1]}}\n", &t, &error));
  EXPECT_NE(error.find("not in classes"), std::string::npos);
  EXPECT_TRUE(semantic_places::parseMassTable(head + "masses: {x: {a: [0.5, 0, 0.5]}}\n", &t, &error)) << error;
  // Classes not listed for an object are vacuous.
  expectMass(t.find("x")->per_class[1], 0.0, 0.0, 1.0, 0.0);
  EXPECT_FALSE(semantic_places::loadMassTable("/nonexistent/ds_masses.yaml", &t, &error));
  EXPECT_NE(error.find("/nonexistent/ds_masses.yaml"), std::string::npos);
}

TEST(AreaMasses, LearnsAreaBinsAsPseudoObjectsByEq10To13)
{
  semantic_places::MassTable table;
  table.classes = {"corridor", "office", "lab"};
  // Offices: two rooms below 16 m^2, two in [16, 32); labs: one in [16, 32), one above 32; the corridor is ignored.
  const std::vector<semantic_places::AreaSample> rooms = {{"office", 10.0},    {"office", 12.0}, {"office", 20.0},
                                                          {"office", 22.0},    {"lab", 20.0},    {"lab", 40.0},
                                                          {"corridor", 500.0}, {"kitchen", 18.0}};
  semantic_places::AreaMasses area;
  std::string error;
  ASSERT_TRUE(semantic_places::learnAreaMasses(rooms, {16.0, 32.0}, table, 0.0, &area, &error)) << error;
  ASSERT_EQ(area.per_bin.size(), 3u);
  EXPECT_EQ(area.places.at("office"), 4);
  EXPECT_EQ(area.places.count("corridor"), 0u);
  EXPECT_EQ(area.places.count("kitchen"), 0u);  // not a class of the table
  // Bin 0: a = (0.5, 0) over (office, lab), s = 0.25 (Eq. 10): office (0.25, 0, 0.75) (Eq. 12), lab (0, 0.25, 0.75)
  // (Eq. 13); the corridor stays vacuous.
  expectMass(area.per_bin[0][0], 0.0, 0.0, 1.0, 0.0);
  expectMass(area.per_bin[0][1], 0.25, 0.0, 0.75, 1e-12);
  expectMass(area.per_bin[0][2], 0.0, 0.25, 0.75, 1e-12);
  // Bin 1: a = (0.5, 0.5) = s: no evidence either way.
  expectMass(area.per_bin[1][1], 0.0, 0.0, 1.0, 1e-12);
  expectMass(area.per_bin[1][2], 0.0, 0.0, 1.0, 1e-12);
  // Bin 2: a = (0, 0.5).
  expectMass(area.per_bin[2][1], 0.0, 0.25, 0.75, 1e-12);
  expectMass(area.per_bin[2][2], 0.25, 0.0, 0.75, 1e-12);
  EXPECT_NEAR(area.incidence[2][2], 0.5, 1e-12);
  // Bins are [0, 16), [16, 32), [32, inf).
  EXPECT_EQ(area.bin(15.99), 0u);
  EXPECT_EQ(area.bin(16.0), 1u);
  EXPECT_EQ(area.bin(32.0), 2u);
  EXPECT_EQ(area.bin(1e6), 2u);

  // Round trip through the ds_masses YAML.
  table.places = {{"corridor", 1}, {"office", 4}, {"lab", 2}};
  table.area = area;
  semantic_places::MassTable back;
  ASSERT_TRUE(semantic_places::parseMassTable(semantic_places::massTableYaml(table), &back, &error)) << error;
  ASSERT_EQ(back.area.per_bin.size(), 3u);
  EXPECT_EQ(back.area.edges, (std::vector<double>{16.0, 32.0}));
  expectMass(back.area.per_bin[2][2], 0.25, 0.0, 0.75, 1e-9);
  EXPECT_NEAR(back.area.incidence[0][1], 0.5, 1e-9);
  EXPECT_EQ(back.area.places.at("lab"), 2);
}

TEST(AreaMasses, RejectsBadEdgesRoomsAndSections)
{
  semantic_places::MassTable table;
  table.classes = {"office", "lab"};
  semantic_places::AreaMasses area;
  std::string error;
  const std::vector<semantic_places::AreaSample> rooms = {{"office", 10.0}, {"lab", 40.0}};
  EXPECT_FALSE(semantic_places::learnAreaMasses(rooms, {}, table, 0.0, &area, &error));
  EXPECT_FALSE(semantic_places::learnAreaMasses(rooms, {32.0, 16.0}, table, 0.0, &area, &error));
  EXPECT_NE(error.find("ascending"), std::string::npos);
  EXPECT_FALSE(semantic_places::learnAreaMasses(rooms, {-1.0}, table, 0.0, &area, &error));
  EXPECT_FALSE(semantic_places::learnAreaMasses({{"office", 10.0}}, {16.0}, table, 0.0, &area, &error));
  EXPECT_NE(error.find("two room classes"), std::string::npos);
  EXPECT_FALSE(semantic_places::learnAreaMasses({{"office", 10.0}, {"lab", NAN}}, {16.0}, table, 0.0, &area, &error));

  semantic_places::MassTable t;
  const std::string head =
      "format: semantic_places/ds_masses\nformat_version: 1\nclasses: [a, b]\n"
      "masses: {x: {a: [0.5, 0, 0.5]}}\n";
  EXPECT_TRUE(semantic_places::parseMassTable(head, &t, &error)) << error;
  EXPECT_TRUE(t.area.empty());  // the section is optional
  EXPECT_FALSE(
      semantic_places::parseMassTable(head + "room_area: {edges: [16], masses: [{a: [0, 0, 1]}]}\n", &t, &error));
  EXPECT_NE(error.find("2 bins"), std::string::npos);
  EXPECT_FALSE(semantic_places::parseMassTable(
      head + "room_area: {edges: [16], masses: [{a: [0, 0, 1]}, {c: [0, 0, 1]}]}\n", &t, &error));
  EXPECT_NE(error.find("room_area.masses[1].c"), std::string::npos);
  EXPECT_FALSE(semantic_places::parseMassTable(
      head + "room_area: {edges: [16], masses: [{a: [0.9, 0.9, 1]}, {b: [0, 0, 1]}]}\n", &t, &error));
  EXPECT_FALSE(semantic_places::parseMassTable(
      head + "room_area: {edges: [0], masses: [{a: [0, 0, 1]}, {b: [0, 0, 1]}]}\n", &t, &error));
  EXPECT_TRUE(semantic_places::parseMassTable(
      head + "room_area: {edges: [16], masses: [{a: [0.3, 0, 0.7]}, {b: [0, 0.2, 0.8]}]}\n", &t, &error))
      << error;
  EXPECT_EQ(t.area.bin(20.0), 1u);
  expectMass(t.area.per_bin[1][1], 0.0, 0.2, 0.8, 1e-12);
  expectMass(t.area.per_bin[1][0], 0.0, 0.0, 1.0, 0.0);
}
