// The world: ground truth, sensing, the range-limited radio, kinematics, metrics and
// events, free of transport (DESIGN.md sec. 3). swarm-world (DDS) and swarm-sim
// (embedded) drive the same class.
#pragma once

#include <bitset>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "frame.hpp"
#include "swarm/config.hpp"
#include "swarm/graph.hpp"
#include "swarm/grid.hpp"
#include "swarm/maps.hpp"
#include "swarm/messages.hpp"
#include "swarm/protocol.hpp"
#include "swarm/scenario.hpp"

namespace swarm {

enum class EventType {
  FirstDetection,     ///< first Z = 1 on a target cell, by any UAV
  Confirmation,       ///< first p >= p_max on a target cell, in any UAV's map
  FalseConfirmation,  ///< first p >= p_max on an empty cell, in any UAV's map
  Collision,          ///< two UAVs in one cell
  Lost,               ///< agent missed runtime.lost_after steps in a row
  Rejoin,             ///< a lost agent is back
  MissionEnd,
};
const char* to_string(EventType e);

struct Event {
  std::uint32_t step;
  EventType type;
  int agent;       ///< 0 where not applicable
  int other;       ///< second agent of a collision, target number (1-based) of detections
  Cell cell;
  std::string detail;
  /// Confirmation / FalseConfirmation: the agents credited with it (CONFIG.md, "Mission
  /// end and events"), ascending; `agent` is the first of them. Empty for other events.
  std::vector<int> credited = {};
};

enum class MissionStatus { Running, Complete, StepLimit, Aborted };
const char* to_string(MissionStatus s);

/// One row of metrics.csv.
struct MetricsRow {
  std::uint32_t step = 0;
  double t = 0;
  double avg_uncertainty = 0;     ///< (33)
  double deviation = 0;           ///< (35), per-cell mean
  double deviation_literal = 0;   ///< (35) as printed, minus the scalar (33)
  double coverage = 0;            ///< (34)
  double revisited_rate = 0;      ///< (32)
  double lambda2 = 0;             ///< (4) of the communication graph: all links within R_c
  double lambda2_maintained = 0;  ///< (4) of the maintained links (kept by both ends)
  double min_distance = 0;        ///< between UAVs, metres
  int links = 0;                  ///< edges of the communication graph
  int maintained_links = 0;       ///< links kept by both ends
  int active_agents = 0;
  int targets_confirmed = 0;
  std::uint64_t messages_sent = 0;     ///< shares offered for relay to in-range receivers
  std::uint64_t messages_dropped = 0;  ///< of those: out of range, lost, or rejected
};

/// Every MetricsRow field as (name, value), in metrics.csv's column order: the one list
/// that metrics.csv, the recording's /metrics channel and the replay's reader of it use.
/// `Row` is MetricsRow or const MetricsRow (a reader assigns through the references).
template <class Row, class Visit>
  requires std::is_same_v<std::remove_const_t<Row>, MetricsRow>
void for_each_field(Row& m, Visit&& visit) {
  visit("step", m.step), visit("t_s", m.t), visit("avg_uncertainty", m.avg_uncertainty);
  visit("deviation", m.deviation), visit("deviation_literal", m.deviation_literal), visit("coverage", m.coverage);
  visit("revisited_rate", m.revisited_rate), visit("lambda2", m.lambda2);
  visit("lambda2_maintained", m.lambda2_maintained), visit("min_distance_m", m.min_distance);
  visit("links", m.links), visit("maintained_links", m.maintained_links), visit("active_agents", m.active_agents);
  visit("targets_confirmed", m.targets_confirmed), visit("messages_sent", m.messages_sent);
  visit("messages_dropped", m.messages_dropped);
}

struct TrajectoryRow {
  std::uint32_t step;
  int agent;
  Pose pose;
  Vec2 pos;
  char turn;         ///< 'l', 's', 'r' or 'a' (autopilot: no command this step)
  PlanStatus plan;
};

/// What one directed radio link src -> dst carried in a step (radio.csv, summary.json
/// "radio"; docs/CONFIG.md, "Link statistics"). Only links between two active UAVs appear.
/// Every share offered is, in the step it is decided, delivered or lost for one cause
/// (checked in this order: cut, partition, range or fragment, jamming, burst, i.i.d.;
/// queue at enqueue, superseded when a newer share of the same src completes in the same
/// step); shares still in the queue are in neither.
struct LinkStat {
  int src = 0;
  int dst = 0;
  std::uint32_t attempted = 0;   ///< shares src offered to dst this step
  std::uint32_t delivered = 0;   ///< shares handed to dst this step (older ones included)
  std::uint32_t lost_range = 0;  ///< beyond R_c (disk model)
  std::uint32_t lost_random = 0; ///< comm.loss_prob and comm.link.pairs[].loss_prob (i.i.d.)
  std::uint32_t lost_fragment = 0;    ///< a fragment in error (log_distance: SNR -> BER -> PER)
  std::uint32_t lost_burst = 0;       ///< Gilbert-Elliott overlay
  std::uint32_t lost_queue = 0;       ///< tail drop: the transmit queue was full
  std::uint32_t lost_superseded = 0;  ///< transmitted, but a newer share of src completed in the same step
  std::uint32_t lost_partition = 0;   ///< comm.events partition
  std::uint32_t lost_cut = 0;         ///< comm.events cut
  std::uint32_t lost_jamming = 0;     ///< comm.events jam region holding src or dst
  std::uint64_t bytes_sent = 0;       ///< wire_bytes of the attempted shares
  std::uint64_t bytes_delivered = 0;  ///< wire_bytes of the delivered shares
  std::uint32_t queue_shares = 0;     ///< waiting in the transmit queue after this step
  std::uint64_t queue_bytes = 0;      ///< their wire_bytes
  double snr_db = 0;                  ///< log_distance: the SNR of the step (shadowing drawn); disk: NaN
  std::uint64_t delay_sum_steps = 0;  ///< over the delivered shares: delivery step - share step
  std::uint32_t delay_max_steps = 0;
};

/// Every LinkStat field as (name, value), in radio.csv's column order: the one list that
/// radio.csv and the recording's /links channel are written from.
template <class Visit> void for_each_field(const LinkStat& l, Visit&& visit) {
  visit("src", l.src), visit("dst", l.dst), visit("attempted", l.attempted), visit("delivered", l.delivered);
  visit("lost_range", l.lost_range), visit("lost_fragment", l.lost_fragment), visit("lost_burst", l.lost_burst);
  visit("lost_random", l.lost_random), visit("lost_queue", l.lost_queue), visit("lost_superseded", l.lost_superseded);
  visit("lost_partition", l.lost_partition), visit("lost_cut", l.lost_cut), visit("lost_jamming", l.lost_jamming);
  visit("bytes_sent", l.bytes_sent), visit("bytes_delivered", l.bytes_delivered);
  visit("queue_shares", l.queue_shares), visit("queue_bytes", l.queue_bytes), visit("snr_db", l.snr_db);
  visit("delay_sum_steps", l.delay_sum_steps), visit("delay_max_steps", l.delay_max_steps);
}

struct StepRecord {
  MetricsRow metrics;
  std::vector<TrajectoryRow> trajectory;  ///< poses at this step, then the turn taken
  std::vector<Event> events;
  std::vector<Edge> edges;             ///< E(k) of the metrics: active UAVs within R_c (Sec. 2.3)
  std::vector<Edge> maintained_edges;  ///< of those, the links both ends keep (from the shares)
  std::vector<LinkStat> link_stats;    ///< per directed link between active UAVs, (src, dst) order
  /// What the recording shows of this step (docs/RECORDING.md), when recording.records()
  /// the step; metrics_json and link_stats_json are the RunRecorder's to fill.
  std::optional<RecordFrame> frame;
};

/// A message the world refused (summary.json counts them by rejection_key).
struct Rejection {
  MessageKind kind;
  RejectReason reason;
  int agent;
};

class World {
 public:
  explicit World(const MissionConfig& cfg);

  const MissionConfig& config() const { return cfg_; }
  const Grid& grid() const { return grid_; }
  const ResolvedMission& resolved() const { return resolved_; }
  std::uint32_t step() const { return step_; }
  MissionStatus status() const { return status_; }
  bool done() const { return status_ != MissionStatus::Running; }
  bool active(int id) const { return !lost_[id - 1]; }
  std::vector<int> active_agents() const;
  const Pose& pose(int id) const { return poses_[id - 1]; }

  /// Phase 1: readings for every active agent at the current step.
  std::vector<SensorReading> sense();

  /// Phase 3: validates the shares of this step and relays each to the active agents in
  /// range R_c (by the world's own poses, not the claimed ones), with loss and delay.
  /// Returns the relay: each delivered share once and one delivery per active agent, in
  /// id order, naming the relay's shares that reach it.
  Relay relay_plan(const std::vector<Share>& shares);
  /// relay_plan as one inbox per active agent, in id order (the embedded engine, tests).
  std::vector<Inbox> relay(const std::vector<Share>& shares) { return inboxes_of(relay_plan(shares)); }

  /// Phase 4: applies the commands (agents without one fly autopilot), computes metrics
  /// and events from their fused maps, advances to the next step.
  StepRecord finish_step(const std::vector<AgentOutput>& outputs);

  /// Whether finish_step fills StepRecord::frame on the steps recording.records() (off
  /// by default: only a sink of frames -- the recording file, the live view -- pays for
  /// them).
  void record_frames(bool on) { frames_ = on; }
  bool records_frames() const { return frames_; }

  /// An agent process with this id came back (READY again): active from the next sense.
  void rejoin(int id);
  /// Ends the mission early (Ctrl-C, failure); the next record is not produced.
  void abort(const std::string& why);

  const std::map<std::string, std::uint64_t>& rejection_counts() const { return rejection_counts_; }
  /// Rejections since the last call (for logging once per reason).
  std::vector<Rejection> take_new_rejections();
  std::uint64_t total_sent() const { return total_sent_; }
  std::uint64_t total_dropped() const { return total_dropped_; }
  const std::string& abort_reason() const { return abort_reason_; }

 private:
  /// The outputs finish_step admitted, by id - 1; null where none was admissible.
  struct Admitted {
    std::vector<const Command*> cmd;
    std::vector<const MapTelemetry*> tel;
  };
  /// The communication graph of the step, over the active UAVs at their current cells.
  struct CommGraph {
    std::vector<Node> nodes;  ///< id order
    std::vector<Vec2> positions;
  };

  void reject(MessageKind kind, RejectReason reason, int agent);
  Pose autopilot(const Pose& p) const;
  // The steps of finish_step, in call order (documented in world.cpp).
  Admitted accept_outputs(const std::vector<AgentOutput>& outputs);
  void map_metrics(const Admitted& in, StepRecord& rec);
  CommGraph communication_graph(StepRecord& rec);
  void metrics_row(const Admitted& in, const CommGraph& g, StepRecord& rec);
  void record_frame(const Admitted& in, StepRecord& rec) const;
  void kinematics(const Admitted& in, StepRecord& rec);
  void apply_rejoins(StepRecord& rec);
  void end_of_mission(StepRecord& rec);
  std::vector<int> confirmation_credit(int cell, const std::vector<int>& maps) const;

  MissionConfig cfg_;
  bool frames_ = false;
  Grid grid_;
  MissionShape shape_;
  ResolvedMission resolved_;
  std::vector<int> target_at_;  // per cell: index into resolved_.targets, -1 for none
  std::uint32_t step_ = 0;
  MissionStatus status_ = MissionStatus::Running;
  std::string abort_reason_;
  std::vector<Pose> poses_;
  std::vector<std::uint8_t> lost_;
  std::vector<int> missed_;
  std::vector<std::uint8_t> pending_rejoin_;
  std::vector<std::uint8_t> covered_;
  std::vector<std::int64_t> detected_at_, confirmed_at_;  // per target, -1: not yet
  std::vector<std::uint8_t> false_confirmed_;
  ConfirmationThresholds thresholds_;  // p_max, p_min on Q: the agents' rule too
  // Detections for the confirmation credit: per step (the last delay_steps + 1 of them)
  // the (cell index, agent) pairs with Z = 1; per cell the last step with a detection and
  // its agents as a set; per agent the shares delivered this step
  // as (src, step of the share).
  std::deque<std::pair<std::uint32_t, std::vector<std::pair<std::uint32_t, int>>>> hits_;  // (step, hits)
  std::vector<std::int64_t> last_hit_step_;
  std::vector<std::bitset<kMaxTeamSize>> last_hit_agents_;
  std::vector<std::vector<std::pair<int, std::uint32_t>>> delivered_;
  std::vector<std::vector<std::uint32_t>> last_links_;    // maintained links per agent (from shares)
  // What one agent receives at a step; the shares are the link model's own objects.
  struct Received {
    int dst = 0;
    std::vector<std::shared_ptr<const Share>> shares;  // src order, one per src
  };
  static Relay plan_of(std::uint32_t step, const std::vector<Received>& boxes);
  std::deque<std::vector<Received>> delayed_;             // receptions waiting for delivery
  // The link model's state per directed link (src-1)*n + dst-1: the Gilbert-Elliott state
  // and the transmit queue (docs/CONFIG.md, "Link models").
  struct Queued {
    std::shared_ptr<const Share> share;
    std::uint64_t wire = 0;   // wire_bytes(share)
    double air_left = 0;      // bytes still to transmit, headers included
  };
  struct LinkState {
    bool bad = false;
    std::deque<Queued> queue;
    std::uint64_t queue_bytes = 0;
  };
  enum class Fate { Delivered, Range, Fragment, Burst, Random, Partition, Cut, Jamming };
  Fate decide(const Share& s, int src, int dst, double snr) const;
  void advance_bursts();
  void step_events();
  std::vector<LinkState> link_state_;
  std::int64_t bursts_at_ = -1;       // the step the Gilbert-Elliott states are for
  std::uint32_t oldest_queued_ = UINT32_MAX;  // step of the oldest share in any queue
  std::vector<std::uint8_t> cut_;     // this step: (src-1)*n + dst-1 cut
  std::vector<double> jam_pass_;      // this step: per UAV, P(no jam loss) for its links
  std::vector<std::vector<int>> partition_groups_;  // this step, per active partition: group per UAV id - 1
  std::vector<LinkStat> link_stats_;                      // of this step's relay()
  std::uint64_t sent_this_step_ = 0, dropped_this_step_ = 0;
  std::uint64_t total_sent_ = 0, total_dropped_ = 0;
  std::map<std::string, std::uint64_t> rejection_counts_;
  std::vector<Rejection> new_rejections_;
  std::vector<Event> pending_events_;
  std::vector<std::vector<double>> eta_buffer_;  // per-agent uncertainty maps of the step
  // Per agent id: the telemetry Q and its uncertainty (15) from the last step. Most cells
  // keep their Q bit for bit, so exp() runs only where a map changed.
  std::vector<std::vector<float>> q_seen_;
  std::vector<std::vector<double>> eta_seen_;
};

}  // namespace swarm
