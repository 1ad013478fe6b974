#include "swarm/protocol.hpp"

#include "swarm/encoding.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

namespace swarm {

std::string to_hex(const PeerKey& k) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (auto b : k) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

const char* to_string(MessageKind k) {
  switch (k) {
    case MessageKind::Mission: return "mission";
    case MessageKind::Ready: return "ready";
    case MessageKind::Status: return "status";
    case MessageKind::Reading: return "reading";
    case MessageKind::Share: return "share";
    case MessageKind::Relay: return "relay";
    case MessageKind::Command: return "command";
  }
  return "?";
}

const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::Ok: return "ok";
    case RejectReason::UnknownId: return "unknown_id";
    case RejectReason::ForeignParticipant: return "foreign_participant";
    case RejectReason::ForeignWorld: return "foreign_world";
    case RejectReason::WrongMission: return "wrong_mission";
    case RejectReason::DuplicateId: return "duplicate_id";
    case RejectReason::Duplicate: return "duplicate";
    case RejectReason::WrongStep: return "wrong_step";
    case RejectReason::WrongRecipient: return "wrong_recipient";
    case RejectReason::Lost: return "lost";
    case RejectReason::BadSize: return "bad_size";
    case RejectReason::NonFinite: return "non_finite";
    case RejectReason::BadObservation: return "bad_observation";
    case RejectReason::BadPose: return "bad_pose";
    case RejectReason::BadTurn: return "bad_turn";
    case RejectReason::BadLink: return "bad_link";
    case RejectReason::BadState: return "bad_state";
    case RejectReason::NonViableTurn: return "non_viable_turn";
    case RejectReason::EncodingMismatch: return "encoding_mismatch";
    case RejectReason::BadPayload: return "bad_payload";
    case RejectReason::NotRelayed: return "not_relayed";
    case RejectReason::TooLarge: return "too_large";
    case RejectReason::BadEncoding: return "bad_encoding";
  }
  return "?";
}

std::string rejection_key(MessageKind k, RejectReason r) { return std::string(to_string(k)) + "." + to_string(r); }

MissionShape shape_of(const MissionConfig& cfg) {
  return {cfg.team.size, cfg.grid.cells_x, cfg.grid.cells_y, cfg.comm.encoding.kind};
}

MessageBounds bounds_of(const MissionConfig& cfg) {
  MessageBounds b;
  const auto cells = static_cast<std::uint32_t>(cfg.grid.cells_x) * static_cast<std::uint32_t>(cfg.grid.cells_y);
  b.cells = cells;
  b.payload = static_cast<std::uint32_t>(max_payload_bytes(cfg.comm.encoding.kind, cells));
  // The FoV (6) is the cells within R_s of the UAV's cell (Grid): at most a square of
  // side 2 reach + 1.
  const double reach = std::floor(cfg.sensor.radius_m / cfg.grid.cell_size_m + 1e-9);
  const double side = 2 * reach + 1;
  b.observations = side * side >= cells ? cells : static_cast<std::uint32_t>(side * side);
  b.team = static_cast<std::uint32_t>(cfg.team.size);
  b.relay = cfg.comm.link.bitrate_bps > 0 ? b.team * (b.team > 0 ? b.team - 1 : 0) : b.team;
  b.horizon = static_cast<std::uint32_t>(cfg.planner.horizon);
  b.targets = static_cast<std::uint32_t>(std::max(cfg.targets.count, 0));
  return b;
}

bool RejectionLog::count(MessageKind kind, RejectReason reason, std::uint64_t n) {
  auto& total = total_[static_cast<int>(kind)][static_cast<int>(reason)];
  const bool first = total == 0;
  total += n;
  pending_[static_cast<int>(kind)][static_cast<int>(reason)] += first ? n - 1 : n;
  return first;
}

std::optional<std::string> RejectionLog::summary(double now) {
  if (now - last_summary_ < period_s_) return std::nullopt;
  std::string counts;
  for (int k = 0; k < kMessageKinds; ++k)
    for (int r = 0; r < kRejectReasons; ++r)
      if (const auto n = std::exchange(pending_[k][r], 0))
        counts += (counts.empty() ? "" : ", ") +
                  rejection_key(static_cast<MessageKind>(k), static_cast<RejectReason>(r)) + " " + std::to_string(n);
  if (counts.empty()) return std::nullopt;
  const double since = now - last_summary_;
  last_summary_ = now;
  if (since > 1e299) return "refused so far: " + counts;
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.1f", since);
  return std::string("refused in the last ") + secs + " s: " + counts;
}

std::map<std::string, std::uint64_t> RejectionLog::counts() const {
  std::map<std::string, std::uint64_t> out;
  for (int k = 0; k < kMessageKinds; ++k)
    for (int r = 0; r < kRejectReasons; ++r)
      if (total_[k][r]) out[rejection_key(static_cast<MessageKind>(k), static_cast<RejectReason>(r))] = total_[k][r];
  return out;
}

namespace {
RejectReason check_observations(const std::vector<Observation>& obs, const MissionShape& shape) {
  const auto cells = static_cast<std::uint32_t>(shape.cells());
  for (const auto& o : obs)
    if (o.cell_index >= cells) return RejectReason::BadObservation;
  return RejectReason::Ok;
}
}  // namespace

RejectReason check_message(const SensorReading& r, const MissionShape& shape) {
  if (!shape.in_team(r.agent)) return RejectReason::UnknownId;
  if (!shape.valid(r.pose)) return RejectReason::BadPose;
  return check_observations(r.observations, shape);
}

RejectReason check_message(const Share& s, const MissionShape& shape) {
  if (!shape.in_team(s.src)) return RejectReason::UnknownId;
  if (!shape.valid(s.pose)) return RejectReason::BadPose;
  if (s.encoding != shape.encoding) return RejectReason::EncodingMismatch;
  const bool float_map = s.encoding == ShareEncoding::Float32;
  if (s.h.size() != (float_map ? static_cast<std::size_t>(shape.cells()) : 0)) return RejectReason::BadSize;
  if (!all_finite(s.h)) return RejectReason::NonFinite;
  if (!check_payload(s.encoding, s.payload, static_cast<std::size_t>(shape.cells()))) return RejectReason::BadPayload;
  if (const auto r = check_observations(s.observations, shape); r != RejectReason::Ok) return r;
  for (auto l : s.links)
    if (!shape.in_team(l) || l == s.src) return RejectReason::BadLink;
  return RejectReason::Ok;
}

RejectReason check_message(const Relay& r, const MissionShape& shape) {
  const Share* previous = nullptr;
  for (const auto& s : r.shares) {
    if (!shape.in_team(s.src)) return RejectReason::UnknownId;
    if (previous && std::tie(s.src, s.step) <= std::tie(previous->src, previous->step)) return RejectReason::Duplicate;
    previous = &s;
  }
  for (std::size_t k = 0; k < r.deliveries.size(); ++k) {
    const Delivery& d = r.deliveries[k];
    if (!shape.in_team(d.dst)) return RejectReason::UnknownId;
    if (k > 0 && d.dst <= r.deliveries[k - 1].dst) return RejectReason::Duplicate;
    for (std::size_t i = 1; i < d.shares.size(); ++i)
      if (d.shares[i] <= d.shares[i - 1]) return RejectReason::Duplicate;
  }
  return RejectReason::Ok;
}

const Delivery* delivery_for(const Relay& relay, std::uint32_t dst) {
  const auto it = std::lower_bound(relay.deliveries.begin(), relay.deliveries.end(), dst,
                                   [](const Delivery& d, std::uint32_t id) { return d.dst < id; });
  return it != relay.deliveries.end() && it->dst == dst ? &*it : nullptr;
}

namespace {
RejectReason check_delivery(const Relay& relay, const Delivery& d) {
  std::int64_t previous = 0;
  for (auto i : d.shares) {
    if (i >= relay.shares.size()) return RejectReason::NotRelayed;
    const Share& s = relay.shares[i];
    if (s.src == d.dst) return RejectReason::BadLink;
    if (s.src <= previous) return RejectReason::Duplicate;  // one share per src, src order
    previous = s.src;
  }
  return RejectReason::Ok;
}

template <class R>
RejectReason assemble(R&& relay, const Delivery& d, Inbox& out) {
  if (const auto why = check_delivery(relay, d); why != RejectReason::Ok) return why;
  Inbox box{relay.step, d.dst, d.recipient, {}};
  box.shares.reserve(d.shares.size());
  for (auto i : d.shares) {
    if constexpr (std::is_rvalue_reference_v<R&&>) box.shares.push_back(std::move(relay.shares[i]));
    else box.shares.push_back(relay.shares[i]);
  }
  out = std::move(box);
  return RejectReason::Ok;
}
}  // namespace

RejectReason assemble_inbox(const Relay& relay, const Delivery& d, Inbox& out) { return assemble(relay, d, out); }

RejectReason assemble_inbox(Relay&& relay, const Delivery& d, Inbox& out) { return assemble(std::move(relay), d, out); }

std::vector<Inbox> inboxes_of(const Relay& relay) {
  std::vector<Inbox> out(relay.deliveries.size());
  for (std::size_t i = 0; i < out.size(); ++i)
    if (assemble_inbox(relay, relay.deliveries[i], out[i]) != RejectReason::Ok)
      throw std::logic_error("inboxes_of: a delivery names a share its relay does not carry");
  return out;
}

RejectReason check_message(const AgentOutput& a, const MissionShape& shape) {
  const Command& c = a.command;
  if (!shape.in_team(c.agent) || c.agent != a.telemetry.agent) return RejectReason::UnknownId;
  if (c.step != a.telemetry.step) return RejectReason::WrongStep;
  if (static_cast<int>(c.turn) > 2) return RejectReason::BadTurn;
  for (const auto& p : c.planned)
    if (!shape.valid(p)) return RejectReason::BadPose;
  if (static_cast<int>(c.stats.plan_status) > 2) return RejectReason::BadState;
  if (static_cast<int>(a.telemetry.q.size()) != shape.cells()) return RejectReason::BadSize;
  if (!all_finite(a.telemetry.q)) return RejectReason::NonFinite;
  // The recording's maps: absent (empty) or one value per cell.
  const auto& ph = a.telemetry.pheromone;
  const auto& rv = a.telemetry.revisit;
  if ((!ph.empty() && static_cast<int>(ph.size()) != shape.cells()) ||
      (!rv.empty() && static_cast<int>(rv.size()) != shape.cells()))
    return RejectReason::BadSize;
  if (!all_finite(ph)) return RejectReason::NonFinite;
  for (auto v : rv)
    if (v > 1) return RejectReason::BadState;
  return RejectReason::Ok;
}

const char* to_string(ProcessState s) {
  switch (s) {
    case ProcessState::Ready: return "READY";
    case ProcessState::Stopping: return "STOPPING";
    case ProcessState::Waiting: return "WAITING";
    case ProcessState::Running: return "RUNNING";
    case ProcessState::Done: return "DONE";
  }
  return "?";
}

bool parse_state(const std::string& text, ProcessState& out) {
  for (auto s : {ProcessState::Ready, ProcessState::Stopping, ProcessState::Waiting, ProcessState::Running,
                 ProcessState::Done})
    if (text == to_string(s)) {
      out = s;
      return true;
    }
  return false;
}

std::string text_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

bool valid_world_id(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
          c == '-'))
      return false;
  return true;
}

void require_world_id(const std::string& what, const std::string& id) {
  if (!valid_world_id(id))
    throw std::invalid_argument(what + " '" + id + "': expected 1..64 characters of [A-Za-z0-9._-]");
}

}  // namespace swarm
