// The radio link models (docs/CONFIG.md, "Link models"): the equations L1-L11 against
// hand-computed values, and the World's relay with them switched on: the Gilbert-Elliott
// overlay against its steady state over a long run, the transmit queue at a known
// bitrate traced by hand, and the windows of partitions, cuts and jamming regions.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include "agent.hpp"
#include "swarm/radio.hpp"
#include "swarm/rng.hpp"
#include "world.hpp"

namespace swarm {
namespace {

TEST(RadioEquations, PathLossLogDistance) {
  EXPECT_DOUBLE_EQ(path_loss_db(100, 40, 1, 2), 80);    // 40 + 20 log10(100)
  EXPECT_DOUBLE_EQ(path_loss_db(1000, 40, 1, 3), 130);  // 40 + 30 log10(1000)
  EXPECT_DOUBLE_EQ(path_loss_db(50, 31.7, 10, 2.5), 31.7 + 25 * std::log10(5.0));
  EXPECT_DOUBLE_EQ(path_loss_db(0.5, 40, 1, 2), 40);    // clamped to d0
}

TEST(RadioEquations, SnrInDecibels) {
  EXPECT_DOUBLE_EQ(snr_db(20, 80, 0, -95, 0), 35);
  EXPECT_DOUBLE_EQ(snr_db(14, 120, 3, -117, 21), 29);  // 14 - 120 - 3 + 117 + 21
}

TEST(RadioEquations, BitErrorRates) {
  // Hand values (Python: 0.5 * erfc(x / sqrt(2))).
  EXPECT_NEAR(bit_error_rate(Modulation::Bpsk, std::pow(10, 0.96)) / 9.736176018578632e-06, 1, 1e-9);
  EXPECT_NEAR(bit_error_rate(Modulation::Qpsk, std::pow(10, 1.2)) / 3.430262386641538e-05, 1, 1e-9);
  EXPECT_NEAR(bit_error_rate(Modulation::Fsk, 20) / 2.2699964881242427e-05, 1, 1e-12);
  EXPECT_NEAR(bit_error_rate(Modulation::Qam16, 100) / 2.904081161641536e-06, 1, 1e-9);
  EXPECT_NEAR(bit_error_rate(Modulation::Qam64, 1000) / 1.509756808288804e-12, 1, 1e-6);
  EXPECT_DOUBLE_EQ(bit_error_rate(Modulation::Bpsk, 0), 0.5);
  EXPECT_DOUBLE_EQ(bit_error_rate(Modulation::Fsk, 0), 0.5);
  EXPECT_DOUBLE_EQ(bit_error_rate(Modulation::Qpsk, -3), 0.5);  // clamped: no SNR below 0
  // Monotone in the SNR.
  for (Modulation m : {Modulation::Bpsk, Modulation::Qpsk, Modulation::Qam16, Modulation::Qam64, Modulation::Fsk})
    for (double g = 0.1; g < 1e3; g *= 1.5) EXPECT_GE(bit_error_rate(m, g), bit_error_rate(m, g * 1.5));
}

TEST(RadioEquations, FragmentsAndAirBytes) {
  EXPECT_EQ(fragment_count(10032, 250), 41u);  // 40 full fragments and 32 bytes
  EXPECT_EQ(fragment_count(10000, 250), 40u);
  EXPECT_EQ(fragment_count(1, 1500), 1u);
  EXPECT_EQ(fragment_count(0, 1500), 1u);
  EXPECT_EQ(air_bytes(10032, 250, 43), 10032u + 41u * 43u);
  EXPECT_EQ(air_bytes(3232, 1500, 0), 3232u);
}

TEST(RadioEquations, PacketErrorRateGrowsWithSize) {
  EXPECT_NEAR(fragment_error_rate(1e-5, 8000), 0.0768840228619545, 1e-12);
  EXPECT_NEAR(share_error_rate(1e-5, 1000, 250, 0), 0.0768840228619545, 1e-12);   // 4 fragments, no header
  EXPECT_NEAR(share_error_rate(1e-5, 1000, 250, 10), 0.07983328739515905, 1e-12);  // 8 * (1000 + 4 * 10) bits
  EXPECT_LT(share_error_rate(1e-5, 1000, 250, 0), share_error_rate(1e-5, 2000, 250, 0));
  EXPECT_DOUBLE_EQ(fragment_error_rate(0, 8000), 0);
  EXPECT_NEAR(fragment_error_rate(1e-12, 8), 8e-12, 1e-20);  // no cancellation at tiny BER
}

TEST(RadioEquations, GilbertElliottSteadyState) {
  EXPECT_DOUBLE_EQ(ge_bad_fraction(0.1, 0.3), 0.25);
  EXPECT_DOUBLE_EQ(ge_mean_loss(0.1, 0.3, 0.2, 0.99), 0.75 * 0.01 + 0.25 * 0.8);
  EXPECT_DOUBLE_EQ(ge_mean_loss(0.05, 0.2, 0, 1), 0.2);
  EXPECT_DOUBLE_EQ(ge_mean_bad_steps(0.25), 4);
  EXPECT_DOUBLE_EQ(bytes_per_step(103424, 0.125), 1616);
}

TEST(RadioEquations, StandardNormalFromCounterUniforms) {
  double sum = 0, sq = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double z = standard_normal(counter_uniform(7, Purpose::LinkShadowing, i, 1, 2),
                                     counter_uniform(7, Purpose::LinkShadowing, i, 1, 2 + 65 * 65));
    sum += z;
    sq += z * z;
  }
  EXPECT_NEAR(sum / n, 0, 0.01);
  EXPECT_NEAR(sq / n, 1, 0.01);
}

// Two or three UAVs on a 40 x 20 grid, always in range of each other (R_c 1e6 m), no
// connectivity links: each float32 share is 3244 bytes on the wire (wire_bytes: 20 + 4 + 4 * 800 + 4 + 4 + 12 of seq, encoding, payload).
MissionConfig radio_mission(int uavs = 2) {
  MissionConfig cfg;
  cfg.grid = {40, 20, 40.0};
  cfg.comm.range_m = 1e6;
  cfg.connectivity.mode = ConnectivityMode::None;
  cfg.team.size = uavs;
  cfg.team.uavs = {{10, 10, 0}, {30, 10, 180}, {20, 5, 90}};
  cfg.team.uavs.resize(uavs);
  cfg.targets.count = 0;
  cfg.targets.cells = {};
  cfg.time.max_steps = 100000;
  cfg.mission.stop_uncertainty = 1e-9;
  cfg.validate();
  return cfg;
}

// One step of World + Agents; returns the world's record.
StepRecord step(World& world, std::deque<Agent>& agents) {
  std::vector<Share> shares;
  for (const auto& r : world.sense()) shares.push_back(agents[r.agent - 1].sense(r));
  std::vector<AgentOutput> outputs;
  for (const auto& box : world.relay(shares)) outputs.push_back(agents[box.dst - 1].act(box));
  return world.finish_step(outputs);
}

std::deque<Agent> agents_for(const World& world) {
  std::deque<Agent> a;
  for (int i = 1; i <= world.config().team.size; ++i) a.emplace_back(world.config(), i);
  return a;
}

TEST(RadioWorld, GilbertElliottMatchesItsSteadyStateOverALongRun) {
  MissionConfig cfg = radio_mission();
  cfg.comm.link.ge_p = 0.05;
  cfg.comm.link.ge_r = 0.2;  // P(bad) = 0.2, mean bad period 5 steps
  cfg.comm.link.ge_h = 0;
  cfg.comm.link.ge_k = 1;
  World world(cfg);
  auto agents = agents_for(world);
  const int steps = 6000;
  std::uint64_t lost = 0, offered = 0, runs = 0, run_steps = 0;
  bool in_run = false;
  for (int k = 0; k < steps; ++k) {
    const StepRecord rec = step(world, agents);
    const LinkStat& l = rec.link_stats[0];  // 1 -> 2
    ASSERT_EQ(l.attempted, 1u);
    ASSERT_EQ(l.delivered + l.lost_burst, 1u);
    offered += l.attempted;
    lost += l.lost_burst;
    if (l.lost_burst) {
      ++run_steps;
      if (!in_run) ++runs;
    }
    in_run = l.lost_burst != 0;
  }
  // h = 0, k = 1: a share is lost exactly in the bad state. Over 6000 steps (about 240
  // bad periods) the fraction is p / (p + r) = 0.2 within 0.03 and the mean run 1 / r = 5
  // steps within 1.
  EXPECT_NEAR(static_cast<double>(lost) / offered, ge_mean_loss(0.05, 0.2, 0, 1), 0.03);
  EXPECT_NEAR(static_cast<double>(run_steps) / runs, ge_mean_bad_steps(0.2), 1.0);
}

TEST(RadioWorld, IidLossMatchesLossProb) {
  MissionConfig cfg = radio_mission();
  cfg.comm.loss_prob = 0.2;
  World world(cfg);
  auto agents = agents_for(world);
  std::uint64_t lost = 0, offered = 0;
  for (int k = 0; k < 3000; ++k)
    for (const auto& l : step(world, agents).link_stats) {
      offered += l.attempted;
      lost += l.lost_random;
    }
  EXPECT_NEAR(static_cast<double>(lost) / offered, 0.2, 0.02);
}

TEST(RadioWorld, QueueAtAKnownBitrate) {
  // 1622 bytes per step (103808 bit/s at dt = 0.125 s): a 3244-byte share needs two
  // steps, one share arrives per step, so the queue fills to its limit of 3 and every
  // other share is tail-dropped. Hand trace of link 1 -> 2 (k: delivered share, queue
  // after the step, tail drop):
  //   k  0: -,        [s0]         (s0 half sent)
  //   k  1: s0 (d 1), [s1]
  //   k  2: -,        [s1 s2]
  //   k  3: s1 (d 2), [s2 s3]
  //   k  4: -,        [s2 s3 s4]
  //   k  5: s2 (d 3), [s3 s4]      s5 dropped (3 waiting)
  //   k  6: -,        [s3 s4 s6]
  //   k  7: s3 (d 4), [s4 s6]      s7 dropped
  //   k  9: s4 (d 5), k 11: s6 (d 5), k 13: s8 (d 5): the delay settles at 5 steps.
  MissionConfig cfg = radio_mission();
  cfg.time.dt_s = 0.125;
  cfg.uav.speed_mps = 320;  // one cell per step
  cfg.comm.link.bitrate_bps = 103808;
  cfg.comm.link.queue_limit_shares = 3;
  cfg.validate();
  World world(cfg);
  auto agents = agents_for(world);
  const std::vector<int> delay = {-1, 1, -1, 2, -1, 3, -1, 4, -1, 5, -1, 5, -1, 5};
  const std::vector<unsigned> queue = {1, 1, 2, 2, 3, 2, 3, 2, 3, 2, 3, 2, 3, 2};
  for (std::size_t k = 0; k < delay.size(); ++k) {
    const StepRecord rec = step(world, agents);
    ASSERT_EQ(rec.link_stats.size(), 2u);
    for (const LinkStat& l : rec.link_stats) {
      EXPECT_EQ(l.attempted, 1u) << "k " << k;
      EXPECT_EQ(l.delivered, delay[k] >= 0 ? 1u : 0u) << "k " << k;
      EXPECT_EQ(l.delay_sum_steps, delay[k] >= 0 ? static_cast<unsigned>(delay[k]) : 0u) << "k " << k;
      EXPECT_EQ(l.queue_shares, queue[k]) << "k " << k;
      EXPECT_EQ(l.queue_bytes, 3244u * queue[k]) << "k " << k;
      EXPECT_EQ(l.lost_queue, k >= 5 && k % 2 == 1 ? 1u : 0u) << "k " << k;
      EXPECT_EQ(l.bytes_delivered, delay[k] >= 0 ? 3244u : 0u) << "k " << k;
    }
    EXPECT_EQ(rec.metrics.messages_dropped, k >= 5 && k % 2 == 1 ? 2u : 0u) << "k " << k;
  }
}

// What the DDS world publishes (one relay: the shares, per agent a delivery of indices) assembles to
// the embedded engine's inboxes, with queues, losses and delays on: every share in the
// relay once, each named by some delivery, each delivery one share per src in src order.
TEST(RadioWorld, RelayPlanCarriesEachDeliveredShareOnce) {
  MissionConfig cfg = radio_mission(3);
  cfg.time.dt_s = 0.125;
  cfg.uav.speed_mps = 320;
  cfg.comm.link.bitrate_bps = 103808;
  cfg.comm.link.queue_limit_shares = 3;
  cfg.comm.loss_prob = 0.2;
  cfg.validate();
  World world(cfg);
  auto agents = agents_for(world);
  std::size_t delivered = 0, relayed = 0;
  for (int k = 0; k < 40; ++k) {
    std::vector<Share> shares;
    for (const auto& r : world.sense()) shares.push_back(agents[r.agent - 1].sense(r));
    const Relay plan = world.relay_plan(shares);
    ASSERT_EQ(check_message(plan, shape_of(cfg)), RejectReason::Ok) << "k " << k;
    ASSERT_EQ(plan.deliveries.size(), 3u);
    std::vector<int> named(plan.shares.size(), 0);
    std::vector<AgentOutput> outputs;
    for (const auto& d : plan.deliveries) {
      Inbox box;
      ASSERT_EQ(assemble_inbox(plan, d, box), RejectReason::Ok) << "k " << k;
      for (auto i : d.shares) ++named[i];
      for (const auto& sh : box.shares) EXPECT_LE(sh.step, static_cast<std::uint32_t>(k));
      delivered += box.shares.size();
      outputs.push_back(agents[box.dst - 1].act(box));
    }
    for (std::size_t i = 0; i < named.size(); ++i) EXPECT_GT(named[i], 0) << "k " << k << ": share " << i << " reaches nobody";
    relayed += plan.shares.size();
    world.finish_step(outputs);
  }
  EXPECT_GT(delivered, relayed) << "a share heard by two agents is relayed once";
  EXPECT_GT(relayed, 0u);
}

TEST(RadioWorld, PartitionCutAndJammingWindows) {
  MissionConfig cfg = radio_mission(3);
  CommEventConfig partition;
  partition.type = CommEventKind::Partition;
  partition.start_s = 1.0;  // steps 10 .. 19
  partition.end_s = 2.0;
  partition.groups = {{1}};  // 2 and 3: the group of the unnamed
  CommEventConfig cut;
  cut.type = CommEventKind::Cut;
  cut.start_s = 2.5;  // steps 25 .. 29
  cut.end_s = 3.0;
  cut.links = {{2, 3}};
  cut.both_directions = false;
  CommEventConfig jam;
  jam.type = CommEventKind::Jam;
  jam.start_s = 0;
  jam.end_s = 5.0;  // steps 0 .. 49
  jam.shape = JamShape::Rect;
  jam.x_min_m = -2000;
  jam.x_max_m = 0;  // the west half of the region
  jam.y_min_m = -2000;
  jam.y_max_m = 2000;
  jam.loss_prob = 1;
  cfg.comm.events = {partition, cut, jam};
  cfg.validate();
  World world(cfg);
  auto agents = agents_for(world);
  int jammed = 0, clear = 0;
  for (int k = 0; k < 60; ++k) {
    std::vector<Vec2> pos;
    for (int id = 1; id <= 3; ++id) pos.push_back(world.grid().centre(world.pose(id).cell));
    const StepRecord rec = step(world, agents);
    ASSERT_EQ(rec.link_stats.size(), 6u);
    for (const LinkStat& l : rec.link_stats) {
      const bool parted = k >= 10 && k < 20 && (l.src == 1) != (l.dst == 1);
      const bool is_cut = k >= 25 && k < 30 && l.src == 2 && l.dst == 3;
      const bool west = pos[l.src - 1].x <= 0 || pos[l.dst - 1].x <= 0;
      const bool jams = k < 50 && west && !parted && !is_cut;
      EXPECT_EQ(l.lost_partition, parted ? 1u : 0u) << "k " << k << " " << l.src << "->" << l.dst;
      EXPECT_EQ(l.lost_cut, is_cut ? 1u : 0u) << "k " << k << " " << l.src << "->" << l.dst;
      EXPECT_EQ(l.lost_jamming, jams ? 1u : 0u) << "k " << k << " " << l.src << "->" << l.dst;
      EXPECT_EQ(l.delivered, parted || is_cut || jams ? 0u : 1u) << "k " << k << " " << l.src << "->" << l.dst;
      (jams ? jammed : clear) += 1;
    }
  }
  EXPECT_GT(jammed, 10);  // the windows were exercised
  EXPECT_GT(clear, 10);
}

TEST(RadioWorld, LogDistanceSnrFromThePosesAndFragmentLoss) {
  MissionConfig cfg = radio_mission();
  cfg.comm.link.model = LinkModel::LogDistance;
  cfg.comm.link.tx_power_dbm = 0;
  cfg.comm.link.path_loss_d0_db = 40;
  cfg.comm.link.exponent = 3;
  cfg.comm.link.noise_floor_dbm = -110;
  cfg.comm.link.modulation = Modulation::Bpsk;
  cfg.comm.link.mtu_bytes = 250;
  cfg.comm.link.header_bytes = 20;
  cfg.comm.link.pairs = {{2, 1, 6, 0}};  // 2 -> 1 loses 6 dB more
  World world(cfg);
  auto agents = agents_for(world);
  double expected_loss = 0, lost = 0;
  for (int k = 0; k < 400; ++k) {
    const Vec2 p1 = world.grid().centre(world.pose(1).cell), p2 = world.grid().centre(world.pose(2).cell);
    const double d = std::hypot(p1.x - p2.x, p1.y - p2.y);
    const StepRecord rec = step(world, agents);
    const double snr12 = 0 - (40 + 30 * std::log10(std::max(d, 1.0))) + 110;
    EXPECT_NEAR(rec.link_stats[0].snr_db, snr12, 1e-9) << "k " << k;
    EXPECT_NEAR(rec.link_stats[1].snr_db, snr12 - 6, 1e-9) << "k " << k;
    for (const LinkStat& l : rec.link_stats) {
      const double ber = bit_error_rate(Modulation::Bpsk, std::pow(10, l.snr_db / 10));
      expected_loss += share_error_rate(ber, 3244, 250, 20);
      lost += l.lost_fragment;
      EXPECT_EQ(l.delivered + l.lost_fragment, 1u);
    }
  }
  // The realised losses follow the PER of the step's SNR (a sum of Bernoulli draws).
  EXPECT_GT(expected_loss, 20);  // the distances did put some links near the edge
  EXPECT_NEAR(lost, expected_loss, 4 * std::sqrt(expected_loss) + 1);
}

TEST(RadioWorld, SameSeedSameDeliveries) {
  MissionConfig cfg = radio_mission(3);
  cfg.comm.link = radio_preset(RadioPreset::EspNow);
  cfg.comm.link.ge_p = 0.1;
  cfg.comm.link.ge_r = 0.3;
  cfg.comm.loss_prob = 0.05;
  World w1(cfg), w2(cfg);
  auto a1 = agents_for(w1), a2 = agents_for(w2);
  for (int k = 0; k < 50; ++k) {
    const StepRecord r1 = step(w1, a1), r2 = step(w2, a2);
    ASSERT_EQ(r1.link_stats.size(), r2.link_stats.size());
    for (std::size_t i = 0; i < r1.link_stats.size(); ++i) {
      EXPECT_EQ(r1.link_stats[i].delivered, r2.link_stats[i].delivered);
      EXPECT_EQ(r1.link_stats[i].queue_bytes, r2.link_stats[i].queue_bytes);
      EXPECT_EQ(r1.link_stats[i].snr_db, r2.link_stats[i].snr_db);
    }
  }
}

}  // namespace
}  // namespace swarm
