#include <gtest/gtest.h>

#include <cmath>

#include "ridgeline/grid/DistanceTransform.hpp"
#include "ridgeline/grid/Random.hpp"

namespace ridgeline::grid {
namespace {

TEST(DistanceTransform, MatchesBruteForce) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    grid::GridGeometry g;
    g.width = 5 + static_cast<int>(seed % 17);
    g.height = 3 + static_cast<int>((seed * 5) % 13);
    g.resolution_m = 0.25 * (1 + seed % 3);
    Random rng(seed);
    std::vector<std::uint8_t> obstacle(g.cell_count());
    for (auto& o : obstacle) {
      o = rng.uniform() < 0.05 ? 1 : 0;
    }
    const auto d = grid::distance_transform(g, obstacle);
    for (std::size_t i = 0; i < obstacle.size(); ++i) {
      double best = INFINITY;
      const grid::Index a = g.cell_of_linear(i);
      for (std::size_t j = 0; j < obstacle.size(); ++j) {
        if (obstacle[j] != 0) {
          const grid::Index b = g.cell_of_linear(j);
          best = std::min(best, std::hypot(a.x() - b.x(), a.y() - b.y()) * g.resolution_m);
        }
      }
      if (std::isinf(best)) {
        EXPECT_TRUE(std::isinf(d[i]));
      } else {
        EXPECT_NEAR(d[i], best, 1e-5) << "seed " << seed << " cell " << i;
      }
    }
  }
}

TEST(DistanceTransform, InflateLethalUsesTheRadius) {
  grid::GridGeometry g;
  g.width = 21;
  g.height = 21;
  g.resolution_m = 0.5;
  grid::CostGrid grid(g);
  grid.at(grid::Index(10, 10)) = grid::CostGrid::kLethal;
  const grid::CostGrid inflated = grid::inflate_lethal(grid, 1.0);  // two cells
  int lethal = 0;
  for (int y = 0; y < 21; ++y) {
    for (int x = 0; x < 21; ++x) {
      const bool inside = std::hypot(x - 10, y - 10) <= 2.0;
      EXPECT_EQ(grid::CostGrid::is_lethal(inflated.at(grid::Index(x, y))), inside) << x << "," << y;
      lethal += inside ? 1 : 0;
    }
  }
  EXPECT_EQ(lethal, 13);
}

}  // namespace
}  // namespace ridgeline::grid
