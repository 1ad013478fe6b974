// Conversions between the IDL types (swarm.idl, generated) and the plain core message
// structs (swarm/messages.hpp). Lossless in both directions: maps are float on both
// sides, so the DDS system hands Agent and World exactly what the embedded engine does.
#pragma once

#include "swarm/messages.hpp"
#include "swarm_idl/swarm.h"

namespace swarm::dds {

idl::GridPose to_idl(const Pose& p);
Pose from_idl(const idl::GridPose& p);

idl::SensorReading to_idl(const SensorReading& r);
SensorReading from_idl(const idl::SensorReading& r);

idl::Share to_idl(const Share& s);
Share from_idl(const idl::Share& s);

idl::Inbox to_idl(const Inbox& b);
Inbox from_idl(const idl::Inbox& b);

idl::Command to_idl(const Command& c);
Command from_idl(const idl::Command& c);
/// The act sample: the command with the fused map (telemetry.q) inside.
idl::Command to_idl(const AgentOutput& out);
/// Splits an act sample into the command and the telemetry World::finish_step takes.
AgentOutput from_idl(idl::Command&& c);

idl::MapTelemetry to_idl(const MapTelemetry& m);
MapTelemetry from_idl(const idl::MapTelemetry& m);

/// Moving variants for the large maps (avoid one copy of H / Q per message).
Share from_idl(idl::Share&& s);
MapTelemetry from_idl(idl::MapTelemetry&& m);

}  // namespace swarm::dds
