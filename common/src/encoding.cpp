#include "swarm/encoding.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace swarm {

int code_bits(ShareEncoding e) {
  switch (e) {
    case ShareEncoding::Int8:
    case ShareEncoding::Delta8: return 8;
    case ShareEncoding::Int16:
    case ShareEncoding::Delta16: return 16;
    case ShareEncoding::Float32:
    case ShareEncoding::Observations: return 0;
  }
  return 0;
}

bool is_delta(ShareEncoding e) { return e == ShareEncoding::Delta8 || e == ShareEncoding::Delta16; }

namespace {
std::int32_t max_code(int bits) { return (std::int32_t{1} << (bits - 1)) - 1; }

void require_bits(int bits, const char* who) {
  if (bits != 8 && bits != 16) throw std::invalid_argument(std::string(who) + ": bits must be 8 or 16");
}

void write_code(std::vector<std::uint8_t>& out, std::int16_t code, int bits) {
  const auto u = static_cast<std::uint16_t>(code);
  out.push_back(static_cast<std::uint8_t>(u & 0xff));
  if (bits == 16) out.push_back(static_cast<std::uint8_t>(u >> 8));
}

void write_varint(std::vector<std::uint8_t>& out, std::uint32_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<std::uint8_t>(v));
}

std::vector<std::int16_t> codes_of(double h, std::size_t cells, double q_max, int bits) {
  return std::vector<std::int16_t>(cells, bits ? static_cast<std::int16_t>(quantise(h, q_max, bits)) : 0);
}
}  // namespace

double quantisation_step(double q_max, int bits) {
  require_bits(bits, "quantisation_step");
  return q_max / max_code(bits);
}

namespace {
/// std::lround (half away from zero) without the library call: truncate, then the exact
/// fraction decides. Outside +-2^31 (and for NaN) std::lround itself.
std::int64_t round_half_away(double x) {
  if (!(std::abs(x) < 2147483648.0)) return std::lround(x);
  const auto t = static_cast<std::int64_t>(x);
  const double frac = x - static_cast<double>(t);  // exact for |x| < 2^52
  return t + (frac >= 0.5) - (frac <= -0.5);
}

/// quantise with the step and the top code computed by the caller (once per map).
std::int32_t quantise_with(double h, double q_max, double step, std::int32_t top) {
  const double clipped = std::clamp(h, -q_max, q_max);
  const auto code = static_cast<std::int32_t>(round_half_away(clipped / step));
  return std::clamp(code, -top, top);  // q_max / step may round past the top
}
}  // namespace

std::int32_t quantise(double h, double q_max, int bits) {
  return quantise_with(h, q_max, quantisation_step(q_max, bits), max_code(bits));
}

float dequantise(std::int32_t code, double q_max, int bits) {
  return static_cast<float>(code * quantisation_step(q_max, bits));
}

std::vector<std::uint8_t> encode_dense(std::span<const std::int16_t> codes, int bits) {
  require_bits(bits, "encode_dense");
  std::vector<std::uint8_t> out;
  out.reserve(codes.size() * (bits / 8));
  for (auto c : codes) write_code(out, c, bits);
  return out;
}

void decode_dense(std::span<const std::uint8_t> payload, int bits, std::span<std::int16_t> codes) {
  require_bits(bits, "decode_dense");
  if (payload.size() != codes.size() * (bits / 8)) throw std::invalid_argument("decode_dense: payload size");
  std::size_t pos = 0;
  for (auto& c : codes) c = encoding_detail::read_code(payload, pos, bits);
}

std::vector<std::uint8_t> encode_delta(std::span<const std::int16_t> codes, std::span<const std::int16_t> base,
                                       bool keyframe, int bits) {
  require_bits(bits, "encode_delta");
  if (codes.size() != base.size()) throw std::invalid_argument("encode_delta: codes and base differ in size");
  std::vector<std::uint8_t> out{static_cast<std::uint8_t>(keyframe ? 1 : 0)};
  std::int64_t previous = -1;
  for (std::size_t c = 0; c < codes.size(); ++c) {
    if (codes[c] == base[c]) continue;
    write_varint(out, static_cast<std::uint32_t>(static_cast<std::int64_t>(c) - previous - 1));
    write_code(out, codes[c], bits);
    previous = static_cast<std::int64_t>(c);
  }
  return out;
}

bool delta_is_keyframe(std::span<const std::uint8_t> payload) { return !payload.empty() && payload[0] == 1; }

bool check_payload(ShareEncoding e, std::span<const std::uint8_t> payload, std::size_t cells) {
  const int bits = code_bits(e);
  if (bits == 0) return payload.empty();
  const std::int32_t top = max_code(bits);
  std::size_t pos = 0;
  if (!is_delta(e)) {
    if (payload.size() != cells * (bits / 8)) return false;
    while (pos < payload.size())
      if (std::abs(std::int32_t{encoding_detail::read_code(payload, pos, bits)}) > top) return false;
    return true;
  }
  if (payload.empty() || payload[0] > 1) return false;
  // Every share an agent fuses passes here first: one pass, the code width fixed per loop.
  const auto check_entries = [&](auto code_bytes) {
    std::size_t at = 1;
    std::int64_t index = -1;
    const auto cell_count = static_cast<std::int64_t>(cells);
    while (at < payload.size()) {
      std::uint32_t gap = 0;
      if (!encoding_detail::read_varint(payload, at, gap)) return false;
      index += std::int64_t{gap} + 1;
      if (index >= cell_count || payload.size() - at < code_bytes) return false;
      if (std::abs(std::int32_t{encoding_detail::read_code(payload, at, 8 * code_bytes)}) > top) return false;
    }
    return true;
  };
  return bits == 8 ? check_entries(std::integral_constant<std::size_t, 1>{})
                   : check_entries(std::integral_constant<std::size_t, 2>{});
}

std::size_t max_payload_bytes(ShareEncoding e, std::size_t cells) {
  const int bits = code_bits(e);
  if (bits == 0) return 0;
  if (!is_delta(e)) return cells * (bits / 8);
  // e entries with gaps g_i, sum g_i <= cells - e: a varint of g is at most 1 + g bytes,
  // so the varints take at most cells bytes, the codes e * bits/8 <= cells * bits/8.
  return 1 + cells + cells * (bits / 8);
}

ShareEncoder::ShareEncoder(const EncodingConfig& cfg, std::size_t cells, double prior_h)
    : cfg_(cfg), bits_(code_bits(cfg.kind)) {
  if (bits_) {
    prior_codes_ = codes_of(prior_h, cells, cfg.q_max, bits_);
    sent_codes_ = prior_codes_;
    codes_.resize(cells);
  }
}

void ShareEncoder::encode(std::span<const float> h, Share& s) {
  s.seq = seq_++;
  s.encoding = cfg_.kind;
  s.h.clear();
  s.payload.clear();
  switch (cfg_.kind) {
    case ShareEncoding::Float32: s.h.assign(h.begin(), h.end()); return;
    case ShareEncoding::Observations: return;
    default: break;
  }
  if (h.size() != codes_.size()) throw std::invalid_argument("ShareEncoder::encode: H of another grid");
  const double step = quantisation_step(cfg_.q_max, bits_);
  const std::int32_t top = max_code(bits_);
  for (std::size_t c = 0; c < h.size(); ++c)
    codes_[c] = static_cast<std::int16_t>(quantise_with(h[c], cfg_.q_max, step, top));
  if (!is_delta(cfg_.kind)) {
    s.payload = encode_dense(codes_, bits_);
    return;
  }
  const bool keyframe = s.seq % static_cast<std::uint32_t>(cfg_.keyframe_every) == 0;
  s.payload = encode_delta(codes_, keyframe ? prior_codes_ : sent_codes_, keyframe, bits_);
  sent_codes_ = codes_;
}

NeighbourCopy::NeighbourCopy(const EncodingConfig& cfg, std::size_t cells, double prior_h)
    : cfg_(cfg), bits_(code_bits(cfg.kind)) {
  if (bits_) {
    step_ = quantisation_step(cfg.q_max, bits_);
    prior_codes_ = codes_of(prior_h, cells, cfg.q_max, bits_);
    prior_value_ = dequantise(prior_codes_.empty() ? 0 : prior_codes_.front(), cfg.q_max, bits_);
    codes_.resize(cells);
    h_.resize(cells);
  }
}

std::span<const float> NeighbourCopy::update(const Share& s) {
  if (s.encoding != cfg_.kind) throw std::invalid_argument("NeighbourCopy::update: a share of another encoding");
  switch (cfg_.kind) {
    case ShareEncoding::Float32: return s.h;
    case ShareEncoding::Observations: return {};
    default: break;
  }
  // dequantise (code * step, as float) with the step computed once: the same value.
  const auto refresh = [&](std::size_t c) { h_[c] = static_cast<float>(codes_[c] * step_); };
  if (!is_delta(cfg_.kind)) {
    decode_dense(s.payload, bits_, codes_);
    for (std::size_t c = 0; c < codes_.size(); ++c) refresh(c);
    return h_;
  }
  // A delta applies only on top of the sender's previous share; after a gap the copy is
  // stale until a keyframe rebuilds it from the prior map: meanwhile nothing is fused, or
  // (stale_copy fuse) the copy as of its last complete share.
  if (delta_is_keyframe(s.payload)) {
    std::copy(prior_codes_.begin(), prior_codes_.end(), codes_.begin());
    std::fill(h_.begin(), h_.end(), prior_value_);  // the prior map is one code everywhere
    synced_ = true;
    complete_once_ = true;
  } else if (!synced_ || s.seq != last_seq_ + 1) {
    synced_ = false;
  }
  last_seq_ = s.seq;
  if (!synced_) {
    if (cfg_.stale_copy == StaleCopy::Fuse && complete_once_) return h_;
    return {};
  }
  apply_delta(s.payload, bits_, codes_, refresh);
  return h_;
}

}  // namespace swarm
