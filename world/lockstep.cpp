#include "lockstep.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace swarm {

LockstepCoordinator::LockstepCoordinator(World& world, std::string world_id, Options options, MatchQuery matched)
    : world_(world),
      n_(world.config().team.size),
      shape_(shape_of(world.config())),
      options_(options),
      matched_(std::move(matched)) {
  require_world_id("world id", world_id);
  announcement_.config_yaml = to_yaml(world.config());
  if (announcement_.config_yaml.size() > kMaxMissionTextBytes)
    throw ConfigError(fmt::format("the resolved mission = {} bytes of YAML: must be at most {} bytes (the bound of a "
                                  "swarm/mission sample); list fewer start poses or targets",
                                  announcement_.config_yaml.size(), kMaxMissionTextBytes));
  // The agents rebuild the mission from this text: it must describe exactly this world's config.
  if (to_yaml(load_mission_yaml(announcement_.config_yaml, "mission text")) != announcement_.config_yaml)
    throw std::logic_error("the mission text does not round-trip through load_mission_yaml");
  announcement_.team_size = static_cast<std::uint32_t>(n_);
  announcement_.world_id = std::move(world_id);
  announcement_.mission_hash = text_hash(announcement_.config_yaml);
  holder_.assign(n_ + 1, PeerKey{});
  held_.assign(n_ + 1, 0);
  candidate_.assign(n_ + 1, std::nullopt);
  rejoin_requested_.assign(n_ + 1, 0);
  active_at_end_.assign(n_ + 1, 0);
  acknowledged_.assign(n_ + 1, 0);
  last_share_step_.assign(n_ + 1, -1);
  last_command_step_.assign(n_ + 1, -1);
  detected_.assign(world.resolved().targets.size(), 0);
  confirmed_.assign(world.resolved().targets.size(), 0);
}

std::string LockstepCoordinator::ids(const std::vector<int>& v) const {
  std::string s;
  for (int id : v) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

void LockstepCoordinator::refuse(MessageKind kind, RejectReason reason, std::int64_t id, const PeerKey& from,
                                 const std::string& detail) {
  // In full only the first of each kind.reason: a flood of fake ids or participants
  // must not write a line (or keep a key) per id.
  if (rejection_log_.count(kind, reason))
    notice(Notice::Level::Warn,
           fmt::format("rejected {} claiming agent {} from participant {}: {}{}{} (the first {}; more are counted "
                       "and summarised once per second)",
                       to_string(kind), id, to_hex(from), to_string(reason), detail.empty() ? "" : ": ", detail,
                       rejection_key(kind, reason)));
}

void LockstepCoordinator::on_undecodable(MessageKind kind, RejectReason why, std::uint64_t count) {
  if (rejection_log_.count(kind, why, count))
    notice(Notice::Level::Warn, fmt::format("refused a {} before decoding it: {} (the first {}; more are counted and "
                                            "summarised once per second)",
                                            to_string(kind), to_string(why), rejection_key(kind, why)));
}

void LockstepCoordinator::summarize_rejections(double now) {
  if (auto line = rejection_log_.summary(now)) notice(Notice::Level::Warn, std::move(*line));
}

// ---- admission of processes ----

bool LockstepCoordinator::on_status(const PeerKey& from, const StatusMessage& s, double /*now*/) {
  if (s.agent == 0) return false;  // a world's own announcement
  // A refused READY changes nothing: no wake-up (a flood of them must not spin the loop).
  if (s.state == ProcessState::Ready) return on_ready(from, s);
  if (s.state != ProcessState::Stopping) {
    refuse(MessageKind::Status, RejectReason::BadState, s.agent, from, "an agent announcing " + std::string(to_string(s.state)));
    return false;
  }
  const std::int64_t id = s.agent;
  if (!shape_.in_team(id) || !held_[id] || holder_[id] != from || s.world_id != world_id()) {
    refuse(MessageKind::Status, RejectReason::ForeignParticipant, id, from, "STOPPING from a process not holding the id");
    return false;
  }
  if (phase_ == Phase::Done) {
    acknowledged_[id] = 1;
  } else if (logged_.insert("stopping." + std::to_string(id) + "." + to_hex(from)).second) {
    notice(Notice::Level::Warn, fmt::format("agent {} is stopping: {}", id, s.detail.empty() ? "no reason" : s.detail));
  }
  return true;
}

bool LockstepCoordinator::on_ready(const PeerKey& from, const StatusMessage& s) {
  const std::int64_t id = s.agent;
  if (!shape_.in_team(id)) {
    refuse(MessageKind::Ready, RejectReason::UnknownId, id, from, "not in the team");
    return false;
  }
  if (s.world_id != world_id()) {
    refuse(MessageKind::Ready, RejectReason::ForeignWorld, id, from, "READY for world " + s.world_id);
    return false;
  }
  if (s.mission_hash != announcement_.mission_hash) {
    refuse(MessageKind::Ready, RejectReason::WrongMission, id, from,
           "mission hash " + s.mission_hash + ", ours is " + announcement_.mission_hash);
    return false;
  }
  if (phase_ == Phase::Done) return false;
  const int i = static_cast<int>(id);
  if (!held_[i]) {
    take_over(i, from, "first READY");
    return true;
  }
  if (holder_[i] == from) {  // said again: a LOST agent that is still alive comes back
    if (phase_ != Phase::Handshake && !world_.active(i)) rejoin_requested_[i] = 1;
    return true;
  }
  // Another process claims a held id. Before the start a holder whose endpoints never
  // matched is replaced at once; during the mission only a LOST holder is. Otherwise the
  // claimant waits as the candidate and takes over if the holder goes LOST: so neither
  // a process that READYs first for an unstarted id nor a killed agent still inside its
  // lease can keep the real or restarted agent out.
  const bool replaceable = phase_ == Phase::Handshake ? !matched_(i, holder_[i]) : !world_.active(i);
  if (replaceable) {
    take_over(i, from, phase_ == Phase::Handshake ? "holder never matched" : "holder LOST");
    return true;
  }
  candidate_[i] = from;
  refuse(MessageKind::Ready, RejectReason::DuplicateId, id, from,
         "agent " + std::to_string(id) + " is held by " + to_hex(holder_[i]) + "; takes over if that one is LOST");
  return true;
}

void LockstepCoordinator::take_over(int id, const PeerKey& to, const char* why) {
  if (held_[id] && holder_[id] != to)
    notice(Notice::Level::Warn, fmt::format("agent {}: process {} replaces {} ({})", id, to_hex(to),
                                            to_hex(holder_[id]), why));
  holder_[id] = to;
  held_[id] = 1;
  candidate_[id].reset();
  last_share_step_[id] = last_command_step_[id] = -1;
  if (phase_ != Phase::Handshake && !world_.active(id)) rejoin_requested_[id] = 1;
}

void LockstepCoordinator::promote_candidates() {
  for (int id = 1; id <= n_; ++id) {
    if (!candidate_[id] || !matched_(id, *candidate_[id])) continue;
    const bool replaceable = phase_ == Phase::Handshake ? !matched_(id, holder_[id]) : !world_.active(id);
    if (replaceable) take_over(id, *candidate_[id], phase_ == Phase::Handshake ? "holder never matched" : "holder LOST");
  }
}

// ---- handshake ----

StatusMessage LockstepCoordinator::waiting_status() const {
  return {0, ProcessState::Waiting, 0, announcement_.mission_hash, world_id(),
          "waiting for " + std::to_string(n_) + " agents"};
}

bool LockstepCoordinator::ready_to_start() {
  promote_candidates();
  for (int id = 1; id <= n_; ++id)
    if (!held_[id] || !matched_(id, holder_[id])) return false;
  return true;
}

bool LockstepCoordinator::handshake_timed_out(double started_waiting, double now) const {
  return now - started_waiting >= options_.wait_timeout_s;
}

void LockstepCoordinator::fail_handshake(double waited_s) {
  std::vector<int> not_ready, unmatched;
  for (int id = 1; id <= n_; ++id) {
    if (!held_[id]) not_ready.push_back(id);
    else if (!matched_(id, holder_[id])) unmatched.push_back(id);
  }
  if (!not_ready.empty())
    notice(Notice::Level::Error, fmt::format("handshake timeout after {} s: no READY from agent(s) {}", waited_s,
                                             ids(not_ready)));
  if (!unmatched.empty())
    notice(Notice::Level::Error,
           fmt::format("handshake timeout: agent(s) {} READY but the world's endpoints did not match theirs",
                       ids(unmatched)));
  abort("handshake timeout: not every agent became READY");
}

StatusMessage LockstepCoordinator::start(double /*now*/) {
  if (phase_ != Phase::Handshake) throw std::logic_error("LockstepCoordinator::start: not in the handshake");
  phase_ = Phase::Sense;
  return {0, ProcessState::Running, 0, announcement_.mission_hash, world_id(), ""};
}

// ---- one step ----

double LockstepCoordinator::next_step_at(double now) const {
  return std::max(now, last_start_ + options_.pace_s);
}

LockstepCoordinator::StepStart LockstepCoordinator::begin_step(double now) {
  if (phase_ != Phase::Sense) throw std::logic_error("LockstepCoordinator::begin_step: a step is in progress");
  promote_candidates();
  bool rejoin_pending = false;
  for (int id = 1; id <= n_; ++id)
    if (std::exchange(rejoin_requested_[id], 0) && !world_.active(id)) {
      notice(Notice::Level::Info, fmt::format("agent {} announced READY again: rejoins at step {}", id, world_.step()));
      world_.rejoin(id);
      rejoin_pending = true;
    }
  StepStart out;
  if (world_.active_agents().empty() && !rejoin_pending) {
    if (!idle_since_) {
      idle_since_ = now;
      notice(Notice::Level::Warn, fmt::format("step {}: every agent is LOST; waiting up to {} s for one to rejoin",
                                              world_.step(), options_.wait_timeout_s));
    } else if (now - *idle_since_ >= options_.wait_timeout_s) {
      notice(Notice::Level::Error, fmt::format("no agent rejoined within {} s", options_.wait_timeout_s));
      abort("every agent lost");
    }
    out.idle = true;
    return out;
  }
  idle_since_.reset();
  last_start_ = now;
  step_ = world_.step();
  out.readings = world_.sense();
  shares_c_.expected.assign(n_ + 1, 0);
  shares_c_.received.assign(n_ + 1, 0);
  for (auto& r : out.readings) {
    r.recipient = holder_[r.agent];
    shares_c_.expected[r.agent] = 1;
  }
  shares_c_.missing = out.readings.size();
  deadline_ = now + world_.config().runtime.step_timeout_s;
  phase_ = Phase::Share;
  return out;
}

bool LockstepCoordinator::phase_complete() const {
  if (phase_ == Phase::Share) return shares_c_.missing == 0;
  if (phase_ == Phase::Act) return commands_c_.missing == 0;
  return true;
}

RejectReason LockstepCoordinator::admit(MessageKind kind, std::int64_t id, std::uint32_t step, const PeerKey& from,
                                        Collector& c, std::vector<std::int64_t>& last_step) {
  if (!shape_.in_team(id)) return RejectReason::UnknownId;
  if (!held_[id] || holder_[id] != from) return RejectReason::ForeignParticipant;
  if (last_step[id] == static_cast<std::int64_t>(step)) return RejectReason::Duplicate;  // also when late
  const Phase want = kind == MessageKind::Share ? Phase::Share : Phase::Act;
  if (phase_ != want || step != step_) return RejectReason::WrongStep;
  if (!c.expected[id]) return RejectReason::Lost;
  return RejectReason::Ok;
}

Admission LockstepCoordinator::on_share(const PeerKey& from, Share&& s, std::size_t bytes) {
  const std::int64_t id = s.src;
  RejectReason why = admit(MessageKind::Share, id, s.step, from, shares_c_, last_share_step_);
  if (why == RejectReason::Ok) why = check_message(s, shape_);
  if (why != RejectReason::Ok) {
    std::string detail;
    if (why == RejectReason::ForeignParticipant) detail = "not the process admitted for this id";
    if (why == RejectReason::WrongStep) detail = fmt::format("step {} during step {}", s.step, step_);
    refuse(MessageKind::Share, why, id, from, detail);
    return {why, false};
  }
  last_share_step_[id] = s.step;
  shares_c_.received[id] = 1;
  --shares_c_.missing;
  bytes_in_ += bytes;
  shares_.push_back(std::move(s));
  return {RejectReason::Ok, shares_c_.missing == 0};
}

Admission LockstepCoordinator::on_command(const PeerKey& from, AgentOutput&& a, std::size_t bytes) {
  const std::int64_t id = a.command.agent;
  RejectReason why = admit(MessageKind::Command, id, a.command.step, from, commands_c_, last_command_step_);
  if (why == RejectReason::Ok) why = check_message(a, shape_);
  if (why != RejectReason::Ok) {
    std::string detail;
    if (why == RejectReason::ForeignParticipant) detail = "not the process admitted for this id";
    if (why == RejectReason::WrongStep) detail = fmt::format("step {} during step {}", a.command.step, step_);
    refuse(MessageKind::Command, why, id, from, detail);
    return {why, false};
  }
  last_command_step_[id] = a.command.step;
  commands_c_.received[id] = 1;
  --commands_c_.missing;
  bytes_in_ += bytes;
  outputs_.push_back(std::move(a));
  return {RejectReason::Ok, commands_c_.missing == 0};
}

void LockstepCoordinator::close(Collector& c, const char* what) {
  std::vector<int> late;
  for (int id = 1; id <= n_; ++id)
    if (c.expected[id] && !c.received[id]) late.push_back(id);
  if (!late.empty())
    notice(Notice::Level::Warn, fmt::format("step {}: no {} from agent(s) {} within {} s", step_, what, ids(late),
                                            world_.config().runtime.step_timeout_s));
}

Relay LockstepCoordinator::relay(double now) {
  if (phase_ != Phase::Share) throw std::logic_error("LockstepCoordinator::relay: not in the share phase");
  close(shares_c_, "share");
  Relay plan = world_.relay_plan(shares_);
  shares_.clear();
  commands_c_.expected.assign(n_ + 1, 0);
  commands_c_.received.assign(n_ + 1, 0);
  for (auto& d : plan.deliveries) {
    d.recipient = holder_[d.dst];
    commands_c_.expected[d.dst] = 1;
  }
  commands_c_.missing = plan.deliveries.size();
  deadline_ = now + world_.config().runtime.step_timeout_s;
  phase_ = Phase::Act;
  return plan;
}

StepRecord LockstepCoordinator::finish(double /*now*/) {
  if (phase_ != Phase::Act) throw std::logic_error("LockstepCoordinator::finish: not in the act phase");
  close(commands_c_, "command");
  StepRecord rec = world_.finish_step(outputs_);
  outputs_.clear();
  for (const auto& r : world_.take_new_rejections())
    if (logged_.insert("world." + rejection_key(r.kind, r.reason) + "." + std::to_string(r.agent)).second)
      notice(Notice::Level::Warn, fmt::format("step {}: rejected a {} from agent {}: {} (logged once)", step_,
                                              to_string(r.kind), r.agent, to_string(r.reason)));
  for (const auto& e : rec.events) {
    if (e.type == EventType::Lost || e.type == EventType::Rejoin)
      notice(Notice::Level::Warn, fmt::format("step {}: agent {} {} {}", e.step, e.agent, to_string(e.type), e.detail));
    if (e.type == EventType::FirstDetection) detected_[e.other - 1] = 1;
    if (e.type == EventType::Confirmation) confirmed_[e.other - 1] = 1;
  }
  phase_ = world_.done() ? Phase::Done : Phase::Sense;
  return rec;
}

std::vector<TargetState> LockstepCoordinator::target_states() const {
  std::vector<TargetState> out;
  const auto& targets = world_.resolved().targets;
  for (std::size_t t = 0; t < targets.size(); ++t)
    out.push_back({static_cast<int>(t) + 1, targets[t], detected_[t] != 0, confirmed_[t] != 0});
  return out;
}

// ---- the end ----

void LockstepCoordinator::abort(const std::string& why) {
  if (!world_.done()) world_.abort(why);
  phase_ = Phase::Done;
}

StatusMessage LockstepCoordinator::done_status() {
  phase_ = Phase::Done;
  for (int id = 1; id <= n_; ++id) active_at_end_[id] = held_[id] && world_.active(id);
  std::string detail = to_string(world_.status());
  if (!world_.abort_reason().empty()) detail += ": " + world_.abort_reason();
  return {0, ProcessState::Done, world_.step(), announcement_.mission_hash, world_id(), detail};
}

bool LockstepCoordinator::done_acknowledged() {
  for (int id = 1; id <= n_; ++id)
    if (active_at_end_[id] && !acknowledged_[id] && matched_(id, holder_[id])) return false;
  return true;
}

std::map<std::string, std::uint64_t> LockstepCoordinator::rejections() const {
  auto all = world_.rejection_counts();
  for (const auto& [k, v] : rejection_log_.counts()) all[k] += v;
  return all;
}

}  // namespace swarm
