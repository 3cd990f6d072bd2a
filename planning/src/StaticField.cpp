#include "ridgeline/planning/StaticField.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ridgeline/grid/DistanceTransform.hpp"

namespace ridgeline::planning {

using grid::Index;
using grid::Position;

StaticField::StaticField(const grid::CostGrid& grid, bool unknown_is_obstacle, double exact_within_m)
    : geometry_(grid.geometry), exact_within_m_(exact_within_m) {
  padded_ = geometry_;
  padded_.width += 2;
  padded_.height += 2;
  padded_.origin_m -= Position(geometry_.resolution_m, geometry_.resolution_m);
  blocked_.assign(padded_.cell_count(), 1);
  for (int y = 0; y < geometry_.height; ++y) {
    for (int x = 0; x < geometry_.width; ++x) {
      const float c = grid.at(Index(x, y));
      const bool b = grid::CostGrid::is_lethal(c) || (unknown_is_obstacle && grid::CostGrid::is_unknown(c));
      blocked_[padded_.linear(Index(x + 1, y + 1))] = b ? 1 : 0;
    }
  }
  distance_ = grid::distance_transform(padded_, blocked_);
  const int w = padded_.width;
  const int h = padded_.height;
  grad_x_.assign(distance_.size(), 0.0F);
  grad_y_.assign(distance_.size(), 0.0F);
  const auto res = static_cast<float>(padded_.resolution_m);
  auto d = [&](int x, int y) { return distance_[static_cast<std::size_t>(y) * w + x]; };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int x0 = std::max(x - 1, 0);
      const int x1 = std::min(x + 1, w - 1);
      const int y0 = std::max(y - 1, 0);
      const int y1 = std::min(y + 1, h - 1);
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      grad_x_[i] = x1 > x0 ? (d(x1, y) - d(x0, y)) / (static_cast<float>(x1 - x0) * res) : 0.0F;
      grad_y_[i] = y1 > y0 ? (d(x, y1) - d(x, y0)) / (static_cast<float>(y1 - y0) * res) : 0.0F;
    }
  }
  // The nearest blocked cell of every cell centre within reach (a local search at the known distance).
  nearest_.assign(distance_.size(), Index(-1, -1));
  const double reach = exact_within_m_ + 3.0 * padded_.resolution_m;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const double di = distance_[i];
      if (blocked_[i] != 0) {
        nearest_[i] = Index(x, y);
        continue;
      }
      if (di > reach) {
        continue;
      }
      const int r = static_cast<int>(std::ceil(di / padded_.resolution_m)) + 1;
      double best = std::numeric_limits<double>::infinity();
      for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy) {
        for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx) {
          const std::size_t j = static_cast<std::size_t>(yy) * w + xx;
          if (blocked_[j] == 0) {
            continue;
          }
          const double dd = std::hypot(static_cast<double>(xx - x), static_cast<double>(yy - y));
          if (dd < best) {
            best = dd;
            nearest_[i] = Index(xx, yy);
          }
        }
      }
    }
  }
}

StaticField::Sample StaticField::sample(const Position& p) const {
  Sample s;
  if (distance_.empty()) {
    s.distance_m = std::numeric_limits<double>::infinity();
    return s;
  }
  const double res = padded_.resolution_m;
  const double u = (p.x() - padded_.origin_m.x()) / res - 0.5;
  const double v = (p.y() - padded_.origin_m.y()) / res - 0.5;
  const int w = padded_.width;
  const int h = padded_.height;
  const int x0 = std::clamp(static_cast<int>(std::floor(u)), 0, w - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(v)), 0, h - 2);
  const double fx = std::clamp(u - x0, 0.0, 1.0);
  const double fy = std::clamp(v - y0, 0.0, 1.0);
  const std::size_t i00 = static_cast<std::size_t>(y0) * w + x0;
  const std::size_t i10 = i00 + 1;
  const std::size_t i01 = i00 + w;
  const std::size_t i11 = i01 + 1;
  const double w00 = (1 - fx) * (1 - fy);
  const double w10 = fx * (1 - fy);
  const double w01 = (1 - fx) * fy;
  const double w11 = fx * fy;
  s.distance_m = w00 * distance_[i00] + w10 * distance_[i10] + w01 * distance_[i01] + w11 * distance_[i11];
  s.gradient = Position(w00 * grad_x_[i00] + w10 * grad_x_[i10] + w01 * grad_x_[i01] + w11 * grad_x_[i11],
                        w00 * grad_y_[i00] + w10 * grad_y_[i10] + w01 * grad_y_[i01] + w11 * grad_y_[i11]);
  return s;
}

double StaticField::clearance_bound_m(const Position& p) const {
  return std::max(0.0, sample(p).distance_m - padded_.resolution_m * 0.70710678118654752);
}

// clearance_m is never below the true distance to the nearest blocked square, which is at least
// the centre distance D(c) of p's cell c less |p - c| and the square's half diagonal (each at most
// resolution / sqrt(2)); where it falls back to clearance_bound_m, the interpolated distance is at
// least D(c) less the diagonal of a cell (the four centres read are within it of c, and D changes
// by at most the distance moved), less resolution / sqrt(2). Both exceed D(c) - 2.1214 resolutions;
// the rest of 2.125 and the relative term cover D's float rounding.
double StaticField::clearance_floor_m(const Position& p) const {
  const Index c = padded_.cell_at(p);
  if (distance_.empty()) {
    return std::numeric_limits<double>::infinity();
  }
  if (!padded_.contains(c)) {
    return -std::numeric_limits<double>::infinity();
  }
  const double d = distance_[padded_.linear(c)];
  return d * (1.0 - 1e-6) - 2.125 * padded_.resolution_m;
}

bool StaticField::blocked(const Position& p) const {
  const Index c = padded_.cell_at(p);
  return !padded_.contains(c) || blocked_[padded_.linear(c)] != 0;
}

double StaticField::clearance_m(const Position& p) const {
  if (distance_.empty()) {
    return std::numeric_limits<double>::infinity();
  }
  const double res = padded_.resolution_m;
  const int w = padded_.width;
  const int h = padded_.height;
  const double u = (p.x() - padded_.origin_m.x()) / res - 0.5;
  const double v = (p.y() - padded_.origin_m.y()) / res - 0.5;
  const int x0 = static_cast<int>(std::floor(u));
  const int y0 = static_cast<int>(std::floor(v));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= w || y0 + 1 >= h) {
    return 0.0;  // on or beyond the padded border
  }
  const double half = 0.5 * res;
  double best2 = std::numeric_limits<double>::infinity();
  for (int y = std::max(0, y0 - 1); y <= std::min(h - 1, y0 + 2); ++y) {
    for (int x = std::max(0, x0 - 1); x <= std::min(w - 1, x0 + 2); ++x) {
      const Index& j = nearest_[static_cast<std::size_t>(y) * w + x];
      if (j.x() < 0) {
        return clearance_bound_m(p);  // far from every obstacle
      }
      const Position cc = padded_.center(j);
      const double dx = std::max(std::abs(p.x() - cc.x()) - half, 0.0);
      const double dy = std::max(std::abs(p.y() - cc.y()) - half, 0.0);
      best2 = std::min(best2, dx * dx + dy * dy);
    }
  }
  return std::sqrt(best2);
}

double StaticField::clearance_exact_m(const Position& p) const {
  const double res = padded_.resolution_m;
  const Index c = padded_.cell_at(p);
  if (!padded_.contains(c)) {
    return 0.0;
  }
  const int r = static_cast<int>(std::ceil(sample(p).distance_m / res)) + 3;
  double best2 = std::numeric_limits<double>::infinity();
  const double half = 0.5 * res;
  for (int y = c.y() - r; y <= c.y() + r; ++y) {
    for (int x = c.x() - r; x <= c.x() + r; ++x) {
      const Index q(x, y);
      if (padded_.contains(q) && blocked_[padded_.linear(q)] == 0) {
        continue;  // outside the padded grid counts as blocked (beyond the map edge)
      }
      const Position cc = padded_.center(q);
      const double dx = std::max(std::abs(p.x() - cc.x()) - half, 0.0);
      const double dy = std::max(std::abs(p.y() - cc.y()) - half, 0.0);
      best2 = std::min(best2, dx * dx + dy * dy);
    }
  }
  return std::sqrt(best2);
}

}  // namespace ridgeline::planning
