// Resolution of a mission config into concrete initial states: table placements as
// given, random placements drawn from the counter-based generator (Sec. 5.3-5.7).
#pragma once

#include <vector>

#include "swarm/config.hpp"
#include "swarm/grid.hpp"

namespace swarm {

struct ResolvedMission {
  std::vector<Pose> uav_start;  ///< index i: agent id i + 1
  std::vector<Cell> targets;
};

Grid make_grid(const MissionConfig& cfg);

/// Random UAV placement keeps distinct cells at least two cells apart (no collision on
/// the first step), viable headings, and, unless connectivity is off, a connected
/// communication graph. Throws ConfigError naming the field when no such placement is
/// found, or when a table placement starts a UAV in a non-viable state (heading out of
/// a corner).
ResolvedMission resolve_mission(const MissionConfig& cfg, const Grid& grid);

}  // namespace swarm
