// Property tests of whole missions in the embedded engine (World + N Agents): UAVs never
// leave the region (every pose is viable and inside the grid after every step), the
// agents' maps keep their invariants, and two engines with the same config produce
// identical step records.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine.hpp"
#include "gen_util.hpp"
#include "swarm/config.hpp"
#include "swarm/maps.hpp"

namespace swarm {
namespace {

using proptest::one_of;

// Small random missions: grids of 8..20 cells, 1..5 UAVs at random placements, random
// seed, 20..60 steps, each connectivity mode, several ranges, sensors and radio faults.
MissionConfig random_mission() {
  MissionConfig cfg;
  cfg.name = "property";
  cfg.seed = *rc::gen::arbitrary<std::uint64_t>();
  cfg.grid.cells_x = *rc::gen::inRange(8, 21);
  cfg.grid.cells_y = *rc::gen::inRange(8, 21);
  cfg.time.max_steps = *rc::gen::inRange(20, 61);
  cfg.sensor.radius_m = one_of<double>({20.0, 40.0, 60.0, 100.0});
  cfg.comm.range_m = one_of<double>({200.0, 400.0, 4000.0});
  cfg.comm.loss_prob = one_of<double>({0.0, 0.0, 0.3});
  cfg.comm.delay_steps = one_of<int>({0, 0, 1});
  cfg.maps.fusion = one_of<FusionMode>({FusionMode::Consensus, FusionMode::Consensus, FusionMode::None});
  cfg.pheromone.revisit = *rc::gen::arbitrary<bool>();
  cfg.pheromone.t0_s = one_of<double>({0.5, 10.0});  // 0.5 s: Case 2 fires within the run
  cfg.pheromone.case2_scope = one_of<Case2Scope>({Case2Scope::Uncertain, Case2Scope::All});
  cfg.planner.horizon = *rc::gen::inRange(1, 4);
  cfg.planner.fov_once = *rc::gen::arbitrary<bool>();
  cfg.connectivity.mode = one_of<ConnectivityMode>({ConnectivityMode::Mst, ConnectivityMode::Full, ConnectivityMode::None});
  cfg.team.size = *rc::gen::inRange(1, 6);
  cfg.team.placement = Placement::Random;
  cfg.targets.placement = Placement::Random;
  cfg.targets.count = *rc::gen::inRange(0, 5);
  cfg.validate();
  return cfg;
}

// The engine, or a discarded case when no random placement exists (a ConfigError by
// design, e.g. 5 UAVs two cells apart and connected within 200 m on a tiny grid).
std::unique_ptr<EmbeddedEngine> make_engine(const MissionConfig& cfg) {
  try {
    return std::make_unique<EmbeddedEngine>(cfg);
  } catch (const ConfigError&) {
    RC_DISCARD("no random placement");
  }
  return nullptr;  // not reached: RC_DISCARD throws
}

RC_GTEST_PROP(EngineProperty, UavsNeverLeaveTheRegion, ()) {
  const MissionConfig cfg = random_mission();
  RC_TAG(to_string(cfg.connectivity.mode));
  auto engine = make_engine(cfg);
  World& world = engine->world();
  const Grid& grid = world.grid();
  const double q_max = cfg.maps.q_max;
  auto check_poses = [&] {
    for (int id = 1; id <= cfg.team.size; ++id) {
      const Pose& p = world.pose(id);
      RC_ASSERT(grid.contains(p.cell));
      RC_ASSERT(grid.viable(p));
    }
  };
  check_poses();  // the start states
  while (!world.done()) {
    const StepRecord rec = engine->step();
    check_poses();
    for (const auto& row : rec.trajectory) RC_ASSERT(grid.viable(row.pose));
    // The planner never asked for a move the world had to refuse.
    RC_ASSERT(world.rejection_counts().count("command.non_viable_turn") == 0u);
    // Map invariants in every agent.
    for (int id = 1; id <= cfg.team.size; ++id) {
      const Agent& a = engine->agent(id);
      for (double q : a.q()) RC_ASSERT(q >= -q_max && q <= q_max);
      for (double e : a.eta()) RC_ASSERT(e > 0.0 && e <= 1.0);
      // The agent recomputes (15) only where Q changed: its map must equal a fresh one.
      for (std::size_t c = 0; c < a.q().size(); ++c) RC_ASSERT(a.eta()[c] == uncertainty(a.q()[c], cfg.maps.k_eta));
      for (double s : a.pheromone()) RC_ASSERT(std::isfinite(s) && s >= 0.0);
    }
    // The record carries the graph behind the link counts; maintained links are a subset.
    RC_ASSERT(rec.edges.size() == static_cast<std::size_t>(rec.metrics.links));
    RC_ASSERT(rec.maintained_edges.size() == static_cast<std::size_t>(rec.metrics.maintained_links));
    for (const auto& e : rec.maintained_edges)
      RC_ASSERT(std::find(rec.edges.begin(), rec.edges.end(), e) != rec.edges.end());
    RC_ASSERT(rec.metrics.coverage >= 0.0 && rec.metrics.coverage <= 1.0);
    RC_ASSERT(rec.metrics.avg_uncertainty > 0.0 && rec.metrics.avg_uncertainty <= 1.0);
  }
  RC_ASSERT(world.step() >= 1u);
  RC_ASSERT(world.step() <= static_cast<std::uint32_t>(cfg.time.max_steps));
}

void assert_same_metrics(const MetricsRow& a, const MetricsRow& b) {
  RC_ASSERT(a.step == b.step);
  RC_ASSERT(a.t == b.t);
  RC_ASSERT(a.avg_uncertainty == b.avg_uncertainty);
  RC_ASSERT(a.deviation == b.deviation);
  RC_ASSERT(a.coverage == b.coverage);
  RC_ASSERT(a.revisited_rate == b.revisited_rate);
  RC_ASSERT(a.lambda2 == b.lambda2);
  RC_ASSERT(a.min_distance == b.min_distance);
  RC_ASSERT(a.links == b.links);
  RC_ASSERT(a.maintained_links == b.maintained_links);
  RC_ASSERT(a.active_agents == b.active_agents);
  RC_ASSERT(a.targets_confirmed == b.targets_confirmed);
  RC_ASSERT(a.messages_sent == b.messages_sent);
  RC_ASSERT(a.messages_dropped == b.messages_dropped);
}

void assert_same_record(const StepRecord& a, const StepRecord& b) {
  assert_same_metrics(a.metrics, b.metrics);
  RC_ASSERT(a.edges == b.edges);
  RC_ASSERT(a.maintained_edges == b.maintained_edges);
  RC_ASSERT(a.trajectory.size() == b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    const auto &x = a.trajectory[i], &y = b.trajectory[i];
    RC_ASSERT(x.step == y.step);
    RC_ASSERT(x.agent == y.agent);
    RC_ASSERT(x.pose == y.pose);
    RC_ASSERT(x.pos.x == y.pos.x && x.pos.y == y.pos.y);
    RC_ASSERT(x.turn == y.turn);
    RC_ASSERT(x.plan == y.plan);
  }
  RC_ASSERT(a.events.size() == b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    const auto &x = a.events[i], &y = b.events[i];
    RC_ASSERT(x.step == y.step);
    RC_ASSERT(x.type == y.type);
    RC_ASSERT(x.agent == y.agent);
    RC_ASSERT(x.other == y.other);
    RC_ASSERT(x.cell == y.cell);
    RC_ASSERT(x.detail == y.detail);
  }
}

RC_GTEST_PROP(EngineProperty, SameConfigGivesIdenticalRecords, ()) {
  const MissionConfig cfg = random_mission();
  auto e1 = make_engine(cfg);
  auto e2 = make_engine(cfg);
  int steps = 0;
  while (!e1->world().done()) {
    RC_ASSERT(!e2->world().done());
    assert_same_record(e1->step(), e2->step());
    ++steps;
  }
  RC_ASSERT(e2->world().done());
  RC_ASSERT(e1->world().status() == e2->world().status());
  RC_ASSERT(steps >= 1);
  for (int id = 1; id <= cfg.team.size; ++id) {
    RC_ASSERT(e1->agent(id).q() == e2->agent(id).q());
    RC_ASSERT(e1->agent(id).pheromone() == e2->agent(id).pheromone());
    RC_ASSERT(e1->agent(id).maintained_links() == e2->agent(id).maintained_links());
  }
}

RC_GTEST_PROP(EngineProperty, DifferentSeedChangesTheRun, ()) {
  // Guards the determinism test against a trivially constant engine: the sensor draws
  // depend on the seed, so after a few steps the maps differ.
  MissionConfig cfg = random_mission();
  cfg.team.placement = Placement::Table;  // same start for both seeds
  cfg.team.size = 1;
  cfg.team.uavs = {{cfg.grid.cells_x / 2, cfg.grid.cells_y / 2, 0}};
  cfg.time.max_steps = 30;     // 30 steps x 9 FoV cells of independent draws
  cfg.sensor.radius_m = 60.0;
  auto e1 = make_engine(cfg);
  cfg.seed ^= 0x9E3779B97F4A7C15ull;
  auto e2 = make_engine(cfg);
  while (!e1->world().done()) e1->step();
  while (!e2->world().done()) e2->step();
  RC_ASSERT(e1->agent(1).q() != e2->agent(1).q());
}

}  // namespace
}  // namespace swarm
