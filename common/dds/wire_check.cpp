#include "wire_check.hpp"

#include <algorithm>
#include <limits>

namespace swarm::dds {

namespace {

// Each type below is visited field by field in the order of idl/swarm.idl, by one of two
// visitors: Walker checks bytes, Sizer adds up the largest size within the bounds. CDR
// (XCDR1, as Fast CDR 1.0 writes it): a 4-byte encapsulation (0x00 0x00 big endian,
// 0x00 0x01 little endian, 2 option bytes), then every primitive aligned to its size
// counted from the end of the encapsulation; a sequence or string is a uint32 length
// (a string's counts its terminating NUL) followed by its elements.

class Walker {
 public:
  Walker(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {
    if (size < 4 || data[0] != 0 || data[1] > 1) {
      fail(RejectReason::BadEncoding);
      return;
    }
    little_ = data[1] == 1;
    pos_ = 4;
  }
  RejectReason result() const { return why_; }
  bool ok() const { return why_ == RejectReason::Ok; }

  void fixed(std::size_t size, std::size_t align) {
    this->align(align);
    skip(size);
  }
  void boolean() {
    if (!ok()) return;
    if (pos_ >= n_ || p_[pos_] > 1) return fail(RejectReason::BadEncoding);
    ++pos_;
  }
  /// A sequence of primitives (or of structs of primitives without padding) of `elem` bytes.
  void array(std::uint32_t bound, std::size_t elem, std::size_t align) {
    const std::uint32_t n = length(bound, elem);
    if (n) fixed(n * elem, align);
  }
  template <class F>
  void sequence(std::uint32_t bound, std::size_t min_elem, F&& elem) {
    const std::uint32_t n = length(bound, min_elem);
    for (std::uint32_t i = 0; i < n && ok(); ++i) elem(*this);
  }
  void string(std::uint32_t bound) {
    const std::uint32_t n = u32();
    if (!ok()) return;
    if (n > bound + 1) return fail(RejectReason::TooLarge);
    skip(n);
  }

 private:
  void fail(RejectReason r) {
    if (ok()) why_ = r;
  }
  void align(std::size_t a) {
    const std::size_t rel = (pos_ - 4) % a;
    if (rel) skip(a - rel);
  }
  void skip(std::size_t k) {
    if (!ok()) return;
    if (k > n_ - pos_) return fail(RejectReason::BadEncoding);
    pos_ += k;
  }
  std::uint32_t u32() {
    align(4);
    if (!ok()) return 0;
    if (n_ - pos_ < 4) {
      fail(RejectReason::BadEncoding);
      return 0;
    }
    const std::uint8_t* b = p_ + pos_;
    pos_ += 4;
    return little_ ? (std::uint32_t{b[0]} | std::uint32_t{b[1]} << 8 | std::uint32_t{b[2]} << 16 | std::uint32_t{b[3]} << 24)
                   : (std::uint32_t{b[3]} | std::uint32_t{b[2]} << 8 | std::uint32_t{b[1]} << 16 | std::uint32_t{b[0]} << 24);
  }
  /// A sequence's length: within `bound`, and `min_elem` bytes each must fit in what is left.
  std::uint32_t length(std::uint32_t bound, std::size_t min_elem) {
    const std::uint32_t n = u32();
    if (!ok()) return 0;
    if (n > bound) {
      fail(RejectReason::TooLarge);
      return 0;
    }
    if (min_elem && n > (n_ - pos_) / min_elem) {
      fail(RejectReason::BadEncoding);
      return 0;
    }
    return n;
  }

  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t pos_ = 0;
  bool little_ = true;
  RejectReason why_ = RejectReason::Ok;
};

/// Every field at its worst alignment, every sequence and text at its bound.
class Sizer {
 public:
  std::size_t size() const { return size_; }
  void fixed(std::size_t size, std::size_t align) { size_ += align - 1 + size; }
  void boolean() { size_ += 1; }
  void array(std::uint32_t bound, std::size_t elem, std::size_t align) { size_ += 7 + std::size_t{bound} * elem + align - 1; }
  template <class F>
  void sequence(std::uint32_t bound, std::size_t, F&& elem) {
    Sizer one;
    elem(one);
    size_ += 7 + std::size_t{bound} * (one.size_ + 7);
  }
  void string(std::uint32_t bound) { size_ += 7 + std::size_t{bound} + 1; }

 private:
  std::size_t size_ = 0;
};

// ---- the types of idl/swarm.idl ----

template <class V> void pose(V& v) { v.fixed(12, 4); }  // long m, n, heading
template <class V> void observation(V& v) {
  v.fixed(4, 4);  // cell_index
  v.boolean();    // detected
}
constexpr std::size_t kMinObservation = 5;

template <class V> void sensor_reading(V& v, const MessageBounds& b) {
  v.fixed(8, 4);   // step, agent
  v.fixed(12, 1);  // recipient
  pose(v);
  v.sequence(b.observations, kMinObservation, [](auto& w) { observation(w); });
}

template <class V> void share(V& v, const MessageBounds& b) {
  v.fixed(8, 4);  // step, src
  pose(v);
  v.fixed(4, 4);             // seq
  v.fixed(1, 1);             // encoding
  v.array(b.cells, 4, 4);    // h
  v.array(b.payload, 1, 1);  // payload
  v.array(b.team, 4, 4);     // links
  v.sequence(b.observations, kMinObservation, [](auto& w) { observation(w); });
}
constexpr std::size_t kMinShare = 8 + 12 + 4 + 1 + 3 + 4 * 4;

template <class V> void delivery(V& v, const MessageBounds& b) {
  v.fixed(4, 4);          // dst
  v.fixed(12, 1);         // recipient
  v.array(b.team, 4, 4);  // shares: indices into the relay
}
constexpr std::size_t kMinDelivery = 4 + 12 + 4;

template <class V> void relay(V& v, const MessageBounds& b) {
  v.fixed(4, 4);  // step
  v.sequence(b.relay, kMinShare, [&b](auto& w) { share(w, b); });
  v.sequence(b.team, kMinDelivery, [&b](auto& w) { delivery(w, b); });
}

template <class V> void agent_stats(V& v) {
  v.fixed(8, 4);  // revisit_needed, revisit_now
  v.fixed(1, 1);  // plan_status
  v.fixed(8, 8);  // plan_value
  v.fixed(8, 4);  // neighbours, rejected
}

template <class V> void command(V& v, const MessageBounds& b) {
  v.fixed(8, 4);              // step, agent
  v.fixed(1, 1);              // turn
  v.array(b.horizon, 12, 4);  // planned
  agent_stats(v);
  v.array(b.cells, 4, 4);  // q
  v.array(b.cells, 4, 4);  // pheromone (recording only; empty otherwise)
  v.array(b.cells, 1, 1);  // revisit
}

template <class V> void map_sample(V& v, const MessageBounds& b) {
  v.fixed(8, 4);  // step, agent
  v.array(b.cells, 4, 4);
}

template <class V> void mission(V& v, const MessageBounds&) {
  v.string(kMaxMissionTextBytes);  // config_yaml
  v.fixed(4, 4);                   // team_size
  v.string(kMaxWorldIdBytes);
  v.string(kMissionHashBytes);
}

template <class V> void status(V& v, const MessageBounds&) {
  v.fixed(4, 4);  // agent
  v.string(kMaxStateBytes);
  v.fixed(4, 4);  // step
  v.string(kMissionHashBytes);
  v.string(kMaxWorldIdBytes);
  v.string(kMaxDetailBytes);
}

template <class V> void uav_state(V& v) {
  v.fixed(4, 4);  // agent
  pose(v);
  v.fixed(8, 8);  // x
  v.fixed(8, 8);  // y
  v.boolean();    // active
}
template <class V> void target_state(V& v) {
  v.fixed(12, 4);  // target, m, n
  v.boolean();     // detected
  v.boolean();     // confirmed
}
template <class V> void step_metrics(V& v) {
  v.fixed(9 * 8, 8);  // t .. min_distance (with deviation_literal, lambda2_maintained)
  v.fixed(4 * 4, 4);  // links .. targets_confirmed
  v.fixed(2 * 8, 8);  // messages_sent, messages_dropped
}

template <class V> void ground_truth(V& v, const MessageBounds& b) {
  v.fixed(4, 4);  // step
  v.sequence(b.team, 4 + 12 + 8 + 8 + 1, [](auto& w) { uav_state(w); });
  v.sequence(b.targets, 12 + 2, [](auto& w) { target_state(w); });
  v.array(b.team * (b.team - (b.team > 0 ? 1 : 0)) / 2, 8, 4);  // links: edges of the graph
  v.fixed(8, 8);  // lambda2
  step_metrics(v);
  v.array(b.team * (b.team - (b.team > 0 ? 1 : 0)) / 2, 8, 4);  // maintained_links: a subset of links
}

template <class V> void uav_maps(V& v, const MessageBounds& b) {
  v.fixed(8, 4);              // step, agent
  v.array(b.horizon, 12, 4);  // planned
  for (int layer = 0; layer < 4; ++layer) v.array(b.cells, 4, 4);  // probability, uncertainty, pheromone, revisit
}

template <class F>
RejectReason check(const std::uint8_t* data, std::size_t size, F&& visit) {
  Walker w(data, size);
  if (w.ok()) visit(w);
  return w.result();
}

template <class F>
std::size_t max_size(F&& visit) {
  Sizer s;
  visit(s);
  // The encapsulation, and the padding a writer may add at the end.
  return std::min<std::size_t>(s.size() + 4 + 8, std::numeric_limits<std::uint32_t>::max());
}

}  // namespace

#define SWARM_WIRE_TYPE(T, visit)                                                                        \
  template <>                                                                                            \
  RejectReason check_cdr<idl::T>(const std::uint8_t* data, std::size_t size, const MessageBounds& b) {   \
    return check(data, size, [&b](auto& v) { visit(v, b); });                                            \
  }                                                                                                      \
  template <>                                                                                            \
  std::size_t max_cdr_size<idl::T>(const MessageBounds& b) {                                             \
    return max_size([&b](auto& v) { visit(v, b); });                                                     \
  }
SWARM_WIRE_TYPE(SensorReading, sensor_reading)
SWARM_WIRE_TYPE(Share, share)
SWARM_WIRE_TYPE(Relay, relay)
SWARM_WIRE_TYPE(Command, command)
SWARM_WIRE_TYPE(MapSample, map_sample)
SWARM_WIRE_TYPE(MissionAnnouncement, mission)
SWARM_WIRE_TYPE(Status, status)
SWARM_WIRE_TYPE(GroundTruth, ground_truth)
SWARM_WIRE_TYPE(UavMaps, uav_maps)
#undef SWARM_WIRE_TYPE

}  // namespace swarm::dds
