// The fused semantic map as the localizer's semantic grid (fused_semantic_grid.h, issue 8 item 5):
// class mapping, the per-room distribution (hand-computed), the cell lookup, validation, and the grid and filter
// taking the layer without a reset.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "semantic_places/core/fused_semantic_grid.h"
#include "semantic_places/core/observation_place_class.h"
#include "semantic_places/core/semantic_grid_map.h"
#include "semantic_places/core/semantic_localizer.h"

using namespace semantic_places;

namespace
{
const std::vector<std::string> FUSION = {"corridor", "office", "lab", "stairs"};
const std::vector<std::string> MODEL = {"corridor", "doorway", "room"};
const std::map<std::string, std::string> RENAME = {{"office", "room"}, {"lab", "room"}};

/// 4 x 2 cells of 0.5 m at (1, 2): room 1 the left 2 x 2 cells, room 2 the two cells at the top right, no room at
/// the bottom right. Room 1 observed with BetP (0.1, 0.4, 0.3, 0.2), room 2 never observed.
FusedRoomGrid smallGrid()
{
  FusedRoomGrid g;
  g.resolution = 0.5;
  g.width = 4;
  g.height = 2;
  g.origin_x = 1.0;
  g.origin_y = 2.0;
  g.classes = FUSION;
  g.room_ids = {1, 1, 0, 0,   // row 0 (bottom)
                1, 1, 2, 2};  // row 1
  g.probabilities = {0.1f, 0.4f, 0.3f, 0.2f, 0.25f, 0.25f, 0.25f, 0.25f};
  g.observed = {1, 0};
  return g;
}
}  // namespace

TEST(FusedSemanticGrid, MapsFusionClassesThroughTheRenaming)
{
  const std::vector<int> g = modelClassOf(FUSION, MODEL, RENAME);
  EXPECT_EQ(g, (std::vector<int>{0, 2, 2, -1}));
  // Without the renaming only corridor is a model class.
  EXPECT_EQ(modelClassOf(FUSION, MODEL, {}), (std::vector<int>{0, -1, -1, -1}));
}

TEST(FusedSemanticGrid, SumsMappedBetPAndSpreadsUnknownClassesEvenly)
{
  const float betp[4] = {0.1f, 0.4f, 0.3f, 0.2f};
  const std::vector<double> w = modelDistribution(betp, modelClassOf(FUSION, MODEL, RENAME), 3);
  ASSERT_EQ(w.size(), 3u);
  // corridor 0.1 + 0.2 / 3, doorway 0.2 / 3, room 0.4 + 0.3 + 0.2 / 3 (stairs is not a model class).
  EXPECT_NEAR(w[0], 0.1 + 0.2 / 3.0, 1e-6);
  EXPECT_NEAR(w[1], 0.2 / 3.0, 1e-6);
  EXPECT_NEAR(w[2], 0.7 + 0.2 / 3.0, 1e-6);
  // A row without mass is uniform.
  const float zero[4] = {0.0f, 0.0f, 0.0f, 0.0f};
  const std::vector<double> u = modelDistribution(zero, modelClassOf(FUSION, MODEL, RENAME), 3);
  for (double v : u)
    EXPECT_NEAR(v, 1.0 / 3.0, 1e-12);
}

TEST(FusedSemanticGrid, ObservedRoomsGetTheirRowUnknownRoomsAndNoRoomStayUniform)
{
  GridGeometry t;
  t.width = 4;
  t.height = 2;
  t.resolution = 0.5;
  t.origin_x = 1.0;
  t.origin_y = 2.0;
  SemanticLayer layer;
  std::string error;
  ASSERT_TRUE(fusedToSemanticLayer(smallGrid(), t, MODEL, RENAME, &layer, &error)) << error;
  EXPECT_EQ(layer.rooms_applied, 1u);
  EXPECT_EQ(layer.rooms_unknown, 1u);
  EXPECT_EQ(layer.labelled_cells, 4u);
  EXPECT_EQ(layer.cell_distribution, (std::vector<int32_t>{0, 0, -1, -1, 0, 0, -1, -1}));
  ASSERT_EQ(layer.distributions.size(), 3u);
  EXPECT_NEAR(layer.distributions[2], 0.7 + 0.2 / 3.0, 1e-6);
}

TEST(FusedSemanticGrid, LooksUpTheFusedCellUnderEachTargetCellCentre)
{
  // Target: 0.25 m cells from (0.5, 2.0), 10 x 4. Target cell (cx, cy) has its centre at x = 0.625 + 0.25 cx,
  // y = 2.125 + 0.25 cy: x < 1 (cx 0, 1) is outside the fused grid, x in [1, 2) (cx 2..5) is room 1, x in [2, 3)
  // (cx 6..9) is room 2 (top, cy 2, 3) or no room (bottom).
  GridGeometry t;
  t.width = 10;
  t.height = 4;
  t.resolution = 0.25;
  t.origin_x = 0.5;
  t.origin_y = 2.0;
  SemanticLayer layer;
  std::string error;
  ASSERT_TRUE(fusedToSemanticLayer(smallGrid(), t, MODEL, RENAME, &layer, &error)) << error;
  EXPECT_EQ(layer.labelled_cells, 16u);  // 4 columns x 4 rows of room 1
  for (int cy = 0; cy < 4; ++cy)
    for (int cx = 0; cx < 10; ++cx)
      EXPECT_EQ(layer.cell_distribution[static_cast<std::size_t>(cy) * 10 + cx], (cx >= 2 && cx <= 5) ? 0 : -1)
          << cx << " " << cy;
}

TEST(FusedSemanticGrid, RefusesInconsistentGrids)
{
  GridGeometry t;
  t.width = 4;
  t.height = 2;
  SemanticLayer layer;
  std::string error;
  FusedRoomGrid bad = smallGrid();
  bad.room_ids.pop_back();
  EXPECT_FALSE(fusedToSemanticLayer(bad, t, MODEL, RENAME, &layer, &error));
  EXPECT_NE(error.find("room_ids"), std::string::npos) << error;
  bad = smallGrid();
  bad.room_ids[0] = 3;
  EXPECT_FALSE(bad.validate(&error));
  EXPECT_NE(error.find("room id 3"), std::string::npos) << error;
  bad = smallGrid();
  bad.probabilities[1] = std::nanf("");
  EXPECT_FALSE(bad.validate(&error));
  bad = smallGrid();
  bad.probabilities.pop_back();
  EXPECT_FALSE(bad.validate(&error));
  EXPECT_FALSE(fusedToSemanticLayer(smallGrid(), t, {}, RENAME, &layer, &error));
  t.width = 0;
  EXPECT_FALSE(fusedToSemanticLayer(smallGrid(), t, MODEL, RENAME, &layer, &error));
}

TEST(CSemanticGridMap2D, SetDistributionsReplacesTheClassesAndChecksSizes)
{
  CSemanticGridMap2D grid(0.0, 2.0, 0.0, 1.0, 1.0, 2);  // 2 x 1 cells, 2 classes
  grid.likelihoodOptions.confusion = {0.8, 0.2, 0.3, 0.7};
  grid.setCellClass(0, 0, 0);
  grid.setCellClass(1, 0, 1);
  CObservationPlaceClass z;
  z.label = 0;
  EXPECT_NEAR(grid.classLikelihood(z, 0, 0), 0.8, 1e-12);
  // Cell 0: (3, 1) normalised to (0.75, 0.25); cell 1 unlabelled.
  ASSERT_TRUE(grid.setDistributions({0, -1}, {3.0, 1.0}));
  EXPECT_NEAR(grid.classLikelihood(z, 0, 0), 0.75 * 0.8 + 0.25 * 0.3, 1e-12);
  EXPECT_NEAR(grid.classLikelihood(z, 1, 0), 0.5 * 0.8 + 0.5 * 0.3, 1e-12);
  EXPECT_EQ(grid.cellClass(1, 0), SEMANTIC_CELL_UNLABELLED);
  // Replaced again (no growth): cell 1 now row 0.
  ASSERT_TRUE(grid.setDistributions({-1, 0}, {0.0, 2.0}));
  EXPECT_NEAR(grid.classLikelihood(z, 1, 0), 0.3, 1e-12);
  EXPECT_NEAR(grid.classLikelihood(z, 0, 0), 0.55, 1e-12);
  EXPECT_FALSE(grid.setDistributions({0}, {1.0, 0.0}));          // one cell for two
  EXPECT_FALSE(grid.setDistributions({0, 1}, {1.0, 0.0}));       // row 1 does not exist
  EXPECT_FALSE(grid.setDistributions({0, 0}, {1.0, 0.0, 1.0}));  // not a multiple of K
  EXPECT_NEAR(grid.classLikelihood(z, 1, 0), 0.3, 1e-12);        // unchanged by the refusals
}

// The filter takes a fused layer without a reset, and the semantic term then follows it: particles spread over a
// free 4 x 2 m area without classes; the fused layer says the left half is a corridor, the right half a room. After
// "corridor" observations the cloud moves left.
TEST(SemanticLocalizer, TakesAFusedLayerWithoutResettingTheParticles)
{
  OccupancyClassGrid g;
  g.width = 40;
  g.height = 20;
  g.resolution = 0.1;
  g.occupancy.assign(800, 0);
  SemanticLocalizerConfig c;
  c.mode = LocalizationMode::SEMANTIC;
  c.particles = 2000;
  c.occupancy_prior = false;
  c.seed = 5;
  SemanticLocalizer loc;
  std::string error;
  const PlaceObservationModel model = PlaceObservationModel::symmetric({"corridor", "room"}, 0.9);
  ASSERT_TRUE(loc.init(g, model, c, &error)) << error;
  EXPECT_FALSE(loc.setSemanticDistributions({0}, {1.0, 0.0}, &error));
  loc.resetGaussian(Pose2D{2.0, 1.0, 0.0}, {1.0, 0, 0, 0, 0.1, 0, 0, 0, 0.01});
  const std::vector<Pose2D> before = loc.particlePoses();
  ASSERT_GT(before.size(), 100u);

  GridGeometry t;
  ASSERT_TRUE(loc.semanticGridGeometry(&t.width, &t.height, &t.resolution, &t.origin_x, &t.origin_y));
  EXPECT_EQ(t.width, 40);
  EXPECT_EQ(t.height, 20);
  FusedRoomGrid f;
  f.resolution = 0.1;
  f.width = 40;
  f.height = 20;
  f.classes = {"corridor", "office"};
  f.room_ids.assign(800, 0);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x)
      f.room_ids[static_cast<std::size_t>(y) * 40 + x] = x < 20 ? 1 : 2;
  f.probabilities = {1.0f, 0.0f, 0.0f, 1.0f};
  f.observed = {1, 1};
  SemanticLayer layer;
  ASSERT_TRUE(fusedToSemanticLayer(f, t, model.classes, {{"office", "room"}}, &layer, &error)) << error;
  EXPECT_EQ(layer.labelled_cells, 800u);
  ASSERT_TRUE(loc.setSemanticDistributions(layer.cell_distribution, layer.distributions, &error)) << error;
  const std::vector<Pose2D> after = loc.particlePoses();
  ASSERT_EQ(after.size(), before.size());
  for (std::size_t i = 0; i < after.size(); ++i)
  {
    EXPECT_EQ(after[i].x, before[i].x);
    EXPECT_EQ(after[i].y, before[i].y);
  }
  PlaceObservation z;
  z.label = 0;  // corridor
  for (int k = 0; k < 3; ++k)
    loc.update(Pose2D{}, nullptr, Pose2D{}, &z, k, true);
  EXPECT_LT(loc.meanPose().x, 1.7);  // the left half's mean is below 2 - 0.8 / 2.5 (prior N(2, 1) cut at 0 .. 4)

  // Control: the same filter without the layer (every cell uniform) stays centred.
  SemanticLocalizer plain;
  ASSERT_TRUE(plain.init(g, model, c, &error)) << error;
  plain.resetGaussian(Pose2D{2.0, 1.0, 0.0}, {1.0, 0, 0, 0, 0.1, 0, 0, 0, 0.01});
  for (int k = 0; k < 3; ++k)
    plain.update(Pose2D{}, nullptr, Pose2D{}, &z, k, true);
  EXPECT_NEAR(plain.meanPose().x, 2.0, 0.15);
}
