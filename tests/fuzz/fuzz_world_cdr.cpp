// libFuzzer target: what the world process receives. Each record is a Share, Command or
// Status sample's CDR bytes (or a step of the world's loop); the bytes go through the
// generated type support (deserialize), the conversion (common/dds/convert.*), the content
// checks (check_message) and the world's protocol layer (LockstepCoordinator), exactly the
// path of world/world_main.cpp without the transport. Nothing may crash, throw out of the
// layer, or leave the world in a state that breaks its own invariants.
#include <cstdlib>
#include <stdexcept>

#include "dds/convert.hpp"
#include "fuzz_records.hpp"
#include "lockstep.hpp"
#include "swarm_idl/swarmPubSubTypes.h"
#include "world.hpp"
#include "agent.hpp"

namespace {

using namespace swarm;
namespace idl = swarm::idl;

enum Kind : std::uint8_t { kShare = 0, kCommand = 1, kStatus = 2, kAdvance = 3, kKinds = 4 };

using fuzz::mission;
using fuzz::peer;
// from % 4: agent 1's process, agent 2's, a stranger, our own world (the shell's self key).
PeerKey sender(std::uint8_t from) { return peer(static_cast<std::uint8_t>(from % 4)); }

StatusMessage ready(const LockstepCoordinator& co, int id) {
  return {static_cast<std::uint32_t>(id), ProcessState::Ready, 0, co.announcement().mission_hash, "w1", ""};
}

// The world's loop: close the phase in progress, start the next step.
void advance(LockstepCoordinator& co, double& now) {
  now += 0.1;
  switch (co.phase()) {
    case LockstepCoordinator::Phase::Share: co.relay(now); break;
    case LockstepCoordinator::Phase::Act:
      co.finish(now);
      if (!co.done()) co.begin_step(now);
      break;
    case LockstepCoordinator::Phase::Sense: co.begin_step(now); break;
    default: break;
  }
}

void write_seeds(const std::string& dir);

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  fuzz::write_seeds_if_asked(write_seeds);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const MissionConfig cfg = mission();
  World world(cfg);
  LockstepCoordinator co(world, "w1", {10.0, 0.0}, [](int, const PeerKey&) { return true; });
  double now = 0;
  co.on_status(peer(1), ready(co, 1), now);
  co.on_status(peer(2), ready(co, 2), now);
  if (!co.ready_to_start()) std::abort();
  co.start(now);
  co.begin_step(now);

  for (const auto& r : fuzz::split_records(data, size)) {
    if (co.done()) break;
    const PeerKey from = sender(r.from);
    switch (r.kind % kKinds) {
      case kShare:
        if (auto s = fuzz::deserialize<idl::Share, idl::SharePubSubType>(r))
          co.on_share(from, dds::from_idl(std::move(*s)), r.size);
        break;
      case kCommand:
        if (auto c = fuzz::deserialize<idl::Command, idl::CommandPubSubType>(r))
          co.on_command(from, dds::from_idl(std::move(*c)), r.size);
        break;
      case kStatus:
        if (auto s = fuzz::deserialize<idl::Status, idl::StatusPubSubType>(r)) {
          StatusMessage msg;
          if (!dds::from_idl(*s, msg))
            co.on_malformed(MessageKind::Status, s->agent(), from, RejectReason::BadState);
          else
            co.on_status(from, msg, now);
        }
        break;
      case kAdvance: advance(co, now); break;
    }
    co.take_notices();
  }
  // Whatever came in, the world can still finish its step and account for it.
  while (!co.done() && co.phase() != LockstepCoordinator::Phase::Sense) advance(co, now);
  co.rejections();
  return 0;
}

namespace {

// Real samples of one step: the agents' shares and commands, their READY and STOPPING.
void write_seeds(const std::string& dir) {
  const auto m = fuzz::run_seed_mission(3);
  std::vector<std::uint8_t> step, shares, commands, status;
  for (std::size_t k = 0; k < m.steps.size(); ++k) {
    const auto& st = m.steps[k];
    std::vector<std::uint8_t> one;
    for (std::size_t i = 0; i < st.shares.size(); ++i) {
      const auto from = static_cast<std::uint8_t>(st.readings[i].agent);
      fuzz::append_sample<idl::Share, idl::SharePubSubType>(one, kShare, from, dds::to_idl_copy(st.shares[i]));
      if (k == 0) fuzz::append_sample<idl::Share, idl::SharePubSubType>(shares, kShare, from, dds::to_idl_copy(st.shares[i]));
    }
    fuzz::append_action(one, kAdvance);
    for (std::size_t i = 0; i < st.commands.size(); ++i) {
      const auto from = static_cast<std::uint8_t>(st.inboxes[i].dst);
      fuzz::append_sample<idl::Command, idl::CommandPubSubType>(one, kCommand, from, dds::to_idl_copy(st.commands[i]));
      if (k == 0)
        fuzz::append_sample<idl::Command, idl::CommandPubSubType>(commands, kCommand, from, dds::to_idl_copy(st.commands[i]));
    }
    fuzz::append_action(one, kAdvance);
    step.insert(step.end(), one.begin(), one.end());
    if (k == 0) fuzz::write_seed(dir, "one_step", one);
  }
  fuzz::write_seed(dir, "three_steps", step);
  fuzz::write_seed(dir, "shares", shares);
  fuzz::write_seed(dir, "commands", commands);
  StatusMessage stop = m.ready2;
  stop.state = ProcessState::Stopping;
  stop.detail = "signal";
  fuzz::append_sample<idl::Status, idl::StatusPubSubType>(status, kStatus, 1, dds::to_idl(m.ready1));
  fuzz::append_sample<idl::Status, idl::StatusPubSubType>(status, kStatus, 2, dds::to_idl(stop));
  fuzz::write_seed(dir, "status", status);
}

}  // namespace
