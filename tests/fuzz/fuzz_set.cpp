// libFuzzer target: --set overrides. Each line of the input is one KEY=VALUE; the lines
// are applied together to the default mission (apply_overrides: strict reading, then
// validation). Expected outcomes: the new config or a ConfigError that leaves the config
// as it was; anything else escaping is a finding.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "swarm/config.hpp"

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
