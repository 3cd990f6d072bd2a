#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/grid/EnumNames.hpp"
#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"
#include "ridgeline/grid/Progress.hpp"

namespace ridgeline::terrain {

//! What unknown cells (no data after hole filling) become in the cost grid.
enum class UnknownPolicy {
  kUnknown,  //!< CostGrid::kUnknown: the planner's own unknown-cell policy decides
  kLethal,   //!< never entered
  kCost,     //!< TraversabilityParams::unknown_cost
};

//! "unknown", "lethal", "cost".
const char* to_string(UnknownPolicy policy);
const EnumNames<UnknownPolicy>& unknown_policy_names();
Expected<UnknownPolicy> unknown_policy_from_string(const std::string& word);

/**
 * Vehicle and traversability parameters. Each feature maps to a cost by
 * clamp((value - safe) / (max - safe), 0, 1); beyond max the cell is lethal (whatever the weights).
 * The cell's cost is the weighted mean of the feature costs (so one difficult feature is diluted by
 * easy ones; set the other weights to 0 to judge by one feature only). Lethal cells are then inflated by
 * footprint_radius_m + safety_margin_m (the vehicle's centre never comes closer to them than that; unknown cells within
 * that reach become lethal too).
 */
struct TraversabilityParams {
  double safe_slope_deg{10.0};
  double max_slope_deg{30.0};
  double slope_weight{1.0};
  //! Step up (a ledge, a rock, clutter under the clearance height) the vehicle can climb [m].
  double safe_rise_m{0.05};
  double max_rise_m{0.3};
  //! Step down it can descend [m].
  double safe_drop_m{0.1};
  double max_drop_m{0.5};
  double step_weight{1.0};
  //! Plane-fit RMS residual [m].
  double safe_roughness_m{0.02};
  double max_roughness_m{0.15};
  double roughness_weight{0.5};
  //! Gully (negative obstacle) depth [m].
  double safe_gully_depth_m{0.1};
  double max_gully_depth_m{0.5};
  double gully_weight{1.0};

  //! Radius of the circle that covers the vehicle [m].
  double footprint_radius_m{1.0};
  //! Free height the vehicle needs above the ground [m].
  double clearance_height_m{2.0};
  //! Extra distance kept from static obstacles (the paper's 0.5 m) [m].
  double safety_margin_m{0.5};

  //! Window of the roughness plane fit [m].
  double roughness_radius_m{0.5};
  //! Window of the step height [m]; the footprint is added afterwards by the inflation.
  double step_radius_m{0.5};
  //! Widest trench that counts as a gully, and its least depth [m].
  double gully_max_width_m{2.0};
  double gully_min_depth_m{0.1};
  //! Unknown cells whose nearest known cell is this close are filled first [m].
  double hole_fill_radius_m{1.0};

  UnknownPolicy unknown_policy{UnknownPolicy::kUnknown};
  //! Cost of unknown cells under UnknownPolicy::kCost, in [0, 1].
  double unknown_cost{0.5};
};

//! The length over which a height change is a step under the vehicle rather than slope: its
//! footprint radius, or the step window for a point-sized vehicle [m].
inline double step_scale_m(const TraversabilityParams& p) {
  return p.footprint_radius_m > p.step_radius_m ? p.footprint_radius_m : p.step_radius_m;
}

//! Checks ranges (safe < max, non-negative weights with a positive sum, radii >= 0, ...).
Status validate(const TraversabilityParams& params);

//! Whether a feature can be judged on a grid of a given cell size, and from what.
struct FeatureResolution {
  bool resolved{true};
  //! "grid" (from neighbouring cells), "points" (from the samples inside each cell) or "none".
  std::string source{"grid"};
  //! One sentence: why it is not resolved, or what it is measured over.
  std::string reason;
};

//! The resolution of each feature of a grid (see resolve_features).
struct ResolutionReport {
  FeatureResolution slope;
  FeatureResolution step;
  FeatureResolution roughness;
  FeatureResolution gully;
};

/**
 * Which features a grid can resolve, judged at the scale each describes. Cell size c:
 *  - slope: always (Horn's 3x3 window, so over 2c; the reason says so when 2c exceeds the
 *    vehicle's footprint diameter);
 *  - step (rise/drop between neighbours): from the grid when c <= max(footprint_radius_m,
 *    step_radius_m), since
 *    neighbours farther apart than that show slope, not a step under the vehicle; else from the
 *    points inside each cell (the clutter above the cell's ground plane counts as a rise) when the
 *    cells are dense (the median cell is, see is_dense_cell with step_scale_m), else none
 *    (in coarse cells too sparse for a plane, clutter counts only beyond the relief the cell's slope
 *    explains across it);
 *  - roughness: from the grid when c <= roughness_radius_m; else from the points in dense cells
 *    (layer point_roughness), else none;
 *  - gully: from the grid when c <= gully_max_width_m / 2 (a trench needs two cells across); else
 *    none.
 * An unresolved feature is left out of the cost (its layer is NaN) instead of being invented from
 * the differences between coarse cells.
 */
ResolutionReport resolve_features(const grid::LayeredGrid& grid, const TraversabilityParams& params);

/**
 * Adds the feature layers (slope, roughness, step, rise, drop, gully) computed from the
 * elevation layer with the windows of `params`, at the resolution resolve_features() finds (the
 * layers of unresolved features are NaN), and returns that resolution. `progress` is asked as
 * the windows go (stage "features"); false from it gives ErrorCode::kCancelled and leaves the
 * grid as it was.
 */
Expected<ResolutionReport> compute_features(grid::LayeredGrid& grid, const TraversabilityParams& params,
                                            const grid::ProgressCallback& progress = {});

//! The cost grid for the planner and what the local planner needs beside it.
struct TraversabilityResult {
  grid::CostGrid cost;
  //! Distance from each cell centre to the nearest lethal cell before inflation [m] (+inf if none).
  std::vector<float> obstacle_distance_m;
  std::size_t lethal_before_inflation{0};
  //! Cells beyond each limit before inflation (a cell can exceed several).
  std::size_t lethal_slope{0};
  std::size_t lethal_step{0};
  std::size_t lethal_roughness{0};
  std::size_t lethal_gully{0};
};

/**
 * The cost grid from a grid with feature layers (see compute_features; the clutter layer, when
 * present, counts as a rise). Fails with kInvalidArgument for invalid params or a missing layer.
 */
Expected<TraversabilityResult> compute_cost(const grid::LayeredGrid& grid, const TraversabilityParams& params);

}  // namespace ridgeline::terrain
