// libFuzzer target: a scenario file's text -> load_mission_yaml (strict reading and
// validation). Expected outcomes: a config or a ConfigError; anything else escaping is a
// finding. A loaded config must also survive its own round trip (to_yaml, then load).
#include <cstdint>
#include <cstdlib>
#include <string>

#include "swarm/config.hpp"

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
