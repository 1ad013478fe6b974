// The recording file of a run: a Recorder that writes every frame's messages
// (encode_frame) into recording.mcap (docs/RECORDING.md). Encoding, compression and the
// file writes run on a thread of their own behind a bounded queue of frames, so the
// engine's step waits only for a copy of the frame; the file's bytes depend only on the
// frames and their order (chunks close by size), never on the thread's timing.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "encode.hpp"
#include "frame.hpp"
#include "mcap_writer.hpp"

namespace swarm {

/// The "swarmsearch" metadata record of a recording.
struct RecordingInfo {
  std::string mission_hash;
  std::string version;  ///< swarmsearch version
  int every_steps = 1;
};

class McapRecorder : public Recorder {
 public:
  /// Frames waiting for the writer thread before write() blocks: bounds the memory
  /// (a Scenario 1 frame is ~200 kB) and keeps the file at most this far behind.
  static constexpr std::size_t kQueueFrames = 16;

  /// Creates the file, writes header, schemas, channels and the metadata record. Throws
  /// std::runtime_error naming the path when it cannot write.
  McapRecorder(const std::filesystem::path& path, const RecordLayout& layout, const RecordingInfo& info);
  ~McapRecorder() override;
  /// Queues a copy of the frame. An error of the writer thread (I/O, a malformed frame)
  /// is rethrown by the next write() or close().
  void write(const RecordFrame& frame) override;
  /// Queues the frame without a copy.
  void write(RecordFrame&& frame);
  /// Writes the queued frames, then closes the file (summary, footer). Idempotent.
  void close() override;

 private:
  void run();  ///< the writer thread
  void encode(const RecordFrame& frame);
  void rethrow_locked();

  RecordLayout layout_;
  mcap::Writer writer_;
  std::map<std::string, std::uint16_t> channel_;  // topic -> channel id
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<RecordFrame> queue_;
  bool stopping_ = false;
  bool closed_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace swarm
