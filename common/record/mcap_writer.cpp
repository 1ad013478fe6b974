#include "mcap_writer.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <array>
#include <stdexcept>

#include "mcap_bytes.hpp"

namespace swarm::mcap {

// zlib's CRC-32 (the same polynomial and convention as the spec's): the chunk CRC runs
// over every recorded byte (~200 MB for Scenario 1); measured 5.3 GB/s against 0.9 GB/s
// for a slice-by-8 table (docs/PERFORMANCE.md).
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t crc) {
  return static_cast<std::uint32_t>(::crc32_z(crc, static_cast<const Bytef*>(data), size));
}

Writer::Writer(const std::filesystem::path& path, const WriterOptions& options) : path_(path), options_(options) {
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot write " + path.string());
  put(std::string(kMagic));
  Bytes h;
  h.str(options_.profile);
  h.str(options_.library);
  put(record(Opcode::Header, h.s));
}

Writer::~Writer() {
  try {
    close();
  } catch (...) {
  }
  stop_thread();
}

void Writer::stop_thread() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void Writer::drain() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return (pending_.empty() && !busy_) || error_; });
  if (error_) std::rethrow_exception(error_);
}

void Writer::compress_loop() {
  for (;;) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return !pending_.empty() || stop_; });
    if (pending_.empty()) return;
    busy_ = true;
    PendingChunk c = std::move(pending_.front());
    pending_.pop_front();
    lock.unlock();
    changed_.notify_all();
    try {
      write_chunk(c);
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      pending_.clear();
      busy_ = false;
      changed_.notify_all();
      return;
    }
    lock.lock();
    busy_ = false;
    lock.unlock();
    changed_.notify_all();
  }
}

void Writer::put(const std::string& bytes) {
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) throw std::runtime_error("cannot write " + path_.string());
  data_crc_ = crc32(bytes.data(), bytes.size(), data_crc_);
  offset_ += bytes.size();
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  if (closed_) throw std::logic_error("mcap::Writer::add_schema after close");
  flush_chunk();  // schemas and channels live outside chunks
  drain();
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Bytes b;
  b.u16(id);
  b.str(name);
  b.str(encoding);
  b.u32(static_cast<std::uint32_t>(data.size()));
  b.s += data;
  schema_records_.push_back(record(Opcode::Schema, b.s));
  put(schema_records_.back());
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  if (closed_) throw std::logic_error("mcap::Writer::add_channel after close");
  if (schema_id > schema_records_.size())
    throw std::logic_error("mcap::Writer::add_channel: unknown schema id " + std::to_string(schema_id));
  flush_chunk();
  drain();
  const auto id = static_cast<std::uint16_t>(channel_records_.size());
  Bytes b;
  b.u16(id);
  b.u16(schema_id);
  b.str(topic);
  b.str(message_encoding);
  b.map(metadata);
  channel_records_.push_back(record(Opcode::Channel, b.s));
  channel_schema_[id] = schema_id;
  put(channel_records_.back());
  return id;
}

void Writer::add_metadata(const std::string& name, const std::map<std::string, std::string>& metadata) {
  if (closed_) throw std::logic_error("mcap::Writer::add_metadata after close");
  flush_chunk();  // metadata lives outside chunks
  drain();
  Bytes b;
  b.str(name);
  b.map(metadata);
  const auto rec = record(Opcode::Metadata, b.s);
  metadata_index_.push_back({offset_, rec.size(), name});
  put(rec);
}

void Writer::write_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                           std::uint64_t publish_time, std::string_view data) {
  if (closed_) throw std::logic_error("mcap::Writer::write_message after close");

  if (!channel_schema_.count(channel_id))
    throw std::logic_error("mcap::Writer::write_message: unknown channel id " + std::to_string(channel_id));
  if (chunk_.empty()) {
    chunk_start_ = log_time;
    chunk_end_ = log_time;
  }
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  chunk_messages_[channel_id].emplace_back(log_time, chunk_.size());
  // Written straight into the chunk: a message is most of the bytes, no copy more.
  Bytes b;
  b.u8(static_cast<std::uint8_t>(Opcode::Message));
  b.u64(2 + 4 + 8 + 8 + data.size());
  b.u16(channel_id);
  b.u32(sequence);
  b.u64(log_time);
  b.u64(publish_time);
  chunk_ += b.s;
  chunk_.append(data.data(), data.size());
  if (message_count_ == 0) first_time_ = last_time_ = log_time;
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_size) flush_chunk();
}

void Writer::flush_chunk() {
  if (chunk_.empty()) return;
  PendingChunk c;
  c.records.reserve(options_.chunk_size + (options_.chunk_size >> 2));
  c.records.swap(chunk_);
  c.start_time = chunk_start_;
  c.end_time = chunk_end_;
  c.messages.swap(chunk_messages_);
  std::unique_lock lock(mutex_);
  if (error_) std::rethrow_exception(error_);
  if (!thread_.joinable()) thread_ = std::thread([this] { compress_loop(); });
  changed_.wait(lock, [&] { return pending_.size() < 2 || error_; });
  if (error_) std::rethrow_exception(error_);
  pending_.push_back(std::move(c));
  lock.unlock();
  changed_.notify_all();
}

void Writer::write_chunk(const PendingChunk& pc) {
  const std::string& chunk = pc.records;
  // One compression context for the whole file (a new one per chunk allocated ~1 MB each time).
  if (!zstd_) zstd_.reset(ZSTD_createCCtx());
  if (!zstd_) throw std::runtime_error("zstd: cannot create a compression context");
  std::string compressed(ZSTD_compressBound(chunk.size()), '\0');
  const std::size_t n = ZSTD_compressCCtx(zstd_.get(), compressed.data(), compressed.size(), chunk.data(),
                                          chunk.size(), options_.zstd_level);
  if (ZSTD_isError(n)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(n));
  compressed.resize(n);
  Bytes b;
  b.u64(pc.start_time);
  b.u64(pc.end_time);
  b.u64(chunk.size());
  b.u32(crc32(chunk.data(), chunk.size()));
  b.str("zstd");
  b.u64(compressed.size());
  b.s += compressed;
  ChunkIndex ix{};
  ix.start_time = pc.start_time;
  ix.end_time = pc.end_time;
  ix.chunk_offset = offset_;
  const auto rec = record(Opcode::Chunk, b.s);
  ix.chunk_length = rec.size();
  ix.compressed_size = compressed.size();
  ix.uncompressed_size = chunk.size();
  put(rec);
  const std::uint64_t index_start = offset_;
  for (const auto& [channel, entries] : pc.messages) {
    Bytes m;
    m.u16(channel);
    m.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, off] : entries) {
      m.u64(t);
      m.u64(off);
    }
    ix.message_index_offsets[channel] = offset_;
    put(record(Opcode::MessageIndex, m.s));
  }
  ix.message_index_length = offset_ - index_start;
  chunk_index_.push_back(std::move(ix));
  // Each finished chunk and its indexes reach the file at once: a process killed later
  // loses only the open chunk (readers recover the complete ones, finish_crashed.py
  // closes the file). By size, never by time, so the bytes do not depend on timing.
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write " + path_.string());
}

void Writer::ZstdFree::operator()(ZSTD_CCtx* c) const { ZSTD_freeCCtx(c); }

void Writer::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  drain();
  stop_thread();
  {
    Bytes b;
    b.u32(data_crc_);
    put(record(Opcode::DataEnd, b.s));
  }
  // The summary section, one group per opcode, each group's place in a summary offset.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::tuple<Opcode, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](Opcode op, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const auto& r : records) summary += r;
    groups.emplace_back(op, start, summary_start + summary.size() - start);
  };
  group(Opcode::Schema, schema_records_);
  group(Opcode::Channel, channel_records_);
  {
    Bytes b;
    b.u64(message_count_);
    b.u16(static_cast<std::uint16_t>(schema_records_.size()));
    b.u32(static_cast<std::uint32_t>(channel_records_.size()));
    b.u32(0);  // attachments
    b.u32(static_cast<std::uint32_t>(metadata_index_.size()));
    b.u32(static_cast<std::uint32_t>(chunk_index_.size()));
    b.u64(first_time_);
    b.u64(last_time_);
    Bytes counts;
    for (const auto& [channel, count] : channel_counts_) {
      counts.u16(channel);
      counts.u64(count);
    }
    b.u32(static_cast<std::uint32_t>(counts.s.size()));
    b.s += counts.s;
    group(Opcode::Statistics, {record(Opcode::Statistics, b.s)});
  }
  {
    std::vector<std::string> recs;
    for (const auto& m : metadata_index_) {
      Bytes b;
      b.u64(m.offset);
      b.u64(m.length);
      b.str(m.name);
      recs.push_back(record(Opcode::MetadataIndex, b.s));
    }
    group(Opcode::MetadataIndex, recs);
  }
  {
    std::vector<std::string> recs;
    for (const auto& c : chunk_index_) {
      Bytes b;
      b.u64(c.start_time);
      b.u64(c.end_time);
      b.u64(c.chunk_offset);
      b.u64(c.chunk_length);
      Bytes offs;
      for (const auto& [channel, off] : c.message_index_offsets) {
        offs.u16(channel);
        offs.u64(off);
      }
      b.u32(static_cast<std::uint32_t>(offs.s.size()));
      b.s += offs.s;
      b.u64(c.message_index_length);
      b.str("zstd");
      b.u64(c.compressed_size);
      b.u64(c.uncompressed_size);
      recs.push_back(record(Opcode::ChunkIndex, b.s));
    }
    group(Opcode::ChunkIndex, recs);
  }
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& [op, start, length] : groups) {
    Bytes b;
    b.u8(static_cast<std::uint8_t>(op));
    b.u64(start);
    b.u64(length);
    summary += record(Opcode::SummaryOffset, b.s);
  }
  // Footer: the summary CRC covers the summary, the summary offsets and the footer up to
  // (not including) the CRC field itself.
  Bytes f;
  f.u64(summary_start);
  f.u64(summary_offset_start);
  std::string footer = record(Opcode::Footer, f.s + std::string(4, '\0'));
  footer.resize(footer.size() - 4);
  summary += footer;
  Bytes crc;
  crc.u32(crc32(summary.data(), summary.size()));
  summary += crc.s;
  summary += kMagic;
  put(summary);
  out_.flush();
  if (!out_) throw std::runtime_error("cannot write " + path_.string());
  out_.close();
}

}  // namespace swarm::mcap
