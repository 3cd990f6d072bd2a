#include <gtest/gtest.h>

#include "ridgeline/planning/GridPlanner.hpp"
#include "ridgeline/planning/PaperMaps.hpp"
#include "ridgeline/planning/PathPruning.hpp"

namespace ridgeline::planning {
namespace {

PlanResult run(const PaperMap& m, Algorithm a) {
  SearchParams p;
  p.algorithm = a;
  return plan(m.grid, m.start, m.goal, p);
}

// The shape of the paper's Table 1, not its numbers: the improved variants search a fraction of
// the traditional nodes, and exponential weighting alone gives a longer path than the optimum.
TEST(PaperMaps, LShapeHasThePapersShape) {
  const PaperMap m = paper_l_shape_map();
  const PlanResult astar = run(m, Algorithm::kAStar);
  const PlanResult improved = run(m, Algorithm::kImprovedHeuristic);
  const PlanResult exp = run(m, Algorithm::kExpWeighted);
  const PlanResult iexp = run(m, Algorithm::kImprovedExpWeighted);
  ASSERT_TRUE(astar.found() && improved.found() && exp.found() && iexp.found());
  EXPECT_LT(improved.stats.expanded, 0.7 * astar.stats.expanded);
  EXPECT_LT(iexp.stats.expanded, 0.5 * astar.stats.expanded);
  EXPECT_LT(exp.stats.expanded, astar.stats.expanded);
  EXPECT_GT(exp.stats.length_m, astar.stats.length_m + 1.0);
  EXPECT_LE(astar.stats.length_m, improved.stats.length_m + 1e-9);
  EXPECT_LE(iexp.stats.length_m, exp.stats.length_m + 1e-9);
}

TEST(PaperMaps, MountainMapIsDeterministicAndPruningHelps) {
  const PaperMap a = paper_mountain_map(7);
  const PaperMap b = paper_mountain_map(7);
  ASSERT_EQ(a.grid.cost, b.grid.cost);
  EXPECT_TRUE((a.start == grid::Index(0, 26)).all());
  EXPECT_TRUE((a.goal == grid::Index(35, 20)).all());
  for (const auto alg :
       {Algorithm::kAStar, Algorithm::kImprovedHeuristic, Algorithm::kExpWeighted, Algorithm::kImprovedExpWeighted}) {
    SearchParams p;
    p.algorithm = alg;
    GridPlanner planner(a.grid, p);
    const PlanResult r = planner.plan(a.start, a.goal);
    ASSERT_TRUE(r.found());
    const PrunedPath pruned = prune_path(planner.cost_model(), r.cells);
    EXPECT_LT(pruned.inflections_after, pruned.inflections_before);
    EXPECT_LT(pruned.length_after_m, pruned.length_before_m);
  }
}

}  // namespace
}  // namespace ridgeline::planning
