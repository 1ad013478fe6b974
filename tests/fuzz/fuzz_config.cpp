// libFuzzer target: a scenario file's text -> load_mission_yaml (strict reading and
// validation). Expected outcomes: a config or a ConfigError; anything else escaping is a
// finding. A loaded config must also survive its own round trip (to_yaml, then load).
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz_seeds.hpp"
#include "swarm/config.hpp"

namespace {

std::string read_text(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Seeds: every scenario file of the repository (launch/scenarios, the integration tests'
// radio scenarios), the full default mission as to_yaml writes it (every key of today's
// config), and three hand-written inputs (two small valid ones, one hostile radio block).
// Each seed but the hostile one must load: a refused seed would only test the refusal.
void write_seeds(const std::string& dir) {
  auto put = [&](const std::string& name, const std::string& text, bool must_load) {
    if (must_load) swarm::load_mission_yaml(text, name);  // throws: the writer fails
    swarm::fuzz::write_seed(dir, name, text);
  };
  for (const char* folder : {SWARM_SCENARIO_DIR, SWARM_TEST_SCENARIO_DIR})
    for (const auto& e : std::filesystem::directory_iterator(folder))
      if (e.path().extension() == ".yaml") put(e.path().stem().string(), read_text(e.path()), true);
  put("default_full", swarm::to_yaml(swarm::MissionConfig{}), true);
  put("minimal", "name: x\nseed: 3\n", true);
  put("nested", "grid: {cells_x: 10, cells_y: 12}\nteam: {size: 2, placement: random}\n"
                "targets: {count: 1, placement: random}\n", true);
  put("radio_hostile",
      "comm:\n  radio: lora_sf7\n  link: {model: log_distance, ge_p: 1.5, pairs: [{src: 1, dst: 1}]}\n"
      "  events:\n    - {type: partition, start_s: 5, end_s: 1e9, groups: [[1, 99], [1]]}\n"
      "    - {type: cut, links: [[1], [2, 2, 2]], radius_m: -1}\n"
      "    - {type: jam, shape: rect, x_min_m: 5, x_max_m: -5, loss_prob: nan}\n", false);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  swarm::fuzz::write_seeds_if_asked(write_seeds);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  swarm::MissionConfig cfg;
  try {
    cfg = swarm::load_mission_yaml(text, "fuzz.yaml");
  } catch (const swarm::ConfigError&) {
    return 0;
  }
  const std::string yaml = swarm::to_yaml(cfg);
  const std::string again = swarm::to_yaml(swarm::load_mission_yaml(yaml, "round trip"));
  if (again != yaml) std::abort();  // load(to_yaml(c)) must equal c
  return 0;
}
