#include "ridgeline/grid/DistanceTransform.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "ridgeline/grid/detail/LayerMemory.hpp"
#include "ridgeline/grid/detail/Parallel.hpp"

namespace ridgeline::grid {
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
  std::vector<float> out = detail::layer_of(geometry.cell_count(), std::numeric_limits<float>::infinity());
  if (geometry.empty()) {
    return out;
  }
  // Columns first: with obstacles at 0 and the rest at infinity, the 1-D transform of a column is
  // the squared distance to its nearest obstacle, found exactly by a sweep down and one up. The
  // sweeps go along rows in stripes of 16 columns (one cache line of `column`) so that memory is
  // read in order, and the stripes are spread over the cores. `column` holds the distance in
  // cells (kNone: no obstacle in the column), 4 bytes a cell instead of the 8 of a double grid:
  // the row pass squares it into the same double as before, so the result is bit for bit the
  // same as the transform of both passes with transform_1d.
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  constexpr int kStripe = 16;
  // Not filled first: the sweep down writes every cell (and so first touches it, on every core).
  std::unique_ptr<std::uint32_t[]> column_cells(new std::uint32_t[geometry.cell_count()]);
  detail::prefer_huge_pages(column_cells.get(), geometry.cell_count() * sizeof(std::uint32_t));
  std::uint32_t* column = column_cells.get();
  const int stripes = (w + kStripe - 1) / kStripe;
  detail::parallel_rows(stripes, [&](int s_begin, int s_end) {
    for (int s = s_begin; s < s_end; ++s) {
      const int x0 = s * kStripe;
      const int n = std::min(kStripe, w - x0);
      std::int64_t last[kStripe];
      for (int k = 0; k < n; ++k) {
        last[k] = -1;
      }
      for (int y = 0; y < h; ++y) {
        const std::size_t row = static_cast<std::size_t>(y) * w + x0;
        for (int k = 0; k < n; ++k) {
          if (is_obstacle[row + k] != 0) {
            last[k] = y;
          }
          column[row + k] = last[k] < 0 ? kNone : static_cast<std::uint32_t>(y - last[k]);
        }
      }
      for (int k = 0; k < n; ++k) {
        last[k] = -1;
      }
      for (int y = h - 1; y >= 0; --y) {
        const std::size_t row = static_cast<std::size_t>(y) * w + x0;
        for (int k = 0; k < n; ++k) {
          if (is_obstacle[row + k] != 0) {
            last[k] = y;
          }
          if (last[k] >= 0) {
            column[row + k] = std::min(column[row + k], static_cast<std::uint32_t>(last[k] - y));
          }
        }
      }
    }
  });
  detail::parallel_rows(h, [&](int y_begin, int y_end) {
    // Scratch kept by each thread: parallel_rows hands out one row at a time.
    thread_local std::vector<double> f;
    thread_local std::vector<double> d;
    thread_local std::vector<int> v;
    thread_local std::vector<double> z;
    f.resize(static_cast<std::size_t>(w));
    d.resize(static_cast<std::size_t>(w));
    v.resize(static_cast<std::size_t>(w));
    z.resize(static_cast<std::size_t>(w) + 1);
    for (int y = y_begin; y < y_end; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * w;
      for (int x = 0; x < w; ++x) {
        const std::uint32_t c = column[row + x];
        f[static_cast<std::size_t>(x)] = c == kNone ? kInf : static_cast<double>(c) * static_cast<double>(c);
      }
      transform_1d(f.data(), w, d.data(), v.data(), z.data());
      for (int x = 0; x < w; ++x) {
        out[row + x] = static_cast<float>(std::sqrt(d[static_cast<std::size_t>(x)]) * geometry.resolution_m);
      }
    }
  });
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

}  // namespace ridgeline::grid
