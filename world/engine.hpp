// The embedded engine: one World and N Agents wired in one process, with the same
// message structs the DDS system sends. Used by swarm-sim, experiments and tests.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <vector>

#include "agent.hpp"
#include "recorder.hpp"
#include "world.hpp"

namespace swarm {

class EmbeddedEngine {
 public:
  explicit EmbeddedEngine(const MissionConfig& cfg);

  /// One lock-step round: sense, share, relay, act, apply.
  StepRecord step();
  /// Runs to the end of the mission, recording into `recorder` if given; `stop`, when
  /// set, aborts between steps (Ctrl-C).
  MissionStatus run(RunRecorder* recorder, const std::function<void(const StepRecord&)>& on_step = {},
                    const std::atomic<bool>* stop = nullptr);

  World& world() { return world_; }
  Agent& agent(int id) { return *agents_[id - 1]; }
  int team_size() const { return static_cast<int>(agents_.size()); }

 private:
  World world_;
  std::vector<std::unique_ptr<Agent>> agents_;
};

}  // namespace swarm
