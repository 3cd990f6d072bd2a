#pragma once

#include <cstddef>
#include <string>

#include "ridgeline/grid/EnumNames.hpp"
#include "ridgeline/grid/Expected.hpp"

namespace ridgeline::planning {

/**
 * The evaluation functions of the improved A* family (Chen et al., "Dynamic Obstacle Avoidance
 * Approach Based on Integration of A-Star and APF Algorithms for Vehicles in Complex Mountainous
 * Environments", Vehicles 2025, 7(3), 65, Sec. 3.1). d_e is the distance to the goal (Euclidean or
 * octile, see Heuristic), d_l the distance to the straight line through start and goal.
 */
enum class Algorithm {
  kAStar,                //!< traditional A*: f = g + d_e (optimal)
  kImprovedHeuristic,    //!< f = g + (d_l + d_e) (inadmissible)
  kExpWeighted,          //!< f = g + exp(h) * h with h = d_e (inadmissible)
  kImprovedExpWeighted,  //!< f = g + exp(h) * h with h = d_l + d_e: the paper's choice (inadmissible)
};

//! The distance-to-goal term d_e.
enum class Heuristic {
  kEuclidean,  //!< straight-line distance, as in the paper
  kOctile,     //!< exact distance on an empty 8-connected grid: admissible and tighter
};

//! How the weight exp(h) of the exponential variants is taken.
enum class ExpWeight {
  /**
   * exp(h / h_start), falling from e at the start to 1 at the goal. The default: the paper's
   * literal exp(h) with h in metres is about e^40 on its own 36x36 map, which turns the search into
   * greedy best-first (see docs/commands.md, "The global planner").
   */
  kNormalized,
  kLiteral,  //!< exp(h) with h in metres, as printed in the paper
};

enum class Connectivity {
  kFour,     //!< straight steps only
  kEight,    //!< straight and diagonal steps
  kSixteen,  //!< straight, diagonal and knight steps (2, 1): switchbacks and contours without staircases
};

//! The words of the enums above and below, as scene files, run.json and the CLI spell them
//! (EnumNames.hpp): "astar", "improved-heuristic", "exp-weighted", "improved-exp-weighted";
//! "euclidean", "octile"; "normalized", "literal".
const char* to_string(Algorithm algorithm);
const char* to_string(Heuristic heuristic);
const char* to_string(ExpWeight weight);
const EnumNames<Algorithm>& algorithm_names();
const EnumNames<Heuristic>& heuristic_names();
const EnumNames<ExpWeight>& exp_weight_names();
Expected<Algorithm> algorithm_from_string(const std::string& word);
Expected<Heuristic> heuristic_from_string(const std::string& word);
Expected<ExpWeight> exp_weight_from_string(const std::string& word);

//! Neighbours per cell: 4, 8 or 16.
int neighbour_count(Connectivity connectivity);
//! The connectivity with 4, 8 or 16 neighbours; kInvalidArgument for any other count.
Expected<Connectivity> connectivity_from_count(int neighbours);

/**
 * What a path's cost measures (see TerrainCost for the exact edge costs). Each is multiplied by the
 * cell and direction penalties (1 + w * cost), so a cost-free flat grid gives the plain quantity.
 */
enum class Objective {
  kDistance,  //!< horizontal length [m]
  kTime,      //!< driving time at the vehicle's speed on the move's pitch [s]
  kEnergy,    //!< work against gravity and rolling resistance, minus recovery when descending [J]
};

//! "distance", "time" or "energy".
const char* to_string(Objective objective);
const EnumNames<Objective>& objective_names();
//! The objective named `name` (as to_string writes it); kInvalidArgument naming the word otherwise.
Expected<Objective> objective_from_string(const std::string& name);

//! What a cell whose cost is CostGrid::kUnknown means to the planner.
enum class UnknownPolicy {
  kLethal,  //!< never entered
  kFree,    //!< cost 0
  kCost,    //!< cost SearchParams::unknown_cost
};

//! "lethal", "free", "cost".
const char* to_string(UnknownPolicy policy);
const EnumNames<UnknownPolicy>& unknown_policy_names();
Expected<UnknownPolicy> unknown_policy_from_string(const std::string& word);

/**
 * Everything a grid search needs to know, one flat struct with defaults (as Nav2's SearchInfo).
 * A step between neighbouring cells a and b costs its length in metres times
 * (1 + cost_weight * (cost(a) + cost(b)) / 2): the exact line integral of (1 + w * cost) along the
 * segment between the two centres, so shortcuts are priced by the same rule (see CostModel).
 */
struct SearchParams {
  Algorithm algorithm{Algorithm::kAStar};
  Heuristic heuristic{Heuristic::kEuclidean};
  ExpWeight exp_weight{ExpWeight::kNormalized};
  Connectivity connectivity{Connectivity::kEight};
  //! What the path cost measures. Anything but kDistance (like kSixteen) takes the planner's edge
  //! table path; elevation, limits and the vehicle come from TerrainCost.
  Objective objective{Objective::kDistance};
  //! With kEight: allow a diagonal step past a blocked side cell.
  bool allow_corner_cutting{false};
  /**
   * Cost of a change of heading between consecutive moves, in metres of straight driving per radian
   * [m/rad, >= 0], turned into the objective's unit by TerrainCost::least_cost_per_m() (1/v_max for
   * time). 0: no turning cost, one search state per cell. Above 0 the search runs over (cell,
   * heading of the move that entered it) states, 8 or 16 per cell (12 bytes each), and of routes of
   * equal cost prefers long legs to a zigzag: switchbacks a vehicle can follow. Like kSixteen, it
   * takes the edge table path; the start's heading is free.
   */
  double turn_cost_m_per_rad{0.0};
  //! Weight w of the cell cost in the step cost [dimensionless, >= 0].
  double cost_weight{1.0};
  UnknownPolicy unknown_policy{UnknownPolicy::kLethal};
  //! Cost of unknown cells with UnknownPolicy::kCost [dimensionless, >= 0].
  float unknown_cost{0.5F};
  //! Stop with kBudgetExhausted after this many expansions (0: no limit).
  std::size_t max_expansions{0};
  //! Stop with kBudgetExhausted after this much wall time [s] (0: no limit).
  double max_time_s{0.0};
  //! Accept any cell whose centre lies within this distance of the goal's centre [m].
  double goal_tolerance_m{0.0};
  //! Keep the list of expanded cells in PlanResult::expanded (for figures; costs memory).
  bool record_expanded{false};
};

/**
 * Ok when every number is finite and in range (cost_weight, unknown_cost, max_time_s,
 * goal_tolerance_m and turn_cost_m_per_rad >= 0); else kInvalidArgument naming the field. GridPlanner and CostModel
 * throw std::invalid_argument for parameters this refuses, so callers with outside input check first.
 */
Status validate(const SearchParams& params);

}  // namespace ridgeline::planning
