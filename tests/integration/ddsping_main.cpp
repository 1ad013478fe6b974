// swarm-ddsping (test/benchmark only): DDS round-trip time between two processes with
// the swarm step QoS (swarm_step_writer / swarm_step_reader of swarm_qos.xml: RELIABLE,
// VOLATILE, KEEP_LAST). Samples are MapSample (a sequence<float>), so a 10 KB sample
// is a 50 x 50 map and a 160 KB one a 200 x 200 map.
//
//   swarm-ddsping --domain D --pong &                   # echoes every ping back
//   swarm-ddsping --domain D --ping --bytes 10240 --count 2000
//
// The ping side prints "bytes B count C median_us M p99_us P mean_us A" (one line).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>
#include <vector>

#include "dds/participant.hpp"
#include "dds/signals.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace {
namespace sd = swarm::dds;
namespace idl = swarm::idl;
using Clock = std::chrono::steady_clock;
using Writer = sd::Writer<idl::MapSample, idl::MapSamplePubSubType>;
using Reader = sd::Reader<idl::MapSample, idl::MapSamplePubSubType>;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm-ddsping: DDS round-trip time with the swarm step QoS"};
  int domain = 0, count = 1000, warmup = 50;
  std::size_t bytes = 10240;
  bool ping = false, pong = false;
  double timeout = 60;
  app.add_option("--domain", domain, "DDS domain id")->required();
  app.add_flag("--ping", ping, "measure");
  app.add_flag("--pong", pong, "echo (until SIGINT/SIGTERM or --timeout)");
  app.add_option("--bytes", bytes, "payload bytes per sample (a multiple of 4)");
  app.add_option("--count", count, "round trips measured");
  app.add_option("--warmup", warmup, "round trips before measuring");
  app.add_option("--timeout", timeout, "seconds");
  CLI11_PARSE(app, argc, argv);
  if (ping == pong) {
    std::fprintf(stderr, "swarm-ddsping: give exactly one of --ping, --pong\n");
    return 2;
  }
  sd::SignalWatcher signals(nullptr);
  std::mutex m;
  std::condition_variable cv;
  bool stop = false;
  std::uint32_t got = 0;  // ping side: last step echoed
  auto wake = [&] {
    { std::lock_guard<std::mutex> l(m); }
    cv.notify_all();
  };
  signals.set_handler([&](int) {
    {
      std::lock_guard<std::mutex> l(m);
      stop = true;
    }
    cv.notify_all();
  });
  int rc = 0;
  {
    swarm::MessageBounds bounds;  // MapSample: a map of `bytes`
    bounds.cells = static_cast<std::uint32_t>(bytes / 4);
    sd::Participant node(domain, ping ? "swarm-ddsping" : "swarm-ddspong", 0, bounds);
    Writer w(node, ping ? "swarm_bench/ping" : "swarm_bench/pong", sd::profile::kStepWriter, "", wake);
    std::unique_ptr<Reader> r;
    if (pong) {
      r = std::make_unique<Reader>(node, "swarm_bench/ping", sd::profile::kStepReader, "",
                                   [&w](idl::MapSample&& s, const auto&) { w.write(s); }, wake);
      std::unique_lock<std::mutex> l(m);
      cv.wait_until(l, Clock::now() + std::chrono::duration<double>(timeout), [&] { return stop; });
    } else {
      r = std::make_unique<Reader>(node, "swarm_bench/pong", sd::profile::kStepReader, "",
                                   [&](idl::MapSample&& s, const auto&) {
                                     {
                                       std::lock_guard<std::mutex> l(m);
                                       got = s.step();
                                     }
                                     cv.notify_all();
                                   },
                                   wake);
      const auto t_end = Clock::now() + std::chrono::duration<double>(timeout);
      bool matched;
      {
        std::unique_lock<std::mutex> l(m);
        matched = cv.wait_until(l, t_end, [&] { return stop || (w.matched() > 0 && r->matched() > 0); });
      }
      if (!matched) {
        std::fprintf(stderr, "swarm-ddsping: no pong on domain %d\n", domain);
        rc = 1;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the pong's side matches too
      }
      idl::MapSample s;
      s.q().assign(bytes / 4, 0.5f);
      std::vector<double> us;
      for (int i = 1; rc == 0 && i <= warmup + count; ++i) {
        s.step(static_cast<std::uint32_t>(i));
        const auto t0 = Clock::now();
        w.write(s);
        std::unique_lock<std::mutex> l(m);
        if (!cv.wait_until(l, t_end, [&] { return stop || got == static_cast<std::uint32_t>(i); })) {
          std::fprintf(stderr, "swarm-ddsping: timeout at round trip %d\n", i);
          rc = 1;
          break;
        }
        if (stop) break;
        if (i > warmup) us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
      }
      if (!us.empty()) {
        std::sort(us.begin(), us.end());
        double sum = 0;
        for (double v : us) sum += v;
        std::printf("bytes %zu count %zu median_us %.1f p99_us %.1f mean_us %.1f\n", bytes, us.size(),
                    us[us.size() / 2], us[std::min(us.size() - 1, us.size() * 99 / 100)], sum / us.size());
      }
    }
    node.close();  // before the reader and writer go away
  }
  signals.set_handler(nullptr);
  return rc;
}
