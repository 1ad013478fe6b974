// The world's reporting: who is credited with a confirmation (CONFIG.md, "Mission end and
// events"), and lambda_2 (4) of the in-range graph against that of the maintained links.
// A sensor with p_d = 1 - 1e-12 makes every draw on the target cell known: a hit whenever
// it is in the FoV (3 x 3 at R_s = 60 m). p_f = 0.45 keeps a hit weak (v = ln 0.45 =
// -0.80), so no map crosses p_max = 0.9 (Q <= -2.197) by itself within these few steps: the
// test decides which maps cross.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "agent.hpp"
#include "world.hpp"

namespace swarm {
namespace {

// Three UAVs heading north (90 deg) on row 10, fully in range; one target.
MissionConfig three_uavs(Cell target, std::vector<UavInit> uavs, FusionMode fusion) {
  MissionConfig cfg;
  cfg.grid = {40, 30, 40.0};
  cfg.sensor.p_detect = 1 - 1e-12;
  cfg.sensor.p_false = 0.45;
  cfg.maps.fusion = fusion;
  cfg.connectivity.mode = ConnectivityMode::None;
  cfg.team.size = 3;
  cfg.team.uavs = std::move(uavs);
  cfg.targets.count = 1;
  cfg.targets.cells = {{target.m, target.n}};
  cfg.time.max_steps = 100;
  cfg.validate();
  return cfg;
}

// One step: the agents sense, share and act with straight turns; the telemetry maps of
// the agents in `crossing` are then set to p = 0.99 on `cell` (a crossing of p_max), so the
// test decides which maps cross and the world decides whom to credit.
StepRecord step(World& world, std::deque<Agent>& agents, const std::vector<int>& crossing, Cell cell) {
  std::vector<Share> shares;
  for (const auto& r : world.sense()) shares.push_back(agents[r.agent - 1].sense(r));
  std::vector<AgentOutput> outputs;
  const int idx = world.grid().index(cell);
  for (const auto& box : world.relay(shares)) {
    auto out = agents[box.dst - 1].act(box);
    out.command.turn = Turn::Straight;
    for (int id : crossing)
      if (id == static_cast<int>(box.dst)) out.telemetry.q[idx] = static_cast<float>(log_odds(0.99));
    outputs.push_back(out);
  }
  return world.finish_step(outputs);
}

// A deque: an Agent's planner refers to its grid, so agents must not move.
std::deque<Agent> agents_of(const World& w) {
  std::deque<Agent> a;
  for (int id = 1; id <= w.config().team.size; ++id) a.emplace_back(w.config(), id);
  return a;
}

const Event* confirmation(const StepRecord& rec) {
  for (const auto& e : rec.events)
    if (e.type == EventType::Confirmation) return &e;
  return nullptr;
}

// Scenario 1 seed 1's defect: all maps equal, the old rule credited agent 1, which never
// saw the target. Only A_2 has the target (20, 10) in its FoV (A_1's covers m 4-6, A_3's
// m 34-36), so A_2 is credited, whichever maps cross.
TEST(ConfirmationCredit, TheAgentWhoseDetectionCompletedIt) {
  World world(three_uavs({20, 10}, {{5, 10, 90}, {20, 10, 90}, {35, 10, 90}}, FusionMode::Consensus));
  auto agents = agents_of(world);
  const StepRecord rec = step(world, agents, {1, 2, 3}, {20, 10});
  const Event* e = confirmation(rec);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->step, 0u);
  EXPECT_EQ(e->agent, 2);
  EXPECT_EQ(e->credited, std::vector<int>{2});
  EXPECT_EQ(e->detail, "credited=2");
}

// Target (19, 10) in the FoVs of A_1 at (18, 10) and A_2 at (20, 10); only A_3's map
// crosses: A_3 fused both detections through the shares delivered to it, so both are
// credited, and A_3 (no detection of its own) is not.
TEST(ConfirmationCredit, SeveralDetectionsFusedIntoTheCrossingMap) {
  World world(three_uavs({19, 10}, {{18, 10, 90}, {20, 10, 90}, {35, 10, 90}}, FusionMode::Consensus));
  auto agents = agents_of(world);
  const StepRecord rec = step(world, agents, {3}, {19, 10});
  const Event* e = confirmation(rec);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->agent, 1);
  EXPECT_EQ(e->credited, (std::vector<int>{1, 2}));
  EXPECT_EQ(e->detail, "credited=1;2");
}

// Uncooperative maps (fusion none): a map only holds its owner's observations, so when
// A_1's map crosses on its own detection, A_2's simultaneous detection is not credited.
TEST(ConfirmationCredit, UncooperativeMapsCreditOnlyTheirOwner) {
  World world(three_uavs({19, 10}, {{18, 10, 90}, {20, 10, 90}, {35, 10, 90}}, FusionMode::None));
  auto agents = agents_of(world);
  const StepRecord rec = step(world, agents, {1}, {19, 10});
  const Event* e = confirmation(rec);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->credited, std::vector<int>{1});
}

// The map crosses at a step without any detection of the cell (evidence that arrived
// earlier): the agents of the latest detection. A_2 at (20, 10) heading north sees
// (20, 10) at steps 0 and 1 (FoV rows n-1 .. n+1), not at step 2 from (20, 12).
TEST(ConfirmationCredit, FallsBackToTheLatestDetection) {
  World world(three_uavs({20, 10}, {{5, 10, 90}, {20, 10, 90}, {35, 10, 90}}, FusionMode::Consensus));
  auto agents = agents_of(world);
  EXPECT_EQ(confirmation(step(world, agents, {}, {20, 10})), nullptr);
  EXPECT_EQ(confirmation(step(world, agents, {}, {20, 10})), nullptr);
  ASSERT_EQ(world.pose(2).cell, (Cell{20, 12}));
  const StepRecord rec = step(world, agents, {1}, {20, 10});
  const Event* e = confirmation(rec);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->step, 2u);
  EXPECT_EQ(e->credited, std::vector<int>{2});
}

// lambda_2 (4) with the link weights (3) w = (d/1000)^3. Three UAVs on a line, 400 m
// apart, all in range (R_c = 4000 m): a = w(400) = 0.064, b = w(800) = 0.512. The full
// triangle's Laplacian has the eigenvalues 0, 3a, a + 2b: lambda2 = 3a = 0.192. The MST is
// the path 1-2-3 (a, a), whose eigenvalues are 0, a, 3a: lambda2_maintained = a = 0.064,
// from step 1 on (the shares of step 0 carry no links yet: 0 there).
TEST(MaintainedLambda2, PathInsideTheTriangle) {
  MissionConfig cfg = three_uavs({1, 1}, {{10, 5, 90}, {20, 5, 90}, {30, 5, 90}}, FusionMode::Consensus);
  cfg.connectivity.mode = ConnectivityMode::Mst;
  World world(cfg);
  auto agents = agents_of(world);
  for (int k = 0; k < 4; ++k) {
    const StepRecord rec = step(world, agents, {}, {1, 1});
    EXPECT_EQ(rec.metrics.links, 3) << k;
    EXPECT_NEAR(rec.metrics.lambda2, 3 * 0.064, 1e-12) << k;
    if (k == 0) {
      EXPECT_EQ(rec.metrics.lambda2_maintained, 0.0);
    } else {
      EXPECT_EQ(rec.metrics.maintained_links, 2) << k;
      EXPECT_NEAR(rec.metrics.lambda2_maintained, 0.064, 1e-12) << k;
    }
  }
}

}  // namespace
}  // namespace swarm
