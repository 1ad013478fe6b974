// FrameAssembler: the observer's frame of a step from its ground truth and commands,
// against values computed by hand from (8) and (15).
#include <gtest/gtest.h>

#include <cmath>

#include "assembler.hpp"
#include "swarm/config.hpp"

namespace {

swarm::MissionConfig mission() {
  auto cfg = swarm::load_mission_file(std::string(SWARM_SCENARIO_DIR) + "/scenario1.yaml");
  return cfg;
}

swarm::StepRecord truth(std::uint32_t step, std::vector<int> ids) {
  swarm::StepRecord rec;
  rec.metrics.step = step;
  rec.metrics.t = step * 0.1;
  for (int id : ids) rec.trajectory.push_back({step, id, {{id, 2}, 0}, {0, 0}, 'a', swarm::PlanStatus::Ok});
  rec.edges = {{1, 2}};
  rec.maintained_edges = {{1, 2}};
  return rec;
}

swarm::AgentOutput command(std::uint32_t step, int id, float q0, std::size_t cells) {
  swarm::AgentOutput o;
  o.command.step = step;
  o.command.agent = static_cast<std::uint32_t>(id);
  o.command.planned = {{{id + 1, 3}, 1}};
  o.telemetry.step = step;
  o.telemetry.agent = static_cast<std::uint32_t>(id);
  o.telemetry.q.assign(cells, 0.0f);
  o.telemetry.q[0] = q0;
  return o;
}

}  // namespace

TEST(FrameAssembler, JoinsTruthAndCommandsOfAStep) {
  const auto cfg = mission();
  const std::size_t cells = static_cast<std::size_t>(cfg.grid.cells_x * cfg.grid.cells_y);
  swarm::view::FrameAssembler a(cfg);
  a.on_truth(truth(7, {1, 2}), {{1, {10, 10}, true, false}});
  a.on_command(command(7, 1, 2.0f, cells));
  EXPECT_TRUE(a.take_frames().empty());  // UAV 2's command has not come yet
  a.on_command(command(7, 2, -1.0f, cells));
  auto frames = a.take_frames();
  ASSERT_EQ(frames.size(), 1u);
  const auto& f = frames[0];
  EXPECT_EQ(f.step, 7u);
  EXPECT_DOUBLE_EQ(f.t, 7 * cfg.time.dt_s);
  ASSERT_EQ(f.uavs.size(), 2u);
  EXPECT_EQ(f.uavs[1].id, 2);
  EXPECT_EQ(f.uavs[1].pose.cell.m, 2);
  EXPECT_EQ(f.uavs[1].fov_radius_m, cfg.sensor.radius_m);
  ASSERT_EQ(f.uavs[1].planned.size(), 1u);
  EXPECT_EQ(f.uavs[1].planned[0].cell.m, 3);
  ASSERT_EQ(f.maps.size(), 2u);
  // Inverse of (8): p = 1 / (1 + e^Q); (15): eta = exp(-K_eta |Q|).
  EXPECT_FLOAT_EQ(f.maps[0].probability[0], static_cast<float>(1 / (1 + std::exp(2.0))));
  EXPECT_FLOAT_EQ(f.maps[1].probability[0], static_cast<float>(1 / (1 + std::exp(-1.0))));
  EXPECT_FLOAT_EQ(f.maps[0].probability[1], 0.5f);
  EXPECT_FLOAT_EQ(f.maps[1].uncertainty[0], static_cast<float>(std::exp(-cfg.maps.k_eta * 1.0)));
  EXPECT_FLOAT_EQ(f.maps[1].uncertainty[1], 1.0f);
  EXPECT_TRUE(f.maps[0].pheromone.empty());  // not carried by these commands
  ASSERT_EQ(f.targets.size(), 1u);
  EXPECT_TRUE(f.targets[0].detected);
  EXPECT_EQ(f.maintained_links.size(), 1u);
  EXPECT_NE(f.metrics_json.find("\"step\":7"), std::string::npos);
  // A late command of a step already taken is dropped.
  a.on_command(command(7, 2, 0.0f, cells));
  EXPECT_TRUE(a.take_frames(true).empty());
}

TEST(FrameAssembler, AMissingCommandWaitsTwoStepsThenTheFrameGoesWithoutItsMaps) {
  const auto cfg = mission();
  const std::size_t cells = static_cast<std::size_t>(cfg.grid.cells_x * cfg.grid.cells_y);
  swarm::view::FrameAssembler a(cfg);
  a.on_truth(truth(3, {1, 2}), {});
  a.on_command(command(3, 1, 0.5f, cells));
  a.on_truth(truth(4, {1, 2}), {});
  EXPECT_TRUE(a.take_frames().empty());
  a.on_truth(truth(5, {1, 2}), {});
  auto frames = a.take_frames();
  ASSERT_EQ(frames.size(), 1u);  // step 3 overtaken by step 5; 4 and 5 still wait
  EXPECT_EQ(frames[0].step, 3u);
  ASSERT_EQ(frames[0].maps.size(), 1u);
  EXPECT_EQ(frames[0].maps[0].id, 1);
  frames = a.take_frames(true);  // the mission ended: everything pending
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[1].step, 5u);
  EXPECT_TRUE(frames[1].maps.empty());
}

TEST(FrameAssembler, ReplayedMapsStandInForCommandsAndAreWaitedForLonger) {
  const auto cfg = mission();
  const std::size_t cells = static_cast<std::size_t>(cfg.grid.cells_x * cfg.grid.cells_y);
  swarm::view::FrameAssembler a(cfg);
  swarm::RecordedMaps m;
  m.probability.assign(cells, 0.25f);
  m.uncertainty.assign(cells, 0.75f);
  a.on_maps(3, 1, {{{7, 7}, 2}}, swarm::RecordedMaps(m));
  for (std::uint32_t k = 3; k < 3 + swarm::view::FrameAssembler::kReplayOvertakeSteps; ++k) a.on_truth(truth(k, {1, 2}), {});
  EXPECT_TRUE(a.take_frames().empty()) << "UAV 2's maps of step 3 are late, not lost: the frame waits";
  a.on_maps(3, 2, {}, swarm::RecordedMaps(m));
  auto frames = a.take_frames();
  ASSERT_EQ(frames.size(), 1u);
  ASSERT_EQ(frames[0].maps.size(), 2u);
  EXPECT_EQ(frames[0].maps[1].id, 2);
  EXPECT_EQ(frames[0].maps[0].probability, m.probability) << "as recorded, not recomputed";
  EXPECT_EQ(frames[0].maps[0].uncertainty, m.uncertainty);
  ASSERT_EQ(frames[0].uavs[0].planned.size(), 1u);
  EXPECT_EQ(frames[0].uavs[0].planned[0].cell.m, 7);
  // Step 4 never gets its maps: it goes once the truth kReplayOvertakeSteps later is in.
  a.on_truth(truth(4 + swarm::view::FrameAssembler::kReplayOvertakeSteps, {1, 2}), {});
  frames = a.take_frames();
  ASSERT_FALSE(frames.empty());
  EXPECT_EQ(frames[0].step, 4u);
  EXPECT_TRUE(frames[0].maps.empty());
}
