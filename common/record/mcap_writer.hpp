// A small MCAP writer (https://mcap.dev/spec, version 0; docs/RECORDING.md): magic,
// header, schemas and channels in the data section, messages in zstd chunks with the
// CRC-32 of their uncompressed records, a message index per channel after each chunk,
// data end with the data section CRC, then the summary section (schemas, channels,
// statistics, metadata indexes, chunk indexes), the summary offsets and the footer with
// the summary CRC. Attachments are not written. No transport. A finished chunk is
// compressed (CRC, zstd) and written by a thread of the writer's own, in order, while the
// caller fills the next one; it reaches the file with its message indexes at once (crash
// safety, RECORDING.md). The bytes depend only on the calls, never on that thread's timing.
#pragma once

#include <cstdint>
#include <fstream>
#include <filesystem>
#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <string>
#include <string_view>
#include <vector>

struct ZSTD_CCtx_s;

namespace swarm::mcap {

/// MCAP record opcodes (spec "Records").
enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

/// The 8 bytes at both ends of a file: 0x89 "MCAP" '0' CR LF.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

/// CRC-32 (ISO-HDLC, the zlib one) the spec uses; `crc` continues a previous value.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc = 0);

struct WriterOptions {
  std::string profile;  ///< "" : no well-known profile
  std::string library;  ///< "swarmsearch <version>"
  /// A chunk is closed once its uncompressed records reach this size.
  std::size_t chunk_size = 1 << 20;
  int zstd_level = 1;  ///< measured: level 3 cost 1.4x the CPU of level 1 for 5% smaller files (docs/PERFORMANCE.md)
};

/// Writes one MCAP file. open() ... close(); misuse (a message on an unknown channel,
/// time going backwards is allowed by the spec and accepted) throws std::logic_error; an
/// I/O failure throws std::runtime_error naming the path.
class Writer {
 public:
  Writer(const std::filesystem::path& path, const WriterOptions& options);
  ~Writer();  ///< closes (errors swallowed: call close() to see them)
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Schema ids start at 1 (0 means "no schema" in a channel).
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});
  void add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata);
  void write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                     std::uint64_t publish_time, std::string_view data);
  /// Flushes the open chunk, writes data end, summary, summary offsets, footer and magic.
  /// Idempotent.
  void close();

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, chunk_offset, chunk_length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length;
    std::uint64_t compressed_size, uncompressed_size;
  };
  /// A closed chunk waiting for the compression thread.
  struct PendingChunk {
    std::string records;
    std::uint64_t start_time = 0, end_time = 0;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> messages;
  };
  void put(const std::string& bytes);  ///< to the file, counted in the data CRC while open
  void flush_chunk();                  ///< hands the open chunk to the compression thread
  void write_chunk(const PendingChunk& c);  ///< CRC, zstd, chunk record, message indexes
  void compress_loop();                ///< the compression thread
  void drain();                        ///< waits until every handed chunk is written; rethrows its error
  void stop_thread();

  struct ZstdFree {
    void operator()(ZSTD_CCtx_s* c) const;
  };
  std::filesystem::path path_;
  WriterOptions options_;
  std::unique_ptr<ZSTD_CCtx_s, ZstdFree> zstd_;
  // The compression thread: chunks in order, at most two waiting.
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<PendingChunk> pending_;
  bool busy_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread thread_;
  std::ofstream out_;
  bool closed_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<std::string> schema_records_, channel_records_;  // encoded, for the summary
  std::map<std::uint16_t, std::uint16_t> channel_schema_;
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };
  std::vector<MetadataIndex> metadata_index_;
  std::vector<ChunkIndex> chunk_index_;
  // The open chunk.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_messages_;
  // Statistics.
  std::uint64_t message_count_ = 0;
  std::uint64_t first_time_ = 0, last_time_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
};

}  // namespace swarm::mcap
