#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "ridgeline/grid/GridGeometry.hpp"

namespace ridgeline::grid {

/**
 * The grid a planner searches: one traversal cost per cell.
 *
 * A cell's cost is 0 for free ground and grows with difficulty (terrain costs lie in [0, 1]);
 * kLethal (+infinity) is never entered and kUnknown (NaN) is handled by the planner's
 * unknown-cell policy. Moving through a cell costs (1 + w * cost) per metre, w being the planner's
 * cost weight.
 */
struct CostGrid {
  static constexpr float kFree = 0.0F;
  static constexpr float kLethal = std::numeric_limits<float>::infinity();
  static constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

  GridGeometry geometry;
  //! Row-major costs, geometry.cell_count() of them [dimensionless].
  std::vector<float> cost;

  CostGrid() = default;
  explicit CostGrid(const GridGeometry& g, float fill = kFree) : geometry(g), cost(g.cell_count(), fill) {}

  float& at(const Index& c) { return cost[geometry.linear(c)]; }
  float at(const Index& c) const { return cost[geometry.linear(c)]; }
  static bool is_lethal(float c) { return std::isinf(c); }
  static bool is_unknown(float c) { return std::isnan(c); }
};

}  // namespace ridgeline::grid
