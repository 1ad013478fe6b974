// The search region (Sec. 2.1), the UAV kinematics (1) and the field of view (6).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace swarm {

/// Eight headings, 0 = east, counter-clockwise in 45 degree steps (the paper numbers
/// them 1..8 in the same order).
using Heading = int;
constexpr int kHeadings = 8;

/// Turn input of Sec. 2.2: at most 45 degrees per step.
enum class Turn : std::uint8_t { Left = 0, Straight = 1, Right = 2 };

/// Cell (m, n), 1-based, m along x, n along y, as in the paper.
struct Cell {
  int m = 1;
  int n = 1;
  friend bool operator==(const Cell& a, const Cell& b) { return a.m == b.m && a.n == b.n; }
  friend bool operator!=(const Cell& a, const Cell& b) { return !(a == b); }
};

/// UAV state x_i(k) = [mu_i(k), psi_i(k)] on the grid.
struct Pose {
  Cell cell;
  Heading heading = 0;
  friend bool operator==(const Pose& a, const Pose& b) { return a.cell == b.cell && a.heading == b.heading; }
};

struct Vec2 {
  double x = 0;
  double y = 0;
};

inline Heading turn_heading(Heading h, Turn t) {
  const int d = t == Turn::Left ? 1 : (t == Turn::Right ? -1 : 0);
  return ((h + d) % kHeadings + kHeadings) % kHeadings;
}

class Grid {
 public:
  /// speed_mps * dt_s is the flight distance per step; sensor_radius_m is R_s.
  Grid(int cells_x, int cells_y, double cell_size_m, double speed_mps, double dt_s, double sensor_radius_m);

  int cells_x() const { return lx_; }
  int cells_y() const { return ly_; }
  int cell_count() const { return lx_ * ly_; }
  double cell_size() const { return size_; }

  bool contains(const Cell& c) const { return c.m >= 1 && c.m <= lx_ && c.n >= 1 && c.n <= ly_; }

  /// Cell identity number c = m + (n - 1) L_x (Sec. 2.1), 1-based.
  int cell_id(const Cell& c) const { return c.m + (c.n - 1) * lx_; }
  /// 0-based storage index of a cell (cell_id - 1).
  int index(const Cell& c) const { return (c.m - 1) + (c.n - 1) * lx_; }
  Cell cell_at(int index) const { return {index % lx_ + 1, index / lx_ + 1}; }

  /// Centre mu_c of a cell; the region is centred on the origin.
  Vec2 centre(const Cell& c) const;
  /// Cell containing a point (clamped to the region).
  Cell cell_of(Vec2 p) const;

  /// Kinematics (1): cell increments (In[v dt cos psi / dx], In[v dt sin psi / dy]).
  std::array<int, 2> step_increment(Heading h) const { return increments_[h]; }
  /// Next state under kinematics (1) after applying a turn; may leave the region.
  Pose advance(const Pose& p, Turn t) const;

  /// FoV (6): cells c with ||mu_c - mu_i|| <= R_s, inside the region.
  template <class F> void for_each_fov_cell(const Cell& at, F&& f) const {
    for (const auto& off : fov_offsets_) {
      const Cell c{at.m + off[0], at.n + off[1]};
      if (contains(c)) f(index(c));
    }
  }
  std::vector<int> fov(const Cell& at) const;
  std::size_t fov_size() const { return fov_offsets_.size(); }

  /// A state is viable if an endless in-region path starts from it. Corners and edges
  /// have states (heading out) from which every turn leaves the region; the planner
  /// and the autopilot never enter a non-viable state, so UAVs never leave the region.
  bool viable(const Pose& p) const { return contains(p.cell) && viable_[state_index(p)] != 0; }

 private:
  int state_index(const Pose& p) const { return index(p.cell) * kHeadings + p.heading; }
  void compute_viability();

  int lx_, ly_;
  double size_;
  std::array<std::array<int, 2>, kHeadings> increments_{};
  std::vector<std::array<int, 2>> fov_offsets_;
  std::vector<std::uint8_t> viable_;
};

}  // namespace swarm
