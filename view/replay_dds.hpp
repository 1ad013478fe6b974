// `swarm-view --replay DIR --dds` (docs/VIEW.md "Replay onto DDS"): the DDS shell that
// plays a run folder's recording.mcap onto a domain as a world would publish it live.
// replay_source.hpp turns the messages into the plain structs; this only reads the file,
// creates the writers and publishes.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace swarm::view {

struct ReplayDdsOptions {
  std::filesystem::path dir;      ///< the run folder
  int domain = -1;                ///< -1: $SWARM_DOMAIN_ID, else 42
  std::string world_id;           ///< empty: a fresh "replay-..." id
  double speed = 1;               ///< recorded seconds per second; 0: as fast as possible
  int wait_observers = 0;         ///< before the first step, wait for this many ground-truth readers
  double wait_timeout_s = 60;
  bool quiet = false;
};

/// Plays the recording; returns the exit code (0 played to the end, 2 bad input, 1 DDS
/// failure, 130 stopped). `sleep_until(t)` waits until now_s() >= t and returns false
/// when the process was asked to stop (SIGINT/SIGTERM).
int replay_onto_dds(const ReplayDdsOptions& opt, const std::function<bool(double)>& sleep_until);

}  // namespace swarm::view
