// Seed corpus writing shared by every fuzz target (fuzz_records.hpp adds the CDR targets'
// real mission): SWARM_FUZZ_WRITE_SEEDS=DIR makes a target write its seeds into DIR and
// exit, so every committed seed is reproducible from today's code and config.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm::fuzz {

inline void write_seed(const std::string& dir, const std::string& name, const std::string& bytes) {
  std::ofstream f(dir + "/" + name, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!f) throw std::runtime_error("cannot write " + dir + "/" + name);
}

inline void write_seed(const std::string& dir, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  write_seed(dir, name, std::string(bytes.begin(), bytes.end()));
}

/// For LLVMFuzzerInitialize: with SWARM_FUZZ_WRITE_SEEDS=DIR, writes the target's seed
/// corpus into DIR and exits; otherwise nothing.
inline void write_seeds_if_asked(void (*write_seeds)(const std::string& dir)) {
  if (const char* dir = std::getenv("SWARM_FUZZ_WRITE_SEEDS")) {
    write_seeds(dir);
    std::exit(0);
  }
}

}  // namespace swarm::fuzz
