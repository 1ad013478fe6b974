#include "convert.hpp"

#include <utility>

namespace swarm::dds {

idl::GridPose to_idl(const Pose& p) {
  idl::GridPose o;
  o.m(p.cell.m);
  o.n(p.cell.n);
  o.heading(p.heading);
  return o;
}

Pose from_idl(const idl::GridPose& p) {
  Pose o;
  o.cell = {p.m(), p.n()};
  o.heading = p.heading();
  return o;
}

namespace {
std::vector<idl::Observation> observations_to_idl(const std::vector<Observation>& in) {
  std::vector<idl::Observation> out;
  out.reserve(in.size());
  for (const auto& c : in) {
    idl::Observation x;
    x.cell_index(c.cell_index);
    x.detected(c.detected);
    out.push_back(x);
  }
  return out;
}

std::vector<Observation> observations_from_idl(const std::vector<idl::Observation>& in) {
  std::vector<Observation> out;
  out.reserve(in.size());
  for (const auto& c : in) out.push_back({c.cell_index(), c.detected()});
  return out;
}
}  // namespace

idl::SensorReading to_idl(SensorReading&& r) {
  idl::SensorReading o;
  o.step(r.step);
  o.agent(r.agent);
  o.recipient(r.recipient);
  o.pose(to_idl(r.pose));
  o.observations(observations_to_idl(r.observations));
  return o;
}

SensorReading from_idl(idl::SensorReading&& r) {
  SensorReading o;
  o.step = r.step();
  o.agent = r.agent();
  o.recipient = r.recipient();
  o.pose = from_idl(r.pose());
  o.observations = observations_from_idl(r.observations());
  return o;
}

idl::Share to_idl(Share&& s) {
  idl::Share o;
  o.step(s.step);
  o.src(s.src);
  o.pose(to_idl(s.pose));
  o.seq(s.seq);
  o.encoding(static_cast<std::uint8_t>(s.encoding));
  o.h(std::move(s.h));
  o.payload(std::move(s.payload));
  o.links(std::move(s.links));
  o.observations(observations_to_idl(s.observations));
  return o;
}

Share from_idl(idl::Share&& s) {
  Share o;
  o.step = s.step();
  o.src = s.src();
  o.pose = from_idl(s.pose());
  o.seq = s.seq();
  // Any octet: check_message refuses an id that is not the mission's (encoding_mismatch).
  o.encoding = static_cast<ShareEncoding>(s.encoding());
  o.h = std::move(s.h());
  o.payload = std::move(s.payload());
  o.links = std::move(s.links());
  o.observations = observations_from_idl(s.observations());
  return o;
}

idl::Relay to_idl(Relay&& r) {
  idl::Relay o;
  o.step(r.step);
  o.shares().reserve(r.shares.size());
  for (auto& s : r.shares) o.shares().push_back(to_idl(std::move(s)));
  o.deliveries().resize(r.deliveries.size());
  for (std::size_t i = 0; i < r.deliveries.size(); ++i) {
    auto& d = r.deliveries[i];
    auto& w = o.deliveries()[i];
    w.dst(d.dst);
    w.recipient(d.recipient);
    w.shares(std::move(d.shares));
  }
  return o;
}

Relay from_idl(idl::Relay&& r) {
  Relay o;
  o.step = r.step();
  o.shares.reserve(r.shares().size());
  for (auto& s : r.shares()) o.shares.push_back(from_idl(std::move(s)));
  o.deliveries.resize(r.deliveries().size());
  for (std::size_t i = 0; i < o.deliveries.size(); ++i) {
    auto& w = r.deliveries()[i];
    o.deliveries[i] = {w.dst(), w.recipient(), std::move(w.shares())};
  }
  return o;
}

idl::Command to_idl(AgentOutput&& out) {
  const Command& c = out.command;
  idl::Command o;
  o.step(c.step);
  o.agent(c.agent);
  o.turn(static_cast<std::uint8_t>(c.turn));
  o.planned().reserve(c.planned.size());
  for (const auto& p : c.planned) o.planned().push_back(to_idl(p));
  idl::AgentStats st;
  st.revisit_needed(c.stats.revisit_needed);
  st.revisit_now(c.stats.revisit_now);
  st.plan_status(static_cast<std::uint8_t>(c.stats.plan_status));
  st.plan_value(c.stats.plan_value);
  st.neighbours(c.stats.neighbours);
  st.rejected(c.stats.rejected);
  o.stats(st);
  o.q(std::move(out.telemetry.q));
  o.pheromone(std::move(out.telemetry.pheromone));
  o.revisit(std::move(out.telemetry.revisit));
  return o;
}

AgentOutput from_idl(idl::Command&& c) {
  AgentOutput o;
  Command& cmd = o.command;
  cmd.step = c.step();
  cmd.agent = c.agent();
  // Out-of-range values are kept: check_message refuses them (bad_turn, bad_state).
  cmd.turn = static_cast<Turn>(c.turn());
  cmd.planned.reserve(c.planned().size());
  for (const auto& p : c.planned()) cmd.planned.push_back(from_idl(p));
  const auto& st = c.stats();
  cmd.stats.revisit_needed = st.revisit_needed();
  cmd.stats.revisit_now = st.revisit_now();
  cmd.stats.plan_status = static_cast<PlanStatus>(st.plan_status());
  cmd.stats.plan_value = st.plan_value();
  cmd.stats.neighbours = st.neighbours();
  cmd.stats.rejected = st.rejected();
  o.telemetry.step = c.step();
  o.telemetry.agent = c.agent();
  o.telemetry.q = std::move(c.q());
  o.telemetry.pheromone = std::move(c.pheromone());
  o.telemetry.revisit = std::move(c.revisit());
  return o;
}

idl::Status to_idl(const StatusMessage& s) {
  idl::Status o;
  o.agent(s.agent);
  o.state(to_string(s.state));
  o.step(s.step);
  o.mission_hash(s.mission_hash);
  o.world_id(s.world_id);
  o.detail(s.detail);
  return o;
}

bool from_idl(const idl::Status& s, StatusMessage& out) {
  out.agent = s.agent();
  out.step = s.step();
  out.mission_hash = s.mission_hash();
  out.world_id = s.world_id();
  out.detail = s.detail();
  return parse_state(s.state(), out.state);
}

idl::MissionAnnouncement to_idl(const MissionAnnouncement& m) {
  idl::MissionAnnouncement o;
  o.config_yaml(m.config_yaml);
  o.team_size(m.team_size);
  o.world_id(m.world_id);
  o.mission_hash(m.mission_hash);
  return o;
}

MissionAnnouncement from_idl(const idl::MissionAnnouncement& m) {
  return {m.config_yaml(), m.team_size(), m.world_id(), m.mission_hash()};
}

idl::GroundTruth to_idl(const StepRecord& rec, const std::vector<TargetState>& targets) {
  idl::GroundTruth gt;
  gt.step(rec.metrics.step);
  for (const auto& tr : rec.trajectory) {
    idl::UavState u;
    u.agent(static_cast<std::uint32_t>(tr.agent));
    u.pose(to_idl(tr.pose));
    u.x(tr.pos.x);
    u.y(tr.pos.y);
    u.active(true);
    gt.poses().push_back(u);
  }
  for (const auto& t : targets) {
    idl::TargetState ts;
    ts.target(static_cast<std::uint32_t>(t.id));
    ts.m(t.cell.m);
    ts.n(t.cell.n);
    ts.detected(t.detected);
    ts.confirmed(t.confirmed);
    gt.targets().push_back(ts);
  }
  for (const auto& [a, b] : rec.edges) {
    idl::Link l;
    l.a(static_cast<std::uint32_t>(a));
    l.b(static_cast<std::uint32_t>(b));
    gt.links().push_back(l);
  }
  for (const auto& [a, b] : rec.maintained_edges) {
    idl::Link l;
    l.a(static_cast<std::uint32_t>(a));
    l.b(static_cast<std::uint32_t>(b));
    gt.maintained_links().push_back(l);
  }
  const auto& m = rec.metrics;
  gt.lambda2(m.lambda2);
  idl::StepMetrics sm;
  sm.t(m.t);
  sm.avg_uncertainty(m.avg_uncertainty);
  sm.deviation(m.deviation);
  sm.deviation_literal(m.deviation_literal);
  sm.coverage(m.coverage);
  sm.revisited_rate(m.revisited_rate);
  sm.lambda2(m.lambda2);
  sm.lambda2_maintained(m.lambda2_maintained);
  sm.min_distance(m.min_distance);
  sm.links(m.links);
  sm.maintained_links(m.maintained_links);
  sm.active_agents(m.active_agents);
  sm.targets_confirmed(m.targets_confirmed);
  sm.messages_sent(m.messages_sent);
  sm.messages_dropped(m.messages_dropped);
  gt.metrics(sm);
  return gt;
}

TruthSample from_idl(const idl::GroundTruth& gt) {
  TruthSample out;
  StepRecord& rec = out.record;
  rec.metrics.step = gt.step();
  for (const auto& u : gt.poses())
    rec.trajectory.push_back({gt.step(), static_cast<int>(u.agent()), from_idl(u.pose()), {u.x(), u.y()}, 'a', PlanStatus::Ok});
  for (const auto& t : gt.targets())
    out.targets.push_back({static_cast<int>(t.target()), {t.m(), t.n()}, t.detected(), t.confirmed()});
  for (const auto& l : gt.links()) rec.edges.push_back({static_cast<int>(l.a()), static_cast<int>(l.b())});
  for (const auto& l : gt.maintained_links())
    rec.maintained_edges.push_back({static_cast<int>(l.a()), static_cast<int>(l.b())});
  const auto& sm = gt.metrics();
  MetricsRow& m = rec.metrics;
  m.t = sm.t();
  m.avg_uncertainty = sm.avg_uncertainty();
  m.deviation = sm.deviation();
  m.deviation_literal = sm.deviation_literal();
  m.coverage = sm.coverage();
  m.revisited_rate = sm.revisited_rate();
  m.lambda2 = sm.lambda2();
  m.lambda2_maintained = sm.lambda2_maintained();
  m.min_distance = sm.min_distance();
  m.links = sm.links();
  m.maintained_links = sm.maintained_links();
  m.active_agents = sm.active_agents();
  m.targets_confirmed = sm.targets_confirmed();
  m.messages_sent = sm.messages_sent();
  m.messages_dropped = sm.messages_dropped();
  return out;
}

idl::UavMaps to_idl(MapsSample&& s) {
  idl::UavMaps o;
  o.step(s.step);
  o.agent(static_cast<std::uint32_t>(s.maps.id));
  o.planned().reserve(s.planned.size());
  for (const auto& p : s.planned) o.planned().push_back(to_idl(p));
  o.probability(std::move(s.maps.probability));
  o.uncertainty(std::move(s.maps.uncertainty));
  o.pheromone(std::move(s.maps.pheromone));
  o.revisit(std::move(s.maps.revisit));
  return o;
}

MapsSample from_idl(idl::UavMaps&& m) {
  MapsSample s;
  s.step = m.step();
  s.maps.id = static_cast<int>(m.agent());
  s.planned.reserve(m.planned().size());
  for (const auto& p : m.planned()) s.planned.push_back(from_idl(p));
  s.maps.probability = std::move(m.probability());
  s.maps.uncertainty = std::move(m.uncertainty());
  s.maps.pheromone = std::move(m.pheromone());
  s.maps.revisit = std::move(m.revisit());
  return s;
}

}  // namespace swarm::dds
