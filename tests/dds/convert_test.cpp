// Every IDL conversion of common/dds/convert.hpp: each field survives the round trip to
// the generated types and back, maps bit for bit (the DDS system must hand Agent and
// World exactly what the embedded engine does), the act sample carries the fused map, and
// the conversions that can meet a malformed sample say so instead of guessing.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <utility>

#include "dds/convert.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace swarm::dds {
namespace {

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

PeerKey key(std::uint8_t first) {
  PeerKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(first + i);
  return k;
}

Share sample_share() {
  Share s;
  s.step = 17;
  s.src = 3;
  s.pose = {{12, 40}, 5};
  s.h = {-6.0f, 0.0f, -0.0f, 1e-30f, 0.1f, std::numeric_limits<float>::denorm_min()};
  s.observations = {{4, true}, {5, false}};
  s.links = {1, 4};
  return s;
}

TEST(Convert, PoseRoundTrip) {
  const Pose p{{7, 3}, 6};
  EXPECT_EQ(from_idl(to_idl(p)), p);
}

TEST(Convert, ShareRoundTripKeepsEveryFieldAndTheMapBits) {
  const Share s = sample_share();
  idl::Share wire = to_idl_copy(s);
  EXPECT_EQ(wire.h().size(), s.h.size());
  const Share back = from_idl(std::move(wire));
  EXPECT_EQ(back.step, 17u);
  EXPECT_EQ(back.src, 3u);
  EXPECT_EQ(back.pose, s.pose);
  EXPECT_TRUE(same_bits(back.h, s.h));  // -0.0 and the denormal too
  ASSERT_EQ(back.observations.size(), 2u);
  EXPECT_EQ(back.observations[0].cell_index, 4u);
  EXPECT_TRUE(back.observations[0].detected);
  EXPECT_FALSE(back.observations[1].detected);
  EXPECT_EQ(back.links, (std::vector<std::uint32_t>{1, 4}));
  EXPECT_EQ(back.seq, 0u);
  EXPECT_EQ(back.encoding, ShareEncoding::Float32);
}

TEST(Convert, EncodedShareRoundTripKeepsSeqEncodingAndPayload) {
  Share s = sample_share();
  s.h.clear();
  s.seq = 41;
  s.encoding = ShareEncoding::Delta16;
  s.payload = {1, 0, 0xff, 0x7f};
  const Share back = from_idl(to_idl_copy(s));
  EXPECT_EQ(back.seq, 41u);
  EXPECT_EQ(back.encoding, ShareEncoding::Delta16);
  EXPECT_EQ(back.payload, s.payload);
  EXPECT_TRUE(back.h.empty());
}

/// wire_bytes (messages.hpp) is exactly what Fast CDR writes after the encapsulation,
/// for every mix of sequence lengths (the padding between them included).
TEST(Convert, WireBytesIsTheSerialisedSizeOfTheShare) {
  for (std::size_t h : {0u, 1u, 2500u})
    for (std::size_t p : {0u, 1u, 2u, 3u, 5u})
      for (std::size_t l : {0u, 1u, 3u})
        for (std::size_t o : {0u, 1u, 2u, 29u}) {
          Share s = sample_share();
          s.h.assign(h, 0.5f);
          s.payload.assign(p, 7);
          s.links.assign(l, 1);
          s.observations.assign(o, Observation{3, true});
          const std::size_t expected = wire_bytes(s);
          idl::Share wire = to_idl(std::move(s));
          idl::SharePubSubType type;
          eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&wire)() + 8);
          ASSERT_TRUE(type.serialize(&wire, &payload));
          EXPECT_EQ(expected, payload.length - 4u) << h << " " << p << " " << l << " " << o;
        }
}

TEST(Convert, RelayRoundTripKeepsEveryShareAndEveryDelivery) {
  Relay r;
  r.step = 9;
  r.shares = {sample_share(), sample_share()};
  r.shares[1].src = 4;
  r.deliveries = {{2, key(40), {1, 3, 4}}, {5, key(41), {}}};
  const Relay back = from_idl(to_idl_copy(r));
  ASSERT_EQ(back.deliveries.size(), 2u);
  EXPECT_EQ(back.deliveries[0].dst, 2u);
  EXPECT_EQ(back.deliveries[0].recipient, key(40));
  EXPECT_EQ(back.deliveries[0].shares, (std::vector<std::uint32_t>{1, 3, 4}));
  EXPECT_EQ(back.deliveries[1].dst, 5u);
  EXPECT_EQ(back.deliveries[1].recipient, key(41));
  EXPECT_TRUE(back.deliveries[1].shares.empty());
  EXPECT_EQ(back.step, 9u);
  ASSERT_EQ(back.shares.size(), 2u);
  EXPECT_EQ(back.shares[0].src, 3u);
  EXPECT_EQ(back.shares[1].src, 4u);
  EXPECT_TRUE(same_bits(back.shares[0].h, r.shares[0].h));
  EXPECT_EQ(back.shares[1].links, r.shares[1].links);
}

TEST(Convert, ReadingRoundTripKeepsTheRecipient) {
  SensorReading r;
  r.step = 5;
  r.agent = 4;
  r.recipient = key(7);
  r.pose = {{2, 3}, 1};
  r.observations = {{0, false}, {11, true}};
  const SensorReading back = from_idl(to_idl_copy(r));
  EXPECT_EQ(back.step, 5u);
  EXPECT_EQ(back.agent, 4u);
  EXPECT_EQ(back.recipient, key(7));
  EXPECT_EQ(back.pose, r.pose);
  ASSERT_EQ(back.observations.size(), 2u);
  EXPECT_EQ(back.observations[1].cell_index, 11u);
  EXPECT_TRUE(back.observations[1].detected);
}

AgentOutput sample_output() {
  AgentOutput out;
  out.command.step = 8;
  out.command.agent = 2;
  out.command.turn = Turn::Right;
  out.command.planned = {{{1, 1}, 0}, {{2, 1}, 0}};
  out.command.stats = {3, 1, PlanStatus::ConstraintsRelaxed, -1.25, 2, 1};
  out.telemetry = {8, 2, {-1.5f, 0.25f, std::numeric_limits<float>::denorm_min()}, {0.5f, 0, 2.25f}, {1, 0, 1}};
  return out;
}

TEST(Convert, ActSampleCarriesTheCommandAndTheFusedMap) {
  const AgentOutput out = sample_output();
  idl::Command wire = to_idl_copy(out);
  EXPECT_EQ(wire.q().size(), 3u);
  const AgentOutput back = from_idl(std::move(wire));
  EXPECT_EQ(back.command.step, 8u);
  EXPECT_EQ(back.command.agent, 2u);
  EXPECT_EQ(back.command.turn, Turn::Right);
  EXPECT_EQ(back.command.planned, out.command.planned);
  EXPECT_EQ(back.command.stats.revisit_needed, 3u);
  EXPECT_EQ(back.command.stats.revisit_now, 1u);
  EXPECT_EQ(back.command.stats.plan_status, PlanStatus::ConstraintsRelaxed);
  EXPECT_EQ(back.command.stats.plan_value, -1.25);
  EXPECT_EQ(back.command.stats.neighbours, 2u);
  EXPECT_EQ(back.command.stats.rejected, 1u);
  EXPECT_EQ(back.telemetry.step, 8u);
  EXPECT_EQ(back.telemetry.agent, 2u);
  EXPECT_TRUE(same_bits(back.telemetry.q, out.telemetry.q));
  EXPECT_TRUE(same_bits(back.telemetry.pheromone, out.telemetry.pheromone));
  EXPECT_EQ(back.telemetry.revisit, (std::vector<std::uint8_t>{1, 0, 1}));
}

TEST(Convert, OutOfRangeTurnIsKeptForTheCheckToRefuse) {
  idl::Command wire = to_idl_copy(sample_output());
  wire.turn(7);
  const AgentOutput back = from_idl(std::move(wire));
  EXPECT_EQ(static_cast<int>(back.command.turn), 7);
  EXPECT_EQ(check_message(back, MissionShape{2, 3, 1}), RejectReason::BadTurn);
}

TEST(Convert, StatusRoundTripAndAnUnknownStateIsReported) {
  const StatusMessage s{3, ProcessState::Stopping, 41, "abc", "w-1", "done"};
  StatusMessage back;
  ASSERT_TRUE(from_idl(to_idl(s), back));
  EXPECT_EQ(back.agent, 3u);
  EXPECT_EQ(back.state, ProcessState::Stopping);
  EXPECT_EQ(back.step, 41u);
  EXPECT_EQ(back.mission_hash, "abc");
  EXPECT_EQ(back.world_id, "w-1");
  EXPECT_EQ(back.detail, "done");
  idl::Status odd = to_idl(s);
  odd.state("FLYING");
  EXPECT_FALSE(from_idl(odd, back));
}

TEST(Convert, MissionAnnouncementRoundTrip) {
  const MissionAnnouncement m{"name: x\n", 4, "w-2", "0123456789abcdef"};
  const MissionAnnouncement back = from_idl(to_idl(m));
  EXPECT_EQ(back.config_yaml, m.config_yaml);
  EXPECT_EQ(back.team_size, 4u);
  EXPECT_EQ(back.world_id, "w-2");
  EXPECT_EQ(back.mission_hash, m.mission_hash);
}

TEST(Convert, UavMapsRoundTripKeepsThePlanAndEveryLayerBitForBit) {
  MapsSample m;
  m.step = 41;
  m.maps.id = 3;
  m.planned = {{{4, 5}, 2}, {{5, 5}, 1}};
  m.maps.probability = {0.1f, std::numeric_limits<float>::denorm_min(), 0.9999999f};
  m.maps.uncertainty = {1.0f, 0.3f, 1e-30f};
  m.maps.revisit = {0.0f, 1.0f, 1.0f};  // pheromone not recorded: empty
  const MapsSample copy = m;
  const MapsSample back = from_idl(to_idl(MapsSample(m)));
  EXPECT_EQ(back.step, 41u);
  EXPECT_EQ(back.maps.id, 3);
  EXPECT_EQ(back.planned, copy.planned);
  EXPECT_TRUE(same_bits(back.maps.probability, copy.maps.probability));
  EXPECT_TRUE(same_bits(back.maps.uncertainty, copy.maps.uncertainty));
  EXPECT_TRUE(back.maps.pheromone.empty());
  EXPECT_TRUE(same_bits(back.maps.revisit, copy.maps.revisit));
}

TEST(Convert, GroundTruthTakesPosesEdgesMetricsAndTargetsFromTheStep) {
  StepRecord rec;
  rec.metrics.step = 12;
  rec.metrics.t = 1.2;
  rec.metrics.lambda2 = 0.5;
  rec.metrics.lambda2_maintained = 0.25;
  rec.metrics.deviation = 0.0625;
  rec.metrics.deviation_literal = 0.125;
  rec.metrics.links = 1;
  rec.metrics.messages_sent = 6;
  rec.edges = {{1, 2}, {2, 3}};
  rec.maintained_edges = {{2, 3}};
  rec.trajectory = {{12, 1, {{3, 4}, 2}, {250, 350}, 's', PlanStatus::Ok},
                    {12, 2, {{5, 4}, 0}, {450, 350}, 'l', PlanStatus::Ok}};
  const idl::GroundTruth gt = to_idl(rec, {{1, {9, 9}, true, false}});
  EXPECT_EQ(gt.step(), 12u);
  ASSERT_EQ(gt.poses().size(), 2u);
  EXPECT_EQ(gt.poses()[1].agent(), 2u);
  EXPECT_EQ(gt.poses()[1].pose().m(), 5);
  EXPECT_EQ(gt.poses()[1].x(), 450);
  ASSERT_EQ(gt.links().size(), 2u);
  EXPECT_EQ(gt.links()[0].a(), 1u);
  EXPECT_EQ(gt.links()[0].b(), 2u);
  ASSERT_EQ(gt.maintained_links().size(), 1u);
  EXPECT_EQ(gt.maintained_links()[0].a(), 2u);
  EXPECT_EQ(gt.maintained_links()[0].b(), 3u);
  ASSERT_EQ(gt.targets().size(), 1u);
  EXPECT_TRUE(gt.targets()[0].detected());
  EXPECT_FALSE(gt.targets()[0].confirmed());
  EXPECT_EQ(gt.lambda2(), 0.5);
  EXPECT_EQ(gt.metrics().t(), 1.2);
  EXPECT_EQ(gt.metrics().messages_sent(), 6u);
  EXPECT_EQ(gt.metrics().lambda2_maintained(), 0.25);
  EXPECT_EQ(gt.metrics().deviation(), 0.0625);
  EXPECT_EQ(gt.metrics().deviation_literal(), 0.125);
  // And back, as swarm-view reads it.
  const TruthSample back = from_idl(gt);
  EXPECT_EQ(back.record.metrics.step, 12u);
  EXPECT_EQ(back.record.metrics.deviation_literal, 0.125);
  EXPECT_EQ(back.record.metrics.messages_sent, 6u);
  ASSERT_EQ(back.record.trajectory.size(), 2u);
  EXPECT_EQ(back.record.trajectory[1].agent, 2);
  EXPECT_EQ(back.record.trajectory[1].pose.cell.m, 5);
  EXPECT_EQ(back.record.trajectory[1].pos.x, 450);
  EXPECT_EQ(back.record.edges, rec.edges);
  EXPECT_EQ(back.record.maintained_edges, rec.maintained_edges);
  ASSERT_EQ(back.targets.size(), 1u);
  EXPECT_EQ(back.targets[0].cell.m, 9);
  EXPECT_TRUE(back.targets[0].detected);
}

}  // namespace
}  // namespace swarm::dds
