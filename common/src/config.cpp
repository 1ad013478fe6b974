#include "swarm/config.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <map>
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
template <class V> void visit(V& v, LinkPairConfig& c) {
  v("src", c.src);
  v("dst", c.dst);
  v("extra_path_loss_db", c.extra_path_loss_db);
  v("loss_prob", c.loss_prob);
}
template <class V> void visit(V& v, LinkConfig& c) {
  v("model", c.model);
  v("tx_power_dbm", c.tx_power_dbm);
  v("path_loss_d0_db", c.path_loss_d0_db);
  v("d0_m", c.d0_m);
  v("exponent", c.exponent);
  v("shadowing_sigma_db", c.shadowing_sigma_db);
  v("noise_floor_dbm", c.noise_floor_dbm);
  v("processing_gain_db", c.processing_gain_db);
  v("modulation", c.modulation);
  v("mtu_bytes", c.mtu_bytes);
  v("header_bytes", c.header_bytes);
  v("bitrate_bps", c.bitrate_bps);
  v("queue_limit_shares", c.queue_limit_shares);
  v("queue_limit_bytes", c.queue_limit_bytes);
  v("ge_p", c.ge_p);
  v("ge_r", c.ge_r);
  v("ge_h", c.ge_h);
  v("ge_k", c.ge_k);
  v("pairs", c.pairs);
}
template <class V> void visit(V& v, CommEventConfig& c) {
  v("type", c.type);
  v("start_s", c.start_s);
  v("end_s", c.end_s);
  v("groups", c.groups);
  v("links", c.links);
  v("both_directions", c.both_directions);
  v("shape", c.shape);
  v("x_m", c.x_m);
  v("y_m", c.y_m);
  v("radius_m", c.radius_m);
  v("x_min_m", c.x_min_m);
  v("y_min_m", c.y_min_m);
  v("x_max_m", c.x_max_m);
  v("y_max_m", c.y_max_m);
  v("loss_prob", c.loss_prob);
}
template <class V> void visit(V& v, EncodingConfig& c) {
  v("kind", c.kind);
  v("q_max", c.q_max);
  v("keyframe_every", c.keyframe_every);
  v("stale_copy", c.stale_copy);
}
template <class V> void visit(V& v, CommConfig& c) {
  v("range_m", c.range_m);
  v("loss_prob", c.loss_prob);
  v("delay_steps", c.delay_steps);
  // A preset sets every comm.link key when it is read (file or --set); comm.link keys
  // read after it (below, or in a later --set) override single values.
  v("radio", c.radio);
  if constexpr (requires { v.given("radio"); })
    if (v.given("radio")) c.link = radio_preset(c.radio);
  v("link", c.link);
  v("events", c.events);
  v("encoding", c.encoding);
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
template <class V> void visit(V& v, RecordingConfig& c) {
  v("enabled", c.enabled);
  v("every_steps", c.every_steps);
  v("maps", c.maps);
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
  v("recording", c.recording);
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
template <> struct EnumNames<LinkModel> {
  static constexpr std::pair<LinkModel, const char*> table[] = {{LinkModel::Disk, "disk"},
                                                                 {LinkModel::LogDistance, "log_distance"}};
};
template <> struct EnumNames<Modulation> {
  static constexpr std::pair<Modulation, const char*> table[] = {{Modulation::Bpsk, "bpsk"},
                                                                  {Modulation::Qpsk, "qpsk"},
                                                                  {Modulation::Qam16, "qam16"},
                                                                  {Modulation::Qam64, "qam64"},
                                                                  {Modulation::Fsk, "fsk"}};
};
template <> struct EnumNames<RadioPreset> {
  static constexpr std::pair<RadioPreset, const char*> table[] = {{RadioPreset::None, "none"},
                                                                   {RadioPreset::SikTelemetry, "sik_telemetry"},
                                                                   {RadioPreset::EspNow, "esp_now"},
                                                                   {RadioPreset::LoraSf7, "lora_sf7"},
                                                                   {RadioPreset::Wifi80211a, "wifi_80211a"}};
};
template <> struct EnumNames<CommEventKind> {
  static constexpr std::pair<CommEventKind, const char*> table[] = {
      {CommEventKind::Partition, "partition"}, {CommEventKind::Cut, "cut"}, {CommEventKind::Jam, "jam"}};
};
template <> struct EnumNames<JamShape> {
  static constexpr std::pair<JamShape, const char*> table[] = {{JamShape::Disk, "disk"}, {JamShape::Rect, "rect"}};
};
template <> struct EnumNames<ShareEncoding> {
  static constexpr std::pair<ShareEncoding, const char*> table[] = {
      {ShareEncoding::Float32, "float32"}, {ShareEncoding::Int8, "int8"},     {ShareEncoding::Int16, "int16"},
      {ShareEncoding::Delta8, "delta8"},   {ShareEncoding::Delta16, "delta16"}, {ShareEncoding::Observations, "observations"}};
};
template <> struct EnumNames<StaleCopy> {
  static constexpr std::pair<StaleCopy, const char*> table[] = {{StaleCopy::Exclude, "exclude"},
                                                                 {StaleCopy::Fuse, "fuse"}};
};
template <> struct EnumNames<Placement> {
  static constexpr std::pair<Placement, const char*> table[] = {{Placement::Table, "table"},
                                                                 {Placement::Random, "random"}};
};

template <> struct EnumNames<MapLayer> {
  static constexpr std::pair<MapLayer, const char*> table[] = {{MapLayer::Probability, "probability"},
                                                                {MapLayer::Uncertainty, "uncertainty"},
                                                                {MapLayer::Pheromone, "pheromone"},
                                                                {MapLayer::Revisit, "revisit"}};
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

// A text as a message shows it: at most 60 bytes, control and non-ASCII bytes as \xNN, so
// an error message stays one readable line whatever the input held.
std::string shown(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size() && i < 60; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (text.size() > 60) out += "...(" + std::to_string(text.size()) + " bytes)";
  return out;
}

// Valid UTF-8 (no overlong forms, no surrogates, at most U+10FFFF) without control
// characters (C0, DEL, C1): what summary.json, CSV headers and terminals can carry.
bool clean_text(const std::string& s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c < 0x20 || c == 0x7f) return false;
      ++i;
      continue;
    }
    int len = 0;
    std::uint32_t cp = 0;
    if ((c & 0xe0) == 0xc0) len = 2, cp = c & 0x1f;
    else if ((c & 0xf0) == 0xe0) len = 3, cp = c & 0x0f;
    else if ((c & 0xf8) == 0xf0) len = 4, cp = c & 0x07;
    else return false;
    if (i + len > s.size()) return false;
    for (int k = 1; k < len; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3f);
    }
    static constexpr std::uint32_t min_of_len[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < min_of_len[len] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return false;
    if (cp >= 0x80 && cp <= 0x9f) return false;  // C1 controls
    i += len;
  }
  return true;
}

// "scenario.yaml:7:3" where a file says it; an override's text has no useful line.
std::string where(const std::string& origin, const YAML::Mark& mark) {
  return mark.line >= 0 && origin != "override"
             ? origin + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1)
             : origin;
}

// The structure rules, checked on the whole tree before any key is read: no tags, keys
// are plain scalars and appear once per mapping, bounded depth and size (an alias counts
// each time it is used, so no "billion laughs").
class ShapeCheck {
 public:
  explicit ShapeCheck(std::string origin) : origin_(std::move(origin)) {}

  void node(const YAML::Node& n, const std::string& path, int depth) {
    if (++nodes_ > kMaxConfigNodes)
      throw ConfigError(origin_ + ": more than " + std::to_string(kMaxConfigNodes) +
                        " YAML nodes (aliases counted each time used): not a scenario");
    if (depth > kMaxConfigDepth)
      throw ConfigError(where(origin_, n.Mark()) + ": " + (path.empty() ? std::string("top level") : path) +
                        ": nested deeper than " + std::to_string(kMaxConfigDepth) + " levels: not a scenario");
    tag(n, path);
    if (n.IsMap()) {
      std::map<std::string, YAML::Mark> seen;
      for (const auto& kv : n) {
        const YAML::Node& k = kv.first;
        if (!k.IsScalar())
          throw ConfigError(where(origin_, k.Mark()) + ": " + (path.empty() ? std::string("top level") : path) +
                            ": a key must be a plain name, got " + (k.IsSequence() ? "a list" : k.IsMap() ? "a mapping" : "nothing") +
                            " as a key");
        tag(k, join(path, shown(k.Scalar())));
        const std::string field = join(path, shown(k.Scalar()));
        const auto [it, fresh] = seen.emplace(k.Scalar(), k.Mark());
        if (!fresh) {
          const bool lines = origin_ != "override" && it->second.line >= 0;
          throw ConfigError(where(origin_, k.Mark()) + ": " + field + ": duplicate key" +
                            (lines ? " (first at line " + std::to_string(it->second.line + 1) + ", again at line " +
                                         std::to_string(k.Mark().line + 1) + ")"
                                   : "") +
                            "; give each key once");
        }
        node(kv.second, field, depth + 1);
      }
    } else if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) node(n[i], path + "[" + std::to_string(i) + "]", depth + 1);
    }
  }

 private:
  void tag(const YAML::Node& n, const std::string& path) const {
    // "?" : a plain scalar or a collection, "!" : a quoted scalar; anything else was written.
    const std::string& t = n.Tag();
    if (t.empty() || t == "?" || t == "!") return;
    throw ConfigError(where(origin_, n.Mark()) + ": " + (path.empty() ? std::string("top level") : path) +
                      ": YAML tags are not accepted (got '" + shown(t) + "'); write the plain value");
  }
  std::string origin_;
  std::size_t nodes_ = 0;
};

// Counts the documents of a text (and where the second starts); nothing else.
struct DocumentCounter : YAML::EventHandler {
  int documents = 0;
  YAML::Mark second;
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents == 2) second = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

// Exactly one YAML document of at most kMaxConfigBytes (its shape is checked by the caller,
// on the whole tree).
YAML::Node parse_document(const std::string& text, const std::string& origin, const std::string& what) {
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(origin + ": " + what + " is " + std::to_string(text.size()) + " bytes, more than the limit of " +
                      std::to_string(kMaxConfigBytes) + " (1 MiB, docs/CONFIG.md)");
  YAML::Node root;
  DocumentCounter counter;
  try {
    root = YAML::Load(text);
    // A second document? At most two parser calls: YAML::LoadAll never returns on a
    // stray ',' (yaml-cpp 0.7; found by tests/fuzz/fuzz_config).
    std::istringstream in(text);
    YAML::Parser parser(in);
    for (int i = 0; i < 2 && parser.HandleNextDocument(counter); ++i) {
    }
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin + ": not valid YAML: " + e.what());
  }
  if (counter.documents > 1)
    throw ConfigError(where(origin, counter.second) + ": text after the first YAML document; " + what +
                      " is one document (remove the '---' or '...' separators, or a stray ',', ']' or '}')");
  return root;
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + shown(n.Scalar()) + "'";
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

  /// The key is in this mapping (what a preset needs to know: it was read just now).
  bool given(const char* key) const { return static_cast<bool>(node_[key]); }

  void finish() const {
    for (const auto& kv : node_) {
      const std::string key = kv.first.Scalar();  // ShapeCheck: keys are scalars
      if (seen_.count(key)) continue;
      // Long keys get no hint (edit distance is quadratic, and no key is that long).
      const std::string hint = key.size() <= 64 ? closest_key(key, known_) : "";
      throw ConfigError(where(origin_, kv.first.Mark()) + ": " + join(path_, shown(key)) + ": unknown key" +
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
        read(n[i], field + "[" + std::to_string(i) + "]", item);  // a struct item through read_struct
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
      fail(field, "'" + shown(n.Scalar()) + "' is not one of " + enum_choices<T>());
    } else if constexpr (is_struct_v<T>) {
      read_struct(n, field, origin_, out);
    } else {
      if (!n.IsScalar()) fail(field, "expected a " + type_word<T>() + ", got " + scalar_text(n));
      const std::string& s = n.Scalar();
      if constexpr (std::is_same_v<T, bool>) {
        if (s == "true") out = true;
        else if (s == "false") out = false;
        else fail(field, "expected true or false, got '" + shown(s) + "'");
      } else if constexpr (std::is_same_v<T, std::string>) {
        if (!clean_text(s)) fail(field, "'" + shown(s) + "' is not valid UTF-8 text without control characters");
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
            fail(field, "'" + shown(s) + "' is out of range [" + std::to_string(std::numeric_limits<T>::min()) + ", " +
                            std::to_string(std::numeric_limits<T>::max()) + "]");
          if (ec != std::errc() || ptr != end)
            fail(field, std::string(std::is_unsigned_v<T> ? "expected a non-negative integer" : "expected an integer") +
                            ", got '" + shown(s) + "'");
          out = v;
        } else {
          double v = 0;
          if (!(is >> v) || !(is >> std::ws).eof() || !std::isfinite(v))
            fail(field, "expected a finite number, got '" + shown(s) + "'");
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
        if constexpr (!std::is_arithmetic_v<typename T::value_type>) out_ << YAML::Flow;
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

// lo <= v <= hi, with the rule spelled "must be in [lo, hi]" plus why.
void require_range(double v, double lo, double hi, const std::string& field, const std::string& why = "") {
  std::ostringstream os;
  os.precision(10);
  os << "must be in [" << lo << ", " << hi << "]" << (why.empty() ? "" : " (" + why + ")");
  require(v >= lo && v <= hi, field, v, os.str());
}

// comm.link and comm.events (docs/CONFIG.md, "Link models" and "Scheduled events").
void validate_link(const MissionConfig& m) {
  const LinkConfig& l = m.comm.link;
  const int n = m.team.size;
  require_range(l.tx_power_dbm, -100, 100, "comm.link.tx_power_dbm");
  require_range(l.path_loss_d0_db, -100, 300, "comm.link.path_loss_d0_db");
  require(l.d0_m > 0 && l.d0_m <= 1e6, "comm.link.d0_m", l.d0_m, "must be in (0, 1e6]");
  require_range(l.exponent, 0, 10, "comm.link.exponent");
  require_range(l.shadowing_sigma_db, 0, 50, "comm.link.shadowing_sigma_db");
  require_range(l.noise_floor_dbm, -250, 100, "comm.link.noise_floor_dbm");
  require_range(l.processing_gain_db, 0, 60, "comm.link.processing_gain_db");
  require(l.mtu_bytes >= 1 && l.mtu_bytes <= 65536, "comm.link.mtu_bytes", l.mtu_bytes, "must be in [1, 65536]");
  require(l.header_bytes >= 0 && l.header_bytes <= 65536, "comm.link.header_bytes", l.header_bytes,
          "must be in [0, 65536]");
  require(l.bitrate_bps == 0 || (l.bitrate_bps >= 1 && l.bitrate_bps <= 1e12), "comm.link.bitrate_bps",
          l.bitrate_bps, "must be 0 (no cap) or in [1, 1e12]");
  require(l.queue_limit_shares >= 0 && l.queue_limit_shares <= 1'000'000, "comm.link.queue_limit_shares",
          l.queue_limit_shares, "must be in [0, 1000000] (0: no limit)");
  require(l.queue_limit_bytes >= 0 && l.queue_limit_bytes <= (std::int64_t{1} << 40), "comm.link.queue_limit_bytes",
          static_cast<double>(l.queue_limit_bytes), "must be in [0, 2^40] (0: no limit)");
  require_range(l.ge_p, 0, 1, "comm.link.ge_p", "a probability");
  require(l.ge_r > 0 && l.ge_r <= 1, "comm.link.ge_r", l.ge_r,
          "must be in (0, 1] (a probability; 0 would keep a link bad for ever)");
  require_range(l.ge_h, 0, 1, "comm.link.ge_h", "a probability");
  require_range(l.ge_k, 0, 1, "comm.link.ge_k", "a probability");
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < l.pairs.size(); ++i) {
    const auto& p = l.pairs[i];
    const std::string f = "comm.link.pairs[" + std::to_string(i) + "]";
    require(p.src >= 1 && p.src <= n, f + ".src", p.src, "must name a UAV: in [1, team.size]");
    require(p.dst >= 1 && p.dst <= n, f + ".dst", p.dst, "must name a UAV: in [1, team.size]");
    require(p.src != p.dst, f + ".dst", p.dst, "must differ from src (a directed link between two UAVs)");
    require(pairs.insert({p.src, p.dst}).second, f + ".dst", p.dst, "one override per directed link (src, dst)");
    require_range(p.extra_path_loss_db, -100, 300, f + ".extra_path_loss_db");
    require_range(p.loss_prob, 0, 1, f + ".loss_prob", "a probability");
  }
  const double mission_s = m.time.max_steps * m.time.dt_s;
  const CommEventConfig none;
  for (std::size_t i = 0; i < m.comm.events.size(); ++i) {
    const auto& e = m.comm.events[i];
    const std::string f = "comm.events[" + std::to_string(i) + "]";
    require(e.start_s >= 0 && e.start_s < mission_s, f + ".start_s", e.start_s,
            "must be in [0, time.max_steps * time.dt_s) (inside the mission)");
    require(e.end_s > e.start_s && e.end_s <= mission_s, f + ".end_s", e.end_s,
            "must be in (start_s, time.max_steps * time.dt_s] (inside the mission)");
    const bool partition = e.type == CommEventKind::Partition, cut = e.type == CommEventKind::Cut,
               jam = e.type == CommEventKind::Jam;
    require(partition || e.groups.empty(), f + ".groups", static_cast<double>(e.groups.size()),
            "only a partition has groups");
    require(cut || e.links.empty(), f + ".links", static_cast<double>(e.links.size()), "only a cut has links");
    if (partition) {
      require(!e.groups.empty(), f + ".groups", 0, "a partition needs at least one group");
      std::set<int> seen;
      for (std::size_t g = 0; g < e.groups.size(); ++g)
        for (std::size_t k = 0; k < e.groups[g].size(); ++k) {
          const int id = e.groups[g][k];
          const std::string fg = f + ".groups[" + std::to_string(g) + "][" + std::to_string(k) + "]";
          require(id >= 1 && id <= n, fg, id, "must name a UAV: in [1, team.size]");
          require(seen.insert(id).second, fg, id, "a UAV belongs to one group at most");
        }
    }
    if (cut) {
      require(!e.links.empty(), f + ".links", 0, "a cut needs at least one [src, dst] link");
      for (std::size_t k = 0; k < e.links.size(); ++k) {
        const std::string fl = f + ".links[" + std::to_string(k) + "]";
        require(e.links[k].size() == 2, fl, static_cast<double>(e.links[k].size()),
                "a link is two UAV ids [src, dst]");
        for (int id : e.links[k]) require(id >= 1 && id <= n, fl, id, "must name a UAV: in [1, team.size]");
        require(e.links[k][0] != e.links[k][1], fl, e.links[k][1], "src and dst must differ");
      }
    }
    if (jam) {
      require_range(e.loss_prob, 0, 1, f + ".loss_prob", "a probability");
      if (e.shape == JamShape::Disk) {
        require(e.radius_m > 0 && e.radius_m <= 1e9, f + ".radius_m", e.radius_m, "must be in (0, 1e9] (a jam disk)");
        require_range(e.x_m, -1e9, 1e9, f + ".x_m");
        require_range(e.y_m, -1e9, 1e9, f + ".y_m");
      } else {
        require_range(e.x_min_m, -1e9, 1e9, f + ".x_min_m");
        require_range(e.y_min_m, -1e9, 1e9, f + ".y_min_m");
        require(e.x_max_m > e.x_min_m && e.x_max_m <= 1e9, f + ".x_max_m", e.x_max_m,
                "must be in (x_min_m, 1e9] (a jam rectangle)");
        require(e.y_max_m > e.y_min_m && e.y_max_m <= 1e9, f + ".y_max_m", e.y_max_m,
                "must be in (y_min_m, 1e9] (a jam rectangle)");
      }
    } else {
      const bool jam_default = e.shape == none.shape && e.x_m == none.x_m && e.y_m == none.y_m &&
                               e.radius_m == none.radius_m && e.x_min_m == none.x_min_m &&
                               e.y_min_m == none.y_min_m && e.x_max_m == none.x_max_m &&
                               e.y_max_m == none.y_max_m && e.loss_prob == none.loss_prob;
      if (!jam_default)
        throw ConfigError(f + ".type = '" + enum_name(e.type) +
                          "': shape, x_m, y_m, radius_m, x/y_min/max_m and loss_prob belong to a jam event only");
    }
  }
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
const char* to_string(MapLayer layer) { return enum_name(layer); }

bool RecordingConfig::has(MapLayer layer) const { return std::find(maps.begin(), maps.end(), layer) != maps.end(); }
const char* to_string(LinkModel m) { return enum_name(m); }
const char* to_string(Modulation m) { return enum_name(m); }
const char* to_string(RadioPreset p) { return enum_name(p); }
const char* to_string(CommEventKind k) { return enum_name(k); }

// The presets of docs/CONFIG.md ("Radio presets"), which cites every figure; the values
// marked "ours" there are chosen, not measured.
LinkConfig radio_preset(RadioPreset preset) {
  LinkConfig c;
  if (preset == RadioPreset::None) return c;
  c.model = LinkModel::LogDistance;
  c.d0_m = 1;
  c.shadowing_sigma_db = 4;
  switch (preset) {
    case RadioPreset::SikTelemetry:  // 915 MHz GFSK, 64 kbit/s air rate, 20 dBm
      c.tx_power_dbm = 20;
      c.path_loss_d0_db = 31.7;
      c.exponent = 2.5;
      c.noise_floor_dbm = -117;
      c.modulation = Modulation::Fsk;
      c.mtu_bytes = 252;
      c.header_bytes = 8;
      c.bitrate_bps = 64000;
      break;
    case RadioPreset::EspNow:  // 2.4 GHz 802.11b DSSS 1 Mbit/s, 250 B frames
      c.tx_power_dbm = 19.5;
      c.path_loss_d0_db = 40.05;
      c.exponent = 2.5;
      c.noise_floor_dbm = -95.6;
      c.processing_gain_db = 10.4;
      c.modulation = Modulation::Bpsk;
      c.mtu_bytes = 250;
      c.header_bytes = 43;
      c.bitrate_bps = 1e6;
      break;
    case RadioPreset::LoraSf7:  // 868 MHz, SF7, 125 kHz: 5.47 kbit/s, 14 dBm
      c.tx_power_dbm = 14;
      c.path_loss_d0_db = 31.2;
      c.exponent = 2.5;
      c.noise_floor_dbm = -117;
      c.processing_gain_db = 21;
      c.modulation = Modulation::Fsk;
      c.mtu_bytes = 242;
      c.header_bytes = 13;
      c.bitrate_bps = 5470;
      break;
    case RadioPreset::Wifi80211a:  // 5.2 GHz OFDM QPSK 1/2: 12 Mbit/s, about 300 m
      c.tx_power_dbm = 20;
      c.path_loss_d0_db = 46.7;
      c.exponent = 2.1;
      c.noise_floor_dbm = -91;
      c.modulation = Modulation::Qpsk;
      c.mtu_bytes = 1500;
      c.header_bytes = 36;
      c.bitrate_bps = 12e6;
      break;
    case RadioPreset::None: break;
  }
  c.queue_limit_shares = 8;
  return c;
}
const char* to_string(ShareEncoding e) { return enum_name(e); }
const char* to_string(StaleCopy s) { return enum_name(s); }

void MissionConfig::validate() const {
  // name: it names the run folder (runs/<name>-seed<seed>-<time>) and sits in summary.json.
  if (name.empty() || name.size() > 64 || !clean_text(name) || name.find_first_of("/\\") != std::string::npos ||
      name.front() == '.')
    throw ConfigError("name = '" + shown(name) +
                      "': must be 1..64 bytes of UTF-8 text without control characters, '/' or '\\', not starting "
                      "with '.' (it names the run folder)");
  // Every number has a range: finite is checked on reading, and the ranges keep tiny,
  // huge and degenerate values out (a 1e-300 s timeout, a FoV loop over 1e12 cells).
  const auto& g = grid;
  require(g.cells_x >= 2 && g.cells_x <= 2000, "grid.cells_x", g.cells_x, "must be in [2, 2000]");
  require(g.cells_y >= 2 && g.cells_y <= 2000, "grid.cells_y", g.cells_y, "must be in [2, 2000]");
  {
    const long long cells = static_cast<long long>(g.cells_x) * g.cells_y;
    require(cells <= kMaxCells, "grid.cells_x * grid.cells_y", static_cast<double>(cells),
            "must be at most " + std::to_string(kMaxCells) + " cells (a map of 4 MiB: the bound of every map sample)");
  }
  require_range(g.cell_size_m, 0.01, 1e5, "grid.cell_size_m");
  require_range(time.dt_s, 1e-4, 3600, "time.dt_s");
  require(time.max_steps >= 1 && time.max_steps <= 10'000'000, "time.max_steps", time.max_steps,
          "must be in [1, 10000000]");
  require(uav.speed_mps > 0 && uav.speed_mps <= 1e5, "uav.speed_mps", uav.speed_mps, "must be in (0, 100000]");
  {
    // Kinematics (1) must move the UAV at least one cell per step in every heading,
    // otherwise In[.] rounds the diagonal move to zero and the UAV stands still; and at
    // most across the region (In[.] of a larger move is no cell of the grid).
    const double step_cells = uav.speed_mps * time.dt_s / g.cell_size_m;
    require(step_cells <= std::max(g.cells_x, g.cells_y), "uav.speed_mps", uav.speed_mps,
            "speed_mps * dt_s / cell_size_m must not exceed the longer side of the grid in cells");
    require(std::lround(step_cells * std::cos(M_PI / 4)) >= 1, "uav.speed_mps", uav.speed_mps,
            "speed_mps * dt_s / cell_size_m * cos(45 deg) must round to >= 1 cell (kinematics (1))");
  }
  require(sensor.radius_m >= 0, "sensor.radius_m", sensor.radius_m,
          "must be >= 0 so the FoV (6) holds at least the UAV's own cell");
  require(sensor.radius_m <= g.cell_size_m * std::max(g.cells_x, g.cells_y), "sensor.radius_m", sensor.radius_m,
          "must not exceed cell_size_m * the longer side of the grid (the FoV (6) need not reach past the region)");
  require(sensor.p_false > 0 && sensor.p_false < 0.5, "sensor.p_false", sensor.p_false,
          "must satisfy 0 < p_false < 0.5 < p_detect < 1 (Theorem 1)");
  require(sensor.p_detect > 0.5 && sensor.p_detect < 1, "sensor.p_detect", sensor.p_detect,
          "must satisfy 0 < p_false < 0.5 < p_detect < 1 (Theorem 1)");
  require(comm.range_m > 0 && comm.range_m <= 1e9, "comm.range_m", comm.range_m, "must be in (0, 1e9]");
  require(comm.loss_prob >= 0 && comm.loss_prob < 1, "comm.loss_prob", comm.loss_prob, "must be in [0, 1)");
  require(comm.delay_steps >= 0 && comm.delay_steps <= 1000, "comm.delay_steps", comm.delay_steps,
          "must be in [0, 1000]");
  validate_link(*this);
  require(comm.encoding.q_max > 0 && comm.encoding.q_max <= 50, "comm.encoding.q_max", comm.encoding.q_max,
          "must be in (0, 50]");
  require(comm.encoding.keyframe_every >= 1 && comm.encoding.keyframe_every <= 100000, "comm.encoding.keyframe_every",
          comm.encoding.keyframe_every, "must be in [1, 100000]");
  require(maps.prior_p > 0 && maps.prior_p < 1, "maps.prior_p", maps.prior_p, "must be in (0, 1) (Theorem 1)");
  require(maps.p_max > 0.5 && maps.p_max < 1, "maps.p_max", maps.p_max, "must be in (0.5, 1)");
  require(maps.p_min > 0 && maps.p_min < 0.5, "maps.p_min", maps.p_min, "must be in (0, 0.5)");
  require(maps.q_max > 0 && maps.q_max <= 50, "maps.q_max", maps.q_max,
          "must be in (0, 50] (|Q| = 50 is p = 1 - 2e-22; exp(Q) must not overflow)");
  {
    const double q_needed = std::max(std::abs(std::log(1 / maps.p_max - 1)), std::abs(std::log(1 / maps.p_min - 1)));
    require(maps.q_max > q_needed, "maps.q_max", maps.q_max,
            "must exceed |ln(1/p - 1)| of p_max and p_min, or no cell can ever be confirmed");
  }
  {
    // The int and delta kinds carry H in [-Q_max, Q_max] of the quantiser: a smaller
    // range than the confirmation thresholds would keep every neighbour's map unconfirmed.
    const ShareEncoding k = comm.encoding.kind;
    const bool quantised = k == ShareEncoding::Int8 || k == ShareEncoding::Int16 || k == ShareEncoding::Delta8 ||
                           k == ShareEncoding::Delta16;
    const double q_needed = std::max(std::abs(std::log(1 / maps.p_max - 1)), std::abs(std::log(1 / maps.p_min - 1)));
    if (quantised)
      require(comm.encoding.q_max > q_needed, "comm.encoding.q_max", comm.encoding.q_max,
              "must exceed |ln(1/p - 1)| of maps.p_max and maps.p_min, or no shared map can carry a confirmation");
    // Consensus (13) averages the neighbours' maps H_j; an observations-only share has none.
    if (k == ShareEncoding::Observations && maps.fusion == FusionMode::Consensus)
      throw ConfigError("comm.encoding.kind = 'observations' with maps.fusion = 'consensus': consensus (13) averages "
                        "the neighbours' maps H_j, which this encoding does not send; use maps.fusion evidence (or "
                        "none), or an encoding that carries H");
  }
  require(maps.k_eta > 0 && maps.k_eta <= 100, "maps.k_eta", maps.k_eta, "must be in (0, 100] (15)");
  require(pheromone.g_s > 0 && pheromone.g_s < 1, "pheromone.g_s", pheromone.g_s, "must be in (0, 1) (18)");
  require(pheromone.e_s >= 0 && pheromone.e_s < 1, "pheromone.e_s", pheromone.e_s, "must be in [0, 1) (18)");
  require_range(pheromone.d_s, 0, 1e6, "pheromone.d_s");
  require(pheromone.t0_s > 0 && pheromone.t0_s <= 1e9, "pheromone.t0_s", pheromone.t0_s, "must be in (0, 1e9]");
  const auto& p = planner;
  require(p.horizon >= 1 && p.horizon <= kMaxHorizon, "planner.horizon", p.horizon, "must be in [1, 10] (3^T paths)");
  require_range(p.lambda_a, 0, 1e6, "planner.lambda_a");
  require_range(p.lambda_b, 0, 1e6, "planner.lambda_b");
  require_range(p.lambda_c, 0, 1e6, "planner.lambda_c");
  require_range(p.lambda_d, 0, 1e6, "planner.lambda_d");
  require_range(p.rival_range_m, 0, 1e9, "planner.rival_range_m");
  require(p.rival_heading_deg >= 0 && p.rival_heading_deg <= 90, "planner.rival_heading_deg", p.rival_heading_deg,
          "must be in [0, 90]");
  require_range(p.rival_gain, 0, 1e6, "planner.rival_gain");
  require_range(p.collision_penalty, 0, 1e9, "planner.collision_penalty");
  require(p.safety_depth >= 0 && p.safety_depth <= 6, "planner.safety_depth", p.safety_depth, "must be in [0, 6]");
  require(p.r_c_ratio > 0 && p.r_c_ratio < 1, "planner.r_c_ratio", p.r_c_ratio, "must be in (0, 1) (28)");
  require(mission.stop_uncertainty > 0 && mission.stop_uncertainty < 1, "mission.stop_uncertainty",
          mission.stop_uncertainty, "must be in (0, 1)");

  require_range(runtime.step_timeout_s, 0.05, 3600, "runtime.step_timeout_s",
                "below 50 ms no DDS round trip and plan fits: every agent would be declared LOST");
  require(runtime.lost_after >= 1 && runtime.lost_after <= 1'000'000, "runtime.lost_after", runtime.lost_after,
          "must be in [1, 1000000]");

  const long long cells = static_cast<long long>(g.cells_x) * g.cells_y;
  require(team.size >= 1 && team.size <= kMaxTeamSize, "team.size", team.size, "must be in [1, 128]");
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
  require(recording.every_steps >= 1 && recording.every_steps <= 1'000'000, "recording.every_steps",
          recording.every_steps, "must be in [1, 1000000]");
  for (std::size_t i = 0; i < recording.maps.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (recording.maps[i] == recording.maps[j])
        throw ConfigError("recording.maps[" + std::to_string(i) + "] = '" + to_string(recording.maps[i]) +
                          "': listed twice; give each layer once");
}

MissionConfig load_mission_yaml(const std::string& yaml_text, const std::string& origin) {
  const YAML::Node root = parse_document(yaml_text, origin, "a scenario");
  ShapeCheck(origin).node(root, "", 0);
  MissionConfig cfg;
  if (root.IsNull()) throw ConfigError(origin + ": empty file; expected a mapping of mission keys");
  try {
    Reader::read_struct(root, "", origin, cfg);
  } catch (const YAML::Exception& e) {  // the reader checks kinds first: not expected, but never uncaught
    throw ConfigError(origin + ": " + e.what());
  }
  try {
    cfg.validate();
  } catch (const ConfigError& e) {
    throw ConfigError(origin + ": " + e.what());
  }
  return cfg;
}

MissionConfig load_mission_file(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(path, ec);
  if (!ec && fs::is_directory(st)) throw ConfigError(path + ": is a folder, not a scenario file");
  const std::string limit = std::to_string(kMaxConfigBytes) + " bytes (1 MiB, docs/CONFIG.md)";
  if (!ec && fs::is_regular_file(st)) {
    const auto size = fs::file_size(path, ec);
    if (!ec && size > kMaxConfigBytes)
      throw ConfigError(path + ": the file is " + std::to_string(size) + " bytes, more than the limit of " + limit);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open the file");
  // Never more than the limit (and one byte to tell): a device (/dev/zero), a pipe or a
  // file that grows cannot make the reader hold more.
  std::string text(kMaxConfigBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw ConfigError(path + ": cannot read the file");
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(path + ": more than " + limit + " (" + (fs::is_regular_file(st) ? "a file that grew" : "not a regular file") +
                      "): not a scenario");
  return load_mission_yaml(text, path);
}

namespace {

// Reads one KEY=VALUE into cfg without validating the whole (a set of overrides may
// only be valid together, e.g. team.size with a new team.uavs table).
void read_override(MissionConfig& cfg, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("override '" + shown(assignment) + "': expected KEY=VALUE, e.g. sensor.p_detect=0.7");
  const std::string key = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  const std::string what = "override '" + shown(assignment) + "'";
  // The key's size first: every key of docs/CONFIG.md is short and at most 2 levels deep.
  if (key.size() > kMaxOverrideKeyBytes)
    throw ConfigError(what + ": the key is " + std::to_string(key.size()) + " bytes; keys are at most " +
                      std::to_string(kMaxOverrideKeyBytes) + " (see docs/CONFIG.md)");
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (parts.back().empty()) throw ConfigError(what + ": empty level in the key (KEY is a.b.c)");
    if (static_cast<int>(parts.size()) > kMaxOverrideKeyLevels)
      throw ConfigError(what + ": the key has more than " + std::to_string(kMaxOverrideKeyLevels) +
                        " levels (see docs/CONFIG.md)");
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // Build {a: {b: {c: value}}} and read it over the existing config.
  YAML::Node leaf;
  try {
    leaf = parse_document(value, "value", "a value");
  } catch (const ConfigError& e) {
    throw ConfigError(what + ": " + e.what());
  }
  YAML::Node root = leaf;
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node parent(YAML::NodeType::Map);
    parent[*it] = root;
    root = parent;
  }
  try {
    ShapeCheck("override").node(root, "", 0);
  } catch (const ConfigError& e) {
    throw ConfigError(what + ": " + e.what());
  }
  try {
    Reader::read_struct(root, "", "override", cfg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(what + ": " + e.what());
  }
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
    for (const auto& a : assignments) list += (list.empty() ? "'" : ", '") + shown(a) + "'";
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
