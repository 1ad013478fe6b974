// swarm-world: the world process of the distributed system. A thin DDS shell around
// swarm::World (DESIGN.md sec. 3): publishes the mission, waits until every agent is
// READY, then runs the lock-step protocol over DDS (sense, share, relay, act) with a
// deadline per phase, records the run folder exactly as swarm-sim does, publishes the
// ground truth per step and DONE at the end.
#include <CLI/CLI.hpp>
#include <malloc.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "dds/convert.hpp"
#include "dds/node.hpp"
#include "dds/signals.hpp"
#include "recorder.hpp"
#include "run_options.hpp"
#include "swarm/graph.hpp"
#include "swarm_idl/swarmPubSubTypes.h"
#include "world.hpp"

namespace {

namespace dds = swarm::dds;
namespace idl = swarm::idl;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string make_world_id() {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::string(host) + "-" + std::to_string(getpid()) + "-" +
         std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(now).count());
}

std::string join_ids(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

/// As dds::to_idl(const swarm::Inbox&), but moving the maps instead of copying them.
idl::Inbox inbox_to_idl(swarm::Inbox&& b) {
  idl::Inbox o;
  o.step(b.step);
  o.dst(b.dst);
  o.shares().reserve(b.shares.size());
  for (auto& s : b.shares) {
    std::vector<swarm::Observation> obs = std::move(s.observations);
    s.observations.clear();
    std::vector<float> h = std::move(s.h);
    s.h.clear();
    idl::Share x = dds::to_idl(s);  // the small fields (observations converted below)
    x.h(std::move(h));
    x.links(std::move(s.links));
    x.observations().reserve(obs.size());
    for (const auto& c : obs) {
      idl::CellObservation y;
      y.cell_index(c.cell_index);
      y.detected(c.detected);
      x.observations().push_back(y);
    }
    o.shares().push_back(std::move(x));
  }
  return o;
}

class WorldNode {
 public:
  WorldNode(swarm::World& world, int domain, const std::string& world_id, std::shared_ptr<spdlog::logger> log)
      : world_(world),
        n_(world.config().team.size),
        log_(std::move(log)),
        config_yaml_(swarm::to_yaml(world.config())),
        mission_hash_(swarm::text_hash(config_yaml_)),
        world_id_(world_id.empty() ? make_world_id() : world_id),
        cells_(world.grid().cell_count()),
        // Room for two steps of inboxes (N of N - 1 float maps) in shared memory.
        node_(domain, "swarm-world",
              2 * static_cast<std::size_t>(n_) * n_ * world.grid().cell_count() * sizeof(float) + (1u << 20)),
        mission_w_(node_, dds::topic::kMission, dds::profile::kStateWriter, wake()),
        status_w_(node_, dds::topic::kStatus, dds::profile::kStateWriter, wake()),
        truth_w_(node_, dds::topic::kGroundTruth, dds::profile::kTruthWriter, wake()),
        status_r_(node_, dds::topic::kStatus, dds::profile::kStateReader,
                  [this](idl::Status&& s, const auto& info) { on_status(s, info); }, wake()),
        share_r_(node_, dds::topic::kShare, dds::profile::kStepReader,
                 [this](idl::Share&& s, const auto& info) {
                   const auto bytes = idl::Share::getCdrSerializedSize(s);
                   push(shares_, dds::from_idl(std::move(s)), info, bytes);
                 },
                 wake()),
        command_r_(node_, dds::topic::kCommand, dds::profile::kStepReader,
                   [this](idl::Command&& c, const auto& info) {
                     const auto bytes = idl::Command::getCdrSerializedSize(c);
                     push(commands_, dds::from_idl(std::move(c)), info, bytes);
                   },
                   wake()) {
    ready_.assign(n_ + 1, 0);
    lost_.assign(n_ + 1, 0);
    keys_.assign(n_ + 1, dds::ParticipantKey{});
    for (auto& v : last_step_) v.assign(n_ + 1, -1);
    for (int id = 1; id <= n_; ++id) {
      sensor_w_.push_back(std::make_unique<SensorWriter>(node_, dds::topic::sensor(id), dds::profile::kStepWriter, wake()));
      inbox_w_.push_back(std::make_unique<InboxWriter>(node_, dds::topic::inbox(id), dds::profile::kStepWriter, wake()));
    }
    // The agents rebuild the config from this text: it must round-trip exactly.
    if (swarm::to_yaml(swarm::load_mission_yaml(config_yaml_, "mission")) != config_yaml_)
      log_->warn("the resolved config does not round-trip through YAML; agents may differ from the world");
  }

  ~WorldNode() { node_.close(); }  // no callback may run while the members go away

  const std::string& world_id() const { return world_id_; }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    cv_.notify_all();
  }
  bool stopped() {
    std::lock_guard<std::mutex> lock(m_);
    return stop_;
  }

  /// Publishes the mission and waits for every agent's READY and for the world's own
  /// endpoints to match theirs. False on timeout (logged, naming the missing ids) or stop.
  bool handshake(double timeout_s) {
    idl::MissionAnnouncement m;
    m.config_yaml(config_yaml_);
    m.team_size(static_cast<std::uint32_t>(n_));
    m.world_id(world_id_);
    m.mission_hash(mission_hash_);
    if (!mission_w_.write(m)) throw dds::DdsError("cannot publish the mission");
    announce(dds::state::kWaiting, 0, "waiting for " + std::to_string(n_) + " agents");
    log_->info("mission {} published (world {}); waiting up to {} s for {} agents", mission_hash_, world_id_,
               timeout_s, n_);
    const auto t0 = Clock::now();
    std::unique_lock<std::mutex> lock(m_);
    const bool ok = cv_.wait_until(lock, t0 + std::chrono::duration<double>(timeout_s),
                                   [&] { return stop_ || missing().empty(); });
    if (stop_) return false;
    if (!ok) {
      std::vector<int> not_ready, unmatched;
      for (int id = 1; id <= n_; ++id) {
        if (!ready_[id]) not_ready.push_back(id);
        else if (!matched(id)) unmatched.push_back(id);
      }
      if (!not_ready.empty())
        log_->error("handshake timeout after {} s: no READY from agent(s) {} on domain {}", timeout_s,
                    join_ids(not_ready), node_.domain());
      if (!unmatched.empty())
        log_->error("handshake timeout: agent(s) {} READY but the world's endpoints did not match theirs",
                    join_ids(unmatched));
      return false;
    }
    ready_events_.clear();  // the initial READYs are not rejoins
    lock.unlock();
    log_->info("all {} agents READY after {:.2f} s", n_, seconds_since(t0));
    announce(dds::state::kRunning, 0, "");
    return true;
  }

  /// The lock-step loop until the mission ends or stop().
  swarm::MissionStatus run(swarm::RunRecorder& recorder, const std::function<void(const swarm::StepRecord&)>& on_step) {
    const auto& cfg = world_.config();
    const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg.runtime.step_timeout_s));
    const auto dt = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(cfg.time.dt_s));
    const auto t_start = Clock::now();
    auto next_start = t_start;  // realtime: a step starts dt after the previous one (no catching up)
    while (!world_.done()) {
      const std::uint32_t k = world_.step();
      {
        std::unique_lock<std::mutex> lock(m_);
        if (cfg.runtime.realtime) {
          cv_.wait_until(lock, next_start, [&] { return stop_; });
          next_start = std::max(next_start, Clock::now()) + dt;
        }
        if (pace_ > Clock::duration::zero()) {
          cv_.wait_until(lock, next_start, [&] { return stop_; });
          next_start = std::max(next_start, Clock::now()) + pace_;
        }
        if (stop_) {
          world_.abort("interrupted");
          break;
        }
        current_step_ = k;
        accepted_this_step_.fill(0);
        for (int id : std::exchange(ready_events_, {}))
          if (!world_.active(id)) {
            log_->info("agent {} announced READY again: rejoins at step {}", id, k);
            world_.rejoin(id);
          }
      }

      // 1. sense
      auto tp = Clock::now();
      auto lap = [&](int phase) {
        const auto now = Clock::now();
        phase_s_[phase] += std::chrono::duration<double>(now - tp).count();
        tp = now;
      };
      const auto readings = world_.sense();
      std::vector<int> expected;
      for (const auto& r : readings) {
        auto msg = dds::to_idl(r);
        bytes_out_ += idl::SensorReading::getCdrSerializedSize(msg);
        if (!sensor_w_[r.agent - 1]->write(msg)) log_->warn("step {}: could not publish the reading of agent {}", k, r.agent);
        expected.push_back(static_cast<int>(r.agent));
      }
      lap(0);
      // 2. share
      std::vector<swarm::Share> shares;
      if (!collect(shares_, shares, expected, k, Clock::now() + timeout, "share")) {
        world_.abort("interrupted");
        break;
      }
      lap(1);
      // 3. relay
      auto inboxes = world_.relay(shares);
      lap(2);
      std::vector<int> receivers;
      for (auto& b : inboxes) {
        auto msg = inbox_to_idl(std::move(b));
        bytes_out_ += idl::Inbox::getCdrSerializedSize(msg);
        if (!inbox_w_[b.dst - 1]->write(msg)) log_->warn("step {}: could not publish the inbox of agent {}", k, b.dst);
        receivers.push_back(static_cast<int>(b.dst));
      }
      lap(3);
      // 4. act
      std::vector<swarm::AgentOutput> acts;
      if (!collect(commands_, acts, receivers, k, Clock::now() + timeout, "command")) {
        world_.abort("interrupted");
        break;
      }
      lap(4);
      const swarm::StepRecord rec = world_.finish_step(acts);
      for (const auto& rej : world_.take_new_rejections())
        if (logged_rejections_.insert(swarm::rejection_key(rej.kind, rej.reason) + "." + std::to_string(rej.agent)).second)
          log_->warn("step {}: rejected a {} from agent {}: {} (logged once)", k, swarm::to_string(rej.kind), rej.agent, swarm::to_string(rej.reason));
      for (const auto& e : rec.events)
        if (e.type == swarm::EventType::Lost || e.type == swarm::EventType::Rejoin) {
          log_->warn("step {}: agent {} {} {}", e.step, e.agent, swarm::to_string(e.type), e.detail);
          std::lock_guard<std::mutex> lock(m_);
          lost_[e.agent] = e.type == swarm::EventType::Lost;
        }
      recorder.record(rec);
      publish_truth(rec);
      if (on_step) on_step(rec);
      lap(5);
    }
    const double wall = seconds_since(t_start);
    steps_per_s_ = wall > 0 ? world_.step() / wall : 0;
    if (world_.step() > 0) {
      const double ms = 1000.0 / world_.step();
      log_->info("per step (ms): sense+publish readings {:.3f}, wait shares {:.3f}, relay {:.3f}, publish inboxes "
                 "{:.3f}, wait commands {:.3f}, finish+record+truth {:.3f}",
                 phase_s_[0] * ms, phase_s_[1] * ms, phase_s_[2] * ms, phase_s_[3] * ms, phase_s_[4] * ms,
                 phase_s_[5] * ms);
    }
    return world_.status();
  }

  double steps_per_s() const { return steps_per_s_; }
  /// Paces the lock-step loop at one step per `s` seconds of wall clock (0: as fast as
  /// possible); unlike --realtime it does not depend on time.dt_s (tests, demos).
  void set_pace(double s) { pace_ = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); }

  /// World's rejections plus those made by this shell before World (summary.json).
  std::map<std::string, std::uint64_t> rejections() {
    auto all = world_.rejection_counts();
    std::lock_guard<std::mutex> lock(m_);
    for (const auto& [k, v] : shell_rejections_) all[k] += v;
    return all;
  }
  /// CDR payload bytes of the step samples: world -> agents (readings, inboxes) and
  /// agents -> world (accepted shares, commands with their maps).
  std::pair<std::uint64_t, std::uint64_t> payload_bytes() {
    std::lock_guard<std::mutex> lock(m_);
    return {bytes_out_, bytes_in_};
  }

  /// DONE with the reason; waits (bounded) until the agents acknowledged it.
  void announce_done() {
    std::string detail = swarm::to_string(world_.status());
    if (!world_.abort_reason().empty()) detail += ": " + world_.abort_reason();
    announce(dds::state::kDone, world_.step(), detail);
    if (!status_w_.wait_acked(3.0)) log_->warn("not every process acknowledged DONE within 3 s");
  }

 private:
  using SensorWriter = dds::Writer<idl::SensorReading, idl::SensorReadingPubSubType>;
  using InboxWriter = dds::Writer<idl::Inbox, idl::InboxPubSubType>;

  std::function<void()> wake() {
    return [this] {
      { std::lock_guard<std::mutex> lock(m_); }
      cv_.notify_all();
    };
  }
  static const char* kind_of(const swarm::Share&) { return "share"; }
  static const char* kind_of(const swarm::AgentOutput&) { return "command"; }
  static int slot_of(const swarm::Share&) { return 0; }
  static int slot_of(const swarm::AgentOutput&) { return 1; }
  static std::uint32_t step_of(const swarm::Share& s) { return s.step; }
  static std::uint32_t step_of(const swarm::AgentOutput& a) { return a.command.step; }

  static std::string hex(const dds::ParticipantKey& k) {
    static const char* digits = "0123456789abcdef";
    std::string s;
    for (auto b : k) {
      s += digits[b >> 4];
      s += digits[b & 15];
    }
    return s;
  }
  /// Counts a rejection made by this shell (before World sees the sample) under
  /// "kind.reason" in summary.json, and logs it once per kind, reason, claimed id and
  /// source participant. Called with m_ held.
  void refuse(const std::string& kind, const std::string& reason, long long id, const dds::ParticipantKey& from,
              const std::string& detail = {}) {
    ++shell_rejections_[kind + "." + reason];
    if (logged_rejections_.insert(kind + "." + reason + "." + std::to_string(id) + "." + hex(from)).second)
      log_->warn("rejected {} claiming agent {} from participant {}: {}{}{} (logged once)", kind, id, hex(from), reason,
                 detail.empty() ? "" : ": ", detail);
  }
  /// Content checks of one sample from the right participant; "" when well formed.
  const char* malformed(const swarm::Share& s) const {
    if (static_cast<int>(s.h.size()) != cells_) return "bad_size";
    if (!swarm::all_finite(s.h)) return "non_finite";
    for (const auto& o : s.observations)
      if (o.cell_index >= static_cast<std::uint32_t>(cells_)) return "bad_observation";
    return "";
  }
  /// A command and its map are one sample: refused as a whole.
  const char* malformed(const swarm::AgentOutput& a) const {
    if (static_cast<int>(a.command.turn) > 2) return "bad_turn";
    if (static_cast<int>(a.telemetry.q.size()) != cells_) return "bad_size";
    if (!swarm::all_finite(a.telemetry.q)) return "non_finite";
    return "";
  }
  /// Queues a step message if it was written by the process that announced READY for
  /// its id in this mission, is for the current step, is the first for that id and step,
  /// and is well formed. Anything else (another mission on the domain, a stale or rogue
  /// process, a malformed sample) is refused here, counted and logged once: World only
  /// ever sees samples that could have come from a correct agent, so the mission is the
  /// same as without them.
  template <class T>
  void push(std::vector<T>& queue, T&& item, const eprosima::fastdds::dds::SampleInfo& info, std::size_t bytes) {
    {
      std::lock_guard<std::mutex> lock(m_);
      const char* kind = kind_of(item);
      const int id = id_of(item);
      const auto from = dds::participant_of(info);
      if (id < 1 || id > n_) return refuse(kind, "unknown_id", id, from);
      if (!ready_[id] || keys_[id] != from) {
        if (other_world_.count(from)) return refuse(kind, "foreign_world", id, from);
        return refuse(kind, "foreign_participant", id, from, "not the process that announced READY for this id");
      }
      // A second sample for a step already queued is a duplicate, also when it comes late.
      auto& last = last_step_[slot_of(item)][id];
      const std::uint32_t step = step_of(item);
      if (last == static_cast<std::int64_t>(step)) return refuse(kind, "duplicate", id, from);
      if (step != current_step_)
        return refuse(kind, "wrong_step", id, from,
                      "step " + std::to_string(step) + " during step " + std::to_string(current_step_));
      if (const char* why = malformed(item); *why) return refuse(kind, why, id, from);
      last = step;
      bytes_in_ += bytes;
      queue.push_back(std::move(item));
      // Wake the step loop only once it may have all it waits for: one wake-up per phase
      // instead of one per sample (context switches were the DDS system's main cost).
      const int slot = slot_of(queue.back());
      if (++accepted_this_step_[slot] < wanted_count_ || slot != wanted_slot_) return;
    }
    cv_.notify_all();
  }
  void on_status(const idl::Status& s, const eprosima::fastdds::dds::SampleInfo& info) {
    if (s.agent() == 0) return;  // a world (ours or another)
    const long long id = s.agent();
    const auto from = dds::participant_of(info);
    {
      std::lock_guard<std::mutex> lock(m_);
      if (s.world_id() != world_id_) other_world_.insert(from);
      if (s.state() != dds::state::kReady) {
        if (s.state() == dds::state::kStopping && s.world_id() == world_id_ && id >= 1 && id <= n_ &&
            keys_[id] == from)
          stopping_.push_back(static_cast<int>(id));
        return;
      }
      if (id < 1 || id > n_) return refuse("ready", "unknown_id", id, from, "not in the team");
      if (s.world_id() != world_id_)
        return refuse("ready", "foreign_world", id, from, "READY for world " + s.world_id());
      if (s.mission_hash() != mission_hash_)
        return refuse("ready", "wrong_mission", id, from,
                      "mission hash " + s.mission_hash() + ", ours is " + mission_hash_);
      // A second process claiming an id that a live, active agent holds is refused; a
      // restarted agent replaces the old process once that one is LOST or gone.
      if (ready_[id] && keys_[id] != from && !lost_[id] && share_r_.matched_with(keys_[id]))
        return refuse("ready", "duplicate_id", id, from, "agent " + std::to_string(id) + " is held by " +
                                                              hex(keys_[id]));
      ready_[id] = 1;
      keys_[id] = from;
      ready_events_.push_back(static_cast<int>(id));
    }
    cv_.notify_all();
  }
  /// Ids not yet ready or whose endpoints did not match yet (called with m_ held).
  std::vector<int> missing() const {
    std::vector<int> ids;
    for (int id = 1; id <= n_; ++id)
      if (!ready_[id] || !matched(id)) ids.push_back(id);
    return ids;
  }
  /// The world's endpoints matched those of the process that announced READY for id.
  bool matched(int id) const {
    const auto& k = keys_[id];
    return sensor_w_[id - 1]->matched_with(k) && inbox_w_[id - 1]->matched_with(k) && share_r_.matched_with(k) &&
           command_r_.matched_with(k);
  }
  /// Moves everything received into `out` once every expected id sent one for step k,
  /// or at the deadline (then logs who missed it). Messages of other steps are passed on
  /// too: World rejects and counts them. False when stopped.
  template <class T>
  bool collect(std::vector<T>& queue, std::vector<T>& out, const std::vector<int>& expected, std::uint32_t k,
               Clock::time_point deadline, const char* what) {
    std::unique_lock<std::mutex> lock(m_);
    wanted_slot_ = slot_of(T{});
    wanted_count_ = expected.size();
    auto have = [&](int id) {
      return std::any_of(queue.begin(), queue.end(), [&](const T& x) { return id_of(x) == id && step_of(x) == k; });
    };
    auto complete = [&] { return std::all_of(expected.begin(), expected.end(), have); };
    cv_.wait_until(lock, deadline, [&] { return stop_ || complete(); });
    if (stop_) return false;
    if (!complete()) {
      std::vector<int> late;
      for (int id : expected)
        if (!have(id)) late.push_back(id);
      log_->warn("step {}: no {} from agent(s) {} within {} s", k, what, join_ids(late),
                 world_.config().runtime.step_timeout_s);
    }
    for (int id : std::exchange(stopping_, {})) log_->warn("agent {} is stopping", id);
    wanted_slot_ = -1;
    out = std::exchange(queue, {});
    return true;
  }
  static int id_of(const swarm::Share& s) { return static_cast<int>(s.src); }
  static int id_of(const swarm::AgentOutput& a) { return static_cast<int>(a.command.agent); }

  void announce(const char* state, std::uint32_t step, const std::string& detail) {
    idl::Status s;
    s.agent(0);
    s.state(state);
    s.step(step);
    s.mission_hash(mission_hash_);
    s.world_id(world_id_);
    s.detail(detail);
    if (!status_w_.write(s)) log_->warn("could not publish status {}", state);
  }

  void publish_truth(const swarm::StepRecord& rec) {
    for (const auto& e : rec.events) {
      if (e.type == swarm::EventType::FirstDetection) detected_.insert(e.other);
      if (e.type == swarm::EventType::Confirmation) confirmed_.insert(e.other);
    }
    idl::GroundTruth gt;
    gt.step(rec.metrics.step);
    std::vector<swarm::Node> nodes;
    for (const auto& tr : rec.trajectory) {
      idl::UavState u;
      u.agent(static_cast<std::uint32_t>(tr.agent));
      u.pose(dds::to_idl(tr.pose));
      u.x(tr.pos.x);
      u.y(tr.pos.y);
      u.active(true);
      gt.poses().push_back(u);
      nodes.push_back({tr.agent, tr.pos});
    }
    const auto& targets = world_.resolved().targets;
    for (std::size_t t = 0; t < targets.size(); ++t) {
      idl::TargetState ts;
      ts.target(static_cast<std::uint32_t>(t + 1));
      ts.m(targets[t].m);
      ts.n(targets[t].n);
      ts.detected(detected_.count(static_cast<int>(t + 1)) > 0);
      ts.confirmed(confirmed_.count(static_cast<int>(t + 1)) > 0);
      gt.targets().push_back(ts);
    }
    for (const auto& [a, b] : swarm::communication_edges(nodes, world_.config().comm.range_m)) {
      idl::Link l;
      l.a(static_cast<std::uint32_t>(a));
      l.b(static_cast<std::uint32_t>(b));
      gt.links().push_back(l);
    }
    const auto& m = rec.metrics;
    gt.lambda2(m.lambda2);
    idl::StepMetrics sm;
    sm.t(m.t);
    sm.avg_uncertainty(m.avg_uncertainty);
    sm.deviation(m.deviation);
    sm.coverage(m.coverage);
    sm.revisited_rate(m.revisited_rate);
    sm.lambda2(m.lambda2);
    sm.min_distance(m.min_distance);
    sm.links(m.links);
    sm.maintained_links(m.maintained_links);
    sm.active_agents(m.active_agents);
    sm.targets_confirmed(m.targets_confirmed);
    sm.messages_sent(m.messages_sent);
    sm.messages_dropped(m.messages_dropped);
    gt.metrics(sm);
    truth_w_.write(gt);
  }

  swarm::World& world_;
  int n_;
  std::shared_ptr<spdlog::logger> log_;
  std::string config_yaml_, mission_hash_, world_id_;

  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::vector<std::uint8_t> ready_;
  std::vector<dds::ParticipantKey> keys_;  // participant of each agent's latest READY
  std::vector<std::uint8_t> lost_;                  // mirror of World::active, for on_status
  std::uint32_t current_step_ = 0;
  std::array<std::vector<std::int64_t>, 2> last_step_;  // per kind and id: step of the last queued sample
  std::array<std::size_t, 2> accepted_this_step_{};     // per kind: samples queued for current_step_
  int wanted_slot_ = -1;                                 // the kind collect() waits for, -1: none
  std::size_t wanted_count_ = 0;                         // and how many it expects
  std::set<dds::ParticipantKey> other_world_;       // participants that announced for another world
  std::map<std::string, std::uint64_t> shell_rejections_;
  std::uint64_t bytes_in_ = 0, bytes_out_ = 0;       // CDR payload received / written to agents
  int cells_ = 0;
  std::vector<int> ready_events_, stopping_;
  std::vector<swarm::Share> shares_;
  std::vector<swarm::AgentOutput> commands_;  // commands with their maps
  std::set<std::string> logged_rejections_;
  std::set<int> detected_, confirmed_;
  double steps_per_s_ = 0;
  Clock::duration pace_{};
  std::array<double, 6> phase_s_{};  // wall time per phase of the loop (timing log at the end)

  // DDS entities last: constructed after, closed before, the state their callbacks touch.
  dds::Node node_;
  dds::Writer<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType> mission_w_;
  dds::Writer<idl::Status, idl::StatusPubSubType> status_w_;
  dds::Writer<idl::GroundTruth, idl::GroundTruthPubSubType> truth_w_;
  dds::Reader<idl::Status, idl::StatusPubSubType> status_r_;
  dds::Reader<idl::Share, idl::SharePubSubType> share_r_;
  dds::Reader<idl::Command, idl::CommandPubSubType> command_r_;
  std::vector<std::unique_ptr<SensorWriter>> sensor_w_;
  std::vector<std::unique_ptr<InboxWriter>> inbox_w_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm-world: the world process of a distributed swarmsearch mission over DDS"};
  std::string scenario;
  std::string out_dir;
  std::vector<std::string> sets;
  long long seed = -1;
  int domain_cli = -1;
  bool realtime = false;
  bool quiet = false;
  double wait_s = 60;
  app.add_option("scenario", scenario, "scenario YAML file (see launch/scenarios/)")->required()->check(CLI::ExistingFile);
  app.add_option("--out,-o", out_dir, "run folder (default runs/<name>-seed<seed>-<time>)");
  app.add_option("--seed", seed, "override the scenario's seed")->check(CLI::NonNegativeNumber);
  app.add_option("--set", sets, "override a config key, e.g. --set sensor.p_detect=0.7 (repeatable)");
  app.add_option("--domain", domain_cli, "DDS domain id 0..232 (default $SWARM_DOMAIN_ID or 42)");
  app.add_flag("--realtime", realtime, "pace steps at dt of wall clock (runtime.realtime=true)");
  app.add_option("--wait-timeout", wait_s, "seconds to wait for every agent's READY before failing")
      ->check(CLI::PositiveNumber);
  app.add_flag("--quiet,-q", quiet, "no progress line and no summary table");
  std::string world_id;
  app.add_option("--world-id", world_id,
                 "this world's id in the mission announcement (default host-pid-time); agents started with the "
                 "same --world-id accept only this world");
  double pace_s = 0;
  app.add_option("--pace", pace_s, "start a step every S seconds of wall clock (0: lock-step as fast as possible)")
      ->check(CLI::NonNegativeNumber);
  bool print_plan = false;
  app.add_flag("--print-plan", print_plan,
               "print 'team_size N' and 'run_dir DIR' for the resolved config and exit (used by launch/run_mission.sh)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : swarm::kExitBadInput;
  }

  swarm::MissionConfig cfg;
  int domain = 0;
  try {
    cfg = swarm::load_with_overrides(scenario, sets, seed);
    if (realtime) swarm::apply_override(cfg, "runtime.realtime=true");
    domain = swarm::dds::resolve_domain(domain_cli);
  } catch (const std::exception& e) {
    std::cerr << "swarm-world: " << e.what() << "\n";
    return swarm::kExitBadInput;
  }
  if (out_dir.empty()) out_dir = swarm::default_run_dir(cfg);
  if (print_plan) {
    std::cout << "team_size " << cfg.team.size << "\nrun_dir " << out_dir << "\n";
    return 0;
  }

  // Keep freed map-sized buffers in the heap instead of trimming and faulting them in
  // again every step (docs/PERFORMANCE.md, "Allocator churn"): each step allocates and
  // frees several maps (inboxes of N - 1 shares, telemetry, eta).
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  // Before any DDS thread exists, so every thread inherits the blocked signals.
  swarm::dds::SignalWatcher signals(nullptr);
  std::shared_ptr<spdlog::logger> log;
  try {
    swarm::World world(cfg);
    swarm::RunRecorder recorder(out_dir, world.config(), world.resolved());
    std::vector<spdlog::sink_ptr> sinks{
        std::make_shared<spdlog::sinks::stdout_color_sink_mt>(),
        std::make_shared<spdlog::sinks::basic_file_sink_mt>((recorder.dir() / "world.log").string(), true)};
    log = std::make_shared<spdlog::logger>("world", sinks.begin(), sinks.end());
    log->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
    log->flush_on(spdlog::level::info);
    log->info("scenario {} seed {}: {} agents, domain {}, {} mode, QoS {}", cfg.name, cfg.seed, cfg.team.size, domain,
              cfg.runtime.realtime ? "realtime" : "lockstep", swarm::dds::load_qos_profiles());

    WorldNode node(world, domain, world_id, log);
    node.set_pace(pace_s);
    signals.set_handler([&node, log](int sig) {
      log->warn("signal {}: stopping (the run folder is still written)", sig);
      node.stop();
    });
    const auto t0 = Clock::now();
    if (!node.handshake(wait_s)) {
      if (node.stopped()) world.abort("interrupted");
      else world.abort("handshake timeout: not every agent became READY");
      node.announce_done();
      recorder.finish(swarm::to_string(world.status()), world.abort_reason(), node.rejections());
      signals.set_handler(nullptr);
      return node.stopped() ? swarm::kExitInterrupted : swarm::kExitFailure;
    }
    const bool tty = isatty(STDERR_FILENO);
    auto progress = [&](const swarm::StepRecord& rec) {
      if (quiet) return;
      const auto& m = rec.metrics;
      if (!tty && m.step % 200 != 0) return;
      std::fprintf(stderr, "%sstep %6u  t=%7.1fs  uncertainty=%.4f  coverage=%5.1f%%  targets=%d/%zu  lambda2=%.3g%s",
                   tty ? "\r" : "", m.step, m.t, m.avg_uncertainty, 100 * m.coverage, m.targets_confirmed,
                   world.resolved().targets.size(), m.lambda2, tty ? "   " : "\n");
    };
    const auto status = node.run(recorder, progress);
    if (!quiet && tty) std::fputc('\n', stderr);
    const double wall = seconds_since(t0);
    node.announce_done();
    recorder.summary().extra["wall_time_s"] = wall;
    recorder.summary().extra["steps_per_s"] = node.steps_per_s();
    const auto [bytes_out, bytes_in] = node.payload_bytes();
    const double steps = std::max<std::uint32_t>(world.step(), 1);
    recorder.summary().extra["payload_bytes_to_agents_per_step"] = bytes_out / steps;
    recorder.summary().extra["payload_bytes_from_agents_per_step"] = bytes_in / steps;
    recorder.finish(swarm::to_string(status), world.abort_reason(), node.rejections());
    log->info("mission {} after {} steps, {:.1f} steps/s, wall {:.2f} s", swarm::to_string(status), world.step(),
              node.steps_per_s(), wall);
    if (!quiet) {
      std::cout << swarm::summary_table(recorder.summary());
      std::cout << "  wall time         " << wall << " s\n  run folder        " << out_dir << "\n";
    }
    signals.set_handler(nullptr);
    return swarm::exit_code_for(status);
  } catch (const swarm::ConfigError& e) {
    signals.set_handler(nullptr);
    std::cerr << "swarm-world: " << e.what() << "\n";
    return swarm::kExitBadInput;
  } catch (const std::exception& e) {
    signals.set_handler(nullptr);
    if (log) log->error("{}", e.what());
    else std::cerr << "swarm-world: error: " << e.what() << "\n";
    return swarm::kExitFailure;
  }
}
