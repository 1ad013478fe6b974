// The communication graph (2)-(4), algebraic connectivity lambda_2, and the topology
// the connectivity maintenance keeps (Sec. 4.3.4): the local MST of each UAV.
#pragma once

#include <utility>
#include <vector>

#include "swarm/grid.hpp"

namespace swarm {

/// Link weight (3): omega_ij = (d_ij / 1000)^3, d in metres.
double link_weight(double distance_m);

struct Node {
  int id;      ///< agent id (1-based)
  Vec2 pos;    ///< mu_i(k)
};

using Edge = std::pair<int, int>;  ///< (smaller id, larger id)

/// Edge set E(k) of Sec. 2.3: pairs with ||mu_i - mu_j|| <= R_c.
std::vector<Edge> communication_edges(const std::vector<Node>& nodes, double range_m);

/// Laplacian (4) of the weighted adjacency (2) with weights (3), rows in `nodes` order.
std::vector<std::vector<double>> laplacian(const std::vector<Node>& nodes, const std::vector<Edge>& edges);

/// Second smallest eigenvalue of the Laplacian: > 0 iff the graph is connected.
/// 0 for a single node.
double algebraic_connectivity(const std::vector<Node>& nodes, const std::vector<Edge>& edges);

bool is_connected(const std::vector<Node>& nodes, const std::vector<Edge>& edges);

/// Minimum spanning forest of the given edges, weights (3); ties broken by (smaller id,
/// larger id) so that every UAV computes the same tree from the same data (Prim, O(V^2)).
std::vector<Edge> minimum_spanning_forest(const std::vector<Node>& nodes, const std::vector<Edge>& edges);

/// Local MST (Li, Hou, Sha 2003): A_self builds the MST of its 1-hop graph (itself and
/// its neighbours within R_c, all pairwise distances known from their positions) and
/// keeps the links of that tree incident to itself. Links kept by both ends form a
/// connected spanning subgraph containing the global MST, so each UAV maintaining its
/// LMST links keeps the network connected. Returns the neighbour ids to maintain.
std::vector<int> local_mst_links(const Node& self, const std::vector<Node>& neighbours, double range_m);

}  // namespace swarm
