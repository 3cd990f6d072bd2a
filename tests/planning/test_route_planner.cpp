// plan_route: the global route in one call, against the steps it stands for done one by one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "TestGrids.hpp"
#include "ridgeline/grid/DistanceTransform.hpp"
#include "ridgeline/planning/GridPlanner.hpp"
#include "ridgeline/planning/PathPruning.hpp"
#include "ridgeline/planning/RoutePlanner.hpp"

namespace rp = ridgeline::planning;
namespace rg = ridgeline::grid;
using ridgeline::test::empty_grid;
using ridgeline::test::random_grid;

namespace {

// A 60 x 40 grid of 0.5 m cells with a wall across x = 30 open only near the top.
rg::CostGrid walled() {
  rg::CostGrid grid = empty_grid(60, 40, 0.5);
  for (int y = 0; y < 32; ++y) {
    grid.at(rg::Index(30, y)) = rg::CostGrid::kLethal;
  }
  return grid;
}

bool same_cells(const std::vector<rg::Index>& a, const std::vector<rg::Index>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const rg::Index& p, const rg::Index& q) { return (p == q).all(); });
}

}  // namespace

TEST(RoutePlanner, IsTheInflatedSearchAndItsPruningInMetres) {
  int found = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    rg::CostGrid grid = random_grid(seed, 50, 40, seed == 6 ? 0.3 : 0.015, true, 0.5);
    const rp::Position start(1.2, 1.3);
    const rp::Position goal(23.6, 18.9);
    for (std::size_t i = 0; i < grid.cost.size() && seed != 6; ++i) {  // room to stand at both ends
      const rp::Position c = grid.geometry.center(grid.geometry.cell_of_linear(i));
      if ((c - start).norm() < 1.5 || (c - goal).norm() < 1.5) {
        grid.cost[i] = 0.0F;
      }
    }
    rp::RouteParams params;
    params.inflation_m = 0.6;
    const rp::Route route = rp::plan_route(grid, start, goal, {}, params);
    // The same steps one by one.
    const rg::CostGrid inflated = rg::inflate_lethal(grid, 0.6);
    EXPECT_EQ(route.grid.cost, inflated.cost);
    rp::GridPlanner planner(inflated, params.search);
    const rp::PlanResult direct = planner.plan(start, goal);
    ASSERT_EQ(route.result.status, direct.status) << "seed " << seed;
    EXPECT_FALSE(route.terrain);
    if (!direct.found()) {
      EXPECT_FALSE(route.pruned);
      EXPECT_TRUE(route.plan.path.empty());
      continue;
    }
    ++found;
    EXPECT_TRUE(same_cells(route.result.cells, direct.cells));
    ASSERT_TRUE(route.pruned);
    const rp::PrunedPath pruned = rp::prune_path(planner.cost_model(), direct.cells);
    EXPECT_TRUE(same_cells(route.pruned->waypoints, pruned.waypoints));
    // In metres: start, every cell centre, goal; the sub-goals end at the goal.
    ASSERT_EQ(route.plan.path.size(), direct.cells.size() + 2);
    EXPECT_EQ(route.plan.path.front(), start);
    EXPECT_EQ(route.plan.path.back(), goal);
    EXPECT_EQ(route.plan.path[1], grid.geometry.center(direct.cells.front()));
    EXPECT_EQ(route.plan.waypoints.front(), start);
    EXPECT_EQ(route.plan.waypoints.back(), goal);
    EXPECT_LE(route.plan.waypoints.size(), pruned.waypoints.size() + 2);
  }
  EXPECT_EQ(found, 5);  // seed 6 is too cluttered for a route once inflated
}

TEST(RoutePlanner, AMarkClosesTheWayThroughAndTheRouteGoesAround) {
  const rg::CostGrid grid = walled();
  const rp::Position start(5.0, 17.0);
  const rp::Position goal(25.0, 17.0);
  rp::RouteParams params;
  const rp::Route open = rp::plan_route(grid, start, goal, {}, params);
  ASSERT_TRUE(open.result.found());
  // A mark in the gap (x = 15 m, y 16-20 m) leaves no way through the wall.
  params.marks = {rp::Position(15.25, 18.0)};
  params.mark_radius_m = 2.5;
  const rp::Route closed = rp::plan_route(grid, start, goal, {}, params);
  EXPECT_EQ(closed.result.status, rp::PlanStatus::kNoPath);
  // A smaller mark on the open route's way: the route keeps out of its disc.
  params.marks = {rp::Position(15.25, 17.0)};
  params.mark_radius_m = 0.8;
  const rp::Route around = rp::plan_route(grid, start, goal, {}, params);
  ASSERT_TRUE(around.result.found());
  for (const rg::Index& c : around.result.cells) {
    EXPECT_GT((grid.geometry.center(c) - params.marks[0]).norm(), params.mark_radius_m);
  }
  EXPECT_GT(around.result.stats.length_m, open.result.stats.length_m);
}

TEST(RoutePlanner, SnapsABlockedStartOrGoalToTheNearestFreeCell) {
  const rg::CostGrid grid = walled();
  rp::RouteParams params;
  params.inflation_m = 1.0;
  const rp::Position start(14.6, 5.0);  // 0.35 m from the wall's cells: inside the inflated band
  const rp::Position goal(25.0, 5.0);
  const rp::Route blocked = rp::plan_route(grid, start, goal, {}, params);
  EXPECT_EQ(blocked.result.status, rp::PlanStatus::kStartBlocked);
  params.snap_to_free = true;
  const rp::Route snapped = rp::plan_route(grid, start, goal, {}, params);
  ASSERT_TRUE(snapped.result.found()) << snapped.result.message;
  EXPECT_FALSE((snapped.start == grid.geometry.cell_at(start)).all());
  // The nearest free cell of the inflated grid, by brute force.
  double nearest = INFINITY;
  for (int y = 0; y < grid.geometry.height; ++y) {
    for (int x = 0; x < grid.geometry.width; ++x) {
      const rg::Index q(x, y);
      if (!std::isinf(snapped.grid.at(q))) {
        nearest = std::min(nearest, (grid.geometry.center(q) - start).norm());
      }
    }
  }
  EXPECT_DOUBLE_EQ((grid.geometry.center(snapped.start) - start).norm(), nearest);
  EXPECT_EQ(snapped.plan.path.front(), start);  // the route still begins where the vehicle stands
}

TEST(RoutePlanner, DirectionAwareWithAVehicleAndMeasuredWithElevationAlone) {
  rg::CostGrid grid = empty_grid(40, 30, 1.0);
  std::vector<float> elevation(grid.cost.size());
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) {
      elevation[static_cast<std::size_t>(y) * 40 + x] = static_cast<float>(0.25 * x);  // 14 deg along x
    }
  }
  const rp::Position start(1.5, 15.5);
  const rp::Position goal(38.5, 15.5);
  rp::RouteParams params;
  // Elevation without a vehicle: the isotropic search, the terrain kept to measure the route.
  const rp::Route measured = rp::plan_route(grid, start, goal, elevation, params);
  ASSERT_TRUE(measured.result.found());
  ASSERT_TRUE(measured.terrain);
  EXPECT_TRUE(measured.terrain->has_elevation());
  // Straight moves along x climb 0.25 m per metre: atan(0.25) = 14.04 deg, the route's steepest.
  EXPECT_NEAR(rp::measure_path(*measured.terrain, measured.result.cells).max_climb_deg, std::atan(0.25) * 180.0 / M_PI,
              0.01);
  // A vehicle that climbs at most 12 degrees (diagonals, 10 deg, are within): the direction-aware search,
  // as GridPlanner(TerrainCost).
  rp::VehicleParams vehicle;
  vehicle.max_climb_deg = 12.0;
  params.vehicle = vehicle;
  const rp::Route aware = rp::plan_route(grid, start, goal, elevation, params);
  const rp::TerrainCost terrain(grid, elevation, vehicle, params.search);
  const rp::PlanResult direct = rp::GridPlanner(terrain).plan(start, goal);
  ASSERT_EQ(aware.result.status, direct.status);
  ASSERT_TRUE(aware.result.found());
  EXPECT_TRUE(same_cells(aware.result.cells, direct.cells));
  EXPECT_LE(rp::measure_path(*aware.terrain, aware.result.cells).max_climb_deg, 12.0 + 1e-9);
}

// With inflate_from_edge the map's edge is an obstacle to the inflation as well: a 2 m gap between
// a wall and the map's top edge stays open to a 1.2 m inflation from the wall alone (its last two
// rows), but not once the edge counts; and on open ground the route keeps off the edge's band.
TEST(RoutePlanner, InflatingFromTheEdgeKeepsTheRouteOffIt) {
  rg::CostGrid grid = empty_grid(60, 40, 0.5);
  for (int y = 0; y < 36; ++y) {  // a wall at x = 15 m from y = 0 to 18 m: a 2 m gap at the top
    grid.at(rg::Index(30, y)) = rg::CostGrid::kLethal;
  }
  rp::RouteParams params;
  params.inflation_m = 1.2;
  params.snap_to_free = true;
  EXPECT_TRUE(rp::plan_route(grid, {5.0, 10.0}, {25.0, 10.0}, {}, params).result.found());
  params.inflate_from_edge = true;
  EXPECT_FALSE(rp::plan_route(grid, {5.0, 10.0}, {25.0, 10.0}, {}, params).result.found());
  // Open ground, start and goal 0.75 m from the bottom edge (snapped out of the band).
  const rg::CostGrid open = empty_grid(60, 40, 0.5);
  const rp::Route r = rp::plan_route(open, {2.0, 0.75}, {28.0, 0.75}, {}, params);
  ASSERT_TRUE(r.result.found());
  for (const rg::Index& c : r.result.cells) {
    EXPECT_GE(c.y(), 2) << "cell " << c.x() << ", " << c.y();  // rows 0 and 1 lie within 1.2 m
  }
}

// A path longer than prune_max_cells is found but not pruned (its caller refuses it).
TEST(RoutePlanner, LeavesAPathLongerThanTheLimitUnpruned) {
  const rg::CostGrid grid = walled();
  const rp::Position start(2.0, 2.0);
  const rp::Position goal(28.0, 2.0);
  rp::RouteParams params;
  const rp::Route whole = rp::plan_route(grid, start, goal, {}, params);
  ASSERT_TRUE(whole.result.found());
  ASSERT_TRUE(whole.pruned);
  const std::size_t cells = whole.result.cells.size();
  params.prune_max_cells = cells;  // at the limit: pruned
  EXPECT_TRUE(rp::plan_route(grid, start, goal, {}, params).pruned);
  params.prune_max_cells = cells - 1;
  const rp::Route over = rp::plan_route(grid, start, goal, {}, params);
  ASSERT_TRUE(over.result.found());
  EXPECT_TRUE(same_cells(over.result.cells, whole.result.cells));
  EXPECT_FALSE(over.pruned);
}
