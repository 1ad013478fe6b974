// swarm_bench: Google Benchmark figures for the core (docs/PERFORMANCE.md).
//
//   1. BM_AgentStep       one agent step, Agent::sense + Agent::act (Bayes update (12),
//                         fusion (13) with the real shares of the 3 other agents, uncertainty
//                         (15), revisit switch, pheromone (18)-(19), LMST links, planning
//                         (20)-(31)), from a realistic mid-mission state, N = 4.
//   2. BM_FuseConsensus, BM_PheromoneStep, BM_Plan: the three heavy parts alone.
//   3. BM_Scenario1Mission: a whole Scenario 1 mission in the embedded engine, no recorder.
//
// The realistic state: an EmbeddedEngine runs T_0/dt + 100 lock-step rounds, then the
// world senses once more and every agent produces its Share from a copy, and the world
// relays them. The benchmarks replay agent 1's reading and inbox on a copy of agent 1,
// so each iteration is the same step k.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "agent.hpp"
#include "engine.hpp"
#include "swarm/config.hpp"
#include "swarm/graph.hpp"
#include "swarm/maps.hpp"
#include "swarm/planner.hpp"
#include "swarm/radio.hpp"
#include "swarm/rng.hpp"

#ifndef SWARM_SOURCE_DIR
#error "SWARM_SOURCE_DIR must be defined (tests/bench/CMakeLists.txt)"
#endif

namespace {

using swarm::Agent;
using swarm::EmbeddedEngine;
using swarm::Inbox;
using swarm::MissionConfig;
using swarm::SensorReading;
using swarm::Share;

// The warm-up runs 10 s of mission time past T_0 (pheromone.t0_s), so revisit Case 2 is
// active, and maps, pheromone and positions are those of a mission in progress. With the
// defaults (T_0 = 60 s, dt = 0.1 s) that is 700 steps; Scenario 1 ends near step 1000.
constexpr int kWarmupPastT0Steps = 100;
constexpr int kAgent = 1;

int warmup_steps(const MissionConfig& cfg) {
  return static_cast<int>(std::lround(cfg.pheromone.t0_s / cfg.time.dt_s)) + kWarmupPastT0Steps;
}

/// Scenario 1 defaults on an L x L grid with horizon T. The Scenario 1 UAV table (row 1,
/// m = 10..40) is valid on any grid of at least 40 x 2 cells and keeps all four UAVs
/// within R_c = 4000 m, so the inbox holds 3 shares; the target table is scaled to the
/// grid (cells (10,10), (10,40), (40,10) times L/50).
MissionConfig bench_config(int cells, int horizon) {
  MissionConfig cfg;  // in-class defaults = Scenario 1
  cfg.grid.cells_x = cells;
  cfg.grid.cells_y = cells;
  cfg.planner.horizon = horizon;
  for (auto& t : cfg.targets.cells) {
    t.m = t.m * cells / 50;
    t.n = t.n * cells / 50;
  }
  cfg.validate();
  return cfg;
}

struct WarmState {
  explicit WarmState(const MissionConfig& c) : cfg(c), engine(c) {
    const int steps = warmup_steps(c);
    for (int k = 0; k < steps; ++k) {
      engine.step();
      if (engine.world().done())
        throw std::runtime_error("bench: the mission ended during the warm-up of " + std::to_string(steps) +
                                 " steps (T_0 / dt + " + std::to_string(kWarmupPastT0Steps) + ")");
    }
    base = std::make_unique<Agent>(engine.agent(kAgent));  // state before sensing step k
    readings = engine.world().sense();
    for (const auto& r : readings) {
      Agent copy = engine.agent(static_cast<int>(r.agent));
      shares.push_back(copy.sense(r));
    }
    inboxes = engine.world().relay(shares);
    for (const auto& r : readings)
      if (static_cast<int>(r.agent) == kAgent) reading = r;
    for (const auto& s : shares)
      if (static_cast<int>(s.src) == kAgent) own_share = s;
    for (const auto& b : inboxes)
      if (static_cast<int>(b.dst) == kAgent) inbox = b;
    if (inbox.shares.empty()) throw std::runtime_error("bench: agent 1 has no neighbours");
  }

  MissionConfig cfg;
  EmbeddedEngine engine;         // owns the Grid the copies' planners refer to: keep alive
  std::unique_ptr<Agent> base;   // agent 1 after step k-1
  std::vector<SensorReading> readings;
  std::vector<Share> shares;
  std::vector<Inbox> inboxes;
  SensorReading reading;         // agent 1's reading at step k
  Share own_share;               // agent 1's H (12) at step k
  Inbox inbox;                   // agent 1's inbox at step k: the other agents' shares
};

/// One warmed-up engine per (grid, horizon), built on first use: Google Benchmark calls a
/// benchmark function several times while it sizes the iteration count.
WarmState& warm(int cells, int horizon) {
  static std::map<std::pair<int, int>, std::unique_ptr<WarmState>> cache;
  auto& slot = cache[{cells, horizon}];
  if (!slot) slot = std::make_unique<WarmState>(bench_config(cells, horizon));
  return *slot;
}

double seconds_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// Arguments (cells, T): 50x50 then 200x200, each with T = 3..6.
void grids_and_horizons(benchmark::internal::Benchmark* b) {
  b->ArgNames({"cells", "T"});
  for (int cells : {50, 200})
    for (int horizon : {3, 4, 5, 6}) b->Args({cells, horizon});
}

// 1. One agent step: sense + act, repeated on one copy of agent 1. Every iteration
// replays the same reading and inbox, so the work per iteration is that of step k: the
// Bayes update, fusion with the same 3 shares, the whole-map passes (15), revisit and
// (18)-(19), and a plan from the same pose (the maps drift towards a fixed point of the
// replay, which changes values, not the amount of work). No per-iteration copy: copying
// and freeing a whole Agent makes glibc trim and re-grow the heap, whose page faults
// would dominate the figure (see docs/PERFORMANCE.md).
void BM_AgentStep(benchmark::State& state) {
  auto& w = warm(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  Agent a = *w.base;
  for (auto _ : state) {
    Share share = a.sense(w.reading);
    swarm::AgentOutput out = a.act(w.inbox);
    benchmark::DoNotOptimize(share);
    benchmark::DoNotOptimize(out);
  }
  state.counters["neighbours"] = static_cast<double>(w.inbox.shares.size());
  state.counters["fov_cells"] = static_cast<double>(w.reading.observations.size());
}
BENCHMARK(BM_AgentStep)->Apply(grids_and_horizons)->Unit(benchmark::kMicrosecond);

// 2a. Fusion (13) alone: own H and the 3 neighbours' H, N = 4.
void BM_FuseConsensus(benchmark::State& state) {
  auto& w = warm(static_cast<int>(state.range(0)), 3);
  std::vector<std::span<const float>> hs;
  for (const auto& s : w.inbox.shares) hs.emplace_back(s.h);
  std::vector<double> q(w.own_share.h.size());
  for (auto _ : state) {
    swarm::fuse_consensus(w.own_share.h, hs, w.cfg.team.size, w.cfg.maps.q_max, q);
    benchmark::DoNotOptimize(q.data());
    benchmark::ClobberMemory();
  }
  state.counters["neighbours"] = static_cast<double>(hs.size());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(q.size()));
}
BENCHMARK(BM_FuseConsensus)->ArgNames({"cells"})->Arg(50)->Arg(200)->Unit(benchmark::kMicrosecond);

// 2b. Pheromone map (18)-(19) alone, with agent 1's release switches of the warm state.
// The map is reset (untimed) every iteration: stepping it in place for 10^5 iterations
// would decay it into subnormal numbers, which no mission sees at step k.
void BM_PheromoneStep(benchmark::State& state) {
  auto& w = warm(static_cast<int>(state.range(0)), 3);
  swarm::PheromoneField field(w.engine.world().grid());
  const std::vector<double>& s0 = w.base->pheromone();
  const std::vector<std::uint8_t>& release = w.base->release();
  std::vector<double> s(s0.size());
  const auto& pc = w.cfg.pheromone;
  std::size_t releasing = 0;
  for (auto r : release) releasing += r;
  for (auto _ : state) {
    std::copy(s0.begin(), s0.end(), s.begin());
    const auto t0 = std::chrono::steady_clock::now();
    field.step(s, release, pc.g_s, pc.e_s, pc.d_s);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(s.data());
    benchmark::ClobberMemory();
    state.SetIterationTime(seconds_between(t0, t1));
  }
  state.counters["releasing"] = static_cast<double>(releasing);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.size()));
}
BENCHMARK(BM_PheromoneStep)->ArgNames({"cells"})->Arg(50)->Arg(200)->UseManualTime()->Unit(benchmark::kMicrosecond);

// 2c. Planner::plan alone: agent 1's pose, eta and pheromone maps, neighbours and LMST
// disks exactly as Agent::act builds them.
void BM_Plan(benchmark::State& state) {
  auto& w = warm(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto& grid = w.engine.world().grid();
  swarm::Planner planner(grid, w.cfg.planner, w.cfg.comm.range_m);
  const swarm::Node self{kAgent, grid.centre(w.reading.pose.cell)};
  std::vector<swarm::Node> nodes;
  std::vector<swarm::NeighbourState> neighbours;
  for (const auto& s : w.inbox.shares) {
    nodes.push_back({static_cast<int>(s.src), grid.centre(s.pose.cell)});
    neighbours.push_back({static_cast<int>(s.src), s.pose});
  }
  std::vector<swarm::Vec2> disks;
  for (int link : swarm::local_mst_links(self, nodes, w.cfg.comm.range_m))
    for (const auto& n : nodes)
      if (n.id == link) disks.push_back({0.5 * (self.pos.x + n.pos.x), 0.5 * (self.pos.y + n.pos.y)});
  int candidates = 0;
  for (auto _ : state) {
    swarm::PlanResult r = planner.plan(w.reading.pose, w.base->eta(), w.base->pheromone(), neighbours, disks);
    benchmark::DoNotOptimize(r);
    candidates = r.candidates;
  }
  state.counters["candidates"] = candidates;
  state.counters["disks"] = static_cast<double>(disks.size());
}
BENCHMARK(BM_Plan)->Apply(grids_and_horizons)->Unit(benchmark::kMicrosecond);

// 3. A whole Scenario 1 mission: engine construction (grid, viability, agents) and the
// lock-step run to completion, no recorder.
void BM_Scenario1Mission(benchmark::State& state) {
  const MissionConfig cfg = swarm::load_mission_file(SWARM_SOURCE_DIR "/launch/scenarios/scenario1.yaml");
  std::uint32_t steps = 0;
  bool complete = false;
  for (auto _ : state) {
    EmbeddedEngine engine(cfg);
    const auto status = engine.run(nullptr);
    steps = engine.world().step();
    complete = status == swarm::MissionStatus::Complete;
    benchmark::DoNotOptimize(steps);
  }
  state.counters["steps"] = steps;
  state.counters["complete"] = complete ? 1 : 0;
}
BENCHMARK(BM_Scenario1Mission)->Unit(benchmark::kMillisecond)->Iterations(3);

// 4. The link models (issue 10) at N = 16 on 50 x 50, random placement: one engine step
// (sense, share, relay, act, finish) and World::relay alone. Arg 0: the disk model with
// R_c = 1e6 m (every share delivered). Arg 1: the same deliveries with every part of the
// link model evaluated: log-distance path loss and shadowing at a power where no share is
// lost, Gilbert-Elliott with h = k = 1, a bitrate cap and queue that never binds, a
// one-group partition and a jamming region of loss 0 (draws, queues and event checks all
// run, nothing is lost). relay(1) - relay(0) is the link model's cost, compared with
// step(0) (docs/PERFORMANCE.md, "Link models"). Arg 2: the esp_now preset with bursts,
// i.i.d. loss, a partition and a jammer, for scale.
MissionConfig n16_config(int variant) {
  MissionConfig cfg;
  cfg.team.size = 16;
  cfg.team.placement = swarm::Placement::Random;
  cfg.comm.range_m = variant == 0 ? 1e6 : 1000;
  cfg.time.max_steps = 100000;
  swarm::CommEventConfig part, jam;
  part.type = swarm::CommEventKind::Partition;
  part.end_s = 10000;
  jam.type = swarm::CommEventKind::Jam;
  jam.end_s = 10000;
  jam.radius_m = 500;
  if (variant == 1) {
    auto& l = cfg.comm.link;
    l.model = swarm::LinkModel::LogDistance;
    l.tx_power_dbm = 100;
    l.shadowing_sigma_db = 4;
    l.mtu_bytes = 250;
    l.header_bytes = 43;
    l.bitrate_bps = 1e12;
    l.ge_p = 0.05;
    l.ge_r = 0.3;
    l.ge_h = 1;
    l.ge_k = 1;
    part.groups = {{1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16}};
    jam.loss_prob = 0;
    cfg.comm.events = {part, jam};
  } else if (variant == 2) {
    cfg.comm.link = swarm::radio_preset(swarm::RadioPreset::EspNow);
    cfg.comm.link.ge_p = 0.05;
    cfg.comm.link.ge_r = 0.3;
    cfg.comm.loss_prob = 0.05;
    part.groups = {{1, 2, 3, 4, 5, 6, 7, 8}};
    jam.loss_prob = 0.5;
    cfg.comm.events = {part, jam};
  }
  cfg.validate();
  return cfg;
}

void BM_EngineStepN16(benchmark::State& state) {
  EmbeddedEngine engine(n16_config(static_cast<int>(state.range(0))));
  for (int k = 0; k < 50; ++k) engine.step();
  std::uint64_t delivered = 0;
  for (auto _ : state)
    for (const auto& l : engine.step().link_stats) delivered += l.delivered;
  state.counters["delivered_per_step"] = benchmark::Counter(static_cast<double>(delivered) / state.iterations());
}
BENCHMARK(BM_EngineStepN16)->ArgNames({"radio"})->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_RelayN16(benchmark::State& state) {
  EmbeddedEngine engine(n16_config(static_cast<int>(state.range(0))));
  for (int k = 0; k < 50; ++k) engine.step();
  std::vector<Share> shares;
  for (const auto& r : engine.world().sense()) {
    Agent copy = engine.agent(static_cast<int>(r.agent));
    shares.push_back(copy.sense(r));
  }
  const swarm::World at_step = engine.world();  // relay() is repeated on this step, from a fresh copy
  for (auto _ : state) {
    state.PauseTiming();
    swarm::World world = at_step;
    state.ResumeTiming();
    benchmark::DoNotOptimize(world.relay(shares));
  }
}
BENCHMARK(BM_RelayN16)->ArgNames({"radio"})->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The link model's arithmetic of one step at N = 16 alone, without the share copies that
// dominate relay() and make its A/B difference noise: for each of the 240 directed links
// the path loss (L1) from two cell centres, the shadowing draw (Box-Muller of two counter
// draws), the SNR (L2), the BER (L3), the share error rate (L7) of a 10,032-byte share in
// 250 B fragments, and the fragment, Gilbert-Elliott transition, burst-loss and jam draws:
// what World::relay adds per link over the disk model.
void BM_LinkModelArithmeticN16(benchmark::State& state) {
  const swarm::LinkConfig l = swarm::radio_preset(swarm::RadioPreset::EspNow);
  std::vector<swarm::Vec2> pos;
  for (int i = 0; i < 16; ++i)
    pos.push_back({-1000 + 2000 * swarm::counter_uniform(1, swarm::Purpose::UavPlacement, 0, i, 0),
                   -1000 + 2000 * swarm::counter_uniform(1, swarm::Purpose::UavPlacement, 0, i, 1)});
  std::uint64_t step = 0;
  for (auto _ : state) {
    double lost = 0;
    ++step;
    for (int src = 1; src <= 16; ++src)
      for (int dst = 1; dst <= 16; ++dst) {
        if (src == dst) continue;
        const double d = std::hypot(pos[src - 1].x - pos[dst - 1].x, pos[src - 1].y - pos[dst - 1].y);
        const double x = l.shadowing_sigma_db *
                         swarm::standard_normal(swarm::counter_uniform(1, swarm::Purpose::LinkShadowing, step, src, dst),
                                                swarm::counter_uniform(1, swarm::Purpose::LinkShadowing, step, src,
                                                                       dst + 65 * 65));
        const double snr = swarm::snr_db(l.tx_power_dbm, swarm::path_loss_db(d, l.path_loss_d0_db, l.d0_m, l.exponent),
                                         x, l.noise_floor_dbm, l.processing_gain_db);
        const double ber = swarm::bit_error_rate(l.modulation, std::pow(10.0, snr / 10));
        const double per = swarm::share_error_rate(ber, 10032, l.mtu_bytes, l.header_bytes);
        lost += swarm::counter_uniform(1, swarm::Purpose::LinkFragment, step, src, dst) < per;
        lost += swarm::counter_uniform(1, swarm::Purpose::LinkBurstState, step, src, dst) < 0.05;
        lost += swarm::counter_uniform(1, swarm::Purpose::LinkBurstLoss, step, src, dst) < 0.1;
        lost += swarm::counter_uniform(1, swarm::Purpose::LinkJam, step, src, dst) < 0.1;
      }
    benchmark::DoNotOptimize(lost);
  }
}
BENCHMARK(BM_LinkModelArithmeticN16)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
