#include "mcap_reader.hpp"

#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>

namespace swarm::mcap {

std::string opcode_name(std::uint8_t op) {
  static const char* names[] = {"Header",  "Footer",         "Schema",          "Channel",    "Message",
                                "Chunk",   "MessageIndex",   "ChunkIndex",      "Attachment", "AttachmentIndex",
                                "Statistics", "Metadata",    "MetadataIndex",   "SummaryOffset", "DataEnd"};
  if (op >= 0x01 && op <= 0x0F) return names[op - 1];
  char buf[16];
  std::snprintf(buf, sizeof buf, "opcode 0x%02x", op);
  return buf;
}

namespace {

/// Reads fields of one record's content; a read past its end is a FormatError at the
/// record's offset.
class Cursor {
 public:
  Cursor(const std::string& path, std::string_view bytes, std::uint64_t base, std::string record)
      : path_(path), b_(bytes), base_(base), record_(std::move(record)) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(take(1)[0]); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() { return std::string(take(u32())); }
  std::string_view bytes(std::uint64_t n) { return take(n); }
  std::map<std::string, std::string> map() {
    const auto len = u32();
    Cursor in(path_, take(len), base_ + at_ - len, record_);
    std::map<std::string, std::string> m;
    while (!in.done()) {
      auto k = in.str();
      m[k] = in.str();
    }
    return m;
  }
  std::string_view rest() { return take(b_.size() - at_); }
  bool done() const { return at_ == b_.size(); }
  std::uint64_t position() const { return base_ + at_; }
  [[noreturn]] void fail(const std::string& problem) const {
    throw FormatError(path_ + ": offset " + std::to_string(base_) + " (" + record_ + "): " + problem, base_);
  }

 private:
  std::string_view take(std::uint64_t n) {
    if (n > b_.size() - at_)
      fail("field at offset " + std::to_string(base_ + at_) + " runs past the end of the record (" +
           std::to_string(n) + " bytes wanted, " + std::to_string(b_.size() - at_) + " left)");
    auto v = b_.substr(at_, n);
    at_ += n;
    return v;
  }
  std::uint64_t le(int n) {
    const auto v = take(n);
    std::uint64_t x = 0;
    for (int i = n - 1; i >= 0; --i) x = (x << 8) | static_cast<std::uint8_t>(v[i]);
    return x;
  }
  const std::string& path_;
  std::string_view b_;
  std::uint64_t base_;
  std::string record_;
  std::uint64_t at_ = 0;
};

struct RawRecord {
  std::uint8_t op;
  std::uint64_t offset;  ///< of the opcode
  std::string_view content;
};

}  // namespace

void Reader::fail(std::uint64_t offset, const std::string& record, const std::string& problem) const {
  throw FormatError(path_ + ": offset " + std::to_string(offset) + " (" + record + "): " + problem, offset);
}

namespace {

/// The record at `at` of `bytes` (file offsets from `base`); fails if it does not fit.
template <class Fail>
RawRecord record_at(std::string_view bytes, std::uint64_t at, std::uint64_t base, Fail&& fail) {
  if (bytes.size() - at < 9) fail(base + at, "record", "truncated record header");
  const auto op = static_cast<std::uint8_t>(bytes[at]);
  std::uint64_t len = 0;
  for (int i = 8; i >= 1; --i) len = (len << 8) | static_cast<std::uint8_t>(bytes[at + i]);
  if (len > bytes.size() - at - 9)
    fail(base + at, opcode_name(op),
         "length " + std::to_string(len) + " runs past the end (" + std::to_string(bytes.size() - at - 9) +
             " bytes left)");
  return {op, base + at, bytes.substr(at + 9, len)};
}

}  // namespace

Reader::Reader(const std::filesystem::path& path) : path_(path.string()) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path_);
  file_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  const auto failf = [this](std::uint64_t o, const std::string& r, const std::string& p) { fail(o, r, p); };
  if (file_.size() < kMagic.size() + 9 || file_.compare(0, kMagic.size(), kMagic) != 0)
    fail(0, "magic", "not an MCAP file (leading magic missing or file too short)");
  {
    const auto h = record_at(file_, kMagic.size(), 0, failf);
    if (h.op != static_cast<std::uint8_t>(Opcode::Header)) fail(h.offset, opcode_name(h.op), "first record is not a Header");
    Cursor c(path_, h.content, h.offset, "Header");
    profile_ = c.str();
    library_ = c.str();
  }
  if (file_.size() < kMagic.size() * 2 + 9 + 20 ||
      file_.compare(file_.size() - kMagic.size(), kMagic.size(), kMagic) != 0) {
    recover_truncated();
    return;
  }
  const std::uint64_t footer_at = file_.size() - kMagic.size() - 9 - 20;
  const auto f = record_at(file_, footer_at, 0, failf);
  if (f.op != static_cast<std::uint8_t>(Opcode::Footer) || f.content.size() != 20)
    fail(footer_at, "Footer", "no footer before the trailing magic");
  Cursor fc(path_, f.content, footer_at, "Footer");
  const auto summary_start = fc.u64();
  const auto summary_offset_start = fc.u64();
  const auto summary_crc = fc.u32();
  if (summary_start == 0) {
    data_end_ = footer_at;
    scan_without_summary();
    return;
  }
  if (summary_start > footer_at || (summary_offset_start != 0 && summary_offset_start > footer_at) ||
      (summary_offset_start != 0 && summary_offset_start < summary_start))
    fail(footer_at, "Footer", "summary offsets outside the file");
  if (summary_crc != 0) {
    const auto crc = crc32(file_.data() + summary_start, footer_at + 9 + 16 - summary_start);
    if (crc != summary_crc) fail(summary_start, "summary section", "summary CRC mismatch");
  }
  read_summary(summary_start, summary_offset_start != 0 ? summary_offset_start : footer_at);
  // The data end record is the last record before the summary.
  data_end_ = summary_start;
}

void Reader::read_summary(std::uint64_t start, std::uint64_t end) {
  const auto failf = [this](std::uint64_t o, const std::string& r, const std::string& p) { fail(o, r, p); };
  const std::string_view section(file_.data() + start, end - start);
  for (std::uint64_t at = 0; at < section.size();) {
    const auto r = record_at(section, at, start, failf);
    at += 9 + r.content.size();
    Cursor c(path_, r.content, r.offset, opcode_name(r.op));
    switch (static_cast<Opcode>(r.op)) {
      case Opcode::Schema: {
        Schema s;
        s.id = c.u16();
        s.name = c.str();
        s.encoding = c.str();
        s.data = std::string(c.bytes(c.u32()));
        schemas_[s.id] = s;
        break;
      }
      case Opcode::Channel: {
        Channel ch;
        ch.id = c.u16();
        ch.schema_id = c.u16();
        ch.topic = c.str();
        ch.message_encoding = c.str();
        ch.metadata = c.map();
        channels_[ch.id] = ch;
        break;
      }
      case Opcode::Statistics: {
        Statistics s;
        s.message_count = c.u64();
        s.schema_count = c.u16();
        s.channel_count = c.u32();
        s.attachment_count = c.u32();
        s.metadata_count = c.u32();
        s.chunk_count = c.u32();
        s.message_start_time = c.u64();
        s.message_end_time = c.u64();
        const auto len = c.u32();
        Cursor m(path_, c.bytes(len), r.offset, "Statistics");
        while (!m.done()) {
          const auto ch = m.u16();
          s.channel_message_counts[ch] = m.u64();
        }
        statistics_ = s;
        break;
      }
      case Opcode::ChunkIndex: {
        ChunkInfo ci;
        ci.start_time = c.u64();
        ci.end_time = c.u64();
        ci.offset = c.u64();
        ci.length = c.u64();
        const auto len = c.u32();
        Cursor m(path_, c.bytes(len), r.offset, "ChunkIndex");
        while (!m.done()) {
          const auto ch = m.u16();
          ci.message_index_offsets[ch] = m.u64();
        }
        ci.message_index_length = c.u64();
        ci.compression = c.str();
        ci.compressed_size = c.u64();
        ci.uncompressed_size = c.u64();
        if (ci.offset >= start || ci.length > start - ci.offset)
          fail(r.offset, "ChunkIndex", "chunk at " + std::to_string(ci.offset) + " lies outside the data section");
        chunks_.push_back(ci);
        break;
      }
      case Opcode::MetadataIndex: {
        const auto off = c.u64();
        const auto len = c.u64();
        metadata_index_[c.str()] = {off, len};
        break;
      }
      default: break;  // attachment indexes, summary offsets: not needed
    }
  }
  std::sort(chunks_.begin(), chunks_.end(), [](const ChunkInfo& a, const ChunkInfo& b) {
    return a.start_time != b.start_time ? a.start_time < b.start_time : a.offset < b.offset;
  });
}

void Reader::scan_without_summary() {
  // No summary: collect schemas, channels and chunks from the data section.
  const auto failf = [this](std::uint64_t o, const std::string& r, const std::string& p) { fail(o, r, p); };
  const std::string_view data(file_.data(), data_end_);
  for (std::uint64_t at = kMagic.size(); at < data.size();) {
    const auto r = record_at(data, at, 0, failf);
    at += 9 + r.content.size();
    Cursor c(path_, r.content, r.offset, opcode_name(r.op));
    if (r.op == static_cast<std::uint8_t>(Opcode::Schema)) {
      Schema s;
      s.id = c.u16();
      s.name = c.str();
      s.encoding = c.str();
      s.data = std::string(c.bytes(c.u32()));
      schemas_[s.id] = s;
    } else if (r.op == static_cast<std::uint8_t>(Opcode::Channel)) {
      Channel ch;
      ch.id = c.u16();
      ch.schema_id = c.u16();
      ch.topic = c.str();
      ch.message_encoding = c.str();
      ch.metadata = c.map();
      channels_[ch.id] = ch;
    } else if (r.op == static_cast<std::uint8_t>(Opcode::Chunk)) {
      ChunkInfo ci;
      ci.start_time = c.u64();
      ci.end_time = c.u64();
      ci.offset = r.offset;
      ci.length = 9 + r.content.size();
      chunks_.push_back(ci);
    } else if (r.op == static_cast<std::uint8_t>(Opcode::Metadata)) {
      metadata_index_[c.str()] = {r.offset, 9 + r.content.size()};
    } else if (r.op == static_cast<std::uint8_t>(Opcode::DataEnd)) {
      break;
    }
  }
}

void Reader::recover_truncated() {
  // A writer that died (docs/RECORDING.md "Crash safety"): everything up to the last
  // record that is whole is kept, as `mcap recover` does; a torn last record is dropped.
  // Chunk CRCs are still checked when a chunk is read.
  recovered_ = true;
  std::uint64_t at = kMagic.size();
  std::uint64_t last_complete = at;
  while (file_.size() - at >= 9) {
    std::uint64_t len = 0;
    for (int i = 8; i >= 1; --i) len = (len << 8) | static_cast<std::uint8_t>(file_[at + i]);
    if (len > file_.size() - at - 9) break;  // the torn record
    const auto op = static_cast<std::uint8_t>(file_[at]);
    at += 9 + len;
    if (op == static_cast<std::uint8_t>(Opcode::DataEnd)) break;  // died while writing the summary
    last_complete = at;
  }
  data_end_ = last_complete;
  scan_without_summary();
}

const Channel* Reader::channel(const std::string& topic) const {
  for (const auto& [id, ch] : channels_)
    if (ch.topic == topic) return &ch;
  return nullptr;
}

std::optional<std::map<std::string, std::string>> Reader::metadata(const std::string& name) const {
  const auto it = metadata_index_.find(name);
  if (it == metadata_index_.end()) return std::nullopt;
  const auto failf = [this](std::uint64_t o, const std::string& r, const std::string& p) { fail(o, r, p); };
  const auto [off, len] = it->second;
  if (off >= file_.size() || len > file_.size() - off) fail(off, "Metadata", "metadata index points outside the file");
  const auto r = record_at(std::string_view(file_.data(), off + len), off, 0, failf);
  if (r.op != static_cast<std::uint8_t>(Opcode::Metadata)) fail(off, opcode_name(r.op), "expected a Metadata record");
  Cursor c(path_, r.content, off, "Metadata");
  if (c.str() != name) fail(off, "Metadata", "name differs from its index");
  return c.map();
}

std::string Reader::decompress_chunk(std::uint64_t offset) const {
  const auto failf = [this](std::uint64_t o, const std::string& r, const std::string& p) { fail(o, r, p); };
  const auto r = record_at(file_, offset, 0, failf);
  if (r.op != static_cast<std::uint8_t>(Opcode::Chunk)) fail(offset, opcode_name(r.op), "expected a Chunk record");
  Cursor c(path_, r.content, offset, "Chunk");
  c.u64();
  c.u64();
  const auto size = c.u64();
  const auto crc = c.u32();
  const auto compression = c.str();
  const auto records = c.bytes(c.u64());
  std::string out;
  if (compression.empty()) {
    out = std::string(records);
  } else if (compression == "zstd") {
    if (size > (std::uint64_t{1} << 34)) fail(offset, "Chunk", "uncompressed size " + std::to_string(size) + " is absurd");
    out.resize(size);
    const auto n = ZSTD_decompress(out.data(), out.size(), records.data(), records.size());
    if (ZSTD_isError(n)) fail(offset, "Chunk", std::string("zstd: ") + ZSTD_getErrorName(n));
    if (n != size) fail(offset, "Chunk", "decompressed to " + std::to_string(n) + " bytes, header says " + std::to_string(size));
  } else {
    fail(offset, "Chunk", "unsupported compression '" + compression + "'");
  }
  if (out.size() != size) fail(offset, "Chunk", "records are " + std::to_string(out.size()) + " bytes, header says " + std::to_string(size));
  if (crc != 0 && crc32(out.data(), out.size()) != crc) fail(offset, "Chunk", "uncompressed CRC mismatch");
  return out;
}

std::vector<Message> Reader::messages(const ReadOptions& options) const {
  std::set<std::uint16_t> wanted;
  for (const auto& [id, ch] : channels_)
    if (options.topics.empty() || options.topics.count(ch.topic)) wanted.insert(id);
  std::vector<Message> out;
  for (const auto& ci : chunks_) {
    if (ci.end_time < options.start_time || ci.start_time > options.end_time) continue;
    const auto records = decompress_chunk(ci.offset);
    const auto failf = [&](std::uint64_t o, const std::string& r, const std::string& p) {
      fail(ci.offset, "Chunk", "inner record at " + std::to_string(o) + " (" + r + "): " + p);
    };
    for (std::uint64_t at = 0; at < records.size();) {
      const auto r = record_at(records, at, 0, failf);
      at += 9 + r.content.size();
      if (r.op != static_cast<std::uint8_t>(Opcode::Message)) continue;
      Cursor c(path_, r.content, ci.offset, "Message in Chunk");
      Message m;
      m.channel_id = c.u16();
      m.sequence = c.u32();
      m.log_time = c.u64();
      m.publish_time = c.u64();
      if (!wanted.count(m.channel_id) || m.log_time < options.start_time || m.log_time > options.end_time) continue;
      m.data = std::string(c.rest());
      out.push_back(std::move(m));
    }
  }
  std::stable_sort(out.begin(), out.end(), [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
  return out;
}

void Reader::validate() const {
  const auto failf = [this](std::uint64_t o, const std::string& r, const std::string& p) { fail(o, r, p); };
  const std::string_view data(file_.data(), recovered_ ? data_end_ : file_.size() - kMagic.size());
  bool saw_data_end = false;
  std::string last_chunk;  // records of the last chunk, for its message indexes
  std::uint64_t last_chunk_at = 0;
  for (std::uint64_t at = kMagic.size(); at < data.size() && !saw_data_end;) {
    const auto r = record_at(data, at, 0, failf);
    at += 9 + r.content.size();
    Cursor c(path_, r.content, r.offset, opcode_name(r.op));
    switch (static_cast<Opcode>(r.op)) {
      case Opcode::Chunk:
        last_chunk = decompress_chunk(r.offset);
        last_chunk_at = r.offset;
        break;
      case Opcode::MessageIndex: {
        const auto ch = c.u16();
        Cursor e(path_, c.bytes(c.u32()), r.offset, "MessageIndex");
        while (!e.done()) {
          const auto t = e.u64();
          const auto off = e.u64();
          const auto in = record_at(last_chunk, off, 0, [&](std::uint64_t, const std::string&, const std::string& p) {
            fail(r.offset, "MessageIndex", "entry offset " + std::to_string(off) + " into the chunk at " +
                                               std::to_string(last_chunk_at) + ": " + p);
          });
          Cursor m(path_, in.content, r.offset, "MessageIndex");
          if (in.op != static_cast<std::uint8_t>(Opcode::Message) || m.u16() != ch || (m.u32(), m.u64()) != t)
            fail(r.offset, "MessageIndex", "entry at chunk offset " + std::to_string(off) +
                                               " is not a message of channel " + std::to_string(ch) + " at " +
                                               std::to_string(t));
        }
        break;
      }
      case Opcode::DataEnd: {
        const auto crc = c.u32();
        if (crc != 0 && crc32(file_.data(), r.offset) != crc) fail(r.offset, "DataEnd", "data section CRC mismatch");
        saw_data_end = true;
        break;
      }
      case Opcode::Footer: fail(r.offset, "Footer", "footer before a DataEnd record");
      default: break;
    }
  }
  if (!saw_data_end && !recovered_) fail(data.size(), "DataEnd", "no DataEnd record: the file is truncated");
}

}  // namespace swarm::mcap
