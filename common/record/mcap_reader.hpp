// A small MCAP reader for the files mcap::Writer writes and any other valid MCAP with
// uncompressed or zstd chunks (docs/RECORDING.md). Opening reads the footer and the
// summary section (summary CRC checked) for seeking; messages() reads only the chunks
// whose time range overlaps the request (chunk CRC checked) and returns messages in
// log-time order; validate() scans the whole data section record by record (every
// CRC, every length). A malformed file is a FormatError naming the byte offset and the
// record.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcap_writer.hpp"

namespace swarm::mcap {

/// A malformed or truncated file: what() reads "<path>: offset <n> (<record>): <problem>".
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& what, std::uint64_t offset) : std::runtime_error(what), offset_(offset) {}
  std::uint64_t offset() const { return offset_; }

 private:
  std::uint64_t offset_;
};

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0, publish_time = 0;
  std::string data;
};

struct ChunkInfo {
  std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time = 0, message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};

struct ReadOptions {
  std::set<std::string> topics;  ///< empty: all
  std::uint64_t start_time = 0;  ///< inclusive, ns
  std::uint64_t end_time = std::numeric_limits<std::uint64_t>::max();  ///< inclusive, ns
};

class Reader {
 public:
  /// Reads the file; checks both magics, the footer, the summary CRC and every summary
  /// record. A file without a summary section is read with a linear scan instead. A file
  /// without the trailing magic (a writer that died) is recovered: a linear scan keeps
  /// every whole record up to the first torn one (recovered() is then true; a CRC error
  /// inside a kept chunk is still a FormatError when the chunk is read).
  explicit Reader(const std::filesystem::path& path);

  /// True when the file had no footer and was read up to its last whole record.
  bool recovered() const { return recovered_; }
  /// The bytes read as data section (for a recovered file: up to the last whole record).
  std::uint64_t data_end() const { return data_end_; }

  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const std::vector<ChunkInfo>& chunks() const { return chunks_; }
  const std::optional<Statistics>& statistics() const { return statistics_; }
  /// The channel of `topic`, or null.
  const Channel* channel(const std::string& topic) const;
  /// The metadata record named `name` (read at its indexed offset), or nullopt.
  std::optional<std::map<std::string, std::string>> metadata(const std::string& name) const;

  /// Messages of the chosen topics and time range, in log-time order (ties in file order).
  std::vector<Message> messages(const ReadOptions& options = {}) const;

  /// Scans the data section from the header to data end: every record inside the file,
  /// every chunk decompresses to its size with its CRC, every message index points at a
  /// message of its channel, the data section CRC matches. Throws FormatError.
  void validate() const;

 private:
  [[noreturn]] void fail(std::uint64_t offset, const std::string& record, const std::string& problem) const;
  std::string decompress_chunk(std::uint64_t offset) const;
  void read_summary(std::uint64_t start, std::uint64_t end);
  void scan_without_summary();
  void recover_truncated();

  std::string path_;
  std::string file_;
  std::string profile_, library_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::vector<ChunkInfo> chunks_;
  std::optional<Statistics> statistics_;
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> metadata_index_;  // name -> (offset, length)
  std::uint64_t data_end_ = 0;  // offset of the data end record (or of the footer)
  bool recovered_ = false;
};

/// The opcode's spec name ("Chunk", "Footer", ...), "opcode 0x.." for others.
std::string opcode_name(std::uint8_t op);

}  // namespace swarm::mcap
