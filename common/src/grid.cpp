#include "swarm/grid.hpp"

#include <cmath>
#include <stdexcept>

namespace swarm {

Grid::Grid(int cells_x, int cells_y, double cell_size_m, double speed_mps, double dt_s, double sensor_radius_m)
    : lx_(cells_x), ly_(cells_y), size_(cell_size_m) {
  if (cells_x < 1 || cells_y < 1 || cell_size_m <= 0) throw std::invalid_argument("Grid: bad dimensions");
  const double dist = speed_mps * dt_s;
  for (Heading h = 0; h < kHeadings; ++h) {
    const double psi = h * M_PI / 4;
    // In[.] of (1) is rounding to the nearest integer.
    increments_[h] = {static_cast<int>(std::lround(dist * std::cos(psi) / size_)),
                      static_cast<int>(std::lround(dist * std::sin(psi) / size_))};
  }
  // A tolerance keeps cells at exactly R_s (e.g. R_s = 40 m, one cell away) inside.
  const double r = sensor_radius_m / size_ + 1e-9;
  const int reach = static_cast<int>(std::floor(r));
  for (int dn = -reach; dn <= reach; ++dn)
    for (int dm = -reach; dm <= reach; ++dm)
      if (dm * dm + dn * dn <= r * r) fov_offsets_.push_back({dm, dn});
  compute_viability();
}

Vec2 Grid::centre(const Cell& c) const {
  return {-0.5 * lx_ * size_ + (c.m - 0.5) * size_, -0.5 * ly_ * size_ + (c.n - 0.5) * size_};
}

Cell Grid::cell_of(Vec2 p) const {
  int m = static_cast<int>(std::floor((p.x + 0.5 * lx_ * size_) / size_)) + 1;
  int n = static_cast<int>(std::floor((p.y + 0.5 * ly_ * size_) / size_)) + 1;
  m = std::min(std::max(m, 1), lx_);
  n = std::min(std::max(n, 1), ly_);
  return {m, n};
}

Pose Grid::advance(const Pose& p, Turn t) const {
  const Heading h = turn_heading(p.heading, t);
  const auto inc = increments_[h];
  return {{p.cell.m + inc[0], p.cell.n + inc[1]}, h};
}

std::vector<int> Grid::fov(const Cell& at) const {
  std::vector<int> out;
  for_each_fov_cell(at, [&](int idx) { out.push_back(idx); });
  return out;
}

void Grid::compute_viability() {
  // Greatest fixed point: start with every in-region state viable, repeatedly drop
  // states none of whose three successors is viable.
  const int states = cell_count() * kHeadings;
  viable_.assign(states, 1);
  bool changed = true;
  while (changed) {
    changed = false;
    for (int s = 0; s < states; ++s) {
      if (!viable_[s]) continue;
      const Pose p{cell_at(s / kHeadings), s % kHeadings};
      bool any = false;
      for (Turn t : {Turn::Left, Turn::Straight, Turn::Right}) {
        const Pose q = advance(p, t);
        if (contains(q.cell) && viable_[state_index(q)]) {
          any = true;
          break;
        }
      }
      if (!any) {
        viable_[s] = 0;
        changed = true;
      }
    }
  }
}

}  // namespace swarm
