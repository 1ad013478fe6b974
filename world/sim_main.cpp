// swarm-sim: the embedded engine. One World and N Agents in one process, the same
// classes the distributed system runs, writing the same run folder.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>

#include "engine.hpp"
#include "process.hpp"
#include "recorder.hpp"
#include "run_options.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  swarm::RunOptions opt;
  CLI::App app{"swarm-sim: run a cooperative search mission in one process (embedded engine)"};
  swarm::add_run_options(app, opt, "swarm-sim");
  CLI11_PARSE_OR_BAD_INPUT(app, argc, argv);

  swarm::MissionConfig cfg;
  try {
    cfg = swarm::resolve_run_options(opt);
  } catch (const swarm::ConfigError& e) {
    std::cerr << "swarm-sim: " << e.what() << "\n";
    return swarm::kExitBadInput;
  }
  if (opt.check) return swarm::kExitComplete;
  swarm::tune_allocator();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    swarm::EmbeddedEngine engine(cfg);
    swarm::RunRecorder recorder(opt.out_dir, engine.world().config(), engine.world().resolved(),
                                swarm::make_provenance(engine.world().config()));
    swarm::ProgressLine progress(opt.quiet, engine.world().resolved().targets.size());
    const double pace = cfg.runtime.realtime ? std::max(cfg.time.dt_s, opt.pace_s) : opt.pace_s;
    const auto t0 = std::chrono::steady_clock::now();
    auto next = t0;
    auto on_step = [&](const swarm::StepRecord& rec) {
      progress.update(rec.metrics);
      if (pace <= 0) return;
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(pace));
      std::this_thread::sleep_until(next);
    };
    const auto status = engine.run(&recorder, on_step, &g_stop);
    progress.finish();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    recorder.summary().extra["wall_time_s"] = wall;
    recorder.finish(swarm::to_string(status), engine.world().abort_reason(), engine.world().rejection_counts());
    if (!opt.quiet) swarm::print_summary(recorder.summary(), wall, opt.out_dir);
    return swarm::exit_code_for(status);
  } catch (const swarm::ConfigError& e) {
    std::cerr << "swarm-sim: " << e.what() << "\n";
    return swarm::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "swarm-sim: error: " << e.what() << "\n";
    return swarm::kExitFailure;
  }
}
