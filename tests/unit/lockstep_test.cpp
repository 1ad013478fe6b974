// LockstepCoordinator (world/lockstep.hpp), the world's side of the step protocol, driven
// by hand: a fake clock (plain doubles), fake processes (PeerKey values), a fake match
// query (a set of (id, peer) pairs the test controls) and real World/Agent objects for
// the samples. Every transition and every rejection reason of the layer.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "agent.hpp"
#include "lockstep.hpp"
#include "world.hpp"

namespace swarm {
namespace {

PeerKey key(std::uint8_t b) {
  PeerKey k{};
  k[0] = 0xA0;
  k[11] = b;
  return k;
}
const PeerKey K1 = key(1), K2 = key(2), K3 = key(3), K4 = key(4);

MissionConfig small_mission(int max_steps = 500) {
  MissionConfig cfg;
  cfg.name = "lockstep";
  cfg.grid = {16, 12, 40.0};
  cfg.team.size = 2;
  cfg.team.uavs = {{5, 4, 0}, {11, 8, 180}};
  cfg.targets.count = 1;
  cfg.targets.cells = {{5, 4}};  // under UAV 1 at the start
  cfg.time.max_steps = max_steps;
  cfg.runtime.step_timeout_s = 0.5;
  cfg.runtime.lost_after = 2;
  cfg.validate();
  return cfg;
}

char turn_of(const StepRecord& rec, int id) {
  for (const auto& t : rec.trajectory)
    if (t.agent == id) return t.turn;
  return '\0';  // no row: LOST
}

bool has_event(const StepRecord& rec, EventType type, int agent) {
  for (const auto& e : rec.events)
    if (e.type == type && e.agent == agent) return true;
  return false;
}

// One world, one coordinator, and the agent processes alive on the fake bus.
struct Rig {
  MissionConfig cfg;
  World world;
  std::set<std::pair<int, PeerKey>> matched;
  LockstepCoordinator co;
  std::map<PeerKey, std::unique_ptr<Agent>> procs;  // processes by key
  std::vector<Notice> notices;

  explicit Rig(const MissionConfig& c = small_mission(), LockstepCoordinator::Options o = {10.0, 0.0})
      : cfg(c), world(cfg), co(world, "w1", o, [this](int id, const PeerKey& p) { return matched.count({id, p}) > 0; }) {}

  StatusMessage status(int id, ProcessState s, const std::string& world_id = "w1") const {
    return {static_cast<std::uint32_t>(id), s, 0, co.announcement().mission_hash, world_id, ""};
  }
  StatusMessage ready(int id) const { return status(id, ProcessState::Ready); }

  // A process for `id` announces READY (and its endpoints match, if `match`).
  bool spawn(int id, const PeerKey& k, bool match = true) {
    procs[k] = std::make_unique<Agent>(world.config(), id);
    if (match) matched.insert({id, k});
    return co.on_status(k, ready(id), 0);
  }
  void start_mission() {
    spawn(1, K1);
    spawn(2, K2);
    ASSERT_TRUE(co.ready_to_start());
    co.start(0);
    drain();
  }
  Agent& agent(const PeerKey& k) { return *procs.at(k); }

  // One whole step at time t; processes in `silent` (or not alive) send nothing.
  StepRecord step(double t, const std::set<PeerKey>& silent = {}) {
    auto st = co.begin_step(t);
    EXPECT_FALSE(st.idle);
    for (auto& r : st.readings) {
      auto it = procs.find(r.recipient);
      if (it == procs.end() || silent.count(r.recipient)) continue;
      EXPECT_TRUE(co.on_share(r.recipient, it->second->sense(r), 100).accepted());
    }
    auto boxes = inboxes_of(co.relay(t + 0.1));
    for (auto& b : boxes) {
      auto it = procs.find(b.recipient);
      if (it == procs.end() || silent.count(b.recipient)) continue;
      EXPECT_TRUE(co.on_command(b.recipient, it->second->act(b), 200).accepted());
    }
    StepRecord rec = co.finish(t + 0.2);
    drain();
    return rec;
  }

  void drain() {
    for (auto& n : co.take_notices()) notices.push_back(std::move(n));
  }
  int count_notices(const std::string& sub) {
    drain();
    int n = 0;
    for (const auto& x : notices) n += x.text.find(sub) != std::string::npos;
    return n;
  }
  bool noticed(const std::string& sub) { return count_notices(sub) > 0; }
  std::uint64_t rejected(const std::string& k) const {
    const auto all = co.rejections();
    const auto it = all.find(k);
    return it == all.end() ? 0 : it->second;
  }
  std::string all_notices() {
    drain();
    std::string s;
    for (const auto& n : notices) s += n.text + "\n";
    return s;
  }
};

// ---------------------------------------------------------------- handshake

// The world's sensor writers come once the agents have joined (docs/DDS.md).
TEST(SensorWriterTiming, DueWhenEveryShareWriterMatched) {
  SensorWriterTiming t(4, 100.0, 110.0, 1.0);
  EXPECT_FALSE(t.due(0, 100.0));
  EXPECT_DOUBLE_EQ(t.next_check(), 110.0);  // nothing matched: only the latest time
  EXPECT_FALSE(t.due(2, 100.2));
  EXPECT_DOUBLE_EQ(t.next_check(), 101.2);  // 1 s after the count last grew
  EXPECT_FALSE(t.due(3, 100.9));
  EXPECT_DOUBLE_EQ(t.next_check(), 101.9);
  EXPECT_TRUE(t.due(4, 101.0));             // every agent: at once
}

TEST(SensorWriterTiming, DueAfterTheQuietTimeWhenAgentsComeOneByOne) {
  SensorWriterTiming t(4, 0.0, 10.0, 1.0);
  EXPECT_FALSE(t.due(1, 0.5));
  EXPECT_FALSE(t.due(1, 1.49));
  EXPECT_TRUE(t.due(1, 1.5));  // no new share writer for 1 s
}

TEST(SensorWriterTiming, DueAtTheLatestWhileTheCountKeepsGrowingOrStaysZero) {
  SensorWriterTiming growing(64, 0.0, 10.0, 1.0);
  for (int k = 1; k < 20; ++k) EXPECT_FALSE(growing.due(k, 0.5 * k)) << k;  // one more every 0.5 s
  EXPECT_DOUBLE_EQ(growing.next_check(), 10.0);                              // min(latest, 9.5 + 1)
  EXPECT_TRUE(growing.due(20, 10.0));
  SensorWriterTiming none(4, 0.0, 10.0, 1.0);
  EXPECT_FALSE(none.due(0, 9.99));  // no quiet rule without a single agent
  EXPECT_TRUE(none.due(0, 10.0));
}

TEST(LockstepHandshake, AnnouncementAndWaitingStatusDescribeTheMission) {
  Rig r;
  const auto& a = r.co.announcement();
  EXPECT_EQ(a.world_id, "w1");
  EXPECT_EQ(a.team_size, 2u);
  EXPECT_EQ(a.config_yaml, to_yaml(r.world.config()));
  EXPECT_EQ(a.mission_hash, text_hash(a.config_yaml));
  const StatusMessage w = r.co.waiting_status();
  EXPECT_EQ(w.agent, 0u);
  EXPECT_EQ(w.state, ProcessState::Waiting);
  EXPECT_EQ(w.mission_hash, a.mission_hash);
  EXPECT_EQ(w.world_id, "w1");
  EXPECT_EQ(r.co.phase(), LockstepCoordinator::Phase::Handshake);
  EXPECT_THROW(LockstepCoordinator(r.world, "bad id!", {}, [](int, const PeerKey&) { return true; }),
               std::invalid_argument);
}

TEST(LockstepHandshake, ReadyToStartOnlyWhenEveryIdHeldAndMatched) {
  Rig r;
  EXPECT_FALSE(r.co.ready_to_start());
  EXPECT_TRUE(r.spawn(1, K1, /*match=*/false));
  ASSERT_NE(r.co.holder(1), nullptr);
  EXPECT_EQ(*r.co.holder(1), K1);
  EXPECT_EQ(r.co.holder(2), nullptr);
  EXPECT_FALSE(r.co.ready_to_start()) << "1 held but not matched, 2 not held";
  r.matched.insert({1, K1});
  EXPECT_FALSE(r.co.ready_to_start()) << "2 not held";
  r.spawn(2, K2, /*match=*/false);
  EXPECT_FALSE(r.co.ready_to_start()) << "2 held but not matched";
  r.matched.insert({2, K2});
  EXPECT_TRUE(r.co.ready_to_start());
  const StatusMessage running = r.co.start(0);
  EXPECT_EQ(running.agent, 0u);
  EXPECT_EQ(running.state, ProcessState::Running);
  EXPECT_EQ(running.world_id, "w1");
  EXPECT_EQ(running.mission_hash, r.co.announcement().mission_hash);
  EXPECT_EQ(r.co.phase(), LockstepCoordinator::Phase::Sense);
  EXPECT_THROW(r.co.start(0), std::logic_error);
  EXPECT_TRUE(r.co.rejections().empty());
}

TEST(LockstepHandshake, TimeoutNamesMissingAndUnmatchedIdsAndAborts) {
  Rig r;
  r.spawn(1, K1, /*match=*/false);  // READY, endpoints never match; 2 never READY
  EXPECT_FALSE(r.co.handshake_timed_out(5.0, 14.9));
  EXPECT_TRUE(r.co.handshake_timed_out(5.0, 15.0));
  r.co.fail_handshake(10);
  EXPECT_TRUE(r.noticed("no READY from agent(s) 2")) << r.all_notices();
  EXPECT_TRUE(r.noticed("agent(s) 1 READY but the world's endpoints did not match")) << r.all_notices();
  EXPECT_TRUE(r.co.done());
  EXPECT_EQ(r.world.status(), MissionStatus::Aborted);
  const StatusMessage d = r.co.done_status();
  EXPECT_EQ(d.state, ProcessState::Done);
  EXPECT_EQ(d.detail, "aborted: handshake timeout: not every agent became READY");
}

TEST(LockstepHandshake, TimeoutWithNoReadyAtAllNamesEveryId) {
  Rig r;
  r.co.fail_handshake(10);
  EXPECT_TRUE(r.noticed("no READY from agent(s) 1, 2")) << r.all_notices();
  EXPECT_FALSE(r.noticed("did not match"));
  EXPECT_TRUE(r.co.done());
}

TEST(LockstepHandshake, ReadyRejectionsUnknownIdForeignWorldWrongMission) {
  Rig r;
  EXPECT_FALSE(r.co.on_status(K1, r.status(0, ProcessState::Ready), 0)) << "agent 0 is a world: ignored";
  // Refused: nothing the loop waits for changed, so no wake-up (a flood must not spin it).
  EXPECT_FALSE(r.co.on_status(K1, r.ready(3), 0));
  EXPECT_FALSE(r.co.on_status(K1, r.ready(99), 0));
  EXPECT_FALSE(r.co.on_status(K1, r.status(1, ProcessState::Ready, "w2"), 0));
  StatusMessage wrong = r.ready(2);
  wrong.mission_hash = "0123456789abcdef";
  EXPECT_FALSE(r.co.on_status(K2, wrong, 0));
  EXPECT_EQ(r.rejected("ready.unknown_id"), 2u);
  EXPECT_EQ(r.rejected("ready.foreign_world"), 1u);
  EXPECT_EQ(r.rejected("ready.wrong_mission"), 1u);
  EXPECT_EQ(r.co.holder(1), nullptr);
  EXPECT_EQ(r.co.holder(2), nullptr);
  EXPECT_TRUE(r.noticed("READY for world w2"));
  EXPECT_TRUE(r.noticed("mission hash 0123456789abcdef"));
  // Logged in full once per kind.reason (whoever sends it); counted every time.
  const int before = r.count_notices("wrong_mission");
  r.co.on_status(K2, wrong, 0);
  EXPECT_EQ(r.rejected("ready.wrong_mission"), 2u);
  EXPECT_EQ(r.count_notices("wrong_mission"), before);
  r.co.on_status(K3, wrong, 0);  // another sender: counted, in the next summary
  EXPECT_EQ(r.rejected("ready.wrong_mission"), 3u);
  EXPECT_EQ(r.count_notices("wrong_mission"), before);
}

TEST(LockstepHandshake, PreemptiveReadyFromUnmatchedProcessIsReplacedBeforeStart) {
  Rig r;
  r.spawn(1, K3, /*match=*/false);  // a process READY first for id 1; its endpoints never match
  ASSERT_EQ(*r.co.holder(1), K3);
  r.spawn(1, K1);  // the real agent
  EXPECT_EQ(*r.co.holder(1), K1);
  EXPECT_TRUE(r.noticed("holder never matched")) << r.all_notices();
  EXPECT_EQ(r.rejected("ready.duplicate_id"), 0u);
  // The pre-emptive process says READY again: now only a candidate.
  r.co.on_status(K3, r.ready(1), 0);
  EXPECT_EQ(*r.co.holder(1), K1);
  EXPECT_EQ(r.rejected("ready.duplicate_id"), 1u);
  r.spawn(2, K2);
  EXPECT_TRUE(r.co.ready_to_start());
  EXPECT_EQ(*r.co.holder(1), K1);
}

TEST(LockstepHandshake, CandidateReplacesHolderWhoseEndpointsVanishBeforeStart) {
  Rig r;
  r.spawn(1, K1);
  r.spawn(2, K2);
  r.spawn(1, K3);  // matched holder K1: K3 waits as candidate
  EXPECT_EQ(r.rejected("ready.duplicate_id"), 1u);
  EXPECT_EQ(*r.co.holder(1), K1);
  EXPECT_TRUE(r.co.ready_to_start()) << "the matched holder keeps the id";
  EXPECT_EQ(*r.co.holder(1), K1);
  r.matched.erase({1, K1});  // K1's endpoints go away before the start
  EXPECT_TRUE(r.co.ready_to_start()) << "the matched candidate takes over";
  EXPECT_EQ(*r.co.holder(1), K3);
}

// ---------------------------------------------------------------- takeover and rejoin

TEST(LockstepTakeover, SecondReadyBecomesCandidateAndTakesOverOnceHolderIsLost) {
  Rig r;
  r.start_mission();
  StepRecord rec = r.step(0);
  EXPECT_NE(turn_of(rec, 1), 'a');

  // Another process claims id 1 while K1 holds it and is active.
  EXPECT_TRUE(r.spawn(1, K3));
  EXPECT_EQ(r.rejected("ready.duplicate_id"), 1u);
  EXPECT_EQ(*r.co.holder(1), K1);
  EXPECT_TRUE(r.noticed("takes over if that one is LOST"));

  // K1 sends nothing: LOST after runtime.lost_after = 2 missed steps.
  rec = r.step(1, {K1});
  EXPECT_EQ(turn_of(rec, 1), 'a');
  EXPECT_FALSE(has_event(rec, EventType::Lost, 1));
  EXPECT_EQ(*r.co.holder(1), K1) << "no takeover while the holder is active";
  rec = r.step(2, {K1});
  EXPECT_TRUE(has_event(rec, EventType::Lost, 1));
  EXPECT_FALSE(r.world.active(1));

  // The next step promotes the candidate; the world lets it rejoin.
  auto st = r.co.begin_step(3);
  ASSERT_FALSE(st.idle);
  EXPECT_EQ(*r.co.holder(1), K3);
  r.drain();
  EXPECT_TRUE(r.noticed("replaces")) << r.all_notices();
  EXPECT_TRUE(r.noticed("agent 1 announced READY again: rejoins")) << r.all_notices();
  ASSERT_EQ(st.readings.size(), 1u) << "agent 1 is active again from the next step";
  EXPECT_EQ(st.readings[0].agent, 2u);
  EXPECT_TRUE(r.co.on_share(K2, r.agent(K2).sense(st.readings[0]), 1).accepted());
  for (auto& b : inboxes_of(r.co.relay(3.1))) EXPECT_TRUE(r.co.on_command(K2, r.agent(K2).act(b), 1).accepted());
  rec = r.co.finish(3.2);
  EXPECT_TRUE(has_event(rec, EventType::Rejoin, 1));

  // From now on agent 1's samples are addressed to, and accepted from, the candidate.
  st = r.co.begin_step(4);
  bool saw1 = false;
  for (auto& rd : st.readings) {
    if (rd.agent == 1) {
      saw1 = true;
      EXPECT_EQ(rd.recipient, K3);
      EXPECT_EQ(r.co.on_share(K1, Share(r.agent(K3).sense(rd)), 1).reason, RejectReason::ForeignParticipant)
          << "the old holder is no longer admitted";
    }
  }
  EXPECT_TRUE(saw1);
  EXPECT_EQ(r.rejected("share.foreign_participant"), 1u);
  // Finish that step by hand with both agents (K3's share was sensed above).
  for (auto& rd : st.readings)
    if (rd.agent == 2) {
      EXPECT_TRUE(r.co.on_share(K2, r.agent(K2).sense(rd), 1).accepted());
    }
  EXPECT_FALSE(r.co.phase_complete());
  // K3 re-sends its share of step 4 (sensed above).
  {
    SensorReading again;
    for (auto& rd : st.readings)
      if (rd.agent == 1) again = rd;
    const Admission a = r.co.on_share(K3, r.agent(K3).sense(again), 1);
    EXPECT_TRUE(a.accepted());
    EXPECT_TRUE(a.phase_complete);
  }
  for (auto& b : inboxes_of(r.co.relay(4.1))) {
    const PeerKey& k = b.dst == 1 ? K3 : K2;
    EXPECT_EQ(b.recipient, k);
    EXPECT_TRUE(r.co.on_command(k, r.agent(k).act(b), 1).accepted());
  }
  rec = r.co.finish(4.2);
  EXPECT_NE(turn_of(rec, 1), 'a');
  EXPECT_NE(turn_of(rec, 1), '\0');
  for (int k = 5; k < 8; ++k) {
    rec = r.step(k);
    EXPECT_NE(turn_of(rec, 1), 'a') << "step " << k;
    EXPECT_NE(turn_of(rec, 2), 'a') << "step " << k;
  }
}

TEST(LockstepTakeover, KilledAgentRestartedWithNewKeyInsideLeaseRejoinsAndMissionFinishes) {
  Rig r(small_mission(/*max_steps=*/12));
  r.start_mission();
  r.step(0);
  r.step(1);
  // K1 is killed (silent from now on) but its endpoints stay matched (lease). The
  // restarted process (K4) says READY during the next step.
  r.procs.erase(K1);
  auto st = r.co.begin_step(2);
  EXPECT_TRUE(r.spawn(1, K4));
  EXPECT_EQ(r.rejected("ready.duplicate_id"), 1u);
  for (auto& rd : st.readings)
    if (rd.agent == 2) r.co.on_share(K2, r.agent(K2).sense(rd), 1);
  for (auto& b : inboxes_of(r.co.relay(2.1)))
    if (b.dst == 2) r.co.on_command(K2, r.agent(K2).act(b), 1);
  r.co.finish(2.2);
  StepRecord rec = r.step(3);
  EXPECT_TRUE(has_event(rec, EventType::Lost, 1));
  EXPECT_EQ(*r.co.holder(1), K1);
  rec = r.step(4);  // promotes K4
  EXPECT_EQ(*r.co.holder(1), K4);
  EXPECT_TRUE(has_event(rec, EventType::Rejoin, 1));
  int k = 5;
  for (; !r.co.done() && k < 40; ++k) {
    rec = r.step(k);
    EXPECT_NE(turn_of(rec, 1), 'a') << "step " << k;
  }
  EXPECT_TRUE(r.co.done());
  EXPECT_EQ(r.world.status(), MissionStatus::StepLimit);
  EXPECT_EQ(r.world.step(), 12u);
  const StatusMessage d = r.co.done_status();
  EXPECT_EQ(d.detail, "step_limit");
  EXPECT_EQ(d.step, 12u);
  EXPECT_FALSE(r.co.done_acknowledged());
  r.co.on_status(K4, r.status(1, ProcessState::Stopping), 20);
  r.co.on_status(K2, r.status(2, ProcessState::Stopping), 20);
  EXPECT_TRUE(r.co.done_acknowledged());
}

TEST(LockstepTakeover, LostHolderAnnouncingReadyAgainRejoins) {
  Rig r;
  r.start_mission();
  r.step(0, {K1});
  StepRecord rec = r.step(1, {K1});
  ASSERT_TRUE(has_event(rec, EventType::Lost, 1));
  EXPECT_TRUE(r.noticed("agent 1 lost")) << r.all_notices();
  r.co.on_status(K1, r.ready(1), 2);  // the same process, alive again
  EXPECT_EQ(*r.co.holder(1), K1);
  EXPECT_EQ(r.rejected("ready.duplicate_id"), 0u);
  rec = r.step(2);
  EXPECT_TRUE(has_event(rec, EventType::Rejoin, 1));
  rec = r.step(3);
  EXPECT_NE(turn_of(rec, 1), 'a');
}

TEST(LockstepTakeover, NewProcessForALostIdWithoutCandidateTakesOverAtOnce) {
  Rig r;
  r.start_mission();
  r.step(0, {K1});
  ASSERT_TRUE(has_event(r.step(1, {K1}), EventType::Lost, 1));
  r.spawn(1, K3);
  EXPECT_EQ(*r.co.holder(1), K3);
  EXPECT_EQ(r.rejected("ready.duplicate_id"), 0u);
  EXPECT_TRUE(r.noticed("holder LOST")) << r.all_notices();
  EXPECT_TRUE(has_event(r.step(2), EventType::Rejoin, 1));
  const StepRecord rec = r.step(3);
  EXPECT_NE(turn_of(rec, 1), 'a');
}

// ---------------------------------------------------------------- shares

struct SampleRig : Rig {
  LockstepCoordinator::StepStart st;
  Share s1, s2;
  void SetUpStep(double t) {
    start_mission();
    st = co.begin_step(t);
    ASSERT_EQ(st.readings.size(), 2u);
    for (auto& rd : st.readings) (rd.agent == 1 ? s1 : s2) = agent(rd.agent == 1 ? K1 : K2).sense(rd);
  }
  RejectReason share(const PeerKey& from, Share s) { return co.on_share(from, std::move(s), 10).reason; }
  RejectReason command(const PeerKey& from, AgentOutput a) { return co.on_command(from, std::move(a), 10).reason; }
};

TEST(LockstepShares, ReadingsAreAddressedToTheHolders) {
  SampleRig r;
  r.SetUpStep(0);
  for (const auto& rd : r.st.readings) EXPECT_EQ(rd.recipient, rd.agent == 1 ? K1 : K2);
  EXPECT_EQ(r.co.phase(), LockstepCoordinator::Phase::Share);
  EXPECT_THROW(r.co.begin_step(0), std::logic_error);
  EXPECT_THROW(r.co.finish(0), std::logic_error);
}

TEST(LockstepShares, EveryRejectionReasonIsCountedUnderItsKey) {
  SampleRig r;
  r.SetUpStep(0);
  const int cells = r.cfg.grid.cells_x * r.cfg.grid.cells_y;
  Share s;
  s = r.s1; s.src = 7;
  EXPECT_EQ(r.share(K1, s), RejectReason::UnknownId);
  EXPECT_EQ(r.share(K2, r.s1), RejectReason::ForeignParticipant) << "sender is not the holder of 1";
  EXPECT_EQ(r.share(K3, r.s1), RejectReason::ForeignParticipant) << "an unknown process";
  s = r.s1; s.step = 5;
  EXPECT_EQ(r.share(K1, s), RejectReason::WrongStep);
  s = r.s1; s.h.resize(3);
  EXPECT_EQ(r.share(K1, s), RejectReason::BadSize);
  s = r.s1; s.h[4] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(r.share(K1, s), RejectReason::NonFinite);
  s = r.s1; s.h[0] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(r.share(K1, s), RejectReason::NonFinite);
  s = r.s1; s.observations.push_back({static_cast<std::uint32_t>(cells + 3), true});
  EXPECT_EQ(r.share(K1, s), RejectReason::BadObservation);
  s = r.s1; s.pose.cell.m = 0;
  EXPECT_EQ(r.share(K1, s), RejectReason::BadPose);
  s = r.s1; s.links = {9};
  EXPECT_EQ(r.share(K1, s), RejectReason::BadLink);
  EXPECT_FALSE(r.co.phase_complete()) << "no refused sample counts";

  // The real ones: the phase completes exactly with the last expected sample.
  const Admission a1 = r.co.on_share(K1, Share(r.s1), 1000);
  EXPECT_TRUE(a1.accepted());
  EXPECT_FALSE(a1.phase_complete);
  EXPECT_FALSE(r.co.phase_complete());
  EXPECT_EQ(r.share(K1, r.s1), RejectReason::Duplicate);
  EXPECT_FALSE(r.co.phase_complete());
  const Admission a2 = r.co.on_share(K2, Share(r.s2), 500);
  EXPECT_TRUE(a2.accepted());
  EXPECT_TRUE(a2.phase_complete);
  EXPECT_TRUE(r.co.phase_complete());
  EXPECT_EQ(r.co.bytes_in(), 1500u) << "only accepted samples count";

  // Act phase: a late copy is still a duplicate; a share of another step is wrong_step.
  inboxes_of(r.co.relay(0.1));
  EXPECT_EQ(r.share(K2, r.s2), RejectReason::Duplicate);
  s = r.s1; s.step = 1;
  EXPECT_EQ(r.share(K1, s), RejectReason::WrongStep) << "a share during the act phase";

  EXPECT_EQ(r.rejected("share.unknown_id"), 1u);
  EXPECT_EQ(r.rejected("share.foreign_participant"), 2u);
  EXPECT_EQ(r.rejected("share.wrong_step"), 2u);
  EXPECT_EQ(r.rejected("share.bad_size"), 1u);
  EXPECT_EQ(r.rejected("share.non_finite"), 2u);
  EXPECT_EQ(r.rejected("share.bad_observation"), 1u);
  EXPECT_EQ(r.rejected("share.bad_pose"), 1u);
  EXPECT_EQ(r.rejected("share.bad_link"), 1u);
  EXPECT_EQ(r.rejected("share.duplicate"), 2u);
  EXPECT_EQ(r.co.bytes_in(), 1500u);
}

TEST(LockstepShares, FirstRefusalOfEachKindReasonLoggedInFullTheRestSummarisedOncePerSecond) {
  SampleRig r;
  r.SetUpStep(0);
  r.drain();
  r.notices.clear();
  Share bad = r.s1;
  bad.h.resize(1);
  for (int i = 0; i < 3; ++i) r.share(K1, bad);
  EXPECT_EQ(r.rejected("share.bad_size"), 3u);
  EXPECT_EQ(r.count_notices("bad_size"), 1) << r.all_notices();
  EXPECT_TRUE(r.noticed("rejected share claiming agent 1 from participant " + to_hex(K1) + ": bad_size"));
  Share bad2 = r.s2;
  bad2.h.resize(1);
  r.share(K2, bad2);  // another id and sender: counted, not logged again
  EXPECT_EQ(r.count_notices("bad_size"), 1);
  r.share(K1, r.s1);
  r.share(K1, r.s1);
  r.share(K1, r.s1);
  EXPECT_EQ(r.count_notices(": duplicate"), 1) << r.all_notices();
  EXPECT_EQ(r.rejected("share.duplicate"), 2u);
  // The summary: what was not logged in full, by kind.reason.
  r.co.summarize_rejections(5.0);
  EXPECT_TRUE(r.noticed("refused so far: share.duplicate 1, share.bad_size 3")) << r.all_notices();
  r.share(K3, r.s1);  // first foreign_participant: in full
  r.share(K4, r.s1);
  r.co.summarize_rejections(5.5);  // within the second: nothing
  EXPECT_EQ(r.count_notices("refused "), 1) << r.all_notices();
  r.co.summarize_rejections(6.3);
  EXPECT_TRUE(r.noticed("refused in the last 1.3 s: share.foreign_participant 1")) << r.all_notices();
  r.co.summarize_rejections(9.0);  // nothing new: no line
  EXPECT_EQ(r.count_notices("refused "), 2) << r.all_notices();
}

TEST(LockstepShares, AFloodOfDistinctFakeIdsIsCountedButLogsOneLine) {
  SampleRig r;
  r.SetUpStep(0);
  r.drain();
  r.notices.clear();
  constexpr std::uint32_t kFlood = 100000;
  Share s = r.s1;
  s.h.clear();
  for (std::uint32_t i = 0; i < kFlood; ++i) {
    s.src = 1000 + i;
    r.share(key(static_cast<std::uint8_t>(i)), s);
  }
  EXPECT_EQ(r.rejected("share.unknown_id"), kFlood);
  EXPECT_EQ(r.count_notices("unknown_id"), 1) << "one line, not one per id";
  r.co.summarize_rejections(1.0);
  EXPECT_TRUE(r.noticed("share.unknown_id 99999")) << r.all_notices();
  EXPECT_EQ(r.notices.size(), 2u);
  // Refused before decoding: counted under the same vocabulary.
  r.co.on_undecodable(MessageKind::Share, RejectReason::TooLarge, 3);
  EXPECT_EQ(r.rejected("share.too_large"), 3u);
  EXPECT_TRUE(r.noticed("refused a share before decoding it: too_large"));
  // The step goes on as if nothing happened.
  EXPECT_TRUE(r.co.on_share(K1, Share(r.s1), 10).accepted());
  EXPECT_TRUE(r.co.on_share(K2, Share(r.s2), 10).phase_complete);
}

TEST(LockstepShares, ShareFromALostAgentIsRefused) {
  Rig r;
  r.start_mission();
  r.step(0, {K1});
  ASSERT_TRUE(has_event(r.step(1, {K1}), EventType::Lost, 1));
  auto st = r.co.begin_step(2);
  ASSERT_EQ(st.readings.size(), 1u);
  // K1 is alive after all and sends a (well-formed) share of this step.
  SensorReading mine = st.readings[0];
  mine.agent = 1;
  mine.pose = r.world.pose(1);
  mine.recipient = K1;
  Share s = r.agent(K1).sense(mine);
  EXPECT_EQ(r.co.on_share(K1, std::move(s), 1).reason, RejectReason::Lost);
  EXPECT_EQ(r.rejected("share.lost"), 1u);
  EXPECT_TRUE(r.noticed("rejected share claiming agent 1 from participant " + to_hex(K1) + ": lost"))
      << r.all_notices();
  EXPECT_TRUE(r.co.on_share(K2, r.agent(K2).sense(st.readings[0]), 1).phase_complete);
  auto boxes = inboxes_of(r.co.relay(2.1));
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].dst, 2u);
  // A well-formed command of agent 1 for step 2 from K1.
  AgentOutput out = r.agent(K1).act(Inbox{2, 1, K1, {}});
  EXPECT_EQ(out.command.agent, 1u);
  EXPECT_EQ(out.command.step, 2u);
  EXPECT_EQ(r.co.on_command(K1, std::move(out), 1).reason, RejectReason::Lost);
  EXPECT_EQ(r.rejected("command.lost"), 1u);
}

// ---------------------------------------------------------------- commands

TEST(LockstepCommands, EveryRejectionReasonIsCountedUnderItsKey) {
  SampleRig r;
  r.SetUpStep(0);
  // A command during the share phase is for no step in progress.
  AgentOutput early = r.agent(K1).act(Inbox{0, 1, K1, {}});
  EXPECT_EQ(r.command(K1, early), RejectReason::WrongStep);
  r.share(K1, r.s1);
  r.share(K2, r.s2);
  auto boxes = inboxes_of(r.co.relay(0.1));
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_DOUBLE_EQ(r.co.deadline(), 0.1 + r.cfg.runtime.step_timeout_s);
  AgentOutput o1, o2;
  for (auto& b : boxes) {
    EXPECT_EQ(b.recipient, b.dst == 1 ? K1 : K2);
    (b.dst == 1 ? o1 : o2) = r.agent(b.dst == 1 ? K1 : K2).act(b);
  }
  const int cells = r.cfg.grid.cells_x * r.cfg.grid.cells_y;
  ASSERT_EQ(static_cast<int>(o1.telemetry.q.size()), cells);
  AgentOutput a;
  a = o1; a.command.agent = a.telemetry.agent = 9;
  EXPECT_EQ(r.command(K1, a), RejectReason::UnknownId);
  a = o1; a.telemetry.agent = 2;
  EXPECT_EQ(r.command(K1, a), RejectReason::UnknownId) << "command and telemetry of different agents";
  EXPECT_EQ(r.command(K2, o1), RejectReason::ForeignParticipant);
  a = o1; a.command.step = a.telemetry.step = 3;
  EXPECT_EQ(r.command(K1, a), RejectReason::WrongStep);
  a = o1; a.telemetry.step = 3;
  EXPECT_EQ(r.command(K1, a), RejectReason::WrongStep) << "command and telemetry of different steps";
  a = o1; a.command.turn = static_cast<Turn>(3);
  EXPECT_EQ(r.command(K1, a), RejectReason::BadTurn);
  a = o1; a.command.planned.push_back(Pose{{0, 1}, 0});
  EXPECT_EQ(r.command(K1, a), RejectReason::BadPose);
  a = o1; a.command.stats.plan_status = static_cast<PlanStatus>(9);
  EXPECT_EQ(r.command(K1, a), RejectReason::BadState);
  a = o1; a.telemetry.q.resize(2);
  EXPECT_EQ(r.command(K1, a), RejectReason::BadSize);
  a = o1; a.telemetry.q[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(r.command(K1, a), RejectReason::NonFinite);
  EXPECT_FALSE(r.co.phase_complete());

  const Admission a1 = r.co.on_command(K1, AgentOutput(o1), 7);
  EXPECT_TRUE(a1.accepted());
  EXPECT_FALSE(a1.phase_complete);
  EXPECT_EQ(r.command(K1, o1), RejectReason::Duplicate);
  const Admission a2 = r.co.on_command(K2, AgentOutput(o2), 7);
  EXPECT_TRUE(a2.accepted());
  EXPECT_TRUE(a2.phase_complete);
  EXPECT_TRUE(r.co.phase_complete());
  const StepRecord rec = r.co.finish(0.2);
  EXPECT_NE(turn_of(rec, 1), 'a');
  EXPECT_NE(turn_of(rec, 2), 'a');

  // Late duplicates arrive during the next step.
  r.co.begin_step(1);
  EXPECT_EQ(r.command(K2, o2), RejectReason::Duplicate);

  EXPECT_EQ(r.rejected("command.unknown_id"), 2u);
  EXPECT_EQ(r.rejected("command.foreign_participant"), 1u);
  EXPECT_EQ(r.rejected("command.wrong_step"), 3u);
  EXPECT_EQ(r.rejected("command.bad_turn"), 1u);
  EXPECT_EQ(r.rejected("command.bad_pose"), 1u);
  EXPECT_EQ(r.rejected("command.bad_state"), 1u);
  EXPECT_EQ(r.rejected("command.bad_size"), 1u);
  EXPECT_EQ(r.rejected("command.non_finite"), 1u);
  EXPECT_EQ(r.rejected("command.duplicate"), 2u);
  EXPECT_TRUE(r.noticed("rejected command claiming agent 1 from participant " + to_hex(K1) + ": bad_turn"));
}

TEST(LockstepCommands, MalformedTransportSamplesAreCountedAndLoggedOnce) {
  Rig r;
  r.start_mission();
  r.co.on_malformed(MessageKind::Share, 1, K1, RejectReason::BadSize);
  r.co.on_malformed(MessageKind::Share, 1, K1, RejectReason::BadSize);
  EXPECT_EQ(r.rejected("share.bad_size"), 2u);
  EXPECT_EQ(r.count_notices("bad_size"), 1);
}

TEST(LockstepCommands, WorldRefusalsOfAdmittedSamplesAreMergedIntoRejections) {
  SampleRig r;
  r.SetUpStep(0);
  Share s = r.s1;
  s.pose = Pose{{1, 1}, 0};  // inside the grid, but not the world's pose of agent 1
  EXPECT_TRUE(r.co.on_share(K1, std::move(s), 1).accepted()) << "pose is judged by World";
  r.share(K2, r.s2);
  auto boxes = inboxes_of(r.co.relay(0.1));
  for (auto& b : boxes) r.command(b.recipient, r.agent(b.recipient).act(b));
  r.co.finish(0.2);
  EXPECT_EQ(r.rejected("share.bad_pose"), 1u);
  EXPECT_TRUE(r.noticed("step 0: rejected a share from agent 1: bad_pose")) << r.all_notices();
}

// ---------------------------------------------------------------- deadlines and late samples

TEST(LockstepDeadline, DeadlineIsNowPlusStepTimeoutAndLateAgentsAreNamedAndFlyAutopilot) {
  Rig r;
  r.start_mission();
  auto st = r.co.begin_step(100);
  EXPECT_DOUBLE_EQ(r.co.deadline(), 100.5);
  for (auto& rd : st.readings)
    if (rd.agent == 1) {
      EXPECT_FALSE(r.co.on_share(K1, r.agent(K1).sense(rd), 1).phase_complete);
    }
  EXPECT_FALSE(r.co.phase_complete());
  auto boxes = inboxes_of(r.co.relay(100.5));  // deadline passed: give up on agent 2's share
  EXPECT_DOUBLE_EQ(r.co.deadline(), 101.0);
  EXPECT_TRUE(r.noticed("step 0: no share from agent(s) 2 within 0.5 s")) << r.all_notices();
  ASSERT_EQ(boxes.size(), 2u) << "agent 2 is still active: it gets an inbox";
  for (auto& b : boxes)
    if (b.dst == 1) {
      EXPECT_FALSE(r.co.on_command(K1, r.agent(K1).act(b), 1).phase_complete);
    }
  EXPECT_FALSE(r.co.phase_complete());
  // Agent 2's share arrives during the act phase: not for the phase in progress.
  for (auto& rd : st.readings)
    if (rd.agent == 2) {
      EXPECT_EQ(r.co.on_share(K2, r.agent(K2).sense(rd), 1).reason, RejectReason::WrongStep);
    }
  const StepRecord rec = r.co.finish(101);
  EXPECT_TRUE(r.noticed("step 0: no command from agent(s) 2 within 0.5 s")) << r.all_notices();
  EXPECT_NE(turn_of(rec, 1), 'a');
  EXPECT_EQ(turn_of(rec, 2), 'a') << "no command: autopilot";
  EXPECT_TRUE(r.world.active(2)) << "one missed step of lost_after = 2";
  EXPECT_EQ(r.co.phase(), LockstepCoordinator::Phase::Sense);
}

TEST(LockstepDeadline, BothMissingAreNamedTogether) {
  Rig r;
  r.start_mission();
  r.co.begin_step(0);
  inboxes_of(r.co.relay(0.5));
  EXPECT_TRUE(r.noticed("no share from agent(s) 1, 2")) << r.all_notices();
  r.co.finish(1.0);
  EXPECT_TRUE(r.noticed("no command from agent(s) 1, 2")) << r.all_notices();
}

// ---------------------------------------------------------------- every agent lost

TEST(LockstepLost, EveryAgentLostGoesIdleThenAbortsAfterWaitTimeout) {
  Rig r;
  r.start_mission();
  r.step(0, {K1, K2});
  const StepRecord rec = r.step(1, {K1, K2});
  ASSERT_TRUE(has_event(rec, EventType::Lost, 1));
  ASSERT_TRUE(has_event(rec, EventType::Lost, 2));
  auto st = r.co.begin_step(50);
  EXPECT_TRUE(st.idle);
  EXPECT_TRUE(st.readings.empty());
  EXPECT_EQ(r.co.phase(), LockstepCoordinator::Phase::Sense);
  EXPECT_TRUE(r.noticed("every agent is LOST")) << r.all_notices();
  st = r.co.begin_step(59.9);
  EXPECT_TRUE(st.idle);
  EXPECT_FALSE(r.co.done());
  st = r.co.begin_step(60);
  EXPECT_TRUE(st.idle);
  EXPECT_TRUE(r.co.done());
  EXPECT_TRUE(r.noticed("no agent rejoined within 10 s")) << r.all_notices();
  EXPECT_EQ(r.world.status(), MissionStatus::Aborted);
  EXPECT_EQ(r.world.abort_reason(), "every agent lost");
  const StatusMessage d = r.co.done_status();
  EXPECT_EQ(d.detail, "aborted: every agent lost");
  EXPECT_TRUE(r.co.done_acknowledged()) << "no agent was active at the end";
}

TEST(LockstepLost, IdleEndsWhenAnAgentAnnouncesReadyAgain) {
  Rig r;
  r.start_mission();
  r.step(0, {K1, K2});
  r.step(1, {K1, K2});
  EXPECT_TRUE(r.co.begin_step(50).idle);
  r.co.on_status(K2, r.ready(2), 55);
  auto st = r.co.begin_step(56);
  EXPECT_FALSE(st.idle);
  EXPECT_TRUE(st.readings.empty()) << "the rejoined agent is active from the next step";
  EXPECT_TRUE(r.co.phase_complete()) << "nothing to wait for";
  EXPECT_TRUE(inboxes_of(r.co.relay(56)).empty());
  EXPECT_TRUE(has_event(r.co.finish(56), EventType::Rejoin, 2));
  // The idle clock restarts: a later pause waits the whole wait_timeout again.
  const StepRecord rec = r.step(57);
  EXPECT_NE(turn_of(rec, 2), 'a');
  EXPECT_FALSE(r.co.done());
}

// ---------------------------------------------------------------- pacing

TEST(LockstepPacing, NextStepAtHonoursPace) {
  Rig r(small_mission(), {10.0, 0.25});
  r.start_mission();
  EXPECT_DOUBLE_EQ(r.co.next_step_at(5.0), 5.0) << "no step yet";
  r.step(5.0);
  EXPECT_DOUBLE_EQ(r.co.next_step_at(5.1), 5.25);
  EXPECT_DOUBLE_EQ(r.co.next_step_at(5.25), 5.25);
  EXPECT_DOUBLE_EQ(r.co.next_step_at(6.0), 6.0);
  r.step(5.3);
  EXPECT_DOUBLE_EQ(r.co.next_step_at(5.31), 5.55);

  Rig lock;  // pace 0: lock-step
  lock.start_mission();
  lock.step(1.0);
  EXPECT_DOUBLE_EQ(lock.co.next_step_at(1.2), 1.2);
}

// ---------------------------------------------------------------- the end

TEST(LockstepDone, StoppingFromHoldersAcknowledgesDone) {
  Rig r;
  r.start_mission();
  r.step(0);
  // STOPPING during the mission: logged, not an acknowledgement.
  EXPECT_TRUE(r.co.on_status(K1, r.status(1, ProcessState::Stopping), 1));
  EXPECT_TRUE(r.noticed("agent 1 is stopping"));
  r.co.abort("interrupted");
  EXPECT_TRUE(r.co.done());
  EXPECT_EQ(r.co.phase(), LockstepCoordinator::Phase::Done);
  const StatusMessage d = r.co.done_status();
  EXPECT_EQ(d.agent, 0u);
  EXPECT_EQ(d.state, ProcessState::Done);
  EXPECT_EQ(d.step, 1u);
  EXPECT_EQ(d.world_id, "w1");
  EXPECT_EQ(d.mission_hash, r.co.announcement().mission_hash);
  EXPECT_EQ(d.detail, "aborted: interrupted");
  EXPECT_FALSE(r.co.done_acknowledged());

  EXPECT_FALSE(r.co.on_status(K3, r.status(1, ProcessState::Stopping), 2)) << "not the holder";
  EXPECT_EQ(r.rejected("status.foreign_participant"), 1u);
  EXPECT_FALSE(r.co.on_status(K1, r.status(1, ProcessState::Stopping, "w2"), 2)) << "another world";
  EXPECT_FALSE(r.co.on_status(K1, r.status(7, ProcessState::Stopping), 2)) << "not in the team";
  EXPECT_EQ(r.rejected("status.foreign_participant"), 3u);
  EXPECT_FALSE(r.co.done_acknowledged());
  EXPECT_TRUE(r.co.on_status(K1, r.status(1, ProcessState::Stopping), 2));
  EXPECT_FALSE(r.co.done_acknowledged()) << "agent 2 has not said STOPPING";
  EXPECT_TRUE(r.co.on_status(K2, r.status(2, ProcessState::Stopping), 2));
  EXPECT_TRUE(r.co.done_acknowledged());
  // A READY after the end changes nothing.
  r.co.on_status(K3, r.ready(1), 3);
  EXPECT_EQ(*r.co.holder(1), K1);
}

TEST(LockstepDone, AProcessWhoseEndpointsAreGoneNeedNotAcknowledge) {
  Rig r;
  r.start_mission();
  r.step(0);
  r.co.done_status();
  r.co.on_status(K1, r.status(1, ProcessState::Stopping), 1);
  EXPECT_FALSE(r.co.done_acknowledged());
  r.matched.erase({2, K2});
  EXPECT_TRUE(r.co.done_acknowledged());
}

TEST(LockstepDone, LostAgentsAreNotWaitedFor) {
  Rig r;
  r.start_mission();
  r.step(0, {K2});
  ASSERT_TRUE(has_event(r.step(1, {K2}), EventType::Lost, 2));
  r.co.abort("interrupted");
  r.co.done_status();
  r.co.on_status(K1, r.status(1, ProcessState::Stopping), 1);
  EXPECT_TRUE(r.co.done_acknowledged());
}

TEST(LockstepStatus, ForgedWorldStatesFromAnAgentIdAreBadState) {
  Rig r;
  r.start_mission();
  for (auto s : {ProcessState::Done, ProcessState::Running, ProcessState::Waiting}) {
    StatusMessage m = r.status(1, s);
    m.detail = "complete";
    EXPECT_FALSE(r.co.on_status(K1, m, 0));
  }
  EXPECT_EQ(r.rejected("status.bad_state"), 3u);
  EXPECT_TRUE(r.noticed("an agent announcing DONE")) << r.all_notices();
  EXPECT_FALSE(r.co.done());
  // A world's own status (agent 0) is no business of the coordinator.
  EXPECT_FALSE(r.co.on_status(K3, r.status(0, ProcessState::Done), 0));
  EXPECT_EQ(r.rejected("status.bad_state"), 3u);
  EXPECT_FALSE(r.co.done());
}

TEST(LockstepDone, AbortInterruptedEndsThePhaseInProgress) {
  SampleRig r;
  r.SetUpStep(0);
  r.share(K1, r.s1);
  r.co.abort("interrupted");
  EXPECT_TRUE(r.co.done());
  EXPECT_EQ(r.world.status(), MissionStatus::Aborted);
  EXPECT_EQ(r.world.abort_reason(), "interrupted");
  EXPECT_TRUE(r.co.phase_complete()) << "nothing left to wait for";
  EXPECT_THROW(inboxes_of(r.co.relay(0.1)), std::logic_error);
  EXPECT_THROW(r.co.begin_step(0.1), std::logic_error);
  EXPECT_EQ(r.share(K2, r.s2), RejectReason::WrongStep);
  r.co.abort("again");
  EXPECT_EQ(r.world.abort_reason(), "interrupted") << "the first reason stays";
  EXPECT_EQ(r.co.done_status().detail, "aborted: interrupted");
}

// ---------------------------------------------------------------- ground truth

TEST(LockstepTargets, TargetStatesReflectDetectionsAndConfirmations) {
  Rig r;
  r.start_mission();
  auto ts = r.co.target_states();
  ASSERT_EQ(ts.size(), 1u);
  EXPECT_EQ(ts[0].id, 1);
  EXPECT_EQ(ts[0].cell, r.world.resolved().targets[0]);
  EXPECT_FALSE(ts[0].detected);
  EXPECT_FALSE(ts[0].confirmed);
  bool detected = false, confirmed = false;
  for (int k = 0; k < 40 && !(detected && confirmed) && !r.co.done(); ++k) {
    const StepRecord rec = r.step(k);
    for (const auto& e : rec.events) {
      if (e.type == EventType::FirstDetection && e.other == 1) detected = true;
      if (e.type == EventType::Confirmation && e.other == 1) confirmed = true;
    }
    ts = r.co.target_states();
    EXPECT_EQ(ts[0].detected, detected) << "step " << k;
    EXPECT_EQ(ts[0].confirmed, confirmed) << "step " << k;
  }
  EXPECT_TRUE(detected) << "the target starts under UAV 1 (p_detect 0.9)";
}

}  // namespace
}  // namespace swarm
