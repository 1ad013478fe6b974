// The cognitive map (Sec. 3): target probability map in log-odds (7)-(9), fusion
// (12)-(13), uncertainty map (15), digital pheromone map (18)-(19) with the
// controllable revisit switch (Cases 1 and 2), and Theorem 2's observation bounds.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "swarm/config.hpp"
#include "swarm/grid.hpp"

namespace swarm {

/// Bayesian update of the target probability (7) for one observation inside the FoV.
double bayes_update(double p_prev, bool detected, double p_detect, double p_false);

/// Nonlinear transformation (8): Q = ln(1/p - 1). Q < 0 means "target more likely".
double log_odds(double p);
/// Inverse of (8): p = 1 / (1 + e^Q).
double probability_from_log_odds(double q);

/// Observation increment v_{i,c,k} of (9) for a cell inside the FoV.
double observation_increment(bool detected, double p_detect, double p_false);

/// Clamp of Sec. 3.1.2: Q in [-Q_max, Q_max] against overflow.
inline double clamp_log_odds(double q, double q_max) { return q < -q_max ? -q_max : (q > q_max ? q_max : q); }

/// (12): H_{i,c,k} = Q_{i,c,k-1} + v_{i,c,k}, for the observed cells; Q is copied to H
/// first by the caller. Clamped to [-Q_max, Q_max].
struct Observation {
  std::uint32_t cell_index;  ///< 0-based (cell id - 1)
  bool detected;             ///< Z_{i,c,k}
};
void apply_observations(std::span<double> h, std::span<const Observation> obs, double p_detect, double p_false,
                        double q_max);

/// Consensus weights of (13): w_ii = 1 - |N_i|/N, w_ij = 1/N for j in N_i.
/// N is the team size from the mission, also while agents are lost, so rows sum to 1.
struct FusionWeights {
  double self;
  double neighbour;
};
FusionWeights consensus_weights(int neighbour_count, int team_size);

/// (13): Q_i = w_ii H_i + sum_{j in N_i} w_ij H_j, clamped to [-Q_max, Q_max].
void fuse_consensus(std::span<const float> own_h, const std::vector<std::span<const float>>& neighbour_h,
                    int team_size, double q_max, std::span<double> q_out);

/// Evidence-preserving fusion (ours; `maps.fusion: evidence`). (13) averages the H_j, so on
/// a fully connected team each observation moves every map by only v/N (Theorem 3).
/// Here the prior parts Q_j = H_j - v_j are averaged with the weights of (13) and the
/// increments v_j of this step, of A_i and of each neighbour, are added in full:
///   Q_i = sum_j w_ij (H_j - v_j) + sum_j v_j   (j over A_i and N_i).
/// A convex combination of maps keeps each observation's weight <= 1 in every map, so
/// nothing is counted twice; on a fully connected team this is centralised Bayes (9).
/// `own_obs` / `neighbour_obs` are the observations behind own_h / neighbour_h.
/// `unmapped_obs`: observations of neighbours whose map is not fused this step (an
/// observations-only share, a stale delta copy: docs/CONFIG.md "Share encodings"); they
/// enter with w_ij = 0 for the missing prior part, i.e. their increments in full, and the
/// weights of (13) count only the fused maps. With no neighbour map at all this is
/// Q_i = H_i + sum_j v_j.
void fuse_evidence(std::span<const float> own_h, std::span<const Observation> own_obs,
                   const std::vector<std::span<const float>>& neighbour_h,
                   const std::vector<std::span<const Observation>>& neighbour_obs, int team_size, double p_detect,
                   double p_false, double q_max, std::span<double> q_out,
                   const std::vector<std::span<const Observation>>& unmapped_obs = {});

/// Uncertainty (15): eta = exp(-K_eta |Q|), in (0, 1].
double uncertainty(double q, double k_eta);

/// Theorem 1 limits of Q/m: expected increment per observation of a target cell
/// (a < 0) and of an empty cell (> 0).
double expected_increment_target(double p_detect, double p_false);
double expected_increment_empty(double p_detect, double p_false);

/// Theorem 2 (10): minimum average number of observations to reach p >= p_max in a
/// target cell, from prior p0. (11): to reach p <= p_min in an empty cell.
double min_observations_target(double p0, double p_max, double p_detect, double p_false);
double min_observations_empty(double p0, double p_min, double p_detect, double p_false);

/// The confirmation thresholds p >= p_max (presence) and p <= p_min (absence), decided on
/// Q (8) with a tolerance: Q <= ln(1/p_max - 1) + kThresholdTolerance, resp.
/// Q >= ln(1/p_min - 1) - kThresholdTolerance. Without it, a threshold that sits exactly
/// on a sum of increments is decided by float rounding: with p_d/p_f = 3 and p_max = 0.9,
/// two full-weight hits (or eight at weight 1/4) give Q = 2 ln(1/3) = ln(1/9) in exact
/// arithmetic, and f32(2 ln 1/3) lies just below the double ln(1/9). 1e-4 is ~100 times
/// the float rounding of |Q| <= Q_max = 6 accumulated over many fusions, and far below
/// any increment v/N of a realistic sensor, so it only decides ties; in p it is ~1e-5.
/// Used by the world's confirmation events and by revisit Cases 1 and 2: one rule.
inline constexpr double kThresholdTolerance = 1e-4;
class ConfirmationThresholds {
 public:
  ConfirmationThresholds(double p_max, double p_min)
      : q_presence_(log_odds(p_max) + kThresholdTolerance), q_absence_(log_odds(p_min) - kThresholdTolerance) {}
  /// p >= p_max (within the tolerance): the cell is confirmed to hold a target.
  bool present(double q) const { return q <= q_presence_; }
  /// p <= p_min (within the tolerance): the cell is confirmed empty.
  bool absent(double q) const { return q >= q_absence_; }

 private:
  double q_presence_, q_absence_;
};

/// Revisit Case 1 (Sec. 3.3): 0.5 < p < p_max, i.e. Q < 0 and not confirmed: the team
/// believes in a target but lacks evidence, so the cell releases pheromone.
inline bool revisit_case1(double q, const ConfirmationThresholds& th) { return q < 0 && !th.present(q); }
/// Revisit Case 2: a cell seen before and not revisited for longer than T_0. With scope
/// Uncertain (our default) only cells not yet confirmed (p_min < p < p_max) qualify;
/// All is the literal rule.
inline bool revisit_case2(bool seen_before, double t_now, double t_last_seen, double t0, double q,
                          const ConfirmationThresholds& th, Case2Scope scope) {
  if (!seen_before || t_now - t_last_seen <= t0) return false;
  return scope == Case2Scope::All || (!th.present(q) && !th.absent(q));
}

/// Digital pheromone map evolution (18) with propagation (19) over the 8-neighbourhood
/// N(c). `release` holds k_i(c, k) per cell. Mass-conserving when E_s = 0 and nothing
/// is released: a cell keeps (1 - G_s) of its pheromone and gives G_s / |N(c)| to each
/// neighbour.
class PheromoneField {
 public:
  explicit PheromoneField(const Grid& grid);
  /// s(c,k) = (1-E_s){(1-G_s)[s(c,k-1) + k(c,k) d_s] + g(c,k)} with g from (19).
  void step(std::span<double> s, std::span<const std::uint8_t> release, double g_s, double e_s, double d_s);
  int neighbour_count(int cell_index) const { return count_[cell_index]; }

 private:
  int lx_, ly_;
  std::vector<std::uint8_t> count_;
  std::vector<double> scratch_;
};

}  // namespace swarm
