// `swarm replay --dds` (docs/VIEW.md "Replay onto DDS"), transport-free part: the recorded
// messages of one step of recording.mcap back into the plain structs a live world
// publishes (the StepRecord and targets of swarm/ground_truth) and the per-UAV plan and
// maps of swarm/maps, and when each step is due. The DDS shell (replay_dds.cpp) reads the
// file, feeds the messages in and publishes what comes out.
#pragma once

#include <cstdint>
#include <vector>

#include "encode.hpp"
#include "frame.hpp"
#include "lockstep.hpp"
#include "world.hpp"

namespace swarm::view {

/// One UAV of a recorded step as swarm/maps carries it.
struct ReplayedUav {
  int id = 0;
  std::vector<Pose> planned;
  RecordedMaps maps;  ///< the layers recorded at this step (none: the UAV had no command)
};

struct ReplayedStep {
  std::uint32_t step = 0;
  /// metrics (the /metrics row), trajectory (the active UAVs of /uavs: pose and position;
  /// turn 'a' and PlanStatus::Ok, which the recording does not hold), edges and maintained
  /// edges: what the world's ground truth of the step carried.
  StepRecord record;
  std::vector<TargetState> targets;
  std::vector<ReplayedUav> uavs;  ///< the active UAVs, in /uavs order
};

/// The messages of one recorded step (topic and message bytes; the schema is not read):
/// /uavs and /metrics are required, every `/uav<i>/<layer>` grid goes through
/// decode_grid, other topics are ignored. Throws std::invalid_argument naming the step,
/// the topic and what is wrong (a missing message, a bad field, a grid of a UAV that is
/// not in /uavs or of the wrong size).
ReplayedStep replayed_step(std::uint32_t step, const std::vector<EncodedMessage>& messages, std::size_t cells);

/// Seconds after the first step's publication at which `step` is due, at `speed`
/// recorded seconds per second of wall clock; 0 for every step when speed is 0 (as fast
/// as possible).
double replay_due_s(std::uint32_t step, std::uint32_t first, double dt_s, double speed);

}  // namespace swarm::view
