// replayed_step (view/replay_source.hpp): the recorded messages of a step back into the
// ground truth and per-UAV samples that `swarm replay --dds` publishes. Against a real
// engine run: the StepRecord equals the engine's (metrics row text, poses, links,
// targets), and the observer's FrameAssembler fed with it re-encodes every message of
// the original step byte for byte (but /links: the ground truth has no link statistics).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "assembler.hpp"
#include "encode.hpp"
#include "engine.hpp"
#include "feed.hpp"
#include "replay_source.hpp"
#include "view_recorder.hpp"
#include "swarm/config.hpp"
#include "swarm/scenario.hpp"

namespace {

swarm::MissionConfig mission() {
  auto cfg = swarm::load_mission_file(std::string(SWARM_SCENARIO_DIR) + "/scenario1.yaml");
  cfg.comm.range_m = 1000;  // links come and go, so the link lists are not always full
  return cfg;
}

std::map<std::string, std::string> by_topic(const std::vector<swarm::EncodedMessage>& msgs) {
  std::map<std::string, std::string> out;
  for (const auto& m : msgs) out[m.topic] = m.data;
  return out;
}

}  // namespace

TEST(ReplaySource, RecordedStepsComeBackAsTheEnginesGroundTruthAndFrames) {
  const auto cfg = mission();
  const auto layout = swarm::view::record_layout(cfg);
  const std::size_t cells = static_cast<std::size_t>(cfg.grid.cells_x * cfg.grid.cells_y);
  swarm::EmbeddedEngine engine(cfg);
  engine.world().record_frames(true);
  swarm::view::FrameAssembler observer(cfg);
  int steps_with_maps = 0;
  for (int k = 0; k < 60; ++k) {
    const swarm::StepRecord rec = engine.step();
    ASSERT_TRUE(rec.frame);
    swarm::RecordFrame f = *rec.frame;
    f.metrics_json = swarm::metrics_json(rec.metrics);
    f.link_stats_json = swarm::link_stats_json(rec.link_stats);
    const auto msgs = swarm::encode_frame(f, layout);

    auto rs = swarm::view::replayed_step(rec.metrics.step, msgs, cells);
    EXPECT_EQ(rs.step, rec.metrics.step);
    EXPECT_EQ(swarm::metrics_json(rs.record.metrics), f.metrics_json) << "step " << k;
    ASSERT_EQ(rs.record.trajectory.size(), rec.trajectory.size());
    for (std::size_t i = 0; i < rec.trajectory.size(); ++i) {
      EXPECT_EQ(rs.record.trajectory[i].agent, rec.trajectory[i].agent);
      EXPECT_EQ(rs.record.trajectory[i].pose, rec.trajectory[i].pose);
      EXPECT_EQ(rs.record.trajectory[i].pos.x, rec.trajectory[i].pos.x);
      EXPECT_EQ(rs.record.trajectory[i].pos.y, rec.trajectory[i].pos.y);
    }
    EXPECT_EQ(rs.record.edges, rec.edges);
    EXPECT_EQ(rs.record.maintained_edges, rec.maintained_edges);
    ASSERT_EQ(rs.targets.size(), f.targets.size());
    for (std::size_t i = 0; i < f.targets.size(); ++i) {
      EXPECT_EQ(rs.targets[i].id, f.targets[i].id);
      EXPECT_EQ(rs.targets[i].cell, f.targets[i].cell);
      EXPECT_EQ(rs.targets[i].detected, f.targets[i].detected);
    }
    ASSERT_EQ(rs.uavs.size(), f.uavs.size());
    for (std::size_t i = 0; i < f.uavs.size(); ++i) {
      EXPECT_EQ(rs.uavs[i].planned, f.uavs[i].planned);
      if (i < f.maps.size()) {
        EXPECT_EQ(rs.uavs[i].maps.probability, f.maps[i].probability);  // float for float
        EXPECT_EQ(rs.uavs[i].maps.uncertainty, f.maps[i].uncertainty);
        EXPECT_EQ(rs.uavs[i].maps.pheromone, f.maps[i].pheromone);
        EXPECT_EQ(rs.uavs[i].maps.revisit, f.maps[i].revisit);
      }
    }
    if (!f.maps.empty()) ++steps_with_maps;

    // The observer's side: the samples in, in the order the replay publishes them.
    for (auto& u : rs.uavs) observer.on_maps(rs.step, u.id, std::move(u.planned), std::move(u.maps));
    observer.on_truth(std::move(rs.record), std::move(rs.targets));
    auto frames = observer.take_frames();
    ASSERT_EQ(frames.size(), 1u) << "every UAV's sample is in: the frame is complete at once";
    auto original = by_topic(msgs);
    auto seen = by_topic(swarm::encode_frame(frames[0], layout));
    EXPECT_EQ(seen.at("/links"), "{\"step\":" + std::to_string(k) + ",\"links\":[]}");
    original.erase("/links");
    seen.erase("/links");
    EXPECT_EQ(seen, original) << "step " << k;
  }
  EXPECT_GT(steps_with_maps, 50);
}

TEST(ReplaySource, MalformedStepsNameTheStepTopicAndField) {
  const auto cfg = mission();
  const auto layout = swarm::view::record_layout(cfg);
  const std::size_t cells = static_cast<std::size_t>(cfg.grid.cells_x * cfg.grid.cells_y);
  swarm::EmbeddedEngine engine(cfg);
  engine.world().record_frames(true);
  const swarm::StepRecord rec = engine.step();
  swarm::RecordFrame f = *rec.frame;
  f.metrics_json = swarm::metrics_json(rec.metrics);
  const auto msgs = swarm::encode_frame(f, layout);
  auto expect_error = [&](std::vector<swarm::EncodedMessage> m, const std::string& text) {
    try {
      swarm::view::replayed_step(0, m, cells);
      ADD_FAILURE() << "accepted; expected: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  auto without = [&](const std::string& topic) {
    auto m = msgs;
    std::erase_if(m, [&](const auto& x) { return x.topic == topic; });
    return m;
  };
  expect_error(without("/metrics"), "step 0, /metrics: no message at this step");
  expect_error(without("/uavs"), "step 0, /uavs: no message at this step");
  auto m = msgs;
  for (auto& x : m)
    if (x.topic == "/metrics") x.data = "{\"step\":0}";
  expect_error(m, "step 0, /metrics: no field \"t_s\"");
  m = msgs;
  for (auto& x : m)
    if (x.topic == "/uav1/probability") x.data = swarm::encode_grid(std::vector<float>(cells, 0.5f), 0, layout) + "x";
  expect_error(m, "step 0, /uav1/probability:");
  m = msgs;
  m.push_back({"/uav9/probability", "", swarm::encode_grid(std::vector<float>(cells, 0.5f), 0, layout)});
  expect_error(m, "step 0, /uav9/probability: a grid of a UAV that is not active in /uavs");
  m = msgs;
  for (auto& x : m)
    if (x.topic == "/metrics") x.data = swarm::metrics_json(rec.metrics);
  EXPECT_EQ(swarm::view::replayed_step(0, m, cells).uavs.size(), 4u);
  try {
    swarm::view::replayed_step(1, msgs, cells);
    ADD_FAILURE() << "step 0's messages accepted as step 1";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("holds step 0"), std::string::npos) << e.what();
  }
}

TEST(ReplaySource, StepsAreDueAtSpeedRecordedSecondsPerSecond) {
  EXPECT_DOUBLE_EQ(swarm::view::replay_due_s(10, 0, 0.5, 1), 5.0);
  EXPECT_DOUBLE_EQ(swarm::view::replay_due_s(10, 4, 0.5, 2), 1.5);
  EXPECT_DOUBLE_EQ(swarm::view::replay_due_s(10, 0, 0.5, 0), 0.0) << "speed 0: as fast as possible";
  EXPECT_DOUBLE_EQ(swarm::view::replay_due_s(3, 4, 0.5, 1), 0.0);
}
