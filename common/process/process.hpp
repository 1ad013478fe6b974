// What every swarm executable's main() shares besides the exit codes (swarm/exit_codes.hpp):
// allocator tuning, logger set-up, the progress line and the process's peak memory. No DDS.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include <spdlog/spdlog.h>

namespace swarm {

struct MetricsRow;

/// Keeps freed map-sized buffers in the heap instead of trimming and faulting them in
/// again every step (docs/PERFORMANCE.md, "Allocator churn"): each step allocates and
/// frees several maps (inboxes of N - 1 shares, fused maps, eta).
void tune_allocator();

/// A logger to stderr and, when `file` is not empty, to that file. `append`: keep what the
/// file holds (a restarted agent must not erase the log of the process it replaces).
std::shared_ptr<spdlog::logger> make_logger(const std::string& name, const std::filesystem::path& file = {},
                                            bool append = false);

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

/// Peak resident memory of this process (VmHWM of /proc/self/status), kB; 0 if unknown.
std::uint64_t peak_rss_kb();

}  // namespace swarm
