// Unit tests of the mission metrics (32)-(35) and the minimum pairwise distance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "swarm/metrics.hpp"

namespace swarm {
namespace {

using Maps = std::vector<std::vector<double>>;

TEST(RevisitedRate32, MeanOfRatiosWithZeroWhereNothingIsNeeded) {
  // (1/4 + 0 (epsilon = 0) + 2/2) / 3 = 1.25 / 3 = 0.41666...
  const std::vector<RevisitCounts> r = {{4, 1}, {0, 0}, {2, 2}};
  EXPECT_NEAR(global_revisited_rate(r), 1.25 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(global_revisited_rate(std::vector<RevisitCounts>{{10, 5}}), 0.5);
  EXPECT_DOUBLE_EQ(global_revisited_rate(std::vector<RevisitCounts>{}), 0.0);
  EXPECT_DOUBLE_EQ(global_revisited_rate(std::vector<RevisitCounts>{{0, 0}, {0, 0}}), 0.0);
}

TEST(AverageUncertainty33, MeanOverAgentsAndCells) {
  // (1 + 0.5 + 0.25 + 0.25) / (2 agents * 2 cells) = 2 / 4 = 0.5
  EXPECT_DOUBLE_EQ(global_average_uncertainty(Maps{{1.0, 0.5}, {0.25, 0.25}}), 0.5);
  // One agent, three cells: (1 + 1 + 0.1) / 3 = 0.7
  EXPECT_NEAR(global_average_uncertainty(Maps{{1.0, 1.0, 0.1}}), 0.7, 1e-15);
  EXPECT_DOUBLE_EQ(global_average_uncertainty(Maps{}), 0.0);
}

TEST(Coverage34, FractionOfCellsSeen) {
  // 3 of 5 cells covered (any nonzero flag counts): 0.6
  const std::vector<std::uint8_t> covered = {1, 0, 0, 2, 1};
  EXPECT_NEAR(aggregated_coverage(covered), 0.6, 1e-15);
  EXPECT_DOUBLE_EQ(aggregated_coverage(std::vector<std::uint8_t>(4, 0)), 0.0);
  EXPECT_DOUBLE_EQ(aggregated_coverage(std::vector<std::uint8_t>(4, 1)), 1.0);
  EXPECT_DOUBLE_EQ(aggregated_coverage(std::vector<std::uint8_t>{}), 0.0);
}

TEST(Deviation35, ZeroForIdenticalMapsWhileTheLiteralFormIsNot) {
  const Maps same = {{1.0, 0.5}, {1.0, 0.5}};
  // Per-cell means 1 and 0.5: every |eta - mean| = 0.
  EXPECT_DOUBLE_EQ(uncertainty_deviation(same), 0.0);
  // Literal (35): scalar mean (33) = 3/4 = 0.75; |1-0.75| + |0.5-0.75| per map = 0.5;
  // two maps: 1.0 / (2*2) = 0.25, although the UAVs agree perfectly.
  EXPECT_DOUBLE_EQ(uncertainty_deviation_literal(same), 0.25);
}

TEST(Deviation35, HandValuesForDisagreeingMaps) {
  const Maps m = {{1.0, 0.5}, {0.5, 0.5}};
  // Per-cell means: c0 0.75, c1 0.5. Sum |.| = 0.25 + 0 + 0.25 + 0 = 0.5; / 4 = 0.125.
  EXPECT_DOUBLE_EQ(uncertainty_deviation(m), 0.125);
  // Literal: mean (1 + 0.5 + 0.5 + 0.5) / 4 = 0.625; sum = 0.375 + 3 * 0.125 = 0.75; / 4 = 0.1875.
  EXPECT_DOUBLE_EQ(uncertainty_deviation_literal(m), 0.1875);
}

TEST(Deviation35, ThreeAgents) {
  // One cell, maps 0, 0.3, 0.9: mean 0.4; |.| = 0.4 + 0.1 + 0.5 = 1.0; / 3 = 0.3333.
  EXPECT_NEAR(uncertainty_deviation(Maps{{0.0}, {0.3}, {0.9}}), 1.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(uncertainty_deviation(Maps{}), 0.0);
  EXPECT_DOUBLE_EQ(uncertainty_deviation(Maps{{0.7, 0.2}}), 0.0);  // a single UAV agrees with itself
}

TEST(MinPairwiseDistance, Cases) {
  const std::vector<Vec2> p = {{0, 0}, {3, 4}, {10, 0}};  // distances 5, 10, sqrt(49+16) = 8.06
  EXPECT_DOUBLE_EQ(min_pairwise_distance(p), 5.0);
  EXPECT_EQ(min_pairwise_distance(std::vector<Vec2>{{1, 1}}), std::numeric_limits<double>::infinity());
  EXPECT_EQ(min_pairwise_distance(std::vector<Vec2>{}), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(min_pairwise_distance(std::vector<Vec2>{{-620, -980}, {-220, -980}}), 400.0);
}

}  // namespace
}  // namespace swarm
