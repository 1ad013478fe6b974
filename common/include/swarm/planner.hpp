// Distributed receding-horizon path planning (Sec. 4): the 3^T planning tree (20)-(21),
// the rewards (22)-(23), the rivaling-force collision cost (24)-(25), the connectivity
// potential field (28)-(30) and the total performance index (31).
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "swarm/config.hpp"
#include "swarm/grid.hpp"

namespace swarm {

struct NeighbourState {
  int id;
  Pose pose;  ///< current state x_j(k), as received
};

/// Potential field (28) of one maintained link at a cell: zero inside r_c/2 of the disk
/// centre, rising to infinity at R_c/2. As printed (28) is zero again outside the disk,
/// which would let a path jump the barrier; we return +infinity for
/// ||mu_c - centre|| >= R_c/2 (the cell is infeasible), see DESIGN.md sec. 4.
double connectivity_potential(Vec2 cell_centre, Vec2 disk_centre, double r_c, double range_c);

/// (29): sum of (28) over the maintained links' disks.
double total_connectivity_potential(Vec2 cell_centre, std::span<const Vec2> disk_centres, double r_c, double range_c);

/// Virtual rivaling force F_i = sum_j F_{j->i} (Sec. 4.3.3). The paper does not define
/// it; ours: A_j pushes A_i away along mu_i - mu_j with magnitude gain * cell / d_ij when
/// d_ij <= rival_range and their headings are within rival_heading of the same or the
/// opposite direction.
Vec2 rivaling_force(const Grid& grid, const Pose& self, std::span<const NeighbourState> neighbours,
                    const PlannerConfig& cfg);

/// (24): cost of a waypoint entered with heading h: exp(|F_i| sin(theta/2)), theta the
/// angle between F_i and h.
double waypoint_collision_cost(Vec2 force, Heading h);

enum class PlanStatus : std::uint8_t {
  Ok = 0,                  ///< a path meets every constraint over the horizon
  ConstraintsRelaxed = 1,  ///< the first move is safe; later waypoints break a disk
  Infeasible = 2,          ///< even the first move breaks a disk or may collide
};
const char* to_string(PlanStatus s);

struct PlanResult {
  Turn first_turn = Turn::Straight;  ///< executed (acting stage, Sec. 4.2.3)
  std::vector<Pose> path;            ///< x_i(k+1|k) .. x_i(k+T|k)
  double value = 0;                  ///< J of (31)
  double j_a = 0, j_b = 0, j_c = 0, j_d = 0;
  PlanStatus status = PlanStatus::Ok;
  int candidates = 0;                ///< viable candidate paths evaluated
};

/// Enumerates the planning tree (Fig. 6) depth first and returns the path maximising (31)
/// among those with the fewest constraint violations. Candidate paths never enter a
/// non-viable state, so the UAV never leaves the region or corners itself. The first
/// move never enters a cell a neighbour can reach in one step (hard collision rule);
/// later coincidences with neighbours' straight-flight predictions cost
/// collision_penalty each in J_C. Ties go to the first candidate in the order straight,
/// left, right.
class Planner {
 public:
  Planner(const Grid& grid, const PlannerConfig& cfg, double comm_range_m);

  PlanResult plan(const Pose& self, std::span<const double> eta, std::span<const double> pheromone,
                  std::span<const NeighbourState> neighbours, std::span<const Vec2> disk_centres);

 private:
  struct Search;
  const Grid& grid_;
  PlannerConfig cfg_;
  double range_c_;
  double r_c_;
};

}  // namespace swarm
