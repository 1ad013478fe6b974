#include "swarm/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "swarm/graph.hpp"
#include "swarm/rng.hpp"

namespace swarm {

Grid make_grid(const MissionConfig& cfg) {
  return Grid(cfg.grid.cells_x, cfg.grid.cells_y, cfg.grid.cell_size_m, cfg.uav.speed_mps, cfg.time.dt_s,
              cfg.sensor.radius_m);
}

namespace {

constexpr int kMaxAttempts = 100000;

int draw_int(std::uint64_t seed, Purpose purpose, std::uint64_t attempt, std::uint64_t item, std::uint64_t salt,
             int bound) {
  return static_cast<int>(counter_uniform(seed, purpose, attempt, item, salt) * bound);
}

std::vector<Cell> random_targets(const MissionConfig& cfg, const Grid& grid) {
  // Draw without replacement: item j retries with increasing salt until unused.
  std::set<int> used;
  std::vector<Cell> out;
  for (int j = 0; j < cfg.targets.count; ++j) {
    for (std::uint64_t salt = 0;; ++salt) {
      const int idx = draw_int(cfg.seed, Purpose::TargetPlacement, 0, j, salt, grid.cell_count());
      if (used.insert(idx).second) {
        out.push_back(grid.cell_at(idx));
        break;
      }
    }
  }
  return out;
}

bool connected(const std::vector<Pose>& poses, const Grid& grid, double range) {
  std::vector<Node> nodes;
  for (std::size_t i = 0; i < poses.size(); ++i) nodes.push_back({static_cast<int>(i) + 1, grid.centre(poses[i].cell)});
  return is_connected(nodes, communication_edges(nodes, range));
}

// Two cells apart: no two UAVs within one cell of each other (Chebyshev distance >= 2).
bool apart(const std::vector<Pose>& poses, const Pose& p) {
  return std::none_of(poses.begin(), poses.end(), [&](const Pose& o) {
    return std::max(std::abs(o.cell.m - p.cell.m), std::abs(o.cell.n - p.cell.n)) < 2;
  });
}

Pose draw_pose(const MissionConfig& cfg, const Grid& grid, std::uint64_t attempt, int i, std::uint64_t salt) {
  const int idx = draw_int(cfg.seed, Purpose::UavPlacement, attempt, i, salt, grid.cell_count());
  const Heading h = draw_int(cfg.seed, Purpose::UavHeading, attempt, i, salt, kHeadings);
  return {grid.cell_at(idx), h};
}

std::vector<Pose> random_uavs(const MissionConfig& cfg, const Grid& grid) {
  const auto usable = [&](const std::vector<Pose>& poses) {
    return cfg.connectivity.mode == ConnectivityMode::None || connected(poses, grid, cfg.comm.range_m);
  };
  // Whole-team draws: each attempt draws every UAV once and is kept if all are viable and
  // apart. Every published result with random placement comes from this scheme.
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    std::vector<Pose> poses;
    bool ok = true;
    for (int i = 0; i < cfg.team.size && ok; ++i) {
      const Pose p = draw_pose(cfg, grid, attempt, i, 0);
      ok = grid.viable(p) && apart(poses, p);
      poses.push_back(p);
    }
    if (ok && usable(poses)) return poses;
  }
  // Large teams (about N > 80 on 50x50, where all-apart whole draws have a chance near
  // e^-29) never pass the whole-team scheme: redraw each UAV on its own until it is viable
  // and apart from those before it (at most kMaxUavRedraws times), then check the graph.
  constexpr int kTeamAttempts = 100, kMaxUavRedraws = 10000;
  for (int attempt = 0; attempt < kTeamAttempts; ++attempt) {
    std::vector<Pose> poses;
    for (int i = 0; i < cfg.team.size; ++i) {
      for (int r = 0; r < kMaxUavRedraws; ++r) {
        const Pose p = draw_pose(cfg, grid, static_cast<std::uint64_t>(kMaxAttempts) + attempt, i, r);
        if (grid.viable(p) && apart(poses, p)) {
          poses.push_back(p);
          break;
        }
      }
      if (static_cast<int>(poses.size()) != i + 1) break;
    }
    if (static_cast<int>(poses.size()) == cfg.team.size && usable(poses)) return poses;
  }
  throw ConfigError("team.placement = random: no placement of " + std::to_string(cfg.team.size) +
                    " UAVs found in " + std::to_string(kMaxAttempts + kTeamAttempts) +
                    " draws that is connected within comm.range_m = " + std::to_string(cfg.comm.range_m) +
                    " with UAVs two cells apart; use fewer UAVs, a larger range or connectivity.mode = none");
}

}  // namespace

ResolvedMission resolve_mission(const MissionConfig& cfg, const Grid& grid) {
  ResolvedMission r;
  if (cfg.team.placement == Placement::Table) {
    for (std::size_t i = 0; i < cfg.team.uavs.size(); ++i) {
      const auto& u = cfg.team.uavs[i];
      const Pose p{{u.m, u.n}, ((u.heading_deg / 45) % kHeadings + kHeadings) % kHeadings};
      if (!grid.viable(p))
        throw ConfigError("team.uavs[" + std::to_string(i) + "].heading_deg = " + std::to_string(u.heading_deg) +
                          ": from cell (" + std::to_string(u.m) + ", " + std::to_string(u.n) +
                          ") every path leaves the region; choose a heading into the region");
      r.uav_start.push_back(p);
    }
  } else {
    r.uav_start = random_uavs(cfg, grid);
  }
  if (cfg.targets.placement == Placement::Table) {
    for (const auto& t : cfg.targets.cells) r.targets.push_back({t.m, t.n});
  } else {
    r.targets = random_targets(cfg, grid);
  }
  return r;
}

}  // namespace swarm
