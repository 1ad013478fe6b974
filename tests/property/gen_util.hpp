// Small generators shared by the property tests.
#pragma once

#include <rapidcheck.h>

#include <cstdint>
#include <vector>

namespace swarm::proptest {

/// Uniform double in [lo, hi] on a grid of 10^6 steps (RapidCheck's arbitrary<double> spans
/// the whole range of double, which these invariants do not need).
inline double uniform(double lo, double hi) {
  const int k = *rc::gen::inRange(0, 1'000'001);
  return lo + (hi - lo) * (k / 1e6);
}

/// One of the given values.
template <class T> T one_of(std::vector<T> values) {
  return values[static_cast<std::size_t>(*rc::gen::inRange<int>(0, static_cast<int>(values.size())))];
}

}  // namespace swarm::proptest
