#include "swarm/planner.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace swarm {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::array<Turn, 3> kTurnOrder = {Turn::Straight, Turn::Left, Turn::Right};
// Violation weights of the first move: a possible collision outranks breaking a
// connectivity disk, which outranks entering a trap state.
constexpr int kCollisionViolation = 4;
constexpr int kDiskViolation = 2;
constexpr int kTrapViolation = 1;

double dist2(Vec2 a, Vec2 b) { return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y); }
}  // namespace

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::Ok: return "ok";
    case PlanStatus::ConstraintsRelaxed: return "constraints_relaxed";
    case PlanStatus::Infeasible: return "infeasible";
  }
  return "?";
}

double connectivity_potential(Vec2 cell_centre, Vec2 disk_centre, double r_c, double range_c) {
  const double d2 = dist2(cell_centre, disk_centre);
  const double outer2 = 0.25 * range_c * range_c;
  if (d2 >= outer2) return kInf;
  const double ratio = (d2 - 0.25 * r_c * r_c) / (d2 - outer2);
  const double v = std::min(0.0, ratio);
  return v * v;
}

double total_connectivity_potential(Vec2 cell_centre, std::span<const Vec2> disk_centres, double r_c,
                                    double range_c) {
  double sum = 0;
  for (const auto& centre : disk_centres) sum += connectivity_potential(cell_centre, centre, r_c, range_c);
  return sum;
}

Vec2 rivaling_force(const Grid& grid, const Pose& self, std::span<const NeighbourState> neighbours,
                    const PlannerConfig& cfg) {
  Vec2 f{0, 0};
  const Vec2 me = grid.centre(self.cell);
  for (const auto& nb : neighbours) {
    const Vec2 other = grid.centre(nb.pose.cell);
    const double d = std::sqrt(dist2(me, other));
    if (d <= 0 || d > cfg.rival_range_m) continue;
    const int diff = std::abs(self.heading - nb.pose.heading) % kHeadings;
    const double angle = std::min(diff, kHeadings - diff) * 45.0;  // in [0, 180]
    if (angle > cfg.rival_heading_deg && angle < 180.0 - cfg.rival_heading_deg) continue;
    const double magnitude = cfg.rival_gain * grid.cell_size() / d;
    f.x += magnitude * (me.x - other.x) / d;
    f.y += magnitude * (me.y - other.y) / d;
  }
  return f;
}

double waypoint_collision_cost(Vec2 force, Heading h) {
  const double norm = std::hypot(force.x, force.y);
  if (norm == 0) return 1.0;  // exp(0): no force, no preference
  const double hx = std::cos(h * M_PI / 4), hy = std::sin(h * M_PI / 4);
  const double c = std::clamp((force.x * hx + force.y * hy) / norm, -1.0, 1.0);
  const double theta = std::acos(c);  // in [0, pi]
  return std::exp(norm * std::sin(theta / 2));
}

Planner::Planner(const Grid& grid, const PlannerConfig& cfg, double comm_range_m)
    : grid_(grid), cfg_(cfg), range_c_(comm_range_m), r_c_(cfg.r_c_ratio * comm_range_m) {}

struct Planner::Search {
  const Planner& p;
  std::span<const double> eta, pheromone;
  std::span<const Vec2> disks;
  Vec2 force;
  std::vector<std::vector<Cell>> predicted;  // predicted[q-1]: neighbours' straight-flight cells at k+q
  std::vector<Cell> excluded_first;          // cells a neighbour can reach at k+1
  std::vector<std::array<Pose, 3>> nearby_next;  // next states of neighbours close enough to trap us
  std::vector<int> counted;                  // fov_once bookkeeping
  std::vector<Pose> path;
  std::vector<Turn> turns;

  PlanResult best;
  int best_viol_first = 0, best_viol_later = 0;
  bool have_best = false;
  int candidates = 0;

  static bool contains(const std::vector<Cell>& cells, const Cell& c) {
    return std::find(cells.begin(), cells.end(), c) != cells.end();
  }

  // Pairwise safety game against one neighbour: from (si, sj), can A_i avoid sharing a
  // cell with A_j for `depth` more steps whatever A_j does? Needed because the
  // one-step rule alone walks into traps (head-on two cells apart, or along a border),
  // where every first move may collide.
  bool safe(const Pose& si, const Pose& sj, int depth) const {
    if (depth == 0) return true;
    for (Turn t : kTurnOrder) {
      const Pose ni = p.grid_.advance(si, t);
      if (!p.grid_.viable(ni)) continue;
      bool all_ok = true;
      for (Turn u : kTurnOrder) {
        const Pose nj = p.grid_.advance(sj, u);
        if (!p.grid_.viable(nj)) continue;
        if (nj.cell == ni.cell || !safe(ni, nj, depth - 1)) {
          all_ok = false;
          break;
        }
      }
      if (all_ok) return true;
    }
    return false;
  }

  // A first move is a trap if some next move of a nearby neighbour leaves no safe
  // continuation.
  bool trapped(const Pose& s1) const {
    for (const auto& options : nearby_next)
      for (const Pose& sj : options)
        if (p.grid_.viable(sj) && sj.cell != s1.cell && !safe(s1, sj, p.cfg_.safety_depth)) return true;
    return false;
  }

  void visit(const Pose& from, int q, int viol_first, int viol_later, double ja, double jb, double jc, double jd) {
    const int horizon = p.cfg_.horizon;
    for (Turn t : kTurnOrder) {
      const Pose next = p.grid_.advance(from, t);
      if (!p.grid_.viable(next)) continue;
      int vf = viol_first, vl = viol_later;
      // Connectivity (28)-(30): the cell must stay inside every maintained disk.
      const Vec2 centre = p.grid_.centre(next.cell);
      double v = total_connectivity_potential(centre, disks, p.r_c_, p.range_c_);
      if (std::isinf(v)) {
        (q == 1 ? vf : vl) += q == 1 ? kDiskViolation : 1;
        v = 0;  // ranked by violation count first; the potential of a violated disk is moot
      }
      // Collision: hard at the first move, predicted coincidences cost later.
      double jcq = waypoint_collision_cost(force, next.heading);
      if (q == 1) {
        if (contains(excluded_first, next.cell)) vf += kCollisionViolation;
        if (trapped(next)) vf += kTrapViolation;
      } else {
        for (const auto& c : predicted[q - 1])
          if (c == next.cell) jcq += p.cfg_.collision_penalty;
      }
      // Rewards (22), (23) over the FoV at the waypoint.
      double ra = 0, rb = 0;
      const std::size_t mark = counted.size();
      p.grid_.for_each_fov_cell(next.cell, [&](int idx) {
        if (p.cfg_.fov_once) {
          if (std::find(counted.begin(), counted.end(), idx) != counted.end()) return;
          counted.push_back(idx);
        }
        ra += eta[idx];
        rb += pheromone[idx];
      });
      path.push_back(next);
      turns.push_back(t);
      if (q == horizon) {
        consider(vf, vl, ja + ra, jb + rb, jc + jcq, jd + v);
      } else {
        visit(next, q + 1, vf, vl, ja + ra, jb + rb, jc + jcq, jd + v);
      }
      path.pop_back();
      turns.pop_back();
      counted.resize(mark);
    }
  }

  void consider(int vf, int vl, double ja, double jb, double jc, double jd) {
    ++candidates;
    const auto& c = p.cfg_;
    const double value = c.lambda_a * ja + c.lambda_b * jb - c.lambda_c * jc - c.lambda_d * jd;  // (31)
    const bool better = !have_best || vf < best_viol_first ||
                        (vf == best_viol_first && (vl < best_viol_later || (vl == best_viol_later && value > best.value)));
    if (!better) return;
    have_best = true;
    best_viol_first = vf;
    best_viol_later = vl;
    best.first_turn = turns.front();
    best.path = path;
    best.value = value;
    best.j_a = ja;
    best.j_b = jb;
    best.j_c = jc;
    best.j_d = jd;
    best.status = vf > 0 ? PlanStatus::Infeasible : (vl > 0 ? PlanStatus::ConstraintsRelaxed : PlanStatus::Ok);
  }
};

PlanResult Planner::plan(const Pose& self, std::span<const double> eta, std::span<const double> pheromone,
                         std::span<const NeighbourState> neighbours, std::span<const Vec2> disk_centres) {
  Search s{*this, eta, pheromone, disk_centres, rivaling_force(grid_, self, neighbours, cfg_), {}, {}, {}, {}, {}, {}};
  s.predicted.resize(cfg_.horizon);
  // Prediction of neighbours by straight flight from their current state (Sec. 4.1).
  for (const auto& nb : neighbours) {
    Pose pose = nb.pose;
    for (int q = 0; q < cfg_.horizon; ++q) {
      pose = grid_.advance(pose, Turn::Straight);
      s.predicted[q].push_back(pose.cell);
    }
    std::array<Pose, 3> next{};
    for (int t = 0; t < 3; ++t) {
      next[t] = grid_.advance(nb.pose, kTurnOrder[t]);
      s.excluded_first.push_back(next[t].cell);
    }
    const int cheb = std::max(std::abs(nb.pose.cell.m - self.cell.m), std::abs(nb.pose.cell.n - self.cell.n));
    const int reach = std::max(std::abs(grid_.step_increment(0)[0]), std::abs(grid_.step_increment(2)[1]));
    if (cfg_.safety_depth > 0 && cheb <= 2 * (cfg_.safety_depth + 1) * reach) s.nearby_next.push_back(next);
  }
  s.path.reserve(cfg_.horizon);
  s.visit(self, 1, 0, 0, 0, 0, 0, 0);
  if (!s.have_best) {
    // Only reachable from a non-viable start (a state the mission never produces):
    // go straight and report it.
    s.best.status = PlanStatus::Infeasible;
    s.best.first_turn = Turn::Straight;
  }
  s.best.candidates = s.candidates;
  return s.best;
}

}  // namespace swarm
