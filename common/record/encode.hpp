// RecordFrame -> the messages of a recording (docs/RECORDING.md): one (topic, schema,
// bytes) per channel and frame: protobuf foxglove.Grid for the maps, JSON for the other
// channels. The MCAP recorder writes them; the live view holds the same bytes (and turns
// the one grid a page asks for into JSON, grid_view_json), so a file and the view never
// disagree. No transport, no files.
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

/// A schema of the recording: name, encoding ("protobuf": data is a serialized
/// google.protobuf.FileDescriptorSet; "jsonschema": the schema text) and its data.
struct RecordSchema {
  std::string name;
  std::string encoding;
  std::string data;
};

/// A channel: topic, the name of its schema and its message encoding ("protobuf", "json").
struct RecordChannel {
  std::string topic;
  std::string schema;
  std::string message_encoding;
};

/// One message: the bytes of its channel's message encoding (a serialized foxglove.Grid
/// for the map channels, JSON text for the others).
struct EncodedMessage {
  std::string topic;
  std::string schema;
  std::string data;
};

/// foxglove.Grid (protobuf), foxglove.SceneUpdate, swarmsearch.Metrics,
/// swarmsearch.LinkStats, swarmsearch.Uavs (jsonschema), in this order.
const std::vector<RecordSchema>& record_schemas();

/// The schema data of foxglove.Grid: a serialized FileDescriptorSet of foxglove/Grid.proto
/// and its imports (dependencies before the files that import them), from the descriptors
/// protoc generated into this build.
const std::string& grid_descriptor_set();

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

/// The serialized protobuf foxglove.Grid of one map (values in storage-index order, data =
/// their little-endian float32 bytes). Throws std::invalid_argument on a wrong size.
std::string encode_grid(const std::vector<float>& values, std::uint32_t step, const RecordLayout& layout);

/// The values of a serialized foxglove.Grid (a map channel's message bytes, as
/// encode_grid writes them; for readers: replay, tests). Throws std::invalid_argument on
/// bytes that do not parse or a grid that is not one FLOAT32 field of whole rows.
std::vector<float> decode_grid(const std::string& message);

/// The browser's form of a serialized foxglove.Grid (the live view and replay page,
/// docs/VIEW.md): the same message as JSON, `{"timestamp":{"sec","nsec"},"frame_id",
/// "pose","column_count","cell_size","row_stride","cell_stride","fields":[{"name",
/// "offset","type"}],"data":"<base64>"}`. Throws as decode_grid.
std::string grid_view_json(const std::string& message);

std::string base64_encode(const void* data, std::size_t size);
/// Throws std::invalid_argument on a character outside the alphabet or a bad length.
std::string base64_decode(const std::string& text);

}  // namespace swarm
