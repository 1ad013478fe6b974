// libFuzzer target: what an agent process receives. Each record is a MissionAnnouncement,
// Status, SensorReading or Inbox sample's CDR bytes (or a tick of the agent's clock); the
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

enum Kind : std::uint8_t { kMission = 0, kStatus = 1, kReading = 2, kInbox = 3, kTick = 4, kKinds = 5 };

PeerKey peer(std::uint8_t b) {
  PeerKey k{};
  k[0] = 0xA0;
  k[11] = b;
  return k;
}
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

MissionConfig mission() {
  MissionConfig cfg;
  cfg.name = "fuzz";
  cfg.grid = {8, 6, 40.0};
  cfg.team.size = 2;
  cfg.team.uavs = {{2, 2, 0}, {6, 5, 180}};
  cfg.targets.count = 1;
  cfg.targets.cells = {{2, 2}};
  cfg.time.max_steps = 50;
  cfg.runtime.step_timeout_s = 0.5;
  cfg.runtime.lost_after = 2;
  cfg.validate();
  return cfg;
}

bool within_budget(const MissionConfig& c) {
  return c.grid.cells_x * c.grid.cells_y <= 64 * 64 && c.planner.horizon <= 4 && c.planner.safety_depth <= 3;
}

void write_seeds(const std::string& dir);

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* dir = std::getenv("SWARM_FUZZ_WRITE_SEEDS")) {
    write_seeds(dir);
    std::exit(0);
  }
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
      case kInbox:
        if (auto b = fuzz::deserialize<idl::Inbox, idl::InboxPubSubType>(r))
          if (d.on_inbox(from, dds::from_idl(std::move(*b)), now) == RejectReason::Ok) d.work();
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

// A real mission as the world announces it, then the world's readings and inboxes for
// agent 1 over three steps, with the DONE that ends it.
void write_seeds(const std::string& dir) {
  const MissionConfig cfg = mission();
  World world(cfg);
  LockstepCoordinator co(world, "w1", {10.0, 0.0}, [](int, const PeerKey&) { return true; });
  Agent a1(world.config(), 1), a2(world.config(), 2);
  const std::string hash = co.announcement().mission_hash;
  co.on_status(kSelf, {1, ProcessState::Ready, 0, hash, "w1", ""}, 0);
  co.on_status(peer(2), {2, ProcessState::Ready, 0, hash, "w1", ""}, 0);
  std::vector<std::uint8_t> all, mission_only;
  fuzz::append_sample<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>(all, kMission, 0,
                                                                                    dds::to_idl(co.announcement()));
  mission_only = all;
  fuzz::append_sample<idl::Status, idl::StatusPubSubType>(all, kStatus, 0, dds::to_idl(co.waiting_status()));
  fuzz::append_sample<idl::Status, idl::StatusPubSubType>(all, kStatus, 0, dds::to_idl(co.start(0)));
  for (int k = 0; k < 3; ++k) {
    for (auto& rd : co.begin_step(k).readings) {
      Agent& a = rd.agent == 1 ? a1 : a2;
      if (rd.agent == 1) fuzz::append_sample<idl::SensorReading, idl::SensorReadingPubSubType>(all, kReading, 0, dds::to_idl_copy(rd));
      co.on_share(rd.recipient, a.sense(rd), 0);
    }
    for (auto& b : co.relay(k + 0.1)) {
      Agent& a = b.dst == 1 ? a1 : a2;
      if (b.dst == 1) fuzz::append_sample<idl::Inbox, idl::InboxPubSubType>(all, kInbox, 0, dds::to_idl_copy(b));
      co.on_command(b.recipient, a.act(b), 0);
    }
    co.finish(k + 0.2);
    fuzz::append_action(all, kTick);
  }
  co.abort("seed corpus");
  fuzz::append_sample<idl::Status, idl::StatusPubSubType>(all, kStatus, 0, dds::to_idl(co.done_status()));
  fuzz::write_seed(dir, "mission_only", mission_only);
  fuzz::write_seed(dir, "three_steps_done", all);
}

}  // namespace
