#include "mcap_recorder.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace swarm {

namespace {

mcap::WriterOptions options(const RecordingInfo& info) {
  mcap::WriterOptions o;
  o.profile = "";
  o.library = "swarmsearch " + info.version;
  return o;
}

}  // namespace

McapRecorder::McapRecorder(const std::filesystem::path& path, const RecordLayout& layout, const RecordingInfo& info)
    : layout_(layout), writer_(path, options(info)) {
  std::map<std::string, std::uint16_t> schema;
  for (const auto& s : record_schemas()) schema[s.name] = writer_.add_schema(s.name, s.encoding, s.data);
  for (const auto& c : record_channels(layout_)) channel_[c.topic] = writer_.add_channel(schema.at(c.schema), c.topic, c.message_encoding);
  // %.9g as every figure of the run folder (format_number), so the text is the same in
  // the embedded and the distributed run.
  writer_.add_metadata("swarmsearch", {{"mission_hash", info.mission_hash},
                                       {"cells_x", std::to_string(layout_.cells_x)},
                                       {"cells_y", std::to_string(layout_.cells_y)},
                                       {"cell_size_m", fmt::format("{:.9g}", layout_.cell_size_m)},
                                       {"dt_s", fmt::format("{:.9g}", layout_.dt_s)},
                                       {"team_size", std::to_string(layout_.team_size)},
                                       {"every_steps", std::to_string(info.every_steps)},
                                       {"version", info.version}});
  thread_ = std::thread([this] { run(); });
}

McapRecorder::~McapRecorder() {
  try {
    close();
  } catch (...) {
  }
}

void McapRecorder::rethrow_locked() {
  if (error_) std::rethrow_exception(error_);  // sticky: the file is not written past it
}

void McapRecorder::write(const RecordFrame& frame) { write(RecordFrame(frame)); }

void McapRecorder::write(RecordFrame&& frame) {
  std::unique_lock lock(mutex_);
  if (closed_) throw std::logic_error("McapRecorder::write after close");
  rethrow_locked();
  changed_.wait(lock, [&] { return queue_.size() < kQueueFrames || error_; });
  rethrow_locked();
  queue_.push_back(std::move(frame));
  changed_.notify_all();
}

void McapRecorder::run() {
  for (;;) {
    RecordFrame frame;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return !queue_.empty() || stopping_; });
      if (queue_.empty()) return;  // stopping, everything written
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    changed_.notify_all();
    try {
      encode(frame);
    } catch (...) {
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      queue_.clear();
      stopping_ = true;
      changed_.notify_all();
      return;
    }
  }
}

void McapRecorder::encode(const RecordFrame& frame) {
  const std::uint64_t ns = log_time_ns(frame.step, layout_.dt_s);
  for (const auto& m : encode_frame(frame, layout_)) {
    const auto it = channel_.find(m.topic);
    if (it == channel_.end()) throw std::logic_error("McapRecorder: no channel " + m.topic);
    writer_.write_message(it->second, frame.step, ns, ns, m.data);
  }
}

void McapRecorder::close() {
  {
    std::lock_guard lock(mutex_);
    if (closed_) return;
    closed_ = true;
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard lock(mutex_);
    rethrow_locked();
  }
  writer_.close();
}

}  // namespace swarm
