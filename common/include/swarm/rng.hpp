// Counter-based randomness (DESIGN.md sec. 5): every draw is a pure function of
// (seed, purpose, step, agent, cell), never of call order, so the embedded engine and
// the distributed system draw the same numbers whatever order messages arrive in.
#pragma once

#include <cstdint>

namespace swarm {

enum class Purpose : std::uint64_t {
  Sensor = 1,         ///< Z_{i,c,k}
  LinkLoss = 2,       ///< loss of a share from agent to cell(=destination id)
  TargetPlacement = 3,
  UavPlacement = 4,
  UavHeading = 5,
  // The link models (docs/CONFIG.md, "Link models"): agent = src; cell = dst, plus 65 *
  // the share's age in steps for a share sent from a queue, so a share of step k decided at
  // k + a draws apart from the share of step k + a (at age 0 cell = dst: LinkLoss is then
  // the draw the disk model always made).
  LinkShadowing = 6,   ///< two draws: cell dst and dst + 65 * 65 (Box-Muller)
  LinkFragment = 7,    ///< share error (fragments) of the log-distance model
  LinkBurstState = 8,  ///< Gilbert-Elliott transition of (src, dst) at a step
  LinkBurstLoss = 9,   ///< Gilbert-Elliott loss in the current state
  LinkJam = 10,        ///< extra loss of a jamming region
  LinkPairLoss = 11,   ///< extra i.i.d. loss of a comm.link.pairs override
};

/// SplitMix64 finaliser: a bijective avalanche mix of 64 bits.
constexpr std::uint64_t mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

constexpr std::uint64_t counter_hash(std::uint64_t seed, Purpose purpose, std::uint64_t step, std::uint64_t agent,
                                     std::uint64_t cell) {
  std::uint64_t h = mix64(seed);
  h = mix64(h ^ static_cast<std::uint64_t>(purpose));
  h = mix64(h ^ step);
  h = mix64(h ^ agent);
  return mix64(h ^ cell);
}

/// Uniform in [0, 1) with 53 random bits.
constexpr double counter_uniform(std::uint64_t seed, Purpose purpose, std::uint64_t step, std::uint64_t agent,
                                 std::uint64_t cell) {
  return static_cast<double>(counter_hash(seed, purpose, step, agent, cell) >> 11) * 0x1.0p-53;
}

}  // namespace swarm
