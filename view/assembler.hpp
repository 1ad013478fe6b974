// The view's DDS observer, transport-free part: the ground truth of a step plus the
// commands of that step (the fused map Q_i as instrumentation, the plan, and the
// pheromone and revisit maps when the recording carries them) make the step's
// RecordFrame, built as World::record_frame builds it, so the live view of a distributed
// run shows what the file records. The DDS shell (view_main.cpp) feeds samples in.
#pragma once

#include <cstdint>
#include <map>
#include <vector>

#include "frame.hpp"
#include "lockstep.hpp"
#include "swarm/config.hpp"
#include "world.hpp"

namespace swarm::view {

class FrameAssembler {
 public:
  /// A frame whose commands are missing goes without them once the truth of this many
  /// steps later arrived (a LOST or late agent: its command may never come)...
  static constexpr std::uint32_t kOvertakeSteps = 2;
  /// ... and this many once the mission's maps come on swarm/maps (a replay publishes a
  /// sample for every UAV of every step, before the truth, but the large samples can be
  /// delivered after later small truths: a missing one is late, not lost).
  static constexpr std::uint32_t kReplayOvertakeSteps = 32;

  explicit FrameAssembler(const MissionConfig& cfg);

  /// A command of the mission (any agent, any step; late ones are dropped).
  void on_command(AgentOutput&& out);
  /// A UAV's recorded plan and maps of a step (swarm/maps, published by `swarm replay
  /// --dds`): taken as they are, in place of that UAV's command.
  void on_maps(std::uint32_t step, int agent, std::vector<Pose>&& planned, RecordedMaps&& maps);
  /// The ground truth of a step (its StepRecord as the world published it: metrics,
  /// trajectory rows, links, maintained links) and the targets' states.
  void on_truth(StepRecord&& rec, std::vector<TargetState>&& targets);
  /// The frames complete by now, in step order: a step's frame is complete when every
  /// UAV of its trajectory sent its command (or its maps sample), or once the truth of a
  /// step kOvertakeSteps (kReplayOvertakeSteps) later arrived (the frame goes without the
  /// maps that did not come).
  /// `flush`: everything pending (the mission ended).
  std::vector<RecordFrame> take_frames(bool flush = false);

 private:
  RecordFrame frame(const StepRecord& rec, const std::vector<TargetState>& targets);

  MissionConfig cfg_;
  Grid grid_;
  std::int64_t emitted_ = -1;  // the last step whose frame was taken
  bool replay_ = false;        // a swarm/maps sample was seen
  std::map<std::uint32_t, std::map<int, AgentOutput>> commands_;  // step -> agent -> output
  struct Replayed {
    std::vector<Pose> planned;
    RecordedMaps maps;
  };
  std::map<std::uint32_t, std::map<int, Replayed>> replayed_;  // step -> agent -> swarm/maps sample
  std::map<std::uint32_t, std::pair<StepRecord, std::vector<TargetState>>> truths_;
};

}  // namespace swarm::view
