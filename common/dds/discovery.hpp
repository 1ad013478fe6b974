// How the participants of a mission find each other (docs/DEPLOYMENT.md "Discovery"):
// Fast DDS 2.9 built-ins only, chosen per process like the domain.
//   simple  SIMPLE discovery, multicast on every interface (Fast DDS's default): works
//           across hosts, containers and namespaces.
//   peers   SIMPLE discovery, multicast off, a star on loopback: the world's participant
//           listens at the fixed port hub_port(domain) and every other participant lists
//           it as its only initial peer. Agents never learn of each other (no agent
//           reads another agent), so discovery grows with N, not N^2. One host only.
//   server  Discovery server on loopback: the world's participant is the SERVER at
//           hub_port(domain), every other participant a CLIENT of it. One host only.
#pragma once

#include <string>

namespace eprosima::fastdds::dds {
class DomainParticipantQos;
}

namespace swarm::dds {

enum class DiscoveryMode { Simple, Peers, Server };

/// "simple", "peers", "server" -> the mode; anything else throws std::invalid_argument
/// naming `source` (the option or variable), the value and the accepted values.
DiscoveryMode parse_discovery(const std::string& source, const std::string& value);
const char* discovery_name(DiscoveryMode m);

/// The world's discovery port with peers/server: PB + DG * domain + 2. Offsets 2..9 of a
/// domain's 250 ports are unused by the RTPS port scheme (0, 1: multicast; 10 + 2p,
/// 11 + 2p: participant p).
int hub_port(int domain);

/// The discovery of every participant this process creates from now on; `hub`: this
/// process is the one the others find (the world). Set once by resolve_dds_options.
/// Unset, a process uses $SWARM_DISCOVERY (else simple) as a non-hub (swarm-view).
/// `participant_id` >= 0 (the agent's id; the world 0): with peers/server the participant
/// takes that RTPS participant id instead of probing for one (Fast DDS tries 100 ports,
/// so the 101st participant of a domain on one host found none).
void use_discovery(DiscoveryMode mode, bool hub, int participant_id = -1);

/// Rewrites the discovery part of a participant QoS for the process's mode (simple:
/// unchanged, the profile decides).
void apply_discovery(eprosima::fastdds::dds::DomainParticipantQos& pqos, int domain);

/// The discovery this process's participants use (for its log).
const char* process_discovery_name();

}  // namespace swarm::dds
