// Unit tests of the search region (Sec. 2.1), kinematics (1), FoV (6) and viability.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "swarm/grid.hpp"

namespace swarm {
namespace {

// Scenario 1: 50 x 50 cells of 40 m, v dt = 400 * 0.1 = 40 m = one cell.
Grid scenario1(double sensor_radius = 60.0) { return Grid(50, 50, 40.0, 400.0, 0.1, sensor_radius); }

TEST(GridBasics, Dimensions) {
  const Grid g = scenario1();
  EXPECT_EQ(g.cells_x(), 50);
  EXPECT_EQ(g.cells_y(), 50);
  EXPECT_EQ(g.cell_count(), 2500);
  EXPECT_DOUBLE_EQ(g.cell_size(), 40.0);
  EXPECT_THROW(Grid(0, 5, 40, 400, 0.1, 60), std::invalid_argument);
  EXPECT_THROW(Grid(5, 5, 0, 400, 0.1, 60), std::invalid_argument);
}

TEST(GridCellId, PaperNumbering) {
  const Grid g = scenario1();
  // c = m + (n - 1) L_x
  EXPECT_EQ(g.cell_id({1, 1}), 1);
  EXPECT_EQ(g.cell_id({10, 1}), 10);
  EXPECT_EQ(g.cell_id({1, 2}), 51);             // 1 + 1*50
  EXPECT_EQ(g.cell_id({10, 40}), 1960);         // 10 + 39*50
  EXPECT_EQ(g.cell_id({50, 50}), 2500);         // 50 + 49*50
  EXPECT_EQ(g.index({10, 40}), 1959);           // 0-based = id - 1
  EXPECT_EQ(g.cell_at(1959), (Cell{10, 40}));
  EXPECT_EQ(g.cell_at(0), (Cell{1, 1}));
  EXPECT_EQ(g.cell_at(2499), (Cell{50, 50}));
  // Non-square: L_x = 7, cell (3, 4) -> 3 + 3*7 = 24.
  const Grid r(7, 5, 10, 100, 0.1, 5);
  EXPECT_EQ(r.cell_id({3, 4}), 24);
  EXPECT_EQ(r.cell_at(23), (Cell{3, 4}));
}

TEST(GridCentre, Scenario1Tables) {
  const Grid g = scenario1();
  // x = -L/2 + (m - 0.5) dx = -1000 + 9.5*40 = -620; y = -1000 + 0.5*40 = -980.
  auto expect_centre = [&](Cell c, double x, double y) {
    const Vec2 p = g.centre(c);
    EXPECT_DOUBLE_EQ(p.x, x) << c.m << "," << c.n;
    EXPECT_DOUBLE_EQ(p.y, y) << c.m << "," << c.n;
  };
  expect_centre({10, 1}, -620, -980);  // Table 1, A_1
  expect_centre({20, 1}, -220, -980);  // A_2: -1000 + 19.5*40
  expect_centre({30, 1}, 180, -980);   // A_3 (the paper's -180 is a typo)
  expect_centre({40, 1}, 580, -980);   // A_4
  expect_centre({10, 10}, -620, -620);  // Table 2, T_1
  expect_centre({10, 40}, -620, 580);   // T_2
  expect_centre({40, 10}, 580, -620);   // T_3
  expect_centre({1, 1}, -980, -980);
  expect_centre({50, 50}, 980, 980);
}

TEST(GridCellOf, InverseOfCentreAndClamped) {
  const Grid g = scenario1();
  EXPECT_EQ(g.cell_of({-620, -980}), (Cell{10, 1}));
  EXPECT_EQ(g.cell_of({-1000, -1000}), (Cell{1, 1}));   // region corner
  EXPECT_EQ(g.cell_of({-960.0, -1000}), (Cell{2, 1}));  // left edge of cell 2: floor(40/40)+1
  EXPECT_EQ(g.cell_of({5000, 5000}), (Cell{50, 50}));   // clamped
  EXPECT_EQ(g.cell_of({-5000, 0}), (Cell{1, 26}));      // y = 0: floor(1000/40)+1 = 26
}

TEST(GridKinematics1, EightHeadingsOneCellPerStep) {
  const Grid g = scenario1();
  // In[40 cos psi / 40], In[40 sin psi / 40], psi = h * 45 deg; round(0.7071) = 1.
  const std::array<int, 2> want[8] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  for (int h = 0; h < 8; ++h) EXPECT_EQ(g.step_increment(h), want[h]) << "heading " << h;
}

TEST(GridKinematics1, TwoCellsPerStepRoundsDiagonals) {
  // v dt = 80 m = 2 cells: axis moves 2 cells, diagonal round(2 * 0.7071 = 1.414) = 1.
  const Grid g(50, 50, 40.0, 800.0, 0.1, 60.0);
  EXPECT_EQ(g.step_increment(0), (std::array<int, 2>{2, 0}));
  EXPECT_EQ(g.step_increment(1), (std::array<int, 2>{1, 1}));
  EXPECT_EQ(g.step_increment(2), (std::array<int, 2>{0, 2}));
  EXPECT_EQ(g.step_increment(5), (std::array<int, 2>{-1, -1}));
}

TEST(GridKinematics1, TurnsAndAdvance) {
  EXPECT_EQ(turn_heading(0, Turn::Left), 1);   // counter-clockwise
  EXPECT_EQ(turn_heading(0, Turn::Right), 7);  // wraps
  EXPECT_EQ(turn_heading(7, Turn::Left), 0);
  EXPECT_EQ(turn_heading(3, Turn::Straight), 3);
  const Grid g = scenario1();
  // From (10,1) heading 45 deg (h = 1): left -> north (10,2); straight -> (11,2); right -> east (11,1).
  EXPECT_EQ(g.advance({{10, 1}, 1}, Turn::Left), (Pose{{10, 2}, 2}));
  EXPECT_EQ(g.advance({{10, 1}, 1}, Turn::Straight), (Pose{{11, 2}, 1}));
  EXPECT_EQ(g.advance({{10, 1}, 1}, Turn::Right), (Pose{{11, 1}, 0}));
  EXPECT_EQ(g.advance({{1, 1}, 4}, Turn::Straight), (Pose{{0, 1}, 4}));  // may leave the region
}

TEST(GridFov6, SizesByRadius) {
  // R_s = 60 m with 40 m cells: r = 1.5 cells, offsets with dm^2 + dn^2 <= 2.25:
  // centre + 4 at distance 1 + 4 at sqrt 2 = 9.
  EXPECT_EQ(scenario1(60).fov_size(), 9u);
  // R_s = 20 m: r = 0.5 -> only the own cell.
  EXPECT_EQ(scenario1(20).fov_size(), 1u);
  // R_s = 40 m: r = 1, the 4 side neighbours at exactly R_s are inside (<=): 5.
  EXPECT_EQ(scenario1(40).fov_size(), 5u);
  // R_s = 100 m: r = 2.5, dm^2 + dn^2 <= 6.25: 1 (0) + 4 (1) + 4 (2) + 4 (4) + 8 (5) = 21;
  // (2,2) at 8 is out.
  EXPECT_EQ(scenario1(100).fov_size(), 21u);
  // R_s = 0: the own cell only (centre at distance 0).
  EXPECT_EQ(scenario1(0).fov_size(), 1u);
}

TEST(GridFov6, InteriorCellsExactly) {
  const Grid g = scenario1(60);
  std::vector<int> got = g.fov({25, 25});
  std::sort(got.begin(), got.end());
  std::vector<int> want;
  for (int n = 24; n <= 26; ++n)
    for (int m = 24; m <= 26; ++m) want.push_back(g.index({m, n}));
  EXPECT_EQ(got, want);
}

TEST(GridFov6, ClippedAtTheBorder) {
  const Grid g = scenario1(60);
  // Corner (1,1): only offsets with dm, dn >= 0: (0,0), (1,0), (0,1), (1,1).
  std::vector<int> corner = g.fov({1, 1});
  std::sort(corner.begin(), corner.end());
  EXPECT_EQ(corner, (std::vector<int>{0, 1, 50, 51}));
  // Bottom edge (25,1): 3 columns x 2 rows = 6.
  EXPECT_EQ(g.fov({25, 1}).size(), 6u);
  // R_s = 100 at the corner: dm, dn in 0..2 with dm^2 + dn^2 <= 6.25 -> 9 - (2,2) = 8.
  EXPECT_EQ(scenario1(100).fov({1, 1}).size(), 8u);
  // R_s = 100 at (2,1): dm in -1..2, dn in 0..2, minus (2,2) and (-1,... none out): 12 - 1 = 11.
  EXPECT_EQ(scenario1(100).fov({2, 1}).size(), 11u);
}

TEST(GridViability, CornerHeadings) {
  const Grid g = scenario1();
  // (1,1) heading 225 deg (h = 5, south-west): left -> S to (1,0), straight -> (0,0),
  // right -> W to (0,1): every successor leaves the region.
  EXPECT_FALSE(g.viable({{1, 1}, 5}));
  EXPECT_FALSE(g.viable({{1, 1}, 4}));  // W: (0,1), (0,0), NW (0,2)
  EXPECT_FALSE(g.viable({{1, 1}, 6}));  // S: (1,0), SE (2,0), SW (0,0)
  EXPECT_TRUE(g.viable({{1, 1}, 0}));   // E
  EXPECT_TRUE(g.viable({{1, 1}, 1}));   // NE
  EXPECT_TRUE(g.viable({{1, 1}, 2}));   // N
  EXPECT_TRUE(g.viable({{1, 1}, 3}));   // NW: right turn to N at (1,2) continues north
  EXPECT_TRUE(g.viable({{1, 1}, 7}));   // SE: left turn to E at (2,1)
  // The other corners by symmetry.
  EXPECT_FALSE(g.viable({{50, 50}, 1}));  // NE out of (50,50)
  EXPECT_FALSE(g.viable({{50, 1}, 7}));   // SE out of (50,1)
  EXPECT_FALSE(g.viable({{1, 50}, 3}));   // NW out of (1,50)
}

TEST(GridViability, EdgeAndOneCellIn) {
  const Grid g = scenario1();
  EXPECT_FALSE(g.viable({{25, 1}, 6}));  // S on the bottom edge: (24..26, 0)
  EXPECT_TRUE(g.viable({{25, 1}, 5}));   // SW on the edge: right turn to W along the edge
  // (2,2) heading SW is not viable either although its straight successor (1,1) is in the
  // region: straight -> (1,1) h5 (dead), left -> (2,1) h6 (dead), right -> (1,2) h4
  // (W at the left edge: (0,2), (0,1), (0,3): dead).
  EXPECT_FALSE(g.viable({{2, 2}, 5}));
  // (3,3) SW is viable: left -> (3,2) S, then left -> (4,1) SE, then left -> E.
  EXPECT_TRUE(g.viable({{3, 3}, 5}));
  EXPECT_FALSE(g.viable({{0, 1}, 0}));   // outside the region
  EXPECT_TRUE(g.viable({{25, 25}, 3}));
}

TEST(GridViability, TooSmallRegionHasNoViableState) {
  // A full turn takes 8 moves of 45 deg, whose octagon spans 4 x 4 cells; on a 3 x 3
  // grid no endless path exists.
  const Grid g(3, 3, 40, 400, 0.1, 60);
  for (int i = 0; i < g.cell_count(); ++i)
    for (int h = 0; h < 8; ++h) EXPECT_FALSE(g.viable({g.cell_at(i), h}));
  const Grid g4(4, 4, 40, 400, 0.1, 60);
  // E, NE, N, NW, W, SW, S, SE from (2,1): (3,1) (4,2) (4,3) (3,4) (2,4) (1,3) (1,2) (2,1).
  EXPECT_TRUE(g4.viable({{2, 1}, 0}));
}

TEST(GridViability, EveryViableStateHasAViableSuccessor) {
  const Grid g(9, 7, 40, 400, 0.1, 60);
  int viable = 0;
  for (int i = 0; i < g.cell_count(); ++i)
    for (int h = 0; h < 8; ++h) {
      const Pose p{g.cell_at(i), h};
      if (!g.viable(p)) continue;
      ++viable;
      bool any = false;
      for (Turn t : {Turn::Left, Turn::Straight, Turn::Right}) any = any || g.viable(g.advance(p, t));
      EXPECT_TRUE(any) << p.cell.m << "," << p.cell.n << " h" << h;
    }
  EXPECT_GT(viable, 0);
}

}  // namespace
}  // namespace swarm
