// World and Agent together, with scripted turns: the radio delivers a share only inside
// R_c, and the fusion deviation (35) grows while the UAVs are out of range and falls
// back when they meet again. Also the World's refusal of malformed or spoofed samples.
#include <gtest/gtest.h>

#include <cmath>

#include "agent.hpp"
#include "world.hpp"

namespace swarm {
namespace {

MissionConfig two_uavs_apart() {
  MissionConfig cfg;
  cfg.grid = {40, 20, 40.0};
  cfg.comm.range_m = 300;  // 7.5 cells
  cfg.connectivity.mode = ConnectivityMode::None;
  cfg.team.size = 2;
  cfg.team.uavs = {{18, 10, 180}, {22, 10, 0}};  // back to back, 4 cells = 160 m apart
  cfg.targets.count = 0;
  cfg.targets.cells = {};
  cfg.time.max_steps = 1000;
  cfg.validate();
  return cfg;
}

struct Step {
  MetricsRow metrics;
  std::vector<Edge> edges, maintained_edges;
  std::vector<LinkStat> link_stats;
  double distance;
};

// Runs one step with the agents' own fusion but scripted turns.
Step scripted_step(World& world, Agent& a1, Agent& a2, Turn t1, Turn t2) {
  std::vector<Share> shares;
  for (const auto& r : world.sense()) shares.push_back((r.agent == 1 ? a1 : a2).sense(r));
  std::vector<AgentOutput> outputs;
  for (const auto& box : world.relay(shares)) {
    auto out = (box.dst == 1 ? a1 : a2).act(box);
    out.command.turn = box.dst == 1 ? t1 : t2;
    outputs.push_back(out);
  }
  const Vec2 p1 = world.grid().centre(world.pose(1).cell), p2 = world.grid().centre(world.pose(2).cell);
  const double d = std::hypot(p1.x - p2.x, p1.y - p2.y);
  StepRecord rec = world.finish_step(outputs);
  return {rec.metrics, std::move(rec.edges), std::move(rec.maintained_edges), std::move(rec.link_stats), d};
}

TEST(RangeLimit, SharesOnlyInsideRcAndDeviationFollowsTheLinks) {
  const MissionConfig cfg = two_uavs_apart();
  World world(cfg);
  Agent a1(world.config(), 1), a2(world.config(), 2);
  std::vector<Step> steps;
  // Fly apart 8 steps, U-turn (4 lefts each), fly back 10 steps.
  for (int k = 0; k < 8; ++k) steps.push_back(scripted_step(world, a1, a2, Turn::Straight, Turn::Straight));
  for (int k = 0; k < 4; ++k) steps.push_back(scripted_step(world, a1, a2, Turn::Left, Turn::Left));
  for (int k = 0; k < 12; ++k) steps.push_back(scripted_step(world, a1, a2, Turn::Straight, Turn::Straight));

  bool saw_apart = false, saw_rejoined = false;
  double deviation_apart_max = 0;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const auto& s = steps[k];
    ASSERT_EQ(s.metrics.messages_sent, 2u) << "step " << k;
    // Delivered exactly when within R_c (both directions share the distance).
    EXPECT_EQ(s.metrics.messages_dropped, s.distance <= cfg.comm.range_m ? 0u : 2u) << "step " << k;
    EXPECT_EQ(s.metrics.links, s.distance <= cfg.comm.range_m ? 1 : 0) << "step " << k;
    // The record carries the graph of the metrics; connectivity 'none' keeps no links.
    const std::vector<Edge> in_range{{1, 2}};
    EXPECT_EQ(s.edges, s.distance <= cfg.comm.range_m ? in_range : std::vector<Edge>()) << "step " << k;
    EXPECT_TRUE(s.maintained_edges.empty()) << "step " << k;
    // Per directed link: one share offered, delivered or lost to range, its wire bytes
    // 24 (step, src, pose, seq) + 1 (encoding) + 3 (padding) + 4 + 4 * 800 cells (float32 h)
    // + 4 (empty payload) + 4 (no links) + 4 (no observations: consensus fusion).
    const bool near = s.distance <= cfg.comm.range_m;
    ASSERT_EQ(s.link_stats.size(), 2u) << "step " << k;
    for (const auto& ls : s.link_stats) {
      EXPECT_EQ(ls.attempted, 1u);
      EXPECT_EQ(ls.delivered, near ? 1u : 0u) << "step " << k;
      EXPECT_EQ(ls.lost_range, near ? 0u : 1u) << "step " << k;
      EXPECT_EQ(ls.lost_random, 0u);
      EXPECT_EQ(ls.bytes_sent, 3244u);
      EXPECT_EQ(ls.bytes_delivered, near ? 3244u : 0u);
    }
    EXPECT_EQ(s.link_stats[0].src, 1);
    EXPECT_EQ(s.link_stats[1].src, 2);
    if (s.distance > cfg.comm.range_m) {
      saw_apart = true;
      deviation_apart_max = std::max(deviation_apart_max, s.metrics.deviation);
      if (k > 0 && steps[k - 1].distance > cfg.comm.range_m)
        EXPECT_GE(s.metrics.deviation, steps[k - 1].metrics.deviation) << "deviation must not fall while apart";
    } else if (saw_apart) {
      saw_rejoined = true;
      // N = 2: w_ii = w_ij = 1/2, so both fuse to the same map: no deviation at all.
      EXPECT_NEAR(s.metrics.deviation, 0.0, 1e-7) << "step " << k;
    }
  }
  EXPECT_TRUE(saw_apart);
  EXPECT_TRUE(saw_rejoined);
  EXPECT_GT(deviation_apart_max, 0.01);
  EXPECT_NEAR(steps.front().metrics.deviation, 0.0, 1e-7);  // in range from the start
}

TEST(WorldValidation, RejectsMalformedAndSpoofedSamplesAndCountsThem) {
  MissionConfig cfg = two_uavs_apart();
  cfg.comm.range_m = 4000;
  World world(cfg);
  Agent a1(world.config(), 1), a2(world.config(), 2);
  std::vector<Share> shares;
  for (const auto& r : world.sense()) shares.push_back((r.agent == 1 ? a1 : a2).sense(r));
  Share unknown = shares[0];
  unknown.src = 9;
  Share duplicate = shares[0];
  Share wrong_step = shares[1];
  wrong_step.step = 5;
  Share bad_size = shares[1];
  bad_size.h.resize(3);
  Share nan = shares[1];
  nan.h[7] = std::nanf("");
  Share spoofed_pose = shares[1];
  spoofed_pose.pose.cell.m += 3;
  std::vector<Share> all = {shares[0], unknown, duplicate, wrong_step, bad_size, nan, spoofed_pose, shares[1]};
  const auto boxes = world.relay(all);
  ASSERT_EQ(boxes.size(), 2u);
  // Only the genuine shares got through, one to each agent.
  EXPECT_EQ(boxes[0].shares.size(), 1u);
  EXPECT_EQ(boxes[0].shares[0].src, 2u);
  EXPECT_EQ(boxes[1].shares.size(), 1u);
  EXPECT_EQ(boxes[1].shares[0].src, 1u);
  const auto& counts = world.rejection_counts();
  EXPECT_EQ(counts.at("share.unknown_id"), 1u);
  EXPECT_EQ(counts.at("share.duplicate"), 1u);
  EXPECT_EQ(counts.at("share.wrong_step"), 1u);
  EXPECT_EQ(counts.at("share.bad_size"), 1u);
  EXPECT_EQ(counts.at("share.non_finite"), 1u);
  EXPECT_EQ(counts.at("share.bad_pose"), 1u);
  EXPECT_EQ(world.take_new_rejections().size(), 6u);
  EXPECT_TRUE(world.take_new_rejections().empty());

  // Commands: a wrong step and an unknown id are refused; the agent without a valid
  // command flies autopilot (straight).
  auto out1 = a1.act(boxes[0]);
  auto out2 = a2.act(boxes[1]);
  AgentOutput late = out2, short_map = out2;
  late.command.step = late.telemetry.step = 3;
  short_map.telemetry.q.pop_back();
  const Pose before = world.pose(2);
  world.finish_step({out1, late, short_map});
  EXPECT_EQ(world.rejection_counts().at("command.wrong_step"), 1u);
  EXPECT_EQ(world.rejection_counts().at("command.bad_size"), 1u);
  EXPECT_EQ(world.pose(2), world.grid().advance(before, Turn::Straight));
}

TEST(WorldLost, AgentWithoutCommandsIsLostThenRejoins) {
  MissionConfig cfg = two_uavs_apart();
  cfg.comm.range_m = 4000;
  cfg.runtime.lost_after = 3;
  World world(cfg);
  Agent a1(world.config(), 1);
  int lost_step = -1, rejoin_step = -1;
  for (int k = 0; k < 8; ++k) {
    std::vector<Share> shares;
    for (const auto& r : world.sense())
      if (r.agent == 1) shares.push_back(a1.sense(r));
    std::vector<AgentOutput> outputs;
    for (const auto& box : world.relay(shares))
      if (box.dst == 1) outputs.push_back(a1.act(box));
    if (k == 5) world.rejoin(2);
    for (const auto& e : world.finish_step(outputs).events) {
      if (e.type == EventType::Lost && e.agent == 2) lost_step = k;
      if (e.type == EventType::Rejoin && e.agent == 2) rejoin_step = k;
    }
    if (k >= 2 && k <= 4) {  // LOST from the end of step 2 until the rejoin at the end of step 5
      EXPECT_FALSE(world.active(2)) << k;
    }
  }
  EXPECT_EQ(lost_step, 2);  // missed steps 0, 1, 2 -> LOST at the third
  EXPECT_EQ(rejoin_step, 5);
  EXPECT_TRUE(world.active(2));
}

// The relay carries each share that someone hears once (not once per receiver), and
// nothing that nobody hears; its deliveries say who hears whom. With a delay, a step's
// shares and deliveries arrive d steps later, unchanged.
TEST(Relay, EachHeardShareOnceAndTheDeliveriesSayWhoHearsIt) {
  for (int delay : {0, 1}) {
    MissionConfig cfg = two_uavs_apart();
    cfg.team.size = 3;
    cfg.team.uavs.push_back({2, 2, 90});  // ~650 m from the others: out of range
    cfg.comm.delay_steps = delay;
    cfg.validate();
    World world(cfg);
    std::vector<Agent> agents;
    agents.reserve(3);  // an Agent is not safe to move
    for (int id = 1; id <= 3; ++id) agents.emplace_back(world.config(), id);
    std::vector<Share> shares;
    for (const auto& r : world.sense()) shares.push_back(agents[r.agent - 1].sense(r));
    Relay plan = world.relay_plan(shares);
    if (delay == 1) {
      EXPECT_TRUE(plan.shares.empty()) << "nothing arrives before the delay";
      ASSERT_EQ(plan.deliveries.size(), 3u);
      for (const auto& d : plan.deliveries) EXPECT_TRUE(d.shares.empty());
      std::vector<AgentOutput> outs;
      for (const auto& box : inboxes_of(plan)) outs.push_back(agents[box.dst - 1].act(box));
      world.finish_step(outs);
      shares.clear();
      for (const auto& r : world.sense()) shares.push_back(agents[r.agent - 1].sense(r));
      plan = world.relay_plan(shares);
    }
    SCOPED_TRACE(delay);
    EXPECT_EQ(plan.step, static_cast<std::uint32_t>(delay));
    ASSERT_EQ(plan.shares.size(), 2u) << "agent 3's share reaches nobody";
    EXPECT_EQ(plan.shares[0].src, 1u);
    EXPECT_EQ(plan.shares[1].src, 2u);
    EXPECT_EQ(plan.shares[0].step, 0u) << "sent at step 0";
    ASSERT_EQ(plan.deliveries.size(), 3u);
    EXPECT_EQ(plan.deliveries[0].shares, (std::vector<std::uint32_t>{1})) << "agent 2's share";
    EXPECT_EQ(plan.deliveries[1].shares, (std::vector<std::uint32_t>{0})) << "agent 1's share";
    EXPECT_TRUE(plan.deliveries[2].shares.empty());
    for (std::uint32_t id = 1; id <= 3; ++id) EXPECT_EQ(plan.deliveries[id - 1].dst, id) << "dst order";
    EXPECT_EQ(check_message(plan, shape_of(cfg)), RejectReason::Ok);
  }
}

}  // namespace
}  // namespace swarm
