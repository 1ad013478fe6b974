#include "recorder.hpp"

#include <type_traits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace swarm {

namespace {

std::ofstream open_or_throw(const std::filesystem::path& p) {
  std::ofstream out(p, std::ios::out | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + p.string());
  return out;
}

// nlohmann-json prints a double in a form that reads back exactly but is not always the
// shortest (Grisu2: 0.0007450778059999999 for 0.000745077806). summary.json keeps the
// text it has always had, format_number (%.9g), so the embedded engine and the
// distributed system stay byte-identical and readers see the same figures: each number
// goes into the document as a placeholder string, replaced by its text after dump().
class Numbers {
 public:
  /// `texts`: every free-text string of the document; the placeholder prefix occurs in none.
  explicit Numbers(const std::vector<std::string>& texts) {
    for (bool clash = true; clash;) {
      prefix_ += '#';
      clash = false;
      for (const auto& t : texts) clash = clash || t.find(prefix_) != std::string::npos;
    }
  }
  /// A finite figure as its placeholder; non-finite as null.
  nlohmann::ordered_json operator()(double v) {
    if (!std::isfinite(v)) return nullptr;
    texts_.push_back(format_number(v));
    return prefix_ + std::to_string(texts_.size() - 1);
  }
  std::string substitute(const std::string& doc) const {
    std::string out;
    const std::string quoted = '"' + prefix_;
    std::size_t from = 0;
    for (auto at = doc.find(quoted); at != std::string::npos; at = doc.find(quoted, from)) {
      const auto close = doc.find('"', at + 1);
      out.append(doc, from, at - from);
      out += texts_.at(std::stoul(doc.substr(at + quoted.size(), close - at - quoted.size())));
      from = close + 1;
    }
    return out.append(doc, from);
  }

 private:
  std::string prefix_;
  std::vector<std::string> texts_;
};

}  // namespace

bool RunSummary::all_confirmed() const {
  for (const auto& t : targets)
    if (t.confirmed_s < 0) return false;
  return true;
}

std::string format_number(double v) { return fmt::format("{:.9g}", v); }

RunRecorder::RunRecorder(const std::filesystem::path& dir, const MissionConfig& cfg, const ResolvedMission& resolved,
                         const Provenance& provenance)
    : dir_(dir), dt_(cfg.time.dt_s), cells_x_(cfg.grid.cells_x) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw std::runtime_error("cannot create the run folder " + dir_.string() + ": " + ec.message());
  {
    auto c = open_or_throw(dir_ / "config.yaml");
    c << "# Fully resolved mission; rerun it with: swarm sim config.yaml\n";
    c << to_yaml(cfg);
  }
  metrics_ = open_or_throw(dir_ / "metrics.csv");
  trajectories_ = open_or_throw(dir_ / "trajectories.csv");
  events_ = open_or_throw(dir_ / "events.csv");
  links_ = open_or_throw(dir_ / "links.csv");
  radio_ = open_or_throw(dir_ / "radio.csv");
  const char* sep = "";
  const MetricsRow columns;
  for_each_field(columns, [&](const char* name, const auto&) { metrics_ << std::exchange(sep, ",") << name; });
  metrics_ << '\n';
  trajectories_ << "step,t_s,agent,m,n,cell_id,x_m,y_m,heading_deg,turn,plan_status\n";
  events_ << "step,t_s,event,agent,other,m,n,cell_id,detail\n";
  links_ << "step,a,b,maintained\n";
  radio_ << "step";
  for_each_field(LinkStat{}, [&](const char* name, const auto&) { radio_ << ',' << name; });
  radio_ << '\n';
  summary_.name = cfg.name;
  summary_.seed = cfg.seed;
  summary_.provenance = provenance;
  summary_.min_distance_m = std::numeric_limits<double>::infinity();
  summary_.min_lambda2 = std::numeric_limits<double>::infinity();
  summary_.min_lambda2_maintained = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < resolved.targets.size(); ++t)
    summary_.targets.push_back({static_cast<int>(t) + 1, resolved.targets[t], -1, -1, 0, 0, {}});
  if (cfg.recording.enabled) {
    RecordLayout layout;
    layout.cells_x = cfg.grid.cells_x;
    layout.cells_y = cfg.grid.cells_y;
    layout.cell_size_m = cfg.grid.cell_size_m;
    layout.dt_s = cfg.time.dt_s;
    layout.team_size = cfg.team.size;
    layout.maps = cfg.recording.maps;
    mcap_ = std::make_unique<McapRecorder>(dir_ / "recording.mcap", layout,
                                           RecordingInfo{provenance.config_hash, provenance.swarmsearch_version,
                                                         cfg.recording.every_steps});
  }
  finish("running", "", {});
}

RunRecorder::~RunRecorder() {
  metrics_.flush();
  trajectories_.flush();
  events_.flush();
  links_.flush();
  radio_.flush();
}

void RunRecorder::record(const StepRecord& rec) {
  const auto& m = rec.metrics;
  const char* sep = "";
  for_each_field(m, [&](const char*, const auto& v) {
    metrics_ << std::exchange(sep, ",");
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>)
      metrics_ << format_number(v);
    else
      metrics_ << v;
  });
  metrics_ << '\n';
  // The communication graph of the step (4) and which of its links both ends kept, as the
  // world computed them for the metrics: plots draw these instead of recomputing them.
  for (const auto& [a, b] : rec.edges) {
    const bool kept = std::find(rec.maintained_edges.begin(), rec.maintained_edges.end(), Edge{a, b}) !=
                      rec.maintained_edges.end();
    links_ << m.step << ',' << a << ',' << b << ',' << (kept ? 1 : 0) << '\n';
  }
  // What each directed radio link carried (World::relay's LinkStat); snr_db is empty for
  // the disk model.
  RadioTotals& rt = summary_.radio;
  for (const LinkStat& l : rec.link_stats) {
    radio_ << m.step;
    for_each_field(l, [&](const char*, const auto& v) {
      if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>)
        radio_ << ',' << (std::isfinite(v) ? format_number(v) : "");
      else
        radio_ << ',' << v;
    });
    radio_ << '\n';
    rt.attempted += l.attempted;
    rt.delivered += l.delivered;
    rt.lost_range += l.lost_range;
    rt.lost_fragment += l.lost_fragment;
    rt.lost_burst += l.lost_burst;
    rt.lost_random += l.lost_random;
    rt.lost_queue += l.lost_queue;
    rt.lost_superseded += l.lost_superseded;
    rt.lost_partition += l.lost_partition;
    rt.lost_cut += l.lost_cut;
    rt.lost_jamming += l.lost_jamming;
    rt.bytes_sent += l.bytes_sent;
    rt.bytes_delivered += l.bytes_delivered;
    rt.delay_sum_steps += l.delay_sum_steps;
    rt.delay_max_steps = std::max(rt.delay_max_steps, l.delay_max_steps);
    rt.queue_max_shares = std::max(rt.queue_max_shares, l.queue_shares);
  }
  for (const auto& r : rec.trajectory) {
    trajectories_ << r.step << ',' << format_number(r.step * dt_) << ',' << r.agent << ',' << r.pose.cell.m << ','
                  << r.pose.cell.n << ',' << (r.pose.cell.m + (r.pose.cell.n - 1) * cells_x_) << ','
                  << format_number(r.pos.x) << ',' << format_number(r.pos.y) << ',' << r.pose.heading * 45 << ','
                  << r.turn << ',' << to_string(r.plan) << '\n';
  }
  for (const auto& e : rec.events) {
    const int cell_id = e.cell.m >= 1 ? e.cell.m + (e.cell.n - 1) * cells_x_ : 0;
    events_ << e.step << ',' << format_number(e.step * dt_) << ',' << to_string(e.type) << ',' << e.agent << ','
            << e.other << ',' << e.cell.m << ',' << e.cell.n << ',' << cell_id << ',' << e.detail << '\n';
    switch (e.type) {
      case EventType::FirstDetection:
        summary_.targets[e.other - 1].first_detection_s = e.step * dt_;
        summary_.targets[e.other - 1].detected_by = e.agent;
        break;
      case EventType::Confirmation:
        summary_.targets[e.other - 1].confirmed_s = e.step * dt_;
        summary_.targets[e.other - 1].confirmed_by = e.agent;
        summary_.targets[e.other - 1].confirmed_credit = e.credited;
        break;
      case EventType::FalseConfirmation: ++summary_.false_confirmations; break;
      case EventType::Collision: ++summary_.collisions; break;
      case EventType::Lost: ++summary_.lost_events; break;
      case EventType::Rejoin: ++summary_.rejoin_events; break;
      case EventType::MissionEnd: ended_ = true; break;
    }
  }
  summary_.steps = m.step + 1;
  summary_.mission_time_s = m.t;
  summary_.final_uncertainty = m.avg_uncertainty;
  summary_.final_coverage = m.coverage;
  summary_.final_deviation = m.deviation;
  if (m.active_agents >= 2) {
    summary_.min_distance_m = std::min(summary_.min_distance_m, m.min_distance);
    summary_.min_lambda2 = std::min(summary_.min_lambda2, m.lambda2);
    if (m.lambda2 <= 0) ++summary_.steps_disconnected;
    if (m.step >= 1) {
      summary_.min_lambda2_maintained = std::min(summary_.min_lambda2_maintained, m.lambda2_maintained);
      if (m.lambda2_maintained <= 0) ++summary_.steps_disconnected_maintained;
    }
  }
  summary_.messages_sent += m.messages_sent;
  summary_.messages_dropped += m.messages_dropped;
  have_row_ = true;
  if (mcap_ && rec.frame) {
    RecordFrame f = *rec.frame;
    f.metrics_json = metrics_json(m);
    f.link_stats_json = link_stats_json(rec.link_stats);
    mcap_->write(std::move(f));
  }
}

namespace {

/// A number as JSON: the CSV's text, null where it is not finite.
std::string json_number(double v) { return std::isfinite(v) ? format_number(v) : "null"; }

}  // namespace

std::string metrics_json(const MetricsRow& m) {
  std::string out;
  char sep = '{';
  for_each_field(m, [&](const char* name, const auto& v) {
    out += std::exchange(sep, ',');
    out += fmt::format("\"{}\":", name);
    if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>)
      out += json_number(v);
    else
      out += std::to_string(v);
  });
  return out + '}';
}

std::string link_stats_json(const std::vector<LinkStat>& stats) {
  std::string out = "[";
  for (const auto& l : stats) {
    if (out.size() > 1) out += ',';
    char sep = '{';
    for_each_field(l, [&](const char* name, const auto& v) {
      out += sep;
      sep = ',';
      out += fmt::format("\"{}\":", name);
      if constexpr (std::is_floating_point_v<std::decay_t<decltype(v)>>)
        out += json_number(v);
      else
        out += std::to_string(v);
    });
    out += '}';
  }
  return out + "]";
}

void RunRecorder::finish(const std::string& status, const std::string& reason,
                         const std::map<std::string, std::uint64_t>& rejections) {
  summary_.status = status;
  summary_.reason = reason;
  summary_.rejections = rejections;
  if (status != "running" && !ended_) {
    const std::uint32_t step = summary_.steps > 0 ? summary_.steps - 1 : 0;
    std::string detail = reason.empty() ? status : status + ": " + reason;
    std::replace(detail.begin(), detail.end(), ',', ';');  // one CSV field
    events_ << step << ',' << format_number(step * dt_) << ',' << to_string(EventType::MissionEnd) << ",0,0,0,0,0,"
            << detail << '\n';
    ended_ = true;
  }
  write_summary();
  // The recording ends with the mission (its summary section is written at close).
  if (mcap_ && status != "running") mcap_->close();
}

void RunRecorder::checkpoint() {
  if (summary_.status != "running") return;  // finished: the folder is final
  write_summary();
}

void RunRecorder::write_summary() {
  // The CSVs first: summary.json's `steps` never names a step whose rows are not on disk.
  metrics_.flush();
  trajectories_.flush();
  events_.flush();
  links_.flush();
  radio_.flush();
  // Write to a temporary and rename, so a crash never leaves half a summary.
  const auto tmp = dir_ / "summary.json.tmp";
  {
    auto out = open_or_throw(tmp);
    out << summary_json(summary_);
  }
  std::filesystem::rename(tmp, dir_ / "summary.json");
}

std::string summary_json(const RunSummary& s) {
  using json = nlohmann::ordered_json;
  std::vector<std::string> texts = {s.name, s.status, s.reason};
  for (const auto& [k, v] : s.rejections) texts.push_back(k);
  for (const auto& [k, v] : s.extra) texts.push_back(k);
  const auto& p = s.provenance;
  for (const auto* t : {&p.swarmsearch_version, &p.git_revision, &p.build_type, &p.fastdds_version, &p.config_hash,
                        &p.host})
    texts.push_back(*t);
  Numbers json_number(texts);
  json j;
  j["name"] = s.name;
  j["seed"] = s.seed;
  j["status"] = s.status;
  j["reason"] = s.reason;
  j["steps"] = s.steps;
  j["mission_time_s"] = json_number(s.mission_time_s);
  j["final_uncertainty"] = json_number(s.final_uncertainty);
  j["final_coverage"] = json_number(s.final_coverage);
  j["final_deviation"] = json_number(s.final_deviation);
  j["min_distance_m"] = json_number(s.min_distance_m);
  j["min_lambda2"] = json_number(s.min_lambda2);
  j["steps_disconnected"] = s.steps_disconnected;
  j["min_lambda2_maintained"] = json_number(s.min_lambda2_maintained);
  j["steps_disconnected_maintained"] = s.steps_disconnected_maintained;
  j["collisions"] = s.collisions;
  j["false_confirmations"] = s.false_confirmations;
  j["lost_events"] = s.lost_events;
  j["rejoin_events"] = s.rejoin_events;
  j["messages_sent"] = s.messages_sent;
  j["messages_dropped"] = s.messages_dropped;
  {
    const RadioTotals& r = s.radio;
    j["radio"] = {{"attempted", r.attempted},
                  {"delivered", r.delivered},
                  {"lost_range", r.lost_range},
                  {"lost_fragment", r.lost_fragment},
                  {"lost_burst", r.lost_burst},
                  {"lost_random", r.lost_random},
                  {"lost_queue", r.lost_queue},
                  {"lost_superseded", r.lost_superseded},
                  {"lost_partition", r.lost_partition},
                  {"lost_cut", r.lost_cut},
                  {"lost_jamming", r.lost_jamming},
                  {"bytes_sent", r.bytes_sent},
                  {"bytes_delivered", r.bytes_delivered},
                  {"delay_mean_steps", r.delivered ? json_number(static_cast<double>(r.delay_sum_steps) / r.delivered)
                                                   : json(nullptr)},
                  {"delay_max_steps", r.delay_max_steps},
                  {"queue_max_shares", r.queue_max_shares}};
  }
  j["all_targets_confirmed"] = s.all_confirmed();
  j["targets"] = json::array();
  for (const auto& t : s.targets)
    j["targets"].push_back({{"id", t.id},
                            {"m", t.cell.m},
                            {"n", t.cell.n},
                            {"first_detection_s", t.first_detection_s < 0 ? json() : json_number(t.first_detection_s)},
                            {"detected_by", t.detected_by},
                            {"confirmed_s", t.confirmed_s < 0 ? json() : json_number(t.confirmed_s)},
                            {"confirmed_by", t.confirmed_by},
                            {"confirmed_credit", t.confirmed_credit}});
  j["rejections"] = json::object();
  for (const auto& [k, v] : s.rejections) j["rejections"][k] = v;
  j["process"] = json::object();
  for (const auto& [k, v] : s.extra) j["process"][k] = json_number(v);
  j["provenance"] = {{"swarmsearch_version", p.swarmsearch_version}, {"git_revision", p.git_revision},
                     {"git_dirty", p.git_dirty},   {"build_type", p.build_type},
                     {"fastdds_version", p.fastdds_version}, {"config_hash", p.config_hash},
                     {"host", p.host}};
  // Invalid UTF-8 (a scenario name is free text) becomes U+FFFD: the file stays valid JSON.
  return json_number.substitute(j.dump(2, ' ', false, json::error_handler_t::replace)) + "\n";
}

std::string summary_table(const RunSummary& s) {
  std::ostringstream o;
  o << fmt::format("Mission '{}' (seed {}): {}{}\n", s.name, s.seed, s.status, s.reason.empty() ? "" : " - " + s.reason);
  o << fmt::format("  mission time      {:>10.1f} s  ({} steps)\n", s.mission_time_s, s.steps);
  o << fmt::format("  avg uncertainty   {:>10.4f}   (33)\n", s.final_uncertainty);
  o << fmt::format("  coverage          {:>10.1f} %  (34)\n", 100 * s.final_coverage);
  o << fmt::format("  deviation         {:>10.4f}   (35)\n", s.final_deviation);
  o << fmt::format("  min distance      {:>10.1f} m\n", std::isfinite(s.min_distance_m) ? s.min_distance_m : 0.0);
  o << fmt::format("  min lambda2       {:>10.4g}\n", std::isfinite(s.min_lambda2) ? s.min_lambda2 : 0.0);
  o << fmt::format("  collisions        {:>10}\n", s.collisions);
  o << fmt::format("  false confirms    {:>10}\n", s.false_confirmations);
  o << fmt::format("  messages          {:>10} sent, {} dropped\n", s.messages_sent, s.messages_dropped);
  o << "  target  cell       detected(s)  by  confirmed(s)  by\n";
  for (const auto& t : s.targets) {
    o << fmt::format("  T{:<5} ({:>3},{:>3})  {:>11}  {:>2}  {:>12}  {:>2}\n", t.id, t.cell.m, t.cell.n,
                     t.first_detection_s < 0 ? "-" : fmt::format("{:.1f}", t.first_detection_s), t.detected_by,
                     t.confirmed_s < 0 ? "-" : fmt::format("{:.1f}", t.confirmed_s), t.confirmed_by);
  }
  return o.str();
}

}  // namespace swarm
