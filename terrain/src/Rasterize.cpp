#include "ridgeline/terrain/Rasterize.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "IoUtil.hpp"
#include "LayerMemory.hpp"
#include "Parallel.hpp"
#include "ridgeline/terrain/DistanceTransform.hpp"
#include "ridgeline/terrain/Format.hpp"

namespace ridgeline::terrain {
namespace {

constexpr std::uint32_t kOutside = std::numeric_limits<std::uint32_t>::max();

// Least-squares sums of the samples of one cell, in coordinates relative to the cell's centre
// [m] (z relative to the binning's z offset).
struct PlaneSums {
  double n{0}, x{0}, y{0}, z{0}, xx{0}, xy{0}, yy{0}, xz{0}, yz{0}, zz{0};
  void add(double px, double py, double pz) {
    n += 1;
    x += px;
    y += py;
    z += pz;
    xx += px * px;
    xy += px * py;
    yy += py * py;
    xz += px * pz;
    yz += py * pz;
    zz += pz * pz;
  }
};

// z = a x + b y + c fitted to the sums; false (and a = b = 0, c = mean) when the samples do not
// span the cell in both directions (then a tilt would be invented). rms is the residual's RMS.
struct Plane {
  double a{0}, b{0}, c{0}, rms{0};
  bool tilted{false};
};
Plane fit_plane(const PlaneSums& s, double cell_m) {
  Plane p;
  if (s.n <= 0) {
    return p;
  }
  const double mx = s.x / s.n;
  const double my = s.y / s.n;
  const double mz = s.z / s.n;
  const double cxx = s.xx / s.n - mx * mx;
  const double cxy = s.xy / s.n - mx * my;
  const double cyy = s.yy / s.n - my * my;
  const double cxz = s.xz / s.n - mx * mz;
  const double cyz = s.yz / s.n - my * mz;
  const double czz = s.zz / s.n - mz * mz;
  const double det = cxx * cyy - cxy * cxy;
  // Samples spread over at least about a tenth of the cell both ways (uniform: cell^2 / 12 each).
  const double min_var = cell_m * cell_m / 1200.0;
  if (cxx > min_var && cyy > min_var && det > min_var * min_var) {
    p.a = (cyy * cxz - cxy * cyz) / det;
    p.b = (cxx * cyz - cxy * cxz) / det;
    p.tilted = true;
  }
  p.c = mz - p.a * mx - p.b * my;
  const double residual = czz - p.a * cxz - p.b * cyz;
  p.rms = std::sqrt(std::max(0.0, residual));
  return p;
}

// The mean of a sparse cell's ground samples is the ground's height where they lie, not at the
// centre: shifted there along the local gradient, so that a slope of sparse points reads as the
// same slope on the grid.
void move_to_cell_centres(const GridGeometry& g, const std::vector<std::uint32_t>& slot,
                          const std::vector<float>& dx, const std::vector<float>& dy, std::vector<float>& elevation) {
  const std::vector<float> z = elevation;
  const double c = g.resolution_m;
  // d z / d(axis) at a cell: the minmod of the one-sided slopes to its two neighbours (measured
  // between where their samples lie): the gentler when both agree in sign, else 0, and 0 at an
  // edge. So a steady slope moves the cell's height to its centre, while a ledge or a rock, where
  // the two sides disagree, keeps its full height.
  auto known = [&](long k, long n, std::size_t at) { return k >= 0 && k < n && !std::isnan(z[at]); };
  // The one-sided slope from cell a to cell b one step further along the axis.
  auto one_sided = [&](std::size_t a, std::size_t b, const std::vector<float>& d) {
    return (z[b] - z[a]) / (c + d[b] - d[a]);
  };
  // At an edge the two one-sided slopes come from the two cells on the inner side.
  auto slope_along = [&](long k, long n, std::size_t i, long stride, const std::vector<float>& d) -> double {
    const auto at = [&](long off) { return static_cast<std::size_t>(static_cast<long>(i) + off * stride); };
    double s1 = NAN;
    double s2 = NAN;
    if (known(k - 1, n, at(-1)) && known(k + 1, n, at(1))) {
      s1 = one_sided(at(-1), i, d);
      s2 = one_sided(i, at(1), d);
    } else if (known(k + 1, n, at(1)) && known(k + 2, n, at(2))) {
      s1 = one_sided(i, at(1), d);
      s2 = one_sided(at(1), at(2), d);
    } else if (known(k - 1, n, at(-1)) && known(k - 2, n, at(-2))) {
      s1 = one_sided(at(-1), i, d);
      s2 = one_sided(at(-2), at(-1), d);
    }
    if (!(s1 * s2 > 0.0)) {
      return 0.0;
    }
    return std::abs(s1) < std::abs(s2) ? s1 : s2;
  };
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * g.width + x;
      if (std::isnan(z[i]) || slot[i] != kOutside || (dx[i] == 0.0F && dy[i] == 0.0F)) {
        continue;
      }
      const double gx = slope_along(x, g.width, i, 1, dx);
      const double gy = slope_along(y, g.height, i, g.width, dy);
      if (std::isfinite(gx) && std::isfinite(gy)) {
        elevation[i] = static_cast<float>(z[i] - gx * dx[i] - gy * dy[i]);
      }
    }
  }
}

// The binning shared by clouds and meshes: `cells[i]` is the cell of sample i (kOutside for none),
// z_of(i) its height relative to z_offset and xy_of(i) its position relative to the cell's centre.
// Cells with at least kMinPlaneSamples samples are judged about the plane through them (so a
// sloping cell's high side is not taken for clutter); the others about the horizontal, as cells
// of a few samples cannot show a tilt.
template <class ZOf, class XyOf>
Expected<LayeredGrid> bin_samples(const GridGeometry& g, const std::vector<std::uint32_t>& cells, const ZOf& z_of,
                                  const XyOf& xy_of, double z_offset, const RasterizeParams& params) {
  const std::size_t n_cells = g.cell_count();
  std::vector<float> lo(n_cells, INFINITY);
  std::vector<float> lo2(n_cells, INFINITY);  // the second-lowest sample
  std::vector<float> hi(n_cells, -INFINITY);
  std::vector<std::uint32_t> all_n(n_cells, 0);
  const std::size_t n = cells.size();
  detail::ProgressTicker ticker(params.progress, "rasterize", 3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cells[i];
    if (c != kOutside) {
      const float z = z_of(i);
      lo2[c] = std::min(lo2[c], std::max(lo[c], z));
      lo[c] = std::min(lo[c], z);
      hi[c] = std::max(hi[c], z);
      ++all_n[c];
    }
    if ((i & 0xFFFFF) == 0 && !ticker.tick(i)) {
      return Error{ErrorCode::kCancelled, "rasterize: cancelled"};
    }
  }
  // Dense cells get a slot for their plane sums: memory grows with the dense cells only.
  std::vector<std::uint32_t> slot(n_cells, kOutside);
  std::uint32_t n_slots = 0;
  if (params.fit_cell_planes) {
    for (std::size_t c = 0; c < n_cells; ++c) {
      if (all_n[c] >= RasterizeParams::kMinPlaneSamples) {
        slot[c] = n_slots++;
      }
    }
  }
  std::vector<Plane> tilt(n_slots);
  const std::vector<float> raw_lo = n_slots > 0 ? lo : std::vector<float>();
  if (n_slots > 0) {
    std::vector<PlaneSums> sums(n_slots);
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t c = cells[i];
      if (c != kOutside && slot[c] != kOutside) {
        const Eigen::Vector2f xy = xy_of(i);
        sums[slot[c]].add(xy.x(), xy.y(), z_of(i));
      }
    }
    for (std::uint32_t k = 0; k < n_slots; ++k) {
      tilt[k] = fit_plane(sums[k], g.resolution_m);
    }
    // The lowest samples again, about the cell's plane.
    for (std::size_t c = 0; c < n_cells; ++c) {
      if (slot[c] != kOutside && tilt[slot[c]].tilted) {
        lo[c] = lo2[c] = INFINITY;
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t c = cells[i];
      if (c != kOutside && slot[c] != kOutside && tilt[slot[c]].tilted) {
        const Eigen::Vector2f xy = xy_of(i);
        const Plane& p = tilt[slot[c]];
        const auto z = static_cast<float>(z_of(i) - p.a * xy.x() - p.b * xy.y());
        lo2[c] = std::min(lo2[c], std::max(lo[c], z));
        lo[c] = std::min(lo[c], z);
      }
    }
  }
  auto detrended = [&](std::size_t i, std::uint32_t c) -> float {
    if (slot[c] == kOutside || !tilt[slot[c]].tilted) {
      return z_of(i);
    }
    const Eigen::Vector2f xy = xy_of(i);
    const Plane& p = tilt[slot[c]];
    return static_cast<float>(z_of(i) - p.a * xy.x() - p.b * xy.y());
  };
  // In a cell of 4 or more samples, a lone sample more than the ground band below all others (a
  // multipath return) is not the ground: the reference becomes the second-lowest sample.
  std::vector<float>& ref = lo2;
  for (std::size_t c = 0; c < n_cells; ++c) {
    ref[c] = (all_n[c] >= 4 && lo2[c] - lo[c] > params.ground_band_m) ? lo2[c] : lo[c];
  }
  std::vector<double> sum(n_cells, 0.0);
  std::vector<std::uint32_t> ground_n(n_cells, 0);
  std::vector<float> clutter_top(n_cells, -INFINITY);
  std::vector<PlaneSums> ground_sums(n_slots);
  // Where the ground samples of the other cells lie relative to their centre [m].
  std::vector<float> ground_dx(params.fit_cell_planes ? n_cells : 0, 0.0F);
  std::vector<float> ground_dy(params.fit_cell_planes ? n_cells : 0, 0.0F);
  const auto band = static_cast<float>(params.ground_band_m);
  const auto clearance = static_cast<float>(params.clearance_height_m);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cells[i];
    if (c == kOutside) {
      continue;
    }
    const float z = detrended(i, c);
    const float above = z - ref[c];
    if (above < 0.0F) {
      continue;  // the outlier below the ground
    }
    if (above <= band) {
      sum[c] += z;
      ++ground_n[c];
      if (slot[c] != kOutside) {
        const Eigen::Vector2f xy = xy_of(i);
        ground_sums[slot[c]].add(xy.x(), xy.y(), z_of(i));
      } else if (params.fit_cell_planes) {
        const Eigen::Vector2f xy = xy_of(i);
        ground_dx[c] += xy.x();
        ground_dy[c] += xy.y();
      }
    } else if (above <= clearance) {
      clutter_top[c] = std::max(clutter_top[c], z);
    }
    if ((i & 0xFFFFF) == 0 && !ticker.tick(2 * n + i)) {
      return Error{ErrorCode::kCancelled, "rasterize: cancelled"};
    }
  }
  LayeredGrid grid(g);
  auto& elevation = grid.add(layers::kElevation, NAN);
  auto& zmin = grid.add(layers::kMin, NAN);
  auto& zmax = grid.add(layers::kMax, NAN);
  auto& count = grid.add(layers::kCount, 0.0F);
  auto& clutter = grid.add(layers::kClutter, NAN);
  std::vector<float>* point_roughness = n_slots > 0 ? &grid.add(layers::kPointRoughness, NAN) : nullptr;
  for (std::size_t c = 0; c < n_cells; ++c) {
    if (all_n[c] == 0) {
      continue;
    }
    // The ground's height at the cell's centre: its plane there when the ground samples show one,
    // else their mean.
    double ground = sum[c] / ground_n[c];
    if (slot[c] != kOutside && ground_sums[slot[c]].n >= RasterizeParams::kMinPlaneSamples) {
      const Plane p = fit_plane(ground_sums[slot[c]], g.resolution_m);
      if (tilt[slot[c]].tilted) {
        ground = p.c;
      }
      (*point_roughness)[c] = static_cast<float>(p.rms);
    }
    elevation[c] = static_cast<float>(z_offset + ground);
    zmin[c] = static_cast<float>(z_offset + (n_slots > 0 ? raw_lo[c] : lo[c]));
    zmax[c] = static_cast<float>(z_offset + hi[c]);
    count[c] = static_cast<float>(all_n[c]);
    clutter[c] = std::isfinite(clutter_top[c]) ? static_cast<float>(clutter_top[c] - sum[c] / ground_n[c]) : 0.0F;
    if (!ground_dx.empty()) {
      ground_dx[c] /= static_cast<float>(ground_n[c]);
      ground_dy[c] /= static_cast<float>(ground_n[c]);
    }
  }
  if (!ground_dx.empty()) {
    move_to_cell_centres(g, slot, ground_dx, ground_dy, elevation);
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
  // Positions relative to each sample's cell centre [m], for the in-cell plane.
  const Eigen::Vector2d half(0.5 * g.resolution_m, 0.5 * g.resolution_m);
  auto xy_of = [&](std::size_t i) -> Eigen::Vector2f {
    const Eigen::Vector3f& p = cloud.points[i];
    const Eigen::Vector2d q(shift.x() + p.x(), shift.y() + p.y());
    const Index c = g.cell_of_linear(cells[i]);
    return (q - g.resolution_m * Eigen::Vector2d(c.x(), c.y()) - half).cast<float>();
  };
  return bin_samples(
      g, cells, [&cloud](std::size_t i) { return cloud.points[i].z(); }, xy_of, cloud.offset_m.z(), params);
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
  // A mesh's samples are exact surface heights: no in-cell plane (its triangles give the cells).
  RasterizeParams mesh_params = params;
  mesh_params.fit_cell_planes = false;
  return bin_samples(
      g, cells, [&z](std::size_t i) { return z[i]; }, [](std::size_t) { return Eigen::Vector2f(0.0F, 0.0F); },
      mesh.offset_m.z(), mesh_params);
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

Expected<std::size_t> fill_holes(LayeredGrid& grid, double radius_m, const ProgressCallback& progress) {
  const GridGeometry& g = grid.geometry();
  auto& elevation = grid.layer(layers::kElevation);
  if (!(radius_m > 0.0)) {
    return std::size_t{0};
  }
  // Clipped to the grid (equivalent: no cell lies farther away); 1e9 m once overflowed the int
  // and made the work grow with the radius squared.
  const int r = static_cast<int>(std::min(std::floor(radius_m / g.resolution_m), static_cast<double>(std::max(g.width, g.height))));
  if (r < 1) {
    return std::size_t{0};  // a radius below one cell reaches no other cell's centre: nothing to fill
  }
  const double r2 = (radius_m / g.resolution_m) * (radius_m / g.resolution_m) + 1e-9;
  const int w = g.width;
  const int h = g.height;
  // next_known[i]: the first column at or right of cell i's whose cell in the row is known (w if
  // none), so that a row of the window without a known cell costs one look-up.
  std::vector<int> next_known = detail::layer_of(elevation.size(), 0);
  detail::parallel_rows(h, [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * w;
      int next = w;
      for (int x = w - 1; x >= 0; --x) {
        next = std::isnan(elevation[row + x]) ? next : x;
        next_known[row + x] = next;
      }
    }
  });
  // Each row is computed from the known cells alone, so rows are independent. A cell is filled
  // when its nearest known cell lies within the radius: the nearest is in the window whenever any
  // known cell within the radius is, and its distance is taken as the float that the exact
  // distance transform gives (sqrt of the integer squared distance in cells, times the cell size).
  std::vector<std::vector<std::pair<int, float>>> filled_rows(static_cast<std::size_t>(h));
  const bool finished = detail::parallel_rows(h, progress, "fill", [&](int y_begin, int y_end) {
    for (int y = y_begin; y < y_end; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * w;
      for (int x = 0; x < w; ++x) {
        if (!std::isnan(elevation[row + x])) {
          continue;
        }
        const int x0 = std::max(-r, -x);
        const int x1 = std::min(r, w - 1 - x);
        double wsum = 0.0;
        double zsum = 0.0;
        double nearest = INFINITY;
        for (int dy = std::max(-r, -y); dy <= std::min(r, h - 1 - y); ++dy) {
          const std::size_t other = static_cast<std::size_t>(y + dy) * w;
          for (int dx = next_known[other + x + x0] - x; dx <= x1; ++dx) {
            const std::size_t j = other + x + dx;
            if (std::isnan(elevation[j])) {
              continue;
            }
            const double d2 = static_cast<double>(dx) * dx + static_cast<double>(dy) * dy;
            if (d2 > r2) {
              continue;
            }
            const double wt = 1.0 / d2;
            wsum += wt;
            zsum += wt * elevation[j];
            nearest = std::min(nearest, d2);
          }
        }
        if (wsum > 0.0 && static_cast<float>(std::sqrt(nearest) * g.resolution_m) <= radius_m * (1.0 + 1e-9)) {
          filled_rows[static_cast<std::size_t>(y)].emplace_back(x, static_cast<float>(zsum / wsum));
        }
      }
    }
  });
  if (!finished) {
    return Error{ErrorCode::kCancelled, "fill: cancelled"};
  }
  std::vector<float>* zmin = grid.has(layers::kMin) ? &grid.layer(layers::kMin) : nullptr;
  std::vector<float>* zmax = grid.has(layers::kMax) ? &grid.layer(layers::kMax) : nullptr;
  std::vector<float>* clutter = grid.has(layers::kClutter) ? &grid.layer(layers::kClutter) : nullptr;
  std::size_t filled = 0;
  for (int y = 0; y < h; ++y) {
    for (const auto& [x, v] : filled_rows[static_cast<std::size_t>(y)]) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      ++filled;
      elevation[i] = v;
      if (zmin != nullptr) {
        (*zmin)[i] = v;
      }
      if (zmax != nullptr) {
        (*zmax)[i] = v;
      }
      if (clutter != nullptr) {
        (*clutter)[i] = 0.0F;
      }
    }
  }
  return filled;
}

}  // namespace ridgeline::terrain
