#include "ridgeline/grid/Slope.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "ridgeline/grid/Units.hpp"
#include "ridgeline/grid/detail/LayerMemory.hpp"
#include "ridgeline/grid/detail/Parallel.hpp"

namespace ridgeline::grid {

Eigen::Vector2d horn_gradient(const GridGeometry& g, const std::vector<float>& z, int x, int y) {
  const int w = g.width;
  const int h = g.height;
  const double res = g.resolution_m;
  const double e = z[static_cast<std::size_t>(y) * w + x];
  if (std::isnan(e)) {
    return {NAN, NAN};
  }
  auto raw = [&](int dx, int dy) -> double {
    const int xx = x + dx;
    const int yy = y + dy;
    if (xx < 0 || yy < 0 || xx >= w || yy >= h) {
      return NAN;
    }
    return z[static_cast<std::size_t>(yy) * w + xx];
  };
  auto value = [&](int dx, int dy) -> double {
    const double v = raw(dx, dy);
    if (!std::isnan(v)) {
      return v;
    }
    // Extrapolate the plane through known cells: through the centre, else along a row or column.
    const double opposite = raw(-dx, -dy);
    if (!std::isnan(opposite)) {
      return 2.0 * e - opposite;
    }
    if (dx != 0 && dy != 0) {
      const double row_mid = raw(0, dy);
      const double row_far = raw(-dx, dy);
      if (!std::isnan(row_mid) && !std::isnan(row_far)) {
        return 2.0 * row_mid - row_far;
      }
      const double col_mid = raw(dx, 0);
      const double col_far = raw(dx, -dy);
      if (!std::isnan(col_mid) && !std::isnan(col_far)) {
        return 2.0 * col_mid - col_far;
      }
    }
    return e;
  };
  // Horn's weights; rows of the grid grow northwards (y up).
  const double dzdx =
      ((value(1, 1) + 2.0 * value(1, 0) + value(1, -1)) - (value(-1, 1) + 2.0 * value(-1, 0) + value(-1, -1))) /
      (8.0 * res);
  const double dzdy =
      ((value(-1, 1) + 2.0 * value(0, 1) + value(1, 1)) - (value(-1, -1) + 2.0 * value(0, -1) + value(1, -1))) /
      (8.0 * res);
  return {dzdx, dzdy};
}

double slope_deg_of(const Eigen::Vector2d& gradient) {
  return std::atan(std::sqrt(gradient.x() * gradient.x() + gradient.y() * gradient.y())) * kRadToDeg;
}

double slope_deg_at(const GridGeometry& g, const std::vector<float>& z, int x, int y) {
  return static_cast<float>(slope_deg_of(horn_gradient(g, z, x, y)));
}

std::vector<float> compute_slope_deg(const GridGeometry& g, const std::vector<float>& z) {
  std::vector<float> out = detail::layer_of(z.size(), NAN);
  const int w = g.width;
  const int h = g.height;
  const double res = g.resolution_m;
  detail::parallel_rows(h, [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * w;
      const bool inner_row = y > 0 && y + 1 < h;
      for (int x = 0; x < w; ++x) {
        if (std::isnan(z[row + x])) {
          continue;
        }
        // Fast path: an inner cell with its 8 neighbours known takes them as they are (the same
        // arithmetic, in the same order, as horn_gradient).
        if (inner_row && x > 0 && x + 1 < w) {
          const float* up = z.data() + row + w + x;    // y + 1
          const float* mid = z.data() + row + x;       // y
          const float* down = z.data() + row - w + x;  // y - 1
          const double nw = up[-1], n = up[0], ne = up[1];
          const double wv = mid[-1], ev = mid[1];
          const double sw = down[-1], sv = down[0], se = down[1];
          if (!std::isnan(nw + n + ne + wv + ev + sw + sv + se)) {
            const double dzdx = ((ne + 2.0 * ev + se) - (nw + 2.0 * wv + sw)) / (8.0 * res);
            const double dzdy = ((nw + 2.0 * n + ne) - (sw + 2.0 * sv + se)) / (8.0 * res);
            out[row + x] = static_cast<float>(slope_deg_of({dzdx, dzdy}));
            continue;
          }
        }
        out[row + x] = static_cast<float>(slope_deg_of(horn_gradient(g, z, x, y)));
      }
    }
  });
  return out;
}

float hillshade_at(const GridGeometry& g, const std::vector<float>& z, int x, int y) {
  const Eigen::Vector2d gradient = horn_gradient(g, z, x, y);
  if (std::isnan(gradient.x())) {
    return NAN;
  }
  const double azimuth = deg_to_rad(315.0);
  const double altitude = deg_to_rad(45.0);
  const double slope = std::atan(gradient.norm());
  const double aspect = std::atan2(-gradient.x(), -gradient.y());  // the direction the surface faces, from north
  const double shade =
      std::cos(altitude) * std::cos(slope) + std::sin(altitude) * std::sin(slope) * std::cos(azimuth - aspect);
  return static_cast<float>(std::clamp(shade, 0.0, 1.0));
}

std::vector<float> hillshade(const GridGeometry& g, const std::vector<float>& z) {
  std::vector<float> out = detail::layer_of(z.size(), NAN);
  detail::parallel_rows(g.height, [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      for (int x = 0; x < g.width; ++x) {
        out[static_cast<std::size_t>(y) * g.width + x] = hillshade_at(g, z, x, y);
      }
    }
  });
  return out;
}

GradientLayers central_gradient(const GridGeometry& geometry, const std::vector<float>& elevation) {
  const int w = geometry.width;
  const int h = geometry.height;
  const double res = geometry.resolution_m;
  GradientLayers out;
  out.x.assign(elevation.size(), 0.0);
  out.y.assign(elevation.size(), 0.0);
  auto z = [&](int x, int y) { return static_cast<double>(elevation[static_cast<std::size_t>(y) * w + x]); };
  // Central difference where both neighbours are known, else one-sided, else flat.
  auto derivative = [res](double lo, double mid, double hi) {
    const bool has_lo = !std::isnan(lo);
    const bool has_hi = !std::isnan(hi);
    if (has_lo && has_hi) {
      return (hi - lo) / (2.0 * res);
    }
    if (has_hi) {
      return (hi - mid) / res;
    }
    if (has_lo) {
      return (mid - lo) / res;
    }
    return 0.0;
  };
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const double zc = z(x, y);
      if (std::isnan(zc)) {
        out.x[i] = kNan;
        out.y[i] = kNan;
        continue;
      }
      out.x[i] = derivative(x > 0 ? z(x - 1, y) : kNan, zc, x + 1 < w ? z(x + 1, y) : kNan);
      out.y[i] = derivative(y > 0 ? z(x, y - 1) : kNan, zc, y + 1 < h ? z(x, y + 1) : kNan);
    }
  }
  return out;
}

}  // namespace ridgeline::grid
