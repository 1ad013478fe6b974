// Every conversion between the IDL types (swarm.idl, generated) and the plain structs of
// the core and the protocol layers. Lossless in both directions (maps are float on both
// sides), so the DDS system hands Agent and World exactly what the embedded engine does.
// The rvalue overloads move the maps instead of copying them (one copy per map per
// message was measurable at N = 16).
#pragma once

#include <vector>

#include "frame.hpp"
#include "lockstep.hpp"
#include "swarm/messages.hpp"
#include "swarm/protocol.hpp"
#include "swarm_idl/swarm.h"

namespace swarm::dds {

idl::GridPose to_idl(const Pose& p);
Pose from_idl(const idl::GridPose& p);

idl::SensorReading to_idl(SensorReading&& r);
SensorReading from_idl(idl::SensorReading&& r);

idl::Share to_idl(Share&& s);
Share from_idl(idl::Share&& s);

idl::Relay to_idl(Relay&& r);
Relay from_idl(idl::Relay&& r);


/// The act sample: the command with the fused map (telemetry.q) inside.
idl::Command to_idl(AgentOutput&& out);
AgentOutput from_idl(idl::Command&& c);

idl::Status to_idl(const StatusMessage& s);
/// False when the state names no ProcessState (the caller counts status.bad_state).
bool from_idl(const idl::Status& s, StatusMessage& out);

idl::MissionAnnouncement to_idl(const MissionAnnouncement& m);
MissionAnnouncement from_idl(const idl::MissionAnnouncement& m);

/// The ground truth of a finished step: poses from its trajectory rows, the edges of its
/// communication graph, its metrics, and the targets' states.
idl::GroundTruth to_idl(const StepRecord& rec, const std::vector<TargetState>& targets);
/// What an observer (swarm-view) gets back from a ground truth: the step's metrics,
/// poses (trajectory rows without turn and plan status: turn 'a', PlanStatus::Ok),
/// links and maintained links, and the targets' states.
struct TruthSample {
  StepRecord record;
  std::vector<TargetState> targets;
};
TruthSample from_idl(const idl::GroundTruth& gt);

/// swarm/maps (`swarm replay --dds`, docs/DDS.md "Replay onto DDS"): one UAV's plan and
/// recorded map layers at one step.
struct MapsSample {
  std::uint32_t step = 0;
  std::vector<Pose> planned;
  RecordedMaps maps;  ///< maps.id is the agent
};
idl::UavMaps to_idl(MapsSample&& s);
MapsSample from_idl(idl::UavMaps&& m);

/// Copies for callers that keep the original (tests, the spoofing tool).
template <class T>
auto to_idl_copy(T value) {
  return to_idl(std::move(value));
}

}  // namespace swarm::dds
