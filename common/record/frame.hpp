// What a recording holds for one step, as plain structs (docs/RECORDING.md): the embedded
// engine, the distributed world and the view's DDS observer each fill a RecordFrame, and
// every sink (the MCAP file, the live view) takes the same frames, so all of them show
// the same run. No transport here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "swarm/grid.hpp"
#include "swarm/messages.hpp"

namespace swarm {

/// One UAV as drawn: pose, field of view and plan.
struct RecordedUav {
  int id = 0;
  bool active = true;
  Pose pose;
  Vec2 position;              ///< centre of the cell, metres
  double fov_radius_m = 0;    ///< R_s
  std::vector<Pose> planned;  ///< the receding-horizon plan of this step
};

struct RecordedTarget {
  int id = 0;  ///< 1-based
  Cell cell;
  bool detected = false;
  bool confirmed = false;
};

/// One UAV's maps at the step, one value per cell in storage-index order
/// (Grid::index). A map the source does not have is empty and is not recorded.
struct RecordedMaps {
  int id = 0;
  std::vector<float> probability;  ///< p of the fused Q (8)
  std::vector<float> uncertainty;  ///< eta (15)
  std::vector<float> pheromone;    ///< DPM (17)-(19)
  std::vector<float> revisit;      ///< the revisit switch per cell, 0 or 1
};

struct RecordFrame {
  std::uint32_t step = 0;
  double t = 0;  ///< step * dt, seconds: the log time of every message of the frame
  std::vector<RecordedUav> uavs;
  std::vector<RecordedTarget> targets;
  std::vector<std::pair<int, int>> links;             ///< in range (the metrics' graph)
  std::vector<std::pair<int, int>> maintained_links;  ///< kept by both ends
  std::vector<RecordedMaps> maps;
  std::string metrics_json;     ///< one metrics.csv row as a JSON object
  std::string link_stats_json;  ///< the step's LinkStat rows as a JSON array
};

/// A sink of frames: the recording file, the live view. write() is called once per
/// recorded step in step order; close() ends the sink (idempotent).
class Recorder {
 public:
  virtual ~Recorder() = default;
  virtual void write(const RecordFrame& frame) = 0;
  virtual void close() = 0;
};

}  // namespace swarm
