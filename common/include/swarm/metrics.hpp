// Mission metrics of Sec. 5: revisited rate (32), global average uncertainty (33),
// aggregated coverage (34), uncertainty deviation (35) and the minimum pairwise distance.
#pragma once

#include <span>
#include <vector>

#include "swarm/grid.hpp"

namespace swarm {

/// (32): mean over agents of theta_i / epsilon_i (0 where epsilon_i = 0), in [0, 1].
struct RevisitCounts {
  unsigned needed;  ///< epsilon_{i,k}
  unsigned now;     ///< theta_{i,k}
};
double global_revisited_rate(std::span<const RevisitCounts> per_agent);

/// (33): mean of eta_{i,c,k} over agents and cells. `eta[i]` is agent i's map.
double global_average_uncertainty(const std::vector<std::vector<double>>& eta);

/// (34): cells searched at least once by at least one UAV, as a fraction.
double aggregated_coverage(std::span<const std::uint8_t> covered);

/// (35) with the per-cell team mean eta_bar_{c,k}: (1/(N L)) sum_i sum_c |eta_icl - eta_bar_c|.
/// The printed (35) subtracts the scalar (33), which measures spread over cells, not
/// disagreement between UAVs: it is nonzero even when all maps are identical.
double uncertainty_deviation(const std::vector<std::vector<double>>& eta);
/// (35) as printed, with the scalar global average, for comparison.
double uncertainty_deviation_literal(const std::vector<std::vector<double>>& eta);
/// Both forms of (35) in one pass over the maps, given `mean` = (33) of the same maps:
/// the same values, bit for bit, as the two functions above (each sum keeps its order).
struct UncertaintyDeviations {
  double per_cell;  ///< uncertainty_deviation
  double literal;   ///< uncertainty_deviation_literal
};
UncertaintyDeviations uncertainty_deviations(const std::vector<std::vector<double>>& eta, double mean);

/// Minimum distance between any two UAVs (infinity with fewer than two).
double min_pairwise_distance(std::span<const Vec2> positions);

}  // namespace swarm
