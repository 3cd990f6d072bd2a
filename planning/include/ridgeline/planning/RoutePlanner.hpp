#pragma once
// The global route in one call (as OMPL's SimpleSetup is): mark, inflate, search, prune, metres.

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/planning/PathPruning.hpp"
#include "ridgeline/planning/PlanResult.hpp"
#include "ridgeline/planning/SearchParams.hpp"
#include "ridgeline/planning/TerrainCost.hpp"
#include "ridgeline/planning/Vehicle.hpp"

namespace ridgeline::planning {

//! A global plan in metres: the raw A* path (cell centres) and the pruned sub-goals.
struct GlobalPlan {
  double t_s{0.0};
  std::vector<Position> path;
  std::vector<Position> waypoints;
  //! Secondary plans: the centre of the stagnation mark this plan avoids (NaN when none).
  Position mark{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
};

//! What plan_route does around the search.
struct RouteParams {
  SearchParams search;
  //! Lethal cells are inflated by this radius before the search (footprint + margins) [m]; 0: not.
  double inflation_m{0.0};
  //! The map's edge counts as an obstacle for the inflation, as if lethal cells lay all round the
  //! map (the simulation keeps its margins from the edge too; a route hugging it is a route the
  //! vehicle cannot follow).
  bool inflate_from_edge{false};
  //! Discs of mark_radius_m around these points are made lethal before the inflation (secondary
  //! planning's stagnation marks).
  std::vector<Position> marks;
  double mark_radius_m{0.0};
  //! Set: direction-aware search, the terrain's pitch and roll pricing each move for this vehicle
  //! (validate_terrain_limits() first). Unset: the isotropic search on the cell costs.
  std::optional<VehicleParams> vehicle;
  //! Prune the path to its visible inflection points (the sub-goals of GlobalPlan::waypoints).
  bool prune{true};
  //! A found path of more cells than this is not pruned (a caller that refuses such paths need
  //! not wait for the pruning, which costs more than the search on a long path).
  std::size_t prune_max_cells{std::numeric_limits<std::size_t>::max()};
  //! A start or goal cell that the inflation or a mark blocked is replaced by the nearest free cell
  //! within inflation_m + mark_radius_m + 2 cells (so a vehicle standing in the band still gets a
  //! route); off, the search reports it blocked.
  bool snap_to_free{false};
};

//! Everything plan_route produced, for callers that report more than the route.
struct Route {
  grid::CostGrid grid;                 //!< the grid searched: marked and inflated
  std::optional<TerrainCost> terrain;  //!< the terrain's costs (direction-aware, or an elevation given)
  Index start;                         //!< the cells searched from and to (after snap_to_free)
  Index goal;
  PlanResult result;
  std::optional<PrunedPath> pruned;  //!< with prune, when a path of at most prune_max_cells was found
  //! When found: start, the path's cell centres, goal; the sub-goals (with prune): start, the pruned
  //! inflection points, the goal's free neighbour when the goal itself was blocked, goal.
  GlobalPlan plan;
};

/**
 * Plans from `start` to `goal` (map frame [m]) on `grid`: marks, inflation, the search
 * (GridPlanner, isotropic or direction-aware), pruning, and the route in metres. `elevation_m` is
 * the terrain's elevation per cell (empty: none); with it, or with params.vehicle, the route's
 * terrain costs are built (Route::terrain, for measure_path), and the direction-aware search uses
 * it. Throws std::invalid_argument, as GridPlanner and TerrainCost do, for parameters that
 * validate() or validate_terrain_limits() refuse (check them first) or an elevation layer of the
 * wrong size.
 */
Route plan_route(const grid::CostGrid& grid, const Position& start, const Position& goal,
                 const std::vector<float>& elevation_m, const RouteParams& params);

}  // namespace ridgeline::planning
