// The UAV's onboard algorithm, free of transport: sense -> share -> act per step
// (DESIGN.md sec. 3). The DDS shell (agent_main.cpp) and the embedded engine both drive
// this class with the same message structs.
#pragma once

#include <cstdint>
#include <vector>

#include "swarm/config.hpp"
#include "swarm/encoding.hpp"
#include "swarm/grid.hpp"
#include "swarm/maps.hpp"
#include "swarm/messages.hpp"
#include "swarm/planner.hpp"
#include "swarm/protocol.hpp"

namespace swarm {

class Agent {
 public:
  /// Starts with the prior map; the pose comes with the first SensorReading.
  Agent(const MissionConfig& cfg, int id);

  int id() const { return id_; }
  const MissionConfig& config() const { return cfg_; }

  /// Phase 1-2: Bayesian update (9) of the own observations into H (12); returns the
  /// Share to send. Throws std::invalid_argument on a reading for another agent or with
  /// a cell outside the map (misuse: the world validates what it sends).
  Share sense(const SensorReading& reading);

  /// Phase 3-4: fusion (13) of the received H_j, uncertainty map (15), revisit switch and
  /// pheromone map (18)-(19), connectivity links, planning (20)-(31). Malformed shares
  /// (own id, wrong size, non-finite values, duplicates) are skipped and counted.
  AgentOutput act(const Inbox& inbox);

  const std::vector<double>& q() const { return q_; }
  const std::vector<double>& eta() const { return eta_; }
  const std::vector<double>& pheromone() const { return pheromone_; }
  const std::vector<std::uint8_t>& release() const { return release_; }
  const Pose& pose() const { return pose_; }
  const std::vector<int>& maintained_links() const { return links_; }
  std::uint64_t rejected_shares() const { return rejected_total_; }

 private:
  void mark_seen(const Cell& at, double t);
  Share make_share();
  // The steps of act, in call order (documented in agent.cpp).
  std::vector<const Share*> accept_shares(const Inbox& inbox, std::uint32_t& rejected);
  std::vector<std::span<const float>> reconstruct(const std::vector<const Share*>& shares);
  void fuse(const std::vector<const Share*>& shares, const std::vector<std::span<const float>>& maps);
  AgentStats update_revisit_and_pheromone(const std::vector<const Share*>& shares, double t);
  std::vector<Vec2> choose_links(const std::vector<const Share*>& shares);
  PlanResult plan_path(const std::vector<const Share*>& shares, const std::vector<Vec2>& disks);
  AgentOutput make_output(const PlanResult& plan, const AgentStats& stats) const;

  MissionConfig cfg_;
  int id_;
  Grid grid_;
  PheromoneField pheromone_field_;
  Planner planner_;
  MissionShape shape_;
  ConfirmationThresholds thresholds_;  // p_max, p_min on Q, shared with the world
  Pose pose_;
  std::uint32_t step_ = 0;
  bool sensed_ = false;
  std::vector<double> q_;          // fused Q_{i,c,k} (8)
  std::vector<double> h_work_;     // H before rounding to float
  std::vector<float> h_;           // H_{i,c,k} (12) as shared
  std::vector<Observation> own_obs_;  // this step's observations behind h_
  std::vector<double> eta_;        // uncertainty map (16)
  // Q of the last (15) evaluation per cell: most cells keep their Q bit for bit from
  // one step to the next, and exp() was a third of the engine's time.
  std::vector<double> q_cached_;
  std::vector<double> pheromone_;  // DPM (17)
  std::vector<std::uint8_t> release_;  // k_i(c, k)
  std::vector<double> last_seen_;  // tau_c; negative: never seen
  std::vector<int> links_;
  std::uint64_t rejected_total_ = 0;
  ShareEncoder encoder_;               // H -> this agent's shares (comm.encoding)
  std::vector<NeighbourCopy> copies_;  // per team id - 1: what this agent last reconstructed
};

}  // namespace swarm
