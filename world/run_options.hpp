// Command-line pieces shared by swarm-sim and swarm-world: the scenario, overrides,
// the run folder and exit codes.
#pragma once

#include <string>
#include <vector>

#include "swarm/config.hpp"
#include "world.hpp"

namespace swarm {

/// Exit codes of every swarm executable (documented in the README).
enum ExitCode : int {
  kExitComplete = 0,     ///< mission complete
  kExitFailure = 1,      ///< runtime failure (DDS, files, a child died)
  kExitBadInput = 2,     ///< configuration or command line rejected
  kExitStepLimit = 3,    ///< mission ended at time.max_steps without completing
  kExitInterrupted = 130 ///< SIGINT/SIGTERM; the run folder is still complete
};

int exit_code_for(MissionStatus s);

/// Loads the scenario file, applies --seed and --set overrides; throws ConfigError.
MissionConfig load_with_overrides(const std::string& path, const std::vector<std::string>& sets, long long seed);

/// Keeps freed memory in the process: every step frees and reallocates map-sized
/// buffers, and glibc's default trimming returned them to the kernel each time, so page
/// faults cost more than the algorithm (measured in docs/PERFORMANCE.md).
void tune_allocator();

/// runs/<name>-seed<seed>-<UTC timestamp> when no --out is given.
std::string default_run_dir(const MissionConfig& cfg);

}  // namespace swarm
