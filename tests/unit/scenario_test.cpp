// Unit tests of mission resolution: table placements as given (Tables 1 and 2), random
// placements deterministic per seed, connected when connectivity is on, and rejection
// of non-viable table headings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>

#include "swarm/config.hpp"
#include "swarm/graph.hpp"
#include "swarm/scenario.hpp"

namespace swarm {
namespace {

std::string resolve_error(const MissionConfig& cfg) {
  try {
    resolve_mission(cfg, make_grid(cfg));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<no error>";
}

bool same_poses(const std::vector<Pose>& a, const std::vector<Pose>& b) { return a == b; }

MissionConfig random_team(std::uint64_t seed, int size, double range, ConnectivityMode mode) {
  MissionConfig cfg;
  cfg.seed = seed;
  cfg.team.size = size;
  cfg.team.placement = Placement::Random;
  cfg.comm.range_m = range;
  cfg.connectivity.mode = mode;
  cfg.validate();
  return cfg;
}

bool connected(const MissionConfig& cfg, const Grid& grid, const std::vector<Pose>& poses) {
  std::vector<Node> nodes;
  for (std::size_t i = 0; i < poses.size(); ++i) nodes.push_back({static_cast<int>(i) + 1, grid.centre(poses[i].cell)});
  return is_connected(nodes, communication_edges(nodes, cfg.comm.range_m));
}

TEST(MakeGrid, FromConfig) {
  MissionConfig cfg;
  cfg.grid = {30, 20, 25.0};
  cfg.sensor.radius_m = 25.0;  // one cell: 5-cell FoV
  const Grid g = make_grid(cfg);
  EXPECT_EQ(g.cells_x(), 30);
  EXPECT_EQ(g.cells_y(), 20);
  EXPECT_DOUBLE_EQ(g.cell_size(), 25.0);
  EXPECT_EQ(g.fov_size(), 5u);
  // v dt = 40 m over 25 m cells = 1.6 cells: round(1.6) = 2 along axes, round(1.13) = 1 diagonally.
  EXPECT_EQ(g.step_increment(0), (std::array<int, 2>{2, 0}));
  EXPECT_EQ(g.step_increment(1), (std::array<int, 2>{1, 1}));
}

TEST(ResolveMission, TablesOfScenario1) {
  const MissionConfig cfg;
  const auto r = resolve_mission(cfg, make_grid(cfg));
  // Headings 45 -> 1, 135 -> 3.
  const std::vector<Pose> want = {{{10, 1}, 1}, {{20, 1}, 3}, {{30, 1}, 1}, {{40, 1}, 3}};
  EXPECT_EQ(r.uav_start, want);
  EXPECT_EQ(r.targets, (std::vector<Cell>{{10, 10}, {10, 40}, {40, 10}}));
}

TEST(ResolveMission, HeadingsAreNormalised) {
  MissionConfig cfg;
  cfg.team.size = 2;
  cfg.team.uavs = {{10, 1, -45}, {20, 5, 360}};  // -45 -> SE (7), 360 -> E (0)
  const auto r = resolve_mission(cfg, make_grid(cfg));
  EXPECT_EQ(r.uav_start[0], (Pose{{10, 1}, 7}));
  EXPECT_EQ(r.uav_start[1], (Pose{{20, 5}, 0}));
}

TEST(ResolveMission, NonViableTableHeadingIsRejected) {
  MissionConfig cfg;
  cfg.team.size = 1;
  cfg.team.uavs = {{1, 1, 225}};  // SW out of the corner: every turn leaves the region
  ASSERT_NO_THROW(cfg.validate());  // a multiple of 45: validation alone cannot see it
  EXPECT_EQ(resolve_error(cfg),
            "team.uavs[0].heading_deg = 225: from cell (1, 1) every path leaves the region; choose a heading into the "
            "region");
  cfg.team.uavs = {{25, 1, 270}};  // south on the bottom edge
  EXPECT_EQ(resolve_error(cfg),
            "team.uavs[0].heading_deg = 270: from cell (25, 1) every path leaves the region; choose a heading into "
            "the region");
  cfg.team.uavs = {{25, 1, 225}};  // south-west on the bottom edge: right turn along the edge
  EXPECT_EQ(resolve_error(cfg), "<no error>");
}

TEST(ResolveMission, RandomPlacementIsDeterministicPerSeed) {
  const MissionConfig a = random_team(7, 4, 400.0, ConnectivityMode::Mst);
  const Grid g = make_grid(a);
  const auto r1 = resolve_mission(a, g);
  const auto r2 = resolve_mission(a, g);
  EXPECT_TRUE(same_poses(r1.uav_start, r2.uav_start));
  const auto r3 = resolve_mission(random_team(8, 4, 400.0, ConnectivityMode::Mst), g);
  EXPECT_FALSE(same_poses(r1.uav_start, r3.uav_start));
}

TEST(ResolveMission, RandomPlacementIsViableSpacedAndConnected) {
  for (ConnectivityMode mode : {ConnectivityMode::Mst, ConnectivityMode::Full}) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const MissionConfig cfg = random_team(seed, 5, 300.0, mode);
      const Grid g = make_grid(cfg);
      const auto r = resolve_mission(cfg, g);
      ASSERT_EQ(r.uav_start.size(), 5u);
      EXPECT_TRUE(connected(cfg, g, r.uav_start)) << "seed " << seed;
      for (std::size_t i = 0; i < r.uav_start.size(); ++i) {
        EXPECT_TRUE(g.viable(r.uav_start[i]));
        for (std::size_t j = i + 1; j < r.uav_start.size(); ++j) {
          const Cell a = r.uav_start[i].cell, b = r.uav_start[j].cell;
          EXPECT_GE(std::max(std::abs(a.m - b.m), std::abs(a.n - b.n)), 2) << "seed " << seed;
        }
      }
    }
  }
}

TEST(ResolveMission, TeamsOf128FitOn50x50) {
  // Whole-team draws of 128 UAVs two cells apart almost never succeed (about e^-29 each);
  // the per-UAV redraws place them, viable, apart and connected.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const MissionConfig cfg = random_team(seed, 128, 4000.0, ConnectivityMode::Mst);
    const Grid g = make_grid(cfg);
    const auto r = resolve_mission(cfg, g);
    ASSERT_EQ(r.uav_start.size(), 128u);
    EXPECT_TRUE(connected(cfg, g, r.uav_start));
    for (std::size_t i = 0; i < r.uav_start.size(); ++i) {
      EXPECT_TRUE(g.viable(r.uav_start[i]));
      for (std::size_t j = i + 1; j < r.uav_start.size(); ++j) {
        const Cell a = r.uav_start[i].cell, b = r.uav_start[j].cell;
        ASSERT_GE(std::max(std::abs(a.m - b.m), std::abs(a.n - b.n)), 2) << "seed " << seed;
      }
    }
  }
}

TEST(ResolveMission, WithoutConnectivityTheTeamMaySpreadOut) {
  // Range 100 m (2.5 cells) on a 50 x 50 grid: a connected random placement of 4 UAVs two
  // cells apart is rare, but mode none does not ask for one. Over 10 seeds at least one
  // placement is disconnected (otherwise the mode would have no effect).
  int disconnected = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const MissionConfig cfg = random_team(seed, 4, 100.0, ConnectivityMode::None);
    const Grid g = make_grid(cfg);
    disconnected += !connected(cfg, g, resolve_mission(cfg, g).uav_start);
  }
  EXPECT_GT(disconnected, 0);
}

TEST(ResolveMission, ImpossibleRandomPlacementIsAConfigError) {
  // UAVs must be two cells (80 m) apart, but connected within 10 m: impossible.
  const MissionConfig cfg = random_team(1, 2, 10.0, ConnectivityMode::Mst);
  EXPECT_EQ(resolve_error(cfg),
            "team.placement = random: no placement of 2 UAVs found in 100100 draws that is connected within "
            "comm.range_m = 10.000000 with UAVs two cells apart; use fewer UAVs, a larger range or "
            "connectivity.mode = none");
}

TEST(ResolveMission, RandomTargetsAreDistinctAndSeeded) {
  MissionConfig cfg;
  cfg.targets.placement = Placement::Random;
  cfg.targets.count = 40;
  cfg.grid = {8, 8, 40.0};  // 64 cells: many collisions among the raw draws
  cfg.team.size = 1;
  cfg.team.uavs = {{4, 4, 0}};
  const Grid g = make_grid(cfg);
  const auto r = resolve_mission(cfg, g);
  ASSERT_EQ(r.targets.size(), 40u);
  std::set<int> ids;
  for (const Cell& c : r.targets) {
    EXPECT_TRUE(g.contains(c));
    ids.insert(g.cell_id(c));
  }
  EXPECT_EQ(ids.size(), 40u);
  EXPECT_EQ(resolve_mission(cfg, g).targets, r.targets);  // same seed, same cells
  cfg.seed = 2;
  EXPECT_NE(resolve_mission(cfg, g).targets, r.targets);
}

}  // namespace
}  // namespace swarm
