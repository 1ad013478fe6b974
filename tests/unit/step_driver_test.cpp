// StepDriver (agent/step_driver.hpp), the agent's side of the step protocol, driven by
// hand: a fake clock (plain doubles), fake processes (PeerKey values) and real World
// readings. Every transition and every refusal of the layer, then two drivers against a
// real LockstepCoordinator.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "lockstep.hpp"
#include "step_driver.hpp"
#include "swarm/exit_codes.hpp"
#include "world.hpp"

namespace swarm {
namespace {

PeerKey key(std::uint8_t b) {
  PeerKey k{};
  k[0] = 0xB0;
  k[11] = b;
  return k;
}
const PeerKey W = key(0x10), W2 = key(0x20), SELF = key(1), OTHER = key(2), SELF3 = key(3);

MissionConfig small_mission(double step_timeout = 0.5, int max_steps = 500) {
  MissionConfig cfg;
  cfg.name = "driver";
  cfg.grid = {16, 12, 40.0};
  cfg.team.size = 2;
  cfg.team.uavs = {{5, 4, 0}, {11, 8, 180}};
  cfg.targets.count = 1;
  cfg.targets.cells = {{5, 4}};
  cfg.time.max_steps = max_steps;
  cfg.runtime.step_timeout_s = step_timeout;
  cfg.runtime.lost_after = 2;
  cfg.validate();
  return cfg;
}

/// small_mission with a third UAV: agent 1 has two neighbours.
MissionConfig trio_mission() {
  MissionConfig cfg = small_mission();
  cfg.team.size = 3;
  cfg.team.uavs.push_back({8, 6, 90});
  cfg.validate();
  return cfg;
}

MissionAnnouncement announce(const MissionConfig& cfg, const std::string& world_id = "w1") {
  MissionAnnouncement m;
  m.config_yaml = to_yaml(cfg);
  m.team_size = static_cast<std::uint32_t>(cfg.team.size);
  m.world_id = world_id;
  m.mission_hash = text_hash(m.config_yaml);
  return m;
}

StepDriver::Options opts(int id = 1, const std::string& filter = "", double wait = 30) {
  StepDriver::Options o;
  o.id = id;
  o.self = SELF;
  o.world_filter = filter;
  o.wait_timeout_s = wait;
  return o;
}

StatusMessage world_done(const std::string& detail, const std::string& world_id = "w1") {
  return {0, ProcessState::Done, 7, "", world_id, detail};
}

int count_notices(const std::vector<Notice>& ns, const std::string& sub) {
  int n = 0;
  for (const auto& x : ns) n += x.text.find(sub) != std::string::npos;
  return n;
}
std::string dump(const std::vector<Notice>& ns) {
  std::string s;
  for (const auto& n : ns) s += n.text + "\n";
  return s;
}
std::uint64_t rejected(const StepDriver& d, const std::string& k) {
  const auto all = d.rejections();
  const auto it = all.find(k);
  return it == all.end() ? 0 : it->second;
}

// A driver for agent 1 that accepted the mission of world "w1" (written by W) and is
// Running, plus the world's readings for agent 1.
struct Flying {
  MissionConfig cfg;
  World world;
  StepDriver d;
  SensorReading r0;
  std::vector<Notice> notices;

  explicit Flying(const MissionConfig& c = small_mission(), StepDriver::Options o = opts())
      : cfg(c), world(cfg), d(o, 0) {
    EXPECT_TRUE(d.on_mission(W, announce(cfg), 0));
    d.ready(0);
    EXPECT_EQ(d.state(), StepDriver::State::Running);
    for (auto& r : world.sense())
      if (r.agent == 1) r0 = r;
    r0.recipient = SELF;
  }
  SensorReading reading(std::uint32_t step) const {
    SensorReading r = r0;
    r.step = step;
    return r;
  }
  /// A relay of `step` without shares, with one delivery (nothing) for `dst` at process `to`.
  static Relay relay(std::uint32_t step, std::uint32_t dst = 1, const PeerKey& to = SELF) {
    return Relay{step, {}, {Delivery{dst, to, {}}}};
  }
  RejectReason read(std::uint32_t step, double now = 1) { return d.on_reading(W, reading(step), now); }
  /// An empty relay of `step` for us: an inbox without neighbours.
  RejectReason box(std::uint32_t step, double now = 1) { return d.on_relay(W, relay(step), now); }
  /// The world's relay of step 0 with the shares of agent 1 (`own`) and agents 2, 3, its
  /// deliveries addressed to this process (agent 1) and two others, as the coordinator does.
  Relay relay_with_neighbours(const Share& own) {
    std::vector<Share> shares{own};
    for (int id : {2, 3}) {
      Agent a(world.config(), id);
      for (auto& r : world.sense())
        if (static_cast<int>(r.agent) == id) shares.push_back(a.sense(r));
    }
    Relay r = world.relay_plan(shares);
    for (auto& dl : r.deliveries) dl.recipient = dl.dst == 1 ? SELF : key(static_cast<int>(40 + dl.dst));
    return r;
  }
  std::vector<Notice>& drain() {
    for (auto& n : d.take_notices()) notices.push_back(std::move(n));
    return notices;
  }
};

// ---------------------------------------------------------------- the mission

TEST(StepDriverMission, WorldFilterIgnoresOtherWorldsWithANotice) {
  const MissionConfig cfg = small_mission();
  StepDriver d(opts(1, "w1"), 0);
  EXPECT_EQ(d.state(), StepDriver::State::WaitingForMission);
  EXPECT_FALSE(d.on_mission(W2, announce(cfg, "w2"), 0));
  EXPECT_FALSE(d.on_mission(W2, announce(cfg, "w2"), 1));
  // step_driver.cpp: "the mission topic is the directory of every mission on the
  // domain: the others are expected, not suspicious, and not logged".
  auto ns = d.take_notices();
  EXPECT_EQ(count_notices(ns, "w2"), 0) << dump(ns);
  EXPECT_EQ(d.state(), StepDriver::State::WaitingForMission);
  EXPECT_EQ(d.world_id(), "");
  EXPECT_TRUE(d.on_mission(W, announce(cfg, "w1"), 2));
  EXPECT_EQ(d.state(), StepDriver::State::Matching);
  EXPECT_EQ(d.world_id(), "w1");
  EXPECT_EQ(d.world(), W);
  EXPECT_EQ(d.config().team.size, 2);
  EXPECT_EQ(d.config().grid.cells_x, 16);
  EXPECT_FALSE(d.tick(3, true).exit_code);
}

TEST(StepDriverMission, FirstMissionIsAcceptedAndLaterOnesIgnored) {
  const MissionConfig cfg = small_mission();
  StepDriver d(opts(), 0);
  EXPECT_TRUE(d.on_mission(W2, announce(cfg, "w2"), 0));
  EXPECT_EQ(d.world_id(), "w2");
  EXPECT_EQ(d.world(), W2);
  d.take_notices();
  EXPECT_FALSE(d.on_mission(W, announce(cfg, "w1"), 1));
  EXPECT_FALSE(d.on_mission(W2, announce(cfg, "w2"), 1)) << "the same mission again: nothing new";
  auto ns = d.take_notices();
  EXPECT_TRUE(ns.empty()) << "other missions are expected and not logged\n" << dump(ns);
  EXPECT_EQ(d.world_id(), "w2");
  EXPECT_EQ(d.state(), StepDriver::State::Matching);
}

TEST(StepDriverMission, InvalidWorldIdIsIgnored) {
  const MissionConfig cfg = small_mission();
  StepDriver d(opts(), 0);
  EXPECT_FALSE(d.on_mission(W, announce(cfg, "bad id!"), 0));
  EXPECT_FALSE(d.on_mission(W, announce(cfg, ""), 0));
  EXPECT_FALSE(d.on_mission(W, announce(cfg, std::string(65, 'a')), 0));
  auto ns = d.take_notices();
  EXPECT_EQ(count_notices(ns, "invalid world id"), 3) << dump(ns);
  EXPECT_EQ(d.state(), StepDriver::State::WaitingForMission);
  EXPECT_FALSE(d.tick(1, true).exit_code);
  EXPECT_TRUE(d.on_mission(W, announce(cfg, "w.1_A-z"), 1));
}

TEST(StepDriverMission, UnparsableConfigExitsWithBadInput) {
  StepDriver d(opts(), 0);
  MissionAnnouncement m = announce(small_mission());
  m.config_yaml = "grid: [1, 2\n  : {";
  m.mission_hash = text_hash(m.config_yaml);
  EXPECT_FALSE(d.on_mission(W, m, 0));
  auto ns = d.take_notices();
  EXPECT_EQ(count_notices(ns, "mission rejected"), 1) << dump(ns);
  const auto t = d.tick(0.1, true);
  ASSERT_TRUE(t.exit_code);
  EXPECT_EQ(*t.exit_code, kExitBadInput);
  EXPECT_FALSE(t.announce);
  EXPECT_FALSE(d.on_mission(W, announce(small_mission()), 0.2)) << "the driver is on its way out";
  EXPECT_EQ(*d.tick(0.3, true).exit_code, kExitBadInput);
}

TEST(StepDriverMission, InvalidConfigExitsWithBadInput) {
  StepDriver d(opts(), 0);
  MissionAnnouncement m = announce(small_mission());
  m.config_yaml = "grid:\n  cells_x: 1\n";
  EXPECT_FALSE(d.on_mission(W, m, 0));
  EXPECT_EQ(*d.tick(0.1, true).exit_code, kExitBadInput);
}

TEST(StepDriverMission, IdBeyondTeamSizeExitsWithBadInput) {
  StepDriver d(opts(3), 0);
  EXPECT_FALSE(d.on_mission(W, announce(small_mission()), 0));
  auto ns = d.take_notices();
  EXPECT_EQ(count_notices(ns, "--id 3 is not in this mission's team (team.size = 2)"), 1) << dump(ns);
  EXPECT_EQ(*d.tick(0.1, true).exit_code, kExitBadInput);
}

TEST(StepDriverMission, HashMismatchIsWarnedButTheMissionAccepted) {
  StepDriver d(opts(), 0);
  MissionAnnouncement m = announce(small_mission());
  const std::string announced = m.mission_hash;
  m.mission_hash = "ffffffffffffffff";
  EXPECT_TRUE(d.on_mission(W, m, 0));
  auto ns = d.take_notices();
  EXPECT_EQ(count_notices(ns, "mission hash mismatch: computed " + announced + ", announced ffffffffffffffff"), 1)
      << dump(ns);
  EXPECT_EQ(d.ready(0).mission_hash, announced) << "READY carries the hash of the text flown";
}

TEST(StepDriverReady, ReadyEntersRunningAndIsAcceptedByTheWorld) {
  const MissionConfig cfg = small_mission();
  World world(cfg);
  LockstepCoordinator co(world, "w1", {}, [](int, const PeerKey&) { return true; });
  StepDriver d(opts(), 0);
  ASSERT_TRUE(d.on_mission(W, co.announcement(), 0));
  EXPECT_EQ(d.state(), StepDriver::State::Matching);
  EXPECT_FALSE(d.work().share) << "nothing before ready()";
  const StatusMessage r = d.ready(1);
  EXPECT_EQ(d.state(), StepDriver::State::Running);
  EXPECT_EQ(r.agent, 1u);
  EXPECT_EQ(r.state, ProcessState::Ready);
  EXPECT_EQ(r.step, 0u);
  EXPECT_EQ(r.world_id, "w1");
  EXPECT_EQ(r.mission_hash, co.announcement().mission_hash);
  EXPECT_TRUE(co.on_status(SELF, r, 1));
  ASSERT_NE(co.holder(1), nullptr);
  EXPECT_EQ(*co.holder(1), SELF);
  EXPECT_TRUE(co.rejections().empty());
  const StatusMessage s = d.stopping("signal");
  EXPECT_EQ(s.state, ProcessState::Stopping);
  EXPECT_EQ(s.detail, "signal");
  EXPECT_EQ(s.agent, 1u);
}

TEST(StepDriverReady, AReadingBeforeReadyIsSensedOnceRunning) {
  const MissionConfig cfg = small_mission();
  World world(cfg);
  StepDriver d(opts(), 0);
  ASSERT_TRUE(d.on_mission(W, announce(cfg), 0));
  SensorReading r = world.sense()[0];
  r.recipient = SELF;
  EXPECT_EQ(d.on_reading(W, SensorReading(r), 0), RejectReason::Ok);
  EXPECT_FALSE(d.work().share);
  d.ready(0);
  const auto w = d.work();
  ASSERT_TRUE(w.share);
  EXPECT_EQ(w.share->src, 1u);
}

// ---------------------------------------------------------------- status

TEST(StepDriverStatus, DoneFromAnotherParticipantIsRefusedAndDoesNotEndTheDriver) {
  Flying f;
  EXPECT_EQ(f.d.on_status(W2, world_done("complete")), RejectReason::ForeignParticipant);
  EXPECT_EQ(rejected(f.d, "status.foreign_participant"), 1u);
  EXPECT_EQ(f.d.on_status(W, world_done("complete", "w2")), RejectReason::ForeignWorld);
  EXPECT_EQ(rejected(f.d, "status.foreign_world"), 1u);
  EXPECT_EQ(f.d.on_status(W2, {2, ProcessState::Done, 0, "", "w1", "x"}), RejectReason::Ok)
      << "other agents' states are no business of ours";
  const auto t = f.d.tick(0.5, true);
  EXPECT_FALSE(t.exit_code);
  EXPECT_FALSE(t.announce);
  EXPECT_EQ(f.d.state(), StepDriver::State::Running);
  EXPECT_EQ(f.read(0), RejectReason::Ok);
  EXPECT_TRUE(f.d.work().share);
  EXPECT_EQ(count_notices(f.drain(), "a world status not written by our world"), 1) << dump(f.notices);
}

TEST(StepDriverStatus, DoneFromTheWorldEndsWithTheExitCodeOfItsDetail) {
  const std::vector<std::pair<std::string, int>> cases = {
      {"complete", kExitComplete},
      {"step_limit", kExitComplete},
      {"aborted: interrupted", kExitInterrupted},
      {"aborted: every agent lost", kExitFailure},
      {"aborted: handshake timeout: not every agent became READY", kExitFailure},
  };
  for (const auto& [detail, code] : cases) {
    Flying f;
    f.read(0);
    f.d.work();
    EXPECT_EQ(f.d.on_status(W, world_done(detail)), RejectReason::Ok) << detail;
    EXPECT_EQ(f.d.state(), StepDriver::State::Running) << "decided at the next tick";
    const auto t = f.d.tick(1, true);
    ASSERT_TRUE(t.exit_code) << detail;
    EXPECT_EQ(*t.exit_code, code) << detail;
    ASSERT_TRUE(t.announce) << detail;
    EXPECT_EQ(t.announce->state, ProcessState::Stopping);
    EXPECT_EQ(t.announce->agent, 1u);
    EXPECT_EQ(t.announce->world_id, "w1");
    EXPECT_EQ(t.announce->mission_hash, text_hash(to_yaml(f.cfg)));
    EXPECT_EQ(f.d.state(), StepDriver::State::Finished);
    EXPECT_EQ(count_notices(f.drain(), "mission DONE at step 7: " + detail), 1) << dump(f.notices);
    const auto again = f.d.tick(2, true);
    EXPECT_EQ(again.exit_code, t.exit_code) << detail;
    EXPECT_FALSE(again.announce) << "STOPPING once";
    EXPECT_EQ(f.read(1), RejectReason::Ok) << "ignored once finished";
    EXPECT_FALSE(f.d.work().share);
  }
}

TEST(StepDriverStatus, InterruptedMissionOfARealCoordinatorIsAcknowledged) {
  const MissionConfig cfg = small_mission();
  World world(cfg);
  LockstepCoordinator co(world, "w1", {}, [](int, const PeerKey&) { return true; });
  StepDriver d1(opts(1), 0), d2(StepDriver::Options{2, OTHER, "", 30}, 0);
  ASSERT_TRUE(d1.on_mission(W, co.announcement(), 0));
  ASSERT_TRUE(d2.on_mission(W, co.announcement(), 0));
  co.on_status(SELF, d1.ready(0), 0);
  co.on_status(OTHER, d2.ready(0), 0);
  ASSERT_TRUE(co.ready_to_start());
  co.start(0);
  co.abort("interrupted");
  const StatusMessage done = co.done_status();
  for (auto* d : {&d1, &d2}) {
    EXPECT_EQ(d->on_status(W, done), RejectReason::Ok);
    const auto t = d->tick(1, true);
    ASSERT_TRUE(t.exit_code);
    EXPECT_EQ(*t.exit_code, kExitInterrupted);
    ASSERT_TRUE(t.announce);
    EXPECT_FALSE(co.done_acknowledged());
    EXPECT_TRUE(co.on_status(d == &d1 ? SELF : OTHER, *t.announce, 1));
  }
  EXPECT_TRUE(co.done_acknowledged());
  EXPECT_TRUE(co.rejections().empty());
}

// ---------------------------------------------------------------- readings

TEST(StepDriverReading, RefusalsAreCountedUnderTheirKeys) {
  Flying f;
  EXPECT_EQ(f.d.on_reading(W2, f.reading(0), 1), RejectReason::ForeignParticipant);
  SensorReading r = f.reading(0);
  r.agent = 2;
  EXPECT_EQ(f.d.on_reading(W, SensorReading(r), 1), RejectReason::WrongRecipient) << "for another agent id";
  r = f.reading(0);
  r.recipient = OTHER;
  EXPECT_EQ(f.d.on_reading(W, SensorReading(r), 1), RejectReason::WrongRecipient) << "for another process";
  r = f.reading(0);
  r.pose.cell.m = 99;
  EXPECT_EQ(f.d.on_reading(W, SensorReading(r), 1), RejectReason::BadPose);
  r = f.reading(0);
  r.pose.heading = 8;
  EXPECT_EQ(f.d.on_reading(W, SensorReading(r), 1), RejectReason::BadPose);
  r = f.reading(0);
  r.observations.push_back({16 * 12, true});
  EXPECT_EQ(f.d.on_reading(W, SensorReading(r), 1), RejectReason::BadObservation);
  EXPECT_FALSE(f.d.work().share) << "nothing admitted";
  EXPECT_EQ(f.read(0), RejectReason::Ok);
  EXPECT_TRUE(f.d.work().share);
  EXPECT_EQ(f.read(0), RejectReason::WrongStep) << "the step sensed";
  EXPECT_EQ(rejected(f.d, "reading.foreign_participant"), 1u);
  EXPECT_EQ(rejected(f.d, "reading.wrong_recipient"), 2u);
  EXPECT_EQ(rejected(f.d, "reading.bad_pose"), 2u);
  EXPECT_EQ(rejected(f.d, "reading.bad_observation"), 1u);
  EXPECT_EQ(rejected(f.d, "reading.wrong_step"), 1u);
  auto& ns = f.drain();
  EXPECT_EQ(count_notices(ns, "bad_pose"), 1) << "logged once per key\n" << dump(ns);
  EXPECT_EQ(count_notices(ns, "ignoring a reading: wrong_recipient (for agent 2)"), 1) << dump(ns);
}

TEST(StepDriverReading, AFloodIsCountedLoggedOnceAndSummarisedOncePerSecondByTick) {
  Flying f;
  f.drain();
  f.notices.clear();
  for (int i = 0; i < 10000; ++i) f.d.on_reading(key(9), f.reading(1), 1);  // not our world
  f.d.on_undecodable(MessageKind::Relay, RejectReason::BadEncoding, 2);
  EXPECT_EQ(rejected(f.d, "reading.foreign_participant"), 10000u);
  EXPECT_EQ(rejected(f.d, "relay.bad_encoding"), 2u);
  f.d.tick(1.0, true);
  auto& ns = f.drain();
  EXPECT_EQ(count_notices(ns, "foreign_participant"), 2) << "the first in full, then the summary\n" << dump(ns);
  EXPECT_EQ(count_notices(ns, "refused so far: reading.foreign_participant 9999, relay.bad_encoding 1"), 1) << dump(ns);
  f.d.on_reading(key(9), f.reading(1), 1.2);
  f.d.tick(1.5, true);
  EXPECT_EQ(count_notices(f.d.take_notices(), "refused "), 0) << "at most one summary a second";
  f.d.tick(2.1, true);
  const auto later = f.d.take_notices();
  EXPECT_EQ(count_notices(later, "refused in the last 1.1 s: reading.foreign_participant 1"), 1) << dump(later);
  EXPECT_EQ(f.read(0), RejectReason::Ok) << "the world's own samples still pass";
}

TEST(StepDriverReading, NewestReadingWins) {
  Flying f;
  EXPECT_EQ(f.read(0), RejectReason::Ok);
  EXPECT_EQ(f.read(1), RejectReason::Ok);
  EXPECT_EQ(f.d.superseded_readings(), 1u);
  EXPECT_EQ(f.read(0), RejectReason::WrongStep) << "older than the queued one";
  EXPECT_EQ(f.read(1), RejectReason::WrongStep) << "the queued one again";
  const auto w = f.d.work();
  ASSERT_TRUE(w.share);
  EXPECT_EQ(w.share->step, 1u) << "senses only the newest";
  EXPECT_EQ(w.share->src, 1u);
  EXPECT_EQ(w.share->pose, f.r0.pose);
  EXPECT_FALSE(f.d.work().share) << "sensed once";
  EXPECT_EQ(f.d.superseded_readings(), 1u);
  EXPECT_EQ(f.read(3), RejectReason::Ok);
  EXPECT_EQ(count_notices(f.drain(), "step 3 follows step 1: missed steps in between"), 1) << dump(f.notices);
  EXPECT_EQ(f.d.superseded_readings(), 1u);
}

// ---------------------------------------------------------------- inboxes

TEST(StepDriverInbox, InboxOfTheSensedStepGivesTheCommand) {
  Flying f(trio_mission());
  f.read(0);
  auto w = f.d.work();
  ASSERT_TRUE(w.share);
  EXPECT_FALSE(w.output) << "no relay yet";
  // The real relay: the world relays agents 2 and 3's shares to agent 1, in one sample.
  Relay r = f.relay_with_neighbours(*w.share);
  ASSERT_EQ(r.shares.size(), 3u) << "each share once";
  ASSERT_EQ(r.deliveries.size(), 3u) << "one delivery per active agent";
  const Delivery* mine = delivery_for(r, 1);
  ASSERT_TRUE(mine);
  EXPECT_EQ(mine->shares, (std::vector<std::uint32_t>{1, 2})) << "agents 2 and 3's shares, by index";
  EXPECT_EQ(f.d.on_relay(W, std::move(r), 1), RejectReason::Ok);
  w = f.d.work();
  EXPECT_FALSE(w.share);
  ASSERT_TRUE(w.output);
  EXPECT_EQ(w.output->command.agent, 1u);
  EXPECT_EQ(w.output->command.step, 0u);
  EXPECT_EQ(w.output->command.stats.neighbours, 2u);
  EXPECT_EQ(check_message(*w.output, shape_of(f.cfg)), RejectReason::Ok);
  EXPECT_EQ(f.d.steps(), 1u);
  w = f.d.work();
  EXPECT_FALSE(w.share);
  EXPECT_FALSE(w.output) << "acted once";
  EXPECT_TRUE(f.d.rejections().empty()) << "the other agents' deliveries are no refusal";
}

// The relay carries every share of the step; the agent fuses only those its delivery names.
TEST(StepDriverInbox, OnlyTheDeliveredSharesAreFused) {
  Flying f(trio_mission());
  f.read(0);
  const auto w = f.d.work();
  Relay r = f.relay_with_neighbours(*w.share);
  ASSERT_EQ(r.shares.size(), 3u);
  r.deliveries[0].shares = {2};  // agent 3's only
  r.deliveries[1].shares = {0, 2};  // agent 2 hears agents 1 and 3: not ours
  EXPECT_EQ(f.d.on_relay(W, std::move(r), 1), RejectReason::Ok);
  const auto out = f.d.work().output;
  ASSERT_TRUE(out);
  EXPECT_EQ(out->command.stats.neighbours, 1u) << "agent 2's share was relayed but not delivered to us";
  EXPECT_EQ(out->command.stats.rejected, 0u);
}

TEST(StepDriverInbox, DeliveryOfAShareTheRelayLacksGivesNoCommand) {
  Flying f(trio_mission());
  f.read(0);
  const auto w = f.d.work();
  Relay r = f.relay_with_neighbours(*w.share);
  r.shares.erase(r.shares.begin() + 1);  // agent 2's; our delivery still names {1, 2}
  EXPECT_EQ(f.d.on_relay(W, std::move(r), 1), RejectReason::NotRelayed);
  EXPECT_FALSE(f.d.work().output) << "index 2 is past the relay";
  EXPECT_EQ(rejected(f.d, "relay.not_relayed"), 1u);
  EXPECT_EQ(f.d.steps(), 0u);
}

TEST(StepDriverInbox, RelayRefusalsAreCountedUnderTheirKeys) {
  Flying f(trio_mission());
  Share s;
  s.src = 2;
  Share older = s;
  older.step = 0;
  s.step = 1;
  Share own = s;
  own.src = 1;
  const Delivery to_us{1, SELF, {0}};
  EXPECT_EQ(f.d.on_relay(W2, Relay{0, {s}, {to_us}}, 1), RejectReason::ForeignParticipant) << "another participant";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s, s}, {to_us}}, 1), RejectReason::Duplicate);
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s, older}, {to_us}}, 1), RejectReason::Duplicate) << "(src, step) not ascending";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {older, s}, {Delivery{1, SELF, {0, 1}}}}, 1), RejectReason::Duplicate)
      << "two shares of one source delivered";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {own, s}, {Delivery{1, SELF, {0, 1}}}}, 1), RejectReason::BadLink)
      << "our own share delivered to us";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s}, {Delivery{1, SELF, {1}}}}, 1), RejectReason::NotRelayed) << "past the relay";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s}, {Delivery{1, SELF, {1, 0}}}}, 1), RejectReason::Duplicate) << "not ascending";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s}, {Delivery{1, SELF, {0, 0}}}}, 1), RejectReason::Duplicate) << "twice";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s}, {Delivery{2, OTHER, {}}, to_us}}, 1), RejectReason::Duplicate)
      << "deliveries not in dst order";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s}, {to_us, to_us}}, 1), RejectReason::Duplicate) << "two deliveries for us";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s}, {to_us, Delivery{7, OTHER, {}}}}, 1), RejectReason::UnknownId)
      << "a delivery for an id not in the team";
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s}, {Delivery{1, OTHER, {0}}}}, 1), RejectReason::WrongRecipient)
      << "our id, another process";
  s.src = 99;
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {s}, {to_us}}, 1), RejectReason::UnknownId);
  EXPECT_EQ(rejected(f.d, "relay.foreign_participant"), 1u);
  EXPECT_EQ(rejected(f.d, "relay.duplicate"), 7u);
  EXPECT_EQ(rejected(f.d, "relay.bad_link"), 1u);
  EXPECT_EQ(rejected(f.d, "relay.not_relayed"), 1u);
  EXPECT_EQ(rejected(f.d, "relay.unknown_id"), 2u);
  EXPECT_EQ(rejected(f.d, "relay.wrong_recipient"), 1u);
  f.read(0);
  EXPECT_FALSE(f.d.work().output) << "none of those was kept";
}

TEST(AssembleInbox, TheDeliveredSharesInOrderOrNothing) {
  // Relay of step 4 (with a bitrate cap a src may come with shares of two steps):
  // index 0: src 1 step 4, 1: src 3 step 2, 2: src 3 step 4, 3: src 4 step 4.
  Relay relay{4, {}, {}};
  for (auto [src, step] : {std::pair{1u, 4u}, {3u, 2u}, {3u, 4u}, {4u, 4u}}) {
    Share s;
    s.src = src;
    s.step = step;
    relay.shares.push_back(s);
  }
  relay.deliveries = {Delivery{1, OTHER, {1, 3}}, Delivery{2, SELF, {1, 3}}};
  ASSERT_EQ(check_message(relay, MissionShape{4, 2, 2}), RejectReason::Ok);
  ASSERT_EQ(delivery_for(relay, 2), &relay.deliveries[1]);
  EXPECT_EQ(delivery_for(relay, 3), nullptr);
  Inbox box;
  EXPECT_EQ(assemble_inbox(relay, *delivery_for(relay, 2), box), RejectReason::Ok);
  EXPECT_EQ(box.step, 4u);
  EXPECT_EQ(box.dst, 2u);
  EXPECT_EQ(box.recipient, SELF);
  ASSERT_EQ(box.shares.size(), 2u);
  EXPECT_EQ(box.shares[0].src, 3u);
  EXPECT_EQ(box.shares[0].step, 2u) << "the share the delivery names, not src 3's newest";
  EXPECT_EQ(box.shares[1].src, 4u);
  Inbox untouched;
  EXPECT_EQ(assemble_inbox(relay, Delivery{2, SELF, {0, 4}}, untouched), RejectReason::NotRelayed) << "past the end";
  EXPECT_TRUE(untouched.shares.empty());
  EXPECT_EQ(assemble_inbox(relay, Delivery{2, SELF, {1, 2}}, untouched), RejectReason::Duplicate) << "src 3 twice";
  EXPECT_EQ(assemble_inbox(relay, Delivery{1, SELF, {0}}, untouched), RejectReason::BadLink) << "its own share";
  EXPECT_TRUE(untouched.shares.empty());
}

TEST(AssembleInbox, FromAnRvalueRelayTheSameSharesMovedOutAndARefusalLeavesItWhole) {
  Relay relay{4, {}, {}};
  for (std::uint32_t src : {1u, 3u, 4u}) {
    Share s;
    s.src = src;
    s.step = 4;
    s.payload.assign(10 * src, static_cast<std::uint8_t>(src));
    relay.shares.push_back(s);
  }
  relay.deliveries = {Delivery{2, SELF, {0, 2}}};
  Inbox copied, moved, untouched;
  ASSERT_EQ(assemble_inbox(relay, relay.deliveries[0], copied), RejectReason::Ok);
  Relay bad = relay;
  EXPECT_EQ(assemble_inbox(std::move(bad), Delivery{2, SELF, {0, 5}}, untouched), RejectReason::NotRelayed);
  EXPECT_TRUE(untouched.shares.empty());
  EXPECT_EQ(bad.shares[0].payload.size(), 10u) << "refused before anything was moved";
  ASSERT_EQ(assemble_inbox(std::move(relay), relay.deliveries[0], moved), RejectReason::Ok);
  ASSERT_EQ(moved.shares.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(moved.shares[i].src, copied.shares[i].src);
    EXPECT_EQ(moved.shares[i].payload, copied.shares[i].payload);
  }
  EXPECT_TRUE(relay.shares[0].payload.empty()) << "moved, not copied";  // NOLINT(bugprone-use-after-move)
  EXPECT_EQ(relay.shares[1].payload.size(), 30u) << "a share not named stays";
}

TEST(StepDriverInbox, InboxBeforeTheReadingIsKept) {
  Flying f;
  EXPECT_EQ(f.box(0), RejectReason::Ok);
  EXPECT_FALSE(f.d.work().output) << "nothing sensed yet";
  f.read(0);
  const auto w = f.d.work();
  EXPECT_TRUE(w.share);
  ASSERT_TRUE(w.output);
  EXPECT_EQ(w.output->command.step, 0u);
}

TEST(StepDriverInbox, RefusalsAreCountedUnderTheirKeys) {
  Flying f;
  EXPECT_EQ(f.d.on_relay(W2, f.relay(0), 1), RejectReason::ForeignParticipant);
  EXPECT_EQ(f.d.on_relay(W, f.relay(0, 1, OTHER), 1), RejectReason::WrongRecipient);
  EXPECT_EQ(rejected(f.d, "relay.foreign_participant"), 1u);
  EXPECT_EQ(rejected(f.d, "relay.wrong_recipient"), 1u);
  // No delivery for us: a step the world does not count us in. Nothing to refuse, nothing kept.
  EXPECT_EQ(f.d.on_relay(W, f.relay(0, 2, OTHER), 1), RejectReason::Ok);
  EXPECT_EQ(f.d.on_relay(W, Relay{0, {}, {}}, 1), RejectReason::Ok);
  EXPECT_EQ(f.d.rejections().size(), 2u);
  f.read(0);
  EXPECT_FALSE(f.d.work().output) << "none of those was kept";
  EXPECT_EQ(f.box(0), RejectReason::Ok) << "not even as the step's relay";
  EXPECT_TRUE(f.d.work().output);
}

TEST(StepDriverInbox, StaleAndRepeatedInboxesAreRefused) {
  Flying f;
  EXPECT_EQ(f.box(1), RejectReason::Ok);  // queued before step 3 is sensed
  EXPECT_EQ(f.box(1), RejectReason::WrongStep) << "already queued";
  f.read(3);
  ASSERT_TRUE(f.d.work().share);
  EXPECT_EQ(f.box(1), RejectReason::WrongStep) << "older than the step sensed (dropped by work)";
  EXPECT_EQ(f.box(2), RejectReason::WrongStep) << "older than the step sensed";
  EXPECT_EQ(f.box(5), RejectReason::Ok) << "a later step is kept";
  EXPECT_EQ(f.box(3), RejectReason::Ok);
  auto w = f.d.work();
  ASSERT_TRUE(w.output);
  EXPECT_EQ(w.output->command.step, 3u);
  EXPECT_EQ(f.box(3), RejectReason::WrongStep) << "acted";
  EXPECT_EQ(rejected(f.d, "relay.wrong_step"), 4u);
  f.read(5);
  w = f.d.work();
  ASSERT_TRUE(w.output);
  EXPECT_EQ(w.output->command.step, 5u);
  EXPECT_EQ(f.d.steps(), 2u);
}

TEST(StepDriverInbox, QueueKeepsAtMostEight) {
  Flying f;
  for (std::uint32_t k = 0; k < 10; ++k) EXPECT_EQ(f.box(k), RejectReason::Ok) << k;
  // Steps 0 and 1 were dropped (oldest first), 2..9 kept.
  f.read(0);
  EXPECT_FALSE(f.d.work().output) << "inbox 0 was dropped";
  f.read(1);
  EXPECT_FALSE(f.d.work().output) << "inbox 1 was dropped";
  for (std::uint32_t k = 2; k < 10; ++k) {
    f.read(k);
    const auto w = f.d.work();
    ASSERT_TRUE(w.output) << "inbox " << k << " was kept";
    EXPECT_EQ(w.output->command.step, k);
  }
  EXPECT_EQ(f.d.steps(), 8u);
}

// ---------------------------------------------------------------- tick

TEST(StepDriverTick, SilenceReannouncesReadyAfterTwiceTheStepTimeout) {
  Flying f(small_mission(/*step_timeout=*/2.0));  // re-announce after max(1, 4) = 4 s
  f.d.ready(10);
  EXPECT_FALSE(f.d.tick(13.9, true).announce);
  auto t = f.d.tick(14.1, true);
  ASSERT_TRUE(t.announce);
  EXPECT_EQ(t.announce->state, ProcessState::Ready);
  EXPECT_EQ(t.announce->agent, 1u);
  EXPECT_EQ(t.announce->world_id, "w1");
  EXPECT_FALSE(t.exit_code);
  EXPECT_FALSE(f.d.tick(15, true).announce) << "just announced";
  EXPECT_FALSE(f.d.tick(18.0, true).announce);
  EXPECT_TRUE(f.d.tick(18.2, true).announce);
  EXPECT_EQ(f.read(0, 19), RejectReason::Ok);  // the world speaks
  EXPECT_FALSE(f.d.tick(22.5, true).announce);
  EXPECT_TRUE(f.d.tick(23.1, true).announce);
  EXPECT_EQ(f.box(0, 24), RejectReason::Ok);  // an inbox counts as the world speaking too
  EXPECT_FALSE(f.d.tick(27.9, true).announce);
}

TEST(StepDriverTick, SilenceReannouncesReadyAfterAtLeastOneSecond) {
  Flying f(small_mission(/*step_timeout=*/0.1));  // max(1, 0.2) = 1 s
  f.d.ready(0);
  EXPECT_FALSE(f.d.tick(0.5, true).announce);
  EXPECT_FALSE(f.d.tick(0.95, true).announce);
  EXPECT_TRUE(f.d.tick(1.05, true).announce);
}

TEST(StepDriverTick, LongSilenceExitsAfterTwentyStepTimeouts) {
  Flying f(small_mission(/*step_timeout=*/2.0), opts(1, "", /*wait=*/5));  // max(5, 40) = 40 s
  f.d.ready(0);
  EXPECT_FALSE(f.d.tick(39.9, true).exit_code);
  const auto t = f.d.tick(40.1, true);
  ASSERT_TRUE(t.exit_code);
  EXPECT_EQ(*t.exit_code, kExitFailure);
  EXPECT_EQ(count_notices(f.drain(), "no message from the world for 40 s"), 1) << dump(f.notices);
  EXPECT_EQ(*f.d.tick(41, true).exit_code, kExitFailure);
}

TEST(StepDriverTick, LongSilenceExitsAfterTheWaitTimeout) {
  Flying f(small_mission(/*step_timeout=*/0.5), opts(1, "", /*wait=*/30));  // max(30, 10) = 30 s
  f.d.ready(0);
  EXPECT_EQ(f.read(0, 5), RejectReason::Ok);
  f.d.work();
  EXPECT_FALSE(f.d.tick(34.9, true).exit_code);
  EXPECT_EQ(*f.d.tick(35.1, true).exit_code, kExitFailure);
}

TEST(StepDriverTick, WorldGoneExitsWithFailure) {
  Flying f;
  EXPECT_FALSE(f.d.tick(0.1, true).exit_code);
  const auto t = f.d.tick(0.2, /*world_present=*/false);
  ASSERT_TRUE(t.exit_code);
  EXPECT_EQ(*t.exit_code, kExitFailure);
  EXPECT_EQ(count_notices(f.drain(), "the world disappeared"), 1);

  // Also while matching (before ready()).
  StepDriver d(opts(), 0);
  ASSERT_TRUE(d.on_mission(W, announce(small_mission()), 0));
  EXPECT_EQ(*d.tick(0.1, false).exit_code, kExitFailure);
}

TEST(StepDriverTick, NoMissionWithinWaitTimeoutExitsWithFailure) {
  StepDriver d(opts(1, "", 30), 100);
  EXPECT_FALSE(d.tick(110, false).exit_code) << "no world yet is no reason to leave";
  EXPECT_FALSE(d.tick(129.9, true).exit_code);
  const auto t = d.tick(130.1, true);
  ASSERT_TRUE(t.exit_code);
  EXPECT_EQ(*t.exit_code, kExitFailure);
  auto ns = d.take_notices();
  EXPECT_EQ(count_notices(ns, "no mission within 30 s"), 1) << dump(ns);
}

// ---------------------------------------------------------------- with a real coordinator

// Two drivers, a coordinator and a broadcast bus: every process sees every sample.
struct Bus {
  MissionConfig cfg;
  World world;
  std::set<std::pair<int, PeerKey>> matched;
  LockstepCoordinator co;
  std::map<PeerKey, std::unique_ptr<StepDriver>> procs;  // alive processes

  explicit Bus(const MissionConfig& c)
      : cfg(c), world(cfg), co(world, "w1", {10.0, 0.0}, [this](int id, const PeerKey& p) { return matched.count({id, p}) > 0; }) {}

  StepDriver& spawn(int id, const PeerKey& self, double now) {
    auto& d = procs[self] = std::make_unique<StepDriver>(StepDriver::Options{id, self, "", 30}, now);
    EXPECT_TRUE(d->on_mission(W, co.announcement(), now));
    matched.insert({id, self});
    co.on_status(self, d->ready(now), now);
    return *d;
  }
  void step(double t) {
    auto st = co.begin_step(t);
    ASSERT_FALSE(st.idle);
    for (auto& r : st.readings)
      for (auto& [k, d] : procs) d->on_reading(W, SensorReading(r), t);
    for (auto& [k, d] : procs) {
      if (auto w = d->work(); w.share) {
        EXPECT_TRUE(co.on_share(k, std::move(*w.share), 1).accepted());
      }
    }
    const Relay relay = co.relay(t);
    for (auto& [k, d] : procs) d->on_relay(W, Relay(relay), t);
    for (auto& [k, d] : procs) {
      if (auto w = d->work(); w.output) {
        EXPECT_TRUE(co.on_command(k, std::move(*w.output), 1).accepted());
      }
    }
    co.finish(t);
    for (auto& [k, d] : procs) {
      const auto tk = d->tick(t, true);
      EXPECT_FALSE(tk.exit_code);
      if (tk.announce) co.on_status(k, *tk.announce, t);
    }
  }
  void end(double t) {
    const StatusMessage done = co.done_status();
    for (auto& [k, d] : procs) {
      EXPECT_EQ(d->on_status(W, done), RejectReason::Ok);
      const auto tk = d->tick(t, true);
      ASSERT_TRUE(tk.exit_code);
      EXPECT_EQ(*tk.exit_code, kExitComplete) << done.detail;
      ASSERT_TRUE(tk.announce);
      co.on_status(k, *tk.announce, t);
    }
  }
};

TEST(StepDriverEndToEnd, TwoDriversFlyAMissionToItsStepLimit) {
  Bus bus(small_mission(0.5, /*max_steps=*/6));
  StepDriver& d1 = bus.spawn(1, SELF, 0);
  StepDriver& d2 = bus.spawn(2, OTHER, 0);
  ASSERT_TRUE(bus.co.ready_to_start());
  EXPECT_EQ(d1.on_status(W, bus.co.start(0)), RejectReason::Ok);
  for (int k = 0; !bus.co.done() && k < 20; ++k) bus.step(0.1 * k);
  ASSERT_TRUE(bus.co.done());
  EXPECT_EQ(bus.world.status(), MissionStatus::StepLimit);
  bus.end(1);
  EXPECT_TRUE(bus.co.done_acknowledged());
  EXPECT_EQ(d1.steps(), 6u);
  EXPECT_EQ(d2.steps(), 6u);
  EXPECT_EQ(d1.superseded_readings(), 0u);
  // The only refusals: the other agent's readings (the bus gives every reading to every
  // driver); the relay's other deliveries are no refusal.
  for (const auto* d : {&d1, &d2})
    for (const auto& [k, v] : d->rejections()) EXPECT_EQ(k, "reading.wrong_recipient");
  EXPECT_TRUE(bus.co.rejections().empty());
}

TEST(StepDriverEndToEnd, RestartedDriverTakesOverFromAKilledOne) {
  Bus bus(small_mission(0.5, /*max_steps=*/12));
  bus.spawn(1, SELF, 0);
  StepDriver& d2 = bus.spawn(2, OTHER, 0);
  ASSERT_TRUE(bus.co.ready_to_start());
  bus.co.start(0);
  bus.step(0);
  bus.step(0.1);
  bus.procs.erase(SELF);                         // killed; its endpoints linger (lease)
  StepDriver& d1b = bus.spawn(1, SELF3, 0.15);  // the restarted process
  EXPECT_EQ(bus.co.rejections().at("ready.duplicate_id"), 1u);
  for (int k = 2; !bus.co.done() && k < 30; ++k) bus.step(0.1 * k);
  ASSERT_TRUE(bus.co.done());
  EXPECT_EQ(*bus.co.holder(1), SELF3);
  EXPECT_GE(rejected(d1b, "reading.wrong_recipient"), 1u) << "readings for agent 1 addressed to the killed process";
  EXPECT_GE(rejected(d1b, "relay.wrong_recipient"), 1u) << "agent 1's deliveries addressed to the killed process";
  EXPECT_GE(d1b.steps(), 5u) << "flew after the takeover";
  EXPECT_EQ(d2.steps(), 12u);
  bus.end(2);
  EXPECT_TRUE(bus.co.done_acknowledged());
}

}  // namespace
}  // namespace swarm
