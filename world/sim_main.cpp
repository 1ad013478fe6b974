// swarm-sim: the embedded engine. One World and N Agents in one process, the same
// classes the distributed system runs, writing the same run folder.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <unistd.h>

#include "engine.hpp"
#include "recorder.hpp"
#include "run_options.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  swarm::tune_allocator();
  CLI::App app{"swarm-sim: run a cooperative search mission in one process (embedded engine)"};
  std::string scenario;
  std::string out_dir;
  std::vector<std::string> sets;
  long long seed = -1;
  bool quiet = false;
  app.add_option("scenario", scenario, "scenario YAML file (see launch/scenarios/)")->required()->check(CLI::ExistingFile);
  app.add_option("--out,-o", out_dir, "run folder (default runs/<name>-seed<seed>-<time>)");
  app.add_option("--seed", seed, "override the scenario's seed")->check(CLI::NonNegativeNumber);
  app.add_option("--set", sets, "override a config key, e.g. --set sensor.p_detect=0.7 (repeatable)");
  app.add_flag("--quiet,-q", quiet, "no progress line and no summary table");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : swarm::kExitBadInput;
  }

  swarm::MissionConfig cfg;
  try {
    cfg = swarm::load_with_overrides(scenario, sets, seed);
  } catch (const swarm::ConfigError& e) {
    std::cerr << "swarm-sim: " << e.what() << "\n";
    return swarm::kExitBadInput;
  }
  if (out_dir.empty()) out_dir = swarm::default_run_dir(cfg);

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    swarm::EmbeddedEngine engine(cfg);
    swarm::RunRecorder recorder(out_dir, engine.world().config(), engine.world().resolved());
    const bool tty = isatty(STDERR_FILENO);
    const auto t0 = std::chrono::steady_clock::now();
    auto progress = [&](const swarm::StepRecord& rec) {
      if (quiet) return;
      const auto& m = rec.metrics;
      if (!tty && m.step % 200 != 0) return;
      std::fprintf(stderr, "%sstep %6u  t=%7.1fs  uncertainty=%.4f  coverage=%5.1f%%  targets=%d/%zu  lambda2=%.3g%s",
                   tty ? "\r" : "", m.step, m.t, m.avg_uncertainty, 100 * m.coverage, m.targets_confirmed,
                   engine.world().resolved().targets.size(), m.lambda2, tty ? "   " : "\n");
    };
    const auto status = engine.run(&recorder, progress, &g_stop);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    recorder.summary().extra["wall_time_s"] = wall;
    recorder.finish(swarm::to_string(status), engine.world().abort_reason(), engine.world().rejection_counts());
    if (!quiet) {
      if (tty) std::fputc('\n', stderr);
      std::cout << swarm::summary_table(recorder.summary());
      std::cout << "  wall time         " << wall << " s\n  run folder        " << out_dir << "\n";
    }
    return swarm::exit_code_for(status);
  } catch (const swarm::ConfigError& e) {
    std::cerr << "swarm-sim: " << e.what() << "\n";
    return swarm::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "swarm-sim: error: " << e.what() << "\n";
    return swarm::kExitFailure;
  }
}
