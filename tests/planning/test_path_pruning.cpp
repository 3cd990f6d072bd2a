#include <gtest/gtest.h>

#include <cmath>

#include "TestGrids.hpp"
#include "ridgeline/planning/GridPlanner.hpp"
#include "ridgeline/planning/PathPruning.hpp"

namespace ridgeline::planning {
namespace {

using grid::CostGrid;
using grid::Index;

TEST(PathPruning, StraightensAnOpenGrid) {
  const CostGrid grid = test::empty_grid(30, 30);
  GridPlanner planner(grid, SearchParams{});
  const PlanResult r = planner.plan(Index(0, 0), Index(29, 10));
  ASSERT_TRUE(r.found());
  const PrunedPath p = prune_path(planner.cost_model(), r.cells);
  ASSERT_EQ(p.waypoints.size(), 2U);
  EXPECT_EQ(p.inflections_after, 0U);
  EXPECT_NEAR(p.length_after_m, std::hypot(29.0, 10.0), 1e-12);
  EXPECT_LT(p.length_after_m, p.length_before_m);
}

TEST(PathPruning, KeepsTheCornerAroundAWall) {
  CostGrid grid = test::empty_grid(20, 20);
  for (int y = 0; y < 15; ++y) {
    grid.at(Index(10, y)) = CostGrid::kLethal;
  }
  GridPlanner planner(grid, SearchParams{});
  const PlanResult r = planner.plan(Index(2, 2), Index(18, 2));
  ASSERT_TRUE(r.found());
  const PrunedPath p = prune_path(planner.cost_model(), r.cells);
  EXPECT_GE(p.waypoints.size(), 3U);
  for (std::size_t i = 1; i < p.waypoints.size(); ++i) {
    EXPECT_TRUE(planner.cost_model().line_of_sight(p.waypoints[i - 1], p.waypoints[i]));
  }
}

TEST(PathPruning, NeverCostlierAndAlwaysCollisionFree) {
  int pruned_some = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const bool costs = seed % 2 == 0;
    const CostGrid grid = test::random_grid(seed, 40, 32, 0.22, costs, 0.5);
    SearchParams params;
    params.cost_weight = 4.0;
    params.algorithm = static_cast<Algorithm>(seed % 4);
    GridPlanner planner(grid, params);
    const PlanResult r = planner.plan(Index(0, 0), Index(39, 31));
    if (!r.found()) {
      continue;
    }
    const PrunedPath p = prune_path(planner.cost_model(), r.cells);
    ASSERT_GE(p.waypoints.size(), 2U);
    EXPECT_TRUE((p.waypoints.front() == r.cells.front()).all());
    EXPECT_TRUE((p.waypoints.back() == r.cells.back()).all());
    double cost = 0.0;
    for (std::size_t i = 1; i < p.waypoints.size(); ++i) {
      const double c = planner.cost_model().segment_cost(p.waypoints[i - 1], p.waypoints[i]);
      ASSERT_TRUE(std::isfinite(c)) << "seed " << seed << ": pruned segment " << i << " hits a lethal cell";
      cost += c;
    }
    EXPECT_NEAR(cost, p.cost_after, 1e-9 * cost);
    EXPECT_LE(p.cost_after, p.cost_before * (1 + 1e-9)) << "seed " << seed;
    EXPECT_NEAR(p.cost_before, r.stats.cost, 1e-9 * r.stats.cost);
    EXPECT_LE(p.length_after_m, p.length_before_m + 1e-9);
    EXPECT_LE(p.inflections_after, p.inflections_before);
    pruned_some += p.inflections_after < p.inflections_before ? 1 : 0;
  }
  EXPECT_GT(pruned_some, 50);
}

TEST(PathPruning, CostlyShortcutIsRefused) {
  // A band of costly cells between two points: the straight line is free of lethal cells but
  // costs more than going around, so it must not replace the path.
  CostGrid grid = test::empty_grid(21, 9);
  for (int y = 0; y < 7; ++y) {
    grid.at(Index(10, y)) = 1.0F;
  }
  SearchParams params;
  params.cost_weight = 50.0;
  GridPlanner planner(grid, params);
  const PlanResult r = planner.plan(Index(0, 0), Index(20, 0));
  ASSERT_TRUE(r.found());
  const PrunedPath p = prune_path(planner.cost_model(), r.cells);
  EXPECT_LE(p.cost_after, p.cost_before * (1 + 1e-9));
  EXPECT_GT(p.waypoints.size(), 2U);
}

TEST(PathPruning, InflectionIndicesIncludeEnds) {
  const std::vector<Index> path{Index(0, 0), Index(1, 0), Index(2, 0), Index(3, 1), Index(4, 2), Index(4, 3)};
  const auto idx = inflection_indices(path);
  ASSERT_EQ(idx.size(), 4U);
  EXPECT_EQ(idx[0], 0U);
  EXPECT_EQ(idx[1], 2U);
  EXPECT_EQ(idx[2], 4U);
  EXPECT_EQ(idx[3], 5U);
}

}  // namespace
}  // namespace ridgeline::planning
