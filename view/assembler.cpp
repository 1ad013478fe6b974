#include "assembler.hpp"

#include "recorder.hpp"
#include "swarm/maps.hpp"
#include "swarm/scenario.hpp"

namespace swarm::view {

FrameAssembler::FrameAssembler(const MissionConfig& cfg) : cfg_(cfg), grid_(make_grid(cfg)) {}

void FrameAssembler::on_command(AgentOutput&& out) {
  const std::uint32_t step = out.command.step;
  if (static_cast<std::int64_t>(step) <= emitted_) return;
  const int id = static_cast<int>(out.command.agent);
  commands_[step][id] = std::move(out);
}

void FrameAssembler::on_maps(std::uint32_t step, int agent, std::vector<Pose>&& planned, RecordedMaps&& maps) {
  if (static_cast<std::int64_t>(step) <= emitted_) return;
  maps.id = agent;
  replay_ = true;
  replayed_[step][agent] = {std::move(planned), std::move(maps)};
}

void FrameAssembler::on_truth(StepRecord&& rec, std::vector<TargetState>&& targets) {
  const std::uint32_t step = rec.metrics.step;
  if (static_cast<std::int64_t>(step) <= emitted_) return;
  truths_[step] = {std::move(rec), std::move(targets)};
}

std::vector<RecordFrame> FrameAssembler::take_frames(bool flush) {
  std::vector<RecordFrame> out;
  while (!truths_.empty()) {
    auto it = truths_.begin();
    const std::uint32_t step = it->first;
    const auto& [rec, targets] = it->second;
    const auto cmds = commands_.find(step);
    const auto reps = replayed_.find(step);
    bool complete = true;
    for (const auto& row : rec.trajectory)
      if ((cmds == commands_.end() || !cmds->second.count(row.agent)) &&
          (reps == replayed_.end() || !reps->second.count(row.agent)))
        complete = false;
    const bool overtaken = truths_.rbegin()->first >= step + (replay_ ? kReplayOvertakeSteps : kOvertakeSteps);
    if (!complete && !overtaken && !flush) break;
    out.push_back(frame(rec, targets));
    emitted_ = step;
    truths_.erase(it);
    commands_.erase(commands_.begin(), commands_.upper_bound(step));
    replayed_.erase(replayed_.begin(), replayed_.upper_bound(step));
  }
  return out;
}

/// As World::record_frame: poses before the turn, plans, targets, the metrics' links,
/// and per UAV p (8) of the sent Q, its uncertainty (15), the carried pheromone and
/// revisit maps.
RecordFrame FrameAssembler::frame(const StepRecord& rec, const std::vector<TargetState>& targets) {
  const RecordingConfig& r = cfg_.recording;
  RecordFrame f;
  f.step = rec.metrics.step;
  f.t = f.step * cfg_.time.dt_s;
  const auto cmds = commands_.find(f.step);
  auto command_of = [&](int id) -> const AgentOutput* {
    if (cmds == commands_.end()) return nullptr;
    const auto c = cmds->second.find(id);
    return c == cmds->second.end() ? nullptr : &c->second;
  };
  const auto reps = replayed_.find(f.step);
  auto replayed_of = [&](int id) -> const Replayed* {
    if (reps == replayed_.end()) return nullptr;
    const auto r = reps->second.find(id);
    return r == reps->second.end() ? nullptr : &r->second;
  };
  for (const auto& row : rec.trajectory) {
    RecordedUav u;
    u.id = row.agent;
    u.active = true;
    u.pose = row.pose;
    u.position = grid_.centre(row.pose.cell);
    u.fov_radius_m = cfg_.sensor.radius_m;
    if (const Replayed* r = replayed_of(row.agent)) u.planned = r->planned;
    else if (const AgentOutput* c = command_of(row.agent)) u.planned = c->command.planned;
    f.uavs.push_back(std::move(u));
  }
  for (const auto& t : targets) f.targets.push_back({t.id, t.cell, t.detected, t.confirmed});
  f.links.assign(rec.edges.begin(), rec.edges.end());
  f.maintained_links.assign(rec.maintained_edges.begin(), rec.maintained_edges.end());
  const std::size_t cells = static_cast<std::size_t>(grid_.cell_count());
  for (const auto& row : rec.trajectory) {
    if (const Replayed* rep = replayed_of(row.agent)) {  // as recorded
      if (!rep->maps.probability.empty() || !rep->maps.uncertainty.empty() || !rep->maps.pheromone.empty() ||
          !rep->maps.revisit.empty())
        f.maps.push_back(rep->maps);
      continue;
    }
    const AgentOutput* c = command_of(row.agent);
    if (!c || c->telemetry.q.size() != cells) continue;
    const auto& m = c->telemetry;
    RecordedMaps maps;
    maps.id = row.agent;
    if (r.has(MapLayer::Probability)) {
      maps.probability.resize(cells);
      for (std::size_t i = 0; i < cells; ++i) maps.probability[i] = static_cast<float>(probability_from_log_odds(m.q[i]));
    }
    if (r.has(MapLayer::Uncertainty)) {
      maps.uncertainty.resize(cells);
      for (std::size_t i = 0; i < cells; ++i) maps.uncertainty[i] = static_cast<float>(uncertainty(m.q[i], cfg_.maps.k_eta));
    }
    if (r.has(MapLayer::Pheromone) && m.pheromone.size() == cells) maps.pheromone = m.pheromone;
    if (r.has(MapLayer::Revisit) && m.revisit.size() == cells) maps.revisit.assign(m.revisit.begin(), m.revisit.end());
    f.maps.push_back(std::move(maps));
  }
  f.metrics_json = metrics_json(rec.metrics);
  f.link_stats_json = link_stats_json(rec.link_stats);
  return f;
}

}  // namespace swarm::view
