// RecordFrame -> the messages of a recording (docs/RECORDING.md): one (topic, schema,
// JSON) per channel and frame. The MCAP recorder writes them; the live view streams the
// same text, so a file and the view never disagree. No transport, no files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "frame.hpp"
#include "swarm/config.hpp"

namespace swarm {

/// All four map layers (MapLayer, swarm/config.hpp), in channel order.
const std::vector<MapLayer>& all_map_layers();

/// What does not change during a run: the grid, the time step, the team, the layers.
struct RecordLayout {
  int cells_x = 0;
  int cells_y = 0;
  double cell_size_m = 0;
  double dt_s = 0;
  int team_size = 0;
  std::vector<MapLayer> maps = all_map_layers();
};

/// A schema of the recording: name, encoding ("jsonschema") and the schema text.
struct RecordSchema {
  std::string name;
  std::string encoding;
  std::string data;
};

/// A channel: topic and the name of its schema.
struct RecordChannel {
  std::string topic;
  std::string schema;
};

struct EncodedMessage {
  std::string topic;
  std::string schema;
  std::string json;
};

/// foxglove.Grid, foxglove.SceneUpdate, swarmsearch.Metrics, swarmsearch.LinkStats,
/// swarmsearch.Uavs, in this order.
const std::vector<RecordSchema>& record_schemas();

/// Every channel of a run, in channel-id order: /scene, /uavs, /metrics, /links, then
/// per UAV i = 1..team_size its map layers `/uav<i>/<layer>` in `layout.maps` order.
std::vector<RecordChannel> record_channels(const RecordLayout& layout);

/// `/uav<id>/<layer>`.
std::string map_topic(int id, MapLayer layer);

/// The log time of a step: round(step * dt * 1e9) ns (also the publish time).
std::uint64_t log_time_ns(std::uint32_t step, double dt_s);

/// The messages of one frame, in channel order; a map the frame lacks (empty vector)
/// or a layer not in `layout.maps` gives no message. Throws std::invalid_argument on a
/// map whose size is not cells_x * cells_y.
std::vector<EncodedMessage> encode_frame(const RecordFrame& frame, const RecordLayout& layout);

/// foxglove.Grid JSON of one map (values in storage-index order).
std::string encode_grid(const std::vector<float>& values, std::uint32_t step, const RecordLayout& layout);

/// The values of a foxglove.Grid message written by encode_grid (the inverse; for
/// readers: replay, tests). Throws std::invalid_argument on a malformed grid.
std::vector<float> decode_grid(const std::string& json);

std::string base64_encode(const void* data, std::size_t size);
/// Throws std::invalid_argument on a character outside the alphabet or a bad length.
std::string base64_decode(const std::string& text);

}  // namespace swarm
