#include "options.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>

#include "discovery.hpp"
#include "participant.hpp"
#include "security.hpp"
#include "swarm/protocol.hpp"

namespace swarm::dds {

void add_dds_options(CLI::App& app, DdsOptions& opt, const std::string& world_id_help, const std::string& wait_help) {
  app.add_option("--domain", opt.domain_cli, "DDS domain id 0..232 (default $SWARM_DOMAIN_ID or 42)");
  app.add_option("--world-id", opt.world_id, world_id_help);
  app.add_option("--wait-timeout", opt.wait_s, wait_help)->check(CLI::PositiveNumber);
  app.add_option("--secure", opt.secure_dir,
                 "DDS Security: authenticate, encrypt and access-control with this process's credentials in DIR "
                 "(made by `swarm keys DIR --agents N`; default $SWARM_SECURE_DIR, else plain DDS; docs/DEPLOYMENT.md)");
  app.add_option("--discovery", opt.discovery,
                 "how participants find each other: simple (multicast, any network), peers (the world as the only "
                 "initial peer on loopback, multicast off) or server (the world as discovery server on loopback); "
                 "default $SWARM_DISCOVERY, else simple (docs/DEPLOYMENT.md \"Discovery\")");
}

int resolve_dds_options(const DdsOptions& opt, const std::string& process_name) {
  const int domain = resolve_domain(opt.domain_cli);
  if (!opt.world_id.empty()) require_world_id("--world-id", opt.world_id);
  std::string dir = opt.secure_dir;
  if (const char* env = std::getenv("SWARM_SECURE_DIR"); dir.empty() && env) dir = env;  // containers
  if (!dir.empty()) use_credentials(load_credentials(dir, process_name));
  std::string source = "--discovery", value = opt.discovery;
  if (const char* env = std::getenv("SWARM_DISCOVERY"); value.empty() && env && *env) source = "SWARM_DISCOVERY", value = env;
  const bool world = process_name == "world";
  int id = world ? 0 : -1;
  if (process_name.rfind("agent-", 0) == 0) id = std::atoi(process_name.c_str() + 6);
  use_discovery(value.empty() ? DiscoveryMode::Simple : parse_discovery(source, value), world, id);
  return domain;
}

}  // namespace swarm::dds
