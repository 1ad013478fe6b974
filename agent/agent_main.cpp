// swarm-agent: one UAV as its own process. A thin DDS shell around swarm::Agent
// (DESIGN.md sec. 3): reads the mission from swarm/mission, announces READY once its
// readers and writers matched the world's, then per step turns a SensorReading into a
// Share and an Inbox into a Command (with the fused map). Exits 0 when the world announces
// DONE of a finished mission (complete or step limit), 130 when interrupted, 1 when the
// mission was aborted, the world disappears or never comes, 2 on a rejected mission.
#include <CLI/CLI.hpp>
#include <malloc.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

#include "agent.hpp"
#include "dds/convert.hpp"
#include "dds/node.hpp"
#include "dds/signals.hpp"
#include "swarm/config.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace {

namespace dds = swarm::dds;
namespace idl = swarm::idl;
using Clock = std::chrono::steady_clock;

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitInterrupted = 130;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// A line of /proc/self/status such as "VmHWM:   23456 kB" (peak resident memory).
std::string proc_status(const std::string& key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ":", 0) == 0) {
      const auto p = line.find_first_not_of(" \t", key.size() + 1);
      return p == std::string::npos ? "" : line.substr(p);
    }
  return "?";
}

class AgentNode {
 public:
  AgentNode(int id, int domain, double wait_s, std::string world_filter, std::shared_ptr<spdlog::logger> log)
      : id_(id),
        wait_s_(wait_s),
        world_filter_(std::move(world_filter)),
        log_(std::move(log)),
        node_(domain, "swarm-agent-" + std::to_string(id)),
        mission_r_(node_, dds::topic::kMission, dds::profile::kStateReader,
                   [this](idl::MissionAnnouncement&& m, const auto& info) { on_mission(std::move(m), info); }, wake()),
        status_r_(node_, dds::topic::kStatus, dds::profile::kStateReader,
                  [this](idl::Status&& s, const auto&) { on_status(std::move(s)); }, wake()),
        sensor_r_(node_, dds::topic::sensor(id), dds::profile::kStepReader,
                  [this](idl::SensorReading&& r, const auto& info) { on_reading(r, info); }, wake()),
        inbox_r_(node_, dds::topic::inbox(id), dds::profile::kStepReader,
                 [this](idl::Inbox&& b, const auto& info) { on_inbox(std::move(b), info); }, wake()),
        share_w_(node_, dds::topic::kShare, dds::profile::kStepWriter, wake()),
        command_w_(node_, dds::topic::kCommand, dds::profile::kStepWriter, wake()),
        status_w_(node_, dds::topic::kStatus, dds::profile::kStateWriter, wake()) {}

  ~AgentNode() { node_.close(); }  // no callback may run while the members go away

  void stop() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    cv_.notify_all();
  }

  int run();

 private:
  std::function<void()> wake() {
    return [this] {
      { std::lock_guard<std::mutex> lock(m_); }
      cv_.notify_all();
    };
  }

  void on_mission(idl::MissionAnnouncement&& m, const eprosima::fastdds::dds::SampleInfo& info) {
    {
      std::lock_guard<std::mutex> lock(m_);
      if (!mission_ && (world_filter_.empty() || m.world_id() == world_filter_)) {
        world_key_ = dds::participant_of(info);
        mission_ = std::move(m);
      } else if (!mission_ || m.world_id() != mission_->world_id()) {
        other_missions_.insert(m.world_id());
      }
    }
    cv_.notify_all();
  }
  /// Called with m_ held: true for samples written by our world's participant.
  bool from_our_world(const eprosima::fastdds::dds::SampleInfo& info) {
    if (world_key_ && dds::participant_of(info) == *world_key_) return true;
    ++foreign_samples_;
    return false;
  }
  void on_status(idl::Status&& s) {
    if (s.agent() != 0) return;  // other agents' READY
    {
      std::lock_guard<std::mutex> lock(m_);
      if (s.state() == dds::state::kDone) done_.push_back(std::move(s));
    }
    cv_.notify_all();
  }
  void on_reading(const idl::SensorReading& r, const eprosima::fastdds::dds::SampleInfo& info) {
    auto core = dds::from_idl(r);
    {
      std::lock_guard<std::mutex> lock(m_);
      if (!from_our_world(info)) return;
      last_sample_ = Clock::now();
      readings_[core.step] = std::move(core);
    }
    work_now();
  }
  void on_inbox(idl::Inbox&& b, const eprosima::fastdds::dds::SampleInfo& info) {
    // As dds::from_idl(const idl::Inbox&), but moving the maps instead of copying them.
    swarm::Inbox core;
    core.step = b.step();
    core.dst = b.dst();
    core.shares.reserve(b.shares().size());
    for (auto& s : b.shares()) core.shares.push_back(dds::from_idl(std::move(s)));
    {
      std::lock_guard<std::mutex> lock(m_);
      if (!from_our_world(info)) return;
      last_sample_ = Clock::now();
      inboxes_[core.step] = std::move(core);
    }
    work_now();
  }

  /// Runs the step work in the calling (DDS listener) thread: handing each sample to the
  /// main thread cost two context switches, and on this VM those dominated a step. Before
  /// the step loop starts (no Agent yet) the sample waits for the main thread.
  void work_now() {
    std::lock_guard<std::mutex> work(work_m_);
    std::unique_lock<std::mutex> lock(m_);
    if (!agent_ || exit_code_ || stop_ || quit_) return;  // no step once run() is leaving
    int rc = -1;
    try {
      rc = step_work(lock);
    } catch (const std::exception& e) {  // must not escape into a Fast DDS thread
      if (!lock.owns_lock()) lock.lock();
      log_->error("step failed: {}", e.what());
      rc = kExitFailure;
    }
    if (rc >= 0) {
      exit_code_ = rc;
      lock.unlock();
      cv_.notify_all();
    }
  }
  /// Declared first in run(): on any return it waits out a step in flight and stops the
  /// listener threads from starting another, before the DDS entities go away.
  struct QuitOnReturn {
    AgentNode& node;
    ~QuitOnReturn() {
      std::lock_guard<std::mutex> work(node.work_m_);
      std::lock_guard<std::mutex> lock(node.m_);
      node.quit_ = true;
    }
  };
  /// Senses the newest reading and acts on the inbox of the step sensed, whichever is
  /// there. Called with work_m_ and m_ held (m_ is released around the Agent calls).
  /// Returns an exit code on a fatal error, else -1.
  int step_work(std::unique_lock<std::mutex>& lock);

  /// Our readers and writers matched those of our world's participant (m_ held).
  bool matched() const {
    const auto& w = *world_key_;
    return sensor_r_.matched_with(w) && inbox_r_.matched_with(w) && share_w_.matched_with(w) &&
           command_w_.matched_with(w) && mission_r_.matched_with(w);
  }
  void announce(const char* state, std::uint32_t step, const std::string& detail = {}) {
    idl::Status s;
    s.agent(static_cast<std::uint32_t>(id_));
    s.state(state);
    s.step(step);
    s.mission_hash(mission_hash_);
    s.world_id(world_id_);
    s.detail(detail);
    if (!status_w_.write(s)) log_->warn("could not publish status {}", state);
  }
  void warn_once(const std::string& key, const std::string& msg) {
    if (warned_.insert(key).second) log_->warn("{} (logged once)", msg);
  }

  int id_;
  double wait_s_;
  std::string world_filter_;  // --world-id: accept only this world's mission ("" = the first)
  std::shared_ptr<spdlog::logger> log_;

  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::optional<idl::MissionAnnouncement> mission_;
  std::optional<dds::ParticipantKey> world_key_;  // the participant that published it
  std::uint64_t foreign_samples_ = 0, foreign_logged_ = 0;
  std::set<std::string> other_missions_;
  std::vector<idl::Status> done_;
  std::map<std::uint32_t, swarm::SensorReading> readings_;
  std::map<std::uint32_t, swarm::Inbox> inboxes_;
  Clock::time_point last_sample_ = Clock::now();

  std::mutex work_m_;  // serialises step_work between the listener threads and run(); taken before m_
  std::unique_ptr<swarm::Agent> agent_;  // set when the step loop starts
  std::optional<int> exit_code_;         // a fatal error in step_work
  bool quit_ = false;                    // run() is returning: no more step work
  std::int64_t sensed_ = -1;  // last step sensed
  std::int64_t acted_ = -1;   // last step acted
  std::atomic<std::uint64_t> steps_ = 0;

  std::string mission_hash_, world_id_;
  std::set<std::string> warned_;

  // DDS entities last: constructed after the state their callbacks touch.
  dds::Node node_;
  dds::Reader<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType> mission_r_;
  dds::Reader<idl::Status, idl::StatusPubSubType> status_r_;
  dds::Reader<idl::SensorReading, idl::SensorReadingPubSubType> sensor_r_;
  dds::Reader<idl::Inbox, idl::InboxPubSubType> inbox_r_;
  dds::Writer<idl::Share, idl::SharePubSubType> share_w_;
  dds::Writer<idl::Command, idl::CommandPubSubType> command_w_;
  dds::Writer<idl::Status, idl::StatusPubSubType> status_w_;
};

int AgentNode::step_work(std::unique_lock<std::mutex>& lock) {
  // Newest reading first; older unprocessed ones are stale.
  if (!readings_.empty()) {
    auto newest = std::prev(readings_.end());
    swarm::SensorReading reading = std::move(newest->second);
    readings_.clear();
    if (static_cast<std::int64_t>(reading.step) <= sensed_) {
      warn_once("old_reading", "ignoring a reading for an old step " + std::to_string(reading.step));
    } else if (reading.agent != static_cast<std::uint32_t>(id_)) {
      warn_once("reading_id", "ignoring a reading for agent " + std::to_string(reading.agent));
    } else {
      lock.unlock();
      if (sensed_ >= 0 && static_cast<std::int64_t>(reading.step) != sensed_ + 1)
        log_->warn("step {} follows step {}: missed steps in between", reading.step, sensed_);
      swarm::Share share;
      try {
        share = agent_->sense(reading);
      } catch (const std::exception& e) {
        log_->error("sense failed at step {}: {}", reading.step, e.what());
        lock.lock();
        return kExitFailure;
      }
      auto msg = dds::to_idl(share);
      if (!share_w_.write(msg)) log_->warn("could not publish the share of step {}", reading.step);
      lock.lock();
      sensed_ = reading.step;
    }
  }
  // Drop inboxes for steps already handled or older than the last reading.
  for (auto it = inboxes_.begin(); it != inboxes_.end();) {
    const auto step = static_cast<std::int64_t>(it->first);
    if (step < sensed_ || step <= acted_) {
      warn_once("old_inbox", "ignoring an inbox for an old step " + std::to_string(step));
      it = inboxes_.erase(it);
    } else {
      ++it;
    }
  }
  if (auto it = inboxes_.find(static_cast<std::uint32_t>(sensed_)); sensed_ >= 0 && it != inboxes_.end()) {
    swarm::Inbox inbox = std::move(it->second);
    inboxes_.erase(it);
    if (inbox.dst != static_cast<std::uint32_t>(id_)) {
      warn_once("inbox_id", "ignoring an inbox for agent " + std::to_string(inbox.dst));
    } else {
      lock.unlock();
      swarm::AgentOutput out;
      try {
        out = agent_->act(inbox);
      } catch (const std::exception& e) {
        log_->error("act failed at step {}: {}", inbox.step, e.what());
        lock.lock();
        return kExitFailure;
      }
      auto cmd = dds::to_idl(out);
      if (!command_w_.write(cmd)) log_->warn("could not publish the command of step {}", inbox.step);
      lock.lock();
      acted_ = inbox.step;
      ++steps_;
    }
  }
  return -1;
}

int AgentNode::run() {
  QuitOnReturn quit_on_return{*this};  // destroyed after `lock`, so m_ is free by then
  // 1. The mission (TRANSIENT_LOCAL: also when the world started first).
  std::unique_lock<std::mutex> lock(m_);
  const auto t0 = Clock::now();
  if (!cv_.wait_until(lock, t0 + std::chrono::duration<double>(wait_s_), [&] { return stop_ || mission_; })) {
    log_->error("no mission on {} within {} s: is swarm-world running on domain {}?", dds::topic::kMission, wait_s_,
                node_.domain());
    return kExitFailure;
  }
  if (stop_) return kExitInterrupted;
  const idl::MissionAnnouncement mission = *mission_;
  lock.unlock();

  swarm::MissionConfig cfg;
  try {
    cfg = swarm::load_mission_yaml(mission.config_yaml(), dds::topic::kMission);
  } catch (const swarm::ConfigError& e) {
    log_->error("mission rejected: {}", e.what());
    return kExitBadInput;
  }
  mission_hash_ = swarm::text_hash(mission.config_yaml());
  world_id_ = mission.world_id();
  if (id_ > cfg.team.size) {
    log_->error("--id {} is not in this mission's team (team.size = {})", id_, cfg.team.size);
    return kExitBadInput;
  }
  if (mission_hash_ != mission.mission_hash())
    log_->warn("mission hash mismatch: computed {}, announced {}", mission_hash_, mission.mission_hash());
  log_->info("mission '{}' seed {} from world {}: team of {}, {} x {} cells", cfg.name, cfg.seed, world_id_,
             cfg.team.size, cfg.grid.cells_x, cfg.grid.cells_y);
  auto agent = std::make_unique<swarm::Agent>(cfg, id_);

  // 2. Handshake: READY only once our readers and writers matched the world's.
  lock.lock();
  if (!cv_.wait_until(lock, Clock::now() + std::chrono::duration<double>(wait_s_),
                      [&] { return stop_ || matched(); })) {
    const auto& w = *world_key_;
    log_->error("the world's endpoints did not match within {} s (sensor {}, inbox {}, share {}, command {}, "
                "mission {})",
                wait_s_, sensor_r_.matched_with(w), inbox_r_.matched_with(w), share_w_.matched_with(w),
                command_w_.matched_with(w), mission_r_.matched_with(w));
    return kExitFailure;
  }
  if (stop_) return kExitInterrupted;
  lock.unlock();
  announce(dds::state::kReady, 0);
  log_->info("READY (matched the world's endpoints in {:.2f} s)", seconds_since(t0));

  // 3. The step loop.
  const double reannounce_s = std::max(1.0, 2 * cfg.runtime.step_timeout_s);
  const double idle_s = std::max(wait_s_, 20 * cfg.runtime.step_timeout_s);
  auto last_announce = Clock::now();
  {
    std::lock_guard<std::mutex> work(work_m_);
    lock.lock();
    agent_ = std::move(agent);  // from now on the listener threads do the step work
  }
  last_sample_ = Clock::now();
  for (;;) {
    cv_.wait_until(lock, Clock::now() + std::chrono::milliseconds(500), [&] {
      return stop_ || exit_code_ || !done_.empty() || !readings_.empty() ||
             inboxes_.count(static_cast<std::uint32_t>(sensed_)) || !other_missions_.empty() ||
             !mission_r_.matched_with(*world_key_);
    });
    if (exit_code_) return *exit_code_;
    if (stop_) {
      const auto sensed = sensed_;
      lock.unlock();
      log_->info("stopped by signal after {} steps", steps_.load());
      announce(dds::state::kStopping, static_cast<std::uint32_t>(std::max<std::int64_t>(sensed, 0)));
      status_w_.wait_acked(1.0);
      return kExitInterrupted;
    }
    for (const auto& d : done_)
      if (d.world_id() == world_id_) {
        const std::string detail = d.detail();
        const auto done_step = d.step();
        quit_ = true;  // the mission is over: no step work from here on
        lock.unlock();
        log_->info("mission DONE at step {}: {} ({} steps flown by this agent)", done_step, detail, steps_.load());
        // Same meaning as the world's exit code: finished (complete or step limit) is
        // success, an interrupted mission 130, any other abort a failure.
        if (detail.rfind("complete", 0) == 0 || detail.rfind("step_limit", 0) == 0) return kExitOk;
        if (detail.find("interrupted") != std::string::npos) return kExitInterrupted;
        return kExitFailure;
      }
    done_.clear();
    for (const auto& w : other_missions_) warn_once("mission:" + w, "ignoring a mission from another world " + w);
    other_missions_.clear();
    if (foreign_samples_ != foreign_logged_) {
      if (foreign_logged_ == 0)
        log_->warn("ignoring readings/inboxes written by a participant other than our world (another mission on "
                   "this domain?); logged once");
      foreign_logged_ = foreign_samples_;
    }
    if (!mission_r_.matched_with(*world_key_)) {
      lock.unlock();
      log_->error("the world disappeared (its mission writer is gone) without announcing DONE");
      return kExitFailure;
    }

    // Samples that came before the loop started (normally the listener threads do this).
    lock.unlock();
    {
      std::lock_guard<std::mutex> work(work_m_);
      lock.lock();
      if (!exit_code_)
        if (const int rc = step_work(lock); rc >= 0) exit_code_ = rc;
    }
    if (exit_code_) return *exit_code_;

    // Quiet for a while: say READY again (a LOST agent rejoins this way); quiet for
    // much longer: the world is gone or stuck.
    const double quiet = seconds_since(last_sample_);
    if (quiet > idle_s) {
      lock.unlock();
      log_->error("no message from the world for {:.0f} s and no DONE: giving up", quiet);
      return kExitFailure;
    }
    if (quiet > reannounce_s && seconds_since(last_announce) > reannounce_s) {
      const auto sensed = sensed_;
      lock.unlock();
      announce(dds::state::kReady, static_cast<std::uint32_t>(std::max<std::int64_t>(sensed, 0)));
      last_announce = Clock::now();
      lock.lock();
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm-agent: one UAV of a swarmsearch mission, as its own DDS process"};
  int id = 0;
  int domain_cli = -1;
  std::string log_dir;
  double wait_s = 120;
  app.add_option("--id", id, "agent id, 1..team.size")->required()->check(CLI::PositiveNumber);
  app.add_option("--domain", domain_cli, "DDS domain id 0..232 (default $SWARM_DOMAIN_ID or 42)");
  app.add_option("--log-dir", log_dir, "also log to DIR/agent-<id>.log");
  std::string world_filter;
  app.add_option("--world-id", world_filter,
                 "accept only the mission of the swarm-world started with this --world-id (default: the first)");
  app.add_option("--wait-timeout", wait_s, "seconds to wait for the mission / the world before giving up")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }

  int domain = 0;
  try {
    domain = swarm::dds::resolve_domain(domain_cli);
  } catch (const std::invalid_argument& e) {
    std::cerr << "swarm-agent: " << e.what() << "\n";
    return kExitBadInput;
  }

  std::vector<spdlog::sink_ptr> sinks{std::make_shared<spdlog::sinks::stdout_color_sink_mt>()};
  try {
    if (!log_dir.empty()) {
      std::filesystem::create_directories(log_dir);
      sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(
          (std::filesystem::path(log_dir) / ("agent-" + std::to_string(id) + ".log")).string(), true));
    }
  } catch (const std::exception& e) {
    std::cerr << "swarm-agent: cannot open the log in " << log_dir << ": " << e.what() << "\n";
    return kExitFailure;
  }
  auto log = std::make_shared<spdlog::logger>("agent-" + std::to_string(id), sinks.begin(), sinks.end());
  log->set_pattern("[%H:%M:%S.%e] [%n] [%l] %v");
  log->flush_on(spdlog::level::info);

  // Keep freed map-sized buffers in the heap instead of trimming and faulting them in
  // again every step (docs/PERFORMANCE.md, "Allocator churn"): each step allocates and
  // frees several maps (inboxes of N - 1 shares, telemetry, eta).
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  mallopt(M_TOP_PAD, 64 << 20);
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  // Before any DDS thread exists, so every thread inherits the blocked signals.
  swarm::dds::SignalWatcher signals(nullptr);
  try {
    log->info("starting on domain {} ({})", domain, swarm::dds::load_qos_profiles());
    AgentNode node(id, domain, wait_s, world_filter, log);
    signals.set_handler([&node, log](int sig) {
      log->info("signal {}: stopping", sig);
      node.stop();
    });
    const int rc = node.run();
    log->info("exit {}: peak resident memory VmHWM {}", rc, proc_status("VmHWM"));
    signals.set_handler(nullptr);
    return rc;
  } catch (const std::exception& e) {
    signals.set_handler(nullptr);
    log->error("{}", e.what());
    return kExitFailure;
  }
}
