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
  for (const auto& c : record_channels(layout_)) channel_[c.topic] = writer_.add_channel(schema.at(c.schema), c.topic, "json");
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
}

McapRecorder::~McapRecorder() {
  try {
    close();
  } catch (...) {
  }
}

void McapRecorder::write(const RecordFrame& frame) {
  const std::uint64_t ns = log_time_ns(frame.step, layout_.dt_s);
  for (const auto& m : encode_frame(frame, layout_)) {
    const auto it = channel_.find(m.topic);
    if (it == channel_.end()) throw std::logic_error("McapRecorder: no channel " + m.topic);
    writer_.write_message(it->second, frame.step, ns, ns, m.json);
  }
}

void McapRecorder::close() { writer_.close(); }

}  // namespace swarm
