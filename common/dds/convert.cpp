#include "convert.hpp"

#include <utility>
#include <vector>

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
std::vector<idl::CellObservation> observations_to_idl(const std::vector<Observation>& in) {
  std::vector<idl::CellObservation> out;
  out.reserve(in.size());
  for (const auto& c : in) {
    idl::CellObservation x;
    x.cell_index(c.cell_index);
    x.detected(c.detected);
    out.push_back(x);
  }
  return out;
}

std::vector<Observation> observations_from_idl(const std::vector<idl::CellObservation>& in) {
  std::vector<Observation> out;
  out.reserve(in.size());
  for (const auto& c : in) out.push_back({c.cell_index(), c.detected()});
  return out;
}
}  // namespace

idl::SensorReading to_idl(const SensorReading& r) {
  idl::SensorReading o;
  o.step(r.step);
  o.agent(r.agent);
  o.pose(to_idl(r.pose));
  o.observations(observations_to_idl(r.observations));
  return o;
}

SensorReading from_idl(const idl::SensorReading& r) {
  SensorReading o;
  o.step = r.step();
  o.agent = r.agent();
  o.pose = from_idl(r.pose());
  o.observations = observations_from_idl(r.observations());
  return o;
}

idl::Share to_idl(const Share& s) {
  idl::Share o;
  o.step(s.step);
  o.src(s.src);
  o.pose(to_idl(s.pose));
  o.h(s.h);
  o.links(s.links);
  o.observations(observations_to_idl(s.observations));
  return o;
}

Share from_idl(const idl::Share& s) {
  Share o;
  o.step = s.step();
  o.src = s.src();
  o.pose = from_idl(s.pose());
  o.h = s.h();
  o.links = s.links();
  o.observations = observations_from_idl(s.observations());
  return o;
}

Share from_idl(idl::Share&& s) {
  Share o;
  o.step = s.step();
  o.src = s.src();
  o.pose = from_idl(s.pose());
  o.h = std::move(s.h());
  o.links = std::move(s.links());
  o.observations = observations_from_idl(s.observations());
  return o;
}

idl::Inbox to_idl(const Inbox& b) {
  idl::Inbox o;
  o.step(b.step);
  o.dst(b.dst);
  o.shares().reserve(b.shares.size());
  for (const auto& s : b.shares) o.shares().push_back(to_idl(s));
  return o;
}

Inbox from_idl(const idl::Inbox& b) {
  Inbox o;
  o.step = b.step();
  o.dst = b.dst();
  o.shares.reserve(b.shares().size());
  for (const auto& s : b.shares()) o.shares.push_back(from_idl(s));
  return o;
}

idl::Command to_idl(const Command& c) {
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
  return o;
}

Command from_idl(const idl::Command& c) {
  Command o;
  o.step = c.step();
  o.agent = c.agent();
  // Out-of-range values are kept: World::finish_step rejects them (bad_turn).
  o.turn = static_cast<Turn>(c.turn());
  o.planned.reserve(c.planned().size());
  for (const auto& p : c.planned()) o.planned.push_back(from_idl(p));
  const auto& st = c.stats();
  o.stats.revisit_needed = st.revisit_needed();
  o.stats.revisit_now = st.revisit_now();
  o.stats.plan_status = static_cast<PlanStatus>(st.plan_status());
  o.stats.plan_value = st.plan_value();
  o.stats.neighbours = st.neighbours();
  o.stats.rejected = st.rejected();
  return o;
}

idl::Command to_idl(const AgentOutput& out) {
  idl::Command o = to_idl(out.command);
  o.q(out.telemetry.q);
  return o;
}

AgentOutput from_idl(idl::Command&& c) {
  AgentOutput o;
  o.command = from_idl(static_cast<const idl::Command&>(c));
  o.telemetry.step = c.step();
  o.telemetry.agent = c.agent();
  o.telemetry.q = std::move(c.q());
  return o;
}

idl::MapTelemetry to_idl(const MapTelemetry& m) {
  idl::MapTelemetry o;
  o.step(m.step);
  o.agent(m.agent);
  o.q(m.q);
  return o;
}

MapTelemetry from_idl(const idl::MapTelemetry& m) {
  MapTelemetry o;
  o.step = m.step();
  o.agent = m.agent();
  o.q = m.q();
  return o;
}

MapTelemetry from_idl(idl::MapTelemetry&& m) {
  MapTelemetry o;
  o.step = m.step();
  o.agent = m.agent();
  o.q = std::move(m.q());
  return o;
}

}  // namespace swarm::dds
