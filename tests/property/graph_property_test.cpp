// Property tests of the connectivity topology (DESIGN.md sec. 4 and 7): the links kept by
// both ends of the local MSTs (Li, Hou, Sha 2003) form a connected spanning subgraph
// whenever the communication graph is connected, and contain its minimum spanning forest.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <vector>

#include "gen_util.hpp"
#include "swarm/graph.hpp"

namespace swarm {
namespace {

constexpr double kRange = 1000.0;

// Random node sets of 1..12 nodes with distinct, shuffled ids, in one of three layouts:
// uniform in a square (often disconnected), a chain of hops within range (always
// connected), or a 250 m lattice (many equal distances, so the id tie-break matters).
std::vector<Node> random_nodes() {
  const int n = *rc::gen::inRange(1, 13);
  const int layout = *rc::gen::inRange(0, 3);
  std::vector<int> ids(3 * n);
  std::iota(ids.begin(), ids.end(), 1);
  for (int i = static_cast<int>(ids.size()) - 1; i > 0; --i) std::swap(ids[i], ids[*rc::gen::inRange(0, i + 1)]);
  std::vector<Node> nodes;
  for (int i = 0; i < n; ++i) {
    Vec2 p;
    if (layout == 0) {
      const double side = proptest::one_of<double>({800.0, 2000.0, 4000.0});
      p = {*rc::gen::inRange(0, 1001) * side / 1000, *rc::gen::inRange(0, 1001) * side / 1000};
    } else if (layout == 1 && i > 0) {
      const Vec2 base = nodes[*rc::gen::inRange(0, i)].pos;
      const double r = *rc::gen::inRange(0, 1001) * kRange / 1000, a = *rc::gen::inRange(0, 3600) * M_PI / 1800;
      p = {base.x + r * std::cos(a), base.y + r * std::sin(a)};
      // Guard the rounding of cos/sin at r = R_c: keep the hop strictly within range.
      if (std::hypot(p.x - base.x, p.y - base.y) > kRange) p = base;
    } else {
      p = {250.0 * *rc::gen::inRange(0, 6), 250.0 * *rc::gen::inRange(0, 6)};
    }
    nodes.push_back({ids[i], p});
  }
  return nodes;
}

std::set<Edge> kept_by_both_ends(const std::vector<Node>& nodes) {
  std::vector<std::vector<int>> links(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    std::vector<Node> nb;
    for (std::size_t j = 0; j < nodes.size(); ++j)
      if (j != i && std::hypot(nodes[i].pos.x - nodes[j].pos.x, nodes[i].pos.y - nodes[j].pos.y) <= kRange)
        nb.push_back(nodes[j]);
    links[i] = local_mst_links(nodes[i], nb, kRange);
  }
  std::set<Edge> kept;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (std::size_t j = i + 1; j < nodes.size(); ++j) {
      const auto& li = links[i];
      const auto& lj = links[j];
      if (std::count(li.begin(), li.end(), nodes[j].id) && std::count(lj.begin(), lj.end(), nodes[i].id))
        kept.insert({std::min(nodes[i].id, nodes[j].id), std::max(nodes[i].id, nodes[j].id)});
    }
  return kept;
}

RC_GTEST_PROP(LmstProperty, BothEndLinksAreConnectedAndContainTheMst, ()) {
  const auto nodes = random_nodes();
  const auto edges = communication_edges(nodes, kRange);
  const bool connected = is_connected(nodes, edges);
  RC_CLASSIFY(connected, "connected");
  RC_CLASSIFY(!connected, "disconnected");
  const auto kept = kept_by_both_ends(nodes);
  // Kept links are radio links.
  for (const auto& e : kept) RC_ASSERT(std::find(edges.begin(), edges.end(), e) != edges.end());
  // The global minimum spanning forest is inside (Li-Hou-Sha, with id tie-break).
  for (const auto& e : minimum_spanning_forest(nodes, edges)) RC_ASSERT(kept.count(e) == 1u);
  // Hence the kept links connect whatever the radio graph connects.
  const std::vector<Edge> kept_vec(kept.begin(), kept.end());
  if (connected) RC_ASSERT(is_connected(nodes, kept_vec));
}

RC_GTEST_PROP(LmstProperty, LinksAreNeighboursAndSorted, ()) {
  const auto nodes = random_nodes();
  for (const auto& self : nodes) {
    std::vector<Node> nb;
    std::set<int> nb_ids;
    for (const auto& o : nodes)
      if (o.id != self.id && std::hypot(self.pos.x - o.pos.x, self.pos.y - o.pos.y) <= kRange) {
        nb.push_back(o);
        nb_ids.insert(o.id);
      }
    const auto links = local_mst_links(self, nb, kRange);
    RC_ASSERT(std::is_sorted(links.begin(), links.end()));
    for (int id : links) RC_ASSERT(nb_ids.count(id) == 1u);
    // A node with neighbours keeps at least one link (its lightest edge is in any MST).
    if (!nb.empty()) RC_ASSERT(!links.empty());
  }
}

// local_mst_links builds its key matrix straight from the positions: it must keep exactly
// the links of the forest minimum_spanning_forest gives for the local graph's edge list.
// Twenty node sets per case: a reversed id tie-break shows in about one in 400.
RC_GTEST_PROP(LmstProperty, LinksAreThoseOfTheLocalGraphsSpanningForest, ()) {
  for (int round = 0; round < 20; ++round) {
    const auto nodes = random_nodes();
    const double range = proptest::one_of<double>({kRange, 500.0, 1e9});
    for (const auto& self : nodes) {
      std::vector<Node> nb;
      for (const auto& o : nodes)
        if (o.id != self.id && *rc::gen::inRange(0, 4) != 0) nb.push_back(o);  // any subset: in range or not
      std::vector<Node> local{self};
      local.insert(local.end(), nb.begin(), nb.end());
      std::vector<int> expected;
      for (const auto& [a, b] : minimum_spanning_forest(local, communication_edges(local, range))) {
        if (a == self.id) expected.push_back(b);
        if (b == self.id) expected.push_back(a);
      }
      std::sort(expected.begin(), expected.end());
      RC_ASSERT(local_mst_links(self, nb, range) == expected);
    }
  }
}

RC_GTEST_PROP(GraphProperty, Lambda2PositiveIffConnected, ()) {
  const auto nodes = random_nodes();
  RC_PRE(nodes.size() >= 2u);
  // Co-located nodes have a link of weight (0/1000)^3 = 0 (3), which the Laplacian cannot
  // see: lambda_2 > 0 <=> connected holds for distinct positions only.
  for (std::size_t i = 0; i < nodes.size(); ++i)
    for (std::size_t j = i + 1; j < nodes.size(); ++j)
      RC_PRE(nodes[i].pos.x != nodes[j].pos.x || nodes[i].pos.y != nodes[j].pos.y);
  const auto edges = communication_edges(nodes, kRange);
  const double l2 = algebraic_connectivity(nodes, edges);
  RC_ASSERT(l2 >= 0.0);
  RC_ASSERT((l2 > 0.0) == is_connected(nodes, edges));
}

RC_GTEST_PROP(GraphProperty, SpanningForestHasOneEdgeLessThanNodesPerComponent, ()) {
  const auto nodes = random_nodes();
  const auto edges = communication_edges(nodes, kRange);
  const auto tree = minimum_spanning_forest(nodes, edges);
  RC_ASSERT(is_connected(nodes, tree) == is_connected(nodes, edges));
  if (is_connected(nodes, edges)) RC_ASSERT(tree.size() + 1 == nodes.size());
}

// Kruskal in (weight (3), smaller id, larger id) order, the definition the MST follows:
// written here independently of graph.cpp's Prim, for a random subset of the radio edges.
std::vector<Edge> kruskal(const std::vector<Node>& nodes, const std::vector<Edge>& edges) {
  std::vector<std::size_t> parent(nodes.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto at = [&](int id) {
    return static_cast<std::size_t>(std::find_if(nodes.begin(), nodes.end(), [&](const Node& n) { return n.id == id; }) -
                                    nodes.begin());
  };
  const auto root = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x];
    return x;
  };
  const auto weight = [&](const Edge& e) {
    const Vec2 a = nodes[at(e.first)].pos, b = nodes[at(e.second)].pos;
    return link_weight(std::hypot(a.x - b.x, a.y - b.y));
  };
  std::vector<Edge> sorted = edges;
  std::sort(sorted.begin(), sorted.end(), [&](const Edge& a, const Edge& b) {
    return weight(a) != weight(b) ? weight(a) < weight(b) : a < b;
  });
  std::vector<Edge> tree;
  for (const auto& e : sorted) {
    const std::size_t ra = root(at(e.first)), rb = root(at(e.second));
    if (ra == rb) continue;
    parent[rb] = ra;
    tree.push_back(e);
  }
  std::sort(tree.begin(), tree.end());
  return tree;
}

RC_GTEST_PROP(GraphProperty, SpanningForestIsKruskalsInWeightThenIdOrder, ()) {
  const auto nodes = random_nodes();
  const auto all = communication_edges(nodes, kRange);
  std::vector<Edge> edges;  // a random subset, in a random order
  for (const auto& e : all)
    if (*rc::gen::inRange(0, 4) != 0) edges.push_back(e);
  for (int i = static_cast<int>(edges.size()) - 1; i > 0; --i) std::swap(edges[i], edges[*rc::gen::inRange(0, i + 1)]);
  RC_ASSERT(minimum_spanning_forest(nodes, edges) == kruskal(nodes, edges));
}

}  // namespace
}  // namespace swarm
