#include "discovery.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/common/Locator.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include "participant.hpp"

namespace swarm::dds {

namespace {
std::mutex g_m;
std::optional<std::pair<DiscoveryMode, bool>> g_discovery;
int g_participant_id = -1;

// The world's GUID prefix as discovery server: fixed, so that clients can name it
// ("swarm" + 7 zero bytes). Unique per host and domain because hub_port is.
constexpr std::uint32_t kHubSocketBuffer = 8u << 20;
constexpr std::uint32_t kSpokeSocketBuffer = 1u << 20;
constexpr const char* kServerPrefix = "73.77.61.72.6d.00.00.00.00.00.00.00";

eprosima::fastrtps::rtps::Locator_t loopback(int port) {
  eprosima::fastrtps::rtps::Locator_t l;
  l.kind = LOCATOR_KIND_UDPv4;
  eprosima::fastrtps::rtps::IPLocator::setIPv4(l, 127, 0, 0, 1);
  l.port = static_cast<std::uint32_t>(port);  // 0: Fast DDS's well-known port of the participant id
  return l;
}
// Fast DDS moves a taken listening port on by itself (to the next participant's), so a
// second hub of the domain would listen where no participant looks for it: refuse it.
void require_free_port(int port, DiscoveryMode mode, int domain) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_ANY);
  const bool taken = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 && errno == EADDRINUSE;
  ::close(fd);
  if (taken)
    throw DdsError(std::string("--discovery ") + discovery_name(mode) + ": UDP port " + std::to_string(port) +
                   " (the world's discovery port of domain " + std::to_string(domain) +
                   ") is taken: another world of this domain with peers or server discovery runs on this host; "
                   "use another --domain (docs/DEPLOYMENT.md \"Discovery\")");
}
}  // namespace

DiscoveryMode parse_discovery(const std::string& source, const std::string& value) {
  if (value == "simple") return DiscoveryMode::Simple;
  if (value == "peers") return DiscoveryMode::Peers;
  if (value == "server") return DiscoveryMode::Server;
  throw std::invalid_argument(source + "=" + value + ": expected simple, peers or server (docs/DEPLOYMENT.md \"Discovery\")");
}

const char* discovery_name(DiscoveryMode m) {
  switch (m) {
    case DiscoveryMode::Simple: return "simple";
    case DiscoveryMode::Peers: return "peers";
    case DiscoveryMode::Server: return "server";
  }
  return "?";
}

int hub_port(int domain) { return 7400 + 250 * domain + 2; }

void use_discovery(DiscoveryMode mode, bool hub, int participant_id) {
  std::lock_guard<std::mutex> l(g_m);
  g_discovery = {mode, hub};
  g_participant_id = participant_id;
}

namespace {
std::pair<DiscoveryMode, bool> process_discovery() {
  std::lock_guard<std::mutex> l(g_m);
  if (g_discovery) return *g_discovery;
  if (const char* env = std::getenv("SWARM_DISCOVERY"); env && *env) return {parse_discovery("SWARM_DISCOVERY", env), false};
  return {DiscoveryMode::Simple, false};
}
}  // namespace

const char* process_discovery_name() { return discovery_name(process_discovery().first); }

void apply_discovery(eprosima::fastdds::dds::DomainParticipantQos& pqos, int domain) {
  const auto [mode, hub] = process_discovery();
  if (mode == DiscoveryMode::Simple) return;
  namespace rtps = eprosima::fastrtps::rtps;
  if (hub) require_free_port(hub_port(domain), mode, domain);
  {
    std::lock_guard<std::mutex> l(g_m);
    if (g_participant_id >= 0 && g_discovery) pqos.wire_protocol().participant_id = g_participant_id;
  }
  auto& b = pqos.wire_protocol().builtin;
  // An explicit unicast list and no multicast list: Fast DDS then opens no multicast
  // socket and announces only these locators.
  b.metatrafficMulticastLocatorList.clear();
  b.metatrafficUnicastLocatorList.clear();
  b.metatrafficUnicastLocatorList.push_back(loopback(hub ? hub_port(domain) : 0));
  b.initialPeersList.clear();
  // Every participant's discovery traffic arrives at the world's one UDP socket: with
  // the default 208 KB buffer the kernel dropped thousands of datagrams at N = 64..128
  // (UdpRcvbufErrors) and the reliable discovery never caught up. The kernel caps the
  // request at net.core.rmem_max (docs/DEPLOYMENT.md "Limits").
  const std::uint32_t buffer = hub ? kHubSocketBuffer : kSpokeSocketBuffer;
  auto& t = pqos.transport();
  if (t.listen_socket_buffer_size == 0) t.listen_socket_buffer_size = buffer;
  for (auto& d : t.user_transports)
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(d); udp && udp->receiveBufferSize == 0)
      udp->receiveBufferSize = buffer;
  if (mode == DiscoveryMode::Peers) {
    b.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SIMPLE;
    if (!hub) b.initialPeersList.push_back(loopback(hub_port(domain)));
    return;
  }
  if (hub) {
    b.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::SERVER;
    std::istringstream(kServerPrefix) >> pqos.wire_protocol().prefix;
  } else {
    b.discovery_config.discoveryProtocol = rtps::DiscoveryProtocol_t::CLIENT;
    rtps::RemoteServerAttributes server;
    server.ReadguidPrefix(kServerPrefix);
    server.metatrafficUnicastLocatorList.push_back(loopback(hub_port(domain)));
    b.discovery_config.m_DiscoveryServers.clear();
    b.discovery_config.m_DiscoveryServers.push_back(server);
  }
}

}  // namespace swarm::dds
