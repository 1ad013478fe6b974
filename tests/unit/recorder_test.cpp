// summary.json through nlohmann-json: valid JSON for any name, and figures printed as
// format_number (%.9g) has always printed them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <random>

#include "recorder.hpp"

namespace swarm {
namespace {

TEST(SummaryJson, InvalidUtf8NameStillYieldsValidJson) {
  RunSummary s;
  s.name = std::string("bad\xff\xfe name \"quoted\" \\ \x01", 22);
  const std::string text = summary_json(s);
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(text)) << text;
  EXPECT_NE(j["name"].get<std::string>().find("\xEF\xBF\xBD"), std::string::npos);  // U+FFFD
  EXPECT_NE(j["name"].get<std::string>().find("\"quoted\""), std::string::npos);
}

TEST(SummaryJson, NamesThatLookLikePlaceholdersStayText) {
  RunSummary s;
  s.name = "#0";
  s.reason = "##1 \"#2\"";
  s.mission_time_s = 12.5;
  const auto j = nlohmann::json::parse(summary_json(s));
  EXPECT_EQ(j["name"], "#0");
  EXPECT_EQ(j["reason"], "##1 \"#2\"");
  EXPECT_EQ(j["mission_time_s"], 12.5);
}

TEST(SummaryJson, KeysInTheirFixedOrder) {
  RunSummary s;
  s.targets.push_back({1, {2, 3}});
  s.rejections["share.stale"] = 4;
  s.extra["wall_time_s"] = 1.5;
  const auto j = nlohmann::ordered_json::parse(summary_json(s));
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  const std::vector<std::string> want = {
      "name", "seed", "status", "reason", "steps", "mission_time_s", "final_uncertainty", "final_coverage",
      "final_deviation", "min_distance_m", "min_lambda2", "steps_disconnected", "min_lambda2_maintained",
      "steps_disconnected_maintained", "collisions", "false_confirmations",
      "lost_events", "rejoin_events", "messages_sent", "messages_dropped", "radio", "all_targets_confirmed", "targets",
      "rejections", "process", "provenance"};
  EXPECT_EQ(keys, want);
  EXPECT_TRUE(j["targets"][0]["first_detection_s"].is_null());
  EXPECT_EQ(j["rejections"]["share.stale"], 4);
}

// Every figure reads back as the value %.9g prints, with the same text for integral values
// (exactly the text of format_number).
TEST(SummaryJson, NumbersAsFormatNumber) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mant(-1, 1);
  std::uniform_int_distribution<int> exp10(-12, 8);
  for (int i = 0; i < 20000; ++i) {
    const double v = mant(rng) * std::pow(10.0, exp10(rng));
    RunSummary s;
    s.mission_time_s = v;
    const std::string text = summary_json(s);
    const auto key = text.find("\"mission_time_s\": ");
    const auto end = text.find(',', key);
    const std::string printed = text.substr(key + 18, end - key - 18);
    ASSERT_EQ(printed, format_number(v)) << v;
  }
  RunSummary s;
  s.mission_time_s = 40;
  s.final_uncertainty = std::numeric_limits<double>::infinity();
  const auto j = nlohmann::json::parse(summary_json(s));
  EXPECT_TRUE(j["mission_time_s"].is_number_integer());
  EXPECT_TRUE(j["final_uncertainty"].is_null());
}

}  // namespace
}  // namespace swarm

#include <fstream>

#include "engine.hpp"

namespace swarm {
namespace {

std::string last_line(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line, last;
  while (std::getline(in, line)) last = line;
  return last;
}

int count_of(const std::filesystem::path& p, const std::string& what) {
  std::ifstream in(p);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += line.find(what) != std::string::npos;
  return n;
}

// An interrupted run's events.csv ends with its mission_end row (README), written once
// even though swarm-sim finishes the recorder twice.
TEST(RunRecorder, InterruptedRunEndsWithMissionEnd) {
  const auto dir = std::filesystem::temp_directory_path() / ("swarm-recorder-test-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  MissionConfig cfg;
  cfg.time.max_steps = 100;
  EmbeddedEngine engine(cfg);
  RunRecorder recorder(dir, engine.world().config(), engine.world().resolved());
  std::atomic<bool> stop{false};
  int steps = 0;
  engine.run(&recorder, [&](const StepRecord&) { stop = ++steps == 3; }, &stop);
  recorder.finish("aborted", engine.world().abort_reason(), {});
  EXPECT_EQ(last_line(dir / "events.csv"), "2,0.2,mission_end,0,0,0,0,0,aborted: interrupted");
  EXPECT_EQ(count_of(dir / "events.csv", "mission_end"), 1);
  std::filesystem::remove_all(dir);
}

TEST(RunRecorder, CompletedRunKeepsTheWorldsMissionEnd) {
  const auto dir = std::filesystem::temp_directory_path() / ("swarm-recorder-test2-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  MissionConfig cfg;
  cfg.time.max_steps = 5;
  EmbeddedEngine engine(cfg);
  RunRecorder recorder(dir, engine.world().config(), engine.world().resolved());
  engine.run(&recorder);
  EXPECT_EQ(last_line(dir / "events.csv"), "4,0.4,mission_end,0,0,0,0,0,step_limit");
  EXPECT_EQ(count_of(dir / "events.csv", "mission_end"), 1);
  std::filesystem::remove_all(dir);
}

int lines_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// checkpoint() puts every recorded step on disk and says how many in summary.json
// (status still "running"): what launch/tools/finish_crashed.py relies on after a crash.
TEST(RunRecorder, CheckpointPutsTheRecordedStepsOnDisk) {
  const auto dir = std::filesystem::temp_directory_path() / ("swarm-recorder-test3-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  MissionConfig cfg;
  cfg.time.max_steps = 100;
  EmbeddedEngine engine(cfg);
  RunRecorder recorder(dir, engine.world().config(), engine.world().resolved());
  std::atomic<bool> stop{false};
  int steps = 0;
  engine.run(nullptr, [&](const StepRecord& rec) { recorder.record(rec); stop = ++steps == 7; }, &stop);
  recorder.checkpoint();
  // Read while the recorder is alive (its streams not yet closed).
  EXPECT_EQ(lines_of(dir / "metrics.csv"), 1 + 7);
  EXPECT_EQ(lines_of(dir / "trajectories.csv"), 1 + 7 * cfg.team.size);
  const auto j = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  EXPECT_EQ(j["status"], "running");
  EXPECT_EQ(j["steps"], 7);
  recorder.finish("aborted", "interrupted", {});
  recorder.checkpoint();  // a final folder stays final
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(dir / "summary.json"))["status"], "aborted");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace swarm
