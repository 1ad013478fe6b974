#include "swarm/graph.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

namespace swarm {
namespace {

double distance(const Vec2& a, const Vec2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

struct DisjointSets {
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  bool unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    parent[b] = a;
    return true;
  }
  std::vector<std::size_t> parent;
};

std::unordered_map<int, std::size_t> index_by_id(const std::vector<Node>& nodes) {
  std::unordered_map<int, std::size_t> idx;
  for (std::size_t i = 0; i < nodes.size(); ++i) idx[nodes[i].id] = i;
  return idx;
}

}  // namespace

double link_weight(double distance_m) {
  const double d = distance_m / 1000.0;
  return d * d * d;
}

std::vector<Edge> communication_edges(const std::vector<Node>& nodes, double range_m) {
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (std::size_t j = i + 1; j < nodes.size(); ++j)
      if (distance(nodes[i].pos, nodes[j].pos) <= range_m)
        edges.emplace_back(std::min(nodes[i].id, nodes[j].id), std::max(nodes[i].id, nodes[j].id));
  std::sort(edges.begin(), edges.end());
  return edges;
}

std::vector<std::vector<double>> laplacian(const std::vector<Node>& nodes, const std::vector<Edge>& edges) {
  const auto idx = index_by_id(nodes);
  std::vector<std::vector<double>> l(nodes.size(), std::vector<double>(nodes.size(), 0.0));
  for (const auto& [a, b] : edges) {
    const std::size_t i = idx.at(a), j = idx.at(b);
    const double w = link_weight(distance(nodes[i].pos, nodes[j].pos));
    l[i][j] -= w;
    l[j][i] -= w;
    l[i][i] += w;
    l[j][j] += w;
  }
  return l;
}

double algebraic_connectivity(const std::vector<Node>& nodes, const std::vector<Edge>& edges) {
  if (nodes.size() < 2) return 0.0;
  const auto l = laplacian(nodes, edges);
  Eigen::MatrixXd m(nodes.size(), nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (std::size_t j = 0; j < nodes.size(); ++j) m(i, j) = l[i][j];
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(m, Eigen::EigenvaluesOnly);
  const double lambda2 = solver.eigenvalues()(1);
  // Round-off leaves ~1e-17 on a disconnected graph; report exact zero there.
  return is_connected(nodes, edges) ? std::max(lambda2, 0.0) : 0.0;
}

bool is_connected(const std::vector<Node>& nodes, const std::vector<Edge>& edges) {
  if (nodes.empty()) return true;
  const auto idx = index_by_id(nodes);
  DisjointSets sets(nodes.size());
  std::size_t components = nodes.size();
  for (const auto& [a, b] : edges)
    if (sets.unite(idx.at(a), idx.at(b))) --components;
  return components == 1;
}

namespace {
/// An MST key: weight (3), then the edge (smaller id, larger id). A strict total order, so
/// each component's tree is unique: the forest Kruskal gives under the same order.
struct MstKey {
  double w = std::numeric_limits<double>::infinity();  // infinity: no edge
  Edge e{0, 0};
  bool operator<(const MstKey& o) const { return w != o.w ? w < o.w : e < o.e; }
};

/// Prim on a dense n x n key matrix, O(V^2): a UAV's local graph is near complete, and
/// sorting its V(V-1)/2 edges (Kruskal) was the largest part of the MST's cost at N = 64
/// (docs/PERFORMANCE.md "Scale"). Returns the forest's edges, unsorted.
std::vector<Edge> prim_forest(std::size_t n, const std::vector<MstKey>& adj) {
  std::vector<char> in_tree(n, 0);
  std::vector<MstKey> best(n);
  std::vector<Edge> tree;
  const auto add = [&](std::size_t v) {
    in_tree[v] = 1;
    for (std::size_t u = 0; u < n; ++u)
      if (!in_tree[u] && adj[v * n + u] < best[u]) best[u] = adj[v * n + u];
  };
  for (std::size_t root = 0; root < n; ++root) {
    if (in_tree[root]) continue;
    add(root);
    for (;;) {
      std::size_t next = n;
      for (std::size_t v = 0; v < n; ++v)
        if (!in_tree[v] && std::isfinite(best[v].w) && (next == n || best[v] < best[next])) next = v;
      if (next == n) break;  // this component is spanned
      tree.push_back(best[next].e);
      add(next);
    }
  }
  return tree;
}
}  // namespace

std::vector<Edge> minimum_spanning_forest(const std::vector<Node>& nodes, const std::vector<Edge>& edges) {
  const std::size_t n = nodes.size();
  const auto idx = index_by_id(nodes);
  std::vector<MstKey> adj(n * n);
  for (const auto& e : edges) {
    const std::size_t i = idx.at(e.first), j = idx.at(e.second);
    if (i == j) continue;
    const MstKey k{link_weight(distance(nodes[i].pos, nodes[j].pos)), e};
    if (k < adj[i * n + j]) adj[i * n + j] = adj[j * n + i] = k;
  }
  auto tree = prim_forest(n, adj);
  std::sort(tree.begin(), tree.end());
  return tree;
}

std::vector<int> local_mst_links(const Node& self, const std::vector<Node>& neighbours, double range_m) {
  // minimum_spanning_forest(local, communication_edges(local, range_m)) without the edge
  // list: each pair's distance once, the keys straight into the matrix (same predicate,
  // same weights, same keys, so the same tree).
  std::vector<Node> local{self};
  local.insert(local.end(), neighbours.begin(), neighbours.end());
  const std::size_t n = local.size();
  std::vector<MstKey> adj(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const double d = distance(local[i].pos, local[j].pos);
      if (!(d <= range_m)) continue;  // communication_edges' predicate
      const MstKey k{link_weight(d), {std::min(local[i].id, local[j].id), std::max(local[i].id, local[j].id)}};
      if (k < adj[i * n + j]) adj[i * n + j] = adj[j * n + i] = k;
    }
  std::vector<int> links;
  for (const auto& [a, b] : prim_forest(n, adj)) {
    if (a == self.id) links.push_back(b);
    else if (b == self.id) links.push_back(a);
  }
  std::sort(links.begin(), links.end());
  return links;
}

}  // namespace swarm
