#include "version.hpp"

#include "swarm/version.hpp"  // generated: SWARM_GIT_REVISION, SWARM_GIT_DIRTY

namespace swarm {

const BuildInfo& build_info() {
  static const BuildInfo info{SWARM_VERSION, SWARM_GIT_REVISION, SWARM_GIT_DIRTY != 0, SWARM_BUILD_TYPE,
                              SWARM_FASTDDS_VERSION};
  return info;
}

std::string version_line(const std::string& exe) {
  const auto& b = build_info();
  return exe + " " + b.version + " (" + b.git_revision + (b.git_dirty ? ", dirty" : "") + ", " +
         (b.build_type.empty() ? std::string("no build type") : b.build_type) + ", Fast DDS " + b.fastdds_version + ")";
}

}  // namespace swarm
