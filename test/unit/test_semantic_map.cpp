// Unit tests of SemanticMap: object instances, rooms behind doors, place and corridor evidence, layers, save/load.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>

#include "semantic_places/core/semantic_map.h"

using semantic_places::BinaryMass;
using semantic_places::DirtyRect;
using semantic_places::LayerKind;
using semantic_places::SemanticMap;

namespace
{
// Classes office (0), kitchen (1), corridor (2).
semantic_places::MassTable table()
{
  semantic_places::MassTable t;
  t.classes = {"office", "kitchen", "corridor"};
  t.places = {{"office", 10}, {"kitchen", 3}, {"corridor", 1}};
  t.objects["monitor"].per_class = {{0.6, 0.0, 0.4}, {0.0, 0.3, 0.7}, {0.0, 0.3, 0.7}};
  t.objects["sink"].per_class = {{0.0, 0.3, 0.7}, {0.5, 0.0, 0.5}, {0.0, 0.3, 0.7}};
  return t;
}

// 100 x 50 cells of 0.1 m, origin (0, 0). Room 1: the top half (image rows 0..24, y in [2.5, 5)) of x in [0, 5);
// room 2: x in [5.1, 10), all rows; column 50 (x in [5, 5.1)) is a wall.
cv::Mat labels()
{
  cv::Mat l(50, 100, CV_32SC1, cv::Scalar(0));
  l(cv::Rect(0, 0, 50, 25)).setTo(1);
  l(cv::Rect(51, 0, 49, 50)).setTo(2);
  return l;
}

semantic_places::FusionConfig config()
{
  semantic_places::FusionConfig c;
  c.min_sightings = 2;
  c.use_corridor_rules = false;
  return c;
}

SemanticMap makeMap(const semantic_places::FusionConfig& c = config())
{
  SemanticMap m(table(), c);
  std::string error;
  EXPECT_TRUE(m.setRooms(labels(), {}, 0.1, 0.0, 0.0, 0.0, &error)) << error;
  return m;
}

semantic_places::ObjectObservation seen(const std::string& type, double x, double y, double sx, double sy)
{
  semantic_places::ObjectObservation o;
  o.type = type;
  o.score = 0.9;
  o.x = x;
  o.y = y;
  o.has_sensor = true;
  o.sensor_x = sx;
  o.sensor_y = sy;
  return o;
}

/// config() with the shipped classifier's coarse classes: office and kitchen are both its "room".
semantic_places::FusionConfig coarseConfig(bool require_support)
{
  auto c = config();
  std::string error;
  EXPECT_TRUE(semantic_places::ClassMap::parse("office=room,kitchen=room", &c.place_class_map, &error)) << error;
  c.require_support = require_support;
  return c;
}

/// 20 scans in room 2 with these probabilities of corridor, doorway, room.
void addCoarsePlaces(SemanticMap* m, double corridor, double doorway, double room)
{
  semantic_places::PlaceEvidence p;
  p.x = 7.0;
  p.y = 2.0;
  p.classes = {"corridor", "doorway", "room"};
  p.probabilities = {corridor, doorway, room};
  for (int i = 0; i < 20; ++i)
  {
    m->addPlace(p);
  }
}

void expectMass(const BinaryMass& m, double h, double nh, double uh, double tol = 1e-9)
{
  EXPECT_NEAR(m.h, h, tol);
  EXPECT_NEAR(m.nh, nh, tol);
  EXPECT_NEAR(m.uh, uh, tol);
}
}  // namespace

TEST(SemanticMap, UnobservedRoomsKeepAllMassOnTheFrame)
{
  const SemanticMap m = makeMap();
  ASSERT_EQ(m.rooms().size(), 2u);
  for (const auto& r : m.rooms())
  {
    for (const auto& t : r.second.total)
    {
      expectMass(t, 0.0, 0.0, 1.0, 0.0);
    }
    EXPECT_EQ(r.second.label, -1);
  }
  // Layer order is OccupancyGrid's: row 0 at the bottom. Room 1 is the top half (layer rows 25..49).
  const auto& bel = m.layer(0, LayerKind::BELIEF);
  const auto& unc = m.layer(0, LayerKind::UNCERTAINTY);
  const auto& pl = m.layer(0, LayerKind::PLAUSIBILITY);
  EXPECT_EQ(bel[30 * 100 + 10], 0);
  EXPECT_EQ(unc[30 * 100 + 10], 100);
  EXPECT_EQ(pl[30 * 100 + 10], 100);
  EXPECT_EQ(bel[10 * 100 + 10], -1);  // no room
  EXPECT_EQ(bel[10 * 100 + 50], -1);  // the wall
  EXPECT_EQ(m.roomAt(1.0, 4.0), 1);
  EXPECT_EQ(m.roomAt(1.0, 1.0), 0);
  EXPECT_EQ(m.roomAt(7.0, 1.0), 2);
  EXPECT_EQ(m.roomAt(-1.0, 1.0), 0);
  EXPECT_NEAR(m.room(1)->centroid_x, 2.5, 1e-9);
  EXPECT_NEAR(m.room(1)->centroid_y, 3.75, 1e-9);
  // Rectangular rooms are one rectangle each (layer cells).
  ASSERT_EQ(m.roomRects(1).size(), 1u);
  EXPECT_EQ(m.roomRects(1)[0], cv::Rect(0, 25, 50, 25));
  ASSERT_EQ(m.roomRects(2).size(), 1u);
  EXPECT_EQ(m.roomRects(2)[0], cv::Rect(51, 0, 49, 50));
  EXPECT_TRUE(m.roomRects(9).empty());
}

TEST(SemanticMap, FusesEachObjectInstanceOnceAfterMinSightings)
{
  SemanticMap m = makeMap();
  EXPECT_TRUE(m.addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0)).empty());  // first sighting: not yet
  expectMass(m.room(1)->total[0], 0.0, 0.0, 1.0);
  const DirtyRect r = m.addObject(seen("monitor", 2.1, 4.0, 1.0, 3.0));  // same instance, second sighting
  EXPECT_EQ(r.x, 0);
  EXPECT_EQ(r.y, 25);
  EXPECT_EQ(r.width, 50);
  EXPECT_EQ(r.height, 25);
  expectMass(m.room(1)->total[0], 0.6, 0.0, 0.4);
  expectMass(m.room(1)->total[1], 0.0, 0.3, 0.7);
  EXPECT_EQ(m.room(1)->label, 0);
  EXPECT_EQ(m.layer(0, LayerKind::BELIEF)[30 * 100 + 10], 60);
  EXPECT_EQ(m.layer(1, LayerKind::PLAUSIBILITY)[30 * 100 + 10], 70);
  EXPECT_EQ(m.layer(0, LayerKind::UNCERTAINTY)[30 * 100 + 10], 40);
  EXPECT_TRUE(m.addObject(seen("monitor", 2.0, 4.1, 1.0, 3.0)).empty());  // third sighting: no new evidence
  expectMass(m.room(1)->total[0], 0.6, 0.0, 0.4);
  // A second monitor 2 m away is another instance: 0.6 (+) 0.6 = 0.84 (Eq. 5-9).
  m.addObject(seen("monitor", 4.0, 4.0, 1.0, 3.0));
  m.addObject(seen("monitor", 4.0, 4.0, 1.0, 3.0));
  expectMass(m.room(1)->total[0], 0.84, 0.0, 0.16);
  EXPECT_EQ(m.room(1)->instances, 2);
  EXPECT_EQ(m.counters().instances, 2u);
  // Room 2 untouched.
  expectMass(m.room(2)->total[0], 0.0, 0.0, 1.0, 0.0);
}

TEST(SemanticMap, ObjectSeenThroughADoorVotesForTheRoomBehindIt)
{
  SemanticMap m = makeMap();
  // The robot (camera) in room 1 at (4, 4), the sink 3 m away in room 2.
  m.addObject(seen("sink", 7.0, 4.0, 4.0, 4.0));
  m.addObject(seen("sink", 7.0, 4.0, 4.0, 4.0));
  expectMass(m.room(2)->total[1], 0.5, 0.0, 0.5);
  EXPECT_EQ(m.room(2)->label, 1);
  expectMass(m.room(1)->total[1], 0.0, 0.0, 1.0, 0.0);
  EXPECT_EQ(m.room(1)->label, -1);
}

TEST(SemanticMap, ObjectOnAWallIsNotPutBehindIt)
{
  SemanticMap m = makeMap();
  // Range noise puts the monitor on room 1's wall 0.12 m into room 2; 0.3 m back towards the camera is room 1.
  m.addObject(seen("monitor", 5.12, 4.0, 2.0, 4.0));
  m.addObject(seen("monitor", 5.12, 4.0, 2.0, 4.0));
  expectMass(m.room(1)->total[0], 0.6, 0.0, 0.4);
  expectMass(m.room(2)->total[0], 0.0, 0.0, 1.0, 0.0);
}

TEST(SemanticMap, ObjectOnDeepFurnitureGoesToTheRoomItWasSeenIn)
{
  // A bench 0.8 m deep against room 1's wall (x in [4.2, 5), y in [3.5, 4.5)): its cells are no room's, like
  // furniture in a segmentation of the occupancy map. The camera is at (2, 4), in room 1.
  cv::Mat l = labels();
  l(cv::Rect(42, 5, 8, 10)).setTo(0);
  struct Case
  {
    double x;       // estimate of the monitor at the bench's back
    double search;  // sight_line_search
    int room;       // the room it is fused into
    const char* why;
  };
  const Case cases[] = {
      {4.85, 1.5, 1, "on the bench: the first room cell along the line of sight is room 1's, in front of the bench"},
      {4.85, 0.0, 2, "without the search the nearest room cell within snap_radius wins: the neighbour behind the wall"},
      {5.15, 2.0, 1,
       "range noise, 0.15 m beyond the wall on room 2's cells: 0.3 m back is the bench, so the line of "
       "sight decides before the estimate's own cell"},
      {5.15, 0.0, 2, "without the search the estimate's own cell wins"}};
  for (const Case& k : cases)
  {
    auto c = config();
    c.sight_line_search = k.search;
    SemanticMap m(table(), c);
    std::string error;
    ASSERT_TRUE(m.setRooms(l, {}, 0.1, 0.0, 0.0, 0.0, &error)) << error;
    m.addObject(seen("monitor", k.x, 4.0, 2.0, 4.0));
    m.addObject(seen("monitor", k.x, 4.0, 2.0, 4.0));
    SCOPED_TRACE(k.why);
    expectMass(m.room(k.room)->total[0], 0.6, 0.0, 0.4);
    expectMass(m.room(3 - k.room)->total[0], 0.0, 0.0, 1.0, 0.0);
  }
}

TEST(SemanticMap, IgnoresLowScoresAndUnknownTypes)
{
  SemanticMap m = makeMap();
  auto low = seen("monitor", 2.0, 4.0, 1.0, 3.0);
  low.score = 0.2;
  m.addObject(low);
  m.addObject(low);
  auto odd = seen("toaster", 2.0, 4.0, 1.0, 3.0);
  m.addObject(odd);
  m.addObject(odd);
  EXPECT_EQ(m.counters().low_score, 2u);
  EXPECT_EQ(m.counters().unknown_type, 2u);
  EXPECT_EQ(m.room(1)->instances, 0);
}

TEST(SemanticMap, PlaceEvidenceIsTheDiscountedMeanOfTheScans)
{
  SemanticMap m = makeMap();
  semantic_places::PlaceEvidence p;
  p.x = 7.0;
  p.y = 2.0;
  p.classes = {"corridor", "doorway", "room"};
  p.probabilities = {0.8, 0.1, 0.1};
  for (int i = 0; i < 20; ++i)
  {
    m.addPlace(p);
  }
  // w = 0.5 * 20 / (20 + 20) = 0.25; mean p(corridor) = 0.8 -> (0.2, 0.05, 0.75).
  expectMass(m.room(2)->total[2], 0.2, 0.05, 0.75, 1e-9);
  EXPECT_EQ(m.room(2)->place_samples, 20);
  EXPECT_EQ(m.room(2)->label, 2);
  // Office and kitchen have no classifier class of that name: vacuous.
  expectMass(m.room(2)->total[0], 0.0, 0.0, 1.0, 0.0);
  // Doorway scans are skipped; a different class list is rejected.
  p.probabilities = {0.1, 0.8, 0.1};
  m.addPlace(p);
  p.classes = {"a", "b", "c"};
  m.addPlace(p);
  EXPECT_EQ(m.room(2)->place_samples, 20);
  EXPECT_EQ(m.counters().place_rejected, 2u);
}

TEST(SemanticMap, CoarsePlaceClassesVoteThroughTheClassMap)
{
  auto c = coarseConfig(true);
  SemanticMap m = makeMap(c);
  addCoarsePlaces(&m, 0.3, 0.1, 0.6);
  // w = 0.25. Corridor covers only corridor: (0.25 * 0.3, 0.25 * 0.7, 0.75). Room covers office and kitchen: it
  // cannot single either out, only 1 - p(room) = 0.4 speaks against each: (0, 0.1, 0.9).
  expectMass(m.room(2)->total[2], 0.075, 0.175, 0.75, 1e-9);
  expectMass(m.room(2)->total[0], 0.0, 0.1, 0.9, 1e-9);
  expectMass(m.room(2)->total[1], 0.0, 0.1, 0.9, 1e-9);
  // Corridor has the only belief, but more against it than for it: with require_support the room stays unknown.
  EXPECT_EQ(m.room(2)->label, -1);

  // Without it (the default) the paper's argmax takes the one class with any belief.
  c.require_support = false;
  SemanticMap paper = makeMap(c);
  addCoarsePlaces(&paper, 0.3, 0.1, 0.6);
  EXPECT_EQ(paper.room(2)->label, 2);

  // A fine classifier with the same map: its own class names cover the fusion classes (the map's target "room"
  // is no class of it), so the evidence is as without a map.
  SemanticMap fine = makeMap(config());
  c.require_support = true;
  SemanticMap fine_mapped = makeMap(c);
  semantic_places::PlaceEvidence q;
  q.x = 7.0;
  q.y = 2.0;
  q.classes = {"office", "kitchen", "corridor"};
  q.probabilities = {0.7, 0.2, 0.1};
  for (int i = 0; i < 20; ++i)
  {
    fine.addPlace(q);
    fine_mapped.addPlace(q);
  }
  for (std::size_t k = 0; k < 3; ++k)
  {
    expectMass(fine_mapped.room(2)->total[k], fine.room(2)->total[k].h, fine.room(2)->total[k].nh,
               fine.room(2)->total[k].uh, 1e-12);
  }
  expectMass(fine_mapped.room(2)->total[0], 0.175, 0.075, 0.75, 1e-9);
  EXPECT_EQ(fine_mapped.room(2)->label, 0);
}

TEST(SemanticMap, CoarseRoomEvidenceAndAnObjectDecideTogether)
{
  // "Not a corridor" from the classifier plus a sink seen in the room: kitchen.
  auto c = coarseConfig(true);
  c.min_sightings = 1;
  SemanticMap m = makeMap(c);
  addCoarsePlaces(&m, 0.1, 0.0, 0.9);
  EXPECT_EQ(m.room(2)->label, -1);
  m.addObject(seen("sink", 7.0, 4.0, 6.0, 4.0));
  // Kitchen: sink (0.5, 0, 0.5) (+) place (0, 0.025, 0.975): K = 0.0125, (0.4875 / 0.9875, 0.0125 / 0.9875, ...).
  expectMass(m.room(2)->total[1], 0.4875 / 0.9875, 0.0125 / 0.9875, 0.4875 / 0.9875, 1e-9);
  EXPECT_EQ(m.room(2)->label, 1);
}

TEST(SemanticMap, CorridorRulesApplyToObservedRoomsOnly)
{
  auto c = config();
  c.use_corridor_rules = true;
  c.corridor_mass = 0.6;
  SemanticMap m(table(), c);
  std::string error;
  ASSERT_TRUE(m.setRooms(labels(), {2}, 0.1, 0.0, 0.0, 0.0, &error)) << error;
  for (const auto& t : m.room(2)->total)
  {
    expectMass(t, 0.0, 0.0, 1.0, 0.0);  // never observed
  }
  semantic_places::PlaceEvidence p;
  p.x = 7.0;
  p.y = 2.0;
  p.classes = {"corridor", "room"};
  p.probabilities = {1.0, 0.0};
  for (int i = 0; i < 20; ++i)
  {
    m.addPlace(p);
  }
  // Place (0.25, 0, 0.75) (+) corridor rule (0.6, 0, 0.4) = (0.7, 0, 0.3).
  expectMass(m.room(2)->total[2], 0.7, 0.0, 0.3, 1e-9);
  expectMass(m.room(2)->total[0], 0.0, 0.6, 0.4, 1e-9);
  // Room 1, not a corridor, observed by one monitor: corridor (0, 0.3, 0.7) (+) (0, 0.6, 0.4) = (0, 0.72, 0.28).
  m.addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));
  m.addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));
  expectMass(m.room(1)->total[2], 0.0, 0.72, 0.28, 1e-9);
}

TEST(SemanticMap, YagerKeepsConflictOnTheFrame)
{
  auto c = config();
  c.rule = semantic_places::CombinationRule::YAGER;
  c.min_sightings = 1;
  SemanticMap m = makeMap(c);
  m.addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));
  m.addObject(seen("sink", 4.0, 4.0, 1.0, 3.0));
  // Kitchen: (0, 0.3, 0.7) with (0.5, 0, 0.5): K = 0.15, Yager (0.35, 0.15, 0.5); Dempster would be (0.4118, ...).
  expectMass(m.room(1)->total[1], 0.35, 0.15, 0.5, 1e-9);
  EXPECT_NEAR(m.room(1)->conflict[1], 0.15, 1e-9);
}

TEST(SemanticMap, DecidesByBeliefPignisticOrFullFrame)
{
  for (const char* name : {"belief", "pignistic", "full_frame"})
  {
    auto c = config();
    ASSERT_TRUE(semantic_places::parseFusionDecision(name, &c.decision));
    c.min_sightings = 1;
    SemanticMap m = makeMap(c);
    m.addObject(seen("sink", 7.0, 4.0, 6.0, 4.0));
    EXPECT_EQ(m.room(2)->label, 1) << name;
    EXPECT_GT(m.room(2)->label_score, 0.0) << name;
  }
  semantic_places::FusionDecision d = semantic_places::FusionDecision::BELIEF;
  EXPECT_FALSE(semantic_places::parseFusionDecision("vote", &d));
}

TEST(SemanticMap, NewSegmentationReFusesTheEvidence)
{
  SemanticMap m = makeMap();
  m.addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));
  m.addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));
  cv::Mat merged = labels();
  merged.setTo(7, merged == 1);
  std::string error;
  ASSERT_TRUE(m.setRooms(merged, {}, 0.1, 0.0, 0.0, 0.0, &error)) << error;
  ASSERT_EQ(m.room(1), nullptr);
  expectMass(m.room(7)->total[0], 0.6, 0.0, 0.4);
  EXPECT_FALSE(m.setRooms(cv::Mat(), {}, 0.1, 0.0, 0.0, 0.0, &error));
  EXPECT_FALSE(m.setRooms(merged, {}, 0.0, 0.0, 0.0, 0.0, &error));
}

TEST(SemanticMap, RotatedOriginMapsPointsToCells)
{
  SemanticMap m(table(), config());
  std::string error;
  // Rotated by 90 degrees about (10, 0): grid x runs along map y.
  ASSERT_TRUE(m.setRooms(labels(), {}, 0.1, 10.0, 0.0, 1.5707963267948966, &error)) << error;
  EXPECT_EQ(m.roomAt(10.0 - 4.0, 1.0), 1);  // grid (1, 4)
  EXPECT_EQ(m.roomAt(10.0 - 1.0, 7.0), 2);  // grid (7, 1)
}

TEST(SemanticMap, SurvivesASaveAndLoad)
{
  SemanticMap m = makeMap();
  m.addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));
  m.addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));
  m.addObject(seen("sink", 7.0, 4.0, 4.0, 4.0));  // one sighting only: stored, not fused
  semantic_places::PlaceEvidence p;
  p.x = 7.0;
  p.y = 2.0;
  p.classes = {"corridor", "room"};
  p.probabilities = {0.3, 0.7};
  m.addPlace(p);
  char dir[] = "/tmp/test_semantic_map.XXXXXX";
  ASSERT_NE(mkdtemp(dir), nullptr);
  const std::string path = std::string(dir) + "/map.yaml";
  std::string error;
  ASSERT_TRUE(m.save(path, &error)) << error;
  SemanticMap back = makeMap();
  ASSERT_TRUE(back.load(path, &error)) << error;
  ASSERT_EQ(back.landmarks().size(), 2u);
  expectMass(back.room(1)->total[0], 0.6, 0.0, 0.4, 1e-9);
  expectMass(back.room(2)->total[2], m.room(2)->total[2].h, m.room(2)->total[2].nh, m.room(2)->total[2].uh, 1e-9);
  // The sink's second sighting after the restart fuses it.
  back.addObject(seen("sink", 7.0, 4.0, 4.0, 4.0));
  expectMass(back.room(2)->total[1], 0.5, 0.0, 0.5, 1e-9);
  // Bad files name the file and leave the map unchanged.
  {
    std::ofstream(path) << "format: semantic_places/semantic_map\nformat_version: 1\nclasses: [a]\n";
  }
  EXPECT_FALSE(back.load(path, &error));
  EXPECT_NE(error.find(path), std::string::npos);
  EXPECT_NE(error.find("classes"), std::string::npos);
  expectMass(back.room(2)->total[1], 0.5, 0.0, 0.5, 1e-9);
  EXPECT_FALSE(back.load(std::string(dir) + "/none.yaml", &error));
  EXPECT_FALSE(m.save(std::string(dir) + "/no/such/dir/map.yaml", &error));
  std::remove(path.c_str());
  rmdir(dir);
}

TEST(SemanticMap, DropsUninformativeObjectTypesWhenAsked)
{
  auto t = table();
  t.objects["person"].per_class = {{0.0, 0.05, 0.95}, {0.07, 0.0, 0.93}, {0.0, 0.02, 0.98}};
  auto c = config();
  c.min_sightings = 1;
  c.min_object_mass = 0.1;
  SemanticMap m(t, c);
  std::string error;
  ASSERT_TRUE(m.setRooms(labels(), {}, 0.1, 0.0, 0.0, 0.0, &error)) << error;
  m.addObject(seen("person", 2.0, 4.0, 1.0, 3.0));
  EXPECT_EQ(m.counters().unknown_type, 1u);
  EXPECT_EQ(m.room(1)->label, -1);
  m.addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));  // 0.6 >= 0.1: kept
  EXPECT_EQ(m.room(1)->label, 0);
  c.min_object_mass = 0.0;  // the paper: every type counts
  SemanticMap paper(t, c);
  ASSERT_TRUE(paper.setRooms(labels(), {}, 0.1, 0.0, 0.0, 0.0, &error)) << error;
  paper.addObject(seen("person", 2.0, 4.0, 1.0, 3.0));
  EXPECT_EQ(paper.room(1)->label, 1);  // kitchen, by the person's 0.07
}

TEST(SemanticMap, RejectsABadConfig)
{
  auto c = config();
  c.min_sightings = 0;
  std::string error;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("min_sightings"), std::string::npos);
  EXPECT_THROW(SemanticMap(table(), c), std::invalid_argument);
  c = config();
  c.place_weight = 1.0;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("place_weight"), std::string::npos);
  c = config();
  c.sight_line_search = -0.1;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("sight_line_search"), std::string::npos);
}

// Camera coverage: a 180 deg view from the middle of room 1's bottom edge, 10 m range, covers the whole 5 x 2.5 m
// room and nothing of room 2 (rays stop at the room's end).
TEST(SemanticMap, CameraViewsCoverTheCameraRoomOnly)
{
  SemanticMap m = makeMap();
  EXPECT_NEAR(m.room(1)->coverage, 0.0, 0.0);
  // Looking right (yaw 0) with 60 deg: part of the room.
  m.addCameraView(0.05, 3.75, 0.0, 1.0471975511965976, 0.0, 10.0);
  const double part = m.room(1)->coverage;
  EXPECT_GT(part, 0.3);
  EXPECT_LT(part, 0.9);
  m.addCameraView(2.5, 2.55, 1.5707963267948966, 3.141592653589793, 0.0, 10.0);
  EXPECT_GT(m.room(1)->coverage, 0.99);
  EXPECT_LE(m.room(1)->coverage, 1.0);
  EXPECT_NEAR(m.room(2)->coverage, 0.0, 0.0);
  // Outside every room, or a bad view: nothing.
  EXPECT_TRUE(m.addCameraView(1.0, 1.0, 0.0, 1.0, 0.0, 5.0).empty());
  EXPECT_TRUE(m.addCameraView(7.0, 1.0, 0.0, 0.0, 0.0, 5.0).empty());
  EXPECT_NEAR(m.room(2)->coverage, 0.0, 0.0);
}

// Absence evidence (absence_weight w, coverage q): the sink (kitchen m_h 0.5) was never fused into room 1, so kitchen
// gets (0, w q 0.5, 1 - w q 0.5) = (0, 0.25 q, 1 - 0.25 q) for w = 0.5; office and corridor get nothing (the sink's
// m_h is 0 there); the monitor, fused, gives none. Kitchen total: (0, 0.3, 0.7) (+) (0, 0.25 q, 1 - 0.25 q) =
// (0, 1 - 0.7 (1 - 0.25 q), 0.7 (1 - 0.25 q)). The paper's variant (w = 0) ignores the coverage.
TEST(SemanticMap, AbsentObjectsCountAgainstTheirClassesByCoverage)
{
  semantic_places::FusionConfig c = config();
  c.absence_weight = 0.5;
  SemanticMap m = makeMap(c);
  SemanticMap paper = makeMap();
  for (SemanticMap* map : {&m, &paper})
  {
    map->addCameraView(2.5, 2.55, 1.5707963267948966, 3.141592653589793, 0.0, 10.0);
    map->addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));
    map->addObject(seen("monitor", 2.0, 4.0, 1.0, 3.0));
  }
  const double q = m.room(1)->coverage;
  ASSERT_GT(q, 0.99);
  expectMass(m.room(1)->absence[0], 0.0, 0.0, 1.0);
  expectMass(m.room(1)->absence[1], 0.0, 0.25 * q, 1.0 - 0.25 * q);
  expectMass(m.room(1)->absence[2], 0.0, 0.0, 1.0);
  expectMass(m.room(1)->total[0], 0.6, 0.0, 0.4);
  expectMass(m.room(1)->total[1], 0.0, 1.0 - 0.7 * (1.0 - 0.25 * q), 0.7 * (1.0 - 0.25 * q));
  expectMass(paper.room(1)->total[1], 0.0, 0.3, 0.7);
  // Room 2 was never observed: no absence evidence, whatever the weight.
  expectMass(m.room(2)->total[1], 0.0, 0.0, 1.0, 0.0);
  // A sink fused into room 1 removes its absence evidence.
  m.addObject(seen("sink", 3.0, 4.0, 1.0, 3.0));
  m.addObject(seen("sink", 3.0, 4.0, 1.0, 3.0));
  expectMass(m.room(1)->absence[1], 0.0, 0.0, 1.0);
  expectMass(m.room(1)->total[1], 0.5 * 0.7 / (1.0 - 0.5 * 0.3), 0.3 * 0.5 / (1.0 - 0.5 * 0.3),
             0.7 * 0.5 / (1.0 - 0.5 * 0.3));
  c.absence_weight = 1.5;
  std::string error;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("absence_weight"), std::string::npos) << error;
}

TEST(SemanticMap, RoomAreaEvidenceSpeaksForObservedRoomsOnly)
{
  semantic_places::MassTable t = table();
  // Below 20 m^2 for office, above for kitchen (the corridor's entries vacuous, as learnAreaMasses() leaves them).
  t.area.edges = {20.0};
  t.area.per_bin = {{{0.2, 0.0, 0.8}, {0.0, 0.2, 0.8}, BinaryMass::vacuous()},
                    {{0.0, 0.3, 0.7}, {0.3, 0.0, 0.7}, BinaryMass::vacuous()}};
  auto c = coarseConfig(false);
  c.area_weight = 0.5;
  std::string error;
  SemanticMap m(t, c);
  ASSERT_TRUE(m.setRooms(labels(), {}, 0.1, 0.0, 0.0, 0.0, &error)) << error;
  // Room 1: 5.0 x 2.5 m; room 2: 4.9 x 5.0 m (the rectangle around the cells).
  EXPECT_NEAR(m.room(1)->area, 12.5, 1e-4);
  EXPECT_NEAR(m.room(2)->area, 24.5, 1e-4);
  addCoarsePlaces(&m, 0.1, 0.0, 0.9);
  // Room 2: kitchen = place (0, 0.025, 0.975) (+) area (0.15, 0, 0.85), K = 0.025 * 0.15.
  const double k = 1.0 - 0.025 * 0.15;
  expectMass(m.room(2)->size[1], 0.15, 0.0, 0.85, 1e-12);
  expectMass(m.room(2)->total[1], 0.975 * 0.15 / k, 0.025 * 0.85 / k, 0.975 * 0.85 / k, 1e-9);
  expectMass(m.room(2)->size[0], 0.0, 0.15, 0.85, 1e-12);
  EXPECT_EQ(m.room(2)->label, 1);
  // Room 1 was never observed: its area says nothing.
  for (std::size_t i = 0; i < 3; ++i)
  {
    expectMass(m.room(1)->total[i], 0.0, 0.0, 1.0, 0.0);
  }
  // Off (the default), the same scans give belief to the corridor only (0.025), which the decision by belief takes.
  c.area_weight = 0.0;
  SemanticMap off(t, c);
  ASSERT_TRUE(off.setRooms(labels(), {}, 0.1, 0.0, 0.0, 0.0, &error)) << error;
  addCoarsePlaces(&off, 0.1, 0.0, 0.9);
  expectMass(off.room(2)->size[1], 0.0, 0.0, 1.0, 0.0);
  EXPECT_EQ(off.room(2)->label, 2);
  // A room the corridor rules flag gets no area evidence (the masses were learned over rooms).
  c.area_weight = 0.5;
  SemanticMap flagged(t, c);
  ASSERT_TRUE(flagged.setRooms(labels(), {2}, 0.1, 0.0, 0.0, 0.0, &error)) << error;
  addCoarsePlaces(&flagged, 0.1, 0.0, 0.9);
  expectMass(flagged.room(2)->size[1], 0.0, 0.0, 1.0, 0.0);
  c.area_weight = 1.5;
  EXPECT_FALSE(c.validate(&error));
  EXPECT_NE(error.find("area_weight"), std::string::npos);
}
