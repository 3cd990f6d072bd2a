#pragma once

#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/planning/SearchParams.hpp"

namespace ridgeline::planning {

using grid::CostGrid;
using grid::GridGeometry;
using grid::Index;
using grid::Position;

/**
 * The price of moving over a cost grid under given search parameters: every cell gets a
 * multiplier (1 + w * cost) per metre, or +infinity when it is blocked (lethal, or unknown under
 * UnknownPolicy::kLethal). The planner, the pruning and the local planner all price paths with it,
 * so a shortcut and the stretch it replaces are compared by one rule.
 */
class CostModel {
 public:
  CostModel(const CostGrid& grid, const SearchParams& params);

  const GridGeometry& geometry() const { return geometry_; }
  //! Cost per metre in a cell [1/m * m = dimensionless]; +infinity when blocked or outside.
  float multiplier(const Index& c) const { return geometry_.contains(c) ? multiplier_[geometry_.linear(c)] : kBlocked; }
  bool blocked(const Index& c) const { return multiplier(c) == kBlocked; }
  const std::vector<float>& multipliers() const { return multiplier_; }

  /**
   * The exact integral of the multiplier along the straight segment between the centres of a and
   * b [m], or +infinity when the segment touches a blocked cell. Every cell the segment touches is
   * checked (a supercover): passing exactly through a cell corner checks both cells beside it.
   * O(|dx| + |dy|).
   */
  double segment_cost(const Index& a, const Index& b) const;
  //! True when no cell touched by the segment between the centres of a and b is blocked.
  bool line_of_sight(const Index& a, const Index& b) const;

  static constexpr float kBlocked = CostGrid::kLethal;

 private:
  template <bool kIntegrate>
  double traverse(const Index& a, const Index& b) const;

  GridGeometry geometry_;
  std::vector<float> multiplier_;
};

}  // namespace ridgeline::planning
