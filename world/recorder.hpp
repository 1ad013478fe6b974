// The run folder of DESIGN.md sec. 6: config.yaml, metrics.csv, trajectories.csv,
// events.csv and summary.json. Rows are written as steps finish, so a run stopped by
// Ctrl-C or a failure still leaves every finished step and a summary saying why.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mcap_recorder.hpp"
#include "world.hpp"

namespace swarm {

struct TargetOutcome {
  int id;
  Cell cell;
  double first_detection_s = -1;  ///< -1: never
  double confirmed_s = -1;
  int detected_by = 0, confirmed_by = 0;  ///< confirmed_by: the first of confirmed_credit
  std::vector<int> confirmed_credit;       ///< the agents credited (World::confirmation_credit)
};

/// Where a run came from (summary.json "provenance"): make_provenance() (process.hpp).
struct Provenance {
  std::string swarmsearch_version;
  std::string git_revision;
  bool git_dirty = false;
  std::string build_type;
  std::string fastdds_version;
  std::string config_hash;  ///< text_hash(to_yaml(config)): the mission hash of the distributed run
  std::string host;
};

struct RunSummary {
  std::string name;
  std::uint64_t seed = 0;
  std::string status = "running";
  std::string reason;
  std::uint32_t steps = 0;
  double mission_time_s = 0;
  double final_uncertainty = 1;
  double final_coverage = 0;
  double final_deviation = 0;
  double min_distance_m = 0;   ///< over the whole mission
  double min_lambda2 = 0;
  int steps_disconnected = 0;  ///< steps with lambda2 == 0 (and >= 2 agents)
  /// The same for lambda2_maintained, from step 1: at step 0 no link has been chosen yet.
  double min_lambda2_maintained = 0;
  int steps_disconnected_maintained = 0;
  int collisions = 0;
  int false_confirmations = 0;
  int lost_events = 0, rejoin_events = 0;
  std::uint64_t messages_sent = 0, messages_dropped = 0;
  std::vector<TargetOutcome> targets;
  std::map<std::string, std::uint64_t> rejections;
  std::map<std::string, double> extra;  ///< process-level figures (wall time, ...)
  Provenance provenance;
  bool all_confirmed() const;
};

/// Formats a double the same way everywhere (%.9g), so the embedded engine and the
/// distributed system produce byte-identical files.
std::string format_number(double v);

class RunRecorder {
 public:
  /// Creates the folder (and parents) and writes config.yaml; throws std::runtime_error
  /// naming the path when it cannot.
  RunRecorder(const std::filesystem::path& dir, const MissionConfig& cfg, const ResolvedMission& resolved,
              const Provenance& provenance = {});
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Writes the step's rows; a step with a frame also goes into recording.mcap (with
  /// this row's metrics and link statistics as JSON).
  void record(const StepRecord& rec);
  /// Makes the folder complete up to the last recorded step: flushes the CSVs, then
  /// rewrites summary.json (status "running", `steps` = the steps recorded). A process
  /// that dies after this leaves a folder that launch/tools/finish_crashed.py closes
  /// (rows past `steps` dropped, status "crashed").
  void checkpoint();
  /// Writes summary.json (idempotent: the last call wins) and flushes the CSVs. Once the
  /// status is final ("running" is not), events.csv ends with a mission_end row: the
  /// world's own, or, for a mission that stopped without one (Ctrl-C, a handshake
  /// timeout), one written here at the last recorded step, detail "<status>: <reason>".
  void finish(const std::string& status, const std::string& reason,
              const std::map<std::string, std::uint64_t>& rejections);
  /// True when this run writes recording.mcap (recording.enabled): the world must then
  /// fill StepRecord::frame (World::record_frames).
  bool records_frames() const { return mcap_ != nullptr; }
  RunSummary& summary() { return summary_; }
  const RunSummary& summary() const { return summary_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  void write_summary();
  std::filesystem::path dir_;
  std::unique_ptr<McapRecorder> mcap_;  ///< recording.mcap when recording.enabled
  double dt_;
  int cells_x_;
  std::ofstream metrics_, trajectories_, events_, links_;
  RunSummary summary_;
  bool have_row_ = false;
  bool ended_ = false;  ///< events.csv has its mission_end row
};

std::string summary_json(const RunSummary& s);
/// One metrics.csv row as a JSON object: the CSV's column names and number texts
/// (format_number), null for a non-finite value (the /metrics channel of the recording).
std::string metrics_json(const MetricsRow& m);
/// The step's LinkStat rows as a JSON array of objects, one key per field.
std::string link_stats_json(const std::vector<LinkStat>& stats);
/// The human summary table printed at the end of a run.
std::string summary_table(const RunSummary& s);

}  // namespace swarm
