// swarm-world: the world process of the distributed system. A thin DDS shell around
// swarm::LockstepCoordinator (world/lockstep.hpp), which holds the step protocol: this
// file creates the entities, feeds samples in, publishes what comes out, paces the loop
// and writes the run folder exactly as swarm-sim does.
#include <CLI/CLI.hpp>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <iostream>
#include <memory>
#include <mutex>

#include "dds/convert.hpp"
#include "dds/discovery.hpp"
#include "dds/options.hpp"
#include "dds/security.hpp"
#include "dds/participant.hpp"
#include "dds/signals.hpp"
#include "lockstep.hpp"
#include "process.hpp"
#include "recorder.hpp"
#include "run_options.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace {

namespace wire = swarm::dds;  // the DDS side: participant, topics, conversions
namespace idl = swarm::idl;
constexpr double kCheckpointS = 0.1;  // run folder on disk at least this often (s of wall clock)
// create_sensor_writers() waits at most this long (or half --wait-timeout), and this long
// after the last share writer matched (swarm::SensorWriterTiming).
constexpr double kSensorWritersLatestS = 10, kSensorWritersQuietS = 1;

class WorldShell {
 public:
  WorldShell(swarm::World& world, int domain, const std::string& world_id, swarm::LockstepCoordinator::Options opt,
             int wait_observers, std::shared_ptr<spdlog::logger> log)
      : log_(std::move(log)),
        wait_observers_(wait_observers),
        world_(world),
        coord_(world, world_id, opt, [this](int id, const swarm::PeerKey& k) { return matched(id, k); }),
        partition_(wire::mission_partition(world_id)),
        // Room for eight steps of relays (one sample of N float maps each; an agent queues
        // up to eight steps) in shared memory.
        participant_(domain, "swarm-world",
                     8 * static_cast<std::size_t>(world.config().team.size) * world.grid().cell_count() *
                             sizeof(float) + (1u << 20),
                     swarm::bounds_of(world.config())),
        mission_w_(participant_, wire::topic::kMission, wire::profile::kStateWriter, "", wake()),
        status_w_(participant_, wire::topic::kStatus, wire::profile::kStateWriter, partition_, wake()),
        truth_w_(participant_, wire::topic::kGroundTruth, wire::profile::kTruthWriter, partition_, wake()),
        relay_w_(participant_, wire::topic::kRelay, wire::profile::kStepWriter, partition_, wake()) {
    // The per-agent sensor writers come later (create_sensor_writers). Readers last: their
    // callbacks use everything above. Decoding and conversion run outside m_; the
    // coordinator only under it (the loop thread uses it too).
    share_r_ = std::make_unique<ShareReader>(participant_, wire::topic::kShare, wire::profile::kStepReader, partition_,
        [this](idl::Share&& s, const auto& info) {
          const auto bytes = idl::Share::getCdrSerializedSize(s);
          auto msg = wire::from_idl(std::move(s));
          std::lock_guard<std::mutex> lock(m_);
          admitted(coord_.on_share(wire::participant_of(info), std::move(msg), bytes));
        }, wake(), undecodable(swarm::MessageKind::Share));
    command_r_ = std::make_unique<CommandReader>(participant_, wire::topic::kCommand, wire::profile::kStepReader,
        partition_, [this](idl::Command&& c, const auto& info) {
          const auto bytes = idl::Command::getCdrSerializedSize(c);
          auto msg = wire::from_idl(std::move(c));
          std::lock_guard<std::mutex> lock(m_);
          admitted(coord_.on_command(wire::participant_of(info), std::move(msg), bytes));
        }, wake(), undecodable(swarm::MessageKind::Command));
    status_r_ = std::make_unique<StatusReader>(participant_, wire::topic::kStatus, wire::profile::kStateReader, partition_,
        [this](idl::Status&& s, const auto& info) { on_status(s, wire::participant_of(info)); }, wake(),
        undecodable(swarm::MessageKind::Status));
  }
  ~WorldShell() { participant_.close(); }  // no callback may run while the members go away

  void stop() {
    { std::lock_guard<std::mutex> lock(m_); stop_ = true; }
    cv_.notify_all();
  }
  bool stopped() { std::lock_guard<std::mutex> lock(m_); return stop_; }

  /// The handshake, the lock-step loop until the mission ends or stop(), the finished run
  /// folder, then DONE. `t0`: when the process started the mission (wall_time_s).
  void run(swarm::RunRecorder& recorder, swarm::ProgressLine& progress, double t0_wall) {
    auto announcement = wire::to_idl(coord_.announcement());
    if (!mission_w_.write(announcement)) throw wire::DdsError("cannot publish the mission");
    publish(coord_.waiting_status());
    log_->info("mission {} published (world {}); waiting for {} agents", coord_.announcement().mission_hash,
               coord_.world_id(), coord_.announcement().team_size);
    std::unique_lock<std::mutex> lock(m_);
    const double t0 = swarm::now_s();
    create_sensor_writers(lock, t0);
    cv_.wait_until(lock, swarm::at_s(t0 + coord_.options().wait_timeout_s), [&] { return stop_ || coord_.ready_to_start(); });
    const double handshake_s = swarm::now_s() - t0;  // discovery (and authentication) of every agent
    if (stop_) coord_.abort("interrupted");
    else if (!coord_.ready_to_start()) coord_.fail_handshake(handshake_s);
    else log_->info("all {} agents READY after {:.2f} s", coord_.announcement().team_size, handshake_s);
    if (!coord_.done() && wait_observers_ > 0) await_observers(lock, t0);
    handshake_s_ = handshake_s;
    if (!coord_.done()) {
      const auto running = coord_.start(swarm::now_s());
      lock.unlock();  // our own status reader gets the sample in this thread, and takes m_
      publish(running);
      lock.lock();
    }
    const double t_start = swarm::now_s();
    double last_checkpoint = t_start;
    while (!coord_.done()) {
      const double t = swarm::now_s(), start_at = coord_.next_step_at(t);
      if (start_at > t) cv_.wait_until(lock, swarm::at_s(start_at), [&] { return stop_; });
      if (stop_) { coord_.abort("interrupted"); break; }
      phases_.restart(swarm::now_s());
      auto start = coord_.begin_step(swarm::now_s());
      if (start.idle) { cv_.wait_for(lock, std::chrono::milliseconds(100)); continue; }
      lock.unlock();
      for (auto& r : start.readings) write(*sensor_w_[r.agent - 1], wire::to_idl(std::move(r)));
      lock.lock();
      phases_.lap(0, swarm::now_s());
      if (!await_phase(lock)) break;
      phases_.lap(1, swarm::now_s());
      auto relay = coord_.relay(swarm::now_s());
      phases_.lap(2, swarm::now_s());
      lock.unlock();
      // One sample for everyone: each share once, and which of them each agent may fuse.
      write(relay_w_, wire::to_idl(std::move(relay)));
      lock.lock();
      phases_.lap(3, swarm::now_s());
      if (!await_phase(lock)) break;
      phases_.lap(4, swarm::now_s());
      const swarm::StepRecord rec = coord_.finish(swarm::now_s());
      auto truth = wire::to_idl(rec, coord_.target_states());
      coord_.summarize_rejections(swarm::now_s());
      auto notices = coord_.take_notices();
      lock.unlock();
      swarm::log_notices(*log_, notices);
      recorder.record(rec);
      // A crash loses at most kCheckpointS of steps (launch/tools/finish_crashed.py).
      if (const double t_now = swarm::now_s(); t_now - last_checkpoint >= kCheckpointS) {
        recorder.checkpoint();
        last_checkpoint = t_now;
      }
      truth_w_.write(truth);
      progress.update(rec.metrics);
      lock.lock();
      phases_.lap(5, swarm::now_s());
      ++steps_;
    }
    const double wall = swarm::now_s() - t_start;
    lock.unlock();  // oversize drops still in Fast DDS's log queue reach the coordinator, under m_
    wire::flush_oversize_drops();
    lock.lock();
    auto done = coord_.done_status();
    coord_.summarize_rejections(swarm::now_s());
    auto notices = coord_.take_notices();
    auto& extra = recorder.summary().extra;
    const double steps = std::max<std::uint64_t>(steps_, 1);
    extra["steps_per_s"] = wall > 0 ? steps_ / wall : 0;
    extra["payload_bytes_to_agents_per_step"] = bytes_out_ / steps;
    extra["payload_bytes_from_agents_per_step"] = coord_.bytes_in() / steps;
    phases_.write(extra, "phase_ms_per_step", steps);
    extra["wall_time_s"] = swarm::now_s() - t0_wall;
    extra["handshake_s"] = handshake_s_;
    extra["peak_rss_kb"] = static_cast<double>(swarm::peak_rss_kb());
    // Remote writers matched at once by the world's readers (capped in swarm_qos.xml).
    extra["peak_matched_writers.share"] = share_r_->matched_peak();
    extra["peak_matched_writers.command"] = command_r_->matched_peak();
    extra["peak_matched_writers.status"] = status_r_->matched_peak();
    // The run folder is final before DONE: whatever happens while the agents leave
    // (a transport fault at teardown), the mission's results are on disk.
    recorder.finish(swarm::to_string(world_.status()), world_.abort_reason(), coord_.rejections());
    lock.unlock();
    progress.finish();
    swarm::log_notices(*log_, notices);
    publish(done);
    lock.lock();
    if (!cv_.wait_for(lock, std::chrono::seconds(3), [&] { return coord_.done_acknowledged(); }))
      log_->warn("not every agent acknowledged DONE within 3 s");
  }

 private:
  using SensorWriter = wire::Writer<idl::SensorReading, idl::SensorReadingPubSubType>;
  using ShareReader = wire::Reader<idl::Share, idl::SharePubSubType>;
  using CommandReader = wire::Reader<idl::Command, idl::CommandPubSubType>;
  using StatusReader = wire::Reader<idl::Status, idl::StatusPubSubType>;

  std::function<void()> wake() {
    return [this] { { std::lock_guard<std::mutex> lock(m_); } cv_.notify_all(); };
  }
  bool matched(int id, const swarm::PeerKey& k) const {
    return static_cast<std::size_t>(id) <= sensor_w_.size() && sensor_w_[id - 1]->matched_with(k) &&
           relay_w_.matched_with(k) &&
           share_r_->matched_with(k) &&
           command_r_->matched_with(k);
  }
  /// Samples the transport refused before decoding them: counted by the coordinator.
  wire::Reader<idl::Share, idl::SharePubSubType>::RefusalHandler undecodable(swarm::MessageKind kind) {
    return [this, kind](swarm::RejectReason why, std::uint32_t n) {
      std::lock_guard<std::mutex> lock(m_);
      coord_.on_undecodable(kind, why, n);
    };
  }
  /// The per-agent sensor writers, once the agents have joined (swarm::SensorWriterTiming:
  /// at N = 64 the writers that existed when the agents joined cost N^2 x 64 discovery
  /// messages, half of the start-up; docs/PERFORMANCE.md "Lazy sensor writers").
  void create_sensor_writers(std::unique_lock<std::mutex>& lock, double t0) {
    const int n = coord_.announcement().team_size;
    const double latest = t0 + std::min(coord_.options().wait_timeout_s / 2, kSensorWritersLatestS);
    swarm::SensorWriterTiming timing(n, t0, latest, kSensorWritersQuietS);
    int matched = share_r_->matched();
    while (!stop_ && !timing.due(matched, swarm::now_s())) {
      cv_.wait_until(lock, swarm::at_s(timing.next_check()));
      matched = share_r_->matched();
    }
    if (stop_) return;
    lock.unlock();
    std::vector<std::unique_ptr<SensorWriter>> writers;
    for (int id = 1; id <= n; ++id)
      writers.push_back(std::make_unique<SensorWriter>(participant_, wire::topic::sensor(id), wire::profile::kStepWriter,
                                                       partition_, wake()));
    lock.lock();
    sensor_w_ = std::move(writers);  // matched() reads it under m_
    log_->info("sensor writers created after {:.2f} s ({} of {} agents' share writers matched)", swarm::now_s() - t0,
               matched, n);
  }
  /// --wait-observers: up to the rest of --wait-timeout for that many ground-truth readers
  /// (swarm/ground_truth is VOLATILE: a reader matched after step k never gets step k).
  void await_observers(std::unique_lock<std::mutex>& lock, double t0) {
    log_->info("waiting for {} ground-truth observer(s)", wait_observers_);
    const bool seen = cv_.wait_until(lock, swarm::at_s(t0 + coord_.options().wait_timeout_s),
                                     [&] { return stop_ || truth_w_.matched() >= wait_observers_; });
    if (stop_) return coord_.abort("interrupted");
    if (seen) log_->info("{} observer(s) matched after {:.2f} s", truth_w_.matched(), swarm::now_s() - t0);
    else log_->warn("only {} of {} observer(s) matched within --wait-timeout {} s: starting without the others",
                    truth_w_.matched(), wait_observers_, coord_.options().wait_timeout_s);
  }
  void admitted(const swarm::Admission& a) {
    if (a.phase_complete) cv_.notify_all();  // one wake-up per phase, not per sample
  }
  void on_status(const idl::Status& s, const swarm::PeerKey& from) {
    swarm::StatusMessage msg;
    std::lock_guard<std::mutex> lock(m_);
    if (!wire::from_idl(s, msg)) return coord_.on_malformed(swarm::MessageKind::Status, s.agent(), from,
                                                           swarm::RejectReason::BadState);
    if (coord_.on_status(from, msg, swarm::now_s())) cv_.notify_all();
  }
  /// Waits for the phase's samples or its deadline; false when stopped (the mission is aborted).
  bool await_phase(std::unique_lock<std::mutex>& lock) {
    cv_.wait_until(lock, swarm::at_s(coord_.deadline()), [&] { return stop_ || coord_.phase_complete(); });
    if (stop_) coord_.abort("interrupted");
    return !stop_;
  }
  template <class W, class T>
  void write(W& w, T&& msg) {
    bytes_out_ += std::decay_t<T>::getCdrSerializedSize(msg);
    if (!w.write(msg)) log_->warn("could not publish a sample on {}", w.get()->get_topic()->get_name());
  }
  void publish(const swarm::StatusMessage& s) {
    auto msg = wire::to_idl(s);
    if (!status_w_.write(msg)) log_->warn("could not publish status {}", msg.state());
  }

  std::shared_ptr<spdlog::logger> log_;
  int wait_observers_ = 0;
  std::mutex m_;
  std::condition_variable cv_;
  bool stop_ = false;
  swarm::World& world_;  // its status and abort reason close the run folder; guarded by m_
  swarm::LockstepCoordinator coord_;  // guarded by m_
  std::string partition_;
  std::uint64_t bytes_out_ = 0, steps_ = 0;
  double handshake_s_ = 0;  // until every agent was READY and matched (or the handshake ended)
  swarm::PhaseClock phases_{{"readings", "wait_shares", "relay", "inboxes", "wait_commands", "finish"}, 0};

  // DDS entities last: constructed after, closed before, the state their callbacks touch.
  wire::Participant participant_;
  wire::Writer<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType> mission_w_;
  wire::Writer<idl::Status, idl::StatusPubSubType> status_w_;
  wire::Writer<idl::GroundTruth, idl::GroundTruthPubSubType> truth_w_;
  wire::Writer<idl::Relay, idl::RelayPubSubType> relay_w_;
  std::vector<std::unique_ptr<SensorWriter>> sensor_w_;  // by id - 1; set once, under m_, before step 0
  std::unique_ptr<ShareReader> share_r_;
  std::unique_ptr<CommandReader> command_r_;
  std::unique_ptr<StatusReader> status_r_;
};

}  // namespace

int main(int argc, char** argv) {
  swarm::RunOptions opt;
  CLI::App app{"swarm-world: the world process of a distributed swarmsearch mission over DDS"};
  swarm::add_run_options(app, opt, "swarm-world");
  opt.agent_files_allowed = true;
  wire::DdsOptions dds_opt;  // --wait-timeout default 60 s
  wire::add_dds_options(app, dds_opt, "this world's id, 1..64 of [A-Za-z0-9._-] (default host-pid-time); it names "
                        "the mission's DDS partition, and agents started with the same --world-id accept only this world",
                        "seconds to wait for every agent's READY (and for a rejoin when every agent is lost) before failing");
  int wait_observers = 0;
  app.add_option("--wait-observers", wait_observers,
                 "before step 0, wait (within --wait-timeout) until this many readers of swarm/ground_truth matched, "
                 "so that observers started with the mission miss no step (default 0)")
      ->check(CLI::NonNegativeNumber);
  bool print_plan = false;
  app.add_flag("--print-plan", print_plan, "print 'team_size N' and 'run_dir DIR' and exit (launch/run_mission.sh)");
  CLI11_PARSE_OR_BAD_INPUT(app, argc, argv);

  swarm::MissionConfig cfg;
  int domain = 0;
  try {
    cfg = swarm::resolve_run_options(opt);
    domain = wire::resolve_dds_options(dds_opt, "world");
    if (dds_opt.world_id.empty()) dds_opt.world_id = swarm::make_world_id();
  } catch (const std::exception& e) {
    std::cerr << "swarm-world: " << e.what() << "\n";
    return swarm::kExitBadInput;
  }
  if (opt.check) return swarm::kExitComplete;
  if (print_plan) {
    std::cout << "team_size " << cfg.team.size << "\nrun_dir " << opt.out_dir << "\n";
    return 0;
  }
  swarm::tune_allocator();
  wire::SignalWatcher signals(nullptr);  // before any DDS thread exists: they inherit the blocked signals
  std::shared_ptr<spdlog::logger> log;
  try {
    swarm::World world(cfg);
    swarm::RunRecorder recorder(opt.out_dir, world.config(), world.resolved(), swarm::make_provenance(world.config()));
    world.record_frames(recorder.records_frames());
    log = swarm::make_logger("world", recorder.dir() / "world.log", false, opt.quiet);
    log->info("scenario {} seed {}: {} agents, domain {}, {} mode, QoS {}, discovery {}", cfg.name, cfg.seed,
              cfg.team.size, domain, cfg.runtime.realtime ? "realtime" : "lockstep", wire::load_qos_profiles(),
              wire::process_discovery_name());
    if (const auto c = wire::process_credentials()) log->info("DDS Security on: credentials {}", c->certificate.string());
    const double pace = cfg.runtime.realtime ? std::max(cfg.time.dt_s, opt.pace_s) : opt.pace_s;
    WorldShell shell(world, domain, dds_opt.world_id, {dds_opt.wait_s, pace}, wait_observers, log);
    signals.set_handler([&shell, log](int sig) {
      log->warn("signal {}: stopping (the run folder is still written)", sig);
      shell.stop();
    });
    swarm::ProgressLine progress(opt.quiet, world.resolved().targets.size());
    shell.run(recorder, progress, swarm::now_s());
    const double wall = recorder.summary().extra["wall_time_s"];
    log->info("mission {} after {} steps, wall {:.2f} s", swarm::to_string(world.status()), world.step(), wall);
    if (!opt.quiet) swarm::print_summary(recorder.summary(), wall, opt.out_dir);
    signals.set_handler(nullptr);
    if (shell.stopped()) return swarm::kExitInterrupted;
    // Aborted without a signal: the handshake timed out or every agent was lost.
    return world.status() == swarm::MissionStatus::Aborted ? swarm::kExitFailure : swarm::exit_code_for(world.status());
  } catch (const std::exception& e) {
    signals.set_handler(nullptr);
    const bool bad_input = dynamic_cast<const swarm::ConfigError*>(&e) != nullptr;
    if (log) log->error("{}", e.what());
    else std::cerr << "swarm-world: " << (bad_input ? "" : "error: ") << e.what() << "\n";
    return bad_input ? swarm::kExitBadInput : swarm::kExitFailure;
  }
}
