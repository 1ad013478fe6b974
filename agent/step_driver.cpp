#include "step_driver.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "swarm/exit_codes.hpp"

namespace swarm {

namespace {
constexpr std::size_t kMaxQueuedInboxes = 8;  // a process not (yet) admitted must not grow a queue
}

StepDriver::StepDriver(Options options, double now) : options_(std::move(options)), started_(now) {}

RejectReason StepDriver::refuse(MessageKind kind, RejectReason why, const std::string& detail) {
  if (rejection_log_.count(kind, why))
    notices_.push_back({Notice::Level::Warn, "ignoring a " + std::string(to_string(kind)) + ": " + to_string(why) +
                                                 (detail.empty() ? "" : " (" + detail + ")") + " (the first " +
                                                 rejection_key(kind, why) + "; more are counted and summarised once per second)"});
  return why;
}

void StepDriver::on_undecodable(MessageKind kind, RejectReason why, std::uint64_t count) {
  if (rejection_log_.count(kind, why, count))
    notices_.push_back({Notice::Level::Warn, "refused a " + std::string(to_string(kind)) + " before decoding it: " +
                                                 to_string(why) + " (the first " + rejection_key(kind, why) +
                                                 "; more are counted and summarised once per second)"});
}

void StepDriver::notice_once(const std::string& key, Notice::Level level, const std::string& text) {
  if (said_.insert(key).second) notices_.push_back({level, text});
}

StatusMessage StepDriver::status(ProcessState s, const std::string& detail) const {
  return {static_cast<std::uint32_t>(options_.id), s, static_cast<std::uint32_t>(std::max<std::int64_t>(sensed_, 0)),
          mission_hash_, world_id_, detail};
}

bool StepDriver::on_mission(const PeerKey& from, const MissionAnnouncement& m, double /*now*/) {
  // The mission topic is the directory of every mission on the domain: the others are
  // expected, not suspicious, and not logged.
  if (state_ != State::WaitingForMission || exit_) return false;
  if (!options_.world_filter.empty() && m.world_id != options_.world_filter) return false;
  if (!valid_world_id(m.world_id)) {
    notice_once("mission-id:" + m.world_id, Notice::Level::Warn, "ignoring a mission with an invalid world id");
    return false;
  }
  MissionConfig cfg;
  try {
    cfg = load_mission_yaml(m.config_yaml, "swarm/mission");
  } catch (const ConfigError& e) {
    notices_.push_back({Notice::Level::Error, std::string("mission rejected: ") + e.what()});
    exit_ = kExitBadInput;
    return false;
  }
  if (options_.id > cfg.team.size) {
    notices_.push_back({Notice::Level::Error, fmt::format("--id {} is not in this mission's team (team.size = {})",
                                                          options_.id, cfg.team.size)});
    exit_ = kExitBadInput;
    return false;
  }
  mission_hash_ = text_hash(m.config_yaml);
  if (mission_hash_ != m.mission_hash)
    notices_.push_back({Notice::Level::Warn,
                        fmt::format("mission hash mismatch: computed {}, announced {}", mission_hash_, m.mission_hash)});
  world_id_ = m.world_id;
  world_key_ = from;
  const auto& c = cfg.runtime;
  reannounce_s_ = std::max(1.0, 2 * c.step_timeout_s);
  idle_s_ = std::max(options_.wait_timeout_s, 20 * c.step_timeout_s);
  notices_.push_back({Notice::Level::Info,
                      fmt::format("mission '{}' seed {} from world {}: team of {}, {} x {} cells", cfg.name, cfg.seed,
                                  world_id_, cfg.team.size, cfg.grid.cells_x, cfg.grid.cells_y)});
  agent_ = std::make_unique<Agent>(cfg, options_.id);
  state_ = State::Matching;
  return true;
}

StatusMessage StepDriver::ready(double now) {
  if (state_ == State::Matching) state_ = State::Running;
  last_sample_ = last_announce_ = now;
  return status(ProcessState::Ready, "");
}

RejectReason StepDriver::on_status(const PeerKey& from, const StatusMessage& s) {
  if (s.agent != 0 || state_ == State::WaitingForMission) return RejectReason::Ok;  // other agents' states
  if (from != world_key_)
    return refuse(MessageKind::Status, RejectReason::ForeignParticipant, "a world status not written by our world");
  if (s.world_id != world_id_) return refuse(MessageKind::Status, RejectReason::ForeignWorld);
  if (s.state == ProcessState::Done) done_ = s;
  return RejectReason::Ok;
}

RejectReason StepDriver::on_reading(const PeerKey& from, SensorReading&& r, double now) {
  if (state_ == State::WaitingForMission || state_ == State::Finished) return RejectReason::Ok;
  if (from != world_key_) return refuse(MessageKind::Reading, RejectReason::ForeignParticipant, "not our world");
  if (r.agent != static_cast<std::uint32_t>(options_.id))
    return refuse(MessageKind::Reading, RejectReason::WrongRecipient, fmt::format("for agent {}", r.agent));
  if (r.recipient != options_.self)
    return refuse(MessageKind::Reading, RejectReason::WrongRecipient,
                  "the world admitted process " + to_hex(r.recipient) + " for this id; waiting to take over");
  if (const auto why = check_message(r, shape_of(agent_->config())); why != RejectReason::Ok)
    return refuse(MessageKind::Reading, why);
  if (static_cast<std::int64_t>(r.step) <= sensed_ || (reading_ && reading_->step >= r.step))
    return refuse(MessageKind::Reading, RejectReason::WrongStep, fmt::format("old step {}", r.step));
  if (reading_) ++superseded_;  // newest reading wins
  if (sensed_ >= 0 && static_cast<std::int64_t>(r.step) != sensed_ + 1)
    notices_.push_back({Notice::Level::Warn, fmt::format("step {} follows step {}: missed steps in between", r.step, sensed_)});
  reading_ = std::move(r);
  last_sample_ = now;
  return RejectReason::Ok;
}

RejectReason StepDriver::on_relay(const PeerKey& from, Relay&& r, double now) {
  if (state_ == State::WaitingForMission || state_ == State::Finished) return RejectReason::Ok;
  if (from != world_key_) return refuse(MessageKind::Relay, RejectReason::ForeignParticipant, "not our world");
  if (const auto why = check_message(r, shape_of(agent_->config())); why != RejectReason::Ok)
    return refuse(MessageKind::Relay, why);
  // Every agent gets every relay; a relay with no delivery for us is a step the world does
  // not count us active in (not admitted yet, or LOST), as no inbox was before.
  const Delivery* mine = delivery_for(r, static_cast<std::uint32_t>(options_.id));
  if (!mine) return RejectReason::Ok;
  if (mine->recipient != options_.self)
    return refuse(MessageKind::Relay, RejectReason::WrongRecipient,
                  "the world admitted process " + to_hex(mine->recipient) + " for this id");
  const auto step = static_cast<std::int64_t>(r.step);
  if (step < sensed_ || step <= acted_ || inboxes_.count(r.step))
    return refuse(MessageKind::Relay, RejectReason::WrongStep, fmt::format("old step {}", r.step));
  // Only what our delivery names: the relay also carries shares meant for others (moved
  // out on success: the relay is not used again; a refused one is left whole).
  Inbox inbox;
  if (const auto why = assemble_inbox(std::move(r), *mine, inbox); why != RejectReason::Ok)
    return refuse(MessageKind::Relay, why, fmt::format("step {}", r.step));  // no command: the world flies autopilot
  inboxes_[inbox.step] = std::move(inbox);
  while (inboxes_.size() > kMaxQueuedInboxes) inboxes_.erase(inboxes_.begin());
  last_sample_ = now;
  return RejectReason::Ok;
}

StepDriver::Work StepDriver::work() {
  Work out;
  if (state_ != State::Running || exit_) return out;
  try {
    if (reading_) {
      SensorReading r = std::move(*reading_);
      reading_.reset();
      out.share = agent_->sense(r);
      sensed_ = r.step;
      inboxes_.erase(inboxes_.begin(), inboxes_.lower_bound(r.step));  // stale: older than the step sensed
    }
    if (auto it = inboxes_.find(static_cast<std::uint32_t>(sensed_)); sensed_ > acted_ && it != inboxes_.end()) {
      Inbox inbox = std::move(it->second);
      inboxes_.erase(it);
      out.output = agent_->act(inbox);
      acted_ = sensed_;
      ++steps_;
    }
  } catch (const std::exception& e) {
    notices_.push_back({Notice::Level::Error, fmt::format("step {} failed: {}", sensed_, e.what())});
    exit_ = kExitFailure;
  }
  return out;
}

StepDriver::Tick StepDriver::tick(double now, bool world_present) {
  Tick t;
  if (auto line = rejection_log_.summary(now)) notices_.push_back({Notice::Level::Warn, std::move(*line)});
  if (exit_) {
    t.exit_code = exit_;
    return t;
  }
  if (state_ == State::Finished) return t;
  if (done_) {
    state_ = State::Finished;
    const std::string& d = done_->detail;
    notices_.push_back({Notice::Level::Info, fmt::format("mission DONE at step {}: {} ({} steps flown by this agent)",
                                                         done_->step, d, steps_)});
    // Same meaning as the world's exit code: finished (complete or step limit) is
    // success, an interrupted mission 130, any other abort a failure.
    if (d.rfind("complete", 0) == 0 || d.rfind("step_limit", 0) == 0) exit_ = kExitComplete;
    else if (d.find("interrupted") != std::string::npos) exit_ = kExitInterrupted;
    else exit_ = kExitFailure;
    t.announce = stopping("done");
    t.exit_code = exit_;
    return t;
  }
  if (state_ == State::WaitingForMission) {
    if (now - started_ > options_.wait_timeout_s) {
      notices_.push_back({Notice::Level::Error, fmt::format("no mission within {} s: is swarm-world running on this "
                                                            "domain?", options_.wait_timeout_s)});
      exit_ = kExitFailure;
    }
  } else if (!world_present) {
    notices_.push_back({Notice::Level::Error, "the world disappeared (its mission writer is gone) without announcing DONE"});
    exit_ = kExitFailure;
  } else if (state_ == State::Running) {
    // Quiet for a while: say READY again (a LOST agent rejoins this way); quiet for much
    // longer: the world is gone or stuck.
    const double quiet = now - last_sample_;
    if (quiet > idle_s_) {
      notices_.push_back({Notice::Level::Error, fmt::format("no message from the world for {:.0f} s and no DONE: "
                                                            "giving up", quiet)});
      exit_ = kExitFailure;
    } else if (quiet > reannounce_s_ && now - last_announce_ > reannounce_s_) {
      t.announce = status(ProcessState::Ready, "");
      last_announce_ = now;
    }
  }
  t.exit_code = exit_;
  return t;
}

StatusMessage StepDriver::stopping(const std::string& why) const { return status(ProcessState::Stopping, why); }

}  // namespace swarm
