#include "ridgeline/terrain/Features.hpp"
#include "ridgeline/grid/Units.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "ridgeline/grid/detail/LayerMemory.hpp"
#include "ridgeline/grid/detail/Parallel.hpp"

namespace ridgeline::terrain {
namespace {

struct Offset {
  int dx;
  int dy;
};

// Cell offsets within a disk of radius_cells (at least the 8 neighbours), centre excluded.
std::vector<Offset> disk(double radius_cells) {
  const double r = std::max(radius_cells, std::sqrt(2.0)) + 1e-9;
  const int ri = static_cast<int>(std::floor(r));
  std::vector<Offset> out;
  for (int dy = -ri; dy <= ri; ++dy) {
    for (int dx = -ri; dx <= ri; ++dx) {
      if ((dx != 0 || dy != 0) && dx * dx + dy * dy <= r * r) {
        out.push_back({dx, dy});
      }
    }
  }
  return out;
}

}  // namespace

Expected<std::vector<float>> compute_roughness(const grid::GridGeometry& g, const std::vector<float>& z,
                                               double radius_m, const grid::ProgressCallback& progress) {
  std::vector<float> out = grid::detail::layer_of(z.size(), NAN);
  // No cell lies farther than the grid's diagonal: the window is clipped to it, to the same result.
  const std::vector<Offset> window = disk(std::min(radius_m / g.resolution_m, std::hypot(g.width, g.height)));
  const int w = g.width;
  const int h = g.height;
  const double res = g.resolution_m;
  int reach = 0;
  double sum_dx2 = 0.0;
  double sum_dy2 = 0.0;
  for (const Offset& o : window) {
    reach = std::max({reach, std::abs(o.dx), std::abs(o.dy)});
    sum_dx2 += o.dx * o.dx;
    sum_dy2 += o.dy * o.dy;
  }
  const double n_full = static_cast<double>(window.size()) + 1.0;
  const bool finished = grid::detail::parallel_rows(h, progress, "features", [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      for (int x = 0; x < w; ++x) {
        const float zc = z[static_cast<std::size_t>(y) * w + x];
        if (std::isnan(zc)) {
          continue;
        }
        // Fast path: a complete window is symmetric, so the normal equations are diagonal.
        bool complete = x - reach >= 0 && y - reach >= 0 && x + reach < w && y + reach < h;
        if (complete) {
          double suz = 0, svz = 0, sz = 0, szz = 0;
          for (const Offset& o : window) {
            const float zn = z[static_cast<std::size_t>(y + o.dy) * w + (x + o.dx)];
            if (std::isnan(zn)) {
              complete = false;
              break;
            }
            const double d = static_cast<double>(zn) - zc;
            suz += o.dx * d;
            svz += o.dy * d;
            sz += d;
            szz += d * d;
          }
          if (complete) {
            // Plane d = a u + b v + c with u = dx * res: a res = suz / sum(dx^2), etc.
            const double ssr = szz - (suz * suz) / sum_dx2 - (svz * svz) / sum_dy2 - (sz * sz) / n_full;
            out[static_cast<std::size_t>(y) * w + x] = static_cast<float>(std::sqrt(std::max(0.0, ssr) / n_full));
            continue;
          }
        }
        // Moments of (u, v, dz) in local metres, the centre included (u = v = dz = 0).
        double n = 1.0;
        double su = 0, sv = 0, sz = 0, suu = 0, suv = 0, svv = 0, suz = 0, svz = 0, szz = 0;
        for (const Offset& o : window) {
          const int xx = x + o.dx;
          const int yy = y + o.dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) {
            continue;
          }
          const float zn = z[static_cast<std::size_t>(yy) * w + xx];
          if (std::isnan(zn)) {
            continue;
          }
          const double u = o.dx * res;
          const double v = o.dy * res;
          const double d = static_cast<double>(zn) - zc;
          n += 1.0;
          su += u;
          sv += v;
          sz += d;
          suu += u * u;
          suv += u * v;
          svv += v * v;
          suz += u * d;
          svz += v * d;
          szz += d * d;
        }
        if (n < 4.0) {
          continue;
        }
        Eigen::Matrix3d a;
        a << suu, suv, su, suv, svv, sv, su, sv, n;
        const Eigen::Vector3d b(suz, svz, sz);
        const double det = a.determinant();
        if (!(std::abs(det) > 1e-12 * std::pow(suu + svv + 1e-30, 2) * n)) {
          continue;  // collinear samples: no plane
        }
        const Eigen::Vector3d coef = a.inverse() * b;
        const double ssr = std::max(0.0, szz - coef.dot(b));
        out[static_cast<std::size_t>(y) * w + x] = static_cast<float>(std::sqrt(ssr / n));
      }
    }
  });
  if (!finished) {
    return Error{ErrorCode::kCancelled, "features: cancelled"};
  }
  return out;
}

Expected<StepLayers> compute_step(const grid::GridGeometry& g, const std::vector<float>& z, double radius_m,
                                  const grid::ProgressCallback& progress) {
  StepLayers s;
  s.rise = grid::detail::layer_of(z.size(), NAN);
  s.drop = grid::detail::layer_of(z.size(), NAN);
  s.step = grid::detail::layer_of(z.size(), NAN);
  // No cell lies farther than the grid's diagonal: the window is clipped to it, to the same result.
  const std::vector<Offset> window = disk(std::min(radius_m / g.resolution_m, std::hypot(g.width, g.height)));
  const int w = g.width;
  const int h = g.height;
  const double res = g.resolution_m;
  auto value = [&](int x, int y) -> double {
    if (x < 0 || y < 0 || x >= w || y >= h) {
      return NAN;
    }
    return z[static_cast<std::size_t>(y) * w + x];
  };
  // The minmod of the two one-sided differences: the local slope, unless the two sides disagree
  // (a ledge, a trench wall, a peak), where the gentler side wins.
  auto minmod = [](double a, double b) {
    if (std::isnan(a)) {
      return std::isnan(b) ? 0.0 : b;
    }
    if (std::isnan(b)) {
      return a;
    }
    if (a * b <= 0.0) {
      return 0.0;
    }
    return std::abs(a) < std::abs(b) ? a : b;
  };
  const bool finished = grid::detail::parallel_rows(h, progress, "features", [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        const double zc = z[i];
        if (std::isnan(zc)) {
          continue;
        }
        const double gx = minmod((value(x + 1, y) - zc) / res, (zc - value(x - 1, y)) / res);
        const double gy = minmod((value(x, y + 1) - zc) / res, (zc - value(x, y - 1)) / res);
        double rise = 0.0;
        double drop = 0.0;
        for (const Offset& o : window) {
          const double zn = value(x + o.dx, y + o.dy);
          if (std::isnan(zn)) {
            continue;
          }
          const double d = zn - zc - (gx * o.dx + gy * o.dy) * res;
          rise = std::max(rise, d);
          drop = std::max(drop, -d);
        }
        s.rise[i] = static_cast<float>(rise);
        s.drop[i] = static_cast<float>(drop);
        s.step[i] = rise >= drop ? s.rise[i] : -s.drop[i];
      }
    }
  });
  if (!finished) {
    return Error{ErrorCode::kCancelled, "features: cancelled"};
  }
  return s;
}

Expected<std::vector<float>> compute_gully_depth(const grid::GridGeometry& g, const std::vector<float>& z,
                                                 double max_width_m, double min_depth_m,
                                                 const grid::ProgressCallback& progress) {
  std::vector<float> out = grid::detail::layer_of(z.size(), NAN);
  const int w = g.width;
  const int h = g.height;
  const Offset dirs[4] = {{1, 0}, {0, 1}, {1, 1}, {1, -1}};
  const bool finished = grid::detail::parallel_rows(h, progress, "features", [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        const float zc = z[i];
        if (std::isnan(zc)) {
          continue;
        }
        float best = 0.0F;
        for (const Offset& d : dirs) {
          const double step_m = g.resolution_m * std::sqrt(static_cast<double>(d.dx * d.dx + d.dy * d.dy));
          const int k_max =
              static_cast<int>(std::min(std::floor(max_width_m / step_m + 1e-9), static_cast<double>(std::max(w, h))));
          float side[2] = {-INFINITY, -INFINITY};
          for (int s = 0; s < 2; ++s) {
            const int sign = s == 0 ? 1 : -1;
            for (int k = 1; k <= k_max; ++k) {
              const int xx = x + sign * k * d.dx;
              const int yy = y + sign * k * d.dy;
              if (xx < 0 || yy < 0 || xx >= w || yy >= h) {
                break;
              }
              const float zn = z[static_cast<std::size_t>(yy) * w + xx];
              if (!std::isnan(zn)) {
                side[s] = std::max(side[s], zn);
              }
            }
          }
          const float depth = std::min(side[0], side[1]) - zc;
          if (std::isfinite(depth)) {
            best = std::max(best, depth);
          }
        }
        out[i] = best >= min_depth_m ? best : 0.0F;
      }
    }
  });
  if (!finished) {
    return Error{ErrorCode::kCancelled, "features: cancelled"};
  }
  return out;
}

}  // namespace ridgeline::terrain
