// swarm-view: the live view in the browser (docs/VIEW.md).
//   swarm-view [--domain D] [--world-id ID]      a passive DDS observer of a distributed run
//   swarm-view --replay RUN_FOLDER [--speed X]   plays recording.mcap back (pause, step, seek)
//   swarm-view --replay RUN_FOLDER --dds [--domain D] [--speed X]   ... onto DDS instead, as a
//                                                world publishes it live (replay_dds.hpp)
// Both serve the page on http://127.0.0.1:PORT/ until SIGINT/SIGTERM. The observer only
// reads (swarm/mission, swarm/status, swarm/ground_truth, swarm/command): it writes
// nothing, so starting or stopping it never changes the mission (integration.view.*).
// It reads the maps of a replay from swarm/maps (docs/DDS.md "Replay onto DDS").
#include <CLI/CLI.hpp>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>

#include "assembler.hpp"
#include "dds/convert.hpp"
#include "dds/options.hpp"
#include "dds/participant.hpp"
#include "dds/signals.hpp"
#include "encode.hpp"
#include "feed.hpp"
#include "mcap_reader.hpp"
#include "mcap_recorder.hpp"
#include "process.hpp"
#include "replay_dds.hpp"
#include "run_options.hpp"
#include "server.hpp"
#include "view_recorder.hpp"
#include "swarm/exit_codes.hpp"
#include "swarm_idl/swarmPubSubTypes.h"
#include "version.hpp"

namespace {

namespace fs = std::filesystem;
namespace wire = swarm::dds;
namespace idl = swarm::idl;
namespace sv = swarm::view;

struct Options {
  std::string host = "127.0.0.1";
  int port = 8765;
  std::string url_file;
  bool quiet = false;
  // observer
  int domain = -1;
  std::string world_id;
  std::size_t keep_maps = 300;
  std::string secure_dir;  ///< --secure DIR: the observer's credentials ("": $SWARM_SECURE_DIR, else plain)
  std::string record;  // observe: write the frames seen into this MCAP file
  // replay
  std::string replay;
  double speed = 1;
  bool paused = false;
  bool dds = false;  // replay onto DDS instead of the browser
  int wait_observers = 0;
};

/// Stops the process's wait on SIGINT/SIGTERM.
struct Stopper {
  std::mutex m;
  std::condition_variable cv;
  bool stop = false;
  void request() {
    { std::lock_guard<std::mutex> l(m); stop = true; }
    cv.notify_all();
  }
};

/// Serves until a signal; prints the address (and writes --url-file).
int serve(sv::ViewFeed& feed, const Options& opt, Stopper& stopper, const std::function<void()>& while_serving = {}) {
  sv::ViewServer server(feed);
  int port = 0;
  try {
    port = server.start(opt.host, opt.port);
  } catch (const sv::BindError& e) {
    std::cerr << "swarm-view: error: " << e.what() << "\n";
    return swarm::kExitFailure;
  }
  if (!opt.url_file.empty()) sv::write_url_file(opt.url_file, server.url(), port);
  if (!opt.quiet) std::cerr << "swarm-view: " << feed.info().mode << " view at " << server.url() << " (Ctrl-C to stop)\n";
  if (while_serving) while_serving();
  std::unique_lock<std::mutex> l(stopper.m);
  stopper.cv.wait(l, [&] { return stopper.stop; });
  return swarm::kExitInterrupted;
}

// ---- replay ----------------------------------------------------------------------

int replay(const Options& opt, Stopper& stopper) {
  const fs::path dir(opt.replay);
  if (!fs::is_directory(dir)) {
    std::cerr << "swarm-view: error: --replay '" << opt.replay << "': not a folder (a run folder holds recording.mcap)\n";
    return swarm::kExitBadInput;
  }
  const fs::path file = dir / "recording.mcap";
  if (!fs::is_regular_file(file)) {
    std::cerr << "swarm-view: error: no recording.mcap in '" << opt.replay
              << "' (the run had recording.enabled=false, or is not a run folder)\n";
    return swarm::kExitBadInput;
  }
  if (!(opt.speed > 0)) {
    std::cerr << "swarm-view: error: --speed " << opt.speed << ": must be > 0\n";
    return swarm::kExitBadInput;
  }
  std::optional<swarm::mcap::Reader> reader;
  std::optional<swarm::MissionConfig> cfg;
  try {
    reader.emplace(file);
    if (fs::is_regular_file(dir / "config.yaml")) cfg = swarm::load_mission_file((dir / "config.yaml").string());
  } catch (const swarm::mcap::FormatError& e) {
    std::cerr << "swarm-view: error: " << e.what() << "\n";
    return swarm::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "swarm-view: error: " << e.what() << "\n";
    return swarm::kExitBadInput;
  }
  const auto meta = reader->metadata("swarmsearch");
  if (!meta) {
    std::cerr << "swarm-view: error: " << file.string() << ": no \"swarmsearch\" metadata record (not a swarmsearch recording)\n";
    return swarm::kExitBadInput;
  }
  sv::ViewInfo info;
  try {
    info.mode = "replay";
    info.source = dir.string();
    info.cells_x = std::stoi(meta->at("cells_x"));
    info.cells_y = std::stoi(meta->at("cells_y"));
    info.cell_size_m = std::stod(meta->at("cell_size_m"));
    info.dt_s = std::stod(meta->at("dt_s"));
    info.team_size = std::stoi(meta->at("team_size"));
    info.fov_radius_m = cfg ? cfg->sensor.radius_m : 0;
  } catch (const std::exception& e) {
    std::cerr << "swarm-view: error: " << file.string() << ": bad \"swarmsearch\" metadata (" << e.what() << ")\n";
    return swarm::kExitBadInput;
  }
  sv::ViewFeed feed(info, 0);
  try {
    // The small channels of every step now; grids on demand (the page asks for one).
    swarm::mcap::ReadOptions ro;
    ro.topics = {"/uavs", "/metrics"};
    std::map<std::uint32_t, std::vector<swarm::EncodedMessage>> steps;
    for (auto& m : reader->messages(ro)) {
      const auto& ch = reader->channels().at(m.channel_id);
      steps[m.sequence].push_back({ch.topic, "", std::move(m.data)});
    }
    for (auto& [step, msgs] : steps) feed.push(step, std::move(msgs));
  } catch (const std::exception& e) {
    std::cerr << "swarm-view: error: " << e.what() << "\n";
    return swarm::kExitBadInput;
  }
  if (feed.last_step() < 0) {
    std::cerr << "swarm-view: error: " << file.string() << " holds no /uavs message\n";
    return swarm::kExitBadInput;
  }
  auto read_lock = std::make_shared<std::mutex>();
  feed.set_grid_source([&reader, read_lock, dt = info.dt_s](std::uint32_t step, const std::string& topic)
                           -> std::optional<std::string> {
    std::lock_guard<std::mutex> l(*read_lock);
    swarm::mcap::ReadOptions ro;
    ro.topics = {topic};
    ro.start_time = ro.end_time = swarm::log_time_ns(step, dt);
    auto ms = reader->messages(ro);
    if (ms.empty()) return std::nullopt;
    return std::move(ms.front().data);
  });
  feed.set_speed(opt.speed);
  feed.play(!opt.paused);
  feed.finish();
  std::unique_ptr<sv::ReplayClock> clock;
  return serve(feed, opt, stopper, [&] { clock = std::make_unique<sv::ReplayClock>(feed, nullptr); });
}

// ---- the DDS observer ------------------------------------------------------------

using MissionReader = wire::Reader<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>;
using StatusReader = wire::Reader<idl::Status, idl::StatusPubSubType>;
using TruthReader = wire::Reader<idl::GroundTruth, idl::GroundTruthPubSubType>;
using CommandReader = wire::Reader<idl::Command, idl::CommandPubSubType>;
using MapsReader = wire::Reader<idl::UavMaps, idl::UavMapsPubSubType>;

/// Read-only entities on one mission: the state arrives from DDS threads, the frames go
/// to the feed from here (under m_).
class Observer {
 public:
  Observer(int domain, const Options& opt, sv::ViewFeed& feed)
      : opt_(opt), feed_(feed), node_(domain, "swarm-view"),
        mission_r_(node_, wire::topic::kMission, wire::profile::kStateReader, "",
                   [this](idl::MissionAnnouncement&& m, const auto&) { on_mission(std::move(m)); }) {}
  ~Observer() { node_.close(); }

  /// Waits for the mission to follow (or a stop); then creates its entities.
  bool await_and_follow(Stopper& stopper) {
    std::optional<idl::MissionAnnouncement> m;
    for (;;) {
      {
        std::unique_lock<std::mutex> l(stopper.m);
        if (stopper.cv.wait_for(l, std::chrono::milliseconds(100), [&] { return stopper.stop; })) return false;
      }
      std::lock_guard<std::mutex> l(m_);
      if (mission_) { m = std::move(mission_); mission_.reset(); break; }
    }
    follow(*m);
    return true;
  }

 private:
  void on_mission(idl::MissionAnnouncement&& m) {  // a DDS thread: only keep it
    if (!opt_.world_id.empty() && m.world_id() != opt_.world_id) return;
    std::lock_guard<std::mutex> l(m_);
    if (!following_ && !mission_) mission_ = std::move(m);
  }

  /// The state the callbacks use is set up under m_, the readers are created without it:
  /// a new reader can deliver a sample (its callback then waits for m_ holding the
  /// reader's mutex) before its creation, which takes that mutex, returns (docs/DDS.md
  /// "Threads").
  void follow(const idl::MissionAnnouncement& m) {
    std::unique_lock<std::mutex> l(m_);
    swarm::MissionConfig cfg = swarm::load_mission_yaml(m.config_yaml(), "mission of world " + m.world_id());
    following_ = true;
    world_id_ = m.world_id();
    layout_ = sv::record_layout(cfg);
    assembler_.emplace(cfg);
    feed_.reset(sv::view_info(cfg, "live", "domain " + std::to_string(node_.domain()) + ", world " + world_id_));
    if (!opt_.quiet) std::cerr << "swarm-view: following world " << world_id_ << " (mission " << m.mission_hash() << ")\n";
    node_.set_bounds(swarm::bounds_of(cfg));
    if (!opt_.record.empty()) {
      try {
        recorder_ = std::make_unique<swarm::McapRecorder>(
            opt_.record, layout_,
            swarm::RecordingInfo{m.mission_hash(), swarm::build_info().version, cfg.recording.every_steps});
      } catch (const std::exception& e) {
        std::cerr << "swarm-view: error: --record " << opt_.record << ": " << e.what() << " (not recording)\n";
      }
    }
    const std::string part = wire::mission_partition(world_id_);
    l.unlock();
    status_r_ = std::make_unique<StatusReader>(node_, wire::topic::kStatus, wire::profile::kStateReader, part,
        [this](idl::Status&& s, const auto&) {
          std::lock_guard<std::mutex> l(m_);
          if (s.agent() != 0 || s.world_id() != world_id_ || s.state() != "DONE") return;
          done_ = true;
          drain();
        });
    maps_r_ = std::make_unique<MapsReader>(node_, wire::topic::kMaps, wire::profile::kStepReader, part,
        [this](idl::UavMaps&& m, const auto&) {
          auto s = wire::from_idl(std::move(m));
          std::lock_guard<std::mutex> l(m_);
          assembler_->on_maps(s.step, s.maps.id, std::move(s.planned), std::move(s.maps));
          drain();
        });
    command_r_ = std::make_unique<CommandReader>(node_, wire::topic::kCommand, wire::profile::kStepReader, part,
        [this](idl::Command&& c, const auto&) {
          auto out = wire::from_idl(std::move(c));
          std::lock_guard<std::mutex> l(m_);
          assembler_->on_command(std::move(out));
          drain();
        });
    truth_r_ = std::make_unique<TruthReader>(node_, wire::topic::kGroundTruth, wire::profile::kTruthReader, part,
        [this](idl::GroundTruth&& g, const auto&) {
          auto t = wire::from_idl(g);
          std::lock_guard<std::mutex> l(m_);
          assembler_->on_truth(std::move(t.record), std::move(t.targets));
          drain();
        });
  }

  void drain() {  // under m_, from a DDS thread: nothing may throw out of here
    for (auto& f : assembler_->take_frames(done_)) {
      record([&] { recorder_->write(f); });
      feed_.push(f.step, swarm::encode_frame(f, layout_));
    }
    if (done_) {
      feed_.finish();
      record([&] { recorder_->close(); });
    }
  }
  /// --record: a failing file (disk full, ...) is reported once and dropped; the view goes on.
  template <class F>
  void record(F&& f) {
    if (!recorder_) return;
    try {
      f();
    } catch (const std::exception& e) {
      std::cerr << "swarm-view: error: --record " << opt_.record << ": " << e.what() << " (no longer recording)\n";
      recorder_.reset();
    }
  }

  const Options& opt_;
  sv::ViewFeed& feed_;
  std::mutex m_;
  std::optional<idl::MissionAnnouncement> mission_;  // announced, not yet followed
  bool following_ = false, done_ = false;
  std::string world_id_;
  swarm::RecordLayout layout_;
  std::optional<sv::FrameAssembler> assembler_;
  std::unique_ptr<swarm::McapRecorder> recorder_;  // --record
  wire::Participant node_;
  MissionReader mission_r_;
  std::unique_ptr<StatusReader> status_r_;
  std::unique_ptr<CommandReader> command_r_;
  std::unique_ptr<TruthReader> truth_r_;
  std::unique_ptr<MapsReader> maps_r_;
};

int observe(const Options& opt, Stopper& stopper) {
  int domain = 0;
  try {
    // The observer's credentials (`swarm keys`: read-only permissions), checked before any
    // participant exists, as for the world and the agents.
    domain = wire::resolve_dds_options({.domain_cli = opt.domain, .world_id = opt.world_id, .secure_dir = opt.secure_dir, .discovery = {}},
                                       "observer");
    wire::load_qos_profiles();
  } catch (const std::exception& e) {
    std::cerr << "swarm-view: error: " << e.what() << "\n";
    return swarm::kExitBadInput;
  }
  sv::ViewInfo waiting;
  waiting.source = "domain " + std::to_string(domain) + ": waiting for a mission";
  sv::ViewFeed feed(waiting, opt.keep_maps);
  // The server first: a port in use fails before any DDS entity exists.
  sv::ViewServer server(feed);
  int port = 0;
  try {
    port = server.start(opt.host, opt.port);
  } catch (const sv::BindError& e) {
    std::cerr << "swarm-view: error: " << e.what() << "\n";
    return swarm::kExitFailure;
  }
  try {
    Observer obs(domain, opt, feed);
    if (!opt.url_file.empty()) sv::write_url_file(opt.url_file, server.url(), port);
    if (!opt.quiet) std::cerr << "swarm-view: live view of DDS domain " << domain << " at " << server.url() << " (Ctrl-C to stop)\n";
    if (obs.await_and_follow(stopper)) {
      std::unique_lock<std::mutex> l(stopper.m);
      stopper.cv.wait(l, [&] { return stopper.stop; });
    }
  } catch (const wire::DdsError& e) {
    std::cerr << "swarm-view: error: " << e.what() << "\n";
    return swarm::kExitFailure;
  }
  return swarm::kExitInterrupted;
}

}  // namespace

int main(int argc, char** argv) {
  Options opt;
  CLI::App app{"swarm-view: the live view of a distributed run (a passive DDS observer), or the replay of a run folder's "
               "recording.mcap, in the browser"};
  app.set_version_flag("--version", swarm::version_line("swarm-view"));
  app.add_option("--host", opt.host, "address to listen on (default 127.0.0.1: this host only)");
  app.add_option("--port", opt.port, "TCP port (default 8765; 0: any free port)")->check(CLI::Range(0, 65535));
  app.add_option("--url-file", opt.url_file, "write {\"url\", \"port\"} as JSON to this file once serving");
  app.add_flag("--quiet,-q", opt.quiet, "errors only");
  app.add_option("--domain", opt.domain, "observe: DDS domain id (default $SWARM_DOMAIN_ID, else 42)");
  app.add_option("--world-id", opt.world_id, "observe: the world to follow (default: the first mission announced)");
  auto* secure = app.add_option("--secure", opt.secure_dir,
                                 "observe: DDS Security with the observer credentials in DIR (`swarm keys DIR`; default "
                                 "$SWARM_SECURE_DIR, else plain DDS; docs/DEPLOYMENT.md)");
  app.add_option("--keep-maps", opt.keep_maps, "observe: keep the maps of this many latest steps (0: all; default 300)");
  app.add_option("--record", opt.record,
                 "observe: also write the frames shown into this MCAP file (the layout of recording.mcap; "
                 "/links empty: the ground truth carries no link statistics)");
  auto* rep = app.add_option("--replay", opt.replay, "replay the recording.mcap of this run folder");
  app.add_option("--speed", opt.speed,
                 "replay: recorded seconds per second of wall clock (default 1; with --dds, 0: as fast as possible)")
      ->needs(rep);
  auto* paused = app.add_flag("--paused", opt.paused, "replay: start paused at the first step")->needs(rep);
  auto* dds = app.add_flag("--dds", opt.dds,
                           "replay: publish the recording onto DDS (swarm/mission, swarm/status, swarm/ground_truth, "
                           "swarm/maps) instead of serving the page; --domain and --world-id then name where")
                  ->needs(rep)->excludes(paused);
  app.add_option("--wait-observers", opt.wait_observers,
                 "replay --dds: before the first step, wait up to 60 s for this many ground-truth readers")
      ->needs(dds);
  CLI11_PARSE_OR_BAD_INPUT(app, argc, argv);
  if (!opt.replay.empty() && !opt.dds && (opt.domain >= 0 || !opt.world_id.empty())) {
    std::cerr << "swarm-view: error: --replay plays a file in the browser; --domain and --world-id are for observing "
                 "a live run, or for --replay with --dds\n";
    return swarm::kExitBadInput;
  }
  if (!opt.replay.empty() && secure->count() > 0) {
    std::cerr << "swarm-view: error: --secure is for observing a live run (a replay publishes without credentials)\n";
    return swarm::kExitBadInput;
  }
  if (!opt.record.empty() && !opt.replay.empty()) {
    std::cerr << "swarm-view: error: --record writes what an observer sees; with --replay the run folder already "
                 "holds recording.mcap\n";
    return swarm::kExitBadInput;
  }
  Stopper stopper;
  swarm::dds::SignalWatcher signals([&](int) { stopper.request(); });
  try {
    if (opt.dds) {
      sv::ReplayDdsOptions ro;
      ro.dir = opt.replay;
      ro.domain = opt.domain;
      ro.world_id = opt.world_id;
      ro.speed = opt.speed;
      ro.wait_observers = opt.wait_observers;
      ro.quiet = opt.quiet;
      return sv::replay_onto_dds(ro, [&](double t) {
        std::unique_lock<std::mutex> l(stopper.m);
        return !stopper.cv.wait_until(l, swarm::at_s(t), [&] { return stopper.stop; });
      });
    }
    return opt.replay.empty() ? observe(opt, stopper) : replay(opt, stopper);
  } catch (const std::exception& e) {
    std::cerr << "swarm-view: error: " << e.what() << "\n";
    return swarm::kExitFailure;
  }
}
