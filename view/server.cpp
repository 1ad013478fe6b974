#include "server.hpp"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

namespace swarm::view {

namespace {

constexpr const char* kJson = "application/json";

std::int64_t int_param(const httplib::Request& req, const char* name, std::int64_t fallback) {
  if (!req.has_param(name)) return fallback;
  const std::string v = req.get_param_value(name);
  std::size_t used = 0;
  const long long x = std::stoll(v, &used);  // std::invalid_argument / out_of_range: 400 below
  if (used != v.size()) throw std::invalid_argument(std::string(name) + "='" + v + "': not an integer");
  return x;
}

void bad_request(httplib::Response& res, const std::string& why) {
  res.status = 400;
  res.set_content(nlohmann::json{{"error", why}}.dump(), kJson);
}

}  // namespace

ViewServer::ViewServer(ViewFeed& feed) : feed_(feed), http_(std::make_unique<httplib::Server>()) {
  auto& s = *http_;
  // SO_REUSEADDR only: httplib's default SO_REUSEPORT would let a second server share a
  // port in use instead of failing (and split the page's requests between them).
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  s.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_content(kPage, "text/html; charset=utf-8"); });
  s.Get("/api/info", [this](const httplib::Request&, httplib::Response& res) { res.set_content(feed_.info_json(), kJson); });
  s.Get("/api/step", [this](const httplib::Request& req, httplib::Response& res) {
    try {
      const auto k = int_param(req, "k", -1);
      const auto uav = static_cast<int>(int_param(req, "uav", 1));
      const std::string name = req.has_param("layer") ? req.get_param_value("layer") : "probability";
      const auto layer = layer_named(name);
      if (!layer) return bad_request(res, "layer '" + name + "': one of probability, uncertainty, pheromone, revisit");
      if (uav < 1 || uav > feed_.info().team_size)
        return bad_request(res, "uav " + std::to_string(uav) + ": ids are 1.." + std::to_string(feed_.info().team_size));
      auto out = feed_.step_json(k, uav, *layer);
      if (!out) {
        res.status = 404;
        res.set_content("{\"error\":\"no step yet\"}", kJson);
        return;
      }
      res.set_content(*out, kJson);
    } catch (const std::exception& e) {
      bad_request(res, e.what());
    }
  });
  s.Get("/api/metrics", [this](const httplib::Request& req, httplib::Response& res) {
    try {
      res.set_content(feed_.metrics_json(int_param(req, "from", 0)), kJson);
    } catch (const std::exception& e) {
      bad_request(res, e.what());
    }
  });
  // Replay controls: action = play | pause | step (by = +-n) | seek (k) | speed (speed).
  s.Post("/api/control", [this](const httplib::Request& req, httplib::Response& res) {
    try {
      const std::string action = req.has_param("action") ? req.get_param_value("action") : "";
      if (action == "play") feed_.play(true);
      else if (action == "pause") feed_.play(false);
      else if (action == "step") { feed_.play(false); feed_.step_by(static_cast<int>(int_param(req, "by", 1))); }
      else if (action == "seek") { feed_.play(false); feed_.seek(int_param(req, "k", 0)); }
      else if (action == "speed") feed_.set_speed(std::stod(req.get_param_value("speed")));
      else return bad_request(res, "action '" + action + "': one of play, pause, step, seek, speed");
      res.set_content(feed_.info_json(), kJson);
    } catch (const std::exception& e) {
      bad_request(res, e.what());
    }
  });
}

ViewServer::~ViewServer() { stop(); }

int ViewServer::start(const std::string& host, int port) {
  int bound = port;
  if (port == 0) bound = http_->bind_to_any_port(host);
  else if (!http_->bind_to_port(host, port)) bound = -1;
  if (bound <= 0)
    throw BindError("cannot listen on " + host + ":" + std::to_string(port) +
                    " (in use, or not an address of this host): choose another with --view-port/--port");
  url_ = "http://" + host + ":" + std::to_string(bound) + "/";
  thread_ = std::thread([this] { http_->listen_after_bind(); });
  return bound;
}

void ViewServer::stop() {
  if (http_) http_->stop();
  if (thread_.joinable()) thread_.join();
}

ReplayClock::ReplayClock(ViewFeed& feed, std::function<void(std::int64_t)> on_step)
    : feed_(feed), on_step_(std::move(on_step)), thread_([this] { run(); }) {}

ReplayClock::~ReplayClock() { stop(); }

void ReplayClock::stop() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void ReplayClock::run() {
  using clock = std::chrono::steady_clock;
  const double dt = feed_.info().dt_s;
  std::int64_t seen = -1;
  double t_rec = 0;  // recorded time of the cursor
  auto last = clock::now();
  while (!stop_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    const auto now = clock::now();
    const double wall = std::chrono::duration<double>(now - last).count();
    last = now;
    auto pb = feed_.playback();
    if (pb.cursor != seen) {
      t_rec = static_cast<double>(pb.cursor) * dt;  // moved by a seek or step
      // Reported before the clock moves on: a late first tick (a loaded machine) must
      // not skip the step playing starts from.
      if (pb.cursor >= 0) {
        seen = pb.cursor;
        if (on_step_) on_step_(seen);
      }
    }
    if (pb.playing && pb.cursor >= 0) {
      t_rec += wall * pb.speed;
      if (!feed_.advance_to_time(t_rec)) feed_.play(false);  // the end: stay on the last step
      pb = feed_.playback();
    }
    if (pb.cursor != seen && pb.cursor >= 0) {
      seen = pb.cursor;
      if (on_step_) on_step_(seen);
    }
  }
}

void write_url_file(const std::string& path, const std::string& url, int port) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    f << nlohmann::json{{"url", url}, {"port", port}}.dump() << "\n";
    if (!f) throw std::runtime_error("cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot rename " + tmp + " to " + path);
}

}  // namespace swarm::view
