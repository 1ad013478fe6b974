// The view's HTTP server (cpp-httplib): the embedded page at /, the feed under /api/
// (docs/VIEW.md "HTTP API"). Loopback by default. The replay clock runs here too, so
// pause/step/seek from the page move the one cursor that --dds publishes.
#pragma once

#include <functional>
#include <atomic>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "feed.hpp"

namespace httplib {
class Server;
}

namespace swarm::view {

/// The address cannot be bound (port in use, no such address): a runtime failure.
class BindError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The page (view/page/index.html, embedded at build time).
extern const char* const kPage;

class ViewServer {
 public:
  explicit ViewServer(ViewFeed& feed);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  /// Binds host:port (port 0: a free port) and serves from a thread of its own.
  /// Returns the port. Throws BindError naming the address.
  int start(const std::string& host, int port);
  /// Stops serving (idempotent); the destructor calls it.
  void stop();
  /// http://host:port/
  const std::string& url() const { return url_; }

 private:
  ViewFeed& feed_;
  std::unique_ptr<httplib::Server> http_;
  std::thread thread_;
  std::string url_;
};

/// The replay clock: while the feed's playback is playing, moves its cursor at
/// speed x recorded time, calling `on_step` (from this thread) with every step the
/// cursor reaches, until stop() or the destructor. Pausing freezes it; a seek restarts
/// the clock at the new step.
class ReplayClock {
 public:
  ReplayClock(ViewFeed& feed, std::function<void(std::int64_t step)> on_step);
  ~ReplayClock();
  void stop();

 private:
  void run();
  ViewFeed& feed_;
  std::function<void(std::int64_t)> on_step_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// A JSON file {"url": ..., "port": ...} for scripts (--url-file): written atomically.
void write_url_file(const std::string& path, const std::string& url, int port);

}  // namespace swarm::view
