#include "engine.hpp"

namespace swarm {

EmbeddedEngine::EmbeddedEngine(const MissionConfig& cfg) : world_(cfg) {
  for (int id = 1; id <= cfg.team.size; ++id) agents_.push_back(std::make_unique<Agent>(world_.config(), id));
}

StepRecord EmbeddedEngine::step() {
  std::vector<Share> shares;
  for (const auto& reading : world_.sense()) shares.push_back(agents_[reading.agent - 1]->sense(reading));
  std::vector<AgentOutput> outputs;
  for (const auto& inbox : world_.relay(shares)) outputs.push_back(agents_[inbox.dst - 1]->act(inbox));
  return world_.finish_step(outputs);
}

MissionStatus EmbeddedEngine::run(RunRecorder* recorder, const std::function<void(const StepRecord&)>& on_step,
                                  const std::atomic<bool>* stop) {
  if (recorder && recorder->records_frames()) world_.record_frames(true);
  while (!world_.done()) {
    if (stop && stop->load()) {
      world_.abort("interrupted");
      break;
    }
    const StepRecord rec = step();
    if (recorder) recorder->record(rec);
    if (on_step) on_step(rec);
  }
  if (recorder)
    recorder->finish(to_string(world_.status()), world_.abort_reason(), world_.rejection_counts());
  return world_.status();
}

}  // namespace swarm
