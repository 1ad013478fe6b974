// swarm_bench_encodings: bytes per share of every share encoding (comm.encoding.kind) in
// Scenario 1 at 50 x 50 and 100 x 100 cells, from whole missions of the embedded engine
// (wire_bytes of every share offered on a link, LinkStat.bytes_sent / attempted), with the
// mission time and the mean deviation (35) of the same run. Writes OUT.json (machine
// readable) and OUT.md (the table of docs/PERFORMANCE.md).
//
//   swarm_bench_encodings OUT.md [--set KEY=VALUE]...
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "engine.hpp"
#include "swarm/config.hpp"

namespace {

struct Row {
  std::string encoding, fusion;
  int cells_x = 0;
  std::uint64_t shares = 0, bytes = 0, max_bytes = 0;
  double mission_time_s = 0, deviation_mean = 0, wall_s = 0;
  std::string status;
};

Row measure(swarm::MissionConfig cfg) {
  Row r;
  r.encoding = swarm::to_string(cfg.comm.encoding.kind);
  r.fusion = swarm::to_string(cfg.maps.fusion);
  r.cells_x = cfg.grid.cells_x;
  const auto t0 = std::chrono::steady_clock::now();
  swarm::EmbeddedEngine engine(cfg);
  double deviation_sum = 0;
  std::uint64_t steps = 0;
  const auto status = engine.run(nullptr, [&](const swarm::StepRecord& rec) {
    for (const auto& ls : rec.link_stats) {
      r.shares += ls.attempted;
      r.bytes += ls.bytes_sent;
      if (ls.attempted) r.max_bytes = std::max<std::uint64_t>(r.max_bytes, ls.bytes_sent / ls.attempted);
    }
    deviation_sum += rec.metrics.deviation;
    ++steps;
    r.mission_time_s = rec.metrics.t;
  });
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.deviation_mean = steps ? deviation_sum / steps : 0;
  r.status = swarm::to_string(status);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: swarm_bench_encodings OUT.md [--set KEY=VALUE]...\n";
    return 2;
  }
  const std::string out_md = argv[1];
  std::string out_json = out_md.size() > 3 && out_md.substr(out_md.size() - 3) == ".md"
                             ? out_md.substr(0, out_md.size() - 3) + ".json"
                             : out_md + ".json";
  std::vector<std::string> sets;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--set" && i + 1 < argc) sets.push_back(argv[++i]);
    else {
      std::cerr << "swarm_bench_encodings: unknown argument '" << a << "'\n";
      return 2;
    }
  }
  const swarm::MissionConfig base = swarm::load_mission_file(SWARM_SOURCE_DIR "/launch/scenarios/scenario1.yaml");
  // (kind, fusion): every kind with consensus (13), the scenario's fusion; observations
  // only pairs with evidence, so float32 with evidence is its reference.
  const std::vector<std::pair<const char*, const char*>> pairs = {
      {"float32", "consensus"}, {"int16", "consensus"}, {"int8", "consensus"},  {"delta16", "consensus"},
      {"delta8", "consensus"},  {"float32", "evidence"}, {"delta8", "evidence"}, {"observations", "evidence"}};
  std::vector<Row> rows;
  for (int cells : {50, 100})
    for (const auto& [kind, fusion] : pairs) {
      swarm::MissionConfig cfg = base;
      std::vector<std::string> all = {"grid.cells_x=" + std::to_string(cells), "grid.cells_y=" + std::to_string(cells),
                                      std::string("comm.encoding.kind=") + kind,
                                      std::string("maps.fusion=") + fusion};
      all.insert(all.end(), sets.begin(), sets.end());
      swarm::apply_overrides(cfg, all);
      rows.push_back(measure(cfg));
      const Row& r = rows.back();
      std::fprintf(stderr, "%3dx%-3d %-12s %-9s %8.1f B/share  %s %.1f s\n", cells, cells, kind, fusion,
                   r.shares ? double(r.bytes) / r.shares : 0.0, r.status.c_str(), r.mission_time_s);
    }

  std::ofstream js(out_json);
  js << "{\"scenario\": \"scenario1\", \"sets\": [";
  for (std::size_t i = 0; i < sets.size(); ++i) js << (i ? ", " : "") << '"' << sets[i] << '"';
  js << "], \"rows\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    js << "  {\"cells\": " << r.cells_x << ", \"encoding\": \"" << r.encoding << "\", \"fusion\": \"" << r.fusion
       << "\", \"shares\": " << r.shares << ", \"bytes\": " << r.bytes << ", \"bytes_per_share\": "
       << (r.shares ? double(r.bytes) / r.shares : 0.0) << ", \"max_bytes_per_share\": " << r.max_bytes
       << ", \"status\": \"" << r.status << "\", \"mission_time_s\": " << r.mission_time_s
       << ", \"deviation_mean\": " << r.deviation_mean << ", \"wall_s\": " << r.wall_s << "}"
       << (i + 1 < rows.size() ? ",\n" : "\n");
  }
  js << "]}\n";

  std::ofstream md(out_md);
  md << "| grid | encoding | fusion | bytes/share (mean) | max | float32 / this | mission time (s) | mean deviation (35) |\n"
        "|---|---|---|---:|---:|---:|---:|---:|\n";
  for (const Row& r : rows) {
    double ref = 0;
    for (const Row& f : rows)
      if (f.cells_x == r.cells_x && f.encoding == "float32" && f.fusion == r.fusion && f.shares)
        ref = double(f.bytes) / f.shares;
    const double mean = r.shares ? double(r.bytes) / r.shares : 0.0;
    char line[256];
    std::snprintf(line, sizeof line, "| %dx%d | %s | %s | %.1f | %llu | %.1fx | %.1f%s | %.3g |\n", r.cells_x,
                  r.cells_x, r.encoding.c_str(), r.fusion.c_str(), mean, static_cast<unsigned long long>(r.max_bytes),
                  mean > 0 ? ref / mean : 0.0, r.mission_time_s, r.status == "complete" ? "" : " (step limit)",
                  r.deviation_mean);
    md << line;
  }
  std::cerr << "swarm_bench_encodings: wrote " << out_md << " and " << out_json << "\n";
  return 0;
}
