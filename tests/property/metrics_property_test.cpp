// Property test of the one-pass uncertainty deviations (35): the bits of the plain sums,
// so that metrics.csv does not change with the pass (tests/unit/metrics_test.cpp has the
// hand-computed values).
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <vector>

#include "gen_util.hpp"
#include "swarm/metrics.hpp"

namespace swarm {
namespace {

// A reference in the plain order of each sum of (35), written here.
UncertaintyDeviations plain_sums(const std::vector<std::vector<double>>& eta, double mean) {
  const std::size_t agents = eta.size(), cells = eta.front().size();
  double per_cell = 0, literal = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    double m = 0;
    for (const auto& map : eta) m += map[c];
    m /= static_cast<double>(agents);
    for (const auto& map : eta) per_cell += std::abs(map[c] - m);
  }
  for (const auto& map : eta)
    for (double e : map) literal += std::abs(e - mean);
  const double terms = static_cast<double>(agents) * static_cast<double>(cells);
  return {per_cell / terms, literal / terms};
}

RC_GTEST_PROP(Deviation35Property, OnePassGivesTheBitsOfThePlainSums, ()) {
  const int agents = *rc::gen::inRange(1, 10), cells = *rc::gen::inRange(1, 41);
  std::vector<std::vector<double>> eta(agents, std::vector<double>(cells));
  for (auto& map : eta)
    for (auto& e : map) e = *rc::gen::inRange(0, 4) == 0 ? 1.0 : proptest::uniform(0.0, 1.0);  // ties with the prior
  const double mean = global_average_uncertainty(eta);
  const UncertaintyDeviations d = uncertainty_deviations(eta, mean), ref = plain_sums(eta, mean);
  RC_ASSERT(d.per_cell == ref.per_cell);
  RC_ASSERT(d.literal == ref.literal);
  RC_ASSERT(uncertainty_deviation(eta) == ref.per_cell);
  RC_ASSERT(uncertainty_deviation_literal(eta) == ref.literal);
}

}  // namespace
}  // namespace swarm
