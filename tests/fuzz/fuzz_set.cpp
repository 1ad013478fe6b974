// libFuzzer target: --set overrides. Each line of the input is one KEY=VALUE; the lines
// are applied together to the default mission (apply_overrides: strict reading, then
// validation). Expected outcomes: the new config or a ConfigError that leaves the config
// as it was; anything else escaping is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "fuzz_seeds.hpp"
#include "swarm/config.hpp"

namespace {

void set_flow(YAML::Node node) {
  node.SetStyle(YAML::EmitterStyle::Flow);
  if (node.IsSequence())
    for (auto child : node) set_flow(child);
  else if (node.IsMap())
    for (auto kv : node) set_flow(kv.second);
}

// KEY=VALUE for every leaf of `node` (a mapping), a list as one flow-style value, as
// --set takes them (docs/CONFIG.md "Overrides").
void flatten(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& kv : node) {
    const std::string key = prefix + kv.first.as<std::string>();
    if (kv.second.IsMap()) {
      flatten(kv.second, key + ".", out);
    } else {
      YAML::Node value = YAML::Clone(kv.second);
      set_flow(value);
      YAML::Emitter e;
      e << value;
      out.push_back(key + "=" + e.c_str());
    }
  }
}

// Seeds: one line per key of Scenario 1 as to_yaml writes it (so every key of today's
// config), each checked to apply alone, plus a few combinations of keys that depend on
// each other. A refused seed would only test the refusal: the writer fails instead.
void write_seeds(const std::string& dir) {
  const auto scenario1 = swarm::load_mission_file(std::string(SWARM_SCENARIO_DIR) + "/scenario1.yaml");
  std::vector<std::string> lines;
  flatten(YAML::Load(swarm::to_yaml(scenario1)), "", lines);
  auto put = [&](const std::string& name, const std::vector<std::string>& sets) {
    for (const auto& s : sets)
      if (s.find('\n') != std::string::npos) throw std::runtime_error("seed line with a newline: " + s);
    swarm::MissionConfig cfg;
    swarm::apply_overrides(cfg, sets);  // throws: the writer fails
    std::string text;
    for (const auto& s : sets) text += s + "\n";
    swarm::fuzz::write_seed(dir, name, text);
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "key%03zu", i);
    put(name, {lines[i]});
  }
  put("seed_and_runtime", {"seed=18446744073709551615", "runtime.step_timeout_s=0.25", "runtime.lost_after=3"});
  put("targets_table", {"targets.count=2", "targets.cells=[{m: 3, n: 4}, {m: 5, n: 6}]"});
  put("team_resize", {"team.size=5", "team.placement=random"});
  put("encoding_delta", {"comm.encoding.kind=delta8", "comm.encoding.keyframe_every=7", "maps.fusion=evidence"});
  put("radio_preset", {"comm.radio=esp_now", "comm.range_m=1000", "comm.loss_prob=0.2", "comm.delay_steps=2"});
  put("recording", {"recording.every_steps=3", "time.max_steps=120"});
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  swarm::fuzz::write_seeds_if_asked(write_seeds);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) sets.push_back(line);
  swarm::MissionConfig cfg;
  const std::string before = swarm::to_yaml(cfg);
  try {
    swarm::apply_overrides(cfg, sets);
  } catch (const swarm::ConfigError&) {
    if (swarm::to_yaml(cfg) != before) std::abort();  // all or nothing
    return 0;
  }
  const std::string yaml = swarm::to_yaml(cfg);
  if (swarm::to_yaml(swarm::load_mission_yaml(yaml, "round trip")) != yaml) std::abort();
  return 0;
}
