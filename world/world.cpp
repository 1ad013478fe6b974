#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "swarm/graph.hpp"
#include "swarm/maps.hpp"
#include "swarm/metrics.hpp"
#include "swarm/radio.hpp"
#include "swarm/rng.hpp"

namespace swarm {

const char* to_string(EventType e) {
  switch (e) {
    case EventType::FirstDetection: return "first_detection";
    case EventType::Confirmation: return "confirmation";
    case EventType::FalseConfirmation: return "false_confirmation";
    case EventType::Collision: return "collision";
    case EventType::Lost: return "lost";
    case EventType::Rejoin: return "rejoin";
    case EventType::MissionEnd: return "mission_end";
  }
  return "?";
}

const char* to_string(MissionStatus s) {
  switch (s) {
    case MissionStatus::Running: return "running";
    case MissionStatus::Complete: return "complete";
    case MissionStatus::StepLimit: return "step_limit";
    case MissionStatus::Aborted: return "aborted";
  }
  return "?";
}

World::World(const MissionConfig& cfg)
    : cfg_(cfg), grid_(make_grid(cfg)), thresholds_(cfg.maps.p_max, cfg.maps.p_min) {
  cfg_.validate();
  shape_ = shape_of(cfg_);
  resolved_ = resolve_mission(cfg_, grid_);
  const int n = cfg_.team.size;
  poses_ = resolved_.uav_start;
  lost_.assign(n, 0);
  missed_.assign(n, 0);
  pending_rejoin_.assign(n, 0);
  last_links_.assign(n, {});
  target_at_.assign(grid_.cell_count(), -1);  // at most one target per cell (validate)
  for (std::size_t t = 0; t < resolved_.targets.size(); ++t) target_at_[grid_.index(resolved_.targets[t])] = static_cast<int>(t);
  covered_.assign(grid_.cell_count(), 0);
  detected_at_.assign(resolved_.targets.size(), -1);
  confirmed_at_.assign(resolved_.targets.size(), -1);
  false_confirmed_.assign(grid_.cell_count(), 0);
  last_hit_step_.assign(grid_.cell_count(), -1);
  last_hit_agents_.assign(grid_.cell_count(), {});
  delivered_.assign(n, {});
}

std::vector<int> World::active_agents() const {
  std::vector<int> ids;
  for (int i = 1; i <= cfg_.team.size; ++i)
    if (!lost_[i - 1]) ids.push_back(i);
  return ids;
}

void World::reject(MessageKind kind, RejectReason reason, int agent) {
  ++rejection_counts_[rejection_key(kind, reason)];
  new_rejections_.push_back({kind, reason, agent});
}

std::vector<Rejection> World::take_new_rejections() { return std::exchange(new_rejections_, {}); }

std::vector<SensorReading> World::sense() {
  if (done()) throw std::logic_error("World::sense after the mission ended");
  std::vector<SensorReading> out;
  hits_.push_back({step_, {}});
  // Kept while a share of that step may still be delivered: delay_steps, and the oldest
  // share in a transmit queue.
  const std::uint32_t needed = std::min(step_, oldest_queued_);
  while (hits_.size() > 1 && hits_.front().first + static_cast<std::uint32_t>(cfg_.comm.delay_steps) < needed)
    hits_.pop_front();
  for (auto& d : delivered_) d.clear();
  for (int id : active_agents()) {
    SensorReading r;
    r.step = step_;
    r.agent = static_cast<std::uint32_t>(id);
    r.pose = poses_[id - 1];
    grid_.for_each_fov_cell(r.pose.cell, [&](int idx) {
      const int t = target_at_[idx];
      const double u = counter_uniform(cfg_.seed, Purpose::Sensor, step_, id, idx);
      const bool z = u < (t >= 0 ? cfg_.sensor.p_detect : cfg_.sensor.p_false);
      r.observations.push_back({static_cast<std::uint32_t>(idx), z});
      covered_[idx] = 1;
      if (z) {
        hits_.back().second.push_back({static_cast<std::uint32_t>(idx), id});
        if (last_hit_step_[idx] != step_) last_hit_agents_[idx].reset();
        last_hit_step_[idx] = step_;
        last_hit_agents_[idx].set(id - 1);
      }
      if (t >= 0 && z && detected_at_[t] < 0) {
        detected_at_[t] = step_;
        pending_events_.push_back({step_, EventType::FirstDetection, id, t + 1, resolved_.targets[t], ""});
      }
    });
    out.push_back(std::move(r));
  }
  return out;
}

/// The scheduled events of comm.events active at this step (start_s <= t < end_s): the
/// partitions' groups, the cut links, and per UAV the probability that a jamming region
/// it is in lets a share through (the product over the regions holding it).
void World::step_events() {
  const int n = cfg_.team.size;
  const double t = step_ * cfg_.time.dt_s;
  partition_groups_.clear();
  cut_.assign(static_cast<std::size_t>(n) * n, 0);
  jam_pass_.assign(n, 1.0);
  for (const auto& e : cfg_.comm.events) {
    if (!(t >= e.start_s && t < e.end_s)) continue;
    switch (e.type) {
      case CommEventKind::Partition: {
        std::vector<int> group(n, -1);  // the UAVs no group names form one more group
        for (std::size_t g = 0; g < e.groups.size(); ++g)
          for (int id : e.groups[g]) group[id - 1] = static_cast<int>(g);
        partition_groups_.push_back(std::move(group));
        break;
      }
      case CommEventKind::Cut:
        for (const auto& l : e.links) {
          cut_[(l[0] - 1) * n + l[1] - 1] = 1;
          if (e.both_directions) cut_[(l[1] - 1) * n + l[0] - 1] = 1;
        }
        break;
      case CommEventKind::Jam:
        for (int id = 1; id <= n; ++id) {
          const Vec2 p = grid_.centre(poses_[id - 1].cell);
          const bool inside = e.shape == JamShape::Disk
                                  ? std::hypot(p.x - e.x_m, p.y - e.y_m) <= e.radius_m
                                  : p.x >= e.x_min_m && p.x <= e.x_max_m && p.y >= e.y_min_m && p.y <= e.y_max_m;
          if (inside) jam_pass_[id - 1] *= 1 - e.loss_prob;
        }
        break;
    }
  }
}

/// The Gilbert-Elliott state of every directed link, advanced once per step (whether or
/// not the link carries anything, so the state is a function of seed and step alone): at
/// step 0 drawn from the steady state p / (p + r), then good -> bad with p, bad -> good
/// with r.
void World::advance_bursts() {
  const LinkConfig& l = cfg_.comm.link;
  const int n = cfg_.team.size;
  while (bursts_at_ < static_cast<std::int64_t>(step_)) {
    const auto k = static_cast<std::uint64_t>(++bursts_at_);
    for (int src = 1; src <= n; ++src)
      for (int dst = 1; dst <= n; ++dst) {
        if (src == dst) continue;
        LinkState& st = link_state_[(src - 1) * n + dst - 1];
        const double u = counter_uniform(cfg_.seed, Purpose::LinkBurstState, k, src, dst);
        st.bad = k == 0 ? u < ge_bad_fraction(l.ge_p, l.ge_r) : st.bad ? !(u < l.ge_r) : u < l.ge_p;
      }
  }
}

/// What happens to share s on the directed link src -> dst when it is transmitted at this
/// step (its age = step - s.step selects the draws, rng.hpp): the first cause that
/// applies, in the order of LinkStat, or Delivered. `snr` is the link's SNR of the step
/// (log_distance).
World::Fate World::decide(const Share& s, int src, int dst, double snr) const {
  const int n = cfg_.team.size;
  const CommConfig& c = cfg_.comm;
  const LinkConfig& l = c.link;
  const std::uint64_t cell = static_cast<std::uint64_t>(dst) + 65 * (step_ - s.step);
  const auto u = [&](Purpose p) { return counter_uniform(cfg_.seed, p, step_, src, cell); };
  if (cut_[(src - 1) * n + dst - 1]) return Fate::Cut;
  for (const auto& group : partition_groups_)
    if (group[src - 1] != group[dst - 1]) return Fate::Partition;
  if (l.model == LinkModel::Disk) {
    const Vec2 ps = grid_.centre(poses_[src - 1].cell), pd = grid_.centre(poses_[dst - 1].cell);
    if (std::hypot(ps.x - pd.x, ps.y - pd.y) > c.range_m) return Fate::Range;
  } else {
    const double ber = bit_error_rate(l.modulation, std::pow(10.0, snr / 10));
    if (u(Purpose::LinkFragment) < share_error_rate(ber, wire_bytes(s), l.mtu_bytes, l.header_bytes))
      return Fate::Fragment;
  }
  const double jam = jam_pass_[src - 1] * jam_pass_[dst - 1];
  if (jam < 1 && !(u(Purpose::LinkJam) < jam)) return Fate::Jamming;
  if (l.ge_p > 0) {
    const double pass = link_state_[(src - 1) * n + dst - 1].bad ? l.ge_h : l.ge_k;
    if (!(u(Purpose::LinkBurstLoss) < pass)) return Fate::Burst;
  }
  if (c.loss_prob > 0 && u(Purpose::LinkLoss) < c.loss_prob) return Fate::Random;
  for (const auto& p : l.pairs)
    if (p.src == src && p.dst == dst && p.loss_prob > 0 && u(Purpose::LinkPairLoss) < p.loss_prob) return Fate::Random;
  return Fate::Delivered;
}

Relay World::relay_plan(const std::vector<Share>& shares) {
  const int n = cfg_.team.size;
  const CommConfig& c = cfg_.comm;
  const LinkConfig& l = c.link;
  std::vector<std::shared_ptr<const Share>> valid(n);
  for (const auto& s : shares) {
    const int id = static_cast<int>(s.src);
    if (const auto why = check_message(s, shape_); why != RejectReason::Ok) { reject(MessageKind::Share, why, id); continue; }
    if (lost_[id - 1]) { reject(MessageKind::Share, RejectReason::Lost, id); continue; }
    if (s.step != step_) { reject(MessageKind::Share, RejectReason::WrongStep, id); continue; }
    if (valid[id - 1]) { reject(MessageKind::Share, RejectReason::Duplicate, id); continue; }
    if (!(s.pose == poses_[id - 1])) { reject(MessageKind::Share, RejectReason::BadPose, id); continue; }
    valid[id - 1] = std::make_shared<const Share>(s);
    last_links_[id - 1] = s.links;
  }
  if (link_state_.empty()) link_state_.resize(static_cast<std::size_t>(n) * n);
  step_events();
  if (l.ge_p > 0) advance_bursts();

  // One LinkStat per directed link between active UAVs, in (src, dst) order.
  const std::vector<int> active = active_agents();
  link_stats_.clear();
  std::vector<int> stat_at(static_cast<std::size_t>(n) * n, -1);  // (src-1)*n + dst-1
  const bool log_distance = l.model == LinkModel::LogDistance;
  for (int src : active)
    for (int dst : active)
      if (src != dst) {
        stat_at[(src - 1) * n + dst - 1] = static_cast<int>(link_stats_.size());
        LinkStat ls{.src = src, .dst = dst};
        ls.snr_db = std::numeric_limits<double>::quiet_NaN();
        if (log_distance) {
          // The SNR of the step: path loss from the world's poses, the pair's extra loss,
          // and the shadowing draw of (step, src, dst).
          const Vec2 ps = grid_.centre(poses_[src - 1].cell), pd = grid_.centre(poses_[dst - 1].cell);
          double loss = path_loss_db(std::hypot(ps.x - pd.x, ps.y - pd.y), l.path_loss_d0_db, l.d0_m, l.exponent);
          for (const auto& p : l.pairs)
            if (p.src == src && p.dst == dst) loss += p.extra_path_loss_db;
          const double x = l.shadowing_sigma_db > 0
                               ? l.shadowing_sigma_db *
                                     standard_normal(counter_uniform(cfg_.seed, Purpose::LinkShadowing, step_, src, dst),
                                                     counter_uniform(cfg_.seed, Purpose::LinkShadowing, step_, src,
                                                                     dst + 65 * 65))
                               : 0.0;
          ls.snr_db = snr_db(l.tx_power_dbm, loss, x, l.noise_floor_dbm, l.processing_gain_db);
        }
        link_stats_.push_back(ls);
      }
  const auto stat = [&](int src, int dst) -> LinkStat* {
    const int i = stat_at[(src - 1) * n + dst - 1];
    return i < 0 ? nullptr : &link_stats_[i];
  };
  const auto count_loss = [&](LinkStat& ls, Fate f) {
    ++dropped_this_step_;
    switch (f) {
      case Fate::Range: ++ls.lost_range; break;
      case Fate::Fragment: ++ls.lost_fragment; break;
      case Fate::Burst: ++ls.lost_burst; break;
      case Fate::Random: ++ls.lost_random; break;
      case Fate::Partition: ++ls.lost_partition; break;
      case Fate::Cut: ++ls.lost_cut; break;
      case Fate::Jamming: ++ls.lost_jamming; break;
      case Fate::Delivered: break;
    }
  };

  // A link whose end is not active does not transmit: its queue is dropped (counted in
  // messages_dropped; it has no LinkStat row).
  const bool capped = l.bitrate_bps > 0;
  if (capped)
    for (int src = 1; src <= n; ++src)
      for (int dst = 1; dst <= n; ++dst)
        if (src != dst && (lost_[src - 1] || lost_[dst - 1])) {
          LinkState& st = link_state_[(src - 1) * n + dst - 1];
          dropped_this_step_ += st.queue.size();
          st.queue.clear();
          st.queue_bytes = 0;
        }
  const double budget = capped ? bytes_per_step(l.bitrate_bps, cfg_.time.dt_s) : 0;
  // Per active agent (id order) the shares it receives this step, as pointers: a share
  // reaching several agents is one object, so the relay carries it once.
  std::vector<Received> now;
  for (int dst : active) {
    Received box{dst, {}};
    for (int src = 1; src <= n; ++src) {
      if (src == dst) continue;
      LinkStat* ls = stat(src, dst);
      if (valid[src - 1]) {
        ++sent_this_step_;
        const std::uint64_t wire = wire_bytes(*valid[src - 1]);
        ++ls->attempted;
        ls->bytes_sent += wire;
        if (!capped) {
          const Fate f = decide(*valid[src - 1], src, dst, ls->snr_db);
          if (f == Fate::Delivered) box.shares.push_back(valid[src - 1]);
          else count_loss(*ls, f);
          continue;
        }
        // Bitrate cap: the share joins the link's transmit queue, or is tail-dropped.
        LinkState& st = link_state_[(src - 1) * n + dst - 1];
        if ((l.queue_limit_shares > 0 && st.queue.size() >= static_cast<std::size_t>(l.queue_limit_shares)) ||
            (l.queue_limit_bytes > 0 && st.queue_bytes + wire > static_cast<std::uint64_t>(l.queue_limit_bytes))) {
          ++dropped_this_step_;
          ++ls->lost_queue;
        } else {
          st.queue.push_back({valid[src - 1], wire, static_cast<double>(air_bytes(wire, l.mtu_bytes, l.header_bytes))});
          st.queue_bytes += wire;
        }
      }
      if (!capped || !ls) continue;
      // Transmit for one step: the head of the queue takes the budget until it is spent;
      // a share whose last byte leaves now is decided now. Of those that get through, the
      // newest is delivered (an inbox holds one share per src), the older are superseded.
      LinkState& st = link_state_[(src - 1) * n + dst - 1];
      double left = budget;
      std::shared_ptr<const Share> newest;
      while (!st.queue.empty() && left > 0) {
        Queued& q = st.queue.front();
        const double used = std::min(left, q.air_left);
        q.air_left -= used;
        left -= used;
        if (q.air_left > 0) break;
        const Fate f = decide(*q.share, src, dst, ls->snr_db);
        if (f == Fate::Delivered) {
          if (newest) {
            ++dropped_this_step_;
            ++ls->lost_superseded;
          }
          newest = q.share;
        } else {
          count_loss(*ls, f);
        }
        st.queue_bytes -= q.wire;
        st.queue.pop_front();
      }
      if (newest) box.shares.push_back(std::move(newest));
      ls->queue_shares = static_cast<std::uint32_t>(st.queue.size());
      ls->queue_bytes = st.queue_bytes;
    }
    now.push_back(std::move(box));
  }
  oldest_queued_ = UINT32_MAX;
  if (capped)
    for (const auto& st : link_state_)
      if (!st.queue.empty()) oldest_queued_ = std::min(oldest_queued_, st.queue.front().share->step);
  // What each agent receives this step, for the confirmation credit and the delay.
  const auto note_delivered = [&](const std::vector<Received>& boxes) {
    for (const auto& b : boxes)
      for (const auto& p : b.shares) {
        const Share& sh = *p;
        delivered_[b.dst - 1].push_back({static_cast<int>(sh.src), sh.step});
        if (LinkStat* ls = stat(static_cast<int>(sh.src), b.dst)) {
          ++ls->delivered;
          ls->bytes_delivered += wire_bytes(sh);
          const std::uint32_t delay = step_ - sh.step;
          ls->delay_sum_steps += delay;
          ls->delay_max_steps = std::max(ls->delay_max_steps, delay);
        }
      }
  };
  if (c.delay_steps == 0) {
    note_delivered(now);
    return plan_of(step_, now);
  }

  // Delay: what was sent at step k arrives at step k + d, addressed to whoever is
  // active then; until then inboxes are empty.
  delayed_.push_back(std::move(now));
  std::vector<Received> out;
  for (int dst : active) {
    Received box{dst, {}};
    if (static_cast<int>(delayed_.size()) > c.delay_steps)
      for (auto& old : delayed_.front())
        if (old.dst == dst) box.shares = std::move(old.shares);
    out.push_back(std::move(box));
  }
  if (static_cast<int>(delayed_.size()) > c.delay_steps) delayed_.pop_front();
  note_delivered(out);
  return plan_of(step_, out);
}

/// The relay of a step from what each agent receives: every distinct share once, in
/// (src, step) order, and per agent the indices of its shares in that list, ascending --
/// so assemble_inbox gives back each agent's shares in src order, as they were.
Relay World::plan_of(std::uint32_t step, const std::vector<Received>& boxes) {
  std::vector<const Share*> distinct;
  for (const auto& b : boxes)
    for (const auto& p : b.shares) distinct.push_back(p.get());
  const auto order = [](const Share* a, const Share* b) { return std::tie(a->src, a->step) < std::tie(b->src, b->step); };
  std::sort(distinct.begin(), distinct.end(), order);
  // A share is one (src, step): valid[] holds one per src and step, the queues and the
  // delay keep pointers to it.
  const auto same = [](const Share* a, const Share* b) { return a->src == b->src && a->step == b->step; };
  distinct.erase(std::unique(distinct.begin(), distinct.end(), same), distinct.end());
  Relay relay;
  relay.step = step;
  relay.shares.reserve(distinct.size());
  for (const Share* s : distinct) relay.shares.push_back(*s);
  relay.deliveries.reserve(boxes.size());
  for (const auto& b : boxes) {
    Delivery d;
    d.dst = static_cast<std::uint32_t>(b.dst);
    d.shares.reserve(b.shares.size());
    for (const auto& p : b.shares)
      d.shares.push_back(
          static_cast<std::uint32_t>(std::lower_bound(distinct.begin(), distinct.end(), p.get(), order) - distinct.begin()));
    relay.deliveries.push_back(std::move(d));
  }
  return relay;
}

Pose World::autopilot(const Pose& p) const {
  for (Turn t : {Turn::Straight, Turn::Left, Turn::Right}) {
    const Pose q = grid_.advance(p, t);
    if (grid_.viable(q)) return q;
  }
  return p;  // unreachable from a viable state
}

void World::rejoin(int id) {
  if (id < 1 || id > cfg_.team.size) throw std::invalid_argument("World::rejoin: unknown id");
  if (lost_[id - 1]) pending_rejoin_[id - 1] = 1;
}

void World::abort(const std::string& why) {
  status_ = MissionStatus::Aborted;
  abort_reason_ = why;
}

StepRecord World::finish_step(const std::vector<AgentOutput>& outputs) {
  if (done()) throw std::logic_error("World::finish_step after the mission ended");
  StepRecord rec;
  rec.events = std::exchange(pending_events_, {});  // first detections of sense()
  rec.link_stats = std::exchange(link_stats_, {});  // of relay()
  const Admitted in = accept_outputs(outputs);
  map_metrics(in, rec);
  const CommGraph g = communication_graph(rec);
  metrics_row(in, g, rec);
  record_frame(in, rec);
  kinematics(in, rec);
  apply_rejoins(rec);
  end_of_mission(rec);
  ++step_;
  return rec;
}

/// Admission of the act outputs of step k: one per active agent, well-formed (protocol
/// content check) and for this step. Anything else is rejected and counted; the agent
/// then flies autopilot as if it had sent nothing.
World::Admitted World::accept_outputs(const std::vector<AgentOutput>& outputs) {
  const int n = cfg_.team.size;
  Admitted in{std::vector<const Command*>(n, nullptr), std::vector<const MapTelemetry*>(n, nullptr)};
  for (const auto& a : outputs) {
    const Command& c = a.command;
    const int id = static_cast<int>(c.agent);
    if (const auto why = check_message(a, shape_); why != RejectReason::Ok) { reject(MessageKind::Command, why, id); continue; }
    if (lost_[id - 1]) { reject(MessageKind::Command, RejectReason::Lost, id); continue; }
    if (c.step != step_) { reject(MessageKind::Command, RejectReason::WrongStep, id); continue; }
    if (in.cmd[id - 1]) { reject(MessageKind::Command, RejectReason::Duplicate, id); continue; }
    in.cmd[id - 1] = &c;
    in.tel[id - 1] = &a.telemetry;
  }
  return in;
}

/// The uncertainty maps (15) of the fused maps received, in id order, into eta_buffer_
/// for (33) and (35); and the confirmation events: the first p >= p_max (thresholds_,
/// with its tolerance) on a target cell (Confirmation) or on an empty one
/// (FalseConfirmation), in any UAV's map, credited by confirmation_credit(). exp() runs
/// only where a map's Q changed since the last step (q_seen_/eta_seen_), which is exact.
void World::map_metrics(const Admitted& in, StepRecord& rec) {
  const int n = cfg_.team.size;
  const std::size_t cells = static_cast<std::size_t>(grid_.cell_count());
  std::vector<std::vector<double>>& eta = eta_buffer_;  // reused: no per-step allocation
  std::size_t maps = 0;
  std::vector<std::pair<int, std::vector<int>>> crossed;  // cell -> maps over p_max now, first-crossing order
  if (q_seen_.size() < static_cast<std::size_t>(n)) {
    q_seen_.resize(n);
    eta_seen_.resize(n);
  }
  for (int id = 1; id <= n; ++id) {
    const MapTelemetry* m = in.tel[id - 1];
    if (!m) continue;
    if (eta.size() <= maps) eta.emplace_back();
    std::vector<double>& e = eta[maps++];
    e.resize(cells);
    std::vector<float>& q_seen = q_seen_[id - 1];
    std::vector<double>& eta_seen = eta_seen_[id - 1];
    if (q_seen.size() != cells) {
      q_seen.assign(cells, std::numeric_limits<float>::quiet_NaN());  // NaN != anything: all computed
      eta_seen.assign(cells, 0.0);
    }
    for (std::size_t c = 0; c < cells; ++c) {
      if (m->q[c] != q_seen[c]) {
        q_seen[c] = m->q[c];
        eta_seen[c] = uncertainty(m->q[c], cfg_.maps.k_eta);
      }
      e[c] = eta_seen[c];
      if (!thresholds_.present(m->q[c])) continue;
      const int t = target_at_[c];
      if (t >= 0 ? confirmed_at_[t] >= 0 : false_confirmed_[c] != 0) continue;
      const int cell = static_cast<int>(c);
      auto it = std::find_if(crossed.begin(), crossed.end(), [&](const auto& x) { return x.first == cell; });
      if (it == crossed.end()) it = crossed.insert(crossed.end(), {cell, {}});
      it->second.push_back(id);
    }
  }
  eta.resize(maps);
  for (const auto& [c, ids] : crossed) {
    std::vector<int> credit = confirmation_credit(c, ids);
    std::string detail = "credited=";
    for (std::size_t i = 0; i < credit.size(); ++i) detail += (i ? ";" : "") + std::to_string(credit[i]);
    const int t = target_at_[c];
    if (t >= 0) {
      confirmed_at_[t] = step_;
      rec.events.push_back({step_, EventType::Confirmation, credit.front(), t + 1, resolved_.targets[t], detail, credit});
    } else {
      false_confirmed_[c] = 1;
      rec.events.push_back({step_, EventType::FalseConfirmation, credit.front(), 0, grid_.cell_at(c), detail, credit});
    }
  }
}

/// Who completed a confirmation of cell `cell` at this step, given the maps that crossed
/// p_max now (docs/CONFIG.md, "Mission end and events"): the agents whose detections
/// (Z = 1) of the cell entered one of those maps at this step, i.e. the map owner's own
/// detection of this step and, unless fusion is `none`, the detection behind each share
/// delivered to it now (the share's step, k - delay). If there is none (the map crossed by
/// averaging evidence that arrived earlier), the agents of the latest detection of the
/// cell by anyone; if the cell was never detected, the owners of the crossing maps.
std::vector<int> World::confirmation_credit(int cell, const std::vector<int>& maps) const {
  const auto detected = [&](std::uint32_t step, int agent) {
    for (const auto& [s, list] : hits_)
      if (s == step)
        return std::find(list.begin(), list.end(), std::pair<std::uint32_t, int>{static_cast<std::uint32_t>(cell), agent}) !=
               list.end();
    return false;
  };
  std::bitset<kMaxTeamSize> credited;
  for (int i : maps) {
    if (detected(step_, i)) credited.set(i - 1);
    if (cfg_.maps.fusion == FusionMode::None) continue;
    for (const auto& [src, s] : delivered_[i - 1])
      if (detected(s, src)) credited.set(src - 1);
  }
  if (credited.none() && last_hit_step_[cell] >= 0) credited = last_hit_agents_[cell];
  std::vector<int> ids;
  for (int id = 1; id <= cfg_.team.size; ++id)
    if (credited.test(id - 1)) ids.push_back(id);
  return ids.empty() ? maps : ids;
}

/// The communication graph of Sec. 2.3 at step k over the active UAVs: its edges E(k)
/// (pairs within R_c, by the world's poses), the maintained subset (links kept by both
/// ends, as their last shares said), and the collisions (two UAVs in one cell).
World::CommGraph World::communication_graph(StepRecord& rec) {
  CommGraph g;
  for (int id : active_agents()) {
    g.nodes.push_back({id, grid_.centre(poses_[id - 1].cell)});
    g.positions.push_back(g.nodes.back().pos);
  }
  rec.edges = communication_edges(g.nodes, cfg_.comm.range_m);
  for (const auto& [a, b] : rec.edges) {
    const auto& la = last_links_[a - 1];
    const auto& lb = last_links_[b - 1];
    if (std::find(la.begin(), la.end(), static_cast<std::uint32_t>(b)) != la.end() &&
        std::find(lb.begin(), lb.end(), static_cast<std::uint32_t>(a)) != lb.end())
      rec.maintained_edges.push_back({a, b});
  }
  const auto& nodes = g.nodes;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (std::size_t j = i + 1; j < nodes.size(); ++j)
      if (poses_[nodes[i].id - 1].cell == poses_[nodes[j].id - 1].cell)
        rec.events.push_back({step_, EventType::Collision, nodes[i].id, nodes[j].id, poses_[nodes[i].id - 1].cell, ""});
  return g;
}

/// The metrics.csv row of step k: (33), (35), (34), (32) over the maps and commands
/// received (both forms of (35)), lambda_2 (4) of the graph and of its maintained links, the message counters (which restart per step).
void World::metrics_row(const Admitted& in, const CommGraph& g, StepRecord& rec) {
  const std::vector<std::vector<double>>& eta = eta_buffer_;
  std::vector<RevisitCounts> revisit;
  for (const Command* c : in.cmd)  // id order
    if (c) revisit.push_back({c->stats.revisit_needed, c->stats.revisit_now});

  auto& row = rec.metrics;
  row.step = step_;
  row.t = step_ * cfg_.time.dt_s;
  row.avg_uncertainty = global_average_uncertainty(eta);
  const UncertaintyDeviations deviations = uncertainty_deviations(eta, row.avg_uncertainty);
  row.deviation = deviations.per_cell;
  row.deviation_literal = deviations.literal;
  row.coverage = aggregated_coverage(covered_);
  row.revisited_rate = global_revisited_rate(revisit);
  row.lambda2 = algebraic_connectivity(g.nodes, rec.edges);
  row.lambda2_maintained = algebraic_connectivity(g.nodes, rec.maintained_edges);
  row.min_distance = g.positions.size() >= 2 ? min_pairwise_distance(g.positions) : 0.0;
  row.links = static_cast<int>(rec.edges.size());
  row.maintained_links = static_cast<int>(rec.maintained_edges.size());
  row.active_agents = static_cast<int>(g.nodes.size());
  row.targets_confirmed = static_cast<int>(std::count_if(confirmed_at_.begin(), confirmed_at_.end(),
                                                         [](std::int64_t s) { return s >= 0; }));
  row.messages_sent = sent_this_step_;
  row.messages_dropped = dropped_this_step_;
  total_sent_ += sent_this_step_;
  total_dropped_ += dropped_this_step_;
  sent_this_step_ = dropped_this_step_ = 0;
}

/// Kinematics (1) for the next step, and the trajectory rows of this one. The world is
/// physics: a turn into a non-viable state is replaced by the autopilot, so no UAV ever
/// leaves the region; an agent without a command flies autopilot and, after
/// runtime.lost_after such steps in a row, is LOST (no more trajectory rows).
/// The recording's frame of step k (docs/RECORDING.md): poses before the turn (the
/// trajectory row's), the plans, the targets' states, the links of the metrics, and per
/// UAV whose telemetry was admitted the maps as the world saw them: p (8) of the sent Q,
/// the uncertainty (15) the metrics used, the pheromone and revisit maps it carried.
/// From the world's inputs only, so the embedded and the distributed run record the same.
void World::record_frame(const Admitted& in, StepRecord& rec) const {
  const RecordingConfig& r = cfg_.recording;
  if (!frames_ || !r.records(step_)) return;
  RecordFrame f;
  f.step = step_;
  f.t = step_ * cfg_.time.dt_s;
  for (int id = 1; id <= cfg_.team.size; ++id) {
    RecordedUav u;
    u.id = id;
    u.active = !lost_[id - 1];
    u.pose = poses_[id - 1];
    u.position = grid_.centre(u.pose.cell);
    u.fov_radius_m = cfg_.sensor.radius_m;
    if (const Command* c = in.cmd[id - 1]) u.planned = c->planned;
    f.uavs.push_back(std::move(u));
  }
  for (std::size_t t = 0; t < resolved_.targets.size(); ++t)
    f.targets.push_back({static_cast<int>(t) + 1, resolved_.targets[t], detected_at_[t] >= 0, confirmed_at_[t] >= 0});
  f.links.assign(rec.edges.begin(), rec.edges.end());
  f.maintained_links.assign(rec.maintained_edges.begin(), rec.maintained_edges.end());
  const std::size_t cells = static_cast<std::size_t>(grid_.cell_count());
  for (int id = 1; id <= cfg_.team.size; ++id) {
    const MapTelemetry* m = in.tel[id - 1];
    if (!m) continue;
    RecordedMaps maps;
    maps.id = id;
    if (r.has(MapLayer::Probability)) {
      maps.probability.resize(cells);
      for (std::size_t c = 0; c < cells; ++c) maps.probability[c] = static_cast<float>(probability_from_log_odds(m->q[c]));
    }
    if (r.has(MapLayer::Uncertainty)) maps.uncertainty.assign(eta_seen_[id - 1].begin(), eta_seen_[id - 1].end());
    if (r.has(MapLayer::Pheromone)) maps.pheromone = m->pheromone;
    if (r.has(MapLayer::Revisit)) maps.revisit.assign(m->revisit.begin(), m->revisit.end());
    f.maps.push_back(std::move(maps));
  }
  rec.frame = std::move(f);
}

void World::kinematics(const Admitted& in, StepRecord& rec) {
  const int n = cfg_.team.size;
  for (int id = 1; id <= n; ++id) {
    const Pose cur = poses_[id - 1];
    char turn_ch = 'a';
    PlanStatus plan = PlanStatus::Ok;
    Pose next;
    const Command* c = in.cmd[id - 1];
    if (c) {
      next = grid_.advance(cur, c->turn);
      turn_ch = "lsr"[static_cast<int>(c->turn)];
      plan = c->stats.plan_status;
      if (!grid_.viable(next)) {
        reject(MessageKind::Command, RejectReason::NonViableTurn, id);
        next = autopilot(cur);
        turn_ch = 'a';
      }
      missed_[id - 1] = 0;
    } else {
      next = autopilot(cur);
      if (!lost_[id - 1] && ++missed_[id - 1] >= cfg_.runtime.lost_after) {
        lost_[id - 1] = 1;
        rec.events.push_back({step_, EventType::Lost, id, 0, cur.cell,
                              "no command for " + std::to_string(missed_[id - 1]) + " steps"});
      }
    }
    if (!lost_[id - 1] || c) rec.trajectory.push_back({step_, id, cur, grid_.centre(cur.cell), turn_ch, plan});
    poses_[id - 1] = next;
  }
}

/// The agents that came back (rejoin()) during step k are active from step k + 1, at the
/// pose the autopilot flew them to.
void World::apply_rejoins(StepRecord& rec) {
  for (int id = 1; id <= cfg_.team.size; ++id)
    if (pending_rejoin_[id - 1]) {
      pending_rejoin_[id - 1] = 0;
      lost_[id - 1] = 0;
      missed_[id - 1] = 0;
      rec.events.push_back({step_, EventType::Rejoin, id, 0, poses_[id - 1].cell, ""});
    }
}

/// Stop criterion: the average uncertainty (33) over the maps received at or below
/// mission.stop_uncertainty (Complete), or time.max_steps reached (StepLimit).
void World::end_of_mission(StepRecord& rec) {
  if (!eta_buffer_.empty() && rec.metrics.avg_uncertainty <= cfg_.mission.stop_uncertainty)
    status_ = MissionStatus::Complete;
  else if (step_ + 1 >= static_cast<std::uint32_t>(cfg_.time.max_steps))
    status_ = MissionStatus::StepLimit;
  if (done()) rec.events.push_back({step_, EventType::MissionEnd, 0, 0, {0, 0}, to_string(status_)});
}

}  // namespace swarm
