// libFuzzer target: what an agent process receives. Each record is a MissionAnnouncement,
// Status, SensorReading or Relay sample's CDR bytes (or a tick of the agent's clock); the
// bytes go through the generated type support (deserialize), the conversion
// (common/dds/convert.*), the content checks (check_message) and the agent's protocol
// layer (StepDriver: the mission's config YAML is loaded and validated there), the path
// of agent/agent_main.cpp without the transport.
//
// The harness's only budget: a mission announcement whose (valid) config is bigger than
// 64x64 cells or plans further than 4 steps ends the input (a real agent would fly it,
// slowly; that is no finding).
#include <cstdlib>
#include <stdexcept>

#include "agent.hpp"
#include "dds/convert.hpp"
#include "fuzz_records.hpp"
#include "lockstep.hpp"
#include "step_driver.hpp"
#include "swarm_idl/swarmPubSubTypes.h"
#include "world.hpp"

namespace {

using namespace swarm;
namespace idl = swarm::idl;

enum Kind : std::uint8_t { kMission = 0, kStatus = 1, kReading = 2, kRelay = 3, kTick = 4, kKinds = 5 };

using fuzz::mission;
using fuzz::peer;
// from % 4: the world, another world, this agent's own process, another agent.
const PeerKey kWorld = peer(0x10), kSelf = peer(1);
PeerKey sender(std::uint8_t from) {
  switch (from % 4) {
    case 0: return kWorld;
    case 1: return peer(0x20);
    case 2: return kSelf;
    default: return peer(2);
  }
}

bool within_budget(const MissionConfig& c) {
  return c.grid.cells_x * c.grid.cells_y <= 64 * 64 && c.planner.horizon <= 4 && c.planner.safety_depth <= 3;
}

void write_seeds(const std::string& dir);

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::write_seeds_if_asked(write_seeds);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  StepDriver::Options o;
  o.id = 1;
  o.self = kSelf;
  o.wait_timeout_s = 30;
  double now = 0;
  StepDriver d(o, now);
  for (const auto& r : fuzz::split_records(data, size)) {
    const PeerKey from = sender(r.from);
    switch (r.kind % kKinds) {
      case kMission:
        if (auto m = fuzz::deserialize<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>(r)) {
          if (d.on_mission(from, dds::from_idl(*m), now)) {
            if (!within_budget(d.config())) return 0;
            d.ready(now);
          }
        }
        break;
      case kStatus:
        if (auto s = fuzz::deserialize<idl::Status, idl::StatusPubSubType>(r)) {
          StatusMessage msg;
          if (dds::from_idl(*s, msg)) d.on_status(from, msg);
        }
        break;
      case kReading:
        if (auto s = fuzz::deserialize<idl::SensorReading, idl::SensorReadingPubSubType>(r))
          if (d.on_reading(from, dds::from_idl(std::move(*s)), now) == RejectReason::Ok) d.work();
        break;
      case kRelay:
        if (auto b = fuzz::deserialize<idl::Relay, idl::RelayPubSubType>(r))
          if (d.on_relay(from, dds::from_idl(std::move(*b)), now) == RejectReason::Ok) d.work();
        break;
      case kTick:
        now += 0.25 * (1 + r.from % 8);
        if (d.tick(now, r.from < 0xf0).exit_code) return 0;
        break;
    }
    d.take_notices();
  }
  return 0;
}

namespace {

// The world's announcement alone, then (for each share encoding: the announced mission
// decides it) WAITING, RUNNING, 3 steps of agent 1's readings and the relays, DONE.
void write_seeds(const std::string& dir) {
  const struct {
    const char* name;
    ShareEncoding kind;
    FusionMode fusion;
  } kinds[] = {{"three_steps_done", ShareEncoding::Float32, FusionMode::Consensus},
               {"three_steps_int8", ShareEncoding::Int8, FusionMode::Consensus},
               {"three_steps_delta16", ShareEncoding::Delta16, FusionMode::Evidence},
               {"three_steps_observations", ShareEncoding::Observations, FusionMode::Evidence}};
  for (const auto& k : kinds) {
    const auto m = fuzz::run_seed_mission(3, mission(k.kind, k.fusion));
    std::vector<std::uint8_t> all;
    fuzz::append_sample<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>(all, kMission, 0,
                                                                                      dds::to_idl(m.announcement));
    if (k.kind == ShareEncoding::Float32) fuzz::write_seed(dir, "mission_only", all);
    fuzz::append_sample<idl::Status, idl::StatusPubSubType>(all, kStatus, 0, dds::to_idl(m.waiting));
    fuzz::append_sample<idl::Status, idl::StatusPubSubType>(all, kStatus, 0, dds::to_idl(m.running));
    for (const auto& st : m.steps) {
      for (const auto& rd : st.readings)
        if (rd.agent == 1) fuzz::append_sample<idl::SensorReading, idl::SensorReadingPubSubType>(all, kReading, 0, dds::to_idl_copy(rd));
      fuzz::append_sample<idl::Relay, idl::RelayPubSubType>(all, kRelay, 0, dds::to_idl_copy(st.relay));
      fuzz::append_action(all, kTick);
    }
    fuzz::append_sample<idl::Status, idl::StatusPubSubType>(all, kStatus, 0, dds::to_idl(m.done));
    fuzz::write_seed(dir, k.name, all);
  }
}

}  // namespace
