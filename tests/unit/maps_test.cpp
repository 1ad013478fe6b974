// Unit tests of the cognitive-map equations (Sec. 3 of the paper): (7), (8), (9), the
// clamp of Sec. 3.1.2, (12), (13), (15), Theorem 1's limits, Theorem 2's bounds (10)
// (11) with a Monte Carlo check, and the revisit switches of Sec. 3.3.
//
// Sensor of Scenario 1 throughout unless stated: p_d = 0.9, p_f = 0.3, so
//   v_hit  = ln(p_f / p_d)             = ln(0.3/0.9) = ln(1/3) = -1.0986122886681098
//   v_miss = ln((1 - p_f) / (1 - p_d)) = ln(0.7/0.1) = ln(7)   =  1.9459101090932196
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "swarm/maps.hpp"

namespace swarm {
namespace {

constexpr double kPd = 0.9;
constexpr double kPf = 0.3;
const double kLn3 = std::log(3.0);  // 1.0986122886681098
const double kLn7 = std::log(7.0);  // 1.9459101090932196

// ---------------------------------------------------------------- (7) Bayes update

TEST(BayesUpdate7, DetectionFromUninformedPrior) {
  // p = p_d p / (p_d p + p_f (1 - p)) = 0.45 / (0.45 + 0.15) = 0.75
  EXPECT_DOUBLE_EQ(bayes_update(0.5, true, kPd, kPf), 0.75);
}

TEST(BayesUpdate7, MissFromUninformedPrior) {
  // p = (1-p_d) p / ((1-p_d) p + (1-p_f)(1-p)) = 0.05 / (0.05 + 0.35) = 0.125
  EXPECT_DOUBLE_EQ(bayes_update(0.5, false, kPd, kPf), 0.125);
}

TEST(BayesUpdate7, SecondDetection) {
  // from 0.75: 0.9*0.75 / (0.9*0.75 + 0.3*0.25) = 0.675 / 0.75 = 0.9
  EXPECT_DOUBLE_EQ(bayes_update(0.75, true, kPd, kPf), 0.9);
}

TEST(BayesUpdate7, OtherSensor) {
  // p_d = 0.8, p_f = 0.2, p = 0.2, hit: 0.16 / (0.16 + 0.2*0.8) = 0.16 / 0.32 = 0.5
  EXPECT_DOUBLE_EQ(bayes_update(0.2, true, 0.8, 0.2), 0.5);
}

// ------------------------------------------------------------------- (8) log-odds

TEST(LogOdds8, KnownValues) {
  EXPECT_DOUBLE_EQ(log_odds(0.5), 0.0);                      // ln(1/0.5 - 1) = ln 1 = 0
  EXPECT_NEAR(log_odds(0.2), std::log(4.0), 1e-15);          // ln(5 - 1) = ln 4 = 1.386...
  EXPECT_NEAR(log_odds(0.8), -std::log(4.0), 1e-15);         // ln(1.25 - 1) = ln(1/4)
  EXPECT_NEAR(log_odds(0.9), -std::log(9.0), 1e-14);         // ln(1/9) = -2.1972...
  EXPECT_LT(log_odds(0.6), 0.0);                             // Q < 0: target more likely
}

TEST(LogOdds8, InverseKnownValues) {
  EXPECT_DOUBLE_EQ(probability_from_log_odds(0.0), 0.5);               // 1/(1+1)
  EXPECT_NEAR(probability_from_log_odds(std::log(4.0)), 0.2, 1e-15);   // 1/(1+4)
  EXPECT_NEAR(probability_from_log_odds(-std::log(9.0)), 0.9, 1e-15);  // 1/(1+1/9) = 9/10
}

TEST(LogOdds8, RoundTrip) {
  for (double p : {0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) EXPECT_NEAR(probability_from_log_odds(log_odds(p)), p, 1e-14);
}

// ------------------------------------------------------- (9) observation increment

TEST(ObservationIncrement9, Scenario1Sensor) {
  EXPECT_NEAR(observation_increment(true, kPd, kPf), -kLn3, 1e-15);  // ln(0.3/0.9) = ln(1/3)
  EXPECT_NEAR(observation_increment(false, kPd, kPf), kLn7, 1e-15);  // ln(0.7/0.1) = ln 7
}

TEST(ObservationIncrement9, OtherSensor) {
  // p_d = 0.8, p_f = 0.2: hit ln(0.25) = -ln 4, miss ln(0.8/0.2) = ln 4
  EXPECT_NEAR(observation_increment(true, 0.8, 0.2), -std::log(4.0), 1e-15);
  EXPECT_NEAR(observation_increment(false, 0.8, 0.2), std::log(4.0), 1e-15);
}

// ------------------------------------------------- (7) vs (8)(9): the same update

TEST(BayesVsLogOdds, OneStepAgrees) {
  // Q(0.75) = ln(1/3) = 0 + v_hit; Q(0.125) = ln 7 = 0 + v_miss.
  EXPECT_NEAR(log_odds(bayes_update(0.5, true, kPd, kPf)), observation_increment(true, kPd, kPf), 1e-14);
  EXPECT_NEAR(log_odds(bayes_update(0.5, false, kPd, kPf)), observation_increment(false, kPd, kPf), 1e-14);
}

TEST(BayesVsLogOdds, SequenceAgreesWithHandValue) {
  // Hit, miss, hit, hit from p0 = 0.5: Q = 3 ln(1/3) + ln 7 = ln(7/27), p = 1/(1 + 7/27) = 27/34.
  const bool seq[] = {true, false, true, true};
  double p = 0.5, q = log_odds(0.5);
  for (bool z : seq) {
    p = bayes_update(p, z, kPd, kPf);
    q += observation_increment(z, kPd, kPf);
  }
  EXPECT_NEAR(p, 27.0 / 34.0, 1e-14);  // 0.79411764705882...
  EXPECT_NEAR(q, std::log(7.0 / 27.0), 1e-14);
  EXPECT_NEAR(probability_from_log_odds(q), p, 1e-14);
}

TEST(BayesVsLogOdds, AgreesFromArbitraryPriors) {
  for (double p0 : {0.05, 0.3, 0.62, 0.97})
    for (bool z : {true, false}) {
      const double via7 = bayes_update(p0, z, 0.85, 0.15);
      const double via9 = probability_from_log_odds(log_odds(p0) + observation_increment(z, 0.85, 0.15));
      EXPECT_NEAR(via7, via9, 1e-13) << "p0=" << p0 << " z=" << z;
    }
}

// ---------------------------------------------------------- clamp (Sec. 3.1.2)

TEST(ClampLogOdds, Bounds) {
  EXPECT_DOUBLE_EQ(clamp_log_odds(7.0, 6.0), 6.0);
  EXPECT_DOUBLE_EQ(clamp_log_odds(-7.0, 6.0), -6.0);
  EXPECT_DOUBLE_EQ(clamp_log_odds(3.0, 6.0), 3.0);
  EXPECT_DOUBLE_EQ(clamp_log_odds(-6.0, 6.0), -6.0);
}

// ------------------------------------------------------- (12) apply_observations

TEST(ApplyObservations12, AddsIncrementsAndClamps) {
  std::vector<double> h = {0.0, 0.0, 5.5, -5.5, 1.0};
  const std::vector<Observation> obs = {{0, true}, {1, false}, {2, false}, {3, true}};
  apply_observations(h, obs, kPd, kPf, 6.0);
  EXPECT_NEAR(h[0], -kLn3, 1e-15);  // 0 + ln(1/3) = -1.0986
  EXPECT_NEAR(h[1], kLn7, 1e-15);   // 0 + ln 7 = 1.9459
  EXPECT_DOUBLE_EQ(h[2], 6.0);      // 5.5 + 1.9459 = 7.4459 -> clamped to Q_max = 6
  EXPECT_DOUBLE_EQ(h[3], -6.0);     // -5.5 - 1.0986 = -6.5986 -> clamped to -6
  EXPECT_DOUBLE_EQ(h[4], 1.0);      // not observed: unchanged (v = 0 outside the FoV)
}

TEST(ApplyObservations12, EmptyObservationListChangesNothing) {
  std::vector<double> h = {0.25, -0.5};
  apply_observations(h, std::span<const Observation>{}, kPd, kPf, 6.0);
  EXPECT_DOUBLE_EQ(h[0], 0.25);
  EXPECT_DOUBLE_EQ(h[1], -0.5);
}

// ------------------------------------------------------------------ (13) fusion

TEST(ConsensusWeights13, FourAgentsTwoNeighbours) {
  // w_ii = 1 - 2/4 = 0.5, w_ij = 1/4 = 0.25
  const auto w = consensus_weights(2, 4);
  EXPECT_DOUBLE_EQ(w.self, 0.5);
  EXPECT_DOUBLE_EQ(w.neighbour, 0.25);
}

TEST(ConsensusWeights13, MoreCases) {
  auto w = consensus_weights(0, 4);  // alone: w_ii = 1
  EXPECT_DOUBLE_EQ(w.self, 1.0);
  w = consensus_weights(3, 4);  // fully connected: w_ii = 1 - 3/4 = 0.25 = w_ij
  EXPECT_DOUBLE_EQ(w.self, 0.25);
  EXPECT_DOUBLE_EQ(w.neighbour, 0.25);
  w = consensus_weights(1, 10);  // w_ii = 0.9, w_ij = 0.1
  EXPECT_NEAR(w.self, 0.9, 1e-15);
  EXPECT_NEAR(w.neighbour, 0.1, 1e-15);
  w = consensus_weights(0, 1);  // a team of one
  EXPECT_DOUBLE_EQ(w.self, 1.0);
}

TEST(ConsensusWeights13, RejectsImpossibleNeighbourCounts) {
  EXPECT_THROW(consensus_weights(4, 4), std::invalid_argument);   // |N_i| must be < N
  EXPECT_THROW(consensus_weights(-1, 4), std::invalid_argument);
  EXPECT_THROW(consensus_weights(0, 0), std::invalid_argument);
}

TEST(FuseConsensus13, HandValuesWithClamp) {
  // N = 4, two neighbours: w_ii = 0.5, w_ij = 0.25 (all inputs exact in float).
  const std::vector<float> own = {1.0f, 2.0f, 3.0f, -4.0f};
  const std::vector<float> n1 = {3.0f, 0.0f, -3.0f, -8.0f};
  const std::vector<float> n2 = {5.0f, 4.0f, 100.0f, -12.0f};
  std::vector<double> q(4, 99.0);
  fuse_consensus(own, {std::span<const float>(n1), std::span<const float>(n2)}, 4, 6.0, q);
  EXPECT_DOUBLE_EQ(q[0], 2.5);   // 0.5*1 + 0.25*3 + 0.25*5 = 0.5 + 0.75 + 1.25
  EXPECT_DOUBLE_EQ(q[1], 2.0);   // 0.5*2 + 0 + 0.25*4 = 1 + 1
  EXPECT_DOUBLE_EQ(q[2], 6.0);   // 1.5 - 0.75 + 25 = 25.75 -> clamped to 6
  EXPECT_DOUBLE_EQ(q[3], -6.0);  // -2 - 2 - 3 = -7 -> clamped to -6
}

TEST(FuseConsensus13, NoNeighboursCopiesOwnMap) {
  const std::vector<float> own = {0.5f, -1.25f};
  std::vector<double> q(2, 0.0);
  fuse_consensus(own, {}, 4, 6.0, q);  // w_ii = 1 - 0/4 = 1
  EXPECT_DOUBLE_EQ(q[0], 0.5);
  EXPECT_DOUBLE_EQ(q[1], -1.25);
}

TEST(FuseConsensus13, FullyConnectedGivesTeamAverage) {
  // N = 3, both others in range: every weight 1/3, Q = (3 + 6 + 0) / 3 = 3.
  const std::vector<float> a = {3.0f}, b = {6.0f}, c = {0.0f};
  std::vector<double> q(1);
  fuse_consensus(a, {std::span<const float>(b), std::span<const float>(c)}, 3, 6.0, q);
  EXPECT_NEAR(q[0], 3.0, 1e-15);
}

// ------------------------------------------------------------ (15) uncertainty

TEST(Uncertainty15, KnownValues) {
  EXPECT_DOUBLE_EQ(uncertainty(0.0, 2.1), 1.0);                      // p = 0.5: eta = e^0 = 1
  EXPECT_NEAR(uncertainty(-2.0, 1.0), std::exp(-2.0), 1e-16);        // e^-2 = 0.1353352832
  EXPECT_NEAR(uncertainty(2.0, 1.0), std::exp(-2.0), 1e-16);         // symmetric in Q
  EXPECT_NEAR(uncertainty(std::log(9.0), 0.5), 1.0 / 3.0, 1e-15);    // 9^-0.5 = 1/3
  // Our default K_eta = 2.1 makes eta(p_max = 0.9) = 9^-2.1 = 0.0099103897 ~ 0.01.
  EXPECT_NEAR(uncertainty(log_odds(0.9), 2.1), 0.00991038965136087, 1e-12);
}

// ----------------------------------------------------- Theorem 1 limits of Q/m

TEST(Theorem1, ExpectedIncrementTarget) {
  // a = p_d ln(p_f/p_d) + (1-p_d) ln((1-p_f)/(1-p_d)) = 0.9*(-1.0986123) + 0.1*1.9459101
  //   = -0.9887511 + 0.1945910 = -0.7941600
  EXPECT_NEAR(expected_increment_target(kPd, kPf), -0.9 * kLn3 + 0.1 * kLn7, 1e-15);
  EXPECT_NEAR(expected_increment_target(kPd, kPf), -0.7941600448957675, 1e-12);
  EXPECT_LT(expected_increment_target(kPd, kPf), 0.0);  // Q -> -inf: p -> 1
}

TEST(Theorem1, ExpectedIncrementEmpty) {
  // p_f ln(p_f/p_d) + (1-p_f) ln(...) = 0.3*(-1.0986123) + 0.7*1.9459101 = -0.3295837 + 1.3621371 = 1.0325534
  EXPECT_NEAR(expected_increment_empty(kPd, kPf), -0.3 * kLn3 + 0.7 * kLn7, 1e-15);
  EXPECT_NEAR(expected_increment_empty(kPd, kPf), 1.0325534177382862, 1e-12);
  EXPECT_GT(expected_increment_empty(kPd, kPf), 0.0);  // Q -> +inf: p -> 0
}

TEST(Theorem1, SymmetricSensor) {
  // p_d = 0.8, p_f = 0.2: a = 0.8*(-ln4) + 0.2*ln4 = -0.6 ln 4 = -0.8317766
  EXPECT_NEAR(expected_increment_target(0.8, 0.2), -0.6 * std::log(4.0), 1e-15);
  EXPECT_NEAR(expected_increment_empty(0.8, 0.2), 0.6 * std::log(4.0), 1e-15);  // 0.2*(-ln4) + 0.8 ln4
}

// ------------------------------------------------------- Theorem 2: (10), (11)

TEST(Theorem2, MinObservationsTarget10) {
  // ln[p0 (1-p_max) / (p_max (1-p0))] = ln(0.5*0.1 / (0.9*0.5)) = ln(1/9) = -2.1972246
  // divided by a = -0.7941600: 2.7667277
  EXPECT_NEAR(min_observations_target(0.5, 0.9, kPd, kPf), 2.7667276784550427, 1e-12);
  EXPECT_NEAR(min_observations_target(0.5, 0.9, kPd, kPf), std::log(1.0 / 9.0) / (-0.9 * kLn3 + 0.1 * kLn7), 1e-14);
}

TEST(Theorem2, MinObservationsEmpty11) {
  // ln(0.5*0.9 / (0.1*0.5)) = ln 9 = 2.1972246, divided by 1.0325534: 2.1279525
  EXPECT_NEAR(min_observations_empty(0.5, 0.1, kPd, kPf), 2.1279524522315163, 1e-12);
}

TEST(Theorem2, BetterSensorNeedsFewerObservations) {
  // p_d = 0.8, p_f = 0.2, p0 = 0.5, p_max = 0.9: ln(1/9) / (-0.6 ln 4) = 2.1972246 / 0.8317766 = 2.6416
  EXPECT_NEAR(min_observations_target(0.5, 0.9, 0.8, 0.2), std::log(9.0) / (0.6 * std::log(4.0)), 1e-14);
  EXPECT_LT(min_observations_target(0.5, 0.9, 0.95, 0.05), min_observations_target(0.5, 0.9, kPd, kPf));
}

// Monte Carlo: simulate sequential observations of one cell with the library's own
// update (12) until the confirmation threshold, and compare the mean count with (10)/(11).
// By Wald's identity E[N] * a = E[Q_N - Q_0]; Q_N is at or past the threshold by less than
// one step, so  bound <= E[N] < bound + |overshoot step| / |a|.
double mean_observations(bool target, double p_stop, int trials, unsigned seed) {
  std::mt19937 rng(seed);
  std::bernoulli_distribution z(target ? kPd : kPf);
  const double big_q = 1e9;  // no clamping, so Wald's identity applies exactly
  long long total = 0;
  for (int t = 0; t < trials; ++t) {
    std::vector<double> h = {log_odds(0.5)};
    int n = 0;
    for (;;) {
      const Observation o{0, z(rng)};
      apply_observations(h, std::span<const Observation>(&o, 1), kPd, kPf, big_q);
      ++n;
      const double p = probability_from_log_odds(h[0]);
      // 1e-12: two hits give Q = 2 ln(1/3), equal to ln(1/9) up to rounding.
      if (target ? p >= p_stop - 1e-12 : p <= p_stop + 1e-12) break;
    }
    total += n;
  }
  return static_cast<double>(total) / trials;
}

TEST(Theorem2, MonteCarloTargetCell) {
  // 20000 trials (sd of N ~ 2.1, so the standard error is ~0.015). The true mean is
  // ~2.853 (a 200000-trial run), 5.7 standard errors above the bound 2.7667.
  const double bound = min_observations_target(0.5, 0.9, kPd, kPf);  // 2.7667
  const double slack = kLn3 / 0.7941600448957675;                    // overshoot < |v_hit|: 1.3834
  const double mean = mean_observations(true, 0.9, 20000, 20240601u);
  EXPECT_GE(mean, bound);
  EXPECT_LE(mean, bound + slack);  // 4.1501
}

TEST(Theorem2, MonteCarloEmptyCell) {
  // True mean ~3.294; bound 2.1280; overshoot < v_miss = ln 7, slack ln7 / 1.0325534 = 1.8846.
  const double bound = min_observations_empty(0.5, 0.1, kPd, kPf);
  const double slack = kLn7 / 1.0325534177382862;
  const double mean = mean_observations(false, 0.1, 20000, 7u);
  EXPECT_GE(mean, bound);
  EXPECT_LE(mean, bound + slack);  // 4.0125
}

// ------------------------------------------------ revisit switches (Sec. 3.3)

// p_max = 0.9, p_min = 0.1 as in Scenario 1.
const ConfirmationThresholds kTh(0.9, 0.1);

// p_d/p_f = 3 and p_max = 0.9: two full-weight hits give Q = 2 ln(1/3) = ln(1/9) exactly,
// i.e. p = p_max: confirmed. f32(2 ln 1/3) = -2.19722462 lies below ln(1/9) =
// -2.1972245773 in double, the double sum 2*ln(1/3) may round either way: the decision
// must be the same for every rounding of the same real number.
TEST(ConfirmationThresholds, DecisionDoesNotDependOnRounding) {
  const double v_hit = observation_increment(true, 0.9, 0.3);  // ln(1/3)
  const double exact = -std::log(9.0);
  const double candidates[] = {2 * v_hit, v_hit + v_hit, static_cast<double>(static_cast<float>(2 * v_hit)),
                               static_cast<double>(static_cast<float>(v_hit) + static_cast<float>(v_hit)),
                               exact, std::nextafter(exact, 0.0), std::nextafter(exact, -1.0),
                               static_cast<double>(std::nextafter(static_cast<float>(exact), 0.0f)),
                               8 * (0.25 * v_hit),  // eight hits at the fusion weight 1/4
                               static_cast<double>(8 * static_cast<float>(0.25 * v_hit))};
  for (double q : candidates) EXPECT_TRUE(kTh.present(q)) << q;
  // The float values really straddle the double threshold, so without the tolerance the
  // answer would differ between them:
  EXPECT_LT(static_cast<double>(static_cast<float>(exact)), exact);
  EXPECT_GT(static_cast<double>(std::nextafter(static_cast<float>(exact), 0.0f)), exact);
  // The same for absence: two misses at p_d = 0.75, p_f = 0.25 give ln 9 = -ln(1/9).
  const double v_miss = observation_increment(false, 0.75, 0.25);  // ln(0.75 / 0.25) = ln 3
  for (double q : {2 * v_miss, static_cast<double>(static_cast<float>(2 * v_miss)), std::nextafter(-exact, 0.0)})
    EXPECT_TRUE(kTh.absent(q)) << q;
}

TEST(ConfirmationThresholds, ToleranceOnlyDecidesTies) {
  const double q_max = -std::log(9.0);  // p = 0.9
  EXPECT_TRUE(kTh.present(q_max - 0.5));
  EXPECT_TRUE(kTh.present(q_max + 0.5 * kThresholdTolerance));
  EXPECT_FALSE(kTh.present(q_max + 2 * kThresholdTolerance));
  EXPECT_FALSE(kTh.present(q_max + 0.275));  // one fused hit short (v/4 = -0.275)
  EXPECT_FALSE(kTh.present(0.0));
  EXPECT_TRUE(kTh.absent(-q_max + 0.1));
  EXPECT_FALSE(kTh.absent(-q_max - 2 * kThresholdTolerance));
  EXPECT_FALSE(kTh.absent(0.0));
  // 7 fused hits of 8 are short, by far more than the tolerance.
  EXPECT_FALSE(kTh.present(7 * 0.25 * observation_increment(true, 0.9, 0.3)));
}

TEST(RevisitCase1, OpenBetweenHalfAndPmax) {
  EXPECT_TRUE(revisit_case1(log_odds(0.6), kTh));    // 0.5 < 0.6 < 0.9
  EXPECT_TRUE(revisit_case1(log_odds(0.89), kTh));
  EXPECT_FALSE(revisit_case1(log_odds(0.5), kTh));   // p = 0.5 is "no knowledge", not > 0.5
  EXPECT_FALSE(revisit_case1(log_odds(0.9), kTh));   // confirmed: switch off at p >= p_max
  EXPECT_FALSE(revisit_case1(log_odds(0.95), kTh));
  EXPECT_FALSE(revisit_case1(log_odds(0.3), kTh));   // believes empty
}

TEST(RevisitCase2, NeverSeenCellsDoNotRelease) {
  EXPECT_FALSE(revisit_case2(false, 100.0, -1.0, 10.0, log_odds(0.5), kTh, Case2Scope::All));
  EXPECT_FALSE(revisit_case2(false, 100.0, -1.0, 10.0, log_odds(0.5), kTh, Case2Scope::Uncertain));
}

TEST(RevisitCase2, StrictlyOlderThanT0) {
  // t - tau = 10 is not > T_0 = 10; 10.5 is.
  EXPECT_FALSE(revisit_case2(true, 12.0, 2.0, 10.0, log_odds(0.5), kTh, Case2Scope::Uncertain));
  EXPECT_TRUE(revisit_case2(true, 12.5, 2.0, 10.0, log_odds(0.5), kTh, Case2Scope::Uncertain));
  EXPECT_FALSE(revisit_case2(true, 5.0, 2.0, 10.0, log_odds(0.5), kTh, Case2Scope::All));
}

TEST(RevisitCase2, ScopeUncertainSkipsConfirmedCells) {
  // Old enough (20 - 0 > 10). p = 0.05 <= p_min and p = 0.95 >= p_max are confirmed.
  EXPECT_FALSE(revisit_case2(true, 20.0, 0.0, 10.0, log_odds(0.05), kTh, Case2Scope::Uncertain));
  EXPECT_FALSE(revisit_case2(true, 20.0, 0.0, 10.0, log_odds(0.95), kTh, Case2Scope::Uncertain));
  EXPECT_FALSE(revisit_case2(true, 20.0, 0.0, 10.0, log_odds(0.1), kTh, Case2Scope::Uncertain));  // p = p_min
  EXPECT_TRUE(revisit_case2(true, 20.0, 0.0, 10.0, log_odds(0.3), kTh, Case2Scope::Uncertain));
}

TEST(RevisitCase2, ScopeAllIsTheLiteralRule) {
  EXPECT_TRUE(revisit_case2(true, 20.0, 0.0, 10.0, log_odds(0.05), kTh, Case2Scope::All));
  EXPECT_TRUE(revisit_case2(true, 20.0, 0.0, 10.0, log_odds(0.95), kTh, Case2Scope::All));
  EXPECT_TRUE(revisit_case2(true, 20.0, 0.0, 10.0, log_odds(0.5), kTh, Case2Scope::All));
}

// ------------------------------------------------------- evidence-preserving fusion

// Fully connected N = 3, all priors Q = 0.5 on cell 0 and 0 on cell 1. A_1 saw a hit on
// cell 0, A_2 a miss on cell 0, A_3 nothing. H_1[0] = 0.5 + ln(1/3), H_2[0] = 0.5 + ln 7.
// Evidence fusion: 1/3 (H_1 + H_2 + H_3 - v_1 - v_2) + v_1 + v_2 = 0.5 + ln(1/3) + ln 7
// = 0.5 - 1.098612 + 1.945910 = 1.347298 (centralised Bayes); cell 1 stays 0.
TEST(FuseEvidence, FullyConnectedTeamIsCentralisedBayes) {
  const double hit = std::log(0.3 / 0.9), miss = std::log(0.7 / 0.1);
  const std::vector<float> h1 = {static_cast<float>(0.5 + hit), 0.f}, h2 = {static_cast<float>(0.5 + miss), 0.f},
                           h3 = {0.5f, 0.f};
  const std::vector<Observation> o1 = {{0, true}}, o2 = {{0, false}}, o3 = {};
  std::vector<double> q(2);
  fuse_evidence(h1, o1, {std::span<const float>(h2), std::span<const float>(h3)},
                {std::span<const Observation>(o2), std::span<const Observation>(o3)}, 3, 0.9, 0.3, 6.0, q);
  EXPECT_NEAR(q[0], 1.347298, 1e-6);
  EXPECT_NEAR(q[1], 0.0, 1e-12);
}

// Alone (no neighbours, w_ii = 1) evidence fusion is the own update (12): Q = H.
TEST(FuseEvidence, AloneItIsTheOwnUpdate) {
  const std::vector<float> h = {1.25f, -0.5f};
  const std::vector<Observation> o = {{1, true}};
  std::vector<double> q(2);
  fuse_evidence(h, o, {}, {}, 4, 0.9, 0.3, 6.0, q);
  EXPECT_NEAR(q[0], 1.25, 1e-7);
  EXPECT_NEAR(q[1], -0.5, 1e-7);  // (1 - w_ii) v = 0
}

TEST(FuseEvidence, ClampsToQmax) {
  const std::vector<float> h = {5.9f}, hn = {5.9f};
  const std::vector<Observation> o = {{0, false}}, on = {{0, false}};
  std::vector<double> q(1);
  // 1/2 (5.9 + 5.9) + 1/2 ln 7 + 1/2 ln 7 = 5.9 + 1.9459 = 7.8459 -> clamped to 6
  fuse_evidence(h, o, {std::span<const float>(hn)}, {std::span<const Observation>(on)}, 2, 0.9, 0.3, 6.0, q);
  EXPECT_DOUBLE_EQ(q[0], 6.0);
}

}  // namespace
}  // namespace swarm
