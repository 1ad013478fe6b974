// Mission configuration: plain structs with in-class defaults, strict YAML loading and
// validation whose messages name the field, the value and the rule.
//
// Defaults reproduce the paper's Scenario 1 (Sec. 5.1, Tables 1 and 2). Parameters the
// paper does not give (K_eta, lambda_A..D, G_s, E_s, d_s, T_0, p_max, p_min, Q_max, T, the
// rivaling force) are ours; docs/CONFIG.md lists every key and says which are ours.
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace swarm {

/// Thrown by load and validate; what() names field, value and rule.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Validated limits that also bound every message of a mission (swarm::MessageBounds,
/// docs/DDS.md "Bad input"): a map is at most kMaxCells floats (4 MiB).
inline constexpr int kMaxCells = 1 << 20;  ///< grid.cells_x * grid.cells_y (e.g. 1024 x 1024)
inline constexpr int kMaxTeamSize = 128;   ///< team.size
inline constexpr int kMaxHorizon = 10;     ///< planner.horizon (3^T paths)

struct GridConfig {
  int cells_x = 50;            ///< L_x, cells along x (index m)
  int cells_y = 50;            ///< L_y, cells along y (index n)
  double cell_size_m = 40.0;   ///< Delta x = Delta y; the region is centred on the origin
};

struct TimeConfig {
  double dt_s = 0.1;           ///< Delta t
  int max_steps = 4000;        ///< the mission ends at this step if not complete before
};

struct UavConfig {
  double speed_mps = 400.0;    ///< v_c: one 40 m cell per 0.1 s step, as in the paper
};

struct SensorConfig {
  double radius_m = 60.0;      ///< R_s
  double p_detect = 0.9;       ///< p_d
  double p_false = 0.3;        ///< p_f
};

/// How the world decides a share's delivery from the two poses (docs/CONFIG.md, "Link
/// models"). Disk: within R_c or not (the paper). LogDistance: path loss with shadowing
/// -> SNR -> BER of the modulation -> PER of the share's fragments.
enum class LinkModel { Disk, LogDistance };
/// Closed-form bit error rates (radio.hpp): coherent BPSK, Gray QPSK, 16-QAM, 64-QAM,
/// non-coherent binary FSK.
enum class Modulation { Bpsk, Qpsk, Qam16, Qam64, Fsk };
/// Named radios (comm.radio): each sets every comm.link key (CONFIG.md cites the figures).
enum class RadioPreset { None, SikTelemetry, EspNow, LoraSf7, Wifi80211a };

/// An asymmetric override of one directed link src -> dst (comm.link.pairs).
struct LinkPairConfig {
  int src = 1;
  int dst = 2;
  double extra_path_loss_db = 0;  ///< added to the path loss (log_distance only)
  double loss_prob = 0;           ///< extra i.i.d. loss on this directed link
};

/// The radio link model (comm.link.*): propagation, overlays, bitrate cap and queue.
struct LinkConfig {
  LinkModel model = LinkModel::Disk;
  double tx_power_dbm = 20;          ///< P_t
  double path_loss_d0_db = 40.05;    ///< L_0 at d_0 (free space at 2.4 GHz and 1 m)
  double d0_m = 1;                   ///< d_0, reference distance
  double exponent = 2;               ///< n of the log-distance law
  double shadowing_sigma_db = 0;     ///< sigma of the log-normal shadowing, per link per step
  double noise_floor_dbm = -95;      ///< N over the receiver bandwidth
  double processing_gain_db = 0;     ///< spreading gain added to the SNR before the BER
  Modulation modulation = Modulation::Bpsk;
  int mtu_bytes = 1500;              ///< payload bytes per fragment
  int header_bytes = 0;              ///< per fragment on the air (PHY/MAC framing)
  double bitrate_bps = 0;            ///< per directed link; 0: no cap, no queue
  int queue_limit_shares = 0;        ///< tail drop beyond this many waiting shares; 0: none
  std::int64_t queue_limit_bytes = 0;  ///< tail drop beyond this many waiting bytes; 0: none
  double ge_p = 0;                   ///< Gilbert-Elliott P(good -> bad) per step; 0: no burst overlay
  double ge_r = 1;                   ///< P(bad -> good) per step
  double ge_h = 0;                   ///< P(a share gets through | bad)
  double ge_k = 1;                   ///< P(a share gets through | good)
  std::vector<LinkPairConfig> pairs = {};
};

enum class CommEventKind { Partition, Cut, Jam };
enum class JamShape { Disk, Rect };

/// A scheduled communication event (comm.events), active for start_s <= t < end_s.
struct CommEventConfig {
  CommEventKind type = CommEventKind::Partition;
  double start_s = 0;
  double end_s = 0;
  std::vector<std::vector<int>> groups = {};  ///< partition: UAV ids per group; unnamed UAVs form one more group
  std::vector<std::vector<int>> links = {};   ///< cut: directed [src, dst] pairs
  bool both_directions = true;                ///< cut: also dst -> src
  JamShape shape = JamShape::Disk;            ///< jam region
  double x_m = 0, y_m = 0, radius_m = 0;      ///< jam disk: centre and radius (world frame)
  double x_min_m = 0, y_min_m = 0, x_max_m = 0, y_max_m = 0;  ///< jam rectangle
  double loss_prob = 1;                       ///< jam: extra loss while src or dst is inside (1: no link)
};

/// What a share carries on the wire (docs/CONFIG.md "Share encodings", swarm/encoding.hpp):
/// H as float32 (the paper's share), H quantised to int8 / int16 codes, sparse deltas of
/// those codes with keyframes, or only the step's observations (evidence fusion).
enum class ShareEncoding : std::uint8_t { Float32 = 0, Int8 = 1, Int16 = 2, Delta8 = 3, Delta16 = 4, Observations = 5 };
/// What a receiver fuses of a neighbour whose delta copy is stale (a missed share, until
/// the next keyframe): nothing (Exclude) or the copy as of its last complete share (Fuse).
enum class StaleCopy : std::uint8_t { Exclude, Fuse };

struct EncodingConfig {
  ShareEncoding kind = ShareEncoding::Float32;
  double q_max = 6.0;          ///< the quantiser's range [-q_max, q_max] (int and delta kinds)
  int keyframe_every = 10;     ///< delta kinds: every this many shares of a sender is a keyframe
  StaleCopy stale_copy = StaleCopy::Exclude;  ///< delta kinds: a stale copy is left out or fused as it is
};

struct CommConfig {
  double range_m = 4000.0;     ///< R_c
  double loss_prob = 0.0;      ///< independent loss per relayed share
  int delay_steps = 0;         ///< shares delivered this many steps late (0: same step)
  RadioPreset radio = RadioPreset::None;  ///< reading it sets every comm.link key
  LinkConfig link;
  std::vector<CommEventConfig> events = {};
  EncodingConfig encoding;
};

/// The comm.link values of a preset (None: the defaults, the disk model).
LinkConfig radio_preset(RadioPreset preset);

enum class FusionMode { Consensus, Evidence, None };
enum class Case2Scope { Uncertain, All };
enum class ConnectivityMode { Mst, Full, None };

struct MapConfig {
  double prior_p = 0.5;        ///< p_{i,c,0}
  double p_max = 0.9;          ///< confirmation of presence
  double p_min = 0.1;          ///< confirmation of absence
  double q_max = 6.0;          ///< clamp of Q, Sec. 3.1.2
  double k_eta = 2.1;          ///< K_eta of (15): eta(p_max) = eta(p_min) ~ 0.01
  FusionMode fusion = FusionMode::Consensus;  ///< (13); Evidence: ours; None: Scenario 7 uncooperative
};

struct PheromoneConfig {
  bool revisit = true;         ///< false: the method of ref. [16] (no release)
  double g_s = 0.2;            ///< G_s propagation factor
  double e_s = 0.05;           ///< E_s evaporation factor
  double d_s = 1.0;            ///< d_s release amount per step
  double t0_s = 60.0;          ///< T_0 of revisit Case 2
  Case2Scope case2_scope = Case2Scope::Uncertain;  ///< All: the literal Case 2
};

struct PlannerConfig {
  int horizon = 3;             ///< T: 3^T candidate paths
  double lambda_a = 1.0;       ///< exploration reward weight (22)
  double lambda_b = 0.2;       ///< pheromone reward weight (23)
  double lambda_c = 1.0;       ///< collision cost weight (25)
  double lambda_d = 1.0;       ///< connectivity cost weight (30)
  double rival_range_m = 120.0;        ///< rivaling force acts within this distance
  double rival_heading_deg = 45.0;     ///< ... from UAVs within this angle of same/opposite heading
  double rival_gain = 1.0;             ///< |F_{j->i}| = gain * cell_size / d_ij
  double collision_penalty = 50.0;     ///< added to J_C per predicted same-cell waypoint (q >= 2)
  int safety_depth = 3;                ///< steps of the pairwise collision safety game (0: off)
  double r_c_ratio = 0.8;              ///< r_c / R_c of (28)
  bool fov_once = false;       ///< count each FoV cell once per candidate path (ours; literal: off)
};

struct ConnectivityConfig {
  ConnectivityMode mode = ConnectivityMode::Mst;
};

struct MissionEndConfig {
  double stop_uncertainty = 0.01;  ///< complete when global average uncertainty (33) <= this
};

/// How the distributed system treats time and slow agents (DESIGN.md sec. 3).
struct RuntimeConfig {
  bool realtime = false;        ///< false: lock-step as fast as possible; true: paced at dt
  double step_timeout_s = 2.0;  ///< per-phase deadline; a late agent sent nothing that step
  int lost_after = 5;           ///< missed steps in a row before an agent is LOST
};

enum class Placement { Table, Random };

/// A map layer of the recording (docs/RECORDING.md), in channel order.
enum class MapLayer { Probability, Uncertainty, Pheromone, Revisit };

/// recording.mcap of the run folder (docs/RECORDING.md). Not part of the algorithm: no
/// metric, CSV or event depends on it.
struct RecordingConfig {
  bool enabled = true;  ///< write recording.mcap (swarm sim/run --no-recording: false)
  int every_steps = 1;  ///< record the steps k with k % every_steps == 0
  /// The map layers recorded per UAV; pheromone and revisit ride in the distributed
  /// run's telemetry only when listed here.
  std::vector<MapLayer> maps = {MapLayer::Probability, MapLayer::Uncertainty, MapLayer::Pheromone,
                                MapLayer::Revisit};
  bool records(std::uint32_t step) const { return enabled && step % static_cast<std::uint32_t>(every_steps) == 0; }
  bool has(MapLayer layer) const;
};

struct UavInit {
  int m = 1;                   ///< 1-based cell (m, n)
  int n = 1;
  int heading_deg = 0;         ///< multiple of 45, 0 = east, counter-clockwise
};

struct TeamConfig {
  int size = 4;
  Placement placement = Placement::Table;
  std::vector<UavInit> uavs = {{10, 1, 45}, {20, 1, 135}, {30, 1, 45}, {40, 1, 135}};
};

struct TargetCell {
  int m = 1;
  int n = 1;
};

struct TargetsConfig {
  int count = 3;
  Placement placement = Placement::Table;
  std::vector<TargetCell> cells = {{10, 10}, {10, 40}, {40, 10}};
};

struct MissionConfig {
  std::string name = "scenario1";
  std::uint64_t seed = 1;
  GridConfig grid;
  TimeConfig time;
  UavConfig uav;
  SensorConfig sensor;
  CommConfig comm;
  MapConfig maps;
  PheromoneConfig pheromone;
  PlannerConfig planner;
  ConnectivityConfig connectivity;
  MissionEndConfig mission;
  RuntimeConfig runtime;
  TeamConfig team;
  TargetsConfig targets;
  RecordingConfig recording;

  /// Throws ConfigError naming the first violated rule.
  void validate() const;
};

/// The largest scenario text (file, --set value or mission announcement) the loader reads:
/// 1 MiB, about 50,000 target-table entries; anything bigger is refused before parsing.
inline constexpr std::size_t kMaxConfigBytes = std::size_t{1} << 20;
/// YAML structure limits, checked before any key is read: nesting depth and nodes
/// (aliases count once per use), and a --set key's length and dotted levels.
inline constexpr int kMaxConfigDepth = 16;
inline constexpr std::size_t kMaxConfigNodes = 100'000;
inline constexpr std::size_t kMaxOverrideKeyBytes = 256;
inline constexpr int kMaxOverrideKeyLevels = 8;

/// Parses YAML text: exactly one document, no tags, no duplicate keys, keys are plain
/// scalars, strings valid UTF-8 without control characters. Unknown keys, wrong types and
/// invalid values throw ConfigError; `origin` prefixes messages (a file name).
MissionConfig load_mission_yaml(const std::string& yaml_text, const std::string& origin = "config");
/// Refuses a folder, and any file (or device, or pipe) longer than kMaxConfigBytes without
/// reading more than that.
MissionConfig load_mission_file(const std::string& path);

/// Applies "a.b.c=value" overrides (command lines, experiment sweeps) with the same
/// strictness as the file, then validates.
void apply_override(MissionConfig& cfg, const std::string& assignment);
/// Applies several overrides, then validates once: a set may only be valid together
/// (team.size=5 with a five-entry team.uavs). All or nothing.
void apply_overrides(MissionConfig& cfg, const std::vector<std::string>& assignments);

/// The fully resolved configuration as YAML (written to a run's config.yaml and sent to
/// the agents in the mission announcement). Numbers are the shortest text that reads back
/// exactly (0.1, not 0.10000000000000001): load_mission_yaml(to_yaml(c)) equals c.
std::string to_yaml(const MissionConfig& cfg);

/// The shortest text that reads back as exactly v (std::to_chars): 0.1, 1e-09, 1000.
std::string format_shortest(double v);

const char* to_string(FusionMode m);
const char* to_string(Case2Scope s);
const char* to_string(ConnectivityMode m);
const char* to_string(Placement p);
const char* to_string(MapLayer layer);
const char* to_string(LinkModel m);
const char* to_string(Modulation m);
const char* to_string(RadioPreset p);
const char* to_string(CommEventKind k);
const char* to_string(ShareEncoding e);
const char* to_string(StaleCopy s);

}  // namespace swarm
