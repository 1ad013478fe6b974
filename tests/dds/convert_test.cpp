// The IDL conversions of common/dds/convert.hpp: every field survives the round trip to
// the generated types and back, maps bit for bit (the DDS system must hand Agent and
// World exactly what the embedded engine does), and the act sample carries the fused map.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "dds/convert.hpp"

namespace swarm::dds {
namespace {

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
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

TEST(Convert, ShareRoundTripKeepsEveryFieldAndTheMapBits) {
  const Share s = sample_share();
  const idl::Share wire = to_idl(s);
  const Share back = from_idl(wire);
  EXPECT_EQ(back.step, 17u);
  EXPECT_EQ(back.src, 3u);
  EXPECT_EQ(back.pose, s.pose);
  EXPECT_TRUE(same_bits(back.h, s.h));  // -0.0 and the denormal too
  ASSERT_EQ(back.observations.size(), 2u);
  EXPECT_EQ(back.observations[0].cell_index, 4u);
  EXPECT_TRUE(back.observations[0].detected);
  EXPECT_FALSE(back.observations[1].detected);
  EXPECT_EQ(back.links, (std::vector<std::uint32_t>{1, 4}));
  // The moving variant gives the same.
  const Share moved = from_idl(to_idl(s));
  EXPECT_TRUE(same_bits(moved.h, s.h));
  EXPECT_EQ(moved.links, back.links);
}

TEST(Convert, InboxAndReadingRoundTrip) {
  Inbox b;
  b.step = 9;
  b.dst = 2;
  b.shares = {sample_share(), sample_share()};
  b.shares[1].src = 4;
  const Inbox back = from_idl(to_idl(b));
  EXPECT_EQ(back.step, 9u);
  EXPECT_EQ(back.dst, 2u);
  ASSERT_EQ(back.shares.size(), 2u);
  EXPECT_EQ(back.shares[1].src, 4u);
  EXPECT_TRUE(same_bits(back.shares[0].h, b.shares[0].h));

  SensorReading r;
  r.step = 5;
  r.agent = 1;
  r.pose = {{1, 50}, 7};
  r.observations = {{0, false}, {2499, true}};
  const SensorReading rb = from_idl(to_idl(r));
  EXPECT_EQ(rb.step, 5u);
  EXPECT_EQ(rb.agent, 1u);
  EXPECT_EQ(rb.pose, r.pose);
  ASSERT_EQ(rb.observations.size(), 2u);
  EXPECT_EQ(rb.observations[1].cell_index, 2499u);
  EXPECT_TRUE(rb.observations[1].detected);
}

TEST(Convert, ActSampleCarriesTheCommandAndTheFusedMap) {
  AgentOutput out;
  out.command.step = 33;
  out.command.agent = 4;
  out.command.turn = Turn::Right;
  out.command.planned = {{{2, 3}, 1}, {{3, 4}, 1}};
  out.command.stats.revisit_needed = 12;
  out.command.stats.revisit_now = 2;
  out.command.stats.plan_status = PlanStatus::ConstraintsRelaxed;
  out.command.stats.plan_value = -1.25;
  out.command.stats.neighbours = 3;
  out.command.stats.rejected = 1;
  out.telemetry.step = 33;
  out.telemetry.agent = 4;
  out.telemetry.q = {-2.5f, 6.0f, 0.0f};

  idl::Command wire = to_idl(out);
  EXPECT_EQ(wire.q().size(), 3u);
  const AgentOutput back = from_idl(std::move(wire));
  EXPECT_EQ(back.command.step, 33u);
  EXPECT_EQ(back.command.agent, 4u);
  EXPECT_EQ(back.command.turn, Turn::Right);
  EXPECT_EQ(back.command.planned, out.command.planned);
  EXPECT_EQ(back.command.stats.revisit_needed, 12u);
  EXPECT_EQ(back.command.stats.revisit_now, 2u);
  EXPECT_EQ(back.command.stats.plan_status, PlanStatus::ConstraintsRelaxed);
  EXPECT_EQ(back.command.stats.plan_value, -1.25);
  EXPECT_EQ(back.command.stats.neighbours, 3u);
  EXPECT_EQ(back.command.stats.rejected, 1u);
  // The telemetry half takes its step and agent from the command it rode in.
  EXPECT_EQ(back.telemetry.step, 33u);
  EXPECT_EQ(back.telemetry.agent, 4u);
  EXPECT_TRUE(same_bits(back.telemetry.q, out.telemetry.q));
}

TEST(Convert, ACommandWithoutAMapArrivesWithAnEmptyOne) {
  // What an old agent or a spoofer sends; the world refuses it as command.bad_size.
  Command c;
  c.step = 1;
  c.agent = 2;
  const AgentOutput back = from_idl(to_idl(c));
  EXPECT_TRUE(back.telemetry.q.empty());
  EXPECT_EQ(back.telemetry.agent, 2u);
}

TEST(Convert, OutOfRangeTurnIsKeptForTheWorldToRefuse) {
  Command c;
  c.turn = static_cast<Turn>(7);
  const idl::Command wire = to_idl(c);
  EXPECT_EQ(static_cast<int>(from_idl(wire).turn), 7);
  EXPECT_EQ(static_cast<int>(from_idl(to_idl(c)).command.turn), 7);
}

}  // namespace
}  // namespace swarm::dds
