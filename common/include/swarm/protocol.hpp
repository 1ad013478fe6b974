// The vocabulary of the step protocol (docs/DDS.md): who may send what, why a message is
// refused, and one content check per message kind. World, Agent, the protocol layers
// (world/lockstep.hpp, agent/step_driver.hpp) and the DDS shells all use these and
// nothing else: the rejection counters of summary.json are keyed by these names.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "swarm/config.hpp"
#include "swarm/messages.hpp"

namespace swarm {

/// A PeerKey (messages.hpp) as 24 hex digits (logs).
std::string to_hex(const PeerKey& k);

enum class MessageKind : std::uint8_t { Mission, Ready, Status, Reading, Share, Relay, Command };
const char* to_string(MessageKind k);

/// Why a message was refused. The first group is decided from who sent it and when
/// (protocol layers), the second from its content (check_message), the third by World.
enum class RejectReason : std::uint8_t {
  Ok = 0,
  UnknownId,           ///< claimed agent id not in 1..team.size
  ForeignParticipant,  ///< not written by the process admitted for that id (or by our world)
  ForeignWorld,        ///< written for another world id
  WrongMission,        ///< READY with another mission hash
  DuplicateId,         ///< READY for an id a live, active agent holds (kept as a candidate)
  Duplicate,           ///< a second sample of one id for one step
  WrongStep,           ///< not for the step in progress
  WrongRecipient,      ///< addressed to another agent or another process
  Lost,                ///< from an agent the world declared LOST
  BadSize,             ///< a map that is not one value per cell
  NonFinite,           ///< NaN or infinity in a map
  BadObservation,      ///< an observed cell outside the grid
  BadPose,             ///< a pose outside the grid, or not the world's pose of that agent
  BadTurn,             ///< a turn other than left, straight, right
  BadLink,             ///< a maintained link to an id not in the team
  BadState,            ///< a status with an unknown state
  NonViableTurn,       ///< a turn that would leave the region (the world flies autopilot)
  EncodingMismatch,       ///< a share in another encoding than the mission's comm.encoding.kind
  BadPayload,          ///< a share's encoded map that does not decode (swarm/encoding.hpp)
  NotRelayed,          ///< a delivery naming a share past its relay's shares
  // Decided by the transport before a sample is decoded (common/dds/wire_check.hpp).
  TooLarge,            ///< a sequence or text longer than the mission's MessageBounds allow
  BadEncoding,         ///< bytes that are not a sample of the type (lengths past the end, ...)
};
inline constexpr int kRejectReasons = static_cast<int>(RejectReason::BadEncoding) + 1;
inline constexpr int kMessageKinds = static_cast<int>(MessageKind::Command) + 1;
const char* to_string(RejectReason r);

/// "kind.reason", the key of summary.json "rejections".
std::string rejection_key(MessageKind k, RejectReason r);

/// What a message must fit: the team and the grid of the mission.
struct MissionShape {
  int team_size = 0;
  int cells_x = 0;
  int cells_y = 0;
  ShareEncoding encoding = ShareEncoding::Float32;  ///< comm.encoding.kind
  int cells() const { return cells_x * cells_y; }
  bool in_team(std::int64_t id) const { return id >= 1 && id <= team_size; }
  bool valid(const Pose& p) const {
    return p.cell.m >= 1 && p.cell.m <= cells_x && p.cell.n >= 1 && p.cell.n <= cells_y && p.heading >= 0 &&
           p.heading < kHeadings;
  }
};
MissionShape shape_of(const MissionConfig& cfg);

/// Texts: a mission's config_yaml, and a status's detail.
inline constexpr std::uint32_t kMaxMissionTextBytes = 256u << 10;
inline constexpr std::uint32_t kMaxDetailBytes = 4096;
inline constexpr std::uint32_t kMaxStateBytes = 16;      ///< Status.state ("STOPPING")
inline constexpr std::uint32_t kMissionHashBytes = 16;  ///< text_hash: 16 hex digits
inline constexpr std::uint32_t kMaxWorldIdBytes = 64;   ///< valid_world_id

/// The longest sequences a correct process of a mission ever writes: the transport
/// refuses (RejectReason::TooLarge) a sample holding a longer one before it allocates it,
/// and sizes its reader histories by them (docs/DDS.md, "Bad input"). The defaults are
/// the validated config limits (any mission).
struct MessageBounds {
  std::uint32_t cells = kMaxCells;          ///< floats of a map (exactly this many in a correct one)
  /// Bytes of a share's encoded map (max_payload_bytes of the mission's encoding; the
  /// default: of delta16 at kMaxCells, the largest of any encoding).
  std::uint32_t payload = 1 + 3 * kMaxCells;
  std::uint32_t observations = kMaxCells;   ///< observations of a reading or share: the FoV (6)
  std::uint32_t team = kMaxTeamSize;        ///< deliveries of a relay and indices of each, links of a share, UAVs of the ground truth
  /// Shares of a relay: one per src, or with a bitrate cap (transmit queues) one per
  /// directed link at most (two receivers may get one src's shares of different steps).
  /// The default (a reader of any mission: probes, tools) is one per src: N(N-1) shares
  /// of the largest map would not fit a uint32 payload size.
  std::uint32_t relay = kMaxTeamSize;
  std::uint32_t horizon = kMaxHorizon;      ///< planned poses of a command
  std::uint32_t targets = kMaxCells;        ///< targets of the ground truth
};
MessageBounds bounds_of(const MissionConfig& cfg);

/// Content checks, one per message kind: Ok, or the first reason the message is malformed.
/// They say nothing of sender, step or duplicates (the protocol layers judge those).
RejectReason check_message(const SensorReading& r, const MissionShape& shape);
RejectReason check_message(const Share& s, const MissionShape& shape);
/// The relay itself: src ids in the team (UnknownId), (src, step) strictly ascending
/// (Duplicate); each delivery's dst in the team (UnknownId), dst strictly ascending and each
/// delivery's indices strictly ascending (Duplicate). Each share inside is checked on its
/// own by the agent that uses it (Agent::act); the indices by assemble_inbox.
RejectReason check_message(const Relay& r, const MissionShape& shape);
/// The delivery of `relay` addressed to agent `dst`, or nullptr (not active at this step).
const Delivery* delivery_for(const Relay& relay, std::uint32_t dst);
/// The inbox of a delivery: the shares of `relay` that `d` names, in its order, into
/// `out` (`out` untouched on a refusal). NotRelayed when an index is past the relay;
/// Duplicate when two named shares have one src; BadLink when one is the addressee's own.
/// This is how an agent fuses only what was delivered to it.
RejectReason assemble_inbox(const Relay& relay, const Delivery& d, Inbox& out);
/// The same, moving the named shares out of `relay` (an agent's relay, used once; each
/// index is named once, which check_message(Relay) guarantees); `d` may be one of its own.
RejectReason assemble_inbox(Relay&& relay, const Delivery& d, Inbox& out);
/// Every delivery's inbox, dst order (the embedded engine, tests).
std::vector<Inbox> inboxes_of(const Relay& relay);
/// A command and its fused map are one sample: refused as a whole.
RejectReason check_message(const AgentOutput& a, const MissionShape& shape);

/// Counts refused messages by kind and reason and keeps their log bounded whatever the
/// senders do (one line per sample, or per claimed id, let a flood of fake ids write
/// 100,000 lines): the first refusal of each kind.reason is logged in full, later ones
/// are only counted, and summary() gives at most one line per period with the counts
/// since the last one. Memory is fixed by the vocabulary. Time comes in as an argument.
class RejectionLog {
 public:
  explicit RejectionLog(double period_s = 1.0) : period_s_(period_s) {}
  /// Counts one refusal; true when it is the first of its kind.reason (log it in full).
  bool count(MessageKind kind, RejectReason reason, std::uint64_t n = 1);
  /// "refused in the last 1.3 s: share.unknown_id 31002, command.unknown_id 4" when
  /// samples not logged in full were refused since the last summary and period_s has
  /// passed since it; nothing otherwise.
  std::optional<std::string> summary(double now);
  /// Every count so far by rejection_key (summary.json "rejections", agent stats).
  std::map<std::string, std::uint64_t> counts() const;

 private:
  using Table = std::array<std::array<std::uint64_t, kRejectReasons>, kMessageKinds>;
  double period_s_;
  double last_summary_ = -1e300;
  Table total_{}, pending_{};
};

/// Process states on the status topic.
enum class ProcessState : std::uint8_t { Ready, Stopping, Waiting, Running, Done };
const char* to_string(ProcessState s);
/// False for a text that names no state.
bool parse_state(const std::string& text, ProcessState& out);

/// A process's state announcement. agent 0 is the world.
struct StatusMessage {
  std::uint32_t agent = 0;
  ProcessState state = ProcessState::Ready;
  std::uint32_t step = 0;
  std::string mission_hash;
  std::string world_id;
  std::string detail;
};

/// The resolved mission, as the world announces it.
struct MissionAnnouncement {
  std::string config_yaml;
  std::uint32_t team_size = 0;
  std::string world_id;
  std::string mission_hash;
};

/// Something a protocol layer wants logged; the shell decides where.
struct Notice {
  enum class Level { Info, Warn, Error };
  Level level;
  std::string text;
};

/// FNV-1a 64 of a text, as 16 hex digits (the mission hash of config_yaml).
std::string text_hash(const std::string& text);

/// A world id names the mission's DDS partition: 1..64 of [A-Za-z0-9._-].
bool valid_world_id(const std::string& id);
/// Throws std::invalid_argument "<what> '<id>': expected ..." unless valid_world_id(id).
void require_world_id(const std::string& what, const std::string& id);

}  // namespace swarm
