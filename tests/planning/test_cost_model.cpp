#include <gtest/gtest.h>

#include <cmath>

#include "TestGrids.hpp"
#include "ridgeline/planning/CostModel.hpp"

namespace ridgeline::planning {
namespace {

using grid::CostGrid;
using grid::Index;

using test::empty_grid;

TEST(CostModel, FreeSegmentCostsItsLength) {
  const CostModel m(empty_grid(20, 20, 0.5), SearchParams{});
  EXPECT_NEAR(m.segment_cost(Index(1, 1), Index(13, 6)), 0.5 * std::hypot(12.0, 5.0), 1e-12);
  EXPECT_NEAR(m.segment_cost(Index(3, 3), Index(3, 3)), 0.0, 1e-12);
  EXPECT_NEAR(m.segment_cost(Index(19, 0), Index(0, 19)), 0.5 * std::hypot(19.0, 19.0), 1e-12);
}

TEST(CostModel, IntegralWeighsEachCellByItsLength) {
  CostGrid grid = empty_grid(5, 1);
  grid.at(Index(2, 0)) = 1.0F;
  SearchParams p;
  p.cost_weight = 2.0;
  const CostModel m(grid, p);
  // From the centre of cell 0 to the centre of cell 4: a full metre inside the cell of cost 1.
  EXPECT_NEAR(m.segment_cost(Index(0, 0), Index(4, 0)), 4.0 + 2.0, 1e-12);
  // Ending at the costly cell's centre: half a metre inside it.
  EXPECT_NEAR(m.segment_cost(Index(0, 0), Index(2, 0)), 2.0 + 1.0, 1e-12);
}

TEST(CostModel, SupercoverSeesBothCellsBesideACorner) {
  CostGrid grid = empty_grid(3, 3);
  grid.at(Index(1, 0)) = CostGrid::kLethal;  // beside the corner between (0,0) and (1,1)
  const CostModel m(grid, SearchParams{});
  EXPECT_FALSE(m.line_of_sight(Index(0, 0), Index(1, 1)));
  EXPECT_FALSE(m.line_of_sight(Index(0, 0), Index(2, 2)));
  EXPECT_TRUE(m.line_of_sight(Index(0, 1), Index(1, 2)));
  EXPECT_TRUE(m.line_of_sight(Index(0, 1), Index(2, 2)));  // passes (1, 1) and (1, 2) only
}

TEST(CostModel, SupercoverMatchesBruteForceSampling) {
  // Every cell a dense sampling of the segment meets (away from exact corners) must be checked.
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const CostGrid grid = test::random_grid(seed, 25, 25, 0.08, false);
    const CostModel m(grid, SearchParams{});
    Random rng(seed);
    const int a_second = rng.uniform_int(0, 24);  // drawn first, as gcc evaluated the arguments
    const int a_first = rng.uniform_int(0, 24);
    const Index a(a_first, a_second);
    const int b_second = rng.uniform_int(0, 24);  // drawn first, as gcc evaluated the arguments
    const int b_first = rng.uniform_int(0, 24);
    const Index b(b_first, b_second);
    bool hit = m.blocked(a) || m.blocked(b);
    const int samples = 20000;
    for (int i = 0; i <= samples && !hit; ++i) {
      const double t = static_cast<double>(i) / samples;
      const double x = a.x() + 0.5 + t * (b.x() - a.x());
      const double y = a.y() + 0.5 + t * (b.y() - a.y());
      hit = m.blocked(Index(static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))));
    }
    if (hit) {
      EXPECT_FALSE(m.line_of_sight(a, b)) << "seed " << seed;
    }
    if (m.line_of_sight(a, b)) {
      EXPECT_NEAR(m.segment_cost(a, b), std::hypot(b.x() - a.x(), b.y() - a.y()), 1e-9);
    }
  }
}

TEST(CostModel, OutsideAndLethalAreBlocked) {
  CostGrid grid = empty_grid(4, 4);
  grid.at(Index(2, 2)) = CostGrid::kLethal;
  const CostModel m(grid, SearchParams{});
  EXPECT_TRUE(m.blocked(Index(-1, 0)));
  EXPECT_TRUE(m.blocked(Index(0, 4)));
  EXPECT_TRUE(m.blocked(Index(2, 2)));
  EXPECT_TRUE(std::isinf(m.segment_cost(Index(0, 2), Index(3, 2))));
}

TEST(CostModel, RejectsInconsistentInput) {
  CostGrid grid = empty_grid(4, 4);
  grid.cost.pop_back();
  EXPECT_THROW(CostModel(grid, SearchParams{}), std::invalid_argument);
  SearchParams p;
  p.cost_weight = -1.0;
  EXPECT_THROW(CostModel(empty_grid(2, 2), p), std::invalid_argument);
}

}  // namespace
}  // namespace ridgeline::planning
