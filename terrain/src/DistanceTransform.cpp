#include "ridgeline/terrain/DistanceTransform.hpp"

#include <cmath>
#include <limits>

namespace ridgeline::terrain {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// One-dimensional squared distance transform of a sampled function f (Felzenszwalb & Huttenlocher).
// Writes d[q] = min_p ((q - p)^2 + f[p]); v and z are scratch of size n and n + 1.
void transform_1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  int first = 0;
  while (first < n && std::isinf(f[first])) {
    ++first;
  }
  if (first == n) {
    for (int q = 0; q < n; ++q) {
      d[q] = kInf;
    }
    return;
  }
  v[0] = first;
  z[0] = -kInf;
  z[1] = kInf;
  for (int q = first + 1; q < n; ++q) {
    if (std::isinf(f[q])) {
      continue;
    }
    double s = 0.0;
    while (true) {
      const int p = v[k];
      s = ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
      if (s <= z[k] && k > 0) {
        --k;
      } else {
        break;
      }
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = kInf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) {
      ++k;
    }
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

}  // namespace

std::vector<float> distance_transform(const GridGeometry& geometry, const std::vector<std::uint8_t>& is_obstacle) {
  const int w = geometry.width;
  const int h = geometry.height;
  std::vector<float> out(geometry.cell_count(), std::numeric_limits<float>::infinity());
  if (geometry.empty()) {
    return out;
  }
  const int n = std::max(w, h);
  std::vector<double> grid(geometry.cell_count());
  std::vector<double> f(static_cast<std::size_t>(n));
  std::vector<double> d(static_cast<std::size_t>(n));
  std::vector<int> v(static_cast<std::size_t>(n));
  std::vector<double> z(static_cast<std::size_t>(n) + 1);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    grid[i] = is_obstacle[i] != 0 ? 0.0 : kInf;
  }
  // Columns, then rows.
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y) {
      f[static_cast<std::size_t>(y)] = grid[static_cast<std::size_t>(y) * w + x];
    }
    transform_1d(f.data(), h, d.data(), v.data(), z.data());
    for (int y = 0; y < h; ++y) {
      grid[static_cast<std::size_t>(y) * w + x] = d[static_cast<std::size_t>(y)];
    }
  }
  for (int y = 0; y < h; ++y) {
    double* row = grid.data() + static_cast<std::size_t>(y) * w;
    transform_1d(row, w, d.data(), v.data(), z.data());
    for (int x = 0; x < w; ++x) {
      out[static_cast<std::size_t>(y) * w + x] =
          static_cast<float>(std::sqrt(d[static_cast<std::size_t>(x)]) * geometry.resolution_m);
    }
  }
  return out;
}

std::vector<float> obstacle_distance(const CostGrid& grid, bool unknown_is_obstacle) {
  std::vector<std::uint8_t> obstacle(grid.cost.size());
  for (std::size_t i = 0; i < grid.cost.size(); ++i) {
    const float c = grid.cost[i];
    obstacle[i] = (CostGrid::is_lethal(c) || (unknown_is_obstacle && CostGrid::is_unknown(c))) ? 1 : 0;
  }
  return distance_transform(grid.geometry, obstacle);
}

CostGrid inflate_lethal(const CostGrid& grid, double radius_m) {
  CostGrid out = grid;
  if (radius_m <= 0.0) {
    return out;
  }
  const std::vector<float> dist = obstacle_distance(grid, false);
  // A small tolerance so that a radius of exactly k cells includes the cells k away.
  const double limit = radius_m + 1e-6 * grid.geometry.resolution_m;
  for (std::size_t i = 0; i < dist.size(); ++i) {
    if (dist[i] <= limit) {
      out.cost[i] = CostGrid::kLethal;
    }
  }
  return out;
}

}  // namespace ridgeline::terrain
