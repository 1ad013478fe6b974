#include "signals.hpp"

#include <csignal>
#include <cstdlib>
#include <mutex>
#include <pthread.h>

namespace swarm::dds {

namespace {
std::mutex g_handler_mutex;

sigset_t watched() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGUSR2);  // internal: ends the watcher
  return set;
}
}  // namespace

SignalWatcher::SignalWatcher(std::function<void(int)> on_signal) : on_signal_(std::move(on_signal)) {
  const sigset_t set = watched();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  // A signal ignored at exec (a background job of a non-interactive shell has SIGINT
  // ignored) would be discarded, not queued for sigwait: restore the default action
  // (harmless while blocked).
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  thread_ = std::thread([this] {
    const sigset_t set = watched();
    int count = 0;
    for (;;) {
      int sig = 0;
      if (sigwait(&set, &sig) != 0) continue;
      if (sig == SIGUSR2) return;
      if (++count > 1) std::_Exit(130);
      std::function<void(int)> handler;
      {
        std::lock_guard<std::mutex> lock(g_handler_mutex);
        handler = on_signal_;
      }
      if (handler) handler(sig);
    }
  });
}

void SignalWatcher::set_handler(std::function<void(int)> on_signal) {
  std::lock_guard<std::mutex> lock(g_handler_mutex);
  on_signal_ = std::move(on_signal);
}

SignalWatcher::~SignalWatcher() {
  pthread_kill(thread_.native_handle(), SIGUSR2);
  thread_.join();
}

}  // namespace swarm::dds
