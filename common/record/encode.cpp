#include "encode.hpp"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>
#include <nlohmann/json.hpp>

#include "foxglove/Grid.pb.h"

#include <array>
#include <bit>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <cstring>
#include <stdexcept>

namespace swarm {

namespace {

using json = nlohmann::ordered_json;

// The JSON schemas. foxglove.SceneUpdate follows Foxglove's published schema (field
// names, types and nesting of @foxglove/schemas' jsonschema), trimmed of descriptions;
// Foxglove and Lichtblick pick the panel by the schema name, not by this text.
const char* kTime =
    R"({"type":"object","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,"maximum":999999999}}})";
const char* kVec3 =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"}}})";
const char* kQuat =
    R"({"type":"object","properties":{"x":{"type":"number"},"y":{"type":"number"},"z":{"type":"number"},"w":{"type":"number"}}})";
const char* kColor =
    R"({"type":"object","properties":{"r":{"type":"number"},"g":{"type":"number"},"b":{"type":"number"},"a":{"type":"number"}}})";

std::string pose_schema() {
  return std::string(R"({"type":"object","properties":{"position":)") + kVec3 + R"(,"orientation":)" + kQuat + "}}";
}

std::string scene_update_schema() {
  const std::string pose = pose_schema();
  const std::string color = kColor;
  const std::string vec3 = kVec3;
  const std::string arr = R"({"type":"array","items":)";
  const std::string arrow = R"({"type":"object","properties":{"pose":)" + pose +
                            R"(,"shaft_length":{"type":"number"},"shaft_diameter":{"type":"number"},"head_length":{"type":"number"},"head_diameter":{"type":"number"},"color":)" +
                            color + "}}";
  const std::string shape = R"({"type":"object","properties":{"pose":)" + pose + R"(,"size":)" + vec3 +
                            R"(,"color":)" + color + "}}";
  const std::string cylinder = R"({"type":"object","properties":{"pose":)" + pose + R"(,"size":)" + vec3 +
                               R"(,"bottom_scale":{"type":"number"},"top_scale":{"type":"number"},"color":)" + color +
                               "}}";
  const std::string line = R"({"type":"object","properties":{"type":{"type":"integer"},"pose":)" + pose +
                           R"(,"thickness":{"type":"number"},"scale_invariant":{"type":"boolean"},"points":)" + arr +
                           vec3 + R"(},"color":)" + color + R"(,"colors":)" + arr + color +
                           R"(},"indices":{"type":"array","items":{"type":"integer"}}}})";
  const std::string text = R"({"type":"object","properties":{"pose":)" + pose +
                           R"(,"billboard":{"type":"boolean"},"font_size":{"type":"number"},"scale_invariant":{"type":"boolean"},"color":)" +
                           color + R"(,"text":{"type":"string"}}})";
  const std::string entity =
      std::string(R"({"type":"object","properties":{"timestamp":)") + kTime +
      R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" + kTime +
      R"(,"frame_locked":{"type":"boolean"},"metadata":{"type":"array","items":{"type":"object","properties":{"key":{"type":"string"},"value":{"type":"string"}}}},)"
      R"("arrows":)" + arr + arrow + R"(},"cubes":)" + arr + shape + R"(},"spheres":)" + arr + shape +
      R"(},"cylinders":)" + arr + cylinder + R"(},"lines":)" + arr + line +
      R"(},"triangles":{"type":"array"},"texts":)" + arr + text + R"(},"models":{"type":"array"}}})";
  return R"({"title":"foxglove.SceneUpdate","type":"object","properties":{"deletions":{"type":"array","items":{"type":"object","properties":{"timestamp":)" +
         std::string(kTime) + R"(,"type":{"type":"integer"},"id":{"type":"string"}}}},"entities":)" + arr + entity +
         "}}}";
}

const char* kMetricsSchema =
    R"({"title":"swarmsearch.Metrics","description":"One metrics.csv row (docs/CONFIG.md): the same column names, numbers as in the CSV, null for a non-finite value","type":"object","properties":{"step":{"type":"integer"}},"additionalProperties":{"type":["number","null"]}})";
const char* kLinkStatsSchema =
    R"({"title":"swarmsearch.LinkStats","description":"The step's per-directed-link statistics (LinkStat, world/world.hpp) by field name","type":"object","properties":{"step":{"type":"integer"},"links":{"type":"array","items":{"type":"object","properties":{"src":{"type":"integer"},"dst":{"type":"integer"}},"additionalProperties":{"type":["number","string","boolean","null"]}}}}})";
const char* kUavsSchema =
    R"({"title":"swarmsearch.Uavs","type":"object","properties":{"step":{"type":"integer"},"t":{"type":"number"},)"
    R"("uavs":{"type":"array","items":{"type":"object","properties":{"id":{"type":"integer"},"m":{"type":"integer"},"n":{"type":"integer"},"heading":{"type":"integer","description":"0..7, 0 = east, counter-clockwise in 45 degree steps"},"x":{"type":"number"},"y":{"type":"number"},"active":{"type":"boolean"},"fov_radius_m":{"type":"number"},)"
    R"("planned":{"type":"array","items":{"type":"array","items":{"type":"integer"},"minItems":3,"maxItems":3,"description":"[m, n, heading]"}}}}},)"
    R"("targets":{"type":"array","items":{"type":"object","properties":{"id":{"type":"integer"},"m":{"type":"integer"},"n":{"type":"integer"},"detected":{"type":"boolean"},"confirmed":{"type":"boolean"}}}},)"
    R"("links":{"type":"array","items":{"type":"array","items":{"type":"integer"}}},"maintained_links":{"type":"array","items":{"type":"array","items":{"type":"integer"}}}}})";

json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }

constexpr double kPi = 3.14159265358979323846;

/// The centre of cell (m, n) in the map frame: the region is centred on the origin.
std::pair<double, double> cell_centre(const RecordLayout& l, int m, int n) {
  return {(m - 0.5) * l.cell_size_m - l.cells_x * l.cell_size_m / 2,
          (n - 0.5) * l.cell_size_m - l.cells_y * l.cell_size_m / 2};
}

/// The scene and /uavs JSON written by hand, once per step, in the text nlohmann's dump()
/// gives (its number formatting, nlohmann::detail::to_chars, "null" for a non-finite
/// value; keys in insertion order, no spaces): building them as json trees was a fifth
/// of a recording's CPU (allocations). RecordEncode tests compare with nlohmann.
class JsonText {
 public:
  std::string s;
  JsonText& raw(std::string_view t) {
    s.append(t.data(), t.size());
    return *this;
  }
  JsonText& key(std::string_view k) {  // "k": (keys here never need escaping)
    s += '"';
    raw(k);
    return raw("\":");
  }
  JsonText& num(double v) {
    if (!std::isfinite(v)) return raw("null");
    char buf[64];
    char* end = nlohmann::detail::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, static_cast<std::size_t>(end - buf));
    return *this;
  }
  JsonText& integer(long long v) { return raw(std::to_string(v)); }
  JsonText& boolean(bool v) { return raw(v ? "true" : "false"); }
  JsonText& str(std::string_view v) {  // plain ASCII names and labels
    s += '"';
    raw(v);
    s += '"';
    return *this;
  }
  JsonText& vec3(double x, double y, double z) {
    raw("{\"x\":").num(x).raw(",\"y\":").num(y).raw(",\"z\":").num(z);
    return raw("}");
  }
  JsonText& color(double r, double g, double b, double a) {
    raw("{\"r\":").num(r).raw(",\"g\":").num(g).raw(",\"b\":").num(b).raw(",\"a\":").num(a);
    return raw("}");
  }
  /// A pose at (x, y, z) turned by `yaw` radians about z.
  JsonText& pose(double x, double y, double z, double yaw = 0) {
    raw("{\"position\":").vec3(x, y, z).raw(",\"orientation\":{\"x\":").num(0.0).raw(",\"y\":").num(0.0);
    raw(",\"z\":").num(std::sin(yaw / 2)).raw(",\"w\":").num(std::cos(yaw / 2));
    return raw("}}");
  }
  JsonText& timestamp(std::uint64_t ns) {
    raw("{\"sec\":").raw(std::to_string(ns / 1000000000ull)).raw(",\"nsec\":").raw(std::to_string(ns % 1000000000ull));
    return raw("}");
  }
};

/// foxglove.SceneEntity up to its "arrows" value: `{"timestamp":...,"arrows":`.
void entity_head(JsonText& j, const std::string& id, std::uint64_t ns) {
  j.raw("{").key("timestamp").timestamp(ns).raw(",").key("frame_id").str("map").raw(",").key("id").str(id);
  j.raw(",").key("lifetime").timestamp(0).raw(",").key("frame_locked").boolean(false).raw(",").key("metadata").raw("[]");
}

/// A foxglove.LinePrimitive; `points` appends the points' JSON array.
template <class Points>
void line(JsonText& j, int type, Points&& points, double r, double g, double b, double a, double thickness) {
  j.raw("{").key("type").integer(type).raw(",").key("pose").pose(0, 0, 0).raw(",").key("thickness").num(thickness);
  j.raw(",").key("scale_invariant").boolean(false).raw(",").key("points").raw("[");
  points();
  j.raw("],").key("color").color(r, g, b, a).raw(",").key("colors").raw("[],").key("indices").raw("[]}");
}

std::string scene_json(const RecordFrame& f, const RecordLayout& l, std::uint64_t ns) {
  JsonText j;
  j.s.reserve(4096);
  const double s = l.cell_size_m;
  std::map<int, std::pair<double, double>> where;  // uav id -> position, for links
  j.raw("{\"deletions\":[],\"entities\":[");
  bool first_entity = true;
  for (const auto& u : f.uavs) {
    where[u.id] = {u.position.x, u.position.y};
    if (!first_entity) j.raw(",");
    first_entity = false;
    entity_head(j, "uav" + std::to_string(u.id), ns);
    const double yaw = u.pose.heading * kPi / 4;
    const double a = u.active ? 1.0 : 0.3;
    j.raw(",\"arrows\":[{").key("pose").pose(u.position.x, u.position.y, 2, yaw);
    j.raw(",").key("shaft_length").num(0.8 * s).raw(",").key("shaft_diameter").num(0.25 * s);
    j.raw(",").key("head_length").num(0.6 * s).raw(",").key("head_diameter").num(0.6 * s);
    j.raw(",").key("color").color(0.1, 0.3, 0.9, a).raw("}],\"cubes\":[],\"spheres\":[],\"cylinders\":[");
    if (u.fov_radius_m > 0) {
      j.raw("{").key("pose").pose(u.position.x, u.position.y, 0.5).raw(",").key("size").vec3(2 * u.fov_radius_m, 2 * u.fov_radius_m, 0.2);
      j.raw(",").key("bottom_scale").num(1.0).raw(",").key("top_scale").num(1.0).raw(",").key("color").color(0.2, 0.6, 1.0, 0.2 * a).raw("}");
    }
    j.raw("],\"lines\":[");
    if (!u.planned.empty())
      line(j, 0, [&] {
        j.vec3(u.position.x, u.position.y, 1.5);
        for (const auto& p : u.planned) {
          const auto [x, y] = cell_centre(l, p.cell.m, p.cell.n);
          j.raw(",").vec3(x, y, 1.5);
        }
      }, 0.1, 0.3, 0.9, 0.8 * a, 0.15 * s);
    j.raw("],\"triangles\":[],\"texts\":[{").key("pose").pose(u.position.x, u.position.y, 3);
    j.raw(",").key("billboard").boolean(true).raw(",").key("font_size").num(14.0).raw(",").key("scale_invariant").boolean(true);
    j.raw(",").key("color").color(1, 1, 1, 1).raw(",").key("text").str("UAV " + std::to_string(u.id)).raw("}],\"models\":[]}");
  }
  auto link_points = [&](const std::vector<std::pair<int, int>>& links) {
    return [&j, &where, &links] {
      bool first = true;
      for (const auto& [a, b] : links) {
        const auto ia = where.find(a), ib = where.find(b);
        if (ia == where.end() || ib == where.end()) continue;
        if (!first) j.raw(",");
        first = false;
        j.vec3(ia->second.first, ia->second.second, 1).raw(",").vec3(ib->second.first, ib->second.second, 1);
      }
    };
  };
  if (!first_entity) j.raw(",");
  entity_head(j, "links", ns);
  j.raw(",\"arrows\":[],\"cubes\":[],\"spheres\":[],\"cylinders\":[],\"lines\":[");
  line(j, 1, link_points(f.links), 0.6, 0.6, 0.6, 0.6, 0.1 * s);
  j.raw(",");
  line(j, 1, link_points(f.maintained_links), 0.1, 0.8, 0.2, 1.0, 0.2 * s);
  j.raw("],\"triangles\":[],\"texts\":[],\"models\":[]},");
  entity_head(j, "targets", ns);
  j.raw(",\"arrows\":[],\"cubes\":[");
  for (std::size_t i = 0; i < f.targets.size(); ++i) {
    const auto& t = f.targets[i];
    const auto [x, y] = cell_centre(l, t.cell.m, t.cell.n);
    if (i) j.raw(",");
    j.raw("{").key("pose").pose(x, y, 0.5).raw(",").key("size").vec3(0.8 * s, 0.8 * s, 1).raw(",").key("color");
    if (t.confirmed)
      j.color(0.1, 0.8, 0.2, 1);
    else if (t.detected)
      j.color(1.0, 0.6, 0.0, 1);
    else
      j.color(0.9, 0.1, 0.1, 1);
    j.raw("}");
  }
  j.raw("],\"spheres\":[],\"cylinders\":[],\"lines\":[],\"triangles\":[],\"texts\":[],\"models\":[]}]}");
  return std::move(j.s);
}

std::string uavs_json(const RecordFrame& f) {
  JsonText j;
  j.s.reserve(1024);
  j.raw("{").key("step").integer(f.step).raw(",").key("t").num(f.t).raw(",\"uavs\":[");
  for (std::size_t i = 0; i < f.uavs.size(); ++i) {
    const auto& u = f.uavs[i];
    if (i) j.raw(",");
    j.raw("{").key("id").integer(u.id).raw(",").key("m").integer(u.pose.cell.m).raw(",").key("n").integer(u.pose.cell.n);
    j.raw(",").key("heading").integer(u.pose.heading).raw(",").key("x").num(u.position.x).raw(",").key("y").num(u.position.y);
    j.raw(",").key("active").boolean(u.active).raw(",").key("fov_radius_m").num(u.fov_radius_m).raw(",\"planned\":[");
    for (std::size_t k = 0; k < u.planned.size(); ++k) {
      const auto& p = u.planned[k];
      if (k) j.raw(",");
      j.raw("[").integer(p.cell.m).raw(",").integer(p.cell.n).raw(",").integer(p.heading).raw("]");
    }
    j.raw("]}");
  }
  j.raw("],\"targets\":[");
  for (std::size_t i = 0; i < f.targets.size(); ++i) {
    const auto& t = f.targets[i];
    if (i) j.raw(",");
    j.raw("{").key("id").integer(t.id).raw(",").key("m").integer(t.cell.m).raw(",").key("n").integer(t.cell.n);
    j.raw(",").key("detected").boolean(t.detected).raw(",").key("confirmed").boolean(t.confirmed).raw("}");
  }
  auto pairs = [&](const std::vector<std::pair<int, int>>& links) {
    for (std::size_t i = 0; i < links.size(); ++i) {
      if (i) j.raw(",");
      j.raw("[").integer(links[i].first).raw(",").integer(links[i].second).raw("]");
    }
  };
  j.raw("],\"links\":[");
  pairs(f.links);
  j.raw("],\"maintained_links\":[");
  pairs(f.maintained_links);
  j.raw("]}");
  return std::move(j.s);
}

const std::vector<float>& layer_values(const RecordedMaps& m, MapLayer layer) {
  switch (layer) {
    case MapLayer::Probability: return m.probability;
    case MapLayer::Uncertainty: return m.uncertainty;
    case MapLayer::Pheromone: return m.pheromone;
    case MapLayer::Revisit: return m.revisit;
  }
  throw std::logic_error("layer_values: unknown layer");
}

const char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

}  // namespace

const std::vector<MapLayer>& all_map_layers() {
  static const std::vector<MapLayer> all = {MapLayer::Probability, MapLayer::Uncertainty, MapLayer::Pheromone,
                                            MapLayer::Revisit};
  return all;
}

const std::vector<RecordSchema>& record_schemas() {
  static const std::vector<RecordSchema> schemas = {
      {"foxglove.Grid", "protobuf", grid_descriptor_set()},
      {"foxglove.SceneUpdate", "jsonschema", scene_update_schema()},
      {"swarmsearch.Metrics", "jsonschema", kMetricsSchema},
      {"swarmsearch.LinkStats", "jsonschema", kLinkStatsSchema},
      {"swarmsearch.Uavs", "jsonschema", kUavsSchema},
  };
  return schemas;
}

std::string map_topic(int id, MapLayer layer) { return "/uav" + std::to_string(id) + "/" + to_string(layer); }

std::vector<RecordChannel> record_channels(const RecordLayout& layout) {
  std::vector<RecordChannel> out = {{"/scene", "foxglove.SceneUpdate", "json"},
                                    {"/uavs", "swarmsearch.Uavs", "json"},
                                    {"/metrics", "swarmsearch.Metrics", "json"},
                                    {"/links", "swarmsearch.LinkStats", "json"}};
  for (int id = 1; id <= layout.team_size; ++id)
    for (auto layer : layout.maps) out.push_back({map_topic(id, layer), "foxglove.Grid", "protobuf"});
  return out;
}

std::uint64_t log_time_ns(std::uint32_t step, double dt_s) {
  return static_cast<std::uint64_t>(std::llround(static_cast<double>(step) * dt_s * 1e9));
}

namespace {

/// Appends the base64 text of `size` bytes to `out` (written in place: the grids are
/// most of a recording's bytes).
void append_base64(std::string& out, const void* data, std::size_t size) {
  // Two output characters per lookup (a 4096-entry table of 12-bit groups): the grids'
  // base64 is a tenth of a recording's CPU.
  static const std::array<std::array<char, 2>, 4096> pairs = [] {
    std::array<std::array<char, 2>, 4096> t{};
    for (int v = 0; v < 4096; ++v) t[v] = {kAlphabet[v >> 6], kAlphabet[v & 63]};
    return t;
  }();
  const auto* p = static_cast<const unsigned char*>(data);
  const std::size_t at = out.size();
  out.resize(at + (size + 2) / 3 * 4);
  char* o = out.data() + at;
  std::size_t i = 0;
  for (; i + 2 < size; i += 3, o += 4) {
    const std::uint32_t v = (p[i] << 16) | (p[i + 1] << 8) | p[i + 2];
    std::memcpy(o, pairs[v >> 12].data(), 2);
    std::memcpy(o + 2, pairs[v & 4095].data(), 2);
  }
  if (i < size) {
    std::uint32_t v = p[i] << 16;
    if (i + 1 < size) v |= p[i + 1] << 8;
    *o++ = kAlphabet[v >> 18];
    *o++ = kAlphabet[(v >> 12) & 63];
    *o++ = i + 1 < size ? kAlphabet[(v >> 6) & 63] : '=';
    *o++ = '=';
  }
}

}  // namespace

std::string base64_encode(const void* data, std::size_t size) {
  std::string out;
  append_base64(out, data, size);
  return out;
}

std::string base64_decode(const std::string& text) {
  if (text.size() % 4 != 0) throw std::invalid_argument("base64: length " + std::to_string(text.size()) + " is not a multiple of 4");
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    throw std::invalid_argument(std::string("base64: bad character '") + c + "'");
  };
  std::string out;
  out.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    const int pad = (text[i + 3] == '=') + (text[i + 2] == '=');
    if (pad && i + 4 != text.size()) throw std::invalid_argument("base64: padding before the end");
    const std::uint32_t v = (value(text[i]) << 18) | (value(text[i + 1]) << 12) |
                            ((pad >= 2 ? 0 : value(text[i + 2])) << 6) | (pad >= 1 ? 0 : value(text[i + 3]));
    out += static_cast<char>(v >> 16);
    if (pad < 2) out += static_cast<char>((v >> 8) & 0xFF);
    if (pad < 1) out += static_cast<char>(v & 0xFF);
  }
  return out;
}

const std::string& grid_descriptor_set() {
  static const std::string bytes = [] {
    google::protobuf::FileDescriptorSet set;
    std::set<std::string> added;
    std::function<void(const google::protobuf::FileDescriptor*)> add = [&](const google::protobuf::FileDescriptor* f) {
      if (!added.insert(f->name()).second) return;
      for (int i = 0; i < f->dependency_count(); ++i) add(f->dependency(i));
      f->CopyTo(set.add_file());
    };
    add(foxglove::Grid::descriptor()->file());
    std::string out;
    if (!set.SerializeToString(&out)) throw std::logic_error("grid_descriptor_set: cannot serialize");
    return out;
  }();
  return bytes;
}

namespace {

/// A foxglove.Grid with everything but the timestamp and the data: the same for every
/// grid of a run.
foxglove::Grid grid_prototype(const RecordLayout& l) {
  foxglove::Grid g;
  g.set_frame_id("map");
  auto* pose = g.mutable_pose();
  pose->mutable_position()->set_x(-l.cells_x * l.cell_size_m / 2);
  pose->mutable_position()->set_y(-l.cells_y * l.cell_size_m / 2);
  pose->mutable_position()->set_z(0);
  pose->mutable_orientation()->set_w(1);
  g.set_column_count(static_cast<std::uint32_t>(l.cells_x));
  g.mutable_cell_size()->set_x(l.cell_size_m);
  g.mutable_cell_size()->set_y(l.cell_size_m);
  g.set_row_stride(static_cast<std::uint32_t>(4 * l.cells_x));
  g.set_cell_stride(4);
  auto* f = g.add_fields();
  f->set_name("value");
  f->set_offset(0);
  f->set_type(foxglove::PackedElementField::FLOAT32);
  return g;
}

/// `g` (a grid_prototype) with this map's timestamp and data, serialized. The bytes of a
/// message depend only on its fields (protobuf writes fields in number order; Grid has
/// no map fields), so the embedded and the distributed run write the same file.
std::string grid_bytes(foxglove::Grid& g, const std::vector<float>& values, std::uint32_t step, const RecordLayout& l) {
  if (values.size() != static_cast<std::size_t>(l.cells_x) * l.cells_y)
    throw std::invalid_argument("encode_grid: " + std::to_string(values.size()) + " values for a " +
                                std::to_string(l.cells_x) + " x " + std::to_string(l.cells_y) + " grid");
  // Little-endian float32 (the only byte order the project builds for is little-endian,
  // static_assert below), so the bytes are the vector's.
  static_assert(std::endian::native == std::endian::little, "foxglove.Grid data is little-endian");
  const std::uint64_t ns = log_time_ns(step, l.dt_s);
  g.mutable_timestamp()->set_seconds(static_cast<std::int64_t>(ns / 1000000000ull));
  g.mutable_timestamp()->set_nanos(static_cast<std::int32_t>(ns % 1000000000ull));
  g.set_data(values.data(), values.size() * sizeof(float));
  std::string out;
  if (!g.SerializeToString(&out)) throw std::logic_error("encode_grid: cannot serialize");
  return out;
}

foxglove::Grid parse_grid(const std::string& message) {
  foxglove::Grid g;
  if (!g.ParseFromString(message))
    throw std::invalid_argument("decode_grid: " + std::to_string(message.size()) + " bytes are not a foxglove.Grid");
  if (g.cell_stride() != 4 || g.fields_size() != 1 || g.fields(0).offset() != 0 ||
      g.fields(0).type() != foxglove::PackedElementField::FLOAT32 || g.column_count() == 0 ||
      g.row_stride() != 4 * g.column_count())
    throw std::invalid_argument("decode_grid: not a one-field FLOAT32 grid (cell_stride " + std::to_string(g.cell_stride()) +
                                ", row_stride " + std::to_string(g.row_stride()) + ", column_count " +
                                std::to_string(g.column_count()) + ", fields " + std::to_string(g.fields_size()) + ")");
  if (g.data().size() % g.row_stride() != 0)
    throw std::invalid_argument("decode_grid: data of " + std::to_string(g.data().size()) + " bytes is not whole rows of " +
                                std::to_string(g.column_count()) + " float32");
  return g;
}

}  // namespace

std::string encode_grid(const std::vector<float>& values, std::uint32_t step, const RecordLayout& l) {
  auto g = grid_prototype(l);
  return grid_bytes(g, values, step, l);
}

std::vector<float> decode_grid(const std::string& message) {
  const auto g = parse_grid(message);
  std::vector<float> out(g.data().size() / 4);
  std::memcpy(out.data(), g.data().data(), g.data().size());
  return out;
}

std::string grid_view_json(const std::string& message) {
  const auto g = parse_grid(message);
  const auto& p = g.pose();
  json j;
  j["timestamp"] = {{"sec", g.timestamp().seconds()}, {"nsec", g.timestamp().nanos()}};
  j["frame_id"] = g.frame_id();
  j["pose"] = {{"position", vec3(p.position().x(), p.position().y(), p.position().z())},
               {"orientation",
                {{"x", p.orientation().x()}, {"y", p.orientation().y()}, {"z", p.orientation().z()}, {"w", p.orientation().w()}}}};
  j["column_count"] = g.column_count();
  j["cell_size"] = {{"x", g.cell_size().x()}, {"y", g.cell_size().y()}};
  j["row_stride"] = g.row_stride();
  j["cell_stride"] = g.cell_stride();
  j["fields"] = json::array({{{"name", g.fields(0).name()}, {"offset", g.fields(0).offset()}, {"type", static_cast<int>(g.fields(0).type())}}});
  j["data"] = "";
  std::string text = j.dump();
  text.resize(text.size() - 2);  // the closing "" of data and the }: the base64 goes in place
  append_base64(text, g.data().data(), g.data().size());
  text += "\"}";
  return text;
}

std::vector<EncodedMessage> encode_frame(const RecordFrame& f, const RecordLayout& l) {
  const std::uint64_t ns = log_time_ns(f.step, l.dt_s);
  std::vector<EncodedMessage> out;
  out.push_back({"/scene", "foxglove.SceneUpdate", scene_json(f, l, ns)});
  out.push_back({"/uavs", "swarmsearch.Uavs", uavs_json(f)});
  if (!f.metrics_json.empty()) out.push_back({"/metrics", "swarmsearch.Metrics", f.metrics_json});
  out.push_back({"/links", "swarmsearch.LinkStats",
                 "{\"step\":" + std::to_string(f.step) + ",\"links\":" +
                     (f.link_stats_json.empty() ? std::string("[]") : f.link_stats_json) + "}"});
  std::vector<const RecordedMaps*> by_id(l.team_size + 1, nullptr);
  for (const auto& m : f.maps)
    if (m.id >= 1 && m.id <= l.team_size) by_id[m.id] = &m;
  auto grid = grid_prototype(l);
  for (int id = 1; id <= l.team_size; ++id) {
    if (!by_id[id]) continue;
    for (auto layer : l.maps) {
      const auto& v = layer_values(*by_id[id], layer);
      if (v.empty()) continue;
      out.push_back({map_topic(id, layer), "foxglove.Grid", grid_bytes(grid, v, f.step, l)});
    }
  }
  return out;
}

}  // namespace swarm
