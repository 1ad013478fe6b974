// SIGINT/SIGTERM handling for the DDS executables without work in a signal handler:
// the constructor blocks the signals in the calling thread (so in every thread started
// later, including the Fast DDS threads: construct it before the first participant) and
// a watcher thread receives them with sigwait and calls `on_signal` in normal context.
// A second signal while stopping ends the process at once with exit code 130.
#pragma once

#include <functional>
#include <thread>

namespace swarm::dds {

class SignalWatcher {
 public:
  explicit SignalWatcher(std::function<void(int)> on_signal);
  ~SignalWatcher();
  SignalWatcher(const SignalWatcher&) = delete;
  SignalWatcher& operator=(const SignalWatcher&) = delete;

  /// The callback to use from now on (the object to stop may be created later).
  void set_handler(std::function<void(int)> on_signal);

 private:
  std::function<void(int)> on_signal_;
  std::thread thread_;
};

}  // namespace swarm::dds
