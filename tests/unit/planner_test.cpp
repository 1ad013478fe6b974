// Unit tests of the planning equations and the receding-horizon planner (Sec. 4):
// connectivity potential (28)(29), rivaling force and waypoint collision cost (24), and
// Planner::plan on hand-built situations whose best path is known.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "swarm/grid.hpp"
#include "swarm/planner.hpp"

namespace swarm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ------------------------------------------------------------- (28), (29)

// R_c = 1000 m, r_c = 0.8 R_c = 800 m: zero up to r_c/2 = 400 m, infinite from R_c/2 = 500 m.
TEST(ConnectivityPotential28, ZeroInsideInnerRadius) {
  EXPECT_DOUBLE_EQ(connectivity_potential({0, 0}, {0, 0}, 800, 1000), 0.0);
  EXPECT_DOUBLE_EQ(connectivity_potential({399, 0}, {0, 0}, 800, 1000), 0.0);
  EXPECT_DOUBLE_EQ(connectivity_potential({0, 400}, {0, 0}, 800, 1000), 0.0);  // numerator 0
}

TEST(ConnectivityPotential28, HandValueInTheBand) {
  // d = 450: (450^2 - 400^2) / (450^2 - 500^2) = 42500 / -47500 = -17/19;
  // min(0, -17/19)^2 = 289/361 = 0.80055...
  EXPECT_NEAR(connectivity_potential({450, 0}, {0, 0}, 800, 1000), 289.0 / 361.0, 1e-12);
  // Same distance in another direction and around another centre.
  EXPECT_NEAR(connectivity_potential({100 + 270, 200 + 360}, {100, 200}, 800, 1000), 289.0 / 361.0, 1e-12);
  // d = 490: (240100 - 160000) / (240100 - 250000) = 80100 / -9900; squared = 65.4628...
  EXPECT_NEAR(connectivity_potential({490, 0}, {0, 0}, 800, 1000), std::pow(80100.0 / 9900.0, 2), 1e-9);
  EXPECT_GT(connectivity_potential({401, 0}, {0, 0}, 800, 1000), 0.0);
}

TEST(ConnectivityPotential28, InfiniteAtAndBeyondOuterRadius) {
  EXPECT_EQ(connectivity_potential({500, 0}, {0, 0}, 800, 1000), kInf);  // d = R_c/2
  EXPECT_EQ(connectivity_potential({0, -600}, {0, 0}, 800, 1000), kInf);
  EXPECT_EQ(connectivity_potential({5000, 5000}, {0, 0}, 800, 1000), kInf);  // not 0 as printed
}

TEST(ConnectivityPotential28, IncreasesThroughTheBand) {
  double last = 0.0;
  for (double d = 410; d < 500; d += 10) {
    const double v = connectivity_potential({d, 0}, {0, 0}, 800, 1000);
    EXPECT_GT(v, last) << d;
    last = v;
  }
}

TEST(TotalConnectivityPotential29, SumsOverDisks) {
  const std::vector<Vec2> two = {{0, 0}, {900, 0}};
  // The cell at (450, 0) is 450 m from both centres: 2 * 289/361 = 1.60111
  EXPECT_NEAR(total_connectivity_potential({450, 0}, two, 800, 1000), 578.0 / 361.0, 1e-12);
  // (100, 0): 0 from the first disk (100 m), infinite from the second (800 m).
  EXPECT_EQ(total_connectivity_potential({100, 0}, two, 800, 1000), kInf);
  EXPECT_DOUBLE_EQ(total_connectivity_potential({100, 0}, std::vector<Vec2>{}, 800, 1000), 0.0);
}

// --------------------------------------------------- rivaling force, (24)

Grid scenario1() { return Grid(50, 50, 40.0, 400.0, 0.1, 60.0); }

TEST(RivalingForce, OppositeHeadingPushesAway) {
  const Grid g = scenario1();
  const PlannerConfig cfg;  // range 120 m, heading 45 deg, gain 1
  // Self (25,25) east, other (27,25) west, 80 m: |F| = 1 * 40 / 80 = 0.5 along mu_i - mu_j = -x.
  const std::vector<NeighbourState> nb = {{2, {{27, 25}, 4}}};
  const Vec2 f = rivaling_force(g, {{25, 25}, 0}, nb, cfg);
  EXPECT_NEAR(f.x, -0.5, 1e-12);
  EXPECT_NEAR(f.y, 0.0, 1e-12);
}

TEST(RivalingForce, HeadingAndRangeConditions) {
  const Grid g = scenario1();
  const PlannerConfig cfg;
  const Pose self{{25, 25}, 0};
  auto force = [&](std::vector<NeighbourState> nb) { return rivaling_force(g, self, nb, cfg); };
  // Perpendicular (90 deg, not within 45 of same or opposite): no force.
  Vec2 f = force({{2, {{27, 25}, 2}}});
  EXPECT_DOUBLE_EQ(f.x, 0.0);
  EXPECT_DOUBLE_EQ(f.y, 0.0);
  // Same heading at exactly 120 m (3 cells north): |F| = 40/120 = 1/3, pointing south.
  f = force({{2, {{25, 28}, 0}}});
  EXPECT_NEAR(f.x, 0.0, 1e-12);
  EXPECT_NEAR(f.y, -1.0 / 3.0, 1e-12);
  // 160 m > 120 m: no force.
  f = force({{2, {{25, 29}, 0}}});
  EXPECT_DOUBLE_EQ(f.y, 0.0);
  // 45 deg heading difference counts (<= 45): diagonal 56.57 m, |F| = 40/56.57 = 0.7071
  // along (-1,-1)/sqrt 2 -> (-0.5, -0.5).
  f = force({{2, {{26, 26}, 1}}});
  EXPECT_NEAR(f.x, -0.5, 1e-12);
  EXPECT_NEAR(f.y, -0.5, 1e-12);
  // 135 deg (3 headings apart) is within 45 of opposite: counts. Other at (27,25): (-0.5, 0).
  f = force({{2, {{27, 25}, 3}}});
  EXPECT_NEAR(f.x, -0.5, 1e-12);
  // Two neighbours add up: (-0.5, 0) + (0, -1/3).
  f = force({{2, {{27, 25}, 4}}, {3, {{25, 28}, 0}}});
  EXPECT_NEAR(f.x, -0.5, 1e-12);
  EXPECT_NEAR(f.y, -1.0 / 3.0, 1e-12);
  // Same cell (d = 0) is skipped rather than dividing by zero.
  f = force({{2, {{25, 25}, 0}}});
  EXPECT_DOUBLE_EQ(f.x, 0.0);
  EXPECT_DOUBLE_EQ(f.y, 0.0);
}

TEST(RivalingForce, GainScales) {
  const Grid g = scenario1();
  PlannerConfig cfg;
  cfg.rival_gain = 2.0;  // |F| = 2 * 40 / 80 = 1
  const std::vector<NeighbourState> nb = {{2, {{27, 25}, 4}}};
  EXPECT_NEAR(rivaling_force(g, {{25, 25}, 0}, nb, cfg).x, -1.0, 1e-12);
}

TEST(WaypointCollisionCost24, Values) {
  const Vec2 west{-0.5, 0.0};  // |F| = 0.5 pointing west (heading 4)
  EXPECT_NEAR(waypoint_collision_cost(west, 4), 1.0, 1e-12);                               // theta 0: e^0
  EXPECT_NEAR(waypoint_collision_cost(west, 0), std::exp(0.5), 1e-12);                     // theta pi: e^0.5 = 1.6487
  EXPECT_NEAR(waypoint_collision_cost(west, 2), std::exp(0.5 * std::sin(M_PI / 4)), 1e-12);  // e^0.35355 = 1.4241
  EXPECT_NEAR(waypoint_collision_cost(west, 5), std::exp(0.5 * std::sin(M_PI / 8)), 1e-12);  // theta 45 deg
  // F = (3, 4), |F| = 5, heading east: cos theta = 0.6, sin(theta/2) = sqrt((1 - 0.6)/2) = sqrt(0.2);
  // cost = exp(5 sqrt 0.2) = exp(sqrt 5) = 9.35647.
  EXPECT_NEAR(waypoint_collision_cost({3, 4}, 0), std::exp(std::sqrt(5.0)), 1e-9);
  EXPECT_DOUBLE_EQ(waypoint_collision_cost({0, 0}, 3), 1.0);  // no force: exp(0)
}

// -------------------------------------------------------------- Planner

// 20 x 20 cells of 40 m, one cell per step, R_s = 60 m (3 x 3 FoV), horizon 3.
class PlannerTest : public ::testing::Test {
 protected:
  Grid grid{20, 20, 40.0, 400.0, 0.1, 60.0};
  PlannerConfig cfg;  // lambda_a..d = 1, no fov_once
  std::vector<double> eta = std::vector<double>(400, 0.0);
  std::vector<double> pher = std::vector<double>(400, 0.0);

  void set_eta(double v, auto pred) {
    for (int i = 0; i < grid.cell_count(); ++i)
      if (pred(grid.cell_at(i))) eta[i] = v;
  }
  PlanResult plan(const Pose& self, std::vector<NeighbourState> nb = {}, std::vector<Vec2> disks = {},
                  double range = 4000.0) {
    Planner p(grid, cfg, range);
    return p.plan(self, eta, pher, nb, disks);
  }
};

// Self at (10,10) heading north throughout; its first moves are L (9,11) NW, S (10,11) N,
// R (11,11) NE. With no neighbours the collision cost of each waypoint is exp(0) = 1, so
// J_C = 3 for every path.

TEST_F(PlannerTest, UncertainRegionToTheLeftIsChosen) {
  set_eta(1.0, [](Cell c) { return c.m <= 7; });
  const auto r = plan({{10, 10}, 2});
  // J_A counts eta in the 3x3 FoV at each waypoint. Column m sees m-1..m+1, so a waypoint
  // at m = 9 sees nothing, m = 8 sees 3 cells, m = 7 sees 6. After q steps m >= 10 - q, so
  // the best is 0 + 3 + 6 = 9, reached only by turning left first. Ties among the paths
  // worth 9 go to the first in depth-first S, L, R order: L, S, S.
  EXPECT_EQ(r.first_turn, Turn::Left);
  EXPECT_EQ(r.status, PlanStatus::Ok);
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path[0], (Pose{{9, 11}, 3}));
  EXPECT_EQ(r.path[1], (Pose{{8, 12}, 3}));
  EXPECT_EQ(r.path[2], (Pose{{7, 13}, 3}));
  EXPECT_DOUBLE_EQ(r.j_a, 9.0);
  EXPECT_DOUBLE_EQ(r.j_b, 0.0);
  EXPECT_DOUBLE_EQ(r.j_c, 3.0);
  EXPECT_DOUBLE_EQ(r.j_d, 0.0);
  EXPECT_DOUBLE_EQ(r.value, 6.0);  // 1*9 + 1*0 - 1*3 - 1*0 (31)
  EXPECT_EQ(r.candidates, 27);     // 3^3, all viable in the interior
}

TEST_F(PlannerTest, PheromoneAttractsLikeUncertainty) {
  // J_B (23): same geometry as above, with the field in the pheromone map and lambda_b = 2.
  for (int i = 0; i < grid.cell_count(); ++i)
    if (grid.cell_at(i).m >= 13) pher[i] = 1.0;
  cfg.lambda_b = 2.0;
  const auto r = plan({{10, 10}, 2});
  // Mirror image: right first, then straight NE: (11,11), (12,12), (13,13): 0 + 3 + 6 = 9.
  EXPECT_EQ(r.first_turn, Turn::Right);
  EXPECT_DOUBLE_EQ(r.j_b, 9.0);
  EXPECT_DOUBLE_EQ(r.value, 15.0);  // 2*9 - 3
  EXPECT_EQ(r.path[2], (Pose{{13, 13}, 1}));
}

TEST_F(PlannerTest, TieBreakPrefersStraight) {
  set_eta(1.0, [](Cell) { return true; });
  const auto r = plan({{10, 10}, 2});
  // Every path sees 9 cells of eta = 1 per waypoint: J = 27 - 3 = 24 for all 27 paths;
  // the first candidate, straight-straight-straight, wins.
  EXPECT_EQ(r.first_turn, Turn::Straight);
  EXPECT_DOUBLE_EQ(r.value, 24.0);
  EXPECT_EQ(r.path[0], (Pose{{10, 11}, 2}));
  EXPECT_EQ(r.path[1], (Pose{{10, 12}, 2}));
  EXPECT_EQ(r.path[2], (Pose{{10, 13}, 2}));
}

TEST_F(PlannerTest, TieBetweenLeftAndRightPrefersLeft) {
  // eta = 1 except a corridor m = 9..11 straight ahead: straight-first paths reach at best
  // 0 + 3 + 6 = 9, left-first and right-first paths mirror each other with 3 + 6 + 9 = 18.
  set_eta(1.0, [](Cell c) { return c.m < 9 || c.m > 11; });
  const auto r = plan({{10, 10}, 2});
  EXPECT_EQ(r.first_turn, Turn::Left);
  EXPECT_DOUBLE_EQ(r.j_a, 18.0);
  EXPECT_EQ(r.path[0], (Pose{{9, 11}, 3}));
}

TEST_F(PlannerTest, NeverReturnsANonViablePath) {
  // Every viable state of the grid, horizons 1..4, with a field that pulls toward the
  // bottom-left corner (eta larger for smaller m + n).
  for (int i = 0; i < grid.cell_count(); ++i) {
    const Cell c = grid.cell_at(i);
    eta[i] = 1.0 / (c.m + c.n);
  }
  for (int horizon = 1; horizon <= 4; ++horizon) {
    cfg.horizon = horizon;
    Planner p(grid, cfg, 4000.0);
    for (int i = 0; i < grid.cell_count(); ++i)
      for (int h = 0; h < kHeadings; ++h) {
        const Pose self{grid.cell_at(i), h};
        if (!grid.viable(self)) continue;
        const auto r = p.plan(self, eta, pher, {}, {});
        ASSERT_EQ(r.path.size(), static_cast<std::size_t>(horizon));
        EXPECT_EQ(r.status, PlanStatus::Ok);
        EXPECT_EQ(r.path[0], grid.advance(self, r.first_turn));
        Pose prev = self;
        for (const Pose& q : r.path) {
          ASSERT_TRUE(grid.viable(q)) << "from " << self.cell.m << "," << self.cell.n << " h" << h;
          const bool one_turn = q == grid.advance(prev, Turn::Left) || q == grid.advance(prev, Turn::Straight) ||
                                q == grid.advance(prev, Turn::Right);
          EXPECT_TRUE(one_turn);
          prev = q;
        }
      }
  }
}

TEST_F(PlannerTest, CornerStatesHaveOneWayOut) {
  set_eta(1.0, [](Cell c) { return c.m > 1; });  // pull away from the corner column
  // (1,1) heading NW: left (0,1) W and straight (0,2) leave; right -> (1,2) N is the only move.
  auto r = plan({{1, 1}, 3});
  EXPECT_EQ(r.first_turn, Turn::Right);
  EXPECT_EQ(r.path[0], (Pose{{1, 2}, 2}));
  // (1,1) heading SE: straight (2,0) and right (1,0) leave; left -> (2,1) E.
  r = plan({{1, 1}, 7});
  EXPECT_EQ(r.first_turn, Turn::Left);
  EXPECT_EQ(r.path[0], (Pose{{2, 1}, 0}));
  // Non-viable start (the mission never produces one): reported, flies straight.
  r = plan({{1, 1}, 5});
  EXPECT_EQ(r.status, PlanStatus::Infeasible);
  EXPECT_EQ(r.first_turn, Turn::Straight);
  EXPECT_TRUE(r.path.empty());
  EXPECT_EQ(r.candidates, 0);
}

TEST_F(PlannerTest, WithoutNeighbourTheRightIsBest) {
  // Control for the next test: uncertainty at m >= 11. Right first: (11,11) sees 6, then
  // (12,12) and (13,13) see 9 each: 24. Straight first sees 3 at q = 1.
  set_eta(1.0, [](Cell c) { return c.m >= 11; });
  const auto r = plan({{10, 10}, 2});
  EXPECT_EQ(r.first_turn, Turn::Right);
  EXPECT_DOUBLE_EQ(r.j_a, 24.0);
}

TEST_F(PlannerTest, FirstMoveIntoANeighboursReachIsExcluded) {
  set_eta(1.0, [](Cell c) { return c.m >= 11; });
  // Neighbour at (12,12) heading west can reach (11,11) (SW), (11,12) (W), (11,13) (NW):
  // our right move (11,11) is excluded. Headings differ by 90 deg, so no rivaling force.
  // Its straight-flight prediction is (11,12), (10,12), (9,12) at q = 1, 2, 3.
  const auto r = plan({{10, 10}, 2}, {{2, {{12, 12}, 4}}});
  EXPECT_EQ(r.status, PlanStatus::Ok);
  EXPECT_EQ(r.first_turn, Turn::Straight);
  // S then R: (10,11) sees 3, (11,12) h NE sees 6, (12,13) sees 9 = 18. S, S would enter
  // (10,12) at q = 2, where the neighbour is predicted: +50 in J_C.
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path[0], (Pose{{10, 11}, 2}));
  EXPECT_EQ(r.path[1], (Pose{{11, 12}, 1}));
  EXPECT_EQ(r.path[2], (Pose{{12, 13}, 1}));
  EXPECT_DOUBLE_EQ(r.j_a, 18.0);
  EXPECT_DOUBLE_EQ(r.j_c, 3.0);
  EXPECT_DOUBLE_EQ(r.value, 15.0);
}

TEST_F(PlannerTest, PredictedCoincidenceCostsThePenalty) {
  // Uniform eta (J_A = 27 for every path). Neighbour at (12,12) heading west: it can reach
  // (11,11), (11,12), (11,13) next (so our right move is excluded), and its straight-flight
  // prediction is (11,12), (10,12), (9,12) at q = 1, 2, 3. Our straight-straight start
  // enters (10,12) at q = 2, where it is predicted: +50 in J_C. The first candidate in
  // S, L, R order without a coincidence is S, L, S: (10,11), (9,12) NW, (8,13) NW, J = 24.
  set_eta(1.0, [](Cell) { return true; });
  const std::vector<NeighbourState> nb = {{2, {{12, 12}, 4}}};
  const auto r = plan({{10, 10}, 2}, nb);
  EXPECT_EQ(r.status, PlanStatus::Ok);
  EXPECT_EQ(r.first_turn, Turn::Straight);
  ASSERT_EQ(r.path.size(), 3u);
  EXPECT_EQ(r.path[0], (Pose{{10, 11}, 2}));
  EXPECT_EQ(r.path[1], (Pose{{9, 12}, 3}));
  EXPECT_EQ(r.path[2], (Pose{{8, 13}, 3}));
  EXPECT_DOUBLE_EQ(r.j_c, 3.0);  // no coincidence, no rivaling force (headings 90 deg apart)
  EXPECT_DOUBLE_EQ(r.value, 24.0);
  // With the penalty off, straight-straight-straight wins the tie again.
  cfg.collision_penalty = 0.0;
  const auto r0 = plan({{10, 10}, 2}, nb);
  EXPECT_EQ(r0.path[1], (Pose{{10, 12}, 2}));
  EXPECT_EQ(r0.path[2], (Pose{{10, 13}, 2}));
  EXPECT_DOUBLE_EQ(r0.value, 24.0);
}

TEST_F(PlannerTest, AllFirstMovesCollidingIsInfeasible) {
  set_eta(1.0, [](Cell) { return true; });
  // Neighbour at (10,12) heading south reaches (11,11), (10,11), (9,11): all our first moves.
  const auto r = plan({{10, 10}, 2}, {{2, {{10, 12}, 6}}});
  EXPECT_EQ(r.status, PlanStatus::Infeasible);
  ASSERT_EQ(r.path.size(), 3u);
  for (const auto& q : r.path) EXPECT_TRUE(grid.viable(q));
}

// Disk of a maintained link centred on cell (10,7), 3 cells (120 m) south of the UAV.
Vec2 disk_centre(const Grid& g) { return g.centre({10, 7}); }

TEST_F(PlannerTest, LaterWaypointsOutsideTheDiskRelaxConstraints) {
  set_eta(1.0, [](Cell) { return true; });
  // R_c = 344 m: infeasible from R_c/2 = 172 m = 4.3 cells. First moves (9,11), (10,11),
  // (11,11) are sqrt(17) = 4.12, 4 and 4.12 cells away: inside. Every second waypoint is at
  // least sqrt(20) = 4.47 cells away ((8,11), (12,11)): outside.
  const auto r = plan({{10, 10}, 2}, {}, {disk_centre(grid)}, 344.0);
  EXPECT_EQ(r.status, PlanStatus::ConstraintsRelaxed);
  ASSERT_FALSE(r.path.empty());
  const Vec2 c = grid.centre(r.path[0].cell), d = disk_centre(grid);
  EXPECT_LT(std::hypot(c.x - d.x, c.y - d.y), 172.0);
}

TEST_F(PlannerTest, FirstMoveOutsideTheDiskIsInfeasible) {
  set_eta(1.0, [](Cell) { return true; });
  // R_c = 312 m: R_c/2 = 156 m = 3.9 cells; the UAV is 3 cells in, every first move >= 4 out.
  const auto r = plan({{10, 10}, 2}, {}, {disk_centre(grid)}, 312.0);
  EXPECT_EQ(r.status, PlanStatus::Infeasible);
  ASSERT_EQ(r.path.size(), 3u);
  for (const auto& q : r.path) EXPECT_TRUE(grid.viable(q));
}

TEST_F(PlannerTest, ConnectivityPotentialSteersThePath) {
  set_eta(1.0, [](Cell) { return true; });
  // R_c = 400 m: zero potential up to r_c/2 = 160 m (4 cells), infinite from 200 m (5 cells).
  // Disk centre (7,10), 3 cells west. Straight-straight-straight ends at (10,13), 3*sqrt 2 =
  // 4.24 cells = 169.7 m away: d^2 = 28800, so (28800 - 25600) / (28800 - 40000) = -2/7 and
  // V = 4/49. Straight-straight-left ends at (9,13), sqrt 13 = 3.61 cells: V = 0, J = 24.
  const std::vector<Vec2> disks = {grid.centre({7, 10})};
  const auto r = plan({{10, 10}, 2}, {}, disks, 400.0);
  EXPECT_EQ(r.status, PlanStatus::Ok);
  EXPECT_EQ(r.path[2], (Pose{{9, 13}, 3}));
  EXPECT_DOUBLE_EQ(r.j_d, 0.0);
  EXPECT_DOUBLE_EQ(r.value, 24.0);
  // The straight path's potential, by hand.
  EXPECT_NEAR(connectivity_potential(grid.centre({10, 13}), disks[0], 320.0, 400.0), 4.0 / 49.0, 1e-12);
}

TEST(PlanStatusNames, Strings) {
  EXPECT_STREQ(to_string(PlanStatus::Ok), "ok");
  EXPECT_STREQ(to_string(PlanStatus::ConstraintsRelaxed), "constraints_relaxed");
  EXPECT_STREQ(to_string(PlanStatus::Infeasible), "infeasible");
}

}  // namespace
}  // namespace swarm
