// Property tests of the share encodings (swarm/encoding.hpp): the quantiser's error bound
// (half a step inside [-Q_max, Q_max], clipping beyond), dense and delta round trips, a
// delta chain under random loss (a copy is either exactly the sender's map or stale, and
// every keyframe brings it back), and that check_payload admits only what decodes.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "swarm/encoding.hpp"

namespace swarm {
namespace {

RC_GTEST_PROP(EncodingProperty, QuantiserErrorIsAtMostHalfAStepInsideAndClipsOutside, ()) {
  const int bits = *rc::gen::element(8, 16);
  const double q_max = *rc::gen::inRange(100, 5001) / 100.0;  // 1 .. 50
  const double h = *rc::gen::inRange(-1'000'000, 1'000'001) / 1e6 * 2 * q_max;  // [-2 q_max, 2 q_max]
  const double step = quantisation_step(q_max, bits);
  const std::int32_t code = quantise(h, q_max, bits);
  RC_ASSERT(std::abs(code) <= (1 << (bits - 1)) - 1);
  const double back = dequantise(code, q_max, bits);
  const double float_eps = 1e-6 * q_max;  // the value travels as float
  if (std::abs(h) <= q_max) RC_ASSERT(std::abs(back - h) <= step / 2 + float_eps);
  else RC_ASSERT(std::abs(back - std::copysign(q_max, h)) <= float_eps);
}

// quantise rounds without std::lround (docs/PERFORMANCE.md): it must give std::lround's
// code (half away from zero) for every value, exact halves and the clipping edges included.
// With q_max = top / 16 the step is 1/16, so (k + 1/2) * step is an exact tie.
RC_GTEST_PROP(EncodingProperty, QuantiserRoundsAsLroundHalfAwayFromZero, ()) {
  const int bits = *rc::gen::element(8, 16);
  const int top = (1 << (bits - 1)) - 1;
  const double q_max = *rc::gen::element(1.0, 6.0, 6.35, 7.3, top / 16.0);
  const double step = q_max / top;
  const int k = *rc::gen::inRange(-top - 2, top + 2);
  std::vector<double> hs{*rc::gen::inRange(-3'000'000, 3'000'001) / 1e6 * q_max};
  double tie = (k + 0.5) * step;  // and its float neighbours, on both sides
  for (int i = 0; i < 3; ++i) tie = std::nextafter(tie, -1e9);
  for (int i = 0; i < 7; ++i, tie = std::nextafter(tie, 1e9)) hs.push_back(tie);
  for (const double h : hs) {
    const double clipped = std::min(std::max(h, -q_max), q_max);
    const long rounded = std::lround(clipped / step);
    const auto expected = static_cast<std::int32_t>(std::min<long>(std::max<long>(rounded, -top), top));
    RC_ASSERT(quantise(h, q_max, bits) == expected);
  }
}

RC_GTEST_PROP(EncodingProperty, DenseRoundTrip, ()) {
  const int bits = *rc::gen::element(8, 16);
  const int top = (1 << (bits - 1)) - 1;
  const auto codes = *rc::gen::container<std::vector<std::int16_t>>(
      rc::gen::map(rc::gen::inRange(-top, top + 1), [](int v) { return static_cast<std::int16_t>(v); }));
  const auto payload = encode_dense(codes, bits);
  RC_ASSERT(payload.size() == codes.size() * (bits / 8));
  RC_ASSERT(check_payload(bits == 8 ? ShareEncoding::Int8 : ShareEncoding::Int16, payload, codes.size()));
  std::vector<std::int16_t> back(codes.size());
  decode_dense(payload, bits, back);
  RC_ASSERT(back == codes);
}

RC_GTEST_PROP(EncodingProperty, DeltaChainUnderLossIsExactOrStale, ()) {
  const auto kind = *rc::gen::element(ShareEncoding::Delta8, ShareEncoding::Delta16);
  const int bits = code_bits(kind);
  const std::size_t cells = *rc::gen::inRange<std::size_t>(1, 300);
  EncodingConfig cfg;
  cfg.kind = kind;
  cfg.q_max = 6.0;
  cfg.keyframe_every = *rc::gen::inRange(1, 8);
  cfg.stale_copy = *rc::gen::element(StaleCopy::Exclude, StaleCopy::Fuse);
  const double prior = *rc::gen::element(0.0, 1.5);
  ShareEncoder tx(cfg, cells, prior);
  NeighbourCopy rx(cfg, cells, prior);
  std::vector<float> h(cells, static_cast<float>(prior));
  const int shares = *rc::gen::inRange(1, 40);
  bool stale = true;  // nothing received yet
  std::vector<float> last_complete;  // the copy as of the last in-sync share (stale_copy fuse)
  for (int k = 0; k < shares; ++k) {
    // A few cells change per step (a FoV), sometimes many (fusion).
    const int changes = *rc::gen::inRange(0, static_cast<int>(cells) + 1);
    for (int c = 0; c < changes; ++c)
      h[*rc::gen::inRange<std::size_t>(0, cells)] = static_cast<float>(*rc::gen::inRange(-7000, 7001) / 1000.0);
    Share s;
    tx.encode(h, s);
    RC_ASSERT(check_payload(kind, s.payload, cells));
    RC_ASSERT(s.payload.size() <= max_payload_bytes(kind, cells));
    const bool keyframe = s.seq % static_cast<std::uint32_t>(cfg.keyframe_every) == 0;
    RC_ASSERT(delta_is_keyframe(s.payload) == keyframe);
    if (*rc::gen::inRange(0, 4) == 0) {  // lost
      stale = true;
      continue;
    }
    if (keyframe) stale = false;
    const auto got = rx.update(s);
    if (!stale) {
      RC_ASSERT(got.size() == cells);
      last_complete.assign(cells, 0.0f);
      for (std::size_t c = 0; c < cells; ++c) {
        RC_ASSERT(got[c] == dequantise(quantise(h[c], cfg.q_max, bits), cfg.q_max, bits));
        last_complete[c] = got[c];
      }
    } else if (cfg.stale_copy == StaleCopy::Fuse && !last_complete.empty()) {
      RC_ASSERT(std::vector<float>(got.begin(), got.end()) == last_complete);  // held, not patched
    } else {
      RC_ASSERT(got.empty());
    }
  }
}

RC_GTEST_PROP(EncodingProperty, CheckedPayloadsDecodeInsideTheGrid, ()) {
  const auto kind = *rc::gen::element(ShareEncoding::Delta8, ShareEncoding::Delta16, ShareEncoding::Int8,
                                      ShareEncoding::Int16);
  const std::size_t cells = *rc::gen::inRange<std::size_t>(1, 40);
  const int bits = code_bits(kind);
  // Mostly well-shaped payloads (so that many pass the check) with arbitrary bytes in them.
  std::vector<std::uint8_t> payload;
  if (is_delta(kind)) {
    payload.push_back(static_cast<std::uint8_t>(*rc::gen::inRange(0, 3)));  // 2: refused
    const int entries = *rc::gen::inRange(0, 12);
    for (int e = 0; e < entries; ++e) {
      payload.push_back(static_cast<std::uint8_t>(*rc::gen::inRange(0, 12)));  // gap, sometimes past the grid
      for (int b = 0; b < bits / 8; ++b) payload.push_back(*rc::gen::arbitrary<std::uint8_t>());
    }
  } else {
    payload = *rc::gen::container<std::vector<std::uint8_t>>(cells * (bits / 8), rc::gen::arbitrary<std::uint8_t>());
  }
  if (*rc::gen::inRange(0, 5) == 0) payload.push_back(*rc::gen::arbitrary<std::uint8_t>());  // trailing junk
  RC_CLASSIFY(check_payload(kind, payload, cells), "accepted");
  if (!check_payload(kind, payload, cells)) return;
  std::vector<std::int16_t> codes(cells, 0);
  const int top = (1 << (bits - 1)) - 1;
  if (is_delta(kind)) {
    apply_delta(payload, bits, codes, [&](std::size_t c) { RC_ASSERT(c < cells); });
  } else {
    decode_dense(payload, bits, codes);
  }
  for (auto c : codes) RC_ASSERT(std::abs(int{c}) <= top);
}

}  // namespace
}  // namespace swarm
