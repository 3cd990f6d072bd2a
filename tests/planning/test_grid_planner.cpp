#include <gtest/gtest.h>

#include <cmath>
#include <queue>
#include <tuple>

#include "TestGrids.hpp"
#include "ridgeline/planning/GridPlanner.hpp"

namespace ridgeline::planning {
namespace {

using grid::CostGrid;
using grid::Index;

// A plain Dijkstra written independently of the planner: the reference for optimal costs.
double dijkstra_cost(const CostGrid& grid, const SearchParams& p, const Index& start, const Index& goal) {
  const auto& geo = grid.geometry;
  auto mult = [&](const Index& c) -> double {
    if (!geo.contains(c)) {
      return INFINITY;
    }
    float v = grid.at(c);
    if (std::isnan(v)) {
      if (p.unknown_policy == UnknownPolicy::kLethal) {
        return INFINITY;
      }
      v = p.unknown_policy == UnknownPolicy::kFree ? 0.0F : p.unknown_cost;
    }
    // The model keeps its per-metre multipliers as floats; mirror that rounding exactly.
    return std::isinf(v) ? INFINITY : static_cast<double>(1.0F + static_cast<float>(p.cost_weight) * v);
  };
  std::vector<Index> steps{{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  if (p.connectivity == Connectivity::kEight) {
    steps.insert(steps.end(), {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}});
  }
  return test::dijkstra(geo, start, goal, steps, [&](const Index& c, const Index& s) -> double {
    const Index n = c + s;
    if (std::isinf(mult(n))) {
      return INFINITY;
    }
    if (s.x() != 0 && s.y() != 0 && !p.allow_corner_cutting &&
        (std::isinf(mult(c + Index(s.x(), 0))) || std::isinf(mult(c + Index(0, s.y()))))) {
      return INFINITY;
    }
    const double len = (s.x() != 0 && s.y() != 0 ? std::sqrt(2.0) : 1.0) * geo.resolution_m;
    return len * 0.5 * (mult(c) + mult(n));
  });
}

// Checks that a path is connected, stays on unblocked cells, and cuts no corner when forbidden;
// returns its cost recomputed from the grid.
double check_path(const CostModel& model, const SearchParams& p, const std::vector<Index>& path) {
  double cost = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    EXPECT_FALSE(model.blocked(path[i])) << "path enters a blocked cell at step " << i;
    if (i == 0) {
      continue;
    }
    const Index d = path[i] - path[i - 1];
    EXPECT_LE(d.abs().maxCoeff(), 1) << "path jumps at step " << i;
    const bool diagonal = d.x() != 0 && d.y() != 0;
    if (p.connectivity == Connectivity::kFour) {
      EXPECT_FALSE(diagonal) << "diagonal step in a 4-connected search";
    }
    if (diagonal && !p.allow_corner_cutting) {
      EXPECT_FALSE(model.blocked(path[i - 1] + Index(d.x(), 0)) || model.blocked(path[i - 1] + Index(0, d.y())))
          << "corner cut at step " << i;
    }
    // The step rule itself (a segment through a cut corner is blocked for segment_cost).
    const double len = (diagonal ? std::sqrt(2.0) : 1.0) * model.geometry().resolution_m;
    cost += len * 0.5 * (static_cast<double>(model.multiplier(path[i - 1])) + model.multiplier(path[i]));
  }
  return cost;
}

struct Setting {
  Connectivity connectivity;
  bool corner_cutting;
  bool costs;
  Heuristic heuristic;
};

class AStarMatchesDijkstra : public ::testing::TestWithParam<Setting> {};

TEST_P(AStarMatchesDijkstra, OnSeededRandomGrids) {
  const Setting s = GetParam();
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 120; ++seed) {
    const int w = 8 + static_cast<int>(seed % 23);
    const int h = 6 + static_cast<int>((seed * 7) % 19);
    const CostGrid grid = test::random_grid(seed, w, h, 0.1 + 0.03 * (seed % 10), s.costs, 0.5 + 0.25 * (seed % 3));
    SearchParams p;
    p.connectivity = s.connectivity;
    p.allow_corner_cutting = s.corner_cutting;
    p.heuristic = s.heuristic;
    p.cost_weight = s.costs ? 2.0 : 1.0;
    GridPlanner planner(grid, p);
    Random rng(seed * 31);
    for (int q = 0; q < 4; ++q) {                      // several queries reuse one planner
      const int a_second = rng.uniform_int(0, h - 1);  // drawn first, as gcc evaluated the arguments
      const int a_first = rng.uniform_int(0, w - 1);
      const Index a(a_first, a_second);
      const int b_second = rng.uniform_int(0, h - 1);  // drawn first, as gcc evaluated the arguments
      const int b_first = rng.uniform_int(0, w - 1);
      const Index b(b_first, b_second);
      const PlanResult r = planner.plan(a, b);
      if (planner.cost_model().blocked(a) || planner.cost_model().blocked(b)) {
        EXPECT_NE(r.status, PlanStatus::kFound);
        continue;
      }
      const double ref = dijkstra_cost(grid, p, a, b);
      if (std::isinf(ref)) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath) << "seed " << seed;
        continue;
      }
      ASSERT_EQ(r.status, PlanStatus::kFound) << "seed " << seed;
      ++found;
      EXPECT_NEAR(r.stats.cost, ref, 1e-9 * std::max(1.0, ref)) << "seed " << seed << " query " << q;
      EXPECT_NEAR(check_path(planner.cost_model(), p, r.cells), r.stats.cost, 1e-9 * std::max(1.0, ref));
      EXPECT_TRUE((r.cells.front() == a).all());
      EXPECT_TRUE((r.cells.back() == b).all());
    }
  }
  EXPECT_GT(found, 150);  // the comparison must actually have happened on most queries
}

INSTANTIATE_TEST_SUITE_P(AllConnectivities, AStarMatchesDijkstra,
                         ::testing::Values(Setting{Connectivity::kEight, false, false, Heuristic::kEuclidean},
                                           Setting{Connectivity::kEight, false, true, Heuristic::kEuclidean},
                                           Setting{Connectivity::kEight, true, false, Heuristic::kOctile},
                                           Setting{Connectivity::kEight, true, true, Heuristic::kOctile},
                                           Setting{Connectivity::kEight, false, true, Heuristic::kOctile},
                                           Setting{Connectivity::kFour, false, false, Heuristic::kEuclidean},
                                           Setting{Connectivity::kFour, false, true, Heuristic::kOctile}),
                         [](const ::testing::TestParamInfo<Setting>& param_info) {
                           const Setting& s = param_info.param;
                           return std::string(s.connectivity == Connectivity::kFour ? "four" : "eight") +
                                  (s.corner_cutting ? "_cutting" : "") + (s.costs ? "_costs" : "_binary") +
                                  (s.heuristic == Heuristic::kOctile ? "_octile" : "_euclidean");
                         });

TEST(GridPlanner, UnknownPolicies) {
  CostGrid grid = test::empty_grid(5, 1);
  grid.at(Index(2, 0)) = CostGrid::kUnknown;
  SearchParams p;
  EXPECT_EQ(plan(grid, Index(0, 0), Index(4, 0), p).status, PlanStatus::kNoPath);
  p.unknown_policy = UnknownPolicy::kFree;
  EXPECT_NEAR(plan(grid, Index(0, 0), Index(4, 0), p).stats.cost, 4.0, 1e-12);
  p.unknown_policy = UnknownPolicy::kCost;
  p.unknown_cost = 1.0F;
  p.cost_weight = 3.0;
  // Two half-steps through the unknown cell cost (1 + 3) / 2 more each.
  EXPECT_NEAR(plan(grid, Index(0, 0), Index(4, 0), p).stats.cost, 4.0 + 3.0, 1e-12);
}

TEST(GridPlanner, Statuses) {
  CostGrid grid = test::empty_grid(10, 10);
  for (int y = 0; y < 10; ++y) {
    grid.at(Index(5, y)) = CostGrid::kLethal;  // a wall: left and right halves are disconnected
  }
  GridPlanner planner(grid, SearchParams{});
  EXPECT_EQ(planner.plan(Index(-1, 0), Index(1, 1)).status, PlanStatus::kOutOfBounds);
  EXPECT_EQ(planner.plan(Index(0, 0), Index(10, 1)).status, PlanStatus::kOutOfBounds);
  EXPECT_EQ(planner.plan(Index(5, 3), Index(1, 1)).status, PlanStatus::kStartBlocked);
  EXPECT_EQ(planner.plan(Index(1, 1), Index(5, 2)).status, PlanStatus::kGoalBlocked);
  const PlanResult none = planner.plan(Index(1, 1), Index(8, 8));
  EXPECT_EQ(none.status, PlanStatus::kNoPath);
  EXPECT_EQ(none.stats.expanded, 50U);  // the whole left half, and nothing else
  EXPECT_FALSE(none.message.empty());
  const PlanResult same = planner.plan(Index(2, 2), Index(2, 2));
  ASSERT_EQ(same.status, PlanStatus::kFound);
  EXPECT_EQ(same.cells.size(), 1U);
  EXPECT_EQ(same.stats.cost, 0.0);

  SearchParams budget;
  budget.max_expansions = 5;
  GridPlanner limited(grid, budget);
  const PlanResult spent = limited.plan(Index(0, 0), Index(4, 9));
  EXPECT_EQ(spent.status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(spent.stats.expanded, 5U);
}

TEST(GridPlanner, TimeBudget) {
  const CostGrid grid = test::random_grid(3, 400, 400, 0.0, true);
  SearchParams p;
  p.max_time_s = 1e-9;  // spent at the first check, after 256 expansions
  const PlanResult r = plan(grid, Index(0, 0), Index(399, 399), p);
  EXPECT_EQ(r.status, PlanStatus::kBudgetExhausted);
  EXPECT_EQ(r.stats.expanded, 256U);
}

TEST(GridPlanner, GoalTolerance) {
  CostGrid grid = test::empty_grid(20, 3);
  grid.at(Index(19, 1)) = CostGrid::kLethal;
  SearchParams p;
  EXPECT_EQ(plan(grid, Index(0, 1), Index(19, 1), p).status, PlanStatus::kGoalBlocked);
  p.goal_tolerance_m = 1.0;
  const PlanResult r = plan(grid, Index(0, 1), Index(19, 1), p);
  ASSERT_EQ(r.status, PlanStatus::kFound);
  EXPECT_TRUE((r.cells.back() == Index(18, 1)).all());
}

TEST(GridPlanner, MetricQueriesUseTheGridFrame) {
  grid::GridGeometry g;
  g.width = 10;
  g.height = 10;
  g.resolution_m = 0.5;
  g.origin_m = grid::Position(-2.0, 3.0);
  CostGrid grid(g);
  GridPlanner planner(grid, SearchParams{});
  const PlanResult r = planner.plan(grid::Position(-1.9, 3.1), grid::Position(2.9, 3.1));
  ASSERT_TRUE(r.found());
  EXPECT_TRUE((r.cells.front() == Index(0, 0)).all());
  EXPECT_TRUE((r.cells.back() == Index(9, 0)).all());
  EXPECT_NEAR(r.stats.length_m, 4.5, 1e-12);
}

TEST(GridPlanner, InadmissibleVariantsStillFindValidPaths) {
  for (const auto a : {Algorithm::kImprovedHeuristic, Algorithm::kExpWeighted, Algorithm::kImprovedExpWeighted}) {
    for (const auto w : {ExpWeight::kNormalized, ExpWeight::kLiteral}) {
      for (std::uint64_t seed = 1; seed <= 30; ++seed) {
        const CostGrid grid = test::random_grid(seed, 30, 30, 0.25, seed % 2 == 0);
        SearchParams p;
        p.algorithm = a;
        p.exp_weight = w;
        GridPlanner planner(grid, p);
        SearchParams optimal_params;
        GridPlanner optimal(grid, optimal_params);
        const Index s(0, 0);
        const Index t(29, 29);
        const PlanResult r = planner.plan(s, t);
        const PlanResult o = optimal.plan(s, t);
        ASSERT_EQ(r.found(), o.found());  // completeness does not depend on the evaluation
        if (r.found()) {
          EXPECT_GE(r.stats.cost, o.stats.cost - 1e-9);  // never better than optimal
          check_path(planner.cost_model(), p, r.cells);
        }
      }
    }
  }
}

}  // namespace
}  // namespace ridgeline::planning
