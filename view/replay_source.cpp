#include "replay_source.hpp"

#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace swarm::view {

namespace {

using nlohmann::json;

[[noreturn]] void bad(std::uint32_t step, const std::string& topic, const std::string& what) {
  throw std::invalid_argument("step " + std::to_string(step) + ", " + topic + ": " + what);
}

/// A field of `obj` (an object) of the JSON type `T`; `null` -> NaN for numbers (the
/// recording writes a non-finite metric as null).
template <class T>
T field(const json& obj, const char* key, std::uint32_t step, const std::string& topic) {
  const auto it = obj.find(key);
  if (it == obj.end()) bad(step, topic, std::string("no field \"") + key + "\"");
  if constexpr (std::is_floating_point_v<T>) {
    if (it->is_null()) return std::numeric_limits<T>::quiet_NaN();
    if (!it->is_number()) bad(step, topic, std::string("field \"") + key + "\" is not a number");
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!it->is_boolean()) bad(step, topic, std::string("field \"") + key + "\" is not a boolean");
  } else {
    if (!it->is_number_integer()) bad(step, topic, std::string("field \"") + key + "\" is not an integer");
  }
  return it->get<T>();
}

std::vector<Edge> edges_of(const json& uavs, const char* key, std::uint32_t step) {
  std::vector<Edge> out;
  const auto it = uavs.find(key);
  if (it == uavs.end() || !it->is_array()) bad(step, "/uavs", std::string("no array \"") + key + "\"");
  for (const auto& l : *it) {
    if (!l.is_array() || l.size() != 2 || !l[0].is_number_integer() || !l[1].is_number_integer())
      bad(step, "/uavs", std::string("an entry of \"") + key + "\" is not [a, b]");
    out.push_back({l[0].get<int>(), l[1].get<int>()});
  }
  return out;
}

MetricsRow metrics_of(const json& j, std::uint32_t step) {
  const std::string topic = "/metrics";
  MetricsRow m;
  for_each_field(m, [&](const char* name, auto& v) { v = field<std::decay_t<decltype(v)>>(j, name, step, topic); });
  if (m.step != step) bad(step, topic, "holds step " + std::to_string(m.step));
  return m;
}

json parse(const std::string& text, std::uint32_t step, const std::string& topic) {
  json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) bad(step, topic, "not a JSON object");
  return j;
}

/// `/uav<i>/<layer>` -> (i, layer); false for any other topic.
bool map_topic_of(const std::string& topic, int& id, MapLayer& layer) {
  if (topic.rfind("/uav", 0) != 0) return false;
  const auto slash = topic.find('/', 4);
  if (slash == std::string::npos || slash == 4) return false;
  const std::string num = topic.substr(4, slash - 4);
  if (num.find_first_not_of("0123456789") != std::string::npos) return false;
  for (const MapLayer l : all_map_layers())
    if (topic.compare(slash + 1, std::string::npos, to_string(l)) == 0) {
      id = std::stoi(num);
      layer = l;
      return true;
    }
  return false;
}

std::vector<float>& layer_of(RecordedMaps& m, MapLayer layer) {
  switch (layer) {
    case MapLayer::Probability: return m.probability;
    case MapLayer::Uncertainty: return m.uncertainty;
    case MapLayer::Pheromone: return m.pheromone;
    case MapLayer::Revisit: return m.revisit;
  }
  return m.probability;
}

}  // namespace

ReplayedStep replayed_step(std::uint32_t step, const std::vector<EncodedMessage>& messages, std::size_t cells) {
  const EncodedMessage* uavs_msg = nullptr;
  const EncodedMessage* metrics_msg = nullptr;
  for (const auto& m : messages) {
    if (m.topic == "/uavs") uavs_msg = &m;
    if (m.topic == "/metrics") metrics_msg = &m;
  }
  if (!uavs_msg) bad(step, "/uavs", "no message at this step");
  if (!metrics_msg) bad(step, "/metrics", "no message at this step");
  ReplayedStep out;
  out.step = step;
  out.record.metrics = metrics_of(parse(metrics_msg->data, step, "/metrics"), step);

  const json u = parse(uavs_msg->data, step, "/uavs");
  if (field<std::uint32_t>(u, "step", step, "/uavs") != step) bad(step, "/uavs", "holds another step");
  const auto uav_list = u.find("uavs");
  if (uav_list == u.end() || !uav_list->is_array()) bad(step, "/uavs", "no array \"uavs\"");
  std::map<int, std::size_t> index;  // id -> out.uavs
  for (const auto& e : *uav_list) {
    if (!e.is_object()) bad(step, "/uavs", "a UAV is not an object");
    if (!field<bool>(e, "active", step, "/uavs")) continue;  // not in a live world's ground truth either
    TrajectoryRow row{step, field<int>(e, "id", step, "/uavs"),
                      Pose{{field<int>(e, "m", step, "/uavs"), field<int>(e, "n", step, "/uavs")},
                           static_cast<Heading>(field<int>(e, "heading", step, "/uavs"))},
                      {field<double>(e, "x", step, "/uavs"), field<double>(e, "y", step, "/uavs")},
                      'a', PlanStatus::Ok};
    ReplayedUav r;
    r.id = row.agent;
    r.maps.id = row.agent;
    const auto plan = e.find("planned");
    if (plan == e.end() || !plan->is_array()) bad(step, "/uavs", "UAV " + std::to_string(r.id) + ": no array \"planned\"");
    for (const auto& p : *plan) {
      if (!p.is_array() || p.size() != 3 || !p[0].is_number_integer() || !p[1].is_number_integer() ||
          !p[2].is_number_integer())
        bad(step, "/uavs", "UAV " + std::to_string(r.id) + ": a planned pose is not [m, n, heading]");
      r.planned.push_back(Pose{{p[0].get<int>(), p[1].get<int>()}, static_cast<Heading>(p[2].get<int>())});
    }
    if (!index.emplace(r.id, out.uavs.size()).second) bad(step, "/uavs", "UAV " + std::to_string(r.id) + " twice");
    out.record.trajectory.push_back(row);
    out.uavs.push_back(std::move(r));
  }
  const auto targets = u.find("targets");
  if (targets == u.end() || !targets->is_array()) bad(step, "/uavs", "no array \"targets\"");
  for (const auto& t : *targets) {
    if (!t.is_object()) bad(step, "/uavs", "a target is not an object");
    out.targets.push_back({field<int>(t, "id", step, "/uavs"),
                           {field<int>(t, "m", step, "/uavs"), field<int>(t, "n", step, "/uavs")},
                           field<bool>(t, "detected", step, "/uavs"), field<bool>(t, "confirmed", step, "/uavs")});
  }
  out.record.edges = edges_of(u, "links", step);
  out.record.maintained_edges = edges_of(u, "maintained_links", step);

  for (const auto& m : messages) {
    int id = 0;
    MapLayer layer{};
    if (!map_topic_of(m.topic, id, layer)) continue;
    const auto it = index.find(id);
    if (it == index.end()) bad(step, m.topic, "a grid of a UAV that is not active in /uavs");
    std::vector<float> values;
    try {
      values = decode_grid(m.data);
    } catch (const std::exception& e) {
      bad(step, m.topic, e.what());
    }
    if (values.size() != cells)
      bad(step, m.topic, std::to_string(values.size()) + " cells, the grid has " + std::to_string(cells));
    layer_of(out.uavs[it->second].maps, layer) = std::move(values);
  }
  return out;
}

double replay_due_s(std::uint32_t step, std::uint32_t first, double dt_s, double speed) {
  if (!(speed > 0) || step <= first) return 0;
  return (step - first) * dt_s / speed;
}

}  // namespace swarm::view
