// swarm-spoof (test only): bad DDS input for a running mission, on the real topics.
//
//   swarm-spoof --domain D --world-id W [--agent ID [--inject-step K]] [--rogue CLAIM]
//
// --agent ID   plays agent ID faithfully (the same swarm::Agent as swarm-agent, so the
//              mission equals swarm-sim), but at step K also writes, from its own (legit)
//              participant: a Share and a Command (with its map) for a wrong step, maps of
//              the wrong size, NaN and +inf maps, a turn out of range, and a duplicate
//              of each genuine sample. The world must refuse all of them before World.
// --rogue CLAIM  a second participant that, once the world is RUNNING: announces READY
//              for an unknown id (99), for CLAIM (an id a live agent holds), for CLAIM
//              with a wrong mission hash and finally for another world; and writes
//              Share/Command claiming id 99 and id CLAIM (well formed, wrong
//              size, NaN, inf) for the current step.
// --forge-done  a participant that, once the world is RUNNING, publishes a DONE status
//              with the world's id and mission hash (anyone can read both): agents must
//              ignore it, since it is not written by the world's participant.
// --preempt ID  a participant that announces READY for ID before the real agent starts,
//              with every endpoint the world matches, and then never sends a sample.
// Exits 0 when the world announces DONE, 1 on timeout (--timeout, default 120 s).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "agent.hpp"
#include "dds/convert.hpp"
#include "dds/participant.hpp"
#include "swarm/config.hpp"
#include "swarm_idl/swarmPubSubTypes.h"

namespace {

namespace dds = swarm::dds;
namespace idl = swarm::idl;
using Clock = std::chrono::steady_clock;

struct Shared {
  std::mutex m;
  std::condition_variable cv;
  std::optional<idl::MissionAnnouncement> mission;
  std::optional<dds::ParticipantKey> world;
  bool running = false, done = false;
  std::uint32_t truth_step = 0;
  std::deque<swarm::SensorReading> readings;
  std::deque<swarm::Inbox> inboxes;
  std::function<void()> wake() {
    return [this] {
      { std::lock_guard<std::mutex> l(m); }
      cv.notify_all();
    };
  }
};

template <class T, class PST> using W = dds::Writer<T, PST>;
template <class T, class PST> using R = dds::Reader<T, PST>;

/// Mission, status (RUNNING / DONE of our world) and ground truth (current step).
struct Observer {
  Observer(dds::Participant& node, Shared& sh, const std::string& wid)
      : mission(node, dds::topic::kMission, dds::profile::kStateReader, "",
                [&sh, wid](idl::MissionAnnouncement&& m, const auto& info) {
                  std::lock_guard<std::mutex> l(sh.m);
                  if (m.world_id() == wid && !sh.mission) {
                    sh.world = dds::participant_of(info);
                    sh.mission = std::move(m);
                  }
                  sh.cv.notify_all();
                },
                sh.wake()),
        status(node, dds::topic::kStatus, dds::profile::kStateReader, dds::mission_partition(wid),
               [&sh, wid](idl::Status&& s, const auto&) {
                 std::lock_guard<std::mutex> l(sh.m);
                 if (s.agent() == 0 && s.world_id() == wid) {
                   if (s.state() == "RUNNING") sh.running = true;
                   if (s.state() == "DONE") sh.done = true;
                 }
                 sh.cv.notify_all();
               },
               sh.wake()),
        truth(node, dds::topic::kGroundTruth, dds::profile::kTruthReader, dds::mission_partition(wid),
              [&sh](idl::GroundTruth&& g, const auto&) {
                std::lock_guard<std::mutex> l(sh.m);
                sh.truth_step = std::max(sh.truth_step, g.step() + 1);
              },
              sh.wake()) {}
  R<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType> mission;
  R<idl::Status, idl::StatusPubSubType> status;
  R<idl::GroundTruth, idl::GroundTruthPubSubType> truth;
};

struct StepWriters {
  StepWriters(dds::Participant& node, Shared& sh, const std::string& wid)
      : share(node, dds::topic::kShare, dds::profile::kStepWriter, dds::mission_partition(wid), sh.wake()),
        command(node, dds::topic::kCommand, dds::profile::kStepWriter, dds::mission_partition(wid), sh.wake()),
        status(node, dds::topic::kStatus, dds::profile::kStateWriter, dds::mission_partition(wid), sh.wake()) {}
  W<idl::Share, idl::SharePubSubType> share;
  W<idl::Command, idl::CommandPubSubType> command;
  W<idl::Status, idl::StatusPubSubType> status;

  void ready(std::uint32_t id, const std::string& wid, const std::string& hash) {
    idl::Status s;
    s.agent(id);
    s.state(swarm::to_string(swarm::ProcessState::Ready));
    s.world_id(wid);
    s.mission_hash(hash);
    status.write(s);
    status.wait_acked(2.0);  // KEEP_LAST 1: the next write must not replace this one
  }
  void write(swarm::Share s) {
    auto m = dds::to_idl(std::move(s));
    share.write(m);
  }
  void write(const swarm::AgentOutput& o) {
    auto m = dds::to_idl_copy(o);
    command.write(m);
  }
};

/// Declared after a node's readers and writers: closes the node before they go away.
struct Closer {
  dds::Participant& node;
  ~Closer() { node.close(); }
};

bool wait_for(Shared& sh, double seconds, const std::function<bool()>& pred) {
  std::unique_lock<std::mutex> l(sh.m);
  return sh.cv.wait_until(l, Clock::now() + std::chrono::duration<double>(seconds), pred);
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

/// The rogue participant: claims, then samples; returns when done.
void run_rogue(int domain, const std::string& wid, int claim, double timeout) {
  Shared sh;
  dds::Participant node(domain, "swarm-spoof-rogue");
  Observer obs(node, sh, wid);
  StepWriters out(node, sh, wid);
  Closer closer{node};
  if (!wait_for(sh, timeout, [&] { return sh.mission && sh.running; })) {
    std::cerr << "swarm-spoof: rogue: world " << wid << " not RUNNING\n";
    return;
  }
  const auto cfg = swarm::load_mission_yaml(sh.mission->config_yaml(), "mission");
  const std::string hash = sh.mission->mission_hash();
  const std::size_t cells = static_cast<std::size_t>(cfg.grid.cells_x) * cfg.grid.cells_y;
  // Let the world's readers match ours first (else the samples go nowhere).
  wait_for(sh, 5, [&] { return out.share.matched() > 0 && out.command.matched() > 0; });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  out.ready(99, wid, hash);
  out.ready(static_cast<std::uint32_t>(claim), wid, hash);
  out.ready(static_cast<std::uint32_t>(claim), wid, "0123456789abcdef");
  for (int round = 0; round < 3; ++round) {
    std::uint32_t step;
    {
      std::lock_guard<std::mutex> l(sh.m);
      if (sh.done) break;
      step = sh.truth_step;
    }
    for (std::uint32_t id : {99u, static_cast<std::uint32_t>(claim)}) {
      for (int variant = 0; variant < 4; ++variant) {  // well formed, short, NaN, inf
        std::vector<float> map(variant == 1 ? cells - 1 : cells, 0.5f);
        if (variant == 2) map[cells / 2] = kNaN;
        if (variant == 3) map[0] = kInf;
        swarm::Share s;
        s.step = step;
        s.src = id;
        s.h = map;
        out.write(s);
        swarm::AgentOutput c;
        c.command.step = c.telemetry.step = step;
        c.command.agent = c.telemetry.agent = id;
        c.command.turn = swarm::Turn::Left;
        c.telemetry.q = map;
        out.write(c);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  out.share.wait_acked(2.0);
  out.command.wait_acked(2.0);
  out.ready(static_cast<std::uint32_t>(claim), "some-other-world", hash);
}

/// A forged DONE from a participant that is not the world.
void run_forger(int domain, const std::string& wid, double timeout) {
  Shared sh;
  dds::Participant node(domain, "swarm-spoof-forger");
  Observer obs(node, sh, wid);
  StepWriters out(node, sh, wid);
  Closer closer{node};
  if (!wait_for(sh, timeout, [&] { return sh.mission && sh.running && sh.truth_step > 20; })) return;
  idl::Status s;
  s.agent(0);
  s.state(swarm::to_string(swarm::ProcessState::Done));
  s.step(sh.truth_step);
  s.world_id(wid);
  s.mission_hash(sh.mission->mission_hash());
  s.detail("complete");
  out.status.write(s);
  out.status.wait_acked(2.0);
  std::cerr << "swarm-spoof: forged DONE at step " << sh.truth_step << "\n";
  wait_for(sh, timeout, [&] { return sh.done; });
}

/// READY for `id` with all the endpoints the world checks, before the real agent; silent after.
void run_preempter(int domain, const std::string& wid, int id, double timeout) {
  Shared sh;
  dds::Participant node(domain, "swarm-spoof-preempt");
  Observer obs(node, sh, wid);
  R<idl::SensorReading, idl::SensorReadingPubSubType> sensor(node, dds::topic::sensor(id), dds::profile::kStepReader,
                                                            dds::mission_partition(wid), [](auto&&, const auto&) {});
  R<idl::Inbox, idl::InboxPubSubType> inbox(node, dds::topic::inbox(id), dds::profile::kStepReader,
                                            dds::mission_partition(wid), [](auto&&, const auto&) {});
  StepWriters out(node, sh, wid);
  Closer closer{node};
  if (!wait_for(sh, timeout, [&] { return sh.mission.has_value(); })) return;
  const auto w = *sh.world;
  wait_for(sh, timeout, [&] {
    return sensor.matched_with(w) && inbox.matched_with(w) && out.share.matched_with(w) && out.command.matched_with(w);
  });
  out.ready(static_cast<std::uint32_t>(id), wid, sh.mission->mission_hash());
  std::cerr << "swarm-spoof: READY for agent " << id << " announced\n";
  wait_for(sh, timeout, [&] { return sh.done; });
}

/// A faithful agent `id` that also writes malformed samples at step `inject`.
int run_agent(int domain, const std::string& wid, int id, std::uint32_t inject, double timeout) {
  Shared sh;
  dds::Participant node(domain, "swarm-spoof-agent-" + std::to_string(id));
  Observer obs(node, sh, wid);
  R<idl::SensorReading, idl::SensorReadingPubSubType> sensor(
      node, dds::topic::sensor(id), dds::profile::kStepReader, dds::mission_partition(wid),
      [&sh](idl::SensorReading&& r, const auto& info) {
        std::lock_guard<std::mutex> l(sh.m);
        if (sh.world && dds::participant_of(info) == *sh.world) sh.readings.push_back(dds::from_idl(std::move(r)));
        sh.cv.notify_all();
      },
      sh.wake());
  R<idl::Inbox, idl::InboxPubSubType> inbox(
      node, dds::topic::inbox(id), dds::profile::kStepReader, dds::mission_partition(wid),
      [&sh](idl::Inbox&& b, const auto& info) {
        std::lock_guard<std::mutex> l(sh.m);
        if (sh.world && dds::participant_of(info) == *sh.world) sh.inboxes.push_back(dds::from_idl(std::move(b)));
        sh.cv.notify_all();
      },
      sh.wake());
  StepWriters out(node, sh, wid);
  Closer closer{node};
  if (!wait_for(sh, timeout, [&] { return sh.mission.has_value(); })) {
    std::cerr << "swarm-spoof: no mission from world " << wid << "\n";
    return 1;
  }
  const auto cfg = swarm::load_mission_yaml(sh.mission->config_yaml(), "mission");
  const std::string hash = sh.mission->mission_hash();
  const auto w = *sh.world;
  if (!wait_for(sh, timeout, [&] {
        return sensor.matched_with(w) && inbox.matched_with(w) && out.share.matched_with(w) &&
               out.command.matched_with(w);
      })) {
    std::cerr << "swarm-spoof: the world's endpoints did not match\n";
    return 1;
  }
  out.ready(static_cast<std::uint32_t>(id), wid, hash);
  swarm::Agent agent(cfg, id);
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout);
  for (;;) {
    swarm::SensorReading r;
    {
      std::unique_lock<std::mutex> l(sh.m);
      if (!sh.cv.wait_until(l, deadline, [&] { return sh.done || !sh.readings.empty(); })) return 1;
      if (sh.readings.empty()) return 0;  // DONE
      r = std::move(sh.readings.front());
      sh.readings.pop_front();
    }
    const std::uint32_t k = r.step;
    const swarm::Share share = agent.sense(r);
    if (k == inject) {
      auto bad = share;
      bad.step = k + 5;
      out.write(bad);
      bad = share;
      bad.h.pop_back();
      out.write(bad);
      bad = share;
      bad.h[3] = kNaN;
      out.write(bad);
      bad = share;
      bad.h[0] = -kInf;
      out.write(bad);
    }
    out.write(share);
    if (k == inject) out.write(share);  // duplicate
    swarm::Inbox b;
    {
      std::unique_lock<std::mutex> l(sh.m);
      if (!sh.cv.wait_until(l, deadline, [&] { return sh.done || !sh.inboxes.empty(); })) return 1;
      if (sh.inboxes.empty()) return 0;
      b = std::move(sh.inboxes.front());
      sh.inboxes.pop_front();
    }
    if (b.step != k) {
      std::cerr << "swarm-spoof: inbox of step " << b.step << " after reading " << k << "\n";
      return 1;
    }
    const auto o = agent.act(b);
    if (k == inject) {
      auto c = o;
      c.command.step = k + 5;
      out.write(c);
      c = o;
      c.command.turn = static_cast<swarm::Turn>(7);
      out.write(c);
      c = o;
      c.telemetry.q.push_back(0.f);
      out.write(c);
      c = o;
      c.telemetry.q[5] = kNaN;
      out.write(c);
      c = o;
      c.telemetry.q[1] = kInf;
      out.write(c);
    }
    out.write(o);
    if (k == inject) out.write(o);  // duplicate
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarm-spoof: bad DDS input for a running swarmsearch mission (test only)"};
  int domain = 0, id = 0, claim = 0;
  std::string wid;
  std::uint32_t inject = 20;
  double timeout = 120;
  app.add_option("--domain", domain, "DDS domain id")->required();
  app.add_option("--world-id", wid, "the world to spoof")->required();
  app.add_option("--agent", id, "play this agent id faithfully, with malformed extras");
  app.add_option("--inject-step", inject, "step of the malformed extras (default 20)");
  app.add_option("--rogue", claim, "also run a rogue participant claiming this id");
  app.add_option("--timeout", timeout, "seconds");
  bool forge_done = false;
  int preempt = 0;
  app.add_flag("--forge-done", forge_done, "publish a DONE as the world from another participant");
  app.add_option("--preempt", preempt, "announce READY for this id before its agent, then stay silent");
  CLI11_PARSE(app, argc, argv);
  try {
    if (forge_done) run_forger(domain, wid, timeout);
    if (preempt > 0) run_preempter(domain, wid, preempt, timeout);
    std::thread rogue;
    if (claim > 0) rogue = std::thread([&] { run_rogue(domain, wid, claim, timeout); });
    int rc = 0;
    if (id > 0) rc = run_agent(domain, wid, id, inject, timeout);
    if (rogue.joinable()) rogue.join();
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "swarm-spoof: " << e.what() << "\n";
    return 1;
  }
}
