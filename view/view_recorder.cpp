#include "view_recorder.hpp"

namespace swarm::view {

ViewInfo view_info(const MissionConfig& cfg, const std::string& mode, const std::string& source) {
  ViewInfo i;
  i.mode = mode;
  i.source = source;
  i.cells_x = cfg.grid.cells_x;
  i.cells_y = cfg.grid.cells_y;
  i.cell_size_m = cfg.grid.cell_size_m;
  i.dt_s = cfg.time.dt_s;
  i.fov_radius_m = cfg.sensor.radius_m;
  i.team_size = cfg.team.size;
  return i;
}

RecordLayout record_layout(const MissionConfig& cfg) {
  RecordLayout l;
  l.cells_x = cfg.grid.cells_x;
  l.cells_y = cfg.grid.cells_y;
  l.cell_size_m = cfg.grid.cell_size_m;
  l.dt_s = cfg.time.dt_s;
  l.team_size = cfg.team.size;
  l.maps = cfg.recording.maps;
  return l;
}

}  // namespace swarm::view
