// Unit tests of the digital pheromone map (18)(19) on tiny grids, with hand values.
//
// 3x3 grid, storage index = (m-1) + 3 (n-1):
//     n=3:  6 7 8
//     n=2:  3 4 5
//     n=1:  0 1 2
// |N(c)| over the 8-neighbourhood: corners 3, edges 5, centre 8.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "swarm/grid.hpp"
#include "swarm/maps.hpp"

namespace swarm {
namespace {

Grid grid(int lx, int ly) { return Grid(lx, ly, 40.0, 400.0, 0.1, 60.0); }

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(PheromoneNeighbours, ThreeByThree) {
  const Grid g = grid(3, 3);
  PheromoneField f(g);
  for (int c : {0, 2, 6, 8}) EXPECT_EQ(f.neighbour_count(c), 3) << c;  // corners
  for (int c : {1, 3, 5, 7}) EXPECT_EQ(f.neighbour_count(c), 5) << c;  // edges
  EXPECT_EQ(f.neighbour_count(4), 8);                                  // centre
}

TEST(PheromoneNeighbours, ThinGrids) {
  const Grid line = grid(3, 1);  // 0 1 2: ends have one neighbour, the middle two
  PheromoneField f(line);
  EXPECT_EQ(f.neighbour_count(0), 1);
  EXPECT_EQ(f.neighbour_count(1), 2);
  EXPECT_EQ(f.neighbour_count(2), 1);
  const Grid square = grid(2, 2);  // every cell touches the three others
  PheromoneField f2(square);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(f2.neighbour_count(c), 3);
}

TEST(PheromoneStep18, CentreSpreadsToEightNeighbours) {
  const Grid g = grid(3, 3);
  PheromoneField f(g);
  std::vector<double> s(9, 0.0);
  s[4] = 8.0;
  const std::vector<std::uint8_t> off(9, 0);
  f.step(s, off, 0.2, 0.1, 1.0);
  // centre gives G_s s / |N| = 0.2 * 8 / 8 = 0.2 to each neighbour.
  // centre: (1 - E)(1 - G) 8 = 0.9 * 0.8 * 8 = 5.76; neighbour: 0.9 * 0.2 = 0.18.
  EXPECT_NEAR(s[4], 5.76, 1e-12);
  for (int c : {0, 1, 2, 3, 5, 6, 7, 8}) EXPECT_NEAR(s[c], 0.18, 1e-12) << c;
  EXPECT_NEAR(sum(s), 7.2, 1e-12);  // (1 - E) * 8: only evaporation removes mass
}

TEST(PheromoneStep18, CornerSpreadsToThreeNeighbours) {
  const Grid g = grid(3, 3);
  PheromoneField f(g);
  std::vector<double> s(9, 0.0);
  s[0] = 3.0;
  f.step(s, std::vector<std::uint8_t>(9, 0), 0.2, 0.1, 1.0);
  // gives 0.2 * 3 / 3 = 0.2 to cells 1, 3, 4; keeps 0.9 * 0.8 * 3 = 2.16.
  EXPECT_NEAR(s[0], 2.16, 1e-12);
  for (int c : {1, 3, 4}) EXPECT_NEAR(s[c], 0.18, 1e-12) << c;  // 0.9 * 0.2
  for (int c : {2, 5, 6, 7, 8}) EXPECT_DOUBLE_EQ(s[c], 0.0) << c;
}

TEST(PheromoneStep18, EdgeSpreadsToFiveNeighbours) {
  const Grid g = grid(3, 3);
  PheromoneField f(g);
  std::vector<double> s(9, 0.0);
  s[1] = 5.0;
  f.step(s, std::vector<std::uint8_t>(9, 0), 0.2, 0.1, 1.0);
  // gives 0.2 * 5 / 5 = 0.2 to cells 0, 2, 3, 4, 5; keeps 0.9 * 0.8 * 5 = 3.6.
  EXPECT_NEAR(s[1], 3.6, 1e-12);
  for (int c : {0, 2, 3, 4, 5}) EXPECT_NEAR(s[c], 0.18, 1e-12) << c;
  for (int c : {6, 7, 8}) EXPECT_DOUBLE_EQ(s[c], 0.0) << c;
}

TEST(PheromoneStep18, ReleaseAddsDsBeforePropagation) {
  const Grid g = grid(3, 3);
  PheromoneField f(g);
  std::vector<double> s(9, 0.0);
  std::vector<std::uint8_t> k(9, 0);
  k[0] = 1;  // corner releases d_s = 1.5
  f.step(s, k, 0.2, 0.1, 1.5);
  // r_0 = 0 + 1.5; gives 0.2 * 1.5 / 3 = 0.1 to 1, 3, 4 (19).
  // s_0 = 0.9 * 0.8 * 1.5 = 1.08; s_1 = s_3 = s_4 = 0.9 * 0.1 = 0.09.
  EXPECT_NEAR(s[0], 1.08, 1e-12);
  for (int c : {1, 3, 4}) EXPECT_NEAR(s[c], 0.09, 1e-12) << c;
  for (int c : {2, 5, 6, 7, 8}) EXPECT_DOUBLE_EQ(s[c], 0.0) << c;
}

TEST(PheromoneStep18, FullFieldHandValues) {
  const Grid g = grid(3, 3);
  PheromoneField f(g);
  std::vector<double> s = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  std::vector<std::uint8_t> k(9, 0);
  k[4] = 1;
  f.step(s, k, 0.5, 0.0, 1.0);  // G_s = 0.5, E_s = 0, d_s = 1 at the centre
  // r = {1,2,3,4,6,6,7,8,9}; share per neighbour G r / |N|:
  //   0: 0.5/3 = 1/6   1: 1/5 = 0.2   2: 1.5/3 = 0.5   3: 2/5 = 0.4   4: 3/8 = 0.375
  //   5: 3/5 = 0.6     6: 3.5/3 = 7/6 7: 4/5 = 0.8     8: 4.5/3 = 1.5
  // s0 = 0.5*1 + (0.2 + 0.4 + 0.375)                      = 1.475
  // s1 = 0.5*2 + (1/6 + 0.5 + 0.4 + 0.375 + 0.6)          = 3.0416667
  // s4 = 0.5*6 + (1/6 + 0.2 + 0.5 + 0.4 + 0.6 + 7/6 + 0.8 + 1.5) = 3 + 5.3333333 = 8.3333333
  // s8 = 0.5*9 + (0.375 + 0.6 + 0.8)                      = 6.275
  EXPECT_NEAR(s[0], 1.475, 1e-12);
  EXPECT_NEAR(s[1], 1.0 + 1.0 / 6 + 1.875, 1e-12);
  EXPECT_NEAR(s[4], 3.0 + 16.0 / 3, 1e-12);
  EXPECT_NEAR(s[8], 6.275, 1e-12);
  EXPECT_NEAR(sum(s), 46.0, 1e-12);  // E_s = 0: total = 45 + one release of 1
}

TEST(PheromoneStep18, MassConservedWithoutEvaporationOrRelease) {
  const Grid g = grid(4, 3);
  PheromoneField f(g);
  std::vector<double> s = {0.5, 0, 2, 0, 1, 1, 0, 3, 0, 0, 0, 4};  // total 11.5
  for (int i = 0; i < 10; ++i) f.step(s, std::vector<std::uint8_t>(12, 0), 0.3, 0.0, 7.0);
  EXPECT_NEAR(sum(s), 11.5, 1e-12);
  for (double v : s) EXPECT_GT(v, 0.0);  // after ten steps the pheromone reached every cell
}

TEST(PheromoneStep18, EvaporatesToZero) {
  const Grid g = grid(3, 3);
  PheromoneField f(g);
  std::vector<double> s(9, 1.0);
  for (int i = 0; i < 200; ++i) f.step(s, std::vector<std::uint8_t>(9, 0), 0.2, 0.1, 1.0);
  // total = 9 * 0.9^200 = 6.4e-9
  EXPECT_NEAR(sum(s), 9.0 * std::pow(0.9, 200), 1e-15);
}

// A 1x1 grid is a legal Grid (the constructor accepts cells >= 1) but the cell has no
// neighbours: (19) is an empty sum and (18) gives (1-E)(1-G)(s + k d), not 0/0 = NaN.
TEST(PheromoneStep18, SingleCellGridHasNoNeighboursAndStaysFinite) {
  const Grid g = grid(1, 1);
  PheromoneField f(g);
  std::vector<double> s = {2.0};
  f.step(s, std::vector<std::uint8_t>(1, 0), 0.2, 0.1, 1.0);
  EXPECT_NEAR(s[0], 0.9 * 0.8 * 2.0, 1e-12);  // 1.44
}

}  // namespace
}  // namespace swarm
