#include "ridgeline/planning/CostModel.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace ridgeline::planning {

CostModel::CostModel(const CostGrid& grid, const SearchParams& params) : geometry_(grid.geometry) {
  if (grid.cost.size() != geometry_.cell_count()) {
    throw std::invalid_argument("CostModel: cost grid has " + std::to_string(grid.cost.size()) + " values for " +
                                std::to_string(geometry_.cell_count()) + " cells");
  }
  if (Status s = validate(params); !s) {
    throw std::invalid_argument("CostModel: " + s.error().message);
  }
  multiplier_.resize(grid.cost.size());
  const auto w = static_cast<float>(params.cost_weight);
  for (std::size_t i = 0; i < grid.cost.size(); ++i) {
    float c = grid.cost[i];
    if (CostGrid::is_unknown(c)) {
      if (params.unknown_policy == UnknownPolicy::kLethal) {
        multiplier_[i] = kBlocked;
        continue;
      }
      c = params.unknown_policy == UnknownPolicy::kFree ? 0.0F : params.unknown_cost;
    }
    // Negative costs would make the heuristics inadmissible; they are clamped to free.
    multiplier_[i] = CostGrid::is_lethal(c) ? kBlocked : 1.0F + w * std::max(c, 0.0F);
  }
}

// Walks the cells touched by the segment between the centres of a and b (Amanatides and Woo,
// "A Fast Voxel Traversal Algorithm", Eurographics 1987), with exact integer tests for the
// crossings so that a pass through a corner is seen as one and both side cells are checked.
template <bool kIntegrate>
double CostModel::traverse(const Index& a, const Index& b) const {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  if (blocked(a) || blocked(b)) {
    return kInf;
  }
  const int dx = b.x() - a.x();
  const int dy = b.y() - a.y();
  const std::int64_t adx = std::abs(dx);
  const std::int64_t ady = std::abs(dy);
  const int sx = dx > 0 ? 1 : -1;
  const int sy = dy > 0 ? 1 : -1;
  const double length = std::hypot(static_cast<double>(dx), static_cast<double>(dy)) * geometry_.resolution_m;
  Index cell = a;
  double t_prev = 0.0;
  double sum = 0.0;
  std::int64_t nx = 0;  // x boundaries crossed
  std::int64_t ny = 0;
  while (nx < adx || ny < ady) {
    // Next x boundary at t = (2nx + 1) / (2 adx), next y boundary at (2ny + 1) / (2 ady).
    const std::int64_t lhs = nx < adx ? (2 * nx + 1) * ady : std::numeric_limits<std::int64_t>::max();
    const std::int64_t rhs = ny < ady ? (2 * ny + 1) * adx : std::numeric_limits<std::int64_t>::max();
    double t_next = 0.0;
    if (lhs < rhs || ady == 0) {
      t_next = static_cast<double>(2 * nx + 1) / static_cast<double>(2 * adx);
    } else {
      t_next = static_cast<double>(2 * ny + 1) / static_cast<double>(2 * ady);
    }
    if (kIntegrate) {
      sum += (t_next - t_prev) * multiplier_[geometry_.linear(cell)];
    }
    t_prev = t_next;
    if (lhs == rhs && adx != 0 && ady != 0) {
      // Through a corner: the two cells beside it are touched at a point.
      if (blocked(Index(cell.x() + sx, cell.y())) || blocked(Index(cell.x(), cell.y() + sy))) {
        return kInf;
      }
      cell += Index(sx, sy);
      ++nx;
      ++ny;
    } else if (lhs < rhs || ady == 0) {
      cell.x() += sx;
      ++nx;
    } else {
      cell.y() += sy;
      ++ny;
    }
    if (blocked(cell)) {
      return kInf;
    }
  }
  if (kIntegrate) {
    sum += (1.0 - t_prev) * multiplier_[geometry_.linear(cell)];
  }
  return sum * length;
}

double CostModel::segment_cost(const Index& a, const Index& b) const { return traverse<true>(a, b); }

bool CostModel::line_of_sight(const Index& a, const Index& b) const { return std::isfinite(traverse<false>(a, b)); }

}  // namespace ridgeline::planning
