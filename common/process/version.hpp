// What this build is: the project version, the git revision it was built from (and
// whether the tree had uncommitted changes), the build type and the Fast DDS version
// it was built against. --version of every executable and summary.json's provenance.
#pragma once

#include <string>

namespace swarm {

struct BuildInfo {
  std::string version;          ///< project(VERSION) of CMakeLists.txt
  std::string git_revision;     ///< git describe --always (build time); "unknown" outside git
  bool git_dirty = false;       ///< uncommitted changes to tracked files at build time
  std::string build_type;       ///< CMAKE_BUILD_TYPE
  std::string fastdds_version;  ///< the Fast DDS the build found
};
const BuildInfo& build_info();

/// "<exe> <version> (<revision>[, dirty], <build type>, Fast DDS <v>)": what --version prints.
std::string version_line(const std::string& exe);

}  // namespace swarm
