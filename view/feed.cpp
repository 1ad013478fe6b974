#include "feed.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace swarm::view {

std::optional<MapLayer> layer_named(const std::string& name) {
  for (const MapLayer l : all_map_layers())
    if (name == to_string(l)) return l;
  return std::nullopt;
}

ViewFeed::ViewFeed(ViewInfo info, std::size_t map_steps_kept) : info_(std::move(info)), map_steps_kept_(map_steps_kept) {}

void ViewFeed::reset(ViewInfo info) {
  std::lock_guard<std::mutex> lock(m_);
  info_ = std::move(info);
  held_.clear();
  with_maps_ = 0;
  done_ = false;
  playback_ = {};
}

void ViewFeed::set_grid_source(GridSource source) {
  std::lock_guard<std::mutex> lock(m_);
  grid_source_ = std::move(source);
}

void ViewFeed::push(std::uint32_t step, std::vector<EncodedMessage> messages) {
  Held h;
  h.step = step;
  for (auto& msg : messages) {
    if (msg.topic == "/uavs") {
      h.uavs = std::move(msg.data);
    } else if (msg.topic == "/metrics") {
      h.metrics = std::move(msg.data);
    } else if (msg.topic.rfind("/uav", 0) == 0 && msg.topic.find('/', 1) != std::string::npos) {
      h.grids.emplace(std::move(msg.topic), std::move(msg.data));
    }  // /scene and /links: the page draws from /uavs, so they are not kept
  }
  if (h.uavs.empty()) throw std::invalid_argument("view: step " + std::to_string(step) + " has no /uavs message");
  // The cells of the trail, parsed once here rather than per request.
  const auto u = nlohmann::json::parse(h.uavs);
  for (const auto& a : u.at("uavs"))
    if (a.value("active", true)) h.cells.push_back({a.at("id").get<int>(), {a.at("m").get<int>(), a.at("n").get<int>()}});
  std::lock_guard<std::mutex> lock(m_);
  if (!held_.empty() && held_.back().step >= step) {
    // A repeated step (TRANSIENT_LOCAL history replayed on a rematch): replace it in place.
    const std::size_t i = index_at_or_below(step);
    if (held_[i].step == step) {
      const bool keeps_maps = i + with_maps_ >= held_.size();
      held_[i] = std::move(h);
      if (!keeps_maps) held_[i].grids.clear();
    }
    return;
  }
  held_.push_back(std::move(h));
  ++with_maps_;
  if (map_steps_kept_ > 0)
    while (with_maps_ > map_steps_kept_) {
      held_[held_.size() - with_maps_].grids.clear();
      --with_maps_;
    }
  if (playback_.cursor < 0) playback_.cursor = held_.front().step;
}

void ViewFeed::finish() {
  std::lock_guard<std::mutex> lock(m_);
  done_ = true;
}

std::size_t ViewFeed::index_at_or_below(std::int64_t step) const {
  auto it = std::upper_bound(held_.begin(), held_.end(), step,
                             [](std::int64_t k, const Held& h) { return k < static_cast<std::int64_t>(h.step); });
  return it == held_.begin() ? 0 : static_cast<std::size_t>(it - held_.begin()) - 1;
}

std::string ViewFeed::info_json() const {
  std::lock_guard<std::mutex> lock(m_);
  nlohmann::json j;
  j["mode"] = info_.mode;
  j["source"] = info_.source;
  j["cells_x"] = info_.cells_x;
  j["cells_y"] = info_.cells_y;
  j["cell_size_m"] = info_.cell_size_m;
  j["dt_s"] = info_.dt_s;
  j["fov_radius_m"] = info_.fov_radius_m;
  j["team_size"] = info_.team_size;
  j["layers"] = nlohmann::json::array();
  for (const MapLayer l : all_map_layers()) j["layers"].push_back(to_string(l));
  j["first"] = held_.empty() ? -1 : static_cast<std::int64_t>(held_.front().step);
  j["last"] = held_.empty() ? -1 : static_cast<std::int64_t>(held_.back().step);
  j["steps"] = held_.size();
  if (held_.empty() || (with_maps_ == 0 && !grid_source_)) j["maps_from"] = -1;
  else if (grid_source_) j["maps_from"] = static_cast<std::int64_t>(held_.front().step);
  else j["maps_from"] = static_cast<std::int64_t>(held_[held_.size() - with_maps_].step);
  j["done"] = done_;
  j["playing"] = playback_.playing;
  j["speed"] = playback_.speed;
  j["cursor"] = playback_.cursor;
  return j.dump();
}

std::optional<std::string> ViewFeed::step_json(std::int64_t step, int uav, MapLayer layer, int trail) const {
  std::lock_guard<std::mutex> lock(m_);
  if (held_.empty()) return std::nullopt;
  if (step < 0) step = info_.mode == "replay" ? playback_.cursor : static_cast<std::int64_t>(held_.back().step);
  const std::size_t i = index_at_or_below(step);
  const Held& h = held_[i];
  // The JSON messages are spliced in as they are; the grid (the file's protobuf bytes) is
  // turned into its JSON form for the page (grid_view_json), only the one asked for.
  std::string out = "{\"step\":" + std::to_string(h.step) + ",\"uavs\":" + h.uavs +
                    ",\"metrics\":" + (h.metrics.empty() ? "null" : h.metrics) + ",\"grid\":";
  const auto g = h.grids.find(map_topic(uav, layer));
  if (g != h.grids.end()) {
    out += grid_view_json(g->second);
  } else if (auto read = grid_source_ ? grid_source_(h.step, map_topic(uav, layer)) : std::nullopt) {
    out += grid_view_json(*read);
  } else {
    out += "null";
  }
  nlohmann::json tr = nlohmann::json::object();
  const std::size_t from = i + 1 >= static_cast<std::size_t>(trail) ? i + 1 - trail : 0;
  for (std::size_t k = from; k <= i; ++k)
    for (const auto& [id, c] : held_[k].cells) tr[std::to_string(id)].push_back({c.first, c.second});
  out += ",\"trail\":" + tr.dump() + "}";
  return out;
}

std::string ViewFeed::metrics_json(std::int64_t from) const {
  std::lock_guard<std::mutex> lock(m_);
  std::string out = "{\"rows\":[";
  bool first = true;
  for (std::size_t i = held_.empty() ? 0 : index_at_or_below(from); i < held_.size(); ++i) {
    if (static_cast<std::int64_t>(held_[i].step) < from || held_[i].metrics.empty()) continue;
    if (!first) out += ',';
    out += held_[i].metrics;
    first = false;
  }
  return out + "]}";
}

void ViewFeed::play(bool on) {
  std::lock_guard<std::mutex> lock(m_);
  playback_.playing = on;
}

void ViewFeed::set_speed(double speed) {
  if (!(speed > 0) || !std::isfinite(speed)) throw std::invalid_argument("speed must be a number > 0");
  std::lock_guard<std::mutex> lock(m_);
  playback_.speed = speed;
}

void ViewFeed::seek(std::int64_t step) {
  std::lock_guard<std::mutex> lock(m_);
  if (held_.empty()) return;
  playback_.cursor = held_[index_at_or_below(std::max<std::int64_t>(step, held_.front().step))].step;
}

void ViewFeed::step_by(int by) {
  std::lock_guard<std::mutex> lock(m_);
  if (held_.empty()) return;
  const auto i = static_cast<std::int64_t>(index_at_or_below(playback_.cursor)) + by;
  playback_.cursor = held_[static_cast<std::size_t>(std::clamp<std::int64_t>(i, 0, held_.size() - 1))].step;
}

bool ViewFeed::advance_to_time(double t_s) {
  std::lock_guard<std::mutex> lock(m_);
  if (held_.empty() || info_.dt_s <= 0) return false;
  const auto k = static_cast<std::int64_t>(std::floor(t_s / info_.dt_s + 1e-9));
  const std::size_t i = index_at_or_below(k);
  playback_.cursor = held_[i].step;
  return i + 1 < held_.size();
}

Playback ViewFeed::playback() const {
  std::lock_guard<std::mutex> lock(m_);
  return playback_;
}

std::int64_t ViewFeed::first_step() const {
  std::lock_guard<std::mutex> lock(m_);
  return held_.empty() ? -1 : static_cast<std::int64_t>(held_.front().step);
}

std::int64_t ViewFeed::last_step() const {
  std::lock_guard<std::mutex> lock(m_);
  return held_.empty() ? -1 : static_cast<std::int64_t>(held_.back().step);
}

std::vector<EncodedMessage> ViewFeed::messages_at_cursor() const {
  std::lock_guard<std::mutex> lock(m_);
  std::vector<EncodedMessage> out;
  if (held_.empty() || playback_.cursor < 0) return out;
  const Held& h = held_[index_at_or_below(playback_.cursor)];
  out.push_back({"/uavs", "swarmsearch.Uavs", h.uavs});
  if (!h.metrics.empty()) out.push_back({"/metrics", "swarmsearch.Metrics", h.metrics});
  for (const auto& [topic, bytes] : h.grids) out.push_back({topic, "foxglove.Grid", bytes});
  return out;
}

}  // namespace swarm::view
