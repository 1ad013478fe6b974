#include "agent.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarm/graph.hpp"
#include "swarm/protocol.hpp"
#include "swarm/scenario.hpp"

namespace swarm {

Agent::Agent(const MissionConfig& cfg, int id)
    : cfg_(cfg),
      id_(id),
      grid_(make_grid(cfg)),
      pheromone_field_(grid_),
      planner_(grid_, cfg.planner, cfg.comm.range_m),
      shape_(shape_of(cfg)),
      thresholds_(cfg.maps.p_max, cfg.maps.p_min),
      encoder_(cfg.comm.encoding, static_cast<std::size_t>(grid_.cell_count()), log_odds(cfg.maps.prior_p)) {
  if (id < 1 || id > cfg.team.size) throw std::invalid_argument("Agent: id out of range [1, team.size]");
  const std::size_t cells = static_cast<std::size_t>(grid_.cell_count());
  q_.assign(cells, log_odds(cfg.maps.prior_p));
  h_.assign(cells, static_cast<float>(q_.front()));
  eta_.assign(cells, uncertainty(q_.front(), cfg.maps.k_eta));
  q_cached_ = q_;
  pheromone_.assign(cells, 0.0);
  release_.assign(cells, 0);
  last_seen_.assign(cells, -1.0);
  copies_.assign(static_cast<std::size_t>(cfg.team.size), NeighbourCopy(cfg.comm.encoding, cells, q_.front()));
}

void Agent::mark_seen(const Cell& at, double t) {
  grid_.for_each_fov_cell(at, [&](int idx) { last_seen_[idx] = t; });
}

Share Agent::sense(const SensorReading& reading) {
  if (static_cast<int>(reading.agent) != id_) throw std::invalid_argument("Agent::sense: reading for another agent");
  if (check_message(reading, shape_) != RejectReason::Ok)
    throw std::invalid_argument("Agent::sense: malformed reading (the world validates what it sends)");
  step_ = reading.step;
  pose_ = reading.pose;
  sensed_ = true;
  h_work_.assign(q_.begin(), q_.end());  // reuses its buffer: no allocation per step
  apply_observations(h_work_, reading.observations, cfg_.sensor.p_detect, cfg_.sensor.p_false, cfg_.maps.q_max);  // (12)
  for (std::size_t c = 0; c < h_work_.size(); ++c) h_[c] = static_cast<float>(h_work_[c]);
  mark_seen(pose_.cell, step_ * cfg_.time.dt_s);
  own_obs_ = reading.observations;
  return make_share();
}

/// The Share of this step: H (12) in the mission's encoding (comm.encoding), the pose,
/// the links kept at the last act. Only evidence fusion needs the observations; the
/// literal modes keep shares small.
Share Agent::make_share() {
  Share share;
  share.step = step_;
  share.src = static_cast<std::uint32_t>(id_);
  share.pose = pose_;
  encoder_.encode(h_, share);
  share.links.assign(links_.begin(), links_.end());
  if (cfg_.maps.fusion == FusionMode::Evidence) share.observations = own_obs_;
  return share;
}

AgentOutput Agent::act(const Inbox& inbox) {
  if (!sensed_) throw std::invalid_argument("Agent::act before sense");
  const double t = step_ * cfg_.time.dt_s;
  std::uint32_t rejected = 0;
  const std::vector<const Share*> shares = accept_shares(inbox, rejected);
  fuse(shares, reconstruct(shares));
  AgentStats stats = update_revisit_and_pheromone(shares, t);
  const std::vector<Vec2> disks = choose_links(shares);
  const PlanResult plan = plan_path(shares, disks);
  stats.plan_status = plan.status;
  stats.plan_value = plan.value;
  stats.neighbours = static_cast<std::uint32_t>(shares.size());
  stats.rejected = rejected;
  return make_output(plan, stats);
}

/// The shares of the inbox this agent uses: well-formed (the protocol's content check),
/// from another UAV, each neighbour once (the first share wins), in id order so that
/// the sums of (13) are reproducible. The others are counted in `rejected`.
std::vector<const Share*> Agent::accept_shares(const Inbox& inbox, std::uint32_t& rejected) {
  std::vector<const Share*> shares;
  for (const auto& s : inbox.shares) {
    const bool ok = check_message(s, shape_) == RejectReason::Ok && static_cast<int>(s.src) != id_ &&
                    std::none_of(shares.begin(), shares.end(), [&](const Share* o) { return o->src == s.src; });
    if (ok) shares.push_back(&s);
    else ++rejected;
  }
  rejected_total_ += rejected;
  std::sort(shares.begin(), shares.end(), [](const Share* a, const Share* b) { return a->src < b->src; });
  return shares;
}

/// Each accepted share into this agent's copy of its sender's H (swarm/encoding.hpp):
/// the map to fuse, or an empty span for none (observations only; a delta copy that is
/// stale after a missed share, until the sender's next keyframe).
std::vector<std::span<const float>> Agent::reconstruct(const std::vector<const Share*>& shares) {
  std::vector<std::span<const float>> maps;
  maps.reserve(shares.size());
  for (const Share* s : shares) maps.push_back(copies_[s->src - 1].update(*s));
  return maps;
}

/// Q_{i,c,k} from the own H and the neighbours' H_j: fusion (13), the evidence-preserving
/// variant (each observation counted once), or no fusion (the uncooperative update of
/// Scenario 7: Q = H). `maps` holds per share the neighbour's reconstructed H, empty when
/// there is none to fuse: (13) then averages over the maps there are, and evidence fusion
/// adds that neighbour's observations in full (docs/CONFIG.md "Share encodings").
void Agent::fuse(const std::vector<const Share*>& shares, const std::vector<std::span<const float>>& maps) {
  std::vector<std::span<const float>> hs;
  std::vector<std::span<const Observation>> mapped_obs, unmapped_obs;
  for (std::size_t i = 0; i < shares.size(); ++i) {
    if (maps[i].empty()) {
      unmapped_obs.emplace_back(shares[i]->observations);
    } else {
      hs.push_back(maps[i]);
      mapped_obs.emplace_back(shares[i]->observations);
    }
  }
  switch (cfg_.maps.fusion) {
    case FusionMode::Consensus: fuse_consensus(h_, hs, cfg_.team.size, cfg_.maps.q_max, q_); break;
    case FusionMode::Evidence:
      fuse_evidence(h_, own_obs_, hs, mapped_obs, cfg_.team.size, cfg_.sensor.p_detect, cfg_.sensor.p_false,
                    cfg_.maps.q_max, q_, unmapped_obs);
      break;
    case FusionMode::None:
      for (std::size_t c = 0; c < q_.size(); ++c) q_[c] = h_[c];
      break;
  }
}

/// After fusion, at time t: the neighbours' FoVs count as revisits of those cells (their
/// poses are in the shares); the revisit counts of (32) from the previous step's switches
/// (cells that needed a revisit and are in the FoV now), returned in the stats; then the
/// uncertainty map (15), the release switch k_i(c, k) (Cases 1 and 2) and the pheromone
/// map (18)-(19). (15) is recomputed only where Q changed: same Q, same eta and p, exact.
AgentStats Agent::update_revisit_and_pheromone(const std::vector<const Share*>& shares, double t) {
  for (const Share* s : shares) mark_seen(s->pose.cell, t);

  AgentStats stats;
  for (auto r : release_) stats.revisit_needed += r;
  grid_.for_each_fov_cell(pose_.cell, [&](int idx) { stats.revisit_now += release_[idx]; });

  const auto& mc = cfg_.maps;
  const auto& pc = cfg_.pheromone;
  for (std::size_t c = 0; c < q_.size(); ++c) {
    if (q_[c] != q_cached_[c]) {
      q_cached_[c] = q_[c];
      eta_[c] = uncertainty(q_[c], mc.k_eta);
    }
    if (!pc.revisit) continue;
    const double q = q_[c];
    release_[c] = revisit_case1(q, thresholds_) ||
                  revisit_case2(last_seen_[c] >= 0, t, last_seen_[c], pc.t0_s, q, thresholds_, pc.case2_scope);
  }
  if (pc.revisit) pheromone_field_.step(pheromone_, release_, pc.g_s, pc.e_s, pc.d_s);  // (18)-(19)
  return stats;
}

/// Connectivity maintenance (Sec. 4.3.4): the links to keep (links_: the local MST, all
/// neighbours, or none) and, per kept link, the centre of its disk (26), midway between
/// the two UAVs, for the potential (28)-(29) and the constraints of the planner.
std::vector<Vec2> Agent::choose_links(const std::vector<const Share*>& shares) {
  const Node self{id_, grid_.centre(pose_.cell)};
  std::vector<Node> nbr_nodes;
  for (const Share* s : shares) nbr_nodes.push_back({static_cast<int>(s->src), grid_.centre(s->pose.cell)});
  links_.clear();
  switch (cfg_.connectivity.mode) {
    case ConnectivityMode::Mst: links_ = local_mst_links(self, nbr_nodes, cfg_.comm.range_m); break;
    case ConnectivityMode::Full:
      for (const auto& n : nbr_nodes) links_.push_back(n.id);
      break;
    case ConnectivityMode::None: break;
  }
  std::vector<Vec2> disks;
  for (int link : links_) {
    const auto it = std::find_if(nbr_nodes.begin(), nbr_nodes.end(), [&](const Node& n) { return n.id == link; });
    disks.push_back({0.5 * (self.pos.x + it->pos.x), 0.5 * (self.pos.y + it->pos.y)});
  }
  return disks;
}

/// Planning (20)-(31) over the uncertainty and pheromone maps, with the neighbours'
/// states of the shares and the link disks.
PlanResult Agent::plan_path(const std::vector<const Share*>& shares, const std::vector<Vec2>& disks) {
  std::vector<NeighbourState> nbr_states;
  for (const Share* s : shares) nbr_states.push_back({static_cast<int>(s->src), s->pose});
  return planner_.plan(pose_, eta_, pheromone_, nbr_states, disks);
}

/// The act sample: the command (first turn of the plan, the plan, the stats) and the
/// fused map Q as telemetry for the world's metrics.
AgentOutput Agent::make_output(const PlanResult& plan, const AgentStats& stats) const {
  AgentOutput out;
  out.command.step = step_;
  out.command.agent = static_cast<std::uint32_t>(id_);
  out.command.turn = plan.first_turn;
  out.command.planned = plan.path;
  out.command.stats = stats;
  out.telemetry.step = step_;
  out.telemetry.agent = static_cast<std::uint32_t>(id_);
  out.telemetry.q.assign(q_.begin(), q_.end());
  // Instrumentation for the recording only (docs/RECORDING.md): the world has no other way
  // to see these maps in a distributed run; empty otherwise, so the wire stays as it was.
  const RecordingConfig& r = cfg_.recording;
  if (r.records(step_) && r.has(MapLayer::Pheromone)) out.telemetry.pheromone.assign(pheromone_.begin(), pheromone_.end());
  if (r.records(step_) && r.has(MapLayer::Revisit)) out.telemetry.revisit.assign(release_.begin(), release_.end());
  return out;
}

}  // namespace swarm
