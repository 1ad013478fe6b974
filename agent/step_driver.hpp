// The agent's side of the step protocol (docs/DDS.md), free of transport, threads and
// clocks: which mission to fly, which samples to believe (only our world's process, only
// what is addressed to this id and this process), newest reading wins, stale inboxes are
// dropped, sensed/acted bookkeeping, READY re-announcements after silence, and the exits:
// DONE, a vanished or silent world, a rejected mission. Time comes in as an argument;
// what to publish comes out. swarm-agent feeds it DDS samples; the unit tests feed it by
// hand with a fake clock.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "agent.hpp"
#include "swarm/protocol.hpp"

namespace swarm {

class StepDriver {
 public:
  enum class State { WaitingForMission, Matching, Running, Finished };

  struct Options {
    int id = 0;
    PeerKey self{};            ///< this process (samples addressed to another are not ours)
    std::string world_filter;  ///< accept only this world's mission ("" = the first one seen)
    double wait_timeout_s = 120;
  };
  StepDriver(Options options, double now);

  State state() const { return state_; }
  int id() const { return options_.id; }
  const std::string& world_id() const { return world_id_; }
  const PeerKey& world() const { return world_key_; }
  const MissionConfig& config() const { return agent_->config(); }

  /// True when this announcement is the mission to fly (the shell then creates the
  /// mission's step entities, waits for them to match and calls ready()).
  bool on_mission(const PeerKey& from, const MissionAnnouncement& m, double now);
  /// The READY announcement; starts the step loop.
  StatusMessage ready(double now);

  RejectReason on_status(const PeerKey& from, const StatusMessage& s);
  RejectReason on_reading(const PeerKey& from, SensorReading&& r, double now);
  /// The step's relay (every agent gets it): the inbox of the step is the relay's shares
  /// that this agent's delivery names (assemble_inbox), taken on receipt.
  RejectReason on_relay(const PeerKey& from, Relay&& r, double now);

  /// What to publish after the samples taken so far: the share of the newest reading,
  /// then the command of the step sensed once its inbox is there.
  struct Work {
    std::optional<Share> share;
    std::optional<AgentOutput> output;
  };
  Work work();

  /// Periodic and on wake-up: what to announce, and whether to exit (with which code).
  struct Tick {
    std::optional<StatusMessage> announce;
    std::optional<int> exit_code;
  };
  Tick tick(double now, bool world_present);
  /// The STOPPING announcement (a signal, or an exit).
  StatusMessage stopping(const std::string& why) const;

  /// `count` samples the transport refused before decoding them (TooLarge, BadEncoding).
  void on_undecodable(MessageKind kind, RejectReason why, std::uint64_t count);
  std::vector<Notice> take_notices() { return std::exchange(notices_, {}); }
  /// Refused samples by rejection_key (the agent's stats file).
  std::map<std::string, std::uint64_t> rejections() const { return rejection_log_.counts(); }
  std::uint64_t steps() const { return steps_; }
  std::uint64_t superseded_readings() const { return superseded_; }

 private:
  RejectReason refuse(MessageKind kind, RejectReason why, const std::string& detail = {});
  void notice_once(const std::string& key, Notice::Level level, const std::string& text);
  StatusMessage status(ProcessState s, const std::string& detail) const;

  Options options_;
  State state_ = State::WaitingForMission;
  double started_;
  std::unique_ptr<Agent> agent_;
  PeerKey world_key_{};
  std::string world_id_, mission_hash_;
  std::optional<StatusMessage> done_;
  std::optional<int> exit_;

  std::optional<SensorReading> reading_;  // the newest reading not yet sensed
  std::map<std::uint32_t, Inbox> inboxes_;  // by step, assembled from the relays
  std::int64_t sensed_ = -1, acted_ = -1;
  double last_sample_ = 0, last_announce_ = 0;
  double reannounce_s_ = 1, idle_s_ = 120;
  std::uint64_t steps_ = 0, superseded_ = 0;

  RejectionLog rejection_log_;  // the first of each kind.reason in full, then one summary a second (tick)
  std::set<std::string> said_;
  std::vector<Notice> notices_;
};

}  // namespace swarm
