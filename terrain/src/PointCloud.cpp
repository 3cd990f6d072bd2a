#include "ridgeline/terrain/PointCloud.hpp"
#include "ridgeline/grid/Units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "BlockReader.hpp"
#include "ridgeline/grid/detail/Parallel.hpp"

namespace ridgeline::terrain {
namespace {

Bounds3 bounds_of_points(const Eigen::Vector3d& offset, const std::vector<Eigen::Vector3f>& points) {
  Bounds3 b;
  if (points.empty()) {
    return b;
  }
  // In chunks on every core, each from the first point, then merged in their order: the same as
  // one pass to the bit (the first of equal values is kept, and a NaN only if the first point has it).
  const std::size_t chunks = grid::detail::chunk_count(points.size());
  std::vector<Eigen::Vector3f> chunk_lo(chunks);
  std::vector<Eigen::Vector3f> chunk_hi(chunks);
  grid::detail::for_chunks(points.size(), [&](std::size_t k, std::size_t begin, std::size_t end) {
    Eigen::Vector3f lo = points.front();
    Eigen::Vector3f hi = lo;
    for (std::size_t i = begin; i < end; ++i) {
      lo = lo.cwiseMin(points[i]);
      hi = hi.cwiseMax(points[i]);
    }
    chunk_lo[k] = lo;
    chunk_hi[k] = hi;
  });
  Eigen::Vector3f lo = points.front();
  Eigen::Vector3f hi = lo;
  for (std::size_t k = 0; k < chunks; ++k) {
    lo = lo.cwiseMin(chunk_lo[k]);
    hi = hi.cwiseMax(chunk_hi[k]);
  }
  b.min_m = offset + lo.cast<double>();
  b.max_m = offset + hi.cast<double>();
  return b;
}

// Metres per unit of x and y at `centre` (in the cloud's units): the CRS's linear unit, or for
// degrees the meridian and parallel arc lengths of one degree on WGS 84 at that latitude.
Eigen::Vector2d metres_per_unit(const grid::Crs& crs, const Eigen::Vector2d& centre) {
  if (crs.geographic) {
    const double phi = deg_to_rad(centre.y());
    return {111412.84 * std::cos(phi) - 93.5 * std::cos(3 * phi) + 0.118 * std::cos(5 * phi),
            111132.954 - 559.822 * std::cos(2 * phi) + 1.175 * std::cos(4 * phi)};
  }
  const double s = crs.linear_unit_m > 0.0 ? crs.linear_unit_m : 1.0;
  return {s, s};
}

}  // namespace

double median_point_spacing_m(const PointCloud& cloud, std::size_t max_samples) {
  const std::size_t n = cloud.size();
  if (n < 2 || max_samples == 0) {
    return NAN;
  }
  const Bounds3 b = bounds_of(cloud);
  const Eigen::Vector2d lo = b.min_m.head<2>();
  const Eigen::Vector2d scale = metres_per_unit(cloud.crs, (b.min_m + b.max_m).head<2>() / 2.0);
  const Eigen::Vector2d extent = (b.max_m.head<2>() - lo).cwiseProduct(scale);
  if (!(extent.maxCoeff() > 0.0)) {
    return NAN;
  }
  // Positions in metres from `lo`, computed again where needed (no copy of the cloud in doubles).
  auto xy = [&](std::size_t i) -> Eigen::Vector2d { return (cloud.position(i).head<2>() - lo).cwiseProduct(scale); };
  // Buckets of about one point each (at least extent / n wide, so that a line of points gets no
  // more than about 3n buckets), filled by a counting sort.
  const double h =
      std::max(std::sqrt(extent.x() * extent.y() / static_cast<double>(n)), extent.maxCoeff() / static_cast<double>(n));
  // An extent too large for doubles (coordinates 1e300 apart) has no spacing to speak of.
  if (!std::isfinite(h) || !(h > 0.0) || !extent.allFinite()) {
    return NAN;
  }
  const double max_side = 4.0 * static_cast<double>(n) + 1.0;
  const int w = static_cast<int>(std::min(extent.x() / h, max_side)) + 1;
  const int ht = static_cast<int>(std::min(extent.y() / h, max_side)) + 1;
  // Times the inverse rather than divided by h (a division per coordinate was most of the
  // sorting): a point then lies at most a few 1e-8 h on the far side of its bucket's edge, which
  // the search's stopping distance allows for (kEdgeSlack).
  const double inv_h = 1.0 / h;
  constexpr double kEdgeSlack = 1e-6;  // [h]
  auto cell_of = [&](const Eigen::Vector2d& q) {
    return Eigen::Vector2i(std::clamp(static_cast<int>(q.x() * inv_h), 0, w - 1),
                           std::clamp(static_cast<int>(q.y() * inv_h), 0, ht - 1));
  };
  auto bucket_of = [&](std::size_t i) {
    const Eigen::Vector2i c = cell_of(xy(i));
    return static_cast<std::size_t>(c.y()) * w + c.x();
  };
  // The buckets and the order of the points in them: 32-bit indices where they fit (half the memory).
  auto search = [&](auto index_type) -> double {
    using Idx = decltype(index_type);
    // end[b]: the end of bucket b's points in `order` (and so the start of bucket b + 1).
    std::vector<Idx> end = grid::detail::layer_of(static_cast<std::size_t>(w) * ht, Idx{0});
    for (std::size_t i = 0; i < n; ++i) {
      ++end[bucket_of(i)];
    }
    std::size_t total = 0;
    for (auto& e : end) {
      total += e;
      e = static_cast<Idx>(total - e);  // for now, the start
    }
    std::vector<Idx> order = grid::detail::layer_of(n, Idx{0});
    for (std::size_t i = 0; i < n; ++i) {
      order[end[bucket_of(i)]++] = static_cast<Idx>(i);
    }
    auto start_of = [&](std::size_t k) { return k == 0 ? std::size_t{0} : std::size_t{end[k - 1]}; };
    constexpr double kSameSq = 1e-12;  // closer than 1 micrometre: the same xy position (another return)
    const std::size_t stride = (n + max_samples - 1) / max_samples;
    // The sampled points' nearest neighbours, searched on every core (each on its own).
    const std::size_t queries = (n + stride - 1) / stride;
    std::vector<double> found(queries, NAN);
    grid::detail::parallel_rows(static_cast<int>((queries + 255) / 256), [&](int q_begin, int q_end) {
      for (std::size_t j = static_cast<std::size_t>(q_begin) * 256;
           j < std::min(queries, static_cast<std::size_t>(q_end) * 256); ++j) {
        const std::size_t i = j * stride;
        const Eigen::Vector2d qi = xy(i);
        const Eigen::Vector2i c = cell_of(qi);
        double best_sq = INFINITY;
        // Rings of buckets at Chebyshev distance r; every point beyond ring r is at least r * h away.
        for (int r = 0; r <= std::max(w, ht); ++r) {
          for (int cy = c.y() - r; cy <= c.y() + r; ++cy) {
            if (cy < 0 || cy >= ht) {
              continue;
            }
            const bool edge_row = cy == c.y() - r || cy == c.y() + r;
            for (int cx = c.x() - r; cx <= c.x() + r; cx += edge_row ? 1 : 2 * std::max(r, 1)) {
              if (cx < 0 || cx >= w) {
                continue;
              }
              const std::size_t cell = static_cast<std::size_t>(cy) * w + cx;
              for (std::size_t k = start_of(cell); k < end[cell]; ++k) {
                const double d_sq = (xy(order[k]) - qi).squaredNorm();
                if (d_sq > kSameSq && d_sq < best_sq) {
                  best_sq = d_sq;
                }
              }
            }
          }
          const double beyond_m = (r - kEdgeSlack) * h;  // no point outside rings 0..r is nearer
          if (beyond_m > 0.0 && best_sq <= beyond_m * beyond_m) {
            break;
          }
        }
        if (std::isfinite(best_sq)) {
          found[j] = std::sqrt(best_sq);
        }
      }
    });
    std::vector<double> nearest;
    nearest.reserve(queries);
    for (const double d : found) {
      if (!std::isnan(d)) {
        nearest.push_back(d);
      }
    }
    if (nearest.empty()) {
      return NAN;
    }
    auto mid = nearest.begin() + static_cast<std::ptrdiff_t>(nearest.size() / 2);
    std::nth_element(nearest.begin(), mid, nearest.end());
    return *mid;
  };
  return n <= 0xFFFFFFFFULL ? search(std::uint32_t{0}) : search(std::size_t{0});
}

Bounds3 bounds_of(const PointCloud& cloud) { return bounds_of_points(cloud.offset_m, cloud.points); }
Bounds3 bounds_of(const TriangleMesh& mesh) { return bounds_of_points(mesh.offset_m, mesh.vertices); }

}  // namespace ridgeline::terrain
