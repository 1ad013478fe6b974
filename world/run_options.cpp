#include "run_options.hpp"

#include <ctime>

#include <CLI/CLI.hpp>

#include <fmt/format.h>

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

MissionConfig load_with_overrides(const std::string& path, const std::vector<std::string>& sets, long long seed) {
  MissionConfig cfg = load_mission_file(path);
  std::vector<std::string> all = sets;
  if (seed >= 0) all.insert(all.begin(), "seed=" + std::to_string(seed));
  if (!all.empty()) apply_overrides(cfg, all);
  return cfg;
}

void add_run_options(CLI::App& app, RunOptions& opt) {
  app.add_option("scenario", opt.scenario, "scenario YAML file (see launch/scenarios/)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out,-o", opt.out_dir, "run folder (default runs/<name>-seed<seed>-<time>)");
  app.add_option("--seed", opt.seed, "override the scenario's seed")->check(CLI::NonNegativeNumber);
  app.add_option("--set", opt.sets, "override a config key, e.g. --set sensor.p_detect=0.7 (repeatable)");
  app.add_flag("--realtime", opt.realtime, "pace steps at time.dt_s of wall clock (runtime.realtime=true)");
  app.add_option("--pace", opt.pace_s, "start a step every S seconds of wall clock (0: as fast as possible); the "
                 "result does not depend on it")->check(CLI::NonNegativeNumber);
  app.add_flag("--quiet,-q", opt.quiet, "no progress line and no summary table");
}

MissionConfig resolve_run_options(RunOptions& opt) {
  MissionConfig cfg = load_with_overrides(opt.scenario, opt.sets, opt.seed);
  if (opt.realtime) apply_override(cfg, "runtime.realtime=true");
  if (opt.out_dir.empty()) opt.out_dir = default_run_dir(cfg);
  return cfg;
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
