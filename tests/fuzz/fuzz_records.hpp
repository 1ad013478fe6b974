// The input format of the CDR fuzz targets: a sequence of records, each one DDS sample as
// it arrives off the wire, and what every CDR target's seed corpus is written from: one
// small real mission (run_seed_mission) and the record writers.
//
//   record = kind:u8  from:u8  length:u16 (little endian)  payload[length]
//
// `kind` picks the IDL type (or a protocol action with no payload), `from` the sending
// process (one of a few fake participants), the payload is the serialized sample with
// its 4-byte encapsulation header, exactly what a DataReader hands the PubSubType.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include "agent.hpp"
#include "fuzz_seeds.hpp"
#include "dds/type_support.hpp"
#include "lockstep.hpp"
#include "world.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace swarm::fuzz {

struct Record {
  std::uint8_t kind = 0;
  std::uint8_t from = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// The records of one input; a truncated last record is cut to what is there.
inline std::vector<Record> split_records(const std::uint8_t* data, std::size_t size, std::size_t max_records = 64) {
  std::vector<Record> out;
  std::size_t i = 0;
  while (i + 2 <= size && out.size() < max_records) {
    Record r;
    r.kind = data[i];
    r.from = data[i + 1];
    i += 2;
    std::size_t len = 0;
    if (i + 2 <= size) len = data[i] | (std::size_t{data[i + 1]} << 8);
    i = std::min(size, i + 2);
    len = std::min(len, size - i);
    r.data = data + i;
    r.size = len;
    i += len;
    out.push_back(r);
  }
  return out;
}

/// Deserializes one sample the way a DataReader of ours does (the type support every
/// topic registers, BoundedType<T, PST> under `bounds`, by default the config limits, on a
/// SerializedPayload_t). Returns nothing when it refuses the bytes.
template <class T, class PST>
std::optional<T> deserialize(const Record& r, const MessageBounds& bounds = {}) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(r.size));
  if (r.size) std::copy(r.data, r.data + r.size, payload.data);
  payload.length = static_cast<std::uint32_t>(r.size);
  T sample;
  swarm::dds::BoundedType<T, PST> type{bounds};
  if (!type.deserialize(&payload, &sample)) return std::nullopt;
  return sample;
}

/// A fake participant: agent i's process is peer(i) in every target and in the seeds.
inline PeerKey peer(std::uint8_t b) {
  PeerKey k{};
  k[0] = 0xA0;
  k[11] = b;
  return k;
}

/// The mission of the CDR targets: 2 agents on an 8x6 grid, one target, 50 steps; its
/// shares in `encoding` (the agent target's seeds carry each kind: the mission comes in
/// the announcement there), fused with `fusion`.
inline MissionConfig mission(ShareEncoding encoding = ShareEncoding::Float32,
                             FusionMode fusion = FusionMode::Consensus) {
  MissionConfig cfg;
  cfg.comm.encoding.kind = encoding;
  cfg.comm.encoding.keyframe_every = 2;  // a keyframe and a delta within the seed's 3 steps
  cfg.maps.fusion = fusion;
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

// ---- seed corpus writing (SWARM_FUZZ_WRITE_SEEDS=DIR, see write_seeds_if_asked in fuzz_seeds.hpp) ----

/// Everything the processes of a real mission() wrote, step by step, as plain structs:
/// world "w1", agent i's process peer(i), run through LockstepCoordinator and two Agents
/// exactly as the DDS shells do (the seed of each CDR target is cut from it).
struct SeedMission {
  struct Step {
    std::vector<SensorReading> readings;  // the world's, in the order it wrote them
    std::vector<Share> shares;            // shares[i] answers readings[i]
    Relay relay;                          // the world's relay (shares and deliveries)
    std::vector<Inbox> inboxes;           // what they assemble to, per agent
    std::vector<AgentOutput> commands;    // commands[i] answers inboxes[i]
    StepRecord record;                    // the finished step (ground truth)
    std::vector<TargetState> targets;
  };
  MissionAnnouncement announcement;
  StatusMessage ready1, ready2, waiting, running, done;
  std::vector<Step> steps;
};

inline SeedMission run_seed_mission(int steps, const MissionConfig& cfg = mission()) {
  SeedMission m;
  World world(cfg);
  LockstepCoordinator co(world, "w1", {10.0, 0.0}, [](int, const PeerKey&) { return true; });
  Agent a1(world.config(), 1), a2(world.config(), 2);
  m.announcement = co.announcement();
  m.ready1 = {1, ProcessState::Ready, 0, m.announcement.mission_hash, "w1", ""};
  m.ready2 = {2, ProcessState::Ready, 0, m.announcement.mission_hash, "w1", ""};
  co.on_status(peer(1), m.ready1, 0);
  co.on_status(peer(2), m.ready2, 0);
  m.waiting = co.waiting_status();
  m.running = co.start(0);
  for (int k = 0; k < steps; ++k) {
    SeedMission::Step st;
    for (auto& rd : co.begin_step(k).readings) {
      Agent& a = rd.agent == 1 ? a1 : a2;
      st.readings.push_back(rd);
      st.shares.push_back(a.sense(rd));
      co.on_share(rd.recipient, Share(st.shares.back()), 0);
    }
    st.relay = co.relay(k + 0.1);
    for (auto& b : inboxes_of(st.relay)) {
      Agent& a = b.dst == 1 ? a1 : a2;
      st.inboxes.push_back(b);
      st.commands.push_back(a.act(b));
      co.on_command(b.recipient, AgentOutput(st.commands.back()), 0);
    }
    st.record = co.finish(k + 0.2);
    st.targets = co.target_states();
    m.steps.push_back(std::move(st));
  }
  co.abort("seed corpus");
  m.done = co.done_status();
  return m;
}

template <class T, class PST>
void append_sample(std::vector<std::uint8_t>& out, std::uint8_t kind, std::uint8_t from, T sample) {
  PST type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("seed sample does not serialize");
  out.push_back(kind);
  out.push_back(from);
  out.push_back(static_cast<std::uint8_t>(payload.length & 0xff));
  out.push_back(static_cast<std::uint8_t>(payload.length >> 8));
  out.insert(out.end(), payload.data, payload.data + payload.length);
}

inline void append_action(std::vector<std::uint8_t>& out, std::uint8_t kind) {
  out.insert(out.end(), {kind, 0, 0, 0});
}

}  // namespace swarm::fuzz
