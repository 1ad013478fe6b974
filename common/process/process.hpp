// What every swarm executable's main() shares besides the exit codes (swarm/exit_codes.hpp):
// allocator tuning, logger set-up, the progress line and the process's peak memory. No DDS.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <map>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

#include "swarm/protocol.hpp"

namespace swarm {

struct MetricsRow;
struct RunSummary;
struct Provenance;
struct MissionConfig;

/// summary.json's provenance of a run of `cfg` by this build on this host: version, git
/// revision and dirtiness, build type, Fast DDS version (version.hpp), config hash, host.
Provenance make_provenance(const MissionConfig& cfg);

/// Keeps freed map-sized buffers in the heap instead of trimming and faulting them in
/// again every step (docs/PERFORMANCE.md, "Allocator churn"): each step allocates and
/// frees several maps (inboxes of N - 1 shares, fused maps, eta).
void tune_allocator();

/// A logger to stderr and, when `file` is not empty, to that file. `append`: keep what the
/// file holds (a restarted agent must not erase the log of the process it replaces).
/// `quiet` (-q): only errors reach stderr; the file still gets everything.
std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::filesystem::path& file = {},
                                            bool append = false, bool quiet = false);

/// The one-line progress display of swarm-sim and swarm-world: every step on a terminal
/// (carriage return), every 200th step otherwise. `quiet` prints nothing.
class ProgressLine {
 public:
  ProgressLine(bool quiet, std::size_t targets);
  void update(const MetricsRow& m);
  /// Ends the line on a terminal.
  void finish();

 private:
  bool quiet_, tty_;
  std::size_t targets_;
  bool printed_ = false;
};

/// Seconds on the monotonic clock since the process started: the time the protocol
/// layers are given, and back to a time point to wait until.
double now_s();
std::chrono::steady_clock::time_point at_s(double s);

/// The summary table, the wall time and the run folder (swarm-sim and swarm-world).
void print_summary(const RunSummary& s, double wall_s, const std::string& dir);

/// Logs a protocol layer's notices at their levels.
void log_notices(spdlog::logger& log, const std::vector<Notice>& notices);

/// host-pid-milliseconds, reduced to the characters a world id allows.
std::string make_world_id();

/// Wall time per named phase of a loop, written as "<prefix>.<phase>" in ms per step
/// (summary.json "process", read by the benchmarks).
class PhaseClock {
 public:
  PhaseClock(std::vector<std::string> phases, double now) : names_(std::move(phases)), spent_(names_.size()), lap_(now) {}
  void restart(double now) { lap_ = now; }
  /// The time since the last lap goes to phase i.
  void lap(std::size_t i, double now) {
    spent_[i] += now - lap_;
    lap_ = now;
  }
  void write(std::map<std::string, double>& out, const std::string& prefix, double steps) const {
    for (std::size_t i = 0; i < names_.size(); ++i) out[prefix + "." + names_[i]] = 1000 * spent_[i] / steps;
  }

 private:
  std::vector<std::string> names_;
  std::vector<double> spent_;
  double lap_;
};

/// Peak resident memory of this process (VmHWM of /proc/self/status), kB; 0 if unknown.
std::uint64_t peak_rss_kb();

}  // namespace swarm
