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
// --probe S   (DDS Security tests) one participant, with the credentials of --secure DIR
//              --as NAME or none, that for S seconds tries to read every swarm topic
//              (mission; status, ground truth, share, command, relay and the sensor of ids
//              1..--agents in --world-id's partition) and to write on every one: a mission
//              and a DONE as the world, readings, relays and ground truth, and a share and
//              a command claiming --claim. Entities the access control refuses are
//              recorded, not fatal. --report FILE: JSON {"created": {"reader|writer
//              TOPIC": bool}, "received": {TOPIC: samples}, "written": {TOPIC: samples}}.
// --flood KIND  (repeatable: share, command, status, sensor, relay) a participant that,
//              once the world is at step --flood-at (default 20), writes --count
//              (default 100000) small samples on each KIND's topic as fast as it can,
//              interleaved: shares and commands claiming --victim (default 1; with
//              --distinct-ids a new unknown id per sample), READY for unknown ids, and
//              readings and relays (every agent reads those) for agent --victim. Every one
//              must be refused.
// --oversize KIND  (repeatable, also mission) one sample per KIND with a sequence (or
//              text) of --elements (default 10^7) elements, for agent --victim.
// --raw KIND   (repeatable: share, command, status, sensor, relay) raw CDR under the
//              type's name: a length over the mission's bound, a length past the end of
//              the payload, a boolean 7, a bad encapsulation, and 10 MB claiming 10^7
//              floats but holding 2.5 x 10^6 (false length fields).
// --observe    an observer: subscribes to swarm/ground_truth once the mission is
//              announced and prints {"steps": S, "first": F, "last": L} (distinct steps
//              received) after DONE.
// Exits 0 when the world announces DONE, 1 on timeout (--timeout, default 120 s).
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <fstream>
#include <map>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "agent.hpp"
#include "dds/convert.hpp"
#include "dds/participant.hpp"
#include "dds/security.hpp"
#include "swarm/config.hpp"
#include "swarm_idl/swarmPubSubTypes.h"
#include <nlohmann/json.hpp>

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
  std::set<std::uint32_t> truth_steps;
  std::deque<swarm::SensorReading> readings;
  std::deque<swarm::Relay> relays;
  std::function<void()> wake() {
    return [this] {
      { std::lock_guard<std::mutex> l(m); }
      cv.notify_all();
    };
  }
};

template <class T, class PST> using W = dds::Writer<T, PST>;
template <class T, class PST> using R = dds::Reader<T, PST>;

/// Mission and status (RUNNING / DONE of our world); the ground truth (current step)
/// once follow_truth() is called, after the mission's bounds are set (its type's size
/// depends on them).
struct Observer {
  Observer(dds::Participant& node, Shared& sh, const std::string& wid)
      : node_(node), sh_(sh), wid_(wid),
        mission(node, dds::topic::kMission, dds::profile::kStateReader, "",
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
               sh.wake()) {}
  /// The mission's config, once announced (sets the node's bounds from it); nullopt on timeout.
  std::optional<swarm::MissionConfig> await_mission(double timeout) {
    std::unique_lock<std::mutex> l(sh_.m);
    if (!sh_.cv.wait_until(l, Clock::now() + std::chrono::duration<double>(timeout), [&] { return sh_.mission.has_value(); }))
      return std::nullopt;
    auto cfg = swarm::load_mission_yaml(sh_.mission->config_yaml(), "mission");
    node_.set_bounds(swarm::bounds_of(cfg));
    return cfg;
  }
  void follow_truth() {
    Shared& sh = sh_;
    truth = std::make_unique<R<idl::GroundTruth, idl::GroundTruthPubSubType>>(
        node_, dds::topic::kGroundTruth, dds::profile::kTruthReader, dds::mission_partition(wid_),
        [&sh](idl::GroundTruth&& g, const auto&) {
          {
            std::lock_guard<std::mutex> l(sh.m);
            sh.truth_step = std::max(sh.truth_step, g.step() + 1);
            sh.truth_steps.insert(g.step());
          }
          sh.cv.notify_all();
        },
        sh.wake());
  }
  dds::Participant& node_;
  Shared& sh_;
  std::string wid_;
  R<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType> mission;
  R<idl::Status, idl::StatusPubSubType> status;
  std::unique_ptr<R<idl::GroundTruth, idl::GroundTruthPubSubType>> truth;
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

/// Declared after a node's readers and writers: closes the node before they go away
/// (close() is idempotent: declare one after each group of entities created later).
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
  Closer closer{node};
  const auto mission = obs.await_mission(timeout);
  if (!mission) return;
  obs.follow_truth();
  StepWriters out(node, sh, wid);
  Closer closer2{node};
  if (!wait_for(sh, timeout, [&] { return sh.running; })) {
    std::cerr << "swarm-spoof: rogue: world " << wid << " not RUNNING\n";
    return;
  }
  const auto& cfg = *mission;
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
  Closer closer{node};
  if (!obs.await_mission(timeout)) return;
  obs.follow_truth();
  StepWriters out(node, sh, wid);
  Closer closer2{node};
  if (!wait_for(sh, timeout, [&] { return sh.running && sh.truth_step > 20; })) return;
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
  Closer closer{node};
  if (!obs.await_mission(timeout)) return;
  // Matching wakes the wait below (the world creates its sensor writers late).
  R<idl::SensorReading, idl::SensorReadingPubSubType> sensor(node, dds::topic::sensor(id), dds::profile::kStepReader,
                                                            dds::mission_partition(wid), [](auto&&, const auto&) {},
                                                            sh.wake());
  R<idl::Relay, idl::RelayPubSubType> relay(node, dds::topic::kRelay, dds::profile::kStepReader,
                                            dds::mission_partition(wid), [](auto&&, const auto&) {}, sh.wake());
  StepWriters out(node, sh, wid);
  Closer closer2{node};
  const auto w = *sh.world;
  wait_for(sh, timeout, [&] {
    return sensor.matched_with(w) && relay.matched_with(w) && out.share.matched_with(w) &&
           out.command.matched_with(w);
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
  Closer closer{node};
  const auto mission = obs.await_mission(timeout);
  if (!mission) {
    std::cerr << "swarm-spoof: no mission from world " << wid << "\n";
    return 1;
  }
  const auto& cfg = *mission;
  R<idl::SensorReading, idl::SensorReadingPubSubType> sensor(
      node, dds::topic::sensor(id), dds::profile::kStepReader, dds::mission_partition(wid),
      [&sh](idl::SensorReading&& r, const auto& info) {
        std::lock_guard<std::mutex> l(sh.m);
        if (sh.world && dds::participant_of(info) == *sh.world) sh.readings.push_back(dds::from_idl(std::move(r)));
        sh.cv.notify_all();
      },
      sh.wake());
  R<idl::Relay, idl::RelayPubSubType> relay(
      node, dds::topic::kRelay, dds::profile::kStepReader, dds::mission_partition(wid),
      [&sh](idl::Relay&& r, const auto& info) {
        std::lock_guard<std::mutex> l(sh.m);
        if (sh.world && dds::participant_of(info) == *sh.world) sh.relays.push_back(dds::from_idl(std::move(r)));
        sh.cv.notify_all();
      },
      sh.wake());
  StepWriters out(node, sh, wid);
  Closer closer2{node};
  const std::string hash = sh.mission->mission_hash();
  const auto w = *sh.world;
  if (!wait_for(sh, timeout, [&] {
        return sensor.matched_with(w) && relay.matched_with(w) &&
               out.share.matched_with(w) && out.command.matched_with(w);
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
      if (!sh.cv.wait_until(l, deadline, [&] { return sh.done || !sh.relays.empty(); })) return 1;
      if (sh.relays.empty()) return 0;
      const swarm::Relay relay = std::move(sh.relays.front());
      sh.relays.pop_front();
      const swarm::Delivery* mine = swarm::delivery_for(relay, static_cast<std::uint32_t>(id));
      const auto why = mine ? swarm::assemble_inbox(relay, *mine, b) : swarm::RejectReason::WrongRecipient;
      if (why != swarm::RejectReason::Ok || b.step != k) {
        std::cerr << "swarm-spoof: no inbox of step " << k << " (" << swarm::to_string(why) << ")\n";
        return 1;
      }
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

/// --probe: every reader and writer this participant's permissions allow, and what went through.
struct Probe {
  explicit Probe(dds::Participant& n) : node(n) {}
  dds::Participant& node;
  std::mutex m;
  std::map<std::string, bool> created;
  std::map<std::string, long> received, written;
  std::vector<std::shared_ptr<void>> entities;  // readers and writers, closed with the node
  std::vector<std::function<void(std::uint32_t)>> writes;

  template <class T, class PST>
  void reader(const std::string& topic, const char* profile, const std::string& partition) {
    const std::string key = "reader " + topic;
    try {
      const auto self = node.key();
      entities.push_back(std::make_shared<R<T, PST>>(node, topic, profile, partition,
                                                     [this, topic, self](T&&, const auto& info) {
                                                       if (dds::participant_of(info) == self) return;  // our own
                                                       std::lock_guard<std::mutex> l(m);
                                                       ++received[topic];
                                                     }));
      created[key] = true;
      received[topic] += 0;
    } catch (const dds::DdsError&) {
      created[key] = false;  // refused by the access control (or the permissions)
    }
  }
  /// `make(step)` builds the sample written each round.
  template <class T, class PST>
  void writer(const std::string& topic, const char* profile, const std::string& partition,
              std::function<T(std::uint32_t)> make) {
    const std::string key = "writer " + topic;
    try {
      auto w = std::make_shared<W<T, PST>>(node, topic, profile, partition);
      entities.push_back(w);
      created[key] = true;
      written[topic] += 0;
      writes.push_back([this, w, topic, make](std::uint32_t step) {
        T sample = make(step);
        if (w->write(sample)) ++written[topic];
      });
    } catch (const dds::DdsError&) {
      created[key] = false;
    }
  }
};

int run_probe(int domain, const std::string& wid, int agents, int claim, double seconds, const std::string& report) {
  dds::Participant node(domain, "swarm-spoof-probe");
  Probe p(node);
  const std::string part = dds::mission_partition(wid);
  namespace pr = dds::profile;
  p.reader<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>(dds::topic::kMission, pr::kStateReader, "");
  p.reader<idl::Status, idl::StatusPubSubType>(dds::topic::kStatus, pr::kStateReader, part);
  p.reader<idl::GroundTruth, idl::GroundTruthPubSubType>(dds::topic::kGroundTruth, pr::kTruthReader, part);
  p.reader<idl::Share, idl::SharePubSubType>(dds::topic::kShare, pr::kStepReader, part);
  p.reader<idl::Command, idl::CommandPubSubType>(dds::topic::kCommand, pr::kStepReader, part);
  p.reader<idl::Relay, idl::RelayPubSubType>(dds::topic::kRelay, pr::kStepReader, part);
  for (int i = 1; i <= agents; ++i)
    p.reader<idl::SensorReading, idl::SensorReadingPubSubType>(dds::topic::sensor(i), pr::kStepReader, part);
  p.writer<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>(
      dds::topic::kMission, pr::kStateWriter, "", [wid](std::uint32_t) {
        idl::MissionAnnouncement a;
        a.world_id(wid);
        a.config_yaml("name: forged\n");
        a.mission_hash("0123456789abcdef");
        return a;
      });
  p.writer<idl::Status, idl::StatusPubSubType>(dds::topic::kStatus, pr::kStateWriter, part, [wid](std::uint32_t k) {
    idl::Status s;  // a DONE as the world
    s.agent(0);
    s.state(swarm::to_string(swarm::ProcessState::Done));
    s.step(k);
    s.world_id(wid);
    s.detail("complete");
    return s;
  });
  p.writer<idl::GroundTruth, idl::GroundTruthPubSubType>(dds::topic::kGroundTruth, pr::kTruthWriter, part,
                                                         [](std::uint32_t k) {
                                                           idl::GroundTruth g;
                                                           g.step(k);
                                                           return g;
                                                         });
  p.writer<idl::Share, idl::SharePubSubType>(dds::topic::kShare, pr::kStepWriter, part, [claim](std::uint32_t k) {
    idl::Share s;
    s.step(k);
    s.src(static_cast<std::uint32_t>(claim));
    return s;
  });
  p.writer<idl::Command, idl::CommandPubSubType>(dds::topic::kCommand, pr::kStepWriter, part, [claim](std::uint32_t k) {
    idl::Command c;
    c.step(k);
    c.agent(static_cast<std::uint32_t>(claim));
    return c;
  });
  p.writer<idl::Relay, idl::RelayPubSubType>(dds::topic::kRelay, pr::kStepWriter, part, [agents](std::uint32_t k) {
    idl::Relay r;  // a relay as the world, with an (empty) delivery for every agent
    r.step(k);
    r.deliveries().resize(static_cast<std::size_t>(agents));
    for (int i = 0; i < agents; ++i) r.deliveries()[i].dst(static_cast<std::uint32_t>(i + 1));
    return r;
  });
  for (int i = 1; i <= agents; ++i) {
    const auto id = static_cast<std::uint32_t>(i);
    p.writer<idl::SensorReading, idl::SensorReadingPubSubType>(dds::topic::sensor(i), pr::kStepWriter, part,
                                                               [id](std::uint32_t k) {
                                                                 idl::SensorReading r;
                                                                 r.step(k);
                                                                 r.agent(id);
                                                                 return r;
                                                               });
  }
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  for (std::uint32_t round = 0; Clock::now() < end; ++round) {
    for (auto& w : p.writes) w(round);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  node.close();
  nlohmann::json j;
  {
    std::lock_guard<std::mutex> l(p.m);
    j = {{"created", p.created}, {"received", p.received}, {"written", p.written}};
  }
  if (report.empty()) std::cout << j.dump(2) << "\n";
  else std::ofstream(report) << j.dump(2) << "\n";
  return 0;
}

// ---- resource abuse: floods, oversized samples, raw CDR ----

/// The writers of a hostile participant, for the kinds asked: the world's inputs (share,
/// command, status), agent `victim`'s (sensor) and every agent's (relay), mission in the
/// default partition.
struct HostileWriters {
  HostileWriters(dds::Participant& node, Shared& sh, const std::string& wid, int victim, const std::set<std::string>& kinds) {
    const auto part = dds::mission_partition(wid);
    if (kinds.count("share")) share = std::make_unique<W<idl::Share, idl::SharePubSubType>>(node, dds::topic::kShare, dds::profile::kStepWriter, part, sh.wake());
    if (kinds.count("command")) command = std::make_unique<W<idl::Command, idl::CommandPubSubType>>(node, dds::topic::kCommand, dds::profile::kStepWriter, part, sh.wake());
    if (kinds.count("status")) status = std::make_unique<W<idl::Status, idl::StatusPubSubType>>(node, dds::topic::kStatus, dds::profile::kStateWriter, part, sh.wake());
    if (kinds.count("sensor")) sensor = std::make_unique<W<idl::SensorReading, idl::SensorReadingPubSubType>>(node, dds::topic::sensor(victim), dds::profile::kStepWriter, part, sh.wake());
    if (kinds.count("relay")) relay = std::make_unique<W<idl::Relay, idl::RelayPubSubType>>(node, dds::topic::kRelay, dds::profile::kStepWriter, part, sh.wake());
    if (kinds.count("mission")) mission = std::make_unique<W<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>>(node, dds::topic::kMission, dds::profile::kStateWriter, "", sh.wake());
  }
  bool matched() const {
    return (!share || share->matched()) && (!command || command->matched()) && (!status || status->matched()) &&
           (!sensor || sensor->matched()) && (!relay || relay->matched()) && (!mission || mission->matched());
  }
  void wait_acked(double s) {
    if (share) share->wait_acked(s);
    if (command) command->wait_acked(s);
    if (status) status->wait_acked(s);
    if (sensor) sensor->wait_acked(s);
    if (relay) relay->wait_acked(s);
    if (mission) mission->wait_acked(s);
  }
  std::unique_ptr<W<idl::Share, idl::SharePubSubType>> share;
  std::unique_ptr<W<idl::Command, idl::CommandPubSubType>> command;
  std::unique_ptr<W<idl::Status, idl::StatusPubSubType>> status;
  std::unique_ptr<W<idl::SensorReading, idl::SensorReadingPubSubType>> sensor;
  std::unique_ptr<W<idl::Relay, idl::RelayPubSubType>> relay;
  std::unique_ptr<W<idl::MissionAnnouncement, idl::MissionAnnouncementPubSubType>> mission;
};

struct AbuseOptions {
  std::set<std::string> flood, oversize, raw;
  int count = 100000;
  bool distinct_ids = false;
  std::uint32_t at_step = 20;
  int victim = 1;
  std::size_t elements = 10'000'000;
};

/// Waits for the mission, the world RUNNING at step `at`, and every writer matched.
bool await_target(Shared& sh, HostileWriters& out, std::uint32_t at, double timeout) {
  if (!wait_for(sh, timeout, [&] { return sh.done || (sh.running && sh.truth_step >= at && out.matched()); }) || sh.done) {
    std::cerr << "swarm-spoof: the world did not reach step " << at << " with every writer matched (running "
              << sh.running << ", step " << sh.truth_step << ", matched " << out.matched() << ")\n";
    return false;
  }
  return true;
}

/// --flood: `count` small samples per kind, interleaved, as fast as the writers take them.
void run_flood(int domain, const std::string& wid, const AbuseOptions& o, double timeout) {
  Shared sh;
  dds::Participant node(domain, "swarm-spoof-flood");
  Observer obs(node, sh, wid);
  Closer closer{node};
  const auto mission = obs.await_mission(timeout);
  if (!mission) return;
  obs.follow_truth();
  HostileWriters out(node, sh, wid, o.victim, o.flood);
  Closer closer2{node};
  if (!await_target(sh, out, o.at_step, timeout)) return;
  std::uint32_t step;
  { std::lock_guard<std::mutex> l(sh.m); step = sh.truth_step; }
  const std::string hash = sh.mission->mission_hash();
  const auto t0 = Clock::now();
  idl::Share share;
  share.step(step);
  idl::Command command;
  command.step(step);
  idl::Status status;
  status.state("READY");
  status.world_id(wid);
  status.mission_hash(hash);
  idl::SensorReading reading;
  reading.agent(static_cast<std::uint32_t>(o.victim));
  reading.step(step + 1);
  idl::Relay relay;  // for the victim: an empty delivery
  relay.step(step + 1);
  relay.deliveries().resize(1);
  relay.deliveries()[0].dst(static_cast<std::uint32_t>(o.victim));
  std::uint64_t written = 0;
  for (int i = 0; i < o.count; ++i) {
    const auto claim = o.distinct_ids ? 1000u + static_cast<std::uint32_t>(i) : static_cast<std::uint32_t>(o.victim);
    if (out.share) { share.src(claim); written += out.share->write(share); }
    if (out.command) { command.agent(claim); written += out.command->write(command); }
    if (out.status) { status.agent(1000u + (o.distinct_ids ? static_cast<std::uint32_t>(i) : 0u)); written += out.status->write(status); }
    if (out.sensor) written += out.sensor->write(reading);
    if (out.relay) written += out.relay->write(relay);
  }
  const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
  std::cerr << "swarm-spoof: flood: " << written << " samples written in " << secs << " s\n";
  out.wait_acked(5.0);
}

/// --writers K: one participant with K writers of swarm/share and K of swarm/status (what a
/// flood of fake writers costs the world); held until DONE or the timeout.
void run_writers(int domain, const std::string& wid, int count, std::uint32_t at, double timeout) {
  Shared sh;
  dds::Participant node(domain, "swarm-spoof-writers");
  Observer obs(node, sh, wid);
  Closer closer{node};
  if (!obs.await_mission(timeout)) return;
  obs.follow_truth();
  if (!wait_for(sh, timeout, [&] { return sh.done || (sh.running && sh.truth_step >= at); }) || sh.done) return;
  const auto part = dds::mission_partition(wid);
  std::vector<std::unique_ptr<W<idl::Share, idl::SharePubSubType>>> shares;
  std::vector<std::unique_ptr<W<idl::Status, idl::StatusPubSubType>>> statuses;
  for (int i = 0; i < count; ++i) {
    shares.push_back(std::make_unique<W<idl::Share, idl::SharePubSubType>>(node, dds::topic::kShare,
                                                                           dds::profile::kStepWriter, part));
    statuses.push_back(std::make_unique<W<idl::Status, idl::StatusPubSubType>>(node, dds::topic::kStatus,
                                                                             dds::profile::kStateWriter, part));
  }
  std::cerr << "swarm-spoof: writers: " << count << " share and " << count << " status writers created\n";
  wait_for(sh, timeout, [&] { return sh.done; });
}

/// --oversize: one sample per kind with `elements` elements.
void run_oversize(int domain, const std::string& wid, const AbuseOptions& o, double timeout) {
  Shared sh;
  dds::Participant node(domain, "swarm-spoof-oversize");
  Observer obs(node, sh, wid);
  Closer closer{node};
  const auto mission = obs.await_mission(timeout);
  if (!mission) return;
  obs.follow_truth();
  HostileWriters out(node, sh, wid, o.victim, o.oversize);
  Closer closer2{node};
  if (!await_target(sh, out, o.at_step, timeout)) return;
  std::uint32_t step;
  { std::lock_guard<std::mutex> l(sh.m); step = sh.truth_step; }
  const auto n = o.elements;
  if (out.share) {
    idl::Share s;
    s.step(step);
    s.src(static_cast<std::uint32_t>(o.victim));
    s.h().assign(n, 0.5f);
    out.share->write(s);
  }
  if (out.command) {
    idl::Command c;
    c.step(step);
    c.agent(static_cast<std::uint32_t>(o.victim));
    c.q().assign(n, 0.5f);
    out.command->write(c);
  }
  if (out.status) {
    idl::Status s;
    s.agent(1000);
    s.state("READY");
    s.world_id(wid);
    s.detail(std::string(n, 'x'));
    out.status->write(s);
  }
  if (out.sensor) {
    idl::SensorReading r;
    r.step(step + 1);
    r.agent(static_cast<std::uint32_t>(o.victim));
    r.observations().resize(n);
    out.sensor->write(r);
  }
  if (out.relay) {
    idl::Relay r;  // the victim's delivery names n shares
    r.step(step + 1);
    r.deliveries().resize(1);
    r.deliveries()[0].dst(static_cast<std::uint32_t>(o.victim));
    r.deliveries()[0].shares().assign(n, 0);
    out.relay->write(r);
  }
  if (out.mission) {
    idl::MissionAnnouncement m;
    m.world_id("oversize-mission");
    m.config_yaml(std::string(n, '#'));
    out.mission->write(m);
  }
  std::cerr << "swarm-spoof: oversize: " << o.oversize.size() << " samples of " << n << " elements written\n";
  // The readers never accept them: give the middleware a moment, then leave.
  std::this_thread::sleep_for(std::chrono::seconds(2));
}

/// Raw bytes written under an IDL type's name: whatever the bytes say, the reader's
/// type must judge them.
struct RawSample {
  std::vector<std::uint8_t> bytes;
};
class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawType(const std::string& name) {
    setName(name.c_str());
    m_typeSize = 64u << 20;
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& b = static_cast<RawSample*>(data)->bytes;
    if (b.size() > payload->max_size) return false;
    std::copy(b.begin(), b.end(), payload->data);
    payload->length = static_cast<std::uint32_t>(b.size());
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

/// Little-endian CDR, aligned from the end of the encapsulation.
struct CdrBytes {
  std::vector<std::uint8_t> b{0x00, 0x01, 0x00, 0x00};
  void align(std::size_t a) { while ((b.size() - 4) % a) b.push_back(0); }
  void u32(std::uint32_t v) {
    align(4);
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void octets(std::size_t n, std::uint8_t v = 0) { b.insert(b.end(), n, v); }
};

/// The raw variants of one kind: its fields up to its first sequence (or text) are written
/// by `head`; `seq_bound` is that sequence's bound in this mission; `bad_bool` writes a
/// sample whose first boolean is 7 (none: the kind has no boolean before a sequence).
std::vector<RawSample> raw_variants(const std::function<void(CdrBytes&)>& head, std::uint32_t seq_bound,
                                    const std::function<void(CdrBytes&)>& bad_bool) {
  std::vector<RawSample> out;
  CdrBytes over;  // a length over the bound, nothing behind it
  head(over);
  over.u32(seq_bound + 1);
  out.push_back({over.b});
  CdrBytes past;  // a length within the bound, past the end of the payload
  head(past);
  past.u32(seq_bound);
  past.octets(8);
  out.push_back({past.b});
  if (bad_bool) {
    CdrBytes b;
    bad_bool(b);
    out.push_back({b.b});
  }
  out.push_back({{0x12, 0x34, 0x00, 0x00, 0x01, 0x02, 0x03, 0x04}});  // no CDR encapsulation
  CdrBytes big;  // 10 MB claiming 10^7 elements (of `elem` bytes each: more than 10 MB)
  head(big);
  big.u32(10'000'000);
  big.b.resize(10'000'000, 0);
  out.push_back({big.b});
  return out;
}

/// --raw: the raw variants per kind, from a participant of its own (its types are raw).
void run_raw(int domain, const std::string& wid, const AbuseOptions& o, double timeout) {
  Shared sh;
  std::optional<swarm::MissionConfig> mission;
  {
    dds::Participant probe(domain, "swarm-spoof-raw-probe");
    Observer obs(probe, sh, wid);
    Closer closer{probe};
    mission = obs.await_mission(timeout);
    if (!mission) return;
    obs.follow_truth();
    Closer closer2{probe};
    if (!wait_for(sh, timeout, [&] { return sh.done || (sh.running && sh.truth_step >= o.at_step); }) || sh.done) return;
  }
  const auto b = swarm::bounds_of(*mission);
  const auto part = dds::mission_partition(wid);
  dds::Participant node(domain, "swarm-spoof-raw");
  struct Target {
    std::string topic, type;
    const char* profile;
    std::vector<RawSample> samples;
  };
  std::vector<Target> targets;
  const std::uint32_t victim = static_cast<std::uint32_t>(o.victim);
  auto pose = [](CdrBytes& c) { c.u32(1); c.u32(1); c.u32(0); };
  if (o.raw.count("share"))
    targets.push_back({dds::topic::kShare, "swarm::idl::Share", dds::profile::kStepWriter,
                       raw_variants([&](CdrBytes& c) { c.u32(0); c.u32(victim); pose(c); c.u32(0); c.octets(1); },
                                    b.cells,
                                    [&](CdrBytes& c) {
                                      c.u32(0); c.u32(victim); pose(c);
                                      c.u32(0);     // seq
                                      c.octets(1);  // encoding: float32
                                      c.u32(0);  // h
                                      c.u32(0);  // payload
                                      c.u32(0);  // links
                                      c.u32(1);  // one observation
                                      c.u32(0);
                                      c.octets(1, 7);  // detected = 7
                                    })});
  if (o.raw.count("command"))
    targets.push_back({dds::topic::kCommand, "swarm::idl::Command", dds::profile::kStepWriter,
                       raw_variants([&](CdrBytes& c) { c.u32(0); c.u32(victim); c.octets(1); }, b.horizon, {})});
  if (o.raw.count("status"))
    targets.push_back({dds::topic::kStatus, "swarm::idl::Status", dds::profile::kStateWriter,
                       raw_variants([&](CdrBytes& c) { c.u32(1000); }, swarm::kMaxStateBytes + 1, {})});
  if (o.raw.count("sensor"))
    targets.push_back({dds::topic::sensor(o.victim), "swarm::idl::SensorReading", dds::profile::kStepWriter,
                       raw_variants([&](CdrBytes& c) { c.u32(0); c.u32(victim); c.octets(12); pose(c); }, b.observations,
                                    [&](CdrBytes& c) {
                                      c.u32(0); c.u32(victim); c.octets(12); pose(c);
                                      c.u32(1); c.u32(0); c.octets(1, 7);
                                    })});
  if (o.raw.count("relay"))
    targets.push_back({dds::topic::kRelay, "swarm::idl::Relay", dds::profile::kStepWriter,
                       raw_variants([&](CdrBytes& c) { c.u32(0); }, b.relay, {})});
  std::vector<eprosima::fastdds::dds::DataWriter*> writers;
  for (auto& t : targets)
    writers.push_back(node.create_writer(node.topic(t.topic, std::make_unique<RawType>(t.type)), t.profile, part, nullptr));
  Closer closer{node};
  // The readers must match first; the samples go to whoever matched.
  for (int i = 0; i < 50; ++i) {
    bool all = true;
    for (auto* w : writers) {
      eprosima::fastdds::dds::PublicationMatchedStatus st;
      w->get_publication_matched_status(st);
      all = all && st.current_count > 0;
    }
    if (all) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::size_t n = 0;
  for (std::size_t i = 0; i < targets.size(); ++i)
    for (auto& sample : targets[i].samples) n += writers[i]->write(&sample);
  std::cerr << "swarm-spoof: raw: " << n << " samples written\n";
  for (auto* w : writers) w->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3.0));
  std::this_thread::sleep_for(std::chrono::seconds(1));
}

/// --observe: the ground truth's distinct steps, printed as JSON after DONE.
int run_observer(int domain, const std::string& wid, double timeout) {
  Shared sh;
  dds::Participant node(domain, "swarm-spoof-observer");
  Observer obs(node, sh, wid);
  Closer closer{node};
  if (!obs.await_mission(timeout)) {
    std::cerr << "swarm-spoof: observe: no mission from world " << wid << "\n";
    return 1;
  }
  obs.follow_truth();
  Closer closer2{node};
  const bool done = wait_for(sh, timeout, [&] { return sh.done; });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the last steps may follow DONE's sample
  std::lock_guard<std::mutex> l(sh.m);
  std::cout << "{\"steps\": " << sh.truth_steps.size() << ", \"first\": "
            << (sh.truth_steps.empty() ? -1 : static_cast<long>(*sh.truth_steps.begin())) << ", \"last\": "
            << (sh.truth_steps.empty() ? -1 : static_cast<long>(*sh.truth_steps.rbegin())) << "}" << std::endl;
  return done ? 0 : 1;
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
  double probe = 0;
  int agents = 4, probe_claim = 3;
  std::string secure_dir, as_name, report;
  app.add_option("--probe", probe, "probe every topic for this many seconds (DDS Security tests)");
  app.add_option("--agents", agents, "--probe: team size (sensor topics of ids 1..N)");
  app.add_option("--claim", probe_claim, "--probe: the agent id its shares and commands claim (default 3)");
  app.add_option("--report", report, "--probe: write the JSON report to this file (default stdout)");
  app.add_option("--secure", secure_dir, "DDS Security credentials folder (with --as)");
  app.add_option("--as", as_name, "whose credentials of --secure to use: world, agent-<id>, observer");
  bool unchecked = false;
  app.add_flag("--unchecked", unchecked,
               "hand the --secure files to Fast DDS without swarm's checks (does Fast DDS refuse them itself?)");
  AbuseOptions abuse;
  const std::vector<std::string> kinds{"share", "command", "status", "sensor", "relay"};
  std::vector<std::string> flood, oversize, raw;
  app.add_option("--flood", flood, "flood this topic kind (repeatable)")->check(CLI::IsMember(kinds));
  app.add_option("--count", abuse.count, "samples per flooded kind (default 100000)");
  app.add_flag("--distinct-ids", abuse.distinct_ids, "flood: a new unknown id per sample");
  app.add_option("--flood-at", abuse.at_step, "step at which the abuse starts (default 20)");
  app.add_option("--victim", abuse.victim, "agent id whose topics and id are abused (default 1)");
  app.add_option("--oversize", oversize, "one oversized sample of this kind (repeatable; also mission)")
      ->check(CLI::IsMember({"share", "command", "status", "sensor", "relay", "mission"}));
  app.add_option("--elements", abuse.elements, "elements of an oversized sample (default 10^7)");
  app.add_option("--raw", raw, "malformed raw CDR of this kind (repeatable)")->check(CLI::IsMember(kinds));
  int writers = 0;
  app.add_option("--writers", writers, "create this many writers of swarm/share and of swarm/status at --flood-at");
  bool observe = false;
  app.add_flag("--observe", observe, "print the ground-truth steps received, as JSON, after DONE");
  CLI11_PARSE(app, argc, argv);
  abuse.flood = {flood.begin(), flood.end()};
  abuse.oversize = {oversize.begin(), oversize.end()};
  abuse.raw = {raw.begin(), raw.end()};
  try {
    if (!secure_dir.empty() && unchecked) {
      const std::filesystem::path d(secure_dir);
      swarm::dds::use_credentials(swarm::dds::Credentials{d / "identity_ca.pem", d / "permissions_ca.pem",
                                                          d / "governance.p7s", d / as_name / "cert.pem",
                                                          d / as_name / "key.pem", d / as_name / "permissions.p7s"});
    } else if (!secure_dir.empty()) {
      swarm::dds::use_credentials(swarm::dds::load_credentials(secure_dir, as_name));
    }
    if (probe > 0) return run_probe(domain, wid, agents, probe_claim, probe, report);
    if (observe) return run_observer(domain, wid, timeout);
    if (forge_done) run_forger(domain, wid, timeout);
    if (preempt > 0) run_preempter(domain, wid, preempt, timeout);
    std::vector<std::thread> others;
    if (claim > 0) others.emplace_back([&] { run_rogue(domain, wid, claim, timeout); });
    if (!abuse.flood.empty()) others.emplace_back([&] { run_flood(domain, wid, abuse, timeout); });
    if (!abuse.oversize.empty()) others.emplace_back([&] { run_oversize(domain, wid, abuse, timeout); });
    if (!abuse.raw.empty()) others.emplace_back([&] { run_raw(domain, wid, abuse, timeout); });
    if (writers > 0) others.emplace_back([&] { run_writers(domain, wid, writers, abuse.at_step, timeout); });
    int rc = 0;
    if (id > 0) rc = run_agent(domain, wid, id, inject, timeout);
    for (auto& t : others) t.join();
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "swarm-spoof: " << e.what() << "\n";
    return 1;
  }
}
