#include "ridgeline/planning/RoutePlanner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ridgeline/grid/DistanceTransform.hpp"
#include "ridgeline/planning/GridPlanner.hpp"

namespace ridgeline::planning {
namespace {

int radius_cells(double radius_m, const grid::GridGeometry& geo) {
  return static_cast<int>(
      std::min(std::ceil(radius_m / geo.resolution_m), static_cast<double>(std::max(geo.width, geo.height))));
}

// The cell of p, or when the model blocks it the nearest free cell within r cells (p's own cell
// when none is).
Index nearest_free(const CostModel& model, const Position& p, int r) {
  const grid::GridGeometry& geo = model.geometry();
  const Index c = geo.cell_at(p);
  if (!model.blocked(c)) {
    return c;
  }
  Index best = c;
  double best_d = std::numeric_limits<double>::infinity();
  for (int y = c.y() - r; y <= c.y() + r; ++y) {
    for (int x = c.x() - r; x <= c.x() + r; ++x) {
      const Index q(x, y);
      const double d = (geo.center(q) - p).norm();
      if (!model.blocked(q) && d < best_d) {
        best_d = d;
        best = q;
      }
    }
  }
  return best;
}

// The route in metres: the path through the cell centres, and the sub-goals from the pruned
// waypoints (the first skipped when the search started in the vehicle's own cell, the last
// replaced by the goal, with the goal's free neighbour kept when the goal lay in a blocked band).
GlobalPlan in_metres(const grid::GridGeometry& geo, const Position& from, const Position& goal, const PlanResult& r,
                     const PrunedPath* pruned) {
  GlobalPlan plan;
  plan.path.push_back(from);
  for (const auto& c : r.cells) {
    plan.path.push_back(geo.center(c));
  }
  plan.path.push_back(goal);
  if (pruned == nullptr) {
    return plan;
  }
  plan.waypoints.push_back(from);
  for (std::size_t i = 0; i + 1 < pruned->waypoints.size(); ++i) {
    const Position c = geo.center(pruned->waypoints[i]);
    if (i == 0 && (c - from).norm() < geo.resolution_m) {
      continue;  // the search started in the vehicle's own cell
    }
    plan.waypoints.push_back(c);
  }
  const Position last_cell = geo.center(pruned->waypoints.back());
  if ((last_cell - goal).norm() >= geo.resolution_m) {
    plan.waypoints.push_back(last_cell);  // the goal lies in the inflated band: approach via its free neighbour
  }
  plan.waypoints.push_back(goal);
  return plan;
}

}  // namespace

Route plan_route(const grid::CostGrid& grid, const Position& start, const Position& goal,
                 const std::vector<float>& elevation_m, const RouteParams& params) {
  Route route;
  route.grid = grid;
  const grid::GridGeometry& geo = route.grid.geometry;
  for (const Position& m : params.marks) {
    const int r = radius_cells(params.mark_radius_m, geo) + 1;
    const Index c = geo.cell_at(m);
    for (int y = c.y() - r; y <= c.y() + r; ++y) {
      for (int x = c.x() - r; x <= c.x() + r; ++x) {
        const Index q(x, y);
        if (geo.contains(q) && (geo.center(q) - m).norm() <= params.mark_radius_m) {
          route.grid.at(q) = grid::CostGrid::kLethal;
        }
      }
    }
  }
  if (params.inflation_m > 0.0) {
    route.grid = grid::inflate_lethal(route.grid, params.inflation_m);
    if (params.inflate_from_edge) {
      // The centre of the virtual lethal cell beyond the nearest edge, as inflate_lethal measures.
      const double res = geo.resolution_m;
      const double limit = params.inflation_m + 1e-6 * res;
      for (int y = 0; y < geo.height; ++y) {
        for (int x = 0; x < geo.width; ++x) {
          const int cells = 1 + std::min(std::min(x, geo.width - 1 - x), std::min(y, geo.height - 1 - y));
          if (cells * res <= limit) {
            route.grid.at(Index(x, y)) = grid::CostGrid::kLethal;
          }
        }
      }
    }
  }
  if (params.vehicle || !elevation_m.empty()) {
    route.terrain.emplace(route.grid, elevation_m, params.vehicle.value_or(VehicleParams{}), params.search);
  }
  GridPlanner planner = params.vehicle ? GridPlanner(*route.terrain) : GridPlanner(route.grid, params.search);
  const CostModel& model = planner.cost_model();
  if (params.snap_to_free) {
    const int r = radius_cells(params.inflation_m + params.mark_radius_m, geo) + 2;
    route.start = nearest_free(model, start, r);
    route.goal = nearest_free(model, goal, r);
  } else {
    route.start = geo.cell_at(start);
    route.goal = geo.cell_at(goal);
  }
  route.result = planner.plan(route.start, route.goal);
  if (!route.result.found()) {
    return route;
  }
  if (params.prune && route.result.cells.size() <= params.prune_max_cells) {
    route.pruned =
        params.vehicle ? prune_path(*route.terrain, route.result.cells) : prune_path(model, route.result.cells);
  }
  route.plan = in_metres(geo, start, goal, route.result, route.pruned ? &*route.pruned : nullptr);
  return route;
}

}  // namespace ridgeline::planning
