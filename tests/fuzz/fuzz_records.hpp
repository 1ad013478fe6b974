// The input format of the CDR fuzz targets: a sequence of records, each one DDS sample as
// it arrives off the wire, and helpers to write the seed corpus from real samples.
//
//   record = kind:u8  from:u8  length:u16 (little endian)  payload[length]
//
// `kind` picks the IDL type (or a protocol action with no payload), `from` the sending
// process (one of a few fake participants), the payload is the serialized sample with
// its 4-byte encapsulation header, exactly what a DataReader hands the PubSubType.
#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include "dds/type_support.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace swarm::fuzz {

struct Record {
  std::uint8_t kind = 0;
  std::uint8_t from = 0;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

/// The records of one input; a truncated last record is cut to what is there.
inline std::vector<Record> split_records(const std::uint8_t* data, std::size_t size, std::size_t max_records = 64) {
  std::vector<Record> out;
  std::size_t i = 0;
  while (i + 2 <= size && out.size() < max_records) {
    Record r;
    r.kind = data[i];
    r.from = data[i + 1];
    i += 2;
    std::size_t len = 0;
    if (i + 2 <= size) len = data[i] | (std::size_t{data[i + 1]} << 8);
    i = std::min(size, i + 2);
    len = std::min(len, size - i);
    r.data = data + i;
    r.size = len;
    i += len;
    out.push_back(r);
  }
  return out;
}

/// Deserializes one sample the way a DataReader of ours does (the type support every
/// topic registers, BoundedType<T, PST> under the default MessageBounds, on a SerializedPayload_t). Returns nothing when it
/// refuses the bytes.
template <class T, class PST>
std::optional<T> deserialize(const Record& r) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(r.size));
  if (r.size) std::copy(r.data, r.data + r.size, payload.data);
  payload.length = static_cast<std::uint32_t>(r.size);
  T sample;
  swarm::dds::BoundedType<T, PST> type{swarm::MessageBounds{}};
  if (!type.deserialize(&payload, &sample)) return std::nullopt;
  return sample;
}

// ---- seed corpus writing (SWARM_FUZZ_WRITE_SEEDS=DIR, see LLVMFuzzerInitialize) ----

template <class T, class PST>
void append_sample(std::vector<std::uint8_t>& out, std::uint8_t kind, std::uint8_t from, T sample) {
  PST type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw std::runtime_error("seed sample does not serialize");
  out.push_back(kind);
  out.push_back(from);
  out.push_back(static_cast<std::uint8_t>(payload.length & 0xff));
  out.push_back(static_cast<std::uint8_t>(payload.length >> 8));
  out.insert(out.end(), payload.data, payload.data + payload.length);
}

inline void append_action(std::vector<std::uint8_t>& out, std::uint8_t kind) {
  out.insert(out.end(), {kind, 0, 0, 0});
}

inline void write_seed(const std::string& dir, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  std::ofstream f(dir + "/" + name, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw std::runtime_error("cannot write " + dir + "/" + name);
}

}  // namespace swarm::fuzz
