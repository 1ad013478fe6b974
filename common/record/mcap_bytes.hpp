// Little-endian encoding of MCAP record fields (spec "Serialization"): integers, strings
// and maps with a uint32 byte-length prefix, records as opcode + uint64 length + content.
// Internal to the writer and the reader.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "mcap_writer.hpp"

namespace swarm::mcap {

struct Bytes {
  std::string s;
  void u8(std::uint8_t v) { s.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void str(const std::string& v) {
    u32(static_cast<std::uint32_t>(v.size()));
    s += v;
  }
  void map(const std::map<std::string, std::string>& m) {
    Bytes body;
    for (const auto& [k, v] : m) {
      body.str(k);
      body.str(v);
    }
    u32(static_cast<std::uint32_t>(body.s.size()));
    s += body.s;
  }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
  }
};

inline std::string record(Opcode op, const std::string& content) {
  Bytes b;
  b.u8(static_cast<std::uint8_t>(op));
  b.u64(content.size());
  b.s += content;
  return b.s;
}

}  // namespace swarm::mcap
