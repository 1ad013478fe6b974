#include "swarm/metrics.hpp"

#include <cmath>
#include <limits>

namespace swarm {

double global_revisited_rate(std::span<const RevisitCounts> per_agent) {
  if (per_agent.empty()) return 0;
  double sum = 0;
  for (const auto& r : per_agent) sum += r.needed == 0 ? 0.0 : static_cast<double>(r.now) / r.needed;
  return sum / static_cast<double>(per_agent.size());
}

double global_average_uncertainty(const std::vector<std::vector<double>>& eta) {
  if (eta.empty() || eta.front().empty()) return 0;
  double sum = 0;
  for (const auto& map : eta)
    for (double e : map) sum += e;
  return sum / (static_cast<double>(eta.size()) * static_cast<double>(eta.front().size()));
}

double aggregated_coverage(std::span<const std::uint8_t> covered) {
  if (covered.empty()) return 0;
  std::size_t n = 0;
  for (auto c : covered) n += c != 0;
  return static_cast<double>(n) / static_cast<double>(covered.size());
}

double uncertainty_deviation(const std::vector<std::vector<double>>& eta) {
  return uncertainty_deviations(eta, global_average_uncertainty(eta)).per_cell;
}

double uncertainty_deviation_literal(const std::vector<std::vector<double>>& eta) {
  return uncertainty_deviations(eta, global_average_uncertainty(eta)).literal;
}

UncertaintyDeviations uncertainty_deviations(const std::vector<std::vector<double>>& eta, double mean) {
  if (eta.empty() || eta.front().empty()) return {0, 0};
  const std::size_t cells = eta.front().size(), maps = eta.size();
  const double agents = static_cast<double>(maps);
  double per_cell = 0, literal = 0;
  // The per-cell sum runs cell by cell, the literal one map by map (its position: lm, lc);
  // one loop steps both, so that their two chains of additions overlap.
  std::size_t lm = 0, lc = 0;
  const double* literal_map = eta[0].data();
  for (std::size_t c = 0; c < cells; ++c) {
    double cell_mean = 0;
    for (const auto& map : eta) cell_mean += map[c];
    cell_mean /= agents;
    for (const auto& map : eta) {
      per_cell += std::abs(map[c] - cell_mean);
      literal += std::abs(literal_map[lc] - mean);
      if (++lc == cells) {
        lc = 0;
        if (++lm < maps) literal_map = eta[lm].data();
      }
    }
  }
  const double terms = agents * static_cast<double>(cells);
  return {per_cell / terms, literal / terms};
}

double min_pairwise_distance(std::span<const Vec2> positions) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < positions.size(); ++i)
    for (std::size_t j = i + 1; j < positions.size(); ++j)
      best = std::min(best, std::hypot(positions[i].x - positions[j].x, positions[i].y - positions[j].y));
  return best;
}

}  // namespace swarm
