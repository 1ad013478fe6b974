#include "run_options.hpp"

#include <malloc.h>

#include <ctime>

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

void tune_allocator() {
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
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
