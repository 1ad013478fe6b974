// What the view serves (docs/VIEW.md): the recording's own messages per step, as the
// MCAP file holds them (protobuf foxglove.Grid, swarmsearch.Uavs and swarmsearch.Metrics
// JSON), so the live view, the embedded one and the replay show the same thing; a grid
// goes to the page as JSON (grid_view_json). Thread-safe: the
// producer (DDS observer, engine, replay loader) pushes steps, the HTTP threads read.
// No transport, no HTTP here.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "encode.hpp"

namespace swarm::view {

/// The mission's shape, for drawing (from config.yaml or the MCAP metadata).
struct ViewInfo {
  std::string mode = "live";  ///< "live" or "replay"
  std::string source;         ///< what is shown: the run folder, the DDS domain and world
  int cells_x = 0, cells_y = 0;
  double cell_size_m = 0, dt_s = 0, fov_radius_m = 0;
  int team_size = 0;
};

/// Where the page is and what it does in replay (the server's cursor drives --dds too).
struct Playback {
  bool playing = true;
  double speed = 1;         ///< recorded seconds per wall-clock second
  std::int64_t cursor = -1; ///< the step shown in replay; -1 before any
};

class ViewFeed {
 public:
  /// `map_steps_kept`: grids of at most that many most recent steps are kept (0: all);
  /// uavs and metrics of every step are kept.
  ViewFeed(ViewInfo info, std::size_t map_steps_kept);

  /// Appends a step (steps arrive in increasing order; a step already held is replaced).
  void push(std::uint32_t step, std::vector<EncodedMessage> messages);
  /// The mission ended (no more steps).
  void finish();
  /// Replay: where a grid not held comes from (the recording, read on demand); returns
  /// the message bytes (serialized foxglove.Grid) of `topic` at `step`, or nullopt.
  using GridSource = std::function<std::optional<std::string>(std::uint32_t step, const std::string& topic)>;
  void set_grid_source(GridSource source);
  /// Forgets every step (a new mission on the observed domain), with its shape.
  void reset(ViewInfo info);

  /// /api/info: the info, the steps held (first, last, maps_from), playback, done.
  std::string info_json() const;
  /// /api/step: the held step nearest to `step` at or below it (-1: the cursor in
  /// replay, the last step live): {"step", "uavs", "metrics", "grid" (the uav's layer as
  /// grid_view_json, null when not held), "trail" {id: [[m, n], ...] the last `trail` steps}}.
  /// nullopt when no step is held.
  std::optional<std::string> step_json(std::int64_t step, int uav, MapLayer layer, int trail = 30) const;
  /// /api/metrics: {"rows": [the metrics messages of steps >= from]}.
  std::string metrics_json(std::int64_t from) const;

  // Replay control (the server's cursor; live mode ignores it).
  void play(bool on);
  void set_speed(double speed);
  /// Moves the cursor to the held step nearest to `step` (clamped to the held range).
  void seek(std::int64_t step);
  /// Moves the cursor by `by` held steps.
  void step_by(int by);
  /// Advances the cursor to the held step at recorded time t_s; false at the end.
  bool advance_to_time(double t_s);
  Playback playback() const;
  std::int64_t first_step() const;
  std::int64_t last_step() const;
  /// The messages of the cursor's step (for --dds publication); empty before any.
  std::vector<EncodedMessage> messages_at_cursor() const;
  const ViewInfo& info() const { return info_; }

 private:
  struct Held {
    std::uint32_t step = 0;
    std::string uavs, metrics;
    std::vector<std::pair<int, std::pair<int, int>>> cells;  // (id, (m, n)) of the active UAVs
    std::map<std::string, std::string> grids;               // topic -> serialized foxglove.Grid
  };
  std::size_t index_at_or_below(std::int64_t step) const;  // held_ must not be empty

  mutable std::mutex m_;
  ViewInfo info_;
  std::size_t map_steps_kept_;
  std::deque<Held> held_;
  std::size_t with_maps_ = 0;  // held_ entries from the back that still have their grids
  bool done_ = false;
  Playback playback_;
  GridSource grid_source_;
};

/// The layer named `name` (to_string(MapLayer) of it), or nullopt.
std::optional<MapLayer> layer_named(const std::string& name);

}  // namespace swarm::view
