// check_cdr / max_cdr_size (common/dds/wire_check.hpp) against the generated code of
// idl/swarm.idl: a sample at every bound is accepted and fits max_cdr_size; one element
// over any bound is TooLarge; every truncation, a length past the end, a boolean 7 and a
// foreign encapsulation are BadEncoding; and (the property that matters) whatever the
// walk accepts, the generated deserialize decodes without throwing and within the
// bounds. A type of swarm.idl whose walk differs fails here.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include "dds/participant.hpp"
#include "dds/wire_check.hpp"
#include "swarm/config.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace swarm::dds {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

MessageBounds small_bounds() {
  MessageBounds b;
  b.cells = 30;
  b.payload = 61;
  b.observations = 9;
  b.team = 4;
  b.relay = 6;
  b.horizon = 3;
  b.targets = 5;
  return b;
}

template <class PST, class T>
std::vector<std::uint8_t> bytes_of(T& sample) {
  PST type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)() + 8);
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return {payload.data, payload.data + payload.length};
}

std::string text(std::size_t n) { return std::string(n, 'a'); }

idl::Share full_share(const MessageBounds& b) {
  idl::Share s;
  s.step(7);
  s.src(2);
  s.h().assign(b.cells, 0.25f);
  s.payload().assign(b.payload, 1);
  s.links().assign(b.team, 1);
  s.observations().resize(b.observations);
  for (auto& o : s.observations()) o.detected(true);
  return s;
}
idl::SensorReading full_reading(const MessageBounds& b) {
  idl::SensorReading r;
  r.observations().resize(b.observations);
  return r;
}
idl::Relay full_relay(const MessageBounds& b) {
  idl::Relay r;
  r.shares().assign(b.relay, full_share(b));
  idl::Delivery d;
  d.shares().assign(b.team, 1);
  r.deliveries().assign(b.team, d);
  return r;
}
idl::Command full_command(const MessageBounds& b) {
  idl::Command c;
  c.planned().resize(b.horizon);
  c.q().assign(b.cells, 1.0f);
  c.pheromone().assign(b.cells, 1.0f);
  c.revisit().assign(b.cells, 1);
  c.stats().plan_value(3.5);
  return c;
}
idl::MapSample full_map(const MessageBounds& b) {
  idl::MapSample m;
  m.q().assign(b.cells, 1.0f);
  return m;
}
idl::UavMaps full_uav_maps(const MessageBounds& b) {
  idl::UavMaps m;
  m.planned().resize(b.horizon);
  m.probability().assign(b.cells, 0.5f);
  m.uncertainty().assign(b.cells, 1.0f);
  m.pheromone().assign(b.cells, 2.0f);
  m.revisit().assign(b.cells, 1.0f);
  return m;
}
idl::MissionAnnouncement full_mission(const MessageBounds&) {
  idl::MissionAnnouncement m;
  m.config_yaml(text(kMaxMissionTextBytes));
  m.world_id(text(kMaxWorldIdBytes));
  m.mission_hash(text(kMissionHashBytes));
  return m;
}
idl::Status full_status(const MessageBounds&) {
  idl::Status s;
  s.state(text(kMaxStateBytes));
  s.mission_hash(text(kMissionHashBytes));
  s.world_id(text(kMaxWorldIdBytes));
  s.detail(text(kMaxDetailBytes));
  return s;
}
idl::GroundTruth full_truth(const MessageBounds& b) {
  idl::GroundTruth g;
  g.poses().resize(b.team);
  for (auto& p : g.poses()) p.active(true);
  g.targets().resize(b.targets);
  g.links().resize(b.team * (b.team - 1) / 2);
  g.maintained_links().resize(b.team * (b.team - 1) / 2);
  g.lambda2(0.5);
  return g;
}

// Each case: a sample at every bound, and the ways to make it one over a bound.
template <class T, class PST>
struct Case {
  T (*full)(const MessageBounds&);
  std::vector<void (*)(T&)> over;
};

template <class T, class PST>
void check_type(const Case<T, PST>& c) {
  const auto b = small_bounds();
  T full = c.full(b);
  const auto bytes = bytes_of<PST>(full);
  SCOPED_TRACE(PST().getName());
  EXPECT_EQ(check_cdr<T>(bytes.data(), bytes.size(), b), RejectReason::Ok);
  EXPECT_LE(bytes.size(), max_cdr_size<T>(b));
  // Generous, not absurd: within 4x the largest sample plus 256 bytes.
  EXPECT_LE(max_cdr_size<T>(b), 4 * bytes.size() + 256);
  for (auto grow : c.over) {
    T big = c.full(b);
    grow(big);
    const auto over = bytes_of<PST>(big);
    EXPECT_EQ(check_cdr<T>(over.data(), over.size(), b), RejectReason::TooLarge);
  }
  for (std::size_t n = 0; n < bytes.size(); ++n)
    ASSERT_EQ(check_cdr<T>(bytes.data(), n, b), RejectReason::BadEncoding) << "prefix of " << n << " bytes";
  auto foreign = bytes;
  foreign[1] = 2;  // PL_CDR: not what our writers send
  EXPECT_EQ(check_cdr<T>(foreign.data(), foreign.size(), b), RejectReason::BadEncoding);

  // Random corruption of the valid bytes: what the walk accepts decodes, within bounds.
  std::mt19937 rng(12345);
  BoundedType<T, PST> type(b);
  int accepted = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    auto m = bytes;
    const int flips = 1 + static_cast<int>(rng() % 4);
    for (int f = 0; f < flips; ++f) m[4 + rng() % (m.size() - 4)] = static_cast<std::uint8_t>(rng());
    if (rng() % 3 == 0) m.resize(4 + rng() % (m.size() - 4));
    const RejectReason why = check_cdr<T>(m.data(), m.size(), b);
    SerializedPayload_t payload(static_cast<std::uint32_t>(m.size()));
    std::memcpy(payload.data, m.data(), m.size());
    payload.length = static_cast<std::uint32_t>(m.size());
    T out;
    wire_refusals().clear();
    const bool ok = type.deserialize(&payload, &out);  // never throws
    EXPECT_EQ(ok, why == RejectReason::Ok);
    EXPECT_EQ(wire_refusals().last_failed, !ok);
    if (ok) {
      ++accepted;
      const auto again = bytes_of<PST>(out);
      EXPECT_LE(again.size(), max_cdr_size<T>(b));
    }
  }
  EXPECT_GT(accepted, 0) << "no corruption was accepted: the property was not exercised";
}

TEST(WireCheck, EveryTypeAtItsBoundsOverThemTruncatedAndCorrupted) {
  check_type(Case<idl::Share, idl::SharePubSubType>{
      full_share,
      {[](idl::Share& s) { s.h().push_back(0); }, [](idl::Share& s) { s.payload().push_back(0); },
       [](idl::Share& s) { s.links().push_back(1); },
       [](idl::Share& s) { s.observations().emplace_back(); }}});
  check_type(Case<idl::SensorReading, idl::SensorReadingPubSubType>{
      full_reading, {[](idl::SensorReading& r) { r.observations().emplace_back(); }}});
  check_type(Case<idl::Relay, idl::RelayPubSubType>{
      full_relay,
      {[](idl::Relay& r) { r.shares().push_back(r.shares()[0]); },
       [](idl::Relay& r) { r.shares()[3].h().push_back(0); },
       [](idl::Relay& r) { r.deliveries().push_back(r.deliveries()[0]); },
       [](idl::Relay& r) { r.deliveries()[2].shares().push_back(0); }}});
  check_type(Case<idl::Command, idl::CommandPubSubType>{
      full_command,
      {[](idl::Command& c) { c.planned().emplace_back(); }, [](idl::Command& c) { c.q().push_back(0); },
       [](idl::Command& c) { c.pheromone().push_back(0); }, [](idl::Command& c) { c.revisit().push_back(0); }}});
  check_type(Case<idl::MapSample, idl::MapSamplePubSubType>{full_map, {[](idl::MapSample& m) { m.q().push_back(0); }}});
  check_type(Case<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>{
      full_mission,
      {[](idl::MissionAnnouncement& m) { m.config_yaml(m.config_yaml() + "a"); },
       [](idl::MissionAnnouncement& m) { m.world_id(m.world_id() + "a"); },
       [](idl::MissionAnnouncement& m) { m.mission_hash(m.mission_hash() + "a"); }}});
  check_type(Case<idl::Status, idl::StatusPubSubType>{
      full_status,
      {[](idl::Status& s) { s.state(s.state() + "a"); }, [](idl::Status& s) { s.detail(s.detail() + "a"); },
       [](idl::Status& s) { s.world_id(s.world_id() + "a"); }}});
  check_type(Case<idl::GroundTruth, idl::GroundTruthPubSubType>{
      full_truth,
      {[](idl::GroundTruth& g) { g.poses().emplace_back(); }, [](idl::GroundTruth& g) { g.targets().emplace_back(); },
       [](idl::GroundTruth& g) { g.links().emplace_back(); },
       [](idl::GroundTruth& g) { g.maintained_links().emplace_back(); }}});
  check_type(Case<idl::UavMaps, idl::UavMapsPubSubType>{
      full_uav_maps,
      {[](idl::UavMaps& m) { m.planned().emplace_back(); }, [](idl::UavMaps& m) { m.probability().push_back(0); },
       [](idl::UavMaps& m) { m.uncertainty().push_back(0); }, [](idl::UavMaps& m) { m.pheromone().push_back(0); },
       [](idl::UavMaps& m) { m.revisit().push_back(0); }}});
}

/// The sample of the independent test: a few bytes claiming 10^7 shares.
TEST(WireCheck, FalseLengthFieldsAreRefusedBeforeAnyAllocation) {
  const auto b = small_bounds();
  idl::Relay relay = full_relay(b);
  auto bytes = bytes_of<idl::RelayPubSubType>(relay);
  // step, then the shares' length at offset 4 + 4.
  const std::size_t at = 4 + 4;
  std::uint32_t claimed = 10'000'000;
  std::memcpy(&bytes[at], &claimed, 4);
  EXPECT_EQ(check_cdr<idl::Relay>(bytes.data(), bytes.size(), b), RejectReason::TooLarge);
  claimed = b.relay;  // within the bound, but the first share's map now claims more than is left
  std::memcpy(&bytes[at], &claimed, 4);
  // The first share: step, src, pose, seq (24 bytes), the encoding, padding to 28, h's length.
  const std::size_t h_at = at + 4 + 28;
  std::uint32_t h_len = 0;
  std::memcpy(&h_len, &bytes[h_at], 4);
  ASSERT_EQ(h_len, b.cells) << "h's length is where the layout says";
  EXPECT_EQ(check_cdr<idl::Relay>(bytes.data(), bytes.size(), b), RejectReason::Ok);
  bytes.resize(h_at + 4 + 16);  // the map is cut after 4 floats
  EXPECT_EQ(check_cdr<idl::Relay>(bytes.data(), bytes.size(), b), RejectReason::BadEncoding);
}

/// A boolean 7 makes Fast CDR throw BadParamException, which the generated deserialize
/// does not catch (it would leave a DDS thread): BoundedType refuses it first.
TEST(WireCheck, BooleanOtherThanZeroOrOneIsBadEncodingAndNeverThrows) {
  const auto b = small_bounds();
  idl::SensorReading r;
  r.observations().resize(1);
  auto bytes = bytes_of<idl::SensorReadingPubSubType>(r);
  bytes.back() = 7;  // the last field: observations[0].detected
  EXPECT_EQ(check_cdr<idl::SensorReading>(bytes.data(), bytes.size(), b), RejectReason::BadEncoding);
  SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  idl::SensorReadingPubSubType generated;
  idl::SensorReading out;
  EXPECT_ANY_THROW(generated.deserialize(&payload, &out)) << "Fast CDR accepts a boolean 7 now: revisit the comment";
  BoundedType<idl::SensorReading, idl::SensorReadingPubSubType> bounded(b);
  wire_refusals().clear();
  EXPECT_FALSE(bounded.deserialize(&payload, &out));
  EXPECT_EQ(wire_refusals().count[static_cast<int>(RejectReason::BadEncoding)], 1u);
  EXPECT_TRUE(out.observations().empty()) << "a refused sample is left empty";
}

TEST(WireCheck, BigEndianSamplesAreWalkedToo) {
  const auto b = small_bounds();
  idl::MapSample m = full_map(b);
  eprosima::fastcdr::FastBuffer buf;
  eprosima::fastcdr::Cdr cdr(buf, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  m.serialize(cdr);
  std::vector<std::uint8_t> bytes(buf.getBuffer(), buf.getBuffer() + cdr.getSerializedDataLength());
  ASSERT_EQ(bytes[1], 0) << "big endian encapsulation";
  EXPECT_EQ(check_cdr<idl::MapSample>(bytes.data(), bytes.size(), b), RejectReason::Ok);
  m.q().push_back(0);
  eprosima::fastcdr::FastBuffer buf2;
  eprosima::fastcdr::Cdr cdr2(buf2, eprosima::fastcdr::Cdr::BIG_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr2.serialize_encapsulation();
  m.serialize(cdr2);
  EXPECT_EQ(check_cdr<idl::MapSample>(reinterpret_cast<const std::uint8_t*>(buf2.getBuffer()),
                                      cdr2.getSerializedDataLength(), b),
            RejectReason::TooLarge);
}

TEST(WireCheck, BoundedTypePayloadSizeIsTheMissionsLargestSample) {
  const auto b = small_bounds();
  BoundedType<idl::Share, idl::SharePubSubType> share(b);
  EXPECT_EQ(share.m_typeSize, max_cdr_size<idl::Share>(b));
  EXPECT_STREQ(share.getName(), idl::SharePubSubType().getName()) << "matches the writers' type by name";
  // Scenario 1's share: 2500 floats, 4 links, 9 observations: about 10 KB.
  MissionConfig cfg;
  const auto s1 = bounds_of(cfg);
  EXPECT_EQ(s1.cells, 2500u);
  EXPECT_EQ(s1.team, 4u);
  EXPECT_GT(max_cdr_size<idl::Share>(s1), 2500u * 4);
  EXPECT_LT(max_cdr_size<idl::Share>(s1), 2500u * 4 + 2048);
}

}  // namespace
}  // namespace swarm::dds
