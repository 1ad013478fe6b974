// Unit tests of the communication graph: link weight (3), edge set E(k), Laplacian (4),
// algebraic connectivity lambda_2, connectivity, the minimum spanning forest and the
// local MST (Sec. 4.3.4, DESIGN.md sec. 4).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "swarm/graph.hpp"

namespace swarm {
namespace {

using Edges = std::vector<Edge>;

TEST(LinkWeight3, Cubic) {
  EXPECT_DOUBLE_EQ(link_weight(1000.0), 1.0);    // (1000/1000)^3
  EXPECT_DOUBLE_EQ(link_weight(2000.0), 8.0);    // 2^3
  EXPECT_DOUBLE_EQ(link_weight(500.0), 0.125);   // 0.5^3
  EXPECT_DOUBLE_EQ(link_weight(3000.0), 27.0);   // 3^3
  EXPECT_DOUBLE_EQ(link_weight(0.0), 0.0);
  EXPECT_NEAR(link_weight(4000.0), 64.0, 1e-12);  // R_c of Scenario 1
}

// Three nodes on a line: 1 at 0 m, 2 at 1000 m, 3 at 3000 m.
std::vector<Node> line3() { return {{1, {0, 0}}, {2, {1000, 0}}, {3, {3000, 0}}}; }

TEST(CommunicationEdges, RangeIsInclusiveAndEdgesAreSorted) {
  // d12 = 1000, d23 = 2000, d13 = 3000.
  EXPECT_EQ(communication_edges(line3(), 2000.0), (Edges{{1, 2}, {2, 3}}));  // d = R_c is in range
  EXPECT_EQ(communication_edges(line3(), 1999.0), (Edges{{1, 2}}));
  EXPECT_EQ(communication_edges(line3(), 3000.0), (Edges{{1, 2}, {1, 3}, {2, 3}}));
  EXPECT_EQ(communication_edges(line3(), 999.0), Edges{});
}

TEST(CommunicationEdges, PairsAreSmallerIdFirst) {
  const std::vector<Node> nodes = {{5, {0, 0}}, {2, {10, 0}}, {9, {20, 0}}};
  EXPECT_EQ(communication_edges(nodes, 100.0), (Edges{{2, 5}, {2, 9}, {5, 9}}));
}

TEST(Laplacian4, PathOfThree) {
  // w12 = 1^3 = 1, w23 = 2^3 = 8:
  //   L = [  1  -1   0 ]
  //       [ -1   9  -8 ]
  //       [  0  -8   8 ]
  const auto l = laplacian(line3(), {{1, 2}, {2, 3}});
  const std::vector<std::vector<double>> want = {{1, -1, 0}, {-1, 9, -8}, {0, -8, 8}};
  ASSERT_EQ(l.size(), 3u);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(l[i][j], want[i][j], 1e-12) << i << "," << j;
}

TEST(Laplacian4, TriangleRowsFollowNodeOrder) {
  // Nodes given as 3, 1, 2. All three edges: w12 = 1, w13 = 27, w23 = 8.
  const std::vector<Node> nodes = {{3, {3000, 0}}, {1, {0, 0}}, {2, {1000, 0}}};
  const auto l = laplacian(nodes, {{1, 2}, {1, 3}, {2, 3}});
  // row 0 is node 3: degree 27 + 8 = 35, -27 to node 1, -8 to node 2.
  EXPECT_NEAR(l[0][0], 35.0, 1e-12);
  EXPECT_NEAR(l[0][1], -27.0, 1e-12);
  EXPECT_NEAR(l[0][2], -8.0, 1e-12);
  EXPECT_NEAR(l[1][1], 28.0, 1e-12);  // node 1: 1 + 27
  EXPECT_NEAR(l[2][2], 9.0, 1e-12);   // node 2: 1 + 8
  EXPECT_NEAR(l[1][2], -1.0, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(l[i][0] + l[i][1] + l[i][2], 0.0, 1e-12);  // rows sum to 0
}

TEST(AlgebraicConnectivity, WeightedPathOfThreeByHand) {
  // For L = [[a,-a,0],[-a,a+b,-b],[0,-b,b]]: trace 2(a+b), sum of 2x2 principal minors 3ab,
  // det 0, so the nonzero eigenvalues solve l^2 - 2(a+b) l + 3ab = 0:
  //   l = (a+b) -+ sqrt(a^2 - ab + b^2). With a = 1, b = 8: 9 - sqrt(57) = 1.4501655647.
  EXPECT_NEAR(algebraic_connectivity(line3(), {{1, 2}, {2, 3}}), 9.0 - std::sqrt(57.0), 1e-9);
}

TEST(AlgebraicConnectivity, UnweightedPathAndTriangle) {
  // Unit weights (1000 m links): P3 has eigenvalues 0, 1, 3.
  const std::vector<Node> p3 = {{1, {0, 0}}, {2, {1000, 0}}, {3, {2000, 0}}};
  EXPECT_NEAR(algebraic_connectivity(p3, {{1, 2}, {2, 3}}), 1.0, 1e-9);
  // Equilateral triangle of 1000 m: K3 with unit weights has eigenvalues 0, 3, 3.
  const std::vector<Node> k3 = {{1, {0, 0}}, {2, {1000, 0}}, {3, {500, 500 * std::sqrt(3.0)}}};
  EXPECT_NEAR(algebraic_connectivity(k3, {{1, 2}, {1, 3}, {2, 3}}), 3.0, 1e-9);
}

TEST(AlgebraicConnectivity, ZeroWhenDisconnectedOrSingle) {
  EXPECT_DOUBLE_EQ(algebraic_connectivity(line3(), {{1, 2}}), 0.0);
  EXPECT_DOUBLE_EQ(algebraic_connectivity({{1, {0, 0}}}, {}), 0.0);
  // Two nodes 2000 m apart: L = [[8,-8],[-8,8]], eigenvalues 0 and 16.
  EXPECT_NEAR(algebraic_connectivity({{1, {0, 0}}, {2, {2000, 0}}}, {{1, 2}}), 16.0, 1e-9);
}

TEST(IsConnected, Cases) {
  EXPECT_TRUE(is_connected(line3(), {{1, 2}, {2, 3}}));
  EXPECT_TRUE(is_connected(line3(), {{1, 3}, {2, 3}}));
  EXPECT_FALSE(is_connected(line3(), {{1, 2}}));
  EXPECT_FALSE(is_connected(line3(), {}));
  EXPECT_TRUE(is_connected({{7, {0, 0}}}, {}));
  EXPECT_TRUE(is_connected({}, {}));
}

// Unit square of side 1000 m: ids 1 (0,0), 2 (1000,0), 3 (1000,1000), 4 (0,1000).
std::vector<Node> square() { return {{1, {0, 0}}, {2, {1000, 0}}, {3, {1000, 1000}}, {4, {0, 1000}}}; }

TEST(MinimumSpanningForest, TiesBrokenByIds) {
  // Sides all weigh 1; diagonals (1414 m) weigh 2.83 and are never taken. Kruskal in
  // (weight, smaller id, larger id) order takes (1,2), (1,4), (2,3) and rejects (3,4).
  const auto edges = communication_edges(square(), 1500.0);
  ASSERT_EQ(edges.size(), 6u);
  EXPECT_EQ(minimum_spanning_forest(square(), edges), (Edges{{1, 2}, {1, 4}, {2, 3}}));
}

TEST(MinimumSpanningForest, TieBreakIsByIdsNotByInputOrder) {
  // Same square, ids permuted so that the id order differs from the geometric order:
  // 4 (0,0), 3 (1000,0), 1 (1000,1000), 2 (0,1000). Sides: (3,4), (1,3), (1,2), (2,4).
  // Sorted by ids: (1,2), (1,3), (2,4), (3,4): takes the first three.
  const std::vector<Node> nodes = {{4, {0, 0}}, {3, {1000, 0}}, {1, {1000, 1000}}, {2, {0, 1000}}};
  Edges edges = {{3, 4}, {2, 4}, {1, 3}, {1, 2}};  // unsorted input
  EXPECT_EQ(minimum_spanning_forest(nodes, edges), (Edges{{1, 2}, {1, 3}, {2, 4}}));
}

TEST(MinimumSpanningForest, LightestEdgesWin) {
  // Triangle 1 (0,0), 2 (1000,0), 3 (1000,300): d12 = 1000, d23 = 300, d13 = 1044.
  const std::vector<Node> nodes = {{1, {0, 0}}, {2, {1000, 0}}, {3, {1000, 300}}};
  EXPECT_EQ(minimum_spanning_forest(nodes, communication_edges(nodes, 2000.0)), (Edges{{1, 2}, {2, 3}}));
}

TEST(MinimumSpanningForest, ForestOfTwoComponents) {
  // {1,2} and {3,4} 10 km apart with range 1000: one tree per component.
  const std::vector<Node> nodes = {{1, {0, 0}}, {2, {500, 0}}, {3, {10000, 0}}, {4, {10000, 800}}};
  EXPECT_EQ(minimum_spanning_forest(nodes, communication_edges(nodes, 1000.0)), (Edges{{1, 2}, {3, 4}}));
}

TEST(LocalMst, DropsTheHeaviestEdgeOfATriangle) {
  // 1 (0,0), 2 (1000,0), 3 (1100,300): d12 = 1000, d23 = sqrt(100^2+300^2) = 316.2,
  // d13 = sqrt(1100^2+300^2) = 1140.2. The 1-hop MST of 1 (all three in range 1500) is
  // {(2,3), (1,2)}, so 1 keeps only 2; likewise 3 keeps only 2, and 2 keeps 1 and 3.
  const Node n1{1, {0, 0}}, n2{2, {1000, 0}}, n3{3, {1100, 300}};
  EXPECT_EQ(local_mst_links(n1, {n2, n3}, 1500.0), (std::vector<int>{2}));
  EXPECT_EQ(local_mst_links(n3, {n1, n2}, 1500.0), (std::vector<int>{2}));
  EXPECT_EQ(local_mst_links(n2, {n3, n1}, 1500.0), (std::vector<int>{1, 3}));
}

TEST(LocalMst, NeighboursOutOfEachOthersRangeAreBothKept) {
  // 2 (-900,0) and 3 (900,0) are 1800 m apart, beyond R_c = 1000: no edge between them in
  // 1's local graph, so 1 must keep both links.
  const Node self{1, {0, 0}};
  EXPECT_EQ(local_mst_links(self, {{3, {900, 0}}, {2, {-900, 0}}}, 1000.0), (std::vector<int>{2, 3}));
}

TEST(LocalMst, AloneKeepsNothing) {
  EXPECT_TRUE(local_mst_links({1, {0, 0}}, {}, 1000.0).empty());
}

TEST(LocalMst, SquareWithTiesAgreesWithTheGlobalTree) {
  // Square of side 1000 with range 1500: everyone sees everyone, so each local MST is the
  // global one {(1,2), (1,4), (2,3)} and each node keeps its incident tree links.
  const auto nodes = square();
  auto others = [&](int id) {
    std::vector<Node> v;
    for (const auto& n : nodes)
      if (n.id != id) v.push_back(n);
    return v;
  };
  EXPECT_EQ(local_mst_links(nodes[0], others(1), 1500.0), (std::vector<int>{2, 4}));
  EXPECT_EQ(local_mst_links(nodes[1], others(2), 1500.0), (std::vector<int>{1, 3}));
  EXPECT_EQ(local_mst_links(nodes[2], others(3), 1500.0), (std::vector<int>{2}));
  EXPECT_EQ(local_mst_links(nodes[3], others(4), 1500.0), (std::vector<int>{1}));
}

}  // namespace
}  // namespace swarm
