// common/dds/discovery.*: the three settings turn into the participant QoS they promise
// (docs/DEPLOYMENT.md "Discovery"), and a bad value names the option and the value.
#include <gtest/gtest.h>

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastrtps/utils/IPLocator.h>

#include <sstream>

#include "dds/discovery.hpp"

namespace sd = swarm::dds;
namespace rtps = eprosima::fastrtps::rtps;
using eprosima::fastdds::dds::DomainParticipantQos;

namespace {
std::string where(const rtps::Locator_t& l) {
  return rtps::IPLocator::ip_to_string(l) + ":" + std::to_string(l.port);
}
DomainParticipantQos with(sd::DiscoveryMode m, bool hub, int domain) {
  sd::use_discovery(m, hub);
  DomainParticipantQos q;
  sd::apply_discovery(q, domain);
  return q;
}
}  // namespace

TEST(Discovery, ParsesTheThreeSettingsAndNamesABadOne) {
  EXPECT_EQ(sd::parse_discovery("--discovery", "simple"), sd::DiscoveryMode::Simple);
  EXPECT_EQ(sd::parse_discovery("--discovery", "peers"), sd::DiscoveryMode::Peers);
  EXPECT_EQ(sd::parse_discovery("--discovery", "server"), sd::DiscoveryMode::Server);
  try {
    sd::parse_discovery("SWARM_DISCOVERY", "Peers");
    FAIL() << "accepted 'Peers'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SWARM_DISCOVERY=Peers: expected simple, peers or server"), std::string::npos)
        << e.what();
  }
}

TEST(Discovery, HubPortIsTheFreeOffsetOfTheDomain) {
  EXPECT_EQ(sd::hub_port(0), 7402);
  EXPECT_EQ(sd::hub_port(42), 17902);
  EXPECT_EQ(sd::hub_port(232), 65402);
}

TEST(Discovery, SimpleLeavesTheProfileAlone) {
  const auto q = with(sd::DiscoveryMode::Simple, true, 42);
  const DomainParticipantQos plain;
  EXPECT_EQ(q.wire_protocol().builtin.discovery_config.discoveryProtocol, rtps::DiscoveryProtocol_t::SIMPLE);
  EXPECT_TRUE(q.wire_protocol().builtin.metatrafficUnicastLocatorList.empty());
  EXPECT_TRUE(q.wire_protocol().builtin.initialPeersList.empty());
  EXPECT_EQ(q.wire_protocol().builtin.metatrafficMulticastLocatorList, plain.wire_protocol().builtin.metatrafficMulticastLocatorList);
}

TEST(Discovery, PeersIsAStarOnLoopbackWithoutMulticast) {
  // The domain's hub port must be free for the hub (it probes it): 231 is used by no test.
  const auto world = with(sd::DiscoveryMode::Peers, true, 231);
  const auto& wb = world.wire_protocol().builtin;
  EXPECT_EQ(wb.discovery_config.discoveryProtocol, rtps::DiscoveryProtocol_t::SIMPLE);
  EXPECT_TRUE(wb.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(wb.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_EQ(where(*wb.metatrafficUnicastLocatorList.begin()), "127.0.0.1:65152");
  EXPECT_TRUE(wb.initialPeersList.empty());

  const auto agent = with(sd::DiscoveryMode::Peers, false, 231);
  const auto& ab = agent.wire_protocol().builtin;
  EXPECT_TRUE(ab.metatrafficMulticastLocatorList.empty());
  ASSERT_EQ(ab.metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_EQ(where(*ab.metatrafficUnicastLocatorList.begin()), "127.0.0.1:0");  // the participant id's port
  ASSERT_EQ(ab.initialPeersList.size(), 1u);
  EXPECT_EQ(where(*ab.initialPeersList.begin()), "127.0.0.1:65152");
}

TEST(Discovery, ServerIsTheWorldAndClientsNameIt) {
  const auto world = with(sd::DiscoveryMode::Server, true, 231);
  EXPECT_EQ(world.wire_protocol().builtin.discovery_config.discoveryProtocol, rtps::DiscoveryProtocol_t::SERVER);
  std::ostringstream prefix;
  prefix << world.wire_protocol().prefix;
  EXPECT_EQ(prefix.str(), "73.77.61.72.6d.00.00.00.00.00.00.00");

  const auto agent = with(sd::DiscoveryMode::Server, false, 231);
  const auto& dc = agent.wire_protocol().builtin.discovery_config;
  EXPECT_EQ(dc.discoveryProtocol, rtps::DiscoveryProtocol_t::CLIENT);
  ASSERT_EQ(dc.m_DiscoveryServers.size(), 1u);
  EXPECT_EQ(dc.m_DiscoveryServers.front().guidPrefix, world.wire_protocol().prefix);
  ASSERT_EQ(dc.m_DiscoveryServers.front().metatrafficUnicastLocatorList.size(), 1u);
  EXPECT_EQ(where(*dc.m_DiscoveryServers.front().metatrafficUnicastLocatorList.begin()), "127.0.0.1:65152");
}
