#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ridgeline/grid/TypeDefs.hpp"

namespace ridgeline::planning {

//! The expected outcomes of a search (as OMPL's PlannerStatus); none of them is an exception.
enum class PlanStatus {
  kFound,
  kNoPath,           //!< the whole reachable region was searched
  kStartBlocked,     //!< the start cell is blocked
  kGoalBlocked,      //!< the goal cell is blocked (and no goal tolerance was given)
  kOutOfBounds,      //!< start or goal lies outside the grid
  kBudgetExhausted,  //!< max_expansions or max_time_s ran out first
};

//! A stable lower-case name ("found", "no_path", ...), as written to JSON.
const char* to_string(PlanStatus status);

struct PlanStats {
  //! Nodes taken from the open list and expanded (the paper's "searched nodes").
  std::size_t expanded{0};
  //! Nodes put on the open list (including improvements of a queued node).
  std::size_t generated{0};
  //! Path length in the plane [m].
  double length_m{0.0};
  //! Path cost: sum of step costs, see SearchParams [m].
  double cost{0.0};
  //! Wall time of the search [s].
  double time_s{0.0};
  //! Interior cells of the path where its direction changes.
  std::size_t inflection_points{0};
  //! Direction-aware planning only (GridPlanner::terrain_cost()), over the path's moves: the
  //! steepest climb or descent and roll [deg], the driving time [s] and the energy [J] (TerrainCost).
  double max_pitch_deg{0.0};
  double max_roll_deg{0.0};
  double travel_time_s{0.0};
  double energy_j{0.0};
};

struct PlanResult {
  PlanStatus status{PlanStatus::kNoPath};
  //! Why the search did not find a path (empty when found).
  std::string message;
  //! The path as cells, start first and goal (or the accepted cell near it) last.
  std::vector<grid::Index> cells;
  PlanStats stats;
  //! Linear indices (GridGeometry::linear) of expanded cells in order, with record_expanded.
  std::vector<std::uint32_t> expanded;

  bool found() const { return status == PlanStatus::kFound; }
};

//! Cells where a cell path changes direction, as indices into `path`; start and goal included.
std::vector<std::size_t> inflection_indices(const std::vector<grid::Index>& path);

//! Length of a polyline through cell centres [m].
double polyline_length(const std::vector<grid::Index>& cells, double resolution_m);

}  // namespace ridgeline::planning
