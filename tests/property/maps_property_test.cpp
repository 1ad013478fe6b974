// Property tests of the cognitive map (DESIGN.md sec. 7): fusion rows sum to 1 and
// preserve the team average on a connected symmetric graph; Q stays in [-Q_max, Q_max];
// eta in (0, 1]; pheromone >= 0 and mass-conserving when E_s = 0 and nothing is released.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <set>
#include <span>
#include <vector>

#include "gen_util.hpp"
#include "swarm/grid.hpp"
#include "swarm/maps.hpp"

namespace swarm {
namespace {

using proptest::uniform;

RC_GTEST_PROP(FusionProperty, ConsensusRowsSumToOne, ()) {
  const int n = *rc::gen::inRange(1, 65);
  const int k = *rc::gen::inRange(0, n);  // 0 <= |N_i| < N
  const auto w = consensus_weights(k, n);
  RC_ASSERT(w.self >= 0.0);
  RC_ASSERT(w.neighbour > 0.0);
  RC_ASSERT(std::abs(w.self + k * w.neighbour - 1.0) <= 1e-12);
}

// Random connected undirected graph on n nodes: a random spanning tree plus random extra
// edges. adj[i] is the neighbour set of i.
std::vector<std::set<int>> connected_graph(int n) {
  std::vector<std::set<int>> adj(n);
  for (int i = 1; i < n; ++i) {
    const int parent = *rc::gen::inRange(0, i);
    adj[i].insert(parent);
    adj[parent].insert(i);
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (*rc::gen::inRange(0, 4) == 0) {  // ~1 in 4 extra
        adj[i].insert(j);
        adj[j].insert(i);
      }
  return adj;
}

RC_GTEST_PROP(FusionProperty, PreservesTeamAverageOnConnectedSymmetricGraph, ()) {
  const int n = *rc::gen::inRange(2, 11);
  const int cells = *rc::gen::inRange(1, 17);
  const auto adj = connected_graph(n);
  // H in [-3, 3]: every fused value is a convex combination, so no clamp at Q_max = 6.
  std::vector<std::vector<float>> h(n, std::vector<float>(cells));
  for (auto& row : h)
    for (auto& v : row) v = static_cast<float>(*rc::gen::inRange(-3000, 3001) / 1000.0);
  std::vector<std::vector<double>> q(n, std::vector<double>(cells));
  for (int i = 0; i < n; ++i) {
    std::vector<std::span<const float>> nb;
    for (int j : adj[i]) nb.emplace_back(h[j]);
    fuse_consensus(h[i], nb, n, 6.0, q[i]);
  }
  // W is symmetric with rows summing to 1, so its columns sum to 1 too:
  // sum_i Q_i = sum_i (1 - |N_i|/N) H_i + sum_i sum_{j in N_i} H_j / N = sum_j H_j.
  for (int c = 0; c < cells; ++c) {
    double sum_h = 0, sum_q = 0, scale = 0;
    for (int i = 0; i < n; ++i) {
      sum_h += h[i][c];
      sum_q += q[i][c];
      scale += std::abs(h[i][c]);
      RC_ASSERT(std::abs(q[i][c]) < 6.0);  // no clamping happened
    }
    RC_ASSERT(std::abs(sum_q - sum_h) <= 1e-9 * (1.0 + scale));
  }
}

RC_GTEST_PROP(FusionProperty, IteratedFusionConvergesToTheTeamAverage, ()) {
  // Theorem 3's consensus part: with no new observations, repeated (13) on a connected
  // graph drives every map to the average (a connected graph with self weights > 0 gives
  // a primitive doubly stochastic W).
  const int n = *rc::gen::inRange(2, 7);
  const auto adj = connected_graph(n);
  std::vector<double> x(n);
  for (auto& v : x) v = *rc::gen::inRange(-2000, 2001) / 1000.0;
  const double mean = std::accumulate(x.begin(), x.end(), 0.0) / n;
  for (int it = 0; it < 2000; ++it) {
    std::vector<float> hf(x.begin(), x.end());
    std::vector<double> next(n);
    for (int i = 0; i < n; ++i) {
      std::vector<std::span<const float>> nb;
      for (int j : adj[i]) nb.emplace_back(&hf[j], 1);
      fuse_consensus(std::span<const float>(&hf[i], 1), nb, n, 6.0, std::span<double>(&next[i], 1));
    }
    x = next;
  }
  for (double v : x) RC_ASSERT(std::abs(v - mean) <= 1e-4);  // float transport limits precision
}

RC_GTEST_PROP(MapBoundsProperty, ApplyObservationsKeepsQWithinQmax, ()) {
  const int cells = *rc::gen::inRange(1, 31);
  const double q_max = uniform(0.5, 20.0);
  const double p_d = uniform(0.51, 0.99);
  const double p_f = uniform(0.01, 0.49);
  std::vector<double> h(cells);
  for (auto& v : h) v = uniform(-q_max, q_max);
  const int steps = *rc::gen::inRange(1, 20);
  for (int s = 0; s < steps; ++s) {
    std::vector<Observation> obs;
    const int count = *rc::gen::inRange(0, cells + 1);
    for (int i = 0; i < count; ++i) obs.push_back({*rc::gen::inRange(0, cells), *rc::gen::arbitrary<bool>()});
    apply_observations(h, obs, p_d, p_f, q_max);
    for (double v : h) RC_ASSERT(v >= -q_max && v <= q_max);
  }
}

RC_GTEST_PROP(MapBoundsProperty, FuseConsensusKeepsQWithinQmax, ()) {
  const int n = *rc::gen::inRange(1, 9);
  const int k = *rc::gen::inRange(0, n);
  const int cells = *rc::gen::inRange(1, 12);
  const double q_max = uniform(0.5, 20.0);
  // Inputs up to 3 Q_max in magnitude (more than (12) can produce) to exercise the clamp.
  auto random_map = [&] {
    std::vector<float> v(cells);
    for (auto& x : v) x = static_cast<float>(uniform(-3 * q_max, 3 * q_max));
    return v;
  };
  const auto own = random_map();
  std::vector<std::vector<float>> nbs;
  for (int j = 0; j < k; ++j) nbs.push_back(random_map());
  std::vector<std::span<const float>> spans(nbs.begin(), nbs.end());
  std::vector<double> q(cells);
  fuse_consensus(own, spans, n, q_max, q);
  for (double v : q) RC_ASSERT(v >= -q_max && v <= q_max);
}

RC_GTEST_PROP(MapBoundsProperty, UncertaintyInZeroOne, ()) {
  // K_eta * Q_max <= 500 keeps exp(-K |Q|) >= e^-500 > 0 in double.
  const double q_max = uniform(0.1, 50.0);
  const double k_eta = uniform(0.01, 10.0);
  const double q = uniform(-q_max, q_max);
  const double eta = uncertainty(q, k_eta);
  RC_ASSERT(eta > 0.0);
  RC_ASSERT(eta <= 1.0);
  RC_ASSERT(eta == uncertainty(-q, k_eta));
  // Decreasing in |Q|: more evidence, less uncertainty.
  RC_ASSERT(uncertainty(std::abs(q) + 0.5, k_eta) < eta);
}

struct RandomField {
  int lx, ly;
  std::vector<double> s;
};

RandomField random_field() {
  const int lx = *rc::gen::inRange(1, 13);
  const int ly = *rc::gen::inRange(1, 13);
  RandomField f{lx, ly, std::vector<double>(static_cast<std::size_t>(lx * ly))};
  for (auto& v : f.s) v = *rc::gen::inRange(0, 4) == 0 ? 0.0 : uniform(0.0, 100.0);  // some exact zeros
  return f;
}

// G_s, E_s, d_s of (18)-(19) drawn over their valid ranges.
struct PheromoneRates {
  double g_s = uniform(0.01, 0.99);
  double e_s = uniform(0.0, 0.99);
  double d_s = uniform(0.0, 10.0);
};

RC_GTEST_PROP(PheromoneProperty, StaysNonNegative, ()) {
  auto f = random_field();
  const Grid grid(f.lx, f.ly, 40.0, 400.0, 0.1, 60.0);
  PheromoneField field(grid);
  const auto [g_s, e_s, d_s] = PheromoneRates{};
  const int steps = *rc::gen::inRange(1, 6);
  for (int k = 0; k < steps; ++k) {
    std::vector<std::uint8_t> release(f.s.size());
    for (auto& r : release) r = *rc::gen::inRange(0, 2);
    field.step(f.s, release, g_s, e_s, d_s);
    for (double v : f.s) RC_ASSERT(std::isfinite(v) && v >= 0.0);
  }
}

RC_GTEST_PROP(PheromoneProperty, MassConservedWithoutEvaporationOrRelease, ()) {
  auto f = random_field();
  // A lone cell has no neighbour to give its G_s share to: (18) loses it there.
  RC_PRE(f.lx * f.ly >= 2);
  const Grid grid(f.lx, f.ly, 40.0, 400.0, 0.1, 60.0);
  PheromoneField field(grid);
  const double g_s = uniform(0.01, 0.99);
  const double before = std::accumulate(f.s.begin(), f.s.end(), 0.0);
  const std::vector<std::uint8_t> none(f.s.size(), 0);
  const int steps = *rc::gen::inRange(1, 6);
  for (int k = 0; k < steps; ++k) field.step(f.s, none, g_s, 0.0, uniform(0.0, 10.0));
  const double after = std::accumulate(f.s.begin(), f.s.end(), 0.0);
  RC_ASSERT(std::abs(after - before) <= 1e-9 * std::max(before, 1e-300));
}

RC_GTEST_PROP(PheromoneProperty, ReleaseAddsExactlyDsPerSwitchWithoutEvaporation, ()) {
  // With E_s = 0 the total grows by d_s per open switch (propagation only moves mass).
  auto f = random_field();
  RC_PRE(f.lx * f.ly >= 2);  // a lone cell loses its G_s share, see above
  const Grid grid(f.lx, f.ly, 40.0, 400.0, 0.1, 60.0);
  PheromoneField field(grid);
  const double d_s = uniform(0.0, 10.0);
  std::vector<std::uint8_t> release(f.s.size());
  int open = 0;
  for (auto& r : release) open += (r = static_cast<std::uint8_t>(*rc::gen::inRange(0, 2)));
  const double before = std::accumulate(f.s.begin(), f.s.end(), 0.0);
  field.step(f.s, release, uniform(0.01, 0.99), 0.0, d_s);
  const double after = std::accumulate(f.s.begin(), f.s.end(), 0.0);
  RC_ASSERT(std::abs(after - (before + open * d_s)) <= 1e-9 * std::max(before + open * d_s, 1.0));
}

// (18)-(19) written out cell by cell with bounds checks, as the paper states them: the
// optimised PheromoneField::step must give the same doubles, bit for bit.
std::vector<double> pheromone_reference(int lx, int ly, std::vector<double> s, const std::vector<std::uint8_t>& release,
                                        double g_s, double e_s, double d_s) {
  std::vector<double> give(s.size());
  for (int n = 0; n < ly; ++n)
    for (int m = 0; m < lx; ++m) {
      const int c = m + n * lx;
      const int neighbours = (1 + (m > 0) + (m < lx - 1)) * (1 + (n > 0) + (n < ly - 1)) - 1;
      s[c] += release[c] ? d_s : 0.0;
      give[c] = neighbours == 0 ? 0.0 : g_s * s[c] / neighbours;
    }
  std::vector<double> out(s.size());
  for (int n = 0; n < ly; ++n)
    for (int m = 0; m < lx; ++m) {
      double g = 0;
      for (int nn = std::max(n - 1, 0); nn <= std::min(n + 1, ly - 1); ++nn)
        for (int mm = std::max(m - 1, 0); mm <= std::min(m + 1, lx - 1); ++mm) g += give[mm + nn * lx];
      const int c = m + n * lx;
      g -= give[c];
      out[c] = (1 - e_s) * ((1 - g_s) * s[c] + g);
    }
  return out;
}

RC_GTEST_PROP(PheromoneProperty, EqualsTheCellByCellReferenceExactly, ()) {
  auto f = random_field();
  const Grid grid(f.lx, f.ly, 40.0, 400.0, 0.1, 60.0);
  PheromoneField field(grid);
  const auto [g_s, e_s, d_s] = PheromoneRates{};
  std::vector<std::uint8_t> release(f.s.size());
  for (auto& r : release) r = *rc::gen::inRange(0, 2);
  const auto expected = pheromone_reference(f.lx, f.ly, f.s, release, g_s, e_s, d_s);
  field.step(f.s, release, g_s, e_s, d_s);
  for (std::size_t c = 0; c < expected.size(); ++c) RC_ASSERT(f.s[c] == expected[c]);
}

}  // namespace
}  // namespace swarm
