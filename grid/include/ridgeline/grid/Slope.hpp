#pragma once
// Slope, gradient and hillshade of an elevation layer: one implementation for the grid pipeline,
// the simulation, the figures, the replay and the report (library ridgeline::grid).

#include <vector>

#include <Eigen/Core>

#include "ridgeline/grid/GridGeometry.hpp"

namespace ridgeline::grid {

/**
 * The elevation gradient (dz/dx, dz/dy) at cell (x, y) by Horn's method (Horn 1981, "Hill shading
 * and the reflectance map"), the 3x3 weighted finite difference of `gdaldem slope`, with x east and
 * y north [m/m]. A missing neighbour (unknown or off the grid) is extrapolated linearly from known
 * cells (through the centre, else along its row or column; the centre value if none), so edges and
 * corners get the exact gradient of a plane as well. NaN, NaN for an unknown cell.
 */
Eigen::Vector2d horn_gradient(const GridGeometry& geometry, const std::vector<float>& elevation, int x, int y);

//! A gradient layer pair: dz/dx (east) and dz/dy (north) of every cell [m/m], row-major.
struct GradientLayers {
  std::vector<double> x;
  std::vector<double> y;
};

/**
 * The gradient of every cell by central differences, (z(x + 1) - z(x - 1)) / 2r and the same in y:
 * one-sided where one neighbour is unknown or off the grid, 0 where both are, NaN on an unknown
 * cell. The direction-aware planner's gradient (planning::TerrainCost): the cost of a move and the
 * brute-force Dijkstra oracles that check it are defined on this 3-point stencil, which keeps a
 * ridge or a gully line that Horn's smoothing 3 x 3 stencil (horn_gradient, the slope layer's)
 * spreads over its neighbours.
 */
GradientLayers central_gradient(const GridGeometry& geometry, const std::vector<float>& elevation);

//! The slope of a gradient [deg].
double slope_deg_of(const Eigen::Vector2d& gradient);

//! The slope at one cell, as compute_slope_deg gives it [deg]; NaN for an unknown cell.
double slope_deg_at(const GridGeometry& geometry, const std::vector<float>& elevation, int x, int y);

/**
 * The slope layer in degrees (Horn's gradient, as horn_gradient): on every cell whose 8 neighbours
 * are known it equals gdaldem's value. Unknown cells give NaN. On the machine's cores.
 */
std::vector<float> compute_slope_deg(const GridGeometry& geometry, const std::vector<float>& elevation);

//! Hillshade in [0, 1] of cell (x, y) (sun from the north-west, 45 degrees up; Horn's gradient);
//! NaN where the cell is unknown. Figures that subsample a grid shade only the cells they draw.
float hillshade_at(const GridGeometry& geometry, const std::vector<float>& elevation, int x, int y);

//! hillshade_at for every cell.
std::vector<float> hillshade(const GridGeometry& geometry, const std::vector<float>& elevation);

}  // namespace ridgeline::grid
