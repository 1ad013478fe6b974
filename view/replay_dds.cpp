#include "replay_dds.hpp"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "dds/convert.hpp"
#include "dds/participant.hpp"
#include "encode.hpp"
#include "mcap_reader.hpp"
#include "process.hpp"
#include "replay_source.hpp"
#include "swarm/config.hpp"
#include "swarm/exit_codes.hpp"
#include "swarm/protocol.hpp"
#include "swarm/scenario.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace swarm::view {

namespace {

namespace fs = std::filesystem;
namespace wire = swarm::dds;
namespace idl = swarm::idl;

// Steps read from the file at once (the reader decompresses the chunks of that window).
constexpr std::uint32_t kBatchSteps = 8;
// Every this many steps, wait until the matched readers acknowledged what was written:
// the truth writer keeps the last 16 steps and the maps writer 64 samples (swarm_qos.xml),
// so an unpaced replay never replaces a sample a reader has not received yet, and the
// maps (tens of KB, fragmented) are never more than this many steps behind the small
// truths (FrameAssembler::kReplayOvertakeSteps). Waiting per step costs a heartbeat
// round trip each (~0.1 s a step measured).
constexpr std::uint32_t kAckEverySteps = 8;
constexpr double kAckTimeoutS = 5;

int bad_input(const std::string& what) {
  std::cerr << "swarm-view: error: " << what << "\n";
  return kExitBadInput;
}

/// "status: reason" of the run's summary.json, for the DONE detail; "" when absent.
std::string run_outcome(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return "";
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("status") || !j["status"].is_string()) return "";
  std::string s = j["status"].get<std::string>();
  if (j.contains("reason") && j["reason"].is_string() && !j["reason"].get<std::string>().empty())
    s += ": " + j["reason"].get<std::string>();
  return s;
}

}  // namespace

int replay_onto_dds(const ReplayDdsOptions& opt, const std::function<bool(double)>& sleep_until) {
  const fs::path& dir = opt.dir;
  if (!fs::is_directory(dir)) return bad_input("--replay '" + dir.string() + "': not a folder (a run folder holds recording.mcap)");
  const fs::path file = dir / "recording.mcap";
  if (!fs::is_regular_file(file))
    return bad_input("no recording.mcap in '" + dir.string() + "' (the run had recording.enabled=false, or is not a run folder)");
  if (!fs::is_regular_file(dir / "config.yaml"))
    return bad_input("--dds: no config.yaml in '" + dir.string() + "' (the mission to announce on swarm/mission)");
  if (!(opt.speed >= 0)) {
    std::ostringstream v;
    v << opt.speed;
    return bad_input("--speed " + v.str() + ": must be >= 0 with --dds (0: as fast as possible)");
  }
  if (opt.wait_observers < 0) return bad_input("--wait-observers " + std::to_string(opt.wait_observers) + ": must be >= 0");

  std::optional<mcap::Reader> reader;
  MissionConfig cfg;
  try {
    reader.emplace(file);
    cfg = load_mission_file((dir / "config.yaml").string());
  } catch (const std::exception& e) {
    return bad_input(e.what());
  }
  const auto meta = reader->metadata("swarmsearch");
  if (!meta) return bad_input(file.string() + ": no \"swarmsearch\" metadata record (not a swarmsearch recording)");
  // The mission as the world announced it: to_yaml of the resolved config, whose hash the
  // recording carries. Another config.yaml beside the file is refused, not announced.
  MissionAnnouncement ann;
  ann.config_yaml = to_yaml(cfg);
  ann.team_size = static_cast<std::uint32_t>(cfg.team.size);
  ann.world_id = opt.world_id.empty() ? "replay-" + make_world_id() : opt.world_id;
  ann.mission_hash = text_hash(ann.config_yaml);
  if (const auto it = meta->find("mission_hash"); it == meta->end() || it->second != ann.mission_hash)
    return bad_input((dir / "config.yaml").string() + ": mission hash " + ann.mission_hash +
                     " is not the recording's (" + (it == meta->end() ? std::string("none") : it->second) +
                     "): config.yaml and recording.mcap are not of the same run");
  const Grid grid = make_grid(cfg);
  const std::size_t cells = static_cast<std::size_t>(grid.cell_count());
  const double dt = cfg.time.dt_s;

  // The recorded steps (the small /metrics channel: one message per recorded step).
  std::vector<std::uint32_t> steps;
  try {
    mcap::ReadOptions ro;
    ro.topics = {"/metrics"};
    for (const auto& m : reader->messages(ro)) steps.push_back(m.sequence);
  } catch (const std::exception& e) {
    return bad_input(e.what());
  }
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  if (steps.empty()) return bad_input(file.string() + " holds no /metrics message");

  int domain = 0;
  try {
    domain = wire::resolve_domain(opt.domain);
    wire::load_qos_profiles();
  } catch (const std::exception& e) {
    return bad_input(e.what());
  }

  using MissionWriter = wire::Writer<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>;
  using StatusWriter = wire::Writer<idl::Status, idl::StatusPubSubType>;
  using TruthWriter = wire::Writer<idl::GroundTruth, idl::GroundTruthPubSubType>;
  using MapsWriter = wire::Writer<idl::UavMaps, idl::UavMapsPubSubType>;
  try {
    wire::Participant node(domain, "swarm-replay", 0, bounds_of(cfg));
    const std::string part = wire::mission_partition(ann.world_id);
    MissionWriter mission_w(node, wire::topic::kMission, wire::profile::kStateWriter, "");
    StatusWriter status_w(node, wire::topic::kStatus, wire::profile::kStateWriter, part);
    TruthWriter truth_w(node, wire::topic::kGroundTruth, wire::profile::kTruthWriter, part);
    MapsWriter maps_w(node, wire::topic::kMaps, wire::profile::kStepWriter, part);
    // Every entity goes before the writers (their listeners) do, on every way out.
    struct Closer {
      wire::Participant& p;
      ~Closer() { p.close(); }
    } closer{node};
    auto status = [&](ProcessState state, std::uint32_t step, const std::string& detail) {
      auto s = wire::to_idl(StatusMessage{0, state, step, ann.mission_hash, ann.world_id, detail});
      if (!status_w.write(s)) throw wire::DdsError("cannot publish the status");
    };
    auto announcement = wire::to_idl(ann);
    if (!mission_w.write(announcement)) throw wire::DdsError("cannot publish the mission");
    status(ProcessState::Waiting, 0, "");
    if (!opt.quiet)
      std::cerr << "swarm-view: replaying " << steps.size() << " steps of " << file.string() << " onto DDS domain "
                << domain << " as world " << ann.world_id << " (Ctrl-C to stop)\n";
    bool stopped = false;
    if (opt.wait_observers > 0) {
      const double until = now_s() + opt.wait_timeout_s;
      while (truth_w.matched() < opt.wait_observers && now_s() < until)
        if (!sleep_until(now_s() + 0.05)) { stopped = true; break; }
      if (!stopped && truth_w.matched() < opt.wait_observers)
        std::cerr << "swarm-view: warning: " << truth_w.matched() << " of " << opt.wait_observers
                  << " ground-truth observer(s) matched within " << opt.wait_timeout_s << " s; replaying anyway\n";
    }
    std::uint32_t published = 0, last = steps.front();
    if (!stopped) {
      status(ProcessState::Running, steps.front(), "");
      const double t0 = now_s();
      for (std::size_t b = 0; b < steps.size() && !stopped; b += kBatchSteps) {
        const std::size_t e = std::min(steps.size(), b + kBatchSteps);
        mcap::ReadOptions ro;
        ro.start_time = log_time_ns(steps[b], dt);
        ro.end_time = log_time_ns(steps[e - 1], dt);
        std::map<std::uint32_t, std::vector<EncodedMessage>> batch;
        for (auto& m : reader->messages(ro))
          batch[m.sequence].push_back({reader->channels().at(m.channel_id).topic, "", std::move(m.data)});
        for (std::size_t i = b; i < e; ++i) {
          const std::uint32_t k = steps[i];
          ReplayedStep rs;
          try {
            rs = replayed_step(k, batch[k], cells);
          } catch (const std::invalid_argument& ex) {
            std::cerr << "swarm-view: error: " << file.string() << ": " << ex.what() << "\n";
            return kExitBadInput;
          }
          if (!sleep_until(t0 + replay_due_s(k, steps.front(), dt, opt.speed))) { stopped = true; break; }
          // The maps before the truth: an observer completes the step's frame when the
          // truth and every UAV's sample are in, in whichever order they arrive.
          for (auto& u : rs.uavs) {
            auto sample = wire::to_idl(wire::MapsSample{k, std::move(u.planned), std::move(u.maps)});
            if (!maps_w.write(sample)) throw wire::DdsError("cannot publish swarm/maps");
          }
          auto truth = wire::to_idl(rs.record, rs.targets);
          if (!truth_w.write(truth)) throw wire::DdsError("cannot publish swarm/ground_truth");
          last = k;
          if (++published % kAckEverySteps == 0) {
            truth_w.wait_acked(kAckTimeoutS);
            maps_w.wait_acked(kAckTimeoutS);
          }
        }
      }
      // Everything written reaches the matched readers before DONE, which ends their frames.
      truth_w.wait_acked(kAckTimeoutS);
      maps_w.wait_acked(kAckTimeoutS);
    }
    const std::string outcome = run_outcome(dir);
    status(ProcessState::Done, last,
           stopped ? "aborted: interrupted (replay)" : "replayed" + (outcome.empty() ? "" : ": " + outcome));
    status_w.wait_acked(2);
    if (!opt.quiet)
      std::cerr << "swarm-view: " << (stopped ? "stopped after " : "replayed ") << published << " of " << steps.size()
                << " steps\n";
    return stopped ? kExitInterrupted : kExitComplete;
  } catch (const wire::DdsError& e) {
    std::cerr << "swarm-view: error: " << e.what() << "\n";
    return kExitFailure;
  } catch (const mcap::FormatError& e) {
    return bad_input(e.what());
  }
}

}  // namespace swarm::view
