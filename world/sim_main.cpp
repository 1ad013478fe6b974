// swarm-sim: the embedded engine. One World and N Agents in one process, the same
// classes the distributed system runs, writing the same run folder.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <thread>

#include "engine.hpp"
#include "process.hpp"
#include "recorder.hpp"
#include "server.hpp"
#include "view_recorder.hpp"
#include "run_options.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

/// --dump-maps K:FILE (for the recording test, docs/RECORDING.md): every agent's maps
/// after step K, read from the Agent objects (not from the world's telemetry, which the
/// recording is made of), as little-endian float32, per agent 1..N and per layer of
/// recording.maps, one value per cell in storage-index order. p and eta are taken from
/// the Q the agent sends (float), as the recording documents.
void dump_maps(swarm::EmbeddedEngine& engine, const std::string& file) {
  const auto& cfg = engine.world().config();
  std::vector<float> out;
  for (int id = 1; id <= engine.team_size(); ++id) {
    const auto& a = engine.agent(id);
    for (auto layer : cfg.recording.maps)
      for (std::size_t c = 0; c < a.q().size(); ++c) {
        const float q = static_cast<float>(a.q()[c]);
        switch (layer) {
          case swarm::MapLayer::Probability: out.push_back(static_cast<float>(swarm::probability_from_log_odds(q))); break;
          case swarm::MapLayer::Uncertainty: out.push_back(static_cast<float>(swarm::uncertainty(q, cfg.maps.k_eta))); break;
          case swarm::MapLayer::Pheromone: out.push_back(static_cast<float>(a.pheromone()[c])); break;
          case swarm::MapLayer::Revisit: out.push_back(static_cast<float>(a.release()[c])); break;
        }
      }
  }
  std::ofstream f(file, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size() * sizeof(float)));
  if (!f) throw std::runtime_error("cannot write " + file);
}
}  // namespace

int main(int argc, char** argv) {
  swarm::RunOptions opt;
  CLI::App app{"swarm-sim: run a cooperative search mission in one process (embedded engine)"};
  swarm::add_run_options(app, opt, "swarm-sim");
  std::string dump_spec;
  int view_port = -1;
  app.add_option("--view-port", view_port,
                 "serve the live view of the run on http://127.0.0.1:PORT/ (0: any free port), and keep serving "
                 "after the mission until Ctrl-C (docs/VIEW.md)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--dump-maps", dump_spec, "K:FILE: write every agent's maps after step K to FILE (tests)")
      ->group("");  // test-only: not in --help
  CLI11_PARSE_OR_BAD_INPUT(app, argc, argv);
  long dump_step = -1;
  std::string dump_file;
  if (!dump_spec.empty()) {
    const auto colon = dump_spec.find(':');
    try {
      dump_step = colon == std::string::npos ? -1 : std::stol(dump_spec.substr(0, colon));
    } catch (const std::exception&) {
    }
    if (dump_step < 0 || colon + 1 >= dump_spec.size()) {
      std::cerr << "swarm-sim: --dump-maps '" << dump_spec << "': expected STEP:FILE\n";
      return swarm::kExitBadInput;
    }
    dump_file = dump_spec.substr(colon + 1);
  }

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
    // --view-port: the engine's frames, encoded as recording.mcap has them, feed the page.
    std::unique_ptr<swarm::view::ViewFeed> feed;
    std::unique_ptr<swarm::view::ViewRecorder> view_rec;
    std::unique_ptr<swarm::view::ViewServer> server;
    if (view_port >= 0) {
      if (!cfg.recording.enabled) {
        std::cerr << "swarm-sim: --view-port needs recording.enabled=true (the view shows the recorded frames)\n";
        return swarm::kExitBadInput;
      }
      feed = std::make_unique<swarm::view::ViewFeed>(
          swarm::view::view_info(engine.world().config(), "live", "swarm-sim " + opt.out_dir), 300);
      view_rec = std::make_unique<swarm::view::ViewRecorder>(*feed, swarm::view::record_layout(engine.world().config()));
      engine.world().record_frames(true);  // frames for the view even when no file sink asks
      server = std::make_unique<swarm::view::ViewServer>(*feed);
      try {
        server->start("127.0.0.1", view_port);
      } catch (const swarm::view::BindError& e) {
        std::cerr << "swarm-sim: error: " << e.what() << "\n";
        return swarm::kExitFailure;
      }
      std::cerr << "swarm-sim: live view at " << server->url() << "\n";
    }
    auto on_step = [&](const swarm::StepRecord& rec) {
      progress.update(rec.metrics);
      if (view_rec && rec.frame) {
        swarm::RecordFrame f = *rec.frame;
        f.metrics_json = swarm::metrics_json(rec.metrics);
        f.link_stats_json = swarm::link_stats_json(rec.link_stats);
        view_rec->write(f);
      }
      if (static_cast<long>(rec.metrics.step) == dump_step) dump_maps(engine, dump_file);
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
    if (server) {  // the finished run stays on the page until Ctrl-C
      view_rec->close();
      std::cerr << "swarm-sim: the run is finished; the view stays at " << server->url() << " until Ctrl-C\n";
      while (!g_stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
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
