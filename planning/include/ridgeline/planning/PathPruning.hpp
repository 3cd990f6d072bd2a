#pragma once

#include <vector>

#include "ridgeline/planning/CostModel.hpp"
#include "ridgeline/planning/TerrainCost.hpp"

namespace ridgeline::planning {

//! The pruned path and the paper's Table 2 columns (before and after pruning).
struct PrunedPath {
  //! Kept waypoints, start first and goal last.
  std::vector<Index> waypoints;
  //! Interior direction changes of the input path, and interior waypoints kept.
  std::size_t inflections_before{0};
  std::size_t inflections_after{0};
  //! Length before and after [m].
  double length_before_m{0.0};
  double length_after_m{0.0};
  //! Cost before and after (CostModel::segment_cost of each piece) [m].
  double cost_before{0.0};
  double cost_after{0.0};
};

/**
 * Inflection-point pruning of Chen et al. (Vehicles 2025, Sec. 3.1(2)): from the current anchor,
 * skip forward over every inflection point that is still reachable by a straight segment; at the
 * first one that is not, keep the last reachable one as a waypoint and continue from it, until the
 * goal. A shortcut is accepted only when every cell it touches (supercover) is free and it costs
 * no more than the stretch of path it replaces, so the result is collision-free for the model and
 * never costlier than the input. Clearance comes from the model's grid (inflate lethal cells by
 * the vehicle's footprint and margin first). O(path cells * segment length).
 *
 * `path` must be a connected cell path, start first, as GridPlanner returns it.
 */
PrunedPath prune_path(const CostModel& model, const std::vector<Index>& path);

/**
 * The same pruning priced direction-aware: a shortcut is sampled along its length
 * (TerrainCost::measure) and refused when any piece climbs, descends or rolls beyond the vehicle's
 * limits, or when it costs more (in the objective's unit) than the stretch it replaces. Costs in
 * PrunedPath are then in that unit. The path may contain knight moves (Connectivity::kSixteen).
 */
PrunedPath prune_path(const TerrainCost& cost, const std::vector<Index>& path);

}  // namespace ridgeline::planning
