#include "swarm/maps.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarm {

double bayes_update(double p_prev, bool detected, double p_detect, double p_false) {
  const double like_target = detected ? p_detect : 1 - p_detect;
  const double like_empty = detected ? p_false : 1 - p_false;
  return like_target * p_prev / (like_target * p_prev + like_empty * (1 - p_prev));
}

double log_odds(double p) { return std::log(1 / p - 1); }

double probability_from_log_odds(double q) { return 1 / (1 + std::exp(q)); }

double observation_increment(bool detected, double p_detect, double p_false) {
  return detected ? std::log(p_false / p_detect) : std::log((1 - p_false) / (1 - p_detect));
}

void apply_observations(std::span<double> h, std::span<const Observation> obs, double p_detect, double p_false,
                        double q_max) {
  const double v_hit = observation_increment(true, p_detect, p_false);
  const double v_miss = observation_increment(false, p_detect, p_false);
  for (const auto& o : obs) {
    double& q = h[static_cast<std::size_t>(o.cell_index)];
    q = clamp_log_odds(q + (o.detected ? v_hit : v_miss), q_max);
  }
}

FusionWeights consensus_weights(int neighbour_count, int team_size) {
  if (team_size < 1 || neighbour_count < 0 || neighbour_count >= team_size)
    throw std::invalid_argument("consensus_weights: need 0 <= |N_i| < N");
  const double w = 1.0 / team_size;
  return {1.0 - neighbour_count * w, w};
}

void fuse_consensus(std::span<const float> own_h, const std::vector<std::span<const float>>& neighbour_h,
                    int team_size, double q_max, std::span<double> q_out) {
  const auto w = consensus_weights(static_cast<int>(neighbour_h.size()), team_size);
  const std::size_t n = q_out.size();
  // In tiles of cells, so that a tile of Q stays in the L1 cache while every neighbour's
  // map is added to it (a 100 x 100 Q is 80 KB); each cell's sum in the same order.
  constexpr std::size_t kTile = 1024;
  for (std::size_t begin = 0; begin < n; begin += kTile) {
    const std::size_t end = std::min(n, begin + kTile);
    for (std::size_t c = begin; c < end; ++c) q_out[c] = w.self * own_h[c];
    for (const auto& hj : neighbour_h)
      for (std::size_t c = begin; c < end; ++c) q_out[c] += w.neighbour * hj[c];
    for (std::size_t c = begin; c < end; ++c) q_out[c] = clamp_log_odds(q_out[c], q_max);
  }
}

void fuse_evidence(std::span<const float> own_h, std::span<const Observation> own_obs,
                   const std::vector<std::span<const float>>& neighbour_h,
                   const std::vector<std::span<const Observation>>& neighbour_obs, int team_size, double p_detect,
                   double p_false, double q_max, std::span<double> q_out,
                   const std::vector<std::span<const Observation>>& unmapped_obs) {
  if (neighbour_h.size() != neighbour_obs.size()) throw std::invalid_argument("fuse_evidence: one obs list per map");
  const auto w = consensus_weights(static_cast<int>(neighbour_h.size()), team_size);
  const std::size_t n = q_out.size();
  for (std::size_t c = 0; c < n; ++c) q_out[c] = w.self * own_h[c];
  for (const auto& hj : neighbour_h)
    for (std::size_t c = 0; c < n; ++c) q_out[c] += w.neighbour * hj[c];
  // sum_j w_ij (H_j - v_j) + sum_j v_j = sum_j w_ij H_j + sum_j (1 - w_ij) v_j
  const auto add = [&](std::span<const Observation> obs, double weight) {
    for (const auto& o : obs)
      q_out[static_cast<std::size_t>(o.cell_index)] +=
          (1 - weight) * observation_increment(o.detected, p_detect, p_false);
  };
  add(own_obs, w.self);
  for (const auto& obs : neighbour_obs) add(obs, w.neighbour);
  for (const auto& obs : unmapped_obs) add(obs, 0.0);
  for (std::size_t c = 0; c < n; ++c) q_out[c] = clamp_log_odds(q_out[c], q_max);
}

double uncertainty(double q, double k_eta) { return std::exp(-k_eta * std::abs(q)); }

double expected_increment_target(double p_detect, double p_false) {
  return p_detect * std::log(p_false / p_detect) + (1 - p_detect) * std::log((1 - p_false) / (1 - p_detect));
}

double expected_increment_empty(double p_detect, double p_false) {
  return p_false * std::log(p_false / p_detect) + (1 - p_false) * std::log((1 - p_false) / (1 - p_detect));
}

double min_observations_target(double p0, double p_max, double p_detect, double p_false) {
  return std::log(p0 * (1 - p_max) / (p_max * (1 - p0))) / expected_increment_target(p_detect, p_false);
}

double min_observations_empty(double p0, double p_min, double p_detect, double p_false) {
  return std::log(p0 * (1 - p_min) / (p_min * (1 - p0))) / expected_increment_empty(p_detect, p_false);
}

PheromoneField::PheromoneField(const Grid& grid) : lx_(grid.cells_x()), ly_(grid.cells_y()) {
  count_.resize(static_cast<std::size_t>(lx_) * ly_);
  scratch_.resize(count_.size());
  for (int n = 0; n < ly_; ++n)
    for (int m = 0; m < lx_; ++m) {
      const int wx = 1 + (m > 0) + (m < lx_ - 1);
      const int wy = 1 + (n > 0) + (n < ly_ - 1);
      count_[m + n * lx_] = static_cast<std::uint8_t>(wx * wy - 1);
    }
}

void PheromoneField::step(std::span<double> s, std::span<const std::uint8_t> release, double g_s, double e_s,
                          double d_s) {
  // r = s(c,k-1) + k(c,k) d_s; each cell gives G_s r / |N(c)| to every neighbour (19).
  const std::size_t n_cells = count_.size();
  for (std::size_t c = 0; c < n_cells; ++c) {
    const double r = s[c] + (release[c] ? d_s : 0.0);
    s[c] = r;
    scratch_[c] = count_[c] == 0 ? 0.0 : g_s * r / count_[c];  // a 1x1 grid has no neighbours
  }
  const double keep = 1 - g_s;
  const double survive = 1 - e_s;
  const double* give = scratch_.data();
  const auto border_cell = [&](int m, int n) {
    const int n0 = std::max(n - 1, 0), n1 = std::min(n + 1, ly_ - 1);
    const int m0 = std::max(m - 1, 0), m1 = std::min(m + 1, lx_ - 1);
    double g = 0;
    for (int nn = n0; nn <= n1; ++nn)
      for (int mm = m0; mm <= m1; ++mm) g += give[mm + nn * lx_];
    const int c = m + n * lx_;
    g -= give[c];  // a cell is not its own neighbour
    s[c] = survive * (keep * s[c] + g);  // (18)
  };
  for (int n = 0; n < ly_; ++n) {
    if (n == 0 || n == ly_ - 1 || lx_ < 3) {
      for (int m = 0; m < lx_; ++m) border_cell(m, n);
      continue;
    }
    border_cell(0, n);
    // Interior: the same sum in the same order as border_cell (results are bit for bit
    // equal), without bounds, so the compiler vectorises across m.
    const double* up = give + (n - 1) * lx_;
    const double* mid = give + n * lx_;
    const double* down = give + (n + 1) * lx_;
    double* out = s.data() + n * lx_;
    for (int m = 1; m < lx_ - 1; ++m) {
      double g = 0;
      g += up[m - 1];
      g += up[m];
      g += up[m + 1];
      g += mid[m - 1];
      g += mid[m];
      g += mid[m + 1];
      g += down[m - 1];
      g += down[m];
      g += down[m + 1];
      g -= mid[m];
      out[m] = survive * (keep * out[m] + g);
    }
    border_cell(lx_ - 1, n);
  }
}

}  // namespace swarm
