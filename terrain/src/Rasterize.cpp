#include "ridgeline/terrain/Rasterize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "IoUtil.hpp"
#include "ridgeline/terrain/DistanceTransform.hpp"
#include "ridgeline/terrain/Format.hpp"

namespace ridgeline::terrain {
namespace {

constexpr std::uint32_t kOutside = std::numeric_limits<std::uint32_t>::max();

// The two-pass binning shared by clouds and meshes: `cells[i]` is the cell of sample i (kOutside
// for none) and z[i] its height relative to z_offset.
template <class ZOf>
Expected<LayeredGrid> bin_samples(const GridGeometry& g, const std::vector<std::uint32_t>& cells, const ZOf& z_of,
                                  double z_offset, const RasterizeParams& params) {
  const std::size_t n_cells = g.cell_count();
  std::vector<float> lo(n_cells, INFINITY);
  std::vector<float> lo2(n_cells, INFINITY);  // the second-lowest sample
  std::vector<float> hi(n_cells, -INFINITY);
  std::vector<std::uint32_t> all_n(n_cells, 0);
  const std::size_t n = cells.size();
  detail::ProgressTicker ticker(params.progress, "rasterize", 2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cells[i];
    if (c != kOutside) {
      const float z = z_of(i);
      if (z < lo[c]) {
        lo2[c] = lo[c];
        lo[c] = z;
      } else if (z < lo2[c]) {
        lo2[c] = z;
      }
      hi[c] = std::max(hi[c], z);
      ++all_n[c];
    }
    if ((i & 0xFFFFF) == 0 && !ticker.tick(i)) {
      return Error{ErrorCode::kCancelled, "rasterize: cancelled"};
    }
  }
  // In a cell of 4 or more samples, a lone sample more than the ground band below all others (a
  // multipath return) is not the ground: the reference becomes the second-lowest sample.
  std::vector<float>& ref = lo2;
  for (std::size_t c = 0; c < n_cells; ++c) {
    ref[c] = (all_n[c] >= 4 && lo2[c] - lo[c] > params.ground_band_m) ? lo2[c] : lo[c];
  }
  std::vector<double> sum(n_cells, 0.0);
  std::vector<std::uint32_t> ground_n(n_cells, 0);
  std::vector<float> clutter_top(n_cells, -INFINITY);
  const auto band = static_cast<float>(params.ground_band_m);
  const auto clearance = static_cast<float>(params.clearance_height_m);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cells[i];
    if (c == kOutside) {
      continue;
    }
    const float z = z_of(i);
    const float above = z - ref[c];
    if (above < 0.0F) {
      continue;  // the outlier below the ground
    }
    if (above <= band) {
      sum[c] += z;
      ++ground_n[c];
    } else if (above <= clearance) {
      clutter_top[c] = std::max(clutter_top[c], z);
    }
    if ((i & 0xFFFFF) == 0 && !ticker.tick(n + i)) {
      return Error{ErrorCode::kCancelled, "rasterize: cancelled"};
    }
  }
  LayeredGrid grid(g);
  auto& elevation = grid.add(layers::kElevation, NAN);
  auto& zmin = grid.add(layers::kMin, NAN);
  auto& zmax = grid.add(layers::kMax, NAN);
  auto& count = grid.add(layers::kCount, 0.0F);
  auto& clutter = grid.add(layers::kClutter, NAN);
  for (std::size_t c = 0; c < n_cells; ++c) {
    if (all_n[c] == 0) {
      continue;
    }
    const double ground = sum[c] / ground_n[c];
    elevation[c] = static_cast<float>(z_offset + ground);
    zmin[c] = static_cast<float>(z_offset + lo[c]);
    zmax[c] = static_cast<float>(z_offset + hi[c]);
    count[c] = static_cast<float>(all_n[c]);
    clutter[c] = std::isfinite(clutter_top[c]) ? static_cast<float>(clutter_top[c] - ground) : 0.0F;
  }
  ticker.finish();
  return grid;
}

Status check_params(const GridGeometry& g, const RasterizeParams& params) {
  if (g.empty() || !(g.resolution_m > 0.0)) {
    return Error{ErrorCode::kInvalidArgument, "rasterize: the grid geometry is empty"};
  }
  if (g.cell_count() >= kOutside) {
    return Error{ErrorCode::kLimitExceeded, "rasterize: more than 2^32 cells", "max_cells"};
  }
  if (!(params.ground_band_m >= 0.0) || !(params.clearance_height_m >= params.ground_band_m)) {
    return Error{ErrorCode::kInvalidArgument, "rasterize: need 0 <= ground_band_m <= clearance_height_m"};
  }
  return {};
}

}  // namespace

Expected<GridGeometry> geometry_from_bounds(const Bounds3& bounds, double cell_size_m, std::size_t max_cells) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m)) {
    return Error{ErrorCode::kInvalidArgument, "cell size must be a positive number of metres"};
  }
  if (bounds.empty() || !bounds.min_m.allFinite() || !bounds.max_m.allFinite()) {
    // Bad data, not a bad parameter: no point with finite coordinates (an all-NODATA raster, an
    // empty cloud) or coordinates too far apart for the map frame.
    return Error{ErrorCode::kParse, "the data have no extent (no points, or coordinates not finite or too far apart)"};
  }
  GridGeometry g;
  g.resolution_m = cell_size_m;
  const Eigen::Vector2d lo = (bounds.min_m.head<2>() / cell_size_m).array().floor() * cell_size_m;
  const Eigen::Vector2d cells = ((bounds.max_m.head<2>() - lo) / cell_size_m).array().floor() + 1.0;
  if (cells.x() * cells.y() > static_cast<double>(max_cells) || cells.maxCoeff() > 1e9) {
    return Error{ErrorCode::kLimitExceeded, "a grid of " + std::to_string(static_cast<long long>(cells.x())) + " x " +
                                                std::to_string(static_cast<long long>(cells.y())) + " cells of " +
                                                compact_number(cell_size_m) + " m exceeds the limit of " +
                                                std::to_string(max_cells) + " cells; use larger cells",
                 "max_cells"};
  }
  g.origin_m = lo;
  g.width = static_cast<int>(cells.x());
  g.height = static_cast<int>(cells.y());
  return g;
}

Expected<LayeredGrid> rasterize(const PointCloud& cloud, const GridGeometry& g, const RasterizeParams& params) {
  if (Status s = check_params(g, params); !s) {
    return s.error();
  }
  const double inv = 1.0 / g.resolution_m;
  const Eigen::Vector2d shift = cloud.offset_m.head<2>() - g.origin_m;
  std::vector<std::uint32_t> cells(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    const double fx = (shift.x() + p.x()) * inv;
    const double fy = (shift.y() + p.y()) * inv;
    if (fx >= 0.0 && fy >= 0.0 && fx < g.width && fy < g.height && std::isfinite(p.z())) {
      cells[i] = static_cast<std::uint32_t>(static_cast<std::size_t>(fy) * g.width + static_cast<std::size_t>(fx));
    } else {
      cells[i] = kOutside;
    }
  }
  return bin_samples(
      g, cells, [&cloud](std::size_t i) { return cloud.points[i].z(); }, cloud.offset_m.z(), params);
}

Expected<LayeredGrid> rasterize(const TriangleMesh& mesh, const GridGeometry& g, const RasterizeParams& params) {
  if (Status s = check_params(g, params); !s) {
    return s.error();
  }
  const double inv = 1.0 / g.resolution_m;
  const Eigen::Vector2d shift = mesh.offset_m.head<2>() - g.origin_m;
  std::vector<std::uint32_t> cells;
  std::vector<float> z;
  cells.reserve(mesh.vertices.size() * 2);
  z.reserve(mesh.vertices.size() * 2);
  // Vertices in grid units (cell (i, j) has its centre at (i + 0.5, j + 0.5)).
  std::vector<Eigen::Vector2d> uv(mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3f& p = mesh.vertices[i];
    uv[i] = Eigen::Vector2d((shift.x() + p.x()) * inv, (shift.y() + p.y()) * inv);
    const Index c(static_cast<int>(std::floor(uv[i].x())), static_cast<int>(std::floor(uv[i].y())));
    if (g.contains(c) && std::isfinite(p.z())) {
      cells.push_back(static_cast<std::uint32_t>(g.linear(c)));
      z.push_back(p.z());
    }
  }
  detail::ProgressTicker ticker(params.progress, "triangles", mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    if (tri[0] >= uv.size() || tri[1] >= uv.size() || tri[2] >= uv.size()) {
      return Error{ErrorCode::kInvalidArgument,
                   "rasterize: triangle " + std::to_string(t) + " has a vertex index out of range"};
    }
    const Eigen::Vector2d& a = uv[tri[0]];
    const Eigen::Vector2d& b = uv[tri[1]];
    const Eigen::Vector2d& c = uv[tri[2]];
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-12 || !std::isfinite(det)) {
      continue;  // vertical or degenerate in plan view: its vertices were binned above
    }
    const double za = mesh.vertices[tri[0]].z();
    const double zb = mesh.vertices[tri[1]].z();
    const double zc = mesh.vertices[tri[2]].z();
    const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x(), b.x(), c.x()}) - 0.5)));
    const int x1 = std::min(g.width - 1, static_cast<int>(std::floor(std::max({a.x(), b.x(), c.x()}) - 0.5)));
    const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y(), b.y(), c.y()}) - 0.5)));
    const int y1 = std::min(g.height - 1, static_cast<int>(std::floor(std::max({a.y(), b.y(), c.y()}) - 0.5)));
    constexpr double kEps = -1e-9;
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5;
        const double py = y + 0.5;
        const double w1 = ((px - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (py - a.y())) / det;
        const double w2 = ((b.x() - a.x()) * (py - a.y()) - (px - a.x()) * (b.y() - a.y())) / det;
        const double w0 = 1.0 - w1 - w2;
        if (w0 >= kEps && w1 >= kEps && w2 >= kEps) {
          cells.push_back(static_cast<std::uint32_t>(static_cast<std::size_t>(y) * g.width + x));
          z.push_back(static_cast<float>(w0 * za + w1 * zb + w2 * zc));
        }
      }
    }
    if (!ticker.tick(t)) {
      return Error{ErrorCode::kCancelled, "rasterize: cancelled"};
    }
  }
  return bin_samples(
      g, cells, [&z](std::size_t i) { return z[i]; }, mesh.offset_m.z(), params);
}

LayeredGrid grid_from_raster(const Raster& raster) {
  LayeredGrid grid(raster.geometry);
  grid.add(layers::kElevation, NAN) = raster.values;
  grid.add(layers::kMin, NAN) = raster.values;
  grid.add(layers::kMax, NAN) = raster.values;
  auto& count = grid.add(layers::kCount, 0.0F);
  auto& clutter = grid.add(layers::kClutter, NAN);
  for (std::size_t i = 0; i < raster.values.size(); ++i) {
    if (!std::isnan(raster.values[i])) {
      count[i] = 1.0F;
      clutter[i] = 0.0F;
    }
  }
  return grid;
}

std::size_t fill_holes(LayeredGrid& grid, double radius_m) {
  const GridGeometry& g = grid.geometry();
  auto& elevation = grid.layer(layers::kElevation);
  std::vector<std::uint8_t> known(elevation.size());
  for (std::size_t i = 0; i < elevation.size(); ++i) {
    known[i] = std::isnan(elevation[i]) ? 0 : 1;
  }
  if (!(radius_m > 0.0)) {
    return 0;
  }
  const std::vector<float> distance = distance_transform(g, known);
  // Clipped to the grid (equivalent: no cell lies farther away); 1e9 m once overflowed the int
  // and made the work grow with the radius squared.
  const int r = static_cast<int>(std::min(std::floor(radius_m / g.resolution_m), static_cast<double>(std::max(g.width, g.height))));
  const double r2 = (radius_m / g.resolution_m) * (radius_m / g.resolution_m) + 1e-9;
  std::vector<std::pair<std::size_t, float>> filled;
  for (std::size_t i = 0; i < elevation.size(); ++i) {
    if (known[i] != 0 || !(distance[i] <= radius_m * (1.0 + 1e-9))) {
      continue;
    }
    const Index c = g.cell_of_linear(i);
    double wsum = 0.0;
    double zsum = 0.0;
    for (int dy = std::max(-r, -c.y()); dy <= std::min(r, g.height - 1 - c.y()); ++dy) {
      for (int dx = std::max(-r, -c.x()); dx <= std::min(r, g.width - 1 - c.x()); ++dx) {
        const double d2 = static_cast<double>(dx) * dx + static_cast<double>(dy) * dy;
        const Index n(c.x() + dx, c.y() + dy);
        if (d2 > r2 || !g.contains(n)) {
          continue;
        }
        const std::size_t j = g.linear(n);
        if (known[j] != 0) {
          const double w = 1.0 / d2;
          wsum += w;
          zsum += w * elevation[j];
        }
      }
    }
    if (wsum > 0.0) {
      filled.emplace_back(i, static_cast<float>(zsum / wsum));
    }
  }
  const bool has_min = grid.has(layers::kMin);
  const bool has_max = grid.has(layers::kMax);
  const bool has_clutter = grid.has(layers::kClutter);
  for (const auto& [i, v] : filled) {
    elevation[i] = v;
    if (has_min) {
      grid.layer(layers::kMin)[i] = v;
    }
    if (has_max) {
      grid.layer(layers::kMax)[i] = v;
    }
    if (has_clutter) {
      grid.layer(layers::kClutter)[i] = 0.0F;
    }
  }
  return filled.size();
}

}  // namespace ridgeline::terrain
