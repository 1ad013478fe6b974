// Share encodings (docs/CONFIG.md "Share encodings"): how the map H of (12) travels in a
// Share, free of transport. The sender's ShareEncoder fills a Share from H; a receiver
// keeps one NeighbourCopy per neighbour, its reconstruction of that neighbour's H.
//
//   float32       H as float, in Share::h (the paper's share; the default).
//   int8, int16   H quantised (quantise below) to one code per cell, little endian, in
//                 Share::payload: cells resp. 2 * cells bytes.
//   delta8/16     the same codes, sparse: only the cells whose code changed since the
//                 sender's previous share (a delta), or, every keyframe_every-th share, since
//                 the prior map (a keyframe). Payload: 1 flag byte (0 delta, 1 keyframe),
//                 then per changed cell in index order the gap to the previous one (LEB128
//                 varint; index - previous index - 1, the first counted from -1) and the code.
//   observations  no map: the step's observations only (maps.fusion: evidence).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "swarm/config.hpp"
#include "swarm/messages.hpp"

namespace swarm {

/// Bits of a code of the int and delta kinds (8 or 16); 0 for float32 and observations.
int code_bits(ShareEncoding e);
/// True for delta8 and delta16.
bool is_delta(ShareEncoding e);

/// The quantiser's step: q_max / (2^(bits-1) - 1), so codes are symmetric in
/// [-(2^(bits-1) - 1), 2^(bits-1) - 1] and 0 is exact. A value within [-q_max, q_max]
/// comes back within half a step; beyond, it comes back as +-q_max (clipped).
double quantisation_step(double q_max, int bits);
/// The code of one value: round(clamp(h, -q_max, q_max) / step), ties away from zero.
std::int32_t quantise(double h, double q_max, int bits);
/// The value of a code: code * step, as float.
float dequantise(std::int32_t code, double q_max, int bits);

/// int8 / int16 payload: every cell's code, little endian.
std::vector<std::uint8_t> encode_dense(std::span<const std::int16_t> codes, int bits);
/// The codes of a dense payload (the caller checked its size: check_payload).
void decode_dense(std::span<const std::uint8_t> payload, int bits, std::span<std::int16_t> codes);

/// delta payload: the cells where `codes` differs from `base`, flagged as a keyframe
/// (base = the prior map's codes) or a delta (base = the sender's previous share).
std::vector<std::uint8_t> encode_delta(std::span<const std::int16_t> codes, std::span<const std::int16_t> base,
                                       bool keyframe, int bits);
/// True when a delta payload is a keyframe (the caller checked it: check_payload).
bool delta_is_keyframe(std::span<const std::uint8_t> payload);
/// Writes the codes of a checked delta payload over `codes`; calls changed(index) for each.
template <class F>
void apply_delta(std::span<const std::uint8_t> payload, int bits, std::span<std::int16_t> codes, F&& changed);

/// True when a payload is well formed for its kind and a grid of `cells`: dense sizes
/// exact, delta flag 0 or 1, every varint complete (at most 3 bytes) and inside the grid,
/// every code complete, every code within +-(2^(bits-1) - 1). An empty payload is valid
/// only for float32 and observations.
bool check_payload(ShareEncoding e, std::span<const std::uint8_t> payload, std::size_t cells);
/// The largest payload a correct sender of this kind writes for `cells` (MessageBounds).
std::size_t max_payload_bytes(ShareEncoding e, std::size_t cells);

/// The sender side: H -> Share fields (seq, encoding, h or payload).
class ShareEncoder {
 public:
  /// `prior_h` is H of the prior map (the keyframes' base).
  ShareEncoder(const EncodingConfig& cfg, std::size_t cells, double prior_h);
  /// Fills s.seq, s.encoding and s.h / s.payload from this step's H and counts the share.
  void encode(std::span<const float> h, Share& s);
  std::uint32_t next_seq() const { return seq_; }

 private:
  EncodingConfig cfg_;
  int bits_;
  std::uint32_t seq_ = 0;
  std::vector<std::int16_t> prior_codes_, sent_codes_, codes_;
};

/// The receiver side, per neighbour: what it last reconstructed of that neighbour's H.
class NeighbourCopy {
 public:
  NeighbourCopy(const EncodingConfig& cfg, std::size_t cells, double prior_h);
  /// Takes a share that passed check_message and returns the neighbour's H to fuse, or
  /// an empty span when there is none: observations only, or a delta chain broken by a
  /// missed share (stale until the next keyframe; docs/CONFIG.md) with stale_copy
  /// exclude, or one never complete yet. With stale_copy fuse a stale copy is returned as
  /// of its last complete share (later deltas are not applied to it). float32 returns s.h.
  std::span<const float> update(const Share& s);
  /// A delta chain in step: the last share completed a reconstruction.
  bool synced() const { return synced_; }

 private:
  EncodingConfig cfg_;
  int bits_;
  double step_ = 0;       // quantisation_step(q_max, bits): dequantise without a division per cell
  float prior_value_ = 0; // dequantise of the prior map's code: a keyframe's base
  bool synced_ = false;
  bool complete_once_ = false;  // a keyframe was applied: h_ is some share's H
  std::uint32_t last_seq_ = 0;
  std::vector<std::int16_t> prior_codes_, codes_;
  std::vector<float> h_;
};

// ---- template implementation ----

namespace encoding_detail {
/// LEB128: 7 bits per byte, low first, high bit = more. False past the end or > 3 bytes.
inline bool read_varint(std::span<const std::uint8_t> p, std::size_t& pos, std::uint32_t& out) {
  if (pos < p.size() && p[pos] < 0x80) {  // a gap under 128, nearly every one: no loop
    out = p[pos++];
    return true;
  }
  out = 0;
  for (int i = 0; i < 3; ++i) {
    if (pos >= p.size()) return false;
    const std::uint8_t b = p[pos++];
    out |= std::uint32_t{b & 0x7fu} << (7 * i);
    if (!(b & 0x80u)) return true;
  }
  return false;
}
inline std::int16_t read_code(std::span<const std::uint8_t> p, std::size_t& pos, int bits) {
  if (bits == 8) return static_cast<std::int8_t>(p[pos++]);
  const auto v = static_cast<std::uint16_t>(p[pos] | (p[pos + 1] << 8));
  pos += 2;
  return static_cast<std::int16_t>(v);
}
}  // namespace encoding_detail

template <class F>
void apply_delta(std::span<const std::uint8_t> payload, int bits, std::span<std::int16_t> codes, F&& changed) {
  std::size_t pos = 1;
  std::int64_t index = -1;
  while (pos < payload.size()) {
    std::uint32_t gap = 0;
    encoding_detail::read_varint(payload, pos, gap);
    index += std::int64_t{gap} + 1;
    codes[static_cast<std::size_t>(index)] = encoding_detail::read_code(payload, pos, bits);
    changed(static_cast<std::size_t>(index));
  }
}

}  // namespace swarm
