#include "run_options.hpp"

#include <ctime>
#include <filesystem>
#include <regex>

#include <CLI/CLI.hpp>

#include <fmt/format.h>

#include "version.hpp"

namespace swarm {

int exit_code_for(MissionStatus s) {
  switch (s) {
    case MissionStatus::Complete: return kExitComplete;
    case MissionStatus::StepLimit: return kExitStepLimit;
    case MissionStatus::Aborted: return kExitInterrupted;
    case MissionStatus::Running: return kExitFailure;
  }
  return kExitFailure;
}

MissionConfig load_with_overrides(const std::string& path, const std::vector<std::string>& sets,
                                  const std::string& seed) {
  MissionConfig cfg = load_mission_file(path);
  std::vector<std::string> all = sets;
  if (!seed.empty()) {
    // The whole range of the generator's seed (uint64), read by the config's own rule:
    // 18446744073709551616 is an error, not a clamp.
    if (seed.find_first_not_of("0123456789") != std::string::npos)
      throw ConfigError("--seed '" + seed + "': expected an integer in [0, 18446744073709551615]");
    all.insert(all.begin(), "seed=" + seed);
  }
  if (!all.empty()) apply_overrides(cfg, all);
  return cfg;
}

void add_run_options(CLI::App& app, RunOptions& opt, const std::string& exe) {
  app.set_version_flag("--version", version_line(exe),
                       "print the version, git revision, build type and Fast DDS version, and exit");
  app.add_option("scenario", opt.scenario, "scenario YAML file (see launch/scenarios/)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out,-o", opt.out_dir, "run folder (default runs/<name>-seed<seed>-<time>)");
  app.add_option("--seed", opt.seed, "override the scenario's seed, an integer in [0, 2^64 - 1]");
  app.add_option("--set", opt.sets, "override a config key, e.g. --set sensor.p_detect=0.7 (repeatable)");
  app.add_flag("--realtime", opt.realtime, "pace steps at time.dt_s of wall clock (runtime.realtime=true)");
  app.add_option("--pace", opt.pace_s, "start a step every S seconds of wall clock (0: as fast as possible); the "
                 "result does not depend on it")->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet,-q", opt.quiet, "no progress line and no summary table");
  app.add_flag("--force", opt.force, "write into the --out folder even when it already holds files");
  app.add_flag("--check", opt.check, "only load and validate the scenario with every override: print nothing, exit 0 "
               "when valid, 2 (with the message) when not; nothing is written");
}

MissionConfig resolve_run_options(RunOptions& opt) {
  MissionConfig cfg = load_with_overrides(opt.scenario, opt.sets, opt.seed);
  if (opt.realtime) apply_override(cfg, "runtime.realtime=true");
  if (opt.out_dir.empty()) opt.out_dir = default_run_dir(cfg);
  if (!opt.check) check_out_dir(opt.out_dir, opt.force, opt.agent_files_allowed);
  return cfg;
}

void check_out_dir(const std::string& dir, bool force, bool agent_files_allowed) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(dir);
  if (!fs::exists(p, ec)) return;
  if (!fs::is_directory(p, ec)) throw ConfigError("--out " + dir + ": exists and is not a folder; choose another");
  if (force) return;
  static const std::regex agent_file(R"(agent-[0-9]+\.(log|stderr|stats\.json))");
  for (const auto& entry : fs::directory_iterator(p, ec)) {
    const std::string name = entry.path().filename().string();
    if (agent_files_allowed && std::regex_match(name, agent_file)) continue;
    throw ConfigError("--out " + dir + ": the folder is not empty (it holds " + entry.path().filename().string() +
                      "); pass --force to write into it anyway, or choose another folder");
  }
  if (ec) throw ConfigError("--out " + dir + ": cannot read the folder: " + ec.message());
}

std::string default_run_dir(const MissionConfig& cfg) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  return fmt::format("runs/{}-seed{}-{}", cfg.name, cfg.seed, stamp);
}

}  // namespace swarm
