// The recording file of a run: a Recorder that writes every frame's messages
// (encode_frame) into recording.mcap (docs/RECORDING.md).
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>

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
  /// Creates the file, writes header, schemas, channels and the metadata record. Throws
  /// std::runtime_error naming the path when it cannot write.
  McapRecorder(const std::filesystem::path& path, const RecordLayout& layout, const RecordingInfo& info);
  ~McapRecorder() override;
  void write(const RecordFrame& frame) override;
  void close() override;
  std::uint64_t bytes_written() const { return writer_.bytes_written(); }

 private:
  RecordLayout layout_;
  mcap::Writer writer_;
  std::map<std::string, std::uint16_t> channel_;  // topic -> channel id
};

}  // namespace swarm
