// Command-line pieces shared by swarm-sim and swarm-world: the scenario, overrides,
// the run folder and the exit code of a mission status.
#pragma once

#include <string>
#include <vector>

#include "swarm/config.hpp"
#include "swarm/exit_codes.hpp"
#include "world.hpp"

namespace CLI {
class App;
}

namespace swarm {

/// The options swarm-sim and swarm-world share (one meaning, one help text).
struct RunOptions {
  std::string scenario;
  std::string out_dir;  ///< default_run_dir() when not given
  std::vector<std::string> sets;
  std::string seed;  ///< --seed as given ("": not given); read by the config's seed rule (uint64)
  bool realtime = false;
  double pace_s = 0;
  bool quiet = false;
  bool force = false;  ///< --force: write into a non-empty --out folder
  bool check = false;  ///< --check: validate, print nothing, exit 0 or 2
  /// The files agents started alongside the world write into the run folder
  /// (agent-<id>.log, .stderr, .stats.json) do not make it "non-empty" (swarm-world:
  /// launch/run_mission.sh starts the agents with --log-dir DIR while the world starts).
  bool agent_files_allowed = false;
};
/// The shared options, and --version printing version_line(exe).
void add_run_options(CLI::App& app, RunOptions& opt, const std::string& exe);
/// Loads the scenario with --seed, --set and --realtime applied and fills in out_dir;
/// unless --check, refuses a non-empty --out folder without --force. Throws ConfigError.
MissionConfig resolve_run_options(RunOptions& opt);

/// Throws ConfigError when `dir` is a folder with files in it (or not a folder) and
/// `force` is false. run.log does not count: launchers (experiment.py) create it to
/// collect the process's output before starting it. `agent_files_allowed`: see RunOptions.
void check_out_dir(const std::string& dir, bool force, bool agent_files_allowed = false);

int exit_code_for(MissionStatus s);

/// Loads the scenario file, applies --seed and --set overrides; throws ConfigError.
MissionConfig load_with_overrides(const std::string& path, const std::vector<std::string>& sets,
                                  const std::string& seed);

/// runs/<name>-seed<seed>-<UTC timestamp> when no --out is given.
std::string default_run_dir(const MissionConfig& cfg);

}  // namespace swarm

/// CLI11_PARSE, but a parse error exits with kExitBadInput (2), not CLI11's own codes.
#define CLI11_PARSE_OR_BAD_INPUT(app, argc, argv)                   \
  do {                                                              \
    try {                                                           \
      (app).parse((argc), (argv));                                  \
    } catch (const CLI::ParseError& e) {                            \
      return (app).exit(e) == 0 ? 0 : ::swarm::kExitBadInput;       \
    }                                                               \
  } while (0)
