// Plain message structs of the step protocol (DESIGN.md sec. 3). Agent and World take
// and return these; the DDS shells convert them to and from the IDL types, so the
// embedded engine and the distributed system run the same code.
#pragma once

#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "swarm/grid.hpp"
#include "swarm/maps.hpp"
#include "swarm/planner.hpp"

namespace swarm {

/// True when no value is NaN or infinite: the check every received map gets. Tests the
/// exponent bits with an integer OR so that it vectorises (a branch per float was 5% of
/// the engine's time).
inline bool all_finite(std::span<const float> values) {
  std::uint32_t non_finite = 0;
  for (float v : values) non_finite |= (std::bit_cast<std::uint32_t>(v) & 0x7f800000u) == 0x7f800000u;
  return non_finite == 0;
}

/// The identity of a process on the bus: for DDS, the GUID prefix of its participant
/// (which process wrote a sample). All zeros in the embedded engine.
using PeerKey = std::array<std::uint8_t, 12>;

/// 1. sense: world -> A_i, the FoV (6) observations at step k.
struct SensorReading {
  std::uint32_t step = 0;
  std::uint32_t agent = 0;
  PeerKey recipient{};  ///< the process the world admitted for this id (others ignore it)
  Pose pose;
  std::vector<Observation> observations;
};

/// 2. share: A_i -> world, H_i of (12) and the state needed by neighbours. What carries
/// H depends on comm.encoding.kind (swarm/encoding.hpp): float32 in `h`; int8 / int16
/// codes or sparse deltas of them in `payload`; observations only: neither.
struct Share {
  std::uint32_t step = 0;
  std::uint32_t src = 0;
  Pose pose;
  std::uint32_t seq = 0;               ///< the sender's share count: 0 for its first share
  ShareEncoding encoding = ShareEncoding::Float32;
  std::vector<float> h;                ///< H_{i,c,k}, one per cell (float32 only)
  std::vector<std::uint8_t> payload;   ///< H encoded (int8, int16, delta8, delta16)
  std::vector<Observation> observations;  ///< this step's Z behind H (fusion: evidence only)
  std::vector<std::uint32_t> links;    ///< neighbour ids A_i maintains (connectivity)
};

/// Bytes a share occupies on the radio: what the link model fragments and its bitrate cap
/// counts. Exactly the XCDR1 body of idl/swarm.idl's Share as Fast CDR writes it (the
/// 4-byte encapsulation not counted): step, src, pose, seq 24 B, the encoding octet, then
/// each sequence as a 4-byte length (aligned to 4) and its elements: h 4 B each, payload
/// 1 B each, links 4 B each, observations 8 B each but the last (cell 4 B + boolean 1 B,
/// the next one aligned to 4). tests/dds/convert_test.cpp checks it against Fast CDR.
inline std::size_t wire_bytes(const Share& s) {
  const auto pad4 = [](std::size_t n) { return (n + 3) & ~std::size_t{3}; };
  std::size_t n = 24 + 1;                           // step, src, pose, seq; encoding
  n = pad4(n) + 4 + 4 * s.h.size();                 // h
  n = pad4(n) + 4 + s.payload.size();               // payload
  n = pad4(n) + 4 + 4 * s.links.size();             // links
  n = pad4(n) + 4;                                  // observations
  if (!s.observations.empty()) n += 8 * (s.observations.size() - 1) + 5;
  return n;
}

/// 3. relay: what A_j receives at a step, every share from a UAV in range of j (and not
/// lost/delayed). The agent's input; over DDS it is assembled from the step's Relay (assemble_inbox).
struct Inbox {
  std::uint32_t step = 0;
  std::uint32_t dst = 0;
  PeerKey recipient{};  ///< as SensorReading::recipient
  std::vector<Share> shares;
};

/// Which of a relay's shares reach A_dst (the world's link model: range, losses, delay,
/// queues); the agent fuses only these.
struct Delivery {
  std::uint32_t dst = 0;
  PeerKey recipient{};                ///< as SensorReading::recipient
  std::vector<std::uint32_t> shares;  ///< indices into Relay::shares, ascending
};

/// 3a. The radio of one step, one sample world -> every agent: each share delivered to at
/// least one agent at this step, once, in (src, step) order (usually one per src; with a
/// bitrate cap two agents may get shares of one src from different steps), and one
/// delivery per active agent (dst ascending).
struct Relay {
  std::uint32_t step = 0;
  std::vector<Share> shares;
  std::vector<Delivery> deliveries;
};

struct AgentStats {
  std::uint32_t revisit_needed = 0;  ///< epsilon_{i,k} of (32)
  std::uint32_t revisit_now = 0;     ///< theta_{i,k} of (32)
  PlanStatus plan_status = PlanStatus::Ok;
  double plan_value = 0;
  std::uint32_t neighbours = 0;      ///< |N_i(k)| used in fusion
  std::uint32_t rejected = 0;        ///< inbox shares this agent refused
};

/// 4. act: A_i -> world, the executed turn and the plan.
struct Command {
  std::uint32_t step = 0;
  std::uint32_t agent = 0;
  Turn turn = Turn::Straight;
  std::vector<Pose> planned;
  AgentStats stats;
};

/// Instrumentation, not radio: the fused map Q_i for metrics (33)(35), and for the
/// recording (docs/RECORDING.md) the pheromone map (17) and the revisit switch k_i(c, k)
/// per cell (0 or 1) -- both empty unless recording.maps asks for them at this step.
struct MapTelemetry {
  std::uint32_t step = 0;
  std::uint32_t agent = 0;
  std::vector<float> q;
  std::vector<float> pheromone;
  std::vector<std::uint8_t> revisit;
};

/// What one agent produces in the act phase.
struct AgentOutput {
  Command command;
  MapTelemetry telemetry;
};

}  // namespace swarm
