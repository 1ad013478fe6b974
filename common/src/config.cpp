#include "swarm/config.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <fstream>
#include <set>
#include <sstream>
#include <type_traits>

#include "swarm/grid.hpp"

namespace swarm {
namespace {

// One table of keys serves reading, writing and overriding: each visit() below lists a
// struct's keys once, so the loader, config.yaml and the config reference cannot drift.
template <class V> void visit(V& v, GridConfig& c) {
  v("cells_x", c.cells_x);
  v("cells_y", c.cells_y);
  v("cell_size_m", c.cell_size_m);
}
template <class V> void visit(V& v, TimeConfig& c) {
  v("dt_s", c.dt_s);
  v("max_steps", c.max_steps);
}
template <class V> void visit(V& v, UavConfig& c) { v("speed_mps", c.speed_mps); }
template <class V> void visit(V& v, SensorConfig& c) {
  v("radius_m", c.radius_m);
  v("p_detect", c.p_detect);
  v("p_false", c.p_false);
}
template <class V> void visit(V& v, CommConfig& c) {
  v("range_m", c.range_m);
  v("loss_prob", c.loss_prob);
  v("delay_steps", c.delay_steps);
}
template <class V> void visit(V& v, MapConfig& c) {
  v("prior_p", c.prior_p);
  v("p_max", c.p_max);
  v("p_min", c.p_min);
  v("q_max", c.q_max);
  v("k_eta", c.k_eta);
  v("fusion", c.fusion);
}
template <class V> void visit(V& v, PheromoneConfig& c) {
  v("revisit", c.revisit);
  v("g_s", c.g_s);
  v("e_s", c.e_s);
  v("d_s", c.d_s);
  v("t0_s", c.t0_s);
  v("case2_scope", c.case2_scope);
}
template <class V> void visit(V& v, PlannerConfig& c) {
  v("horizon", c.horizon);
  v("lambda_a", c.lambda_a);
  v("lambda_b", c.lambda_b);
  v("lambda_c", c.lambda_c);
  v("lambda_d", c.lambda_d);
  v("rival_range_m", c.rival_range_m);
  v("rival_heading_deg", c.rival_heading_deg);
  v("rival_gain", c.rival_gain);
  v("collision_penalty", c.collision_penalty);
  v("safety_depth", c.safety_depth);
  v("r_c_ratio", c.r_c_ratio);
  v("fov_once", c.fov_once);
}
template <class V> void visit(V& v, ConnectivityConfig& c) { v("mode", c.mode); }
template <class V> void visit(V& v, MissionEndConfig& c) { v("stop_uncertainty", c.stop_uncertainty); }
template <class V> void visit(V& v, RuntimeConfig& c) {
  v("realtime", c.realtime);
  v("step_timeout_s", c.step_timeout_s);
  v("lost_after", c.lost_after);
}
template <class V> void visit(V& v, UavInit& c) {
  v("m", c.m);
  v("n", c.n);
  v("heading_deg", c.heading_deg);
}
template <class V> void visit(V& v, TargetCell& c) {
  v("m", c.m);
  v("n", c.n);
}
template <class V> void visit(V& v, TeamConfig& c) {
  v("size", c.size);
  v("placement", c.placement);
  v("uavs", c.uavs);
}
template <class V> void visit(V& v, TargetsConfig& c) {
  v("count", c.count);
  v("placement", c.placement);
  v("cells", c.cells);
}
template <class V> void visit(V& v, MissionConfig& c) {
  v("name", c.name);
  v("seed", c.seed);
  v("grid", c.grid);
  v("time", c.time);
  v("uav", c.uav);
  v("sensor", c.sensor);
  v("comm", c.comm);
  v("maps", c.maps);
  v("pheromone", c.pheromone);
  v("planner", c.planner);
  v("connectivity", c.connectivity);
  v("mission", c.mission);
  v("runtime", c.runtime);
  v("team", c.team);
  v("targets", c.targets);
}

template <class E> struct EnumNames;
template <> struct EnumNames<FusionMode> {
  static constexpr std::pair<FusionMode, const char*> table[] = {
      {FusionMode::Consensus, "consensus"}, {FusionMode::Evidence, "evidence"}, {FusionMode::None, "none"}};
};
template <> struct EnumNames<Case2Scope> {
  static constexpr std::pair<Case2Scope, const char*> table[] = {{Case2Scope::Uncertain, "uncertain"},
                                                                  {Case2Scope::All, "all"}};
};
template <> struct EnumNames<ConnectivityMode> {
  static constexpr std::pair<ConnectivityMode, const char*> table[] = {
      {ConnectivityMode::Mst, "mst"}, {ConnectivityMode::Full, "full"}, {ConnectivityMode::None, "none"}};
};
template <> struct EnumNames<Placement> {
  static constexpr std::pair<Placement, const char*> table[] = {{Placement::Table, "table"},
                                                                 {Placement::Random, "random"}};
};

template <class E> const char* enum_name(E e) {
  for (const auto& [value, name] : EnumNames<E>::table)
    if (value == e) return name;
  return "?";
}

template <class E> std::string enum_choices() {
  std::string s;
  for (const auto& [value, name] : EnumNames<E>::table) s += (s.empty() ? "" : " | ") + std::string(name);
  return s;
}

template <class T> constexpr bool is_struct_v = std::is_class_v<T> && !std::is_same_v<T, std::string>;
template <class T> struct is_vector : std::false_type {};
template <class T> struct is_vector<std::vector<T>> : std::true_type {};

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

// Optimal string alignment distance: insertions, deletions, substitutions and swaps of
// two neighbours ("horizont" -> "horizon": 1, "p_detcet" -> "p_detect": 1).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The known key closest to an unknown one, or "" when none is close: within two fifths of
// the key's length (at least 1, at most 3 edits), or one key a prefix of the other
// ("radius" -> "radius_m"). Underscores do not count ("cellsize" -> "cell_size_m", not
// "cells_x"). Ties go to the key listed first.
std::string no_underscores(std::string s) {
  std::erase(s, '_');
  return s;
}

std::string closest_key(const std::string& key, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& k : known) {
    const std::size_t dist = edit_distance(no_underscores(key), no_underscores(k));
    const bool prefix = key.size() >= 3 && k.size() >= 3 && (k.rfind(key, 0) == 0 || key.rfind(k, 0) == 0);
    const std::size_t limit = std::clamp<std::size_t>(key.size() * 2 / 5, 1, 3);
    if (dist > limit && !prefix) continue;
    if (dist < best_d) {
      best_d = dist;
      best = k;
    }
  }
  return best;
}

// Reads the keys present in a YAML mapping into an existing struct; absent keys keep
// their value, unknown keys throw.
class Reader {
 public:
  Reader(const YAML::Node& node, std::string path, std::string origin)
      : node_(node), path_(std::move(path)), origin_(std::move(origin)) {}

  template <class T> void operator()(const char* key, T& field) {
    seen_.insert(key);
    known_.push_back(key);
    const YAML::Node child = node_[key];
    if (!child) return;
    read(child, join(path_, key), field);
  }

  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (seen_.count(key)) continue;
      // Where a file says it ("scenario.yaml:7:3: ..."); an override has no line.
      const YAML::Mark mark = kv.first.Mark();
      const std::string where = mark.line >= 0 && origin_ != "override"
                                    ? origin_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1)
                                    : origin_;
      const std::string hint = closest_key(key, known_);
      throw ConfigError(where + ": " + join(path_, key) + ": unknown key" +
                        (hint.empty() ? "" : "; did you mean '" + join(path_, hint) + "'?") +
                        " (see docs/CONFIG.md for the keys of '" + (path_.empty() ? std::string("top level") : path_) +
                        "')");
    }
  }

  template <class S> static void read_struct(const YAML::Node& n, const std::string& path, const std::string& origin,
                                             S& s) {
    if (!n.IsMap()) throw ConfigError(origin + ": " + path + ": expected a mapping, got " + scalar_text(n));
    Reader r(n, path, origin);
    visit(r, s);
    r.finish();
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw ConfigError(origin_ + ": " + field + ": " + what);
  }

  template <class T> void read(const YAML::Node& n, const std::string& field, T& out) {
    if constexpr (is_vector<T>::value) {
      if (!n.IsSequence()) fail(field, "expected a list, got " + scalar_text(n));
      T items;
      for (std::size_t i = 0; i < n.size(); ++i) {
        typename T::value_type item{};
        read_struct(n[i], field + "[" + std::to_string(i) + "]", origin_, item);
        items.push_back(item);
      }
      out = std::move(items);
    } else if constexpr (std::is_enum_v<T>) {
      if (!n.IsScalar()) fail(field, "expected one of " + enum_choices<T>() + ", got " + scalar_text(n));
      for (const auto& [value, name] : EnumNames<T>::table)
        if (n.Scalar() == name) {
          out = value;
          return;
        }
      fail(field, "'" + n.Scalar() + "' is not one of " + enum_choices<T>());
    } else if constexpr (is_struct_v<T>) {
      read_struct(n, field, origin_, out);
    } else {
      if (!n.IsScalar()) fail(field, "expected a " + type_word<T>() + ", got " + scalar_text(n));
      const std::string& s = n.Scalar();
      if constexpr (std::is_same_v<T, bool>) {
        if (s == "true") out = true;
        else if (s == "false") out = false;
        else fail(field, "expected true or false, got '" + s + "'");
      } else if constexpr (std::is_same_v<T, std::string>) {
        out = s;
      } else {
        // Parse strictly: "12abc" or "1.5" for an integer is an error, not a truncation.
        std::istringstream is(s);
        if constexpr (std::is_integral_v<T>) {
          // from_chars parses the whole text in T's own range: no silent truncation.
          T v{};
          const char* end = s.data() + s.size();
          const auto [ptr, ec] = std::from_chars(s.data(), end, v);
          if (ec == std::errc::result_out_of_range)
            fail(field, "'" + s + "' is out of range [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                            std::to_string(std::numeric_limits<T>::max()) + "]");
          if (ec != std::errc() || ptr != end)
            fail(field, std::string(std::is_unsigned_v<T> ? "expected a non-negative integer" : "expected an integer") +
                            ", got '" + s + "'");
          out = v;
        } else {
          double v = 0;
          if (!(is >> v) || !(is >> std::ws).eof() || !std::isfinite(v))
            fail(field, "expected a finite number, got '" + s + "'");
          out = v;
        }
      }
    }
  }

  template <class T> static std::string type_word() {
    if constexpr (std::is_same_v<T, bool>) return "boolean";
    else if constexpr (std::is_same_v<T, std::string>) return "string";
    else if constexpr (std::is_integral_v<T>) return "integer";
    else return "number";
  }

  const YAML::Node& node_;
  std::string path_;
  std::string origin_;
  std::set<std::string> seen_;
  std::vector<std::string> known_;  ///< in the order of the reference
};

class Writer {
 public:
  explicit Writer(YAML::Emitter& out) : out_(out) {}
  template <class T> void operator()(const char* key, T& field) {
    out_ << YAML::Key << key << YAML::Value;
    write(field);
  }

 private:
  template <class T> void write(T& v) {
    if constexpr (is_vector<T>::value) {
      out_ << YAML::BeginSeq;
      for (auto& item : v) {
        out_ << YAML::Flow;
        write(item);
      }
      out_ << YAML::EndSeq;
    } else if constexpr (std::is_enum_v<T>) {
      out_ << enum_name(v);
    } else if constexpr (is_struct_v<T>) {
      out_ << YAML::BeginMap;
      visit(*this, v);
      out_ << YAML::EndMap;
    } else if constexpr (std::is_floating_point_v<T>) {
      out_ << format_shortest(v);
    } else {
      out_ << v;
    }
  }
  YAML::Emitter& out_;
};

[[noreturn]] void invalid(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os.precision(10);
  os << field << " = " << value << ": " << rule;
  throw ConfigError(os.str());
}

void require(bool ok, const std::string& field, double value, const std::string& rule) {
  if (!ok) invalid(field, value, rule);
}

}  // namespace

std::string format_shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back as v
  return std::string(buf, r.ptr);
}

const char* to_string(FusionMode m) { return enum_name(m); }
const char* to_string(Case2Scope s) { return enum_name(s); }
const char* to_string(ConnectivityMode m) { return enum_name(m); }
const char* to_string(Placement p) { return enum_name(p); }

void MissionConfig::validate() const {
  const auto& g = grid;
  require(g.cells_x >= 2 && g.cells_x <= 2000, "grid.cells_x", g.cells_x, "must be in [2, 2000]");
  require(g.cells_y >= 2 && g.cells_y <= 2000, "grid.cells_y", g.cells_y, "must be in [2, 2000]");
  {
    const long long cells = static_cast<long long>(g.cells_x) * g.cells_y;
    require(cells <= kMaxCells, "grid.cells_x * grid.cells_y", static_cast<double>(cells),
            "must be at most " + std::to_string(kMaxCells) + " cells (a map of 4 MiB: the bound of every map sample)");
  }
  require(g.cell_size_m > 0, "grid.cell_size_m", g.cell_size_m, "must be > 0");
  require(time.dt_s > 0, "time.dt_s", time.dt_s, "must be > 0");
  require(time.max_steps >= 1 && time.max_steps <= 10'000'000, "time.max_steps", time.max_steps,
          "must be in [1, 10000000]");
  require(uav.speed_mps > 0, "uav.speed_mps", uav.speed_mps, "must be > 0");
  {
    // Kinematics (1) must move the UAV at least one cell per step in every heading,
    // otherwise In[.] rounds the diagonal move to zero and the UAV stands still.
    const double step_cells = uav.speed_mps * time.dt_s / g.cell_size_m;
    require(std::lround(step_cells * std::cos(M_PI / 4)) >= 1, "uav.speed_mps", uav.speed_mps,
            "speed_mps * dt_s / cell_size_m * cos(45 deg) must round to >= 1 cell (kinematics (1))");
  }
  require(sensor.radius_m >= 0, "sensor.radius_m", sensor.radius_m,
          "must be >= 0 so the FoV (6) holds at least the UAV's own cell");
  require(sensor.p_false > 0 && sensor.p_false < 0.5, "sensor.p_false", sensor.p_false,
          "must satisfy 0 < p_false < 0.5 < p_detect < 1 (Theorem 1)");
  require(sensor.p_detect > 0.5 && sensor.p_detect < 1, "sensor.p_detect", sensor.p_detect,
          "must satisfy 0 < p_false < 0.5 < p_detect < 1 (Theorem 1)");
  require(comm.range_m > 0, "comm.range_m", comm.range_m, "must be > 0");
  require(comm.loss_prob >= 0 && comm.loss_prob < 1, "comm.loss_prob", comm.loss_prob, "must be in [0, 1)");
  require(comm.delay_steps >= 0 && comm.delay_steps <= 1000, "comm.delay_steps", comm.delay_steps,
          "must be in [0, 1000]");
  require(maps.prior_p > 0 && maps.prior_p < 1, "maps.prior_p", maps.prior_p, "must be in (0, 1) (Theorem 1)");
  require(maps.p_max > 0.5 && maps.p_max < 1, "maps.p_max", maps.p_max, "must be in (0.5, 1)");
  require(maps.p_min > 0 && maps.p_min < 0.5, "maps.p_min", maps.p_min, "must be in (0, 0.5)");
  require(maps.q_max > 0, "maps.q_max", maps.q_max, "must be > 0");
  {
    const double q_needed = std::max(std::abs(std::log(1 / maps.p_max - 1)), std::abs(std::log(1 / maps.p_min - 1)));
    require(maps.q_max > q_needed, "maps.q_max", maps.q_max,
            "must exceed |ln(1/p - 1)| of p_max and p_min, or no cell can ever be confirmed");
  }
  require(maps.k_eta > 0, "maps.k_eta", maps.k_eta, "must be > 0 (15)");
  require(pheromone.g_s > 0 && pheromone.g_s < 1, "pheromone.g_s", pheromone.g_s, "must be in (0, 1) (18)");
  require(pheromone.e_s >= 0 && pheromone.e_s < 1, "pheromone.e_s", pheromone.e_s, "must be in [0, 1) (18)");
  require(pheromone.d_s >= 0, "pheromone.d_s", pheromone.d_s, "must be >= 0");
  require(pheromone.t0_s > 0, "pheromone.t0_s", pheromone.t0_s, "must be > 0");
  const auto& p = planner;
  require(p.horizon >= 1 && p.horizon <= kMaxHorizon, "planner.horizon", p.horizon, "must be in [1, 10] (3^T paths)");
  require(p.lambda_a >= 0, "planner.lambda_a", p.lambda_a, "must be >= 0");
  require(p.lambda_b >= 0, "planner.lambda_b", p.lambda_b, "must be >= 0");
  require(p.lambda_c >= 0, "planner.lambda_c", p.lambda_c, "must be >= 0");
  require(p.lambda_d >= 0, "planner.lambda_d", p.lambda_d, "must be >= 0");
  require(p.rival_range_m >= 0, "planner.rival_range_m", p.rival_range_m, "must be >= 0");
  require(p.rival_heading_deg >= 0 && p.rival_heading_deg <= 90, "planner.rival_heading_deg", p.rival_heading_deg,
          "must be in [0, 90]");
  require(p.rival_gain >= 0, "planner.rival_gain", p.rival_gain, "must be >= 0");
  require(p.collision_penalty >= 0, "planner.collision_penalty", p.collision_penalty, "must be >= 0");
  require(p.safety_depth >= 0 && p.safety_depth <= 6, "planner.safety_depth", p.safety_depth, "must be in [0, 6]");
  require(p.r_c_ratio > 0 && p.r_c_ratio < 1, "planner.r_c_ratio", p.r_c_ratio, "must be in (0, 1) (28)");
  require(mission.stop_uncertainty > 0 && mission.stop_uncertainty < 1, "mission.stop_uncertainty",
          mission.stop_uncertainty, "must be in (0, 1)");

  require(runtime.step_timeout_s > 0 && runtime.step_timeout_s <= 3600, "runtime.step_timeout_s",
          runtime.step_timeout_s, "must be in (0, 3600]");
  require(runtime.lost_after >= 1, "runtime.lost_after", runtime.lost_after, "must be >= 1");

  const long long cells = static_cast<long long>(g.cells_x) * g.cells_y;
  require(team.size >= 1 && team.size <= kMaxTeamSize, "team.size", team.size, "must be in [1, 64]");
  require(team.size <= cells, "team.size", team.size, "must not exceed the number of cells");
  if (team.placement == Placement::Table) {
    if (static_cast<int>(team.uavs.size()) != team.size)
      invalid("team.uavs", static_cast<double>(team.uavs.size()),
              "placement 'table' needs exactly team.size = " + std::to_string(team.size) + " entries");
    std::set<std::pair<int, int>> used;
    for (std::size_t i = 0; i < team.uavs.size(); ++i) {
      const auto& u = team.uavs[i];
      const std::string f = "team.uavs[" + std::to_string(i) + "]";
      require(u.m >= 1 && u.m <= g.cells_x, f + ".m", u.m, "must be in [1, grid.cells_x]");
      require(u.n >= 1 && u.n <= g.cells_y, f + ".n", u.n, "must be in [1, grid.cells_y]");
      require(u.heading_deg % 45 == 0, f + ".heading_deg", u.heading_deg, "must be a multiple of 45 (8 headings)");
      require(used.insert({u.m, u.n}).second, f + ".m", u.m, "two UAVs may not start in the same cell");
    }
  }
  require(targets.count >= 0 && targets.count <= cells, "targets.count", targets.count,
          "must be in [0, number of cells]");
  if (targets.placement == Placement::Table) {
    if (static_cast<int>(targets.cells.size()) != targets.count)
      invalid("targets.cells", static_cast<double>(targets.cells.size()),
              "placement 'table' needs exactly targets.count = " + std::to_string(targets.count) + " entries");
    std::set<std::pair<int, int>> used;
    for (std::size_t i = 0; i < targets.cells.size(); ++i) {
      const auto& t = targets.cells[i];
      const std::string f = "targets.cells[" + std::to_string(i) + "]";
      require(t.m >= 1 && t.m <= g.cells_x, f + ".m", t.m, "must be in [1, grid.cells_x]");
      require(t.n >= 1 && t.n <= g.cells_y, f + ".n", t.n, "must be in [1, grid.cells_y]");
      require(used.insert({t.m, t.n}).second, f + ".m", t.m, "at most one target per cell (Sec. 2.1)");
    }
  }
}

MissionConfig load_mission_yaml(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": not valid YAML: " + e.what());
  }
  MissionConfig cfg;
  if (root.IsNull()) throw ConfigError(origin + ": empty file; expected a mapping of mission keys");
  Reader::read_struct(root, "", origin, cfg);
  try {
    cfg.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": " + e.what());
  }
  return cfg;
}

MissionConfig load_mission_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_mission_yaml(ss.str(), path);
}

namespace {

// Reads one KEY=VALUE into cfg without validating the whole (a set of overrides may
// only be valid together, e.g. team.size with a new team.uavs table).
void read_override(MissionConfig& cfg, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("override '" + assignment + "': expected KEY=VALUE, e.g. sensor.p_detect=0.7");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  // Build {a: {b: {c: value}}} and read it over the existing config.
  YAML::Node leaf;
  try {
    leaf = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("override '" + assignment + "': value is not valid YAML: " + e.what());
  }
  std::vector<std::string> parts;
  std::stringstream ks(key);
  for (std::string part; std::getline(ks, part, '.');) parts.push_back(part);
  YAML::Node root = leaf;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node parent(YAML::NodeType::Map);
    parent[*it] = root;
    root = parent;
  }
  Reader::read_struct(root, "", "override", cfg);
}

}  // namespace

void apply_override(MissionConfig& cfg, const std::string& assignment) { apply_overrides(cfg, {assignment}); }

void apply_overrides(MissionConfig& cfg, const std::vector<std::string>& assignments) {
  // Work on a copy: rejected overrides leave the config as it was.
  MissionConfig updated = cfg;
  for (const auto& a : assignments) read_override(updated, a);
  try {
    updated.validate();
  } catch (const ConfigError& e) {
    std::string list;
    for (const auto& a : assignments) list += (list.empty() ? "'" : ", '") + a + "'";
    throw ConfigError(std::string(assignments.size() == 1 ? "override " : "overrides ") + list + ": " + e.what());
  }
  cfg = std::move(updated);
}

std::string to_yaml(const MissionConfig& cfg) {
  YAML::Emitter out;
  MissionConfig copy = cfg;
  Writer w(out);
  out << YAML::BeginMap;
  visit(w, copy);
  out << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace swarm
