#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/grid/Random.hpp"

namespace ridgeline::test {

//! A free grid of width x height cells.
inline grid::CostGrid empty_grid(int width, int height, double resolution_m = 1.0) {
  grid::GridGeometry g;
  g.width = width;
  g.height = height;
  g.resolution_m = resolution_m;
  return grid::CostGrid(g);
}

//! A seeded random grid: `blocked` fraction of lethal cells, and with `with_costs` a random cost
//! in [0, 1) on the free ones.
inline grid::CostGrid random_grid(std::uint64_t seed, int width, int height, double blocked, bool with_costs,
                                  double resolution_m = 1.0) {
  grid::CostGrid grid = empty_grid(width, height, resolution_m);
  Random rng(seed);
  for (auto& c : grid.cost) {
    if (rng.uniform() < blocked) {
      c = grid::CostGrid::kLethal;
    } else if (with_costs) {
      c = static_cast<float>(rng.uniform());
    }
  }
  return grid;
}

/**
 * A plain Dijkstra (std::priority_queue, lazy deletion), the reference for optimal costs: from each
 * cell every step of `steps` costs edge(cell, step), +infinity when not allowed (edge must also
 * refuse steps that leave the grid). Returns the cost to `goal`, +infinity when unreachable.
 */
template <class Edge>
double dijkstra(const grid::GridGeometry& geo, const grid::Index& start, const grid::Index& goal,
                const std::vector<grid::Index>& steps, const Edge& edge) {
  std::vector<double> dist(geo.cell_count(), INFINITY);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  dist[geo.linear(start)] = 0.0;
  q.push({0.0, geo.linear(start)});
  while (!q.empty()) {
    const auto [d, i] = q.top();
    q.pop();
    if (d > dist[i]) {
      continue;
    }
    const grid::Index c = geo.cell_of_linear(i);
    if ((c == goal).all()) {
      return d;
    }
    for (const grid::Index& s : steps) {
      const double e = edge(c, s);
      if (std::isinf(e)) {
        continue;
      }
      const std::size_t j = geo.linear(c + s);
      if (d + e < dist[j]) {
        dist[j] = d + e;
        q.push({d + e, j});
      }
    }
  }
  return INFINITY;
}

}  // namespace ridgeline::test
