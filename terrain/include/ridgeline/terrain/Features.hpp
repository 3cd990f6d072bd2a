#pragma once

#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/GridGeometry.hpp"
#include "ridgeline/grid/Progress.hpp"
#include "ridgeline/grid/Slope.hpp"  // compute_slope_deg

namespace ridgeline::terrain {

/**
 * Terrain features computed from an elevation layer (row-major, NaN unknown). All are O(cells *
 * window). Unknown cells give NaN. The windowed ones report `progress` as they go (stage
 * "features"); false from it stops them with ErrorCode::kCancelled.
 */

/**
 * Roughness: the RMS residual of the least-squares plane z = a x + b y + c fitted to the known
 * cells whose centres lie within radius_m of the cell's centre (at least the 3x3 neighbourhood)
 * [m]. Cells with fewer than 4 known samples are NaN.
 */
Expected<std::vector<float>> compute_roughness(const grid::GridGeometry& geometry, const std::vector<float>& elevation,
                                               double radius_m, const grid::ProgressCallback& progress = {});

//! Step height within a window: rise = highest neighbour above the cell, drop = lowest below it.
struct StepLayers {
  std::vector<float> rise;  //!< >= 0 [m]
  std::vector<float> drop;  //!< >= 0 [m]
  std::vector<float> step;  //!< the larger of the two, signed: +rise or -drop [m]
};

/**
 * Step heights over the known cells within radius_m (at least the 8 neighbours) of each cell,
 * measured from the local slope so that a steady slope is not a step (slope has its own limit):
 * the slope is the minmod of the one-sided differences along x and y (the gentler side when they
 * agree in sign, 0 when they do not), so that a ledge, a wall or a rock keeps its full height, also
 * on sloping ground. On a plane every step is 0; a ledge of height H reads H.
 */
Expected<StepLayers> compute_step(const grid::GridGeometry& geometry, const std::vector<float>& elevation,
                                  double radius_m, const grid::ProgressCallback& progress = {});

/**
 * Gully (negative obstacle) depth [m]: along each of 4 directions (the axes and diagonals), the
 * highest known cell within max_width_m on either side is found; the cell is in a gully along that
 * direction when both sides are higher, by the lower of the two; the layer holds the deepest such
 * value over the directions if it reaches min_depth_m, else 0. So a trench up to max_width_m wide
 * reports its depth inside and 0 outside, and a drop-off edge next to a ravine narrower than that
 * is found from both banks.
 */
Expected<std::vector<float>> compute_gully_depth(const grid::GridGeometry& geometry,
                                                 const std::vector<float>& elevation, double max_width_m,
                                                 double min_depth_m, const grid::ProgressCallback& progress = {});

}  // namespace ridgeline::terrain
