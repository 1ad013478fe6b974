// swarm-agent: one UAV as its own process. A thin DDS shell around swarm::StepDriver
// (agent/step_driver.hpp), which holds the agent's side of the step protocol: this file
// creates the entities (the mission reader first, the mission's step entities in its
// partition once a mission is accepted), feeds samples in and publishes what comes out.
// The step work runs in the DDS listener thread that delivered the sample: handing it to
// the main thread cost two context switches a step (docs/PERFORMANCE.md).
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>

#include <nlohmann/json.hpp>

#include "dds/convert.hpp"
#include "dds/options.hpp"
#include "dds/security.hpp"
#include "dds/participant.hpp"
#include "dds/signals.hpp"
#include "process.hpp"
#include "version.hpp"
#include "step_driver.hpp"
#include "swarm/exit_codes.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace {

namespace wire = swarm::dds;  // the DDS side: participant, topics, conversions
namespace idl = swarm::idl;
using Clock = std::chrono::steady_clock;

class AgentShell {
 public:
  AgentShell(int id, int domain, const std::string& world_filter, double wait_s, std::shared_ptr<spdlog::logger> log)
      : log_(std::move(log)),
        wait_s_(wait_s),
        participant_(domain, "swarm-agent-" + std::to_string(id)),
        driver_({id, participant_.key(), world_filter, wait_s}, swarm::now_s()) {
    mission_r_ = std::make_unique<MissionReader>(participant_, wire::topic::kMission, wire::profile::kStateReader, "",
        [this](idl::MissionAnnouncement&& m, const auto& info) {
          std::lock_guard<std::mutex> lock(m_);
          if (driver_.on_mission(wire::participant_of(info), wire::from_idl(m), swarm::now_s())) cv_.notify_all();
        }, wake(), undecodable(swarm::MessageKind::Mission));
  }
  ~AgentShell() { participant_.close(); }  // no callback may run while the members go away

  void stop() {
    { std::lock_guard<std::mutex> lock(m_); stop_ = true; }
    cv_.notify_all();
  }
  const swarm::StepDriver& driver() const { return driver_; }
  /// Seconds from DONE until the world's participant was gone; none if this agent left first.
  std::optional<double> world_left_after_done_s() const { return world_left_after_done_s_; }

  int run() {
    std::unique_lock<std::mutex> lock(m_);
    // 1. The mission (TRANSIENT_LOCAL: also when the world started first).
    while (driver_.state() == swarm::StepDriver::State::WaitingForMission) {
      if (auto rc = idle(lock, true)) return *rc;
    }
    // 2. The mission's entities, in its partition, their samples bounded by the mission;
    // READY once they matched the world's.
    participant_.set_bounds(swarm::bounds_of(driver_.config()));
    lock.unlock();
    create_step_entities(wire::mission_partition(driver_.world_id()));
    lock.lock();
    const double t0 = swarm::now_s();
    if (!cv_.wait_for(lock, std::chrono::duration<double>(wait_s_), [&] { return stop_ || matched(); })) {
      const auto& w = driver_.world();
      log_->error("the world's endpoints did not match within {} s (sensor {}, relay {}, share {}, command {})",
                  wait_s_, sensor_r_->matched_with(w), relay_r_->matched_with(w),
                  share_w_->matched_with(w), command_w_->matched_with(w));
      return swarm::kExitFailure;
    }
    if (stop_) return swarm::kExitInterrupted;
    const auto ready = driver_.ready(swarm::now_s());
    lock.unlock();  // our own status reader gets the sample in this thread, and takes m_
    publish(ready);
    log_->info("READY (matched the world's endpoints in {:.2f} s)", swarm::now_s() - t0);
    lock.lock();
    // 3. The steps run in the listener threads; here: DONE, signals, silence, a vanished world.
    for (;;)
      if (auto rc = idle(lock, mission_r_->matched_with(driver_.world()))) {
        if (driver_.state() == swarm::StepDriver::State::Finished) await_world_departure(lock);
        return *rc;
      }
  }

 private:
  using MissionReader = wire::Reader<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>;
  using StatusReader = wire::Reader<idl::Status, idl::StatusPubSubType>;
  using SensorReader = wire::Reader<idl::SensorReading, idl::SensorReadingPubSubType>;
  using RelayReader = wire::Reader<idl::Relay, idl::RelayPubSubType>;
  using ShareWriter = wire::Writer<idl::Share, idl::SharePubSubType>;
  using CommandWriter = wire::Writer<idl::Command, idl::CommandPubSubType>;
  using StatusWriter = wire::Writer<idl::Status, idl::StatusPubSubType>;

  std::function<void()> wake() {
    return [this] { { std::lock_guard<std::mutex> lock(m_); } cv_.notify_all(); };
  }
  /// Samples the transport refused before decoding them: counted by the driver.
  SensorReader::RefusalHandler undecodable(swarm::MessageKind kind) {
    return [this, kind](swarm::RejectReason why, std::uint32_t n) {
      std::lock_guard<std::mutex> lock(m_);
      driver_.on_undecodable(kind, why, n);
    };
  }
  void create_step_entities(const std::string& partition) {
    const int id = driver_.id();
    status_w_ = std::make_unique<StatusWriter>(participant_, wire::topic::kStatus, wire::profile::kStateWriter, partition);
    share_w_ = std::make_unique<ShareWriter>(participant_, wire::topic::kShare, wire::profile::kStepWriter, partition, wake());
    command_w_ = std::make_unique<CommandWriter>(participant_, wire::topic::kCommand, wire::profile::kStepWriter,
                                                 partition, wake());
    status_r_ = std::make_unique<StatusReader>(participant_, wire::topic::kStatus, wire::profile::kStateReader, partition,
        [this](idl::Status&& s, const auto& info) {
          swarm::StatusMessage msg;
          if (!wire::from_idl(s, msg)) return;  // not a state we know: not our world's DONE either
          std::lock_guard<std::mutex> lock(m_);
          // Only our world's status matters to the main thread (DONE): other agents'
          // states, and a flood of statuses, must not wake it.
          if (driver_.on_status(wire::participant_of(info), msg) == swarm::RejectReason::Ok && msg.agent == 0)
            cv_.notify_all();
        }, wake(), undecodable(swarm::MessageKind::Status));
    sensor_r_ = std::make_unique<SensorReader>(participant_, wire::topic::sensor(id), wire::profile::kStepReader, partition,
        [this](idl::SensorReading&& r, const auto& info) {
          auto core = wire::from_idl(std::move(r));
          std::lock_guard<std::mutex> lock(m_);
          if (driver_.on_reading(wire::participant_of(info), std::move(core), swarm::now_s()) == swarm::RejectReason::Ok) work();
        }, wake(), undecodable(swarm::MessageKind::Reading));
    relay_r_ = std::make_unique<RelayReader>(participant_, wire::topic::kRelay, wire::profile::kStepReader, partition,
        [this](idl::Relay&& r, const auto& info) {
          auto core = wire::from_idl(std::move(r));
          std::lock_guard<std::mutex> lock(m_);
          if (driver_.on_relay(wire::participant_of(info), std::move(core), swarm::now_s()) == swarm::RejectReason::Ok) work();
        }, wake(), undecodable(swarm::MessageKind::Relay));
  }
  /// Senses and acts on what arrived, publishing the share and the command (m_ held).
  void work() {
    if (stop_ || quit_) return;
    auto w = driver_.work();
    if (w.share) {
      auto msg = wire::to_idl(std::move(*w.share));
      if (!share_w_->write(msg)) log_->warn("could not publish the share of step {}", msg.step());
    }
    if (w.output) {
      auto msg = wire::to_idl(std::move(*w.output));
      if (!command_w_->write(msg)) log_->warn("could not publish the command of step {}", msg.step());
    }
    if (!w.share && !w.output) cv_.notify_all();  // perhaps a failure for the main thread to see
  }
  bool matched() const {
    const auto& w = driver_.world();
    return sensor_r_->matched_with(w) && relay_r_->matched_with(w) && share_w_->matched_with(w) &&
           command_w_->matched_with(w) && mission_r_->matched_with(w);
  }
  void publish(const swarm::StatusMessage& s) {
    auto msg = wire::to_idl(s);
    if (!status_w_->write(msg)) log_->warn("could not publish status {}", msg.state());
  }
  /// After DONE the world leaves first (it has every STOPPING within ~1 s): its participant
  /// then never sees the team's N participants leave at once. Fast DDS 2.9 asserts
  /// (PDP.cpp:1140, SIGABRT) when a remote participant's lease check runs on a proxy that
  /// another thread is removing, and N removals at once made that likely (docs/DDS.md
  /// "Teardown"). Bounded: a world that does not leave is not waited for longer.
  void await_world_departure(std::unique_lock<std::mutex>& lock) {
    const auto& w = driver_.world();
    const double t0 = swarm::now_s();
    if (cv_.wait_for(lock, std::chrono::duration<double>(kWorldDepartureWaitS),
                     [&] { return stop_ || !mission_r_->matched_with(w); }) && !stop_) {
      world_left_after_done_s_ = swarm::now_s() - t0;
      log_->info("the world left {:.3f} s after DONE", *world_left_after_done_s_);
    } else {
      log_->warn("the world was still there {} s after DONE: leaving first", kWorldDepartureWaitS);
    }
  }
  static constexpr double kWorldDepartureWaitS = 10;

  /// One turn of the main thread: waits up to 0.5 s, then asks the driver what to say and
  /// whether to exit. Returns the exit code once the process should exit (m_ held).
  std::optional<int> idle(std::unique_lock<std::mutex>& lock, bool world_present) {
    cv_.wait_for(lock, std::chrono::milliseconds(500));
    auto tick = driver_.tick(swarm::now_s(), world_present);
    swarm::log_notices(*log_, driver_.take_notices());
    if (stop_ && !tick.exit_code) {
      tick.announce = driver_.stopping("signal");
      tick.exit_code = swarm::kExitInterrupted;
      log_->info("stopped by signal after {} steps", driver_.steps());
    }
    if (tick.exit_code) quit_ = true;  // no step work from here on
    if (tick.announce && status_w_) {
      lock.unlock();
      publish(*tick.announce);
      if (tick.exit_code) status_w_->wait_acked(1.0);
      lock.lock();
    }
    return tick.exit_code;
  }

  std::shared_ptr<spdlog::logger> log_;
  double wait_s_;
  std::mutex m_;  // serialises the driver between the listener threads and the main thread
  std::condition_variable cv_;
  bool stop_ = false, quit_ = false;
  std::optional<double> world_left_after_done_s_;

  // The participant first (the driver needs its key); its close() in the destructor
  // stops every callback before the driver goes away.
  wire::Participant participant_;
  swarm::StepDriver driver_;
  std::unique_ptr<MissionReader> mission_r_;
  std::unique_ptr<StatusWriter> status_w_;
  std::unique_ptr<ShareWriter> share_w_;
  std::unique_ptr<CommandWriter> command_w_;
  std::unique_ptr<StatusReader> status_r_;
  std::unique_ptr<SensorReader> sensor_r_;
  std::unique_ptr<RelayReader> relay_r_;
};

/// DIR/agent-<id>.stats.json: what benchmarks and tests read instead of log lines.
void write_stats(const std::filesystem::path& file, const swarm::StepDriver& d, int rc,
                 std::optional<double> world_left_after_done_s) {
  nlohmann::json j = {{"agent", d.id()}, {"pid", getpid()}, {"exit_code", rc}, {"peak_rss_kb", swarm::peak_rss_kb()},
                      {"steps", d.steps()}, {"superseded_readings", d.superseded_readings()},
                      {"rejections", d.rejections()}};
  j["world_left_after_done_s"] = world_left_after_done_s ? nlohmann::json(*world_left_after_done_s) : nlohmann::json();
  std::ofstream(file) << j.dump(2) << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm-agent: one UAV of a swarmsearch mission, as its own DDS process"};
  int id = 0;
  std::string log_dir;
  wire::DdsOptions dds_opt;
  dds_opt.wait_s = 120;
  bool quiet = false;
  app.set_version_flag("--version", swarm::version_line("swarm-agent"),
                       "print the version, git revision, build type and Fast DDS version, and exit");
  app.add_option("--id", id, "agent id, 1..team.size")->required()->check(CLI::PositiveNumber);
  app.add_option("--log-dir", log_dir, "append the log to DIR/agent-<id>.log and write DIR/agent-<id>.stats.json");
  wire::add_dds_options(app, dds_opt,
                        "accept only the mission of the swarm-world started with this --world-id (default: the first)",
                        "seconds to wait for the mission / the world before giving up");
  app.add_flag("--quiet,-q", quiet, "log to the --log-dir file only: nothing on stderr unless an error");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : swarm::kExitBadInput;
  }
  int domain = 0;
  std::shared_ptr<spdlog::logger> log;
  const std::string name = "agent-" + std::to_string(id);
  try {
    domain = wire::resolve_dds_options(dds_opt, name);
    // Appended: a restarted agent must not erase the log of the process it replaces.
    log = swarm::make_logger(name, log_dir.empty() ? std::filesystem::path{} : std::filesystem::path(log_dir) /
                                                                                   (name + ".log"), true, quiet);
  } catch (const std::exception& e) {
    std::cerr << "swarm-agent: " << e.what() << "\n";
    return log ? swarm::kExitFailure : swarm::kExitBadInput;
  }
  swarm::tune_allocator();
  wire::SignalWatcher signals(nullptr);  // before any DDS thread exists: they inherit the blocked signals
  try {
    log->info("swarm-agent {} (pid {}) starting on domain {} ({})", id, getpid(), domain, wire::load_qos_profiles());
    if (const auto c = wire::process_credentials()) log->info("DDS Security on: credentials {}", c->certificate.string());
    AgentShell shell(id, domain, dds_opt.world_id, dds_opt.wait_s, log);
    signals.set_handler([&shell, log](int sig) {
      log->info("signal {}: stopping", sig);
      shell.stop();
    });
    const int rc = shell.run();
    signals.set_handler(nullptr);
    wire::flush_oversize_drops();  // the counts of write_stats complete
    log->info("exit {}: peak resident memory {} kB", rc, swarm::peak_rss_kb());
    if (!log_dir.empty()) write_stats(std::filesystem::path(log_dir) / (name + ".stats.json"), shell.driver(), rc,
                                      shell.world_left_after_done_s());
    return rc;
  } catch (const std::exception& e) {
    signals.set_handler(nullptr);
    log->error("{}", e.what());
    return swarm::kExitFailure;
  }
}
