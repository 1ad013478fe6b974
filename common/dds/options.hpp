// The command-line options every DDS process shares (swarm-world, swarm-agent): the
// domain, the world id, how long to wait for the other side and the DDS Security
// credentials. One meaning, one check.
#pragma once

#include <string>

namespace CLI {
class App;
}

namespace swarm::dds {

struct DdsOptions {
  int domain_cli = -1;   ///< --domain; -1: $SWARM_DOMAIN_ID, else 42
  std::string world_id;  ///< --world-id; "" allowed (the caller decides what that means)
  double wait_s = 60;    ///< --wait-timeout
  std::string secure_dir;  ///< --secure DIR: a `swarm keys` folder; "": $SWARM_SECURE_DIR, else plain DDS
  std::string discovery;   ///< --discovery simple|peers|server; "": $SWARM_DISCOVERY, else simple (discovery.hpp)
};

/// Adds --domain, --world-id, --wait-timeout (default: opt.wait_s), --secure and --discovery with the
/// given help.
void add_dds_options(CLI::App& app, DdsOptions& opt, const std::string& world_id_help, const std::string& wait_help);

/// The domain id; throws std::invalid_argument naming the option and the rule for a bad
/// domain or a non-empty world id that is not 1..64 of [A-Za-z0-9._-]. With --secure
/// (or $SWARM_SECURE_DIR),
/// checks the credentials of `process_name` (world, agent-<id>, observer) in that folder
/// (CredentialError naming the file) and makes every participant of this process use them.
/// The discovery (--discovery, else $SWARM_DISCOVERY, else simple) becomes the process's,
/// the process `world` being the hub of peers/server discovery.
int resolve_dds_options(const DdsOptions& opt, const std::string& process_name);

}  // namespace swarm::dds
