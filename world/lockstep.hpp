// The world's side of the step protocol (docs/DDS.md), free of transport, threads and
// clocks: which process holds which agent id (READY admission, candidates, takeover after
// LOST), the per-step collectors of shares and commands (sender, step, duplicate and
// content checks), deadlines, the pause while every agent is lost, DONE and its
// acknowledgements. Time comes in as an argument (seconds on any monotonic clock); what
// to publish comes out as plain structs. swarm-world feeds it DDS samples; the unit tests
// feed it by hand with a fake clock.
#pragma once

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "swarm/protocol.hpp"
#include "world.hpp"

namespace swarm {

/// The target states of the ground truth at one step.
struct TargetState {
  int id;  ///< 1-based
  Cell cell;
  bool detected;
  bool confirmed;
};

/// The verdict on one incoming step sample.
struct Admission {
  RejectReason reason = RejectReason::Ok;
  bool phase_complete = false;  ///< the last expected sample of the phase arrived: wake the loop
  bool accepted() const { return reason == RejectReason::Ok; }
};

/// When swarm-world creates its per-agent sensor writers (docs/DDS.md "Protocol as
/// implemented"). A writer that exists when an agent joins reaches it as discovery
/// history, which Fast DDS 2.9 follows with a heartbeat to every matched participant, so
/// these N writers come once the agents have joined: when every agent's share writer
/// matched, when that count has not grown for `quiet_s` (agents started one by one), and
/// at the latest at `latest`.
class SensorWriterTiming {
 public:
  SensorWriterTiming(int team_size, double now, double latest, double quiet_s)
      : team_size_(team_size), latest_(latest), quiet_s_(quiet_s), changed_(now) {}
  /// `matched`: the share writers matched now. Whether to create the writers now.
  bool due(int matched, double now) {
    if (matched != matched_) matched_ = matched, changed_ = now;
    return matched_ >= team_size_ || now >= latest_ || (matched_ > 0 && now - changed_ >= quiet_s_);
  }
  /// When to ask again at the latest (a change of the count is to be asked about at once).
  double next_check() const { return matched_ > 0 ? std::min(latest_, changed_ + quiet_s_) : latest_; }

 private:
  int team_size_;
  double latest_, quiet_s_, changed_;
  int matched_ = 0;
};

class LockstepCoordinator {
 public:
  enum class Phase { Handshake, Sense, Share, Act, Done };

  struct Options {
    double wait_timeout_s = 60;  ///< handshake; also how long to wait for a rejoin when every agent is lost
    double pace_s = 0;           ///< a step starts at least this long after the previous one (0: lock-step)
  };

  /// `matched(id, peer)`: whether the transport's endpoints for agent `id` matched those of
  /// `peer` (a READY alone is not enough to send to a process).
  using MatchQuery = std::function<bool(int id, const PeerKey& peer)>;

  LockstepCoordinator(World& world, std::string world_id, Options options, MatchQuery matched);

  const MissionAnnouncement& announcement() const { return announcement_; }
  const Options& options() const { return options_; }
  const std::string& world_id() const { return announcement_.world_id; }
  Phase phase() const { return phase_; }
  bool done() const { return phase_ == Phase::Done; }

  // ---- inputs from the transport ----
  /// READY / STOPPING of an agent process. Returns whether something the loop waits for
  /// changed (wake it).
  bool on_status(const PeerKey& from, const StatusMessage& s, double now);
  Admission on_share(const PeerKey& from, Share&& s, std::size_t bytes);
  Admission on_command(const PeerKey& from, AgentOutput&& a, std::size_t bytes);
  /// A sample the transport could not even turn into a message (counted, logged as any refusal).
  void on_malformed(MessageKind kind, std::int64_t id, const PeerKey& from, RejectReason why) {
    refuse(kind, why, id, from);
  }
  /// `count` samples refused before they were decoded (TooLarge, BadEncoding: sender unknown).
  void on_undecodable(MessageKind kind, RejectReason why, std::uint64_t count);
  /// Queues the summary notice of the samples refused since the last one, at most one
  /// per second (RejectionLog); the shell calls it whenever it takes the notices.
  void summarize_rejections(double now);

  // ---- handshake ----
  /// The WAITING announcement that goes with the mission.
  StatusMessage waiting_status() const;
  /// Every id held by a process whose endpoints matched.
  bool ready_to_start();
  /// Past wait_timeout_s since `started_waiting`.
  bool handshake_timed_out(double started_waiting, double now) const;
  /// Names the missing ids (notice) and aborts the mission.
  void fail_handshake(double waited_s);
  /// Ends the handshake: the RUNNING announcement.
  StatusMessage start(double now);

  // ---- one step ----
  /// When the next step may start (pacing); `now` if at once.
  double next_step_at(double now) const;
  struct StepStart {
    std::vector<SensorReading> readings;  ///< to publish, one per active agent, addressed to its process
    bool idle = false;                    ///< no agent active: nothing to publish, call again after a READY
  };
  /// Takeovers and rejoins decided since the last step, then World::sense. Aborts the
  /// mission when no agent was active for wait_timeout_s.
  StepStart begin_step(double now);
  /// The phase in progress has every sample it waits for.
  bool phase_complete() const;
  /// When the phase in progress gives up on the missing samples.
  double deadline() const { return deadline_; }
  /// Closes the share phase (naming the agents that missed it) and relays: the step's
  /// relay: each delivered share once, for every agent, and the deliveries, addressed to
  /// each agent's process.
  Relay relay(double now);
  /// Closes the act phase and finishes the step in World.
  StepRecord finish(double now);
  /// The targets' states after the last finished step (ground truth).
  std::vector<TargetState> target_states() const;

  // ---- the end ----
  void abort(const std::string& why);
  /// The DONE announcement (detail: mission status and reason). From now on the
  /// coordinator counts STOPPING acknowledgements.
  StatusMessage done_status();
  /// Every process that held an active id at the end said STOPPING (or never will: gone).
  bool done_acknowledged();

  /// World's rejections and the coordinator's, by rejection_key (summary.json).
  std::map<std::string, std::uint64_t> rejections() const;
  std::vector<Notice> take_notices() { return std::exchange(notices_, {}); }
  /// CDR payload bytes of the accepted step samples (the shell adds what it writes).
  std::uint64_t bytes_in() const { return bytes_in_; }
  const PeerKey* holder(int id) const { return held_[id] ? &holder_[id] : nullptr; }

 private:
  struct Collector {  ///< one phase's samples of the current step
    std::vector<std::uint8_t> expected, received;  // by id
    std::size_t missing = 0;
  };
  void refuse(MessageKind kind, RejectReason reason, std::int64_t id, const PeerKey& from, const std::string& detail = {});
  void notice(Notice::Level level, std::string text) { notices_.push_back({level, std::move(text)}); }
  /// Common checks of a step sample: returns Ok or why it is refused.
  RejectReason admit(MessageKind kind, std::int64_t id, std::uint32_t step, const PeerKey& from, Collector& c,
                     std::vector<std::int64_t>& last_step);
  /// True when the READY changed who holds or claims an id (what the loop waits for).
  bool on_ready(const PeerKey& from, const StatusMessage& s);
  void take_over(int id, const PeerKey& to, const char* why);
  void promote_candidates();
  void close(Collector& c, const char* what);
  std::string ids(const std::vector<int>& v) const;

  World& world_;
  const int n_;
  const MissionShape shape_;
  Options options_;
  MatchQuery matched_;
  MissionAnnouncement announcement_;
  Phase phase_ = Phase::Handshake;
  std::uint32_t step_ = 0;
  double deadline_ = 0;
  double last_start_ = -1e300;
  std::optional<double> idle_since_;

  // Per id (index 0 unused): the process admitted for it, and the newest other process
  // that announced READY for it while it was held (takes over once the holder is LOST).
  std::vector<PeerKey> holder_;
  std::vector<std::uint8_t> held_;
  std::vector<std::optional<PeerKey>> candidate_;
  std::vector<std::uint8_t> rejoin_requested_;
  std::vector<std::uint8_t> active_at_end_, acknowledged_;

  Collector shares_c_, commands_c_;
  std::vector<std::int64_t> last_share_step_, last_command_step_;  // per id, duplicates
  std::vector<Share> shares_;
  std::vector<AgentOutput> outputs_;

  std::vector<std::uint8_t> detected_, confirmed_;  // per target
  RejectionLog rejection_log_;
  std::set<std::string> logged_;  // notices said once: bounded by ids and processes admitted
  std::vector<Notice> notices_;
  std::uint64_t bytes_in_ = 0;
};

}  // namespace swarm
