#pragma once
// Bilinear interpolation between cell centres: one implementation for the simulation's terrain
// sampler, the direction-aware planner and the report's route profile (library ridgeline::grid).
// (The replay's ground height is not one of them: it follows the drawn triangles of its mesh.)

#include <algorithm>
#include <array>
#include <cstddef>

#include "ridgeline/grid/GridGeometry.hpp"

namespace ridgeline::grid {

/**
 * The four cells around a point and their weights. Cells are linear indices in the order
 * (x0, y0), (x1, y0), (x0, y1), (x1, y1); the weights are (1 - fx)(1 - fy), fx (1 - fy),
 * (1 - fx) fy and fx fy, so they sum to 1. Every index is inside the grid: on a grid one cell
 * wide or high, the missing neighbour is the same cell with weight 0.
 */
struct BilinearStencil {
  std::array<std::size_t, 4> cell{};
  std::array<double, 4> weight{};

  //! sum of weight[k] * value(cell[k]), in that order (value: a callable of a linear index).
  template <class Value>
  double apply(const Value& value) const {
    return weight[0] * value(cell[0]) + weight[1] * value(cell[1]) + weight[2] * value(cell[2]) +
           weight[3] * value(cell[3]);
  }
};

/**
 * The stencil at (u, v) in cell-centre coordinates: (0, 0) is the centre of cell (0, 0), (1, 0)
 * the centre of cell (1, 0). Points beyond the outermost centres are clamped onto them, so the
 * value there is the edge cell's. The geometry must not be empty.
 */
inline BilinearStencil bilinear_stencil(const GridGeometry& g, double u, double v) {
  const int w = g.width;
  const int h = g.height;
  u = std::clamp(u, 0.0, w - 1.0);
  v = std::clamp(v, 0.0, h - 1.0);
  const int x0 = std::min(static_cast<int>(u), std::max(w - 2, 0));
  const int y0 = std::min(static_cast<int>(v), std::max(h - 2, 0));
  const int x1 = std::min(x0 + 1, w - 1);
  const int y1 = std::min(y0 + 1, h - 1);
  const double fx = u - x0;
  const double fy = v - y0;
  const auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + x; };
  BilinearStencil s;
  s.cell = {at(x0, y0), at(x1, y0), at(x0, y1), at(x1, y1)};
  s.weight = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
  return s;
}

//! The stencil at a map-frame position [m].
inline BilinearStencil bilinear_stencil_at(const GridGeometry& g, const Position& p_m) {
  return bilinear_stencil(g, (p_m.x() - g.origin_m.x()) / g.resolution_m - 0.5,
                          (p_m.y() - g.origin_m.y()) / g.resolution_m - 0.5);
}

}  // namespace ridgeline::grid
