// Share encodings (swarm/encoding.hpp): hand-computed codes, payloads and byte counts,
// delta + keyframe recovery after a lost share, the payload checks, and the agent's use
// of its neighbour copies (stale copies are not fused).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "agent.hpp"
#include "swarm/config.hpp"
#include "swarm/encoding.hpp"
#include "swarm/protocol.hpp"

namespace swarm {
namespace {

EncodingConfig enc(ShareEncoding kind, double q_max = 6.0, int keyframe_every = 10) {
  EncodingConfig c;
  c.kind = kind;
  c.q_max = q_max;
  c.keyframe_every = keyframe_every;
  return c;
}

TEST(Quantiser, HandComputedCodesAndSteps) {
  // q_max = 6.35, int8: step = 6.35 / 127 = 0.05.
  EXPECT_DOUBLE_EQ(quantisation_step(6.35, 8), 0.05);
  EXPECT_DOUBLE_EQ(quantisation_step(6.0, 16), 6.0 / 32767);
  EXPECT_EQ(quantise(0.0, 6.35, 8), 0);
  EXPECT_EQ(quantise(0.124, 6.35, 8), 2);    // 2.48 -> 2
  EXPECT_EQ(quantise(0.126, 6.35, 8), 3);    // 2.52 -> 3
  EXPECT_EQ(quantise(-0.126, 6.35, 8), -3);  // symmetric
  EXPECT_EQ(quantise(6.35, 6.35, 8), 127);
  EXPECT_EQ(quantise(100.0, 6.35, 8), 127);    // clipped
  EXPECT_EQ(quantise(-100.0, 6.35, 8), -127);  // clipped, never -128
  EXPECT_EQ(quantise(-6.0, 6.0, 16), -32767);
  EXPECT_FLOAT_EQ(dequantise(3, 6.35, 8), 0.15f);
  EXPECT_FLOAT_EQ(dequantise(-127, 6.35, 8), -6.35f);
  EXPECT_THROW(quantisation_step(6.0, 12), std::invalid_argument);
}

TEST(Quantiser, DensePayloadIsLittleEndianCodes) {
  const std::vector<std::int16_t> codes{1, -1, 300, -32767};
  EXPECT_EQ(encode_dense(codes, 16), (std::vector<std::uint8_t>{0x01, 0x00, 0xff, 0xff, 0x2c, 0x01, 0x01, 0x80}));
  const std::vector<std::int16_t> small{1, -1, 127};
  EXPECT_EQ(encode_dense(small, 8), (std::vector<std::uint8_t>{0x01, 0xff, 0x7f}));
  std::vector<std::int16_t> back(4);
  decode_dense(encode_dense(codes, 16), 16, back);
  EXPECT_EQ(back, codes);
}

TEST(Delta, HandComputedPayload) {
  // Cells 0..199; codes differ from the base at 2, 3 and 150.
  std::vector<std::int16_t> base(200, 0), codes(200, 0);
  codes[2] = 5;
  codes[3] = -2;
  codes[150] = 127;
  // flag 0; gap 2, code 5; gap 0, code -2; gap 146 = 0x92 0x01 (LEB128), code 127.
  EXPECT_EQ(encode_delta(codes, base, false, 8),
            (std::vector<std::uint8_t>{0x00, 0x02, 0x05, 0x00, 0xfe, 0x92, 0x01, 0x7f}));
  const auto p16 = encode_delta(codes, base, true, 16);
  EXPECT_EQ(p16, (std::vector<std::uint8_t>{0x01, 0x02, 0x05, 0x00, 0x00, 0xfe, 0xff, 0x92, 0x01, 0x7f, 0x00}));
  EXPECT_TRUE(delta_is_keyframe(p16));
  std::vector<std::int16_t> out(200, 0);
  std::vector<std::size_t> changed;
  apply_delta(p16, 16, out, [&](std::size_t c) { changed.push_back(c); });
  EXPECT_EQ(out, codes);
  EXPECT_EQ(changed, (std::vector<std::size_t>{2, 3, 150}));
  // Nothing changed: the flag byte alone.
  EXPECT_EQ(encode_delta(base, base, false, 8), (std::vector<std::uint8_t>{0x00}));
}

TEST(Delta, CheckPayloadRefusesMalformed) {
  const auto d8 = ShareEncoding::Delta8;
  EXPECT_TRUE(check_payload(d8, std::vector<std::uint8_t>{0x00}, 4));
  EXPECT_TRUE(check_payload(d8, std::vector<std::uint8_t>{0x01, 0x03, 0x05}, 4));   // cell 3
  EXPECT_FALSE(check_payload(d8, std::vector<std::uint8_t>{}, 4));                  // no flag
  EXPECT_FALSE(check_payload(d8, std::vector<std::uint8_t>{0x02}, 4));              // flag 2
  EXPECT_FALSE(check_payload(d8, std::vector<std::uint8_t>{0x00, 0x04, 0x05}, 4));  // cell 4 of 4
  EXPECT_FALSE(check_payload(d8, std::vector<std::uint8_t>{0x00, 0x01}, 4));        // code missing
  EXPECT_FALSE(check_payload(d8, std::vector<std::uint8_t>{0x00, 0x00, 0x80}, 4));  // code -128
  EXPECT_FALSE(check_payload(d8, std::vector<std::uint8_t>{0x00, 0x80, 0x80, 0x80, 0x00, 0x01}, 4));  // 4-byte varint
  EXPECT_FALSE(check_payload(ShareEncoding::Delta16, std::vector<std::uint8_t>{0x00, 0x00, 0x01}, 4));  // half a code
  EXPECT_TRUE(check_payload(ShareEncoding::Int8, std::vector<std::uint8_t>(4, 0x7f), 4));
  EXPECT_FALSE(check_payload(ShareEncoding::Int8, std::vector<std::uint8_t>(3, 0), 4));
  EXPECT_FALSE(check_payload(ShareEncoding::Int8, std::vector<std::uint8_t>{0, 0, 0, 0x80}, 4));
  EXPECT_FALSE(check_payload(ShareEncoding::Int16, std::vector<std::uint8_t>{0, 0x80, 0, 0}, 2));  // -32768
  EXPECT_TRUE(check_payload(ShareEncoding::Float32, {}, 4));
  EXPECT_FALSE(check_payload(ShareEncoding::Observations, std::vector<std::uint8_t>{0}, 4));
  // The bound: every cell an entry with gap 0 (the largest correct delta).
  std::vector<std::int16_t> all(50, 127), zero(50, 0);
  EXPECT_EQ(encode_delta(all, zero, false, 16).size(), 1 + 50 * 3u);
  EXPECT_EQ(max_payload_bytes(ShareEncoding::Delta16, 50), 1 + 50 * 3u);
  EXPECT_EQ(max_payload_bytes(ShareEncoding::Int16, 50), 100u);
  EXPECT_EQ(max_payload_bytes(ShareEncoding::Float32, 50), 0u);
}

TEST(Delta, StaleAfterALostShareUntilTheNextKeyframe) {
  const std::size_t cells = 6;
  const auto cfg = enc(ShareEncoding::Delta8, 6.35, 4);  // step 0.05, keyframes at seq 0, 4, 8
  ShareEncoder tx(cfg, cells, 0.0);
  NeighbourCopy rx(cfg, cells, 0.0);
  std::vector<float> h(cells, 0.0f);
  std::vector<Share> sent;
  for (int k = 0; k < 9; ++k) {
    h[k % cells] += 0.5f;  // one cell changes per share
    Share s;
    tx.encode(h, s);
    EXPECT_EQ(s.seq, static_cast<std::uint32_t>(k));
    EXPECT_EQ(delta_is_keyframe(s.payload), k % 4 == 0);
    sent.push_back(s);
    if (k == 2) continue;  // lost: shares 3 is a delta on a copy that missed 2
    const auto got = rx.update(s);
    if (k < 2 || k >= 4) {
      ASSERT_EQ(got.size(), cells) << k;
      for (std::size_t c = 0; c < cells; ++c) EXPECT_FLOAT_EQ(got[c], h[c]) << k;  // 0.5 steps are exact
    } else {
      EXPECT_TRUE(got.empty()) << k;  // 3: stale until the keyframe of seq 4
      EXPECT_FALSE(rx.synced());
    }
  }
  // Delta sizes: flag + one (gap, code) entry; keyframe 4: the 5 cells off the prior.
  EXPECT_EQ(sent[1].payload.size(), 3u);
  EXPECT_EQ(sent[4].payload.size(), 1 + 5 * 2u);
  // stale_copy fuse: the copy of share 1 is fused while stale (shares 2 lost, 3 a delta
  // on 2: not applied), then the keyframe 4 rebuilds it.
  auto cfg_fuse = cfg;
  cfg_fuse.stale_copy = StaleCopy::Fuse;
  NeighbourCopy keep(cfg_fuse, cells, 0.0);
  keep.update(sent[0]);
  const auto after1 = keep.update(sent[1]);
  EXPECT_EQ(std::vector<float>(after1.begin(), after1.end()), (std::vector<float>{0.5f, 0.5f, 0, 0, 0, 0}));
  NeighbourCopy keep2(cfg_fuse, cells, 0.0);
  keep2.update(sent[0]);
  keep2.update(sent[1]);
  const auto stale3 = keep2.update(sent[3]);
  EXPECT_EQ(std::vector<float>(stale3.begin(), stale3.end()), (std::vector<float>{0.5f, 0.5f, 0, 0, 0, 0}));
  EXPECT_FALSE(keep2.synced());
  const auto fresh4 = keep2.update(sent[4]);
  EXPECT_EQ(std::vector<float>(fresh4.begin(), fresh4.end()), (std::vector<float>{0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0}));
  NeighbourCopy never(cfg_fuse, cells, 0.0);
  EXPECT_TRUE(never.update(sent[5]).empty());  // no keyframe yet: nothing to fuse
  // A receiver that first hears a sender in the middle of a chain waits for a keyframe.
  NeighbourCopy late(cfg, cells, 0.0);
  EXPECT_TRUE(late.update(sent[5]).empty());
  EXPECT_TRUE(late.update(sent[6]).empty());
  EXPECT_TRUE(late.update(sent[7]).empty());
  EXPECT_EQ(late.update(sent[8]).size(), cells);
}

TEST(Delta, KeyframeEveryOneIsAlwaysFresh) {
  const auto cfg = enc(ShareEncoding::Delta16, 6.0, 1);
  ShareEncoder tx(cfg, 3, 0.0);
  NeighbourCopy rx(cfg, 3, 0.0);
  std::vector<float> h{1.0f, -2.0f, 0.0f};
  Share a, b;
  tx.encode(h, a);
  tx.encode(h, b);
  EXPECT_TRUE(delta_is_keyframe(b.payload));
  EXPECT_EQ(rx.update(b).size(), 3u);  // a lost: b rebuilds from the prior
}

TEST(WireBytes, HandComputed) {
  Share s;
  EXPECT_EQ(wire_bytes(s), 44u);  // 24 header + encoding 1 + pad 3 + four empty sequences 16
  s.h.assign(2500, 0.0f);         // float32 at 50x50
  EXPECT_EQ(wire_bytes(s), 44u + 10000);
  s.h.clear();
  s.payload.assign(2500, 0);      // int8 at 50x50
  EXPECT_EQ(wire_bytes(s), 44u + 2500);
  s.payload.assign(3, 0);         // a payload of 3 B pads to 4 before the links
  s.links = {2, 3};
  EXPECT_EQ(wire_bytes(s), 44u + 3 + 1 + 8);
  s.observations.resize(2);       // 8 + 5
  EXPECT_EQ(wire_bytes(s), 44u + 3 + 1 + 8 + 13);
}

MissionConfig small_mission(ShareEncoding kind, FusionMode fusion) {
  MissionConfig cfg;
  cfg.grid.cells_x = 10;
  cfg.grid.cells_y = 10;
  cfg.time.max_steps = 50;
  cfg.team.size = 2;
  cfg.team.uavs = {{2, 2, 0}, {8, 8, 180}};
  cfg.targets.count = 1;
  cfg.targets.cells = {{5, 5}};
  cfg.maps.fusion = fusion;
  cfg.comm.encoding.kind = kind;
  cfg.comm.encoding.keyframe_every = 3;
  cfg.validate();
  return cfg;
}

TEST(ShareCheck, OneReasonPerRule) {
  const auto cfg = small_mission(ShareEncoding::Delta8, FusionMode::Consensus);
  const MissionShape shape = shape_of(cfg);
  EXPECT_EQ(bounds_of(cfg).payload, 1 + 100 + 100u);
  Share s;
  s.src = 1;
  s.pose = {{2, 2}, 0};
  s.encoding = ShareEncoding::Delta8;
  s.payload = {0x00};
  EXPECT_EQ(check_message(s, shape), RejectReason::Ok);
  Share bad = s;
  bad.encoding = ShareEncoding::Int8;
  EXPECT_EQ(check_message(bad, shape), RejectReason::EncodingMismatch);
  bad.encoding = static_cast<ShareEncoding>(9);  // any octet can arrive
  EXPECT_EQ(check_message(bad, shape), RejectReason::EncodingMismatch);
  bad = s;
  bad.h.assign(100, 0.0f);  // a float map beside the payload
  EXPECT_EQ(check_message(bad, shape), RejectReason::BadSize);
  bad = s;
  bad.payload = {0x00, 0x63, 0x01};  // gap 99 -> cell 99: fine; then another past the end
  EXPECT_EQ(check_message(bad, shape), RejectReason::Ok);
  bad.payload.insert(bad.payload.end(), {0x00, 0x01});
  EXPECT_EQ(check_message(bad, shape), RejectReason::BadPayload);
  EXPECT_STREQ(to_string(RejectReason::EncodingMismatch), "encoding_mismatch");
  EXPECT_STREQ(to_string(RejectReason::BadPayload), "bad_payload");
}

TEST(EncodingConfig, PairingsAndRanges) {
  MissionConfig cfg;
  cfg.comm.encoding.kind = ShareEncoding::Observations;
  EXPECT_THROW(cfg.validate(), ConfigError);  // consensus needs H_j
  try {
    cfg.validate();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("comm.encoding.kind = 'observations'"), std::string::npos);
  }
  cfg.maps.fusion = FusionMode::Evidence;
  EXPECT_NO_THROW(cfg.validate());
  cfg.maps.fusion = FusionMode::None;
  EXPECT_NO_THROW(cfg.validate());
  cfg = MissionConfig{};
  cfg.comm.encoding.kind = ShareEncoding::Int8;
  cfg.comm.encoding.q_max = 2.0;  // below |ln(1/0.9 - 1)| = 2.197
  EXPECT_THROW(cfg.validate(), ConfigError);
  cfg.comm.encoding.q_max = 2.5;
  EXPECT_NO_THROW(cfg.validate());
  cfg.comm.encoding.keyframe_every = 0;
  EXPECT_THROW(cfg.validate(), ConfigError);
  MissionConfig y = load_mission_yaml("comm:\n  encoding:\n    kind: delta8\n    keyframe_every: 5\n");
  EXPECT_EQ(y.comm.encoding.kind, ShareEncoding::Delta8);
  EXPECT_EQ(y.comm.encoding.keyframe_every, 5);
  EXPECT_EQ(load_mission_yaml(to_yaml(y)).comm.encoding.kind, ShareEncoding::Delta8);
  EXPECT_THROW(load_mission_yaml("comm:\n  encoding:\n    kind: zip\n"), ConfigError);
  EXPECT_EQ(load_mission_yaml("comm:\n  encoding:\n    stale_copy: fuse\n").comm.encoding.stale_copy, StaleCopy::Fuse);
  EXPECT_THROW(load_mission_yaml("comm:\n  encoding:\n    stale_copy: maybe\n"), ConfigError);
  EXPECT_THROW(load_mission_yaml("comm:\n  encoding:\n    bits: 8\n"), ConfigError);
}

// Two agents: B hears A; A's share of step 1 is lost. With delta8 and keyframes every 3
// shares, B fuses A's map at step 0, not at 1 (lost) nor 2 (a delta on a copy that missed
// 1: stale), and again at 3 (keyframe). A detects cell 11 every step; B never sees it.
TEST(AgentEncoding, StaleNeighbourIsLeftOutOfConsensus) {
  const auto cfg = small_mission(ShareEncoding::Delta8, FusionMode::Consensus);
  Agent a(cfg, 1), b(cfg, 2);
  const double v_hit = std::log(0.3 / 0.9);  // (9)
  const auto q8 = [](double h) { return static_cast<double>(dequantise(quantise(h, 6.0, 8), 6.0, 8)); };
  // Hand-computed Q_b at cell 11 after each step (N = 2: w = 1/2 each when A is fused).
  const double q0 = 0.5 * 0 + 0.5 * q8(v_hit);
  const double expected[4] = {q0, q0, q0, 0.5 * static_cast<float>(q0) + 0.5 * q8(4 * v_hit)};
  for (std::uint32_t k = 0; k < 4; ++k) {
    const Share sa = a.sense(SensorReading{k, 1, {}, {{2, 2}, 0}, {{11, true}}});
    b.sense(SensorReading{k, 2, {}, {{8, 8}, 4}, {{77, false}}});
    Inbox box{k, 2, {}, {}};
    if (k != 1) box.shares.push_back(sa);
    const AgentOutput out = b.act(box);
    EXPECT_EQ(out.command.stats.neighbours, k != 1 ? 1u : 0u);
    EXPECT_NEAR(b.q()[11], expected[k], 1e-6) << "step " << k;
    a.act(Inbox{k, 1, {}, {}});
  }
}

// Observations only with evidence fusion: Q_b = H_b + v_a, A's hit counted in full.
TEST(AgentEncoding, ObservationsOnlyAddsTheNeighboursIncrements) {
  const auto cfg = small_mission(ShareEncoding::Observations, FusionMode::Evidence);
  Agent a(cfg, 1), b(cfg, 2);
  const Share sa = a.sense(SensorReading{0, 1, {}, {{2, 2}, 0}, {{11, true}}});
  EXPECT_TRUE(sa.h.empty());
  EXPECT_TRUE(sa.payload.empty());
  ASSERT_EQ(sa.observations.size(), 1u);
  EXPECT_EQ(wire_bytes(sa), 44u + 5);
  b.sense(SensorReading{0, 2, {}, {{8, 8}, 4}, {{77, false}}});
  b.act(Inbox{0, 2, {}, {sa}});
  EXPECT_NEAR(b.q()[11], std::log(0.3 / 0.9), 1e-6);
  EXPECT_NEAR(b.q()[77], std::log(0.7 / 0.1), 1e-6);  // its own miss, in full
}

}  // namespace
}  // namespace swarm
