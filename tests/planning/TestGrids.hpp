#pragma once

#include <cstdint>

#include "ridgeline/terrain/CostGrid.hpp"
#include "ridgeline/terrain/Random.hpp"

namespace ridgeline::test {

//! A free grid of width x height cells.
inline terrain::CostGrid empty_grid(int width, int height, double resolution_m = 1.0) {
  terrain::GridGeometry g;
  g.width = width;
  g.height = height;
  g.resolution_m = resolution_m;
  return terrain::CostGrid(g);
}

//! A seeded random grid: `blocked` fraction of lethal cells, and with `with_costs` a random cost
//! in [0, 1) on the free ones.
inline terrain::CostGrid random_grid(std::uint64_t seed, int width, int height, double blocked, bool with_costs,
                                     double resolution_m = 1.0) {
  terrain::CostGrid grid = empty_grid(width, height, resolution_m);
  Random rng(seed);
  for (auto& c : grid.cost) {
    if (rng.uniform() < blocked) {
      c = terrain::CostGrid::kLethal;
    } else if (with_costs) {
      c = static_cast<float>(rng.uniform());
    }
  }
  return grid;
}

}  // namespace ridgeline::test
