#include "TerrainSurface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include "ridgeline/grid/Slope.hpp"
#include "ridgeline/grid/Units.hpp"

namespace ridgeline::render::detail {
namespace {

constexpr Rgb kLethalColor{38, 36, 40};
constexpr Rgb kUnknownColor{150, 146, 140};
constexpr Rgb kTraversableColor{204, 222, 190};

std::vector<int> vertex_positions(int cells, int stride) {
  std::vector<int> v;
  for (int i = 0; i < cells - 1; i += stride) {
    v.push_back(i);
  }
  v.push_back(std::max(cells - 1, 0));
  if (v.size() == 1) {
    v.push_back(v.front());  // a one-cell-wide grid still gets a (degenerate) quad
  }
  return v;
}

// Position of `p` among the sorted cell centres `v` (cell units): index of the interval and the
// fraction within it.
void locate(const std::vector<int>& v, double cell, std::size_t& i, double& f) {
  const double c = std::clamp(cell, static_cast<double>(v.front()), static_cast<double>(v.back()));
  const auto it = std::upper_bound(v.begin(), v.end(), static_cast<int>(std::floor(c)));
  i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - v.begin() - 1, 0));
  if (i + 1 >= v.size()) {
    i = v.size() - 2;
  }
  const double span = v[i + 1] - v[i];
  f = span > 0.0 ? std::clamp((c - v[i]) / span, 0.0, 1.0) : 0.0;
}

}  // namespace

int choose_lod_stride(int width, int height, double max_triangles) {
  const double full = 2.0 * std::max(width - 1, 1) * std::max(height - 1, 1);
  if (max_triangles <= 0.0 || full <= max_triangles) {
    return 1;
  }
  return static_cast<int>(std::ceil(std::sqrt(full / max_triangles)));
}

TerrainSurface::TerrainSurface(const run::RunRecord& run, double z_scale, int stride)
    : geometry_(run.cost.geometry), stride_(std::max(stride, 1)) {
  const std::size_t n = geometry_.cell_count();
  z_.assign(n, 0.0F);
  if (!run.elevation.values.empty()) {
    double sum = 0.0;
    std::size_t count = 0;
    for (float v : run.elevation.values) {
      if (std::isfinite(v)) {
        sum += v;
        ++count;
      }
    }
    const float fill = count > 0 ? static_cast<float>(sum / count) : 0.0F;
    for (std::size_t i = 0; i < n; ++i) {
      const float v = run.elevation.values[i];
      z_[i] = static_cast<float>((std::isfinite(v) ? v : fill) * z_scale);
    }
  }
  const auto [lo, hi] = std::minmax_element(z_.begin(), z_.end());
  z_min_ = n > 0 ? *lo : 0.0;
  z_max_ = n > 0 ? *hi : 0.0;
  vx_ = vertex_positions(geometry_.width, stride_);
  vy_ = vertex_positions(geometry_.height, stride_);
  nx_ = static_cast<int>(vx_.size());
  ny_ = static_cast<int>(vy_.size());
  lod_z_.resize(static_cast<std::size_t>(nx_) * ny_);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      lod_z_[static_cast<std::size_t>(j) * nx_ + i] = cell_z(vx_[i], vy_[j]);
    }
  }
}

double TerrainSurface::ground_z(double x_m, double y_m) const {
  const double cx = (x_m - geometry_.origin_m.x()) / geometry_.resolution_m - 0.5;
  const double cy = (y_m - geometry_.origin_m.y()) / geometry_.resolution_m - 0.5;
  std::size_t i = 0;
  std::size_t j = 0;
  double u = 0.0;
  double v = 0.0;
  locate(vx_, cx, i, u);
  locate(vy_, cy, j, v);
  const auto z = [&](std::size_t a, std::size_t b) { return static_cast<double>(lod_z_[b * nx_ + a]); };
  const double z00 = z(i, j);
  const double z10 = z(i + 1, j);
  const double z01 = z(i, j + 1);
  const double z11 = z(i + 1, j + 1);
  // The quad's triangles are (00, 10, 11) and (00, 11, 01), as in indices().
  if (u >= v) {
    return z00 + u * (z10 - z00) + v * (z11 - z10);
  }
  return z00 + v * (z01 - z00) + u * (z11 - z01);
}

std::vector<float> TerrainSurface::vertices(const Eigen::Vector2d& offset) const {
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(nx_) * ny_ * 3);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      const grid::Position p = geometry_.center(grid::Index(vx_[i], vy_[j]));
      out.push_back(static_cast<float>(p.x() - offset.x()));
      out.push_back(static_cast<float>(p.y() - offset.y()));
      out.push_back(lod_z_[static_cast<std::size_t>(j) * nx_ + i]);
    }
  }
  return out;
}

std::vector<std::uint32_t> TerrainSurface::indices() const {
  std::vector<std::uint32_t> out;
  out.reserve(triangle_count() * 3);
  for (int cj = 0; cj + 1 < ny_; cj += kChunkQuads) {
    for (int ci = 0; ci + 1 < nx_; ci += kChunkQuads) {
      for (int j = cj; j + 1 < std::min(ny_, cj + kChunkQuads + 1); ++j) {
        for (int i = ci; i + 1 < std::min(nx_, ci + kChunkQuads + 1); ++i) {
          const auto a = static_cast<std::uint32_t>(j * nx_ + i);
          const std::uint32_t b = a + 1;
          const auto c = static_cast<std::uint32_t>(a + nx_ + 1);
          const auto d = static_cast<std::uint32_t>(a + nx_);
          out.insert(out.end(), {a, b, c, a, c, d});
        }
      }
    }
  }
  return out;
}

std::vector<TerrainSurface::Chunk> TerrainSurface::chunks(const Eigen::Vector2d& offset) const {
  std::vector<Chunk> out;
  std::uint32_t first = 0;
  for (int cj = 0; cj + 1 < ny_; cj += kChunkQuads) {
    for (int ci = 0; ci + 1 < nx_; ci += kChunkQuads) {
      const int i1 = std::min(nx_ - 1, ci + kChunkQuads);
      const int j1 = std::min(ny_ - 1, cj + kChunkQuads);
      Chunk c;
      c.first_index = first;
      c.index_count = static_cast<std::uint32_t>(6 * (i1 - ci) * (j1 - cj));
      first += c.index_count;
      const grid::Position p0 = geometry_.center(grid::Index(vx_[ci], vy_[cj]));
      const grid::Position p1 = geometry_.center(grid::Index(vx_[i1], vy_[j1]));
      float z_lo = std::numeric_limits<float>::max();
      float z_hi = std::numeric_limits<float>::lowest();
      for (int j = cj; j <= j1; ++j) {
        for (int i = ci; i <= i1; ++i) {
          z_lo = std::min(z_lo, lod_z_[static_cast<std::size_t>(j) * nx_ + i]);
          z_hi = std::max(z_hi, lod_z_[static_cast<std::size_t>(j) * nx_ + i]);
        }
      }
      c.lo = Eigen::Vector3f(static_cast<float>(std::min(p0.x(), p1.x()) - offset.x()),
                             static_cast<float>(std::min(p0.y(), p1.y()) - offset.y()), z_lo);
      c.hi = Eigen::Vector3f(static_cast<float>(std::max(p0.x(), p1.x()) - offset.x()),
                             static_cast<float>(std::max(p0.y(), p1.y()) - offset.y()), z_hi);
      out.push_back(c);
    }
  }
  return out;
}

std::vector<float> TerrainSurface::skirt(const Eigen::Vector2d& offset, double base_z) const {
  std::vector<float> out;
  const auto vertex = [&](int i, int j) {
    const grid::Position p = geometry_.center(grid::Index(vx_[i], vy_[j]));
    return Eigen::Vector3f(static_cast<float>(p.x() - offset.x()), static_cast<float>(p.y() - offset.y()),
                           lod_z_[static_cast<std::size_t>(j) * nx_ + i]);
  };
  const auto wall = [&](const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& n) {
    const Eigen::Vector3f a0(a.x(), a.y(), static_cast<float>(base_z));
    const Eigen::Vector3f b0(b.x(), b.y(), static_cast<float>(base_z));
    for (const Eigen::Vector3f* v : {&a, &b, &b0, &a, &b0, &a0}) {
      out.insert(out.end(), {v->x(), v->y(), v->z(), n.x(), n.y(), n.z()});
    }
  };
  for (int i = 0; i + 1 < nx_; ++i) {
    wall(vertex(i, 0), vertex(i + 1, 0), {0.0F, -1.0F, 0.0F});
    wall(vertex(i, ny_ - 1), vertex(i + 1, ny_ - 1), {0.0F, 1.0F, 0.0F});
  }
  for (int j = 0; j + 1 < ny_; ++j) {
    wall(vertex(0, j), vertex(0, j + 1), {-1.0F, 0.0F, 0.0F});
    wall(vertex(nx_ - 1, j), vertex(nx_ - 1, j + 1), {1.0F, 0.0F, 0.0F});
  }
  return out;
}

std::vector<std::uint8_t> build_terrain_texture(const run::RunRecord& run, const TerrainSurface& surface,
                                                ColorLayer layer, ColorMap map, LayerLegend& legend) {
  const grid::GridGeometry& g = surface.geometry();
  const int w = g.width;
  const int h = g.height;
  const double res = g.resolution_m;
  const bool has_elevation = !run.elevation.values.empty();
  std::vector<std::uint8_t> rgba(static_cast<std::size_t>(w) * h * 4, 255);

  // Slope from the true (unscaled) elevation, as the terrain pipeline's slope layer (Horn's
  // method); 0 where the elevation is unknown [deg].
  std::vector<float> slope;
  if (layer == ColorLayer::kSlope && has_elevation) {
    slope = grid::compute_slope_deg(g, run.elevation.values);
    for (float& v : slope) {
      v = std::isnan(v) ? 0.0F : v;
    }
  }

  // The value range of the layer.
  double lo = 0.0;
  double hi = 1.0;
  bool any_lethal = false;
  bool any_unknown = false;
  for (float c : run.cost.cost) {
    any_lethal = any_lethal || grid::CostGrid::is_lethal(c);
    any_unknown = any_unknown || grid::CostGrid::is_unknown(c);
  }
  legend = LayerLegend{};
  switch (layer) {
    case ColorLayer::kElevation:
      legend.title = "elevation [m]";
      lo = surface.z_min();
      hi = surface.z_max();
      if (hi - lo < 1e-6) {
        hi = lo + 1.0;
      }
      break;
    case ColorLayer::kSlope: {
      legend.title = "slope [deg]";
      const double max_slope = slope.empty() ? 0.0 : *std::max_element(slope.begin(), slope.end());
      hi = std::max(5.0, std::ceil(max_slope / 5.0) * 5.0);
      break;
    }
    case ColorLayer::kCost: {
      legend.title = "cost";
      double max_cost = 1.0;
      for (float c : run.cost.cost) {
        if (std::isfinite(c)) {
          max_cost = std::max(max_cost, static_cast<double>(c));
        }
      }
      hi = max_cost;
      break;
    }
    case ColorLayer::kClass:
      legend.colorbar = false;
      legend.title = "ground";
      legend.entries.push_back({kTraversableColor, "traversable"});
      break;
  }
  legend.min_value = lo;
  legend.max_value = hi;
  if (any_lethal) {
    legend.entries.push_back({kLethalColor, "lethal"});
  }
  if (any_unknown) {
    legend.entries.push_back({kUnknownColor, "unknown"});
  }

  // Hillshade: light from the north-west, 45 degrees up; 1 on flat ground.
  const double alt = deg_to_rad(45.0);
  const Eigen::Vector3d light(-std::cos(alt) * M_SQRT1_2, std::cos(alt) * M_SQRT1_2, std::sin(alt));
  const auto z_at = [&](int x, int y) { return surface.cell_z(std::clamp(x, 0, w - 1), std::clamp(y, 0, h - 1)); };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const float cost = run.cost.cost[i];
      Rgb base{};
      if (grid::CostGrid::is_lethal(cost)) {
        base = kLethalColor;
      } else if (grid::CostGrid::is_unknown(cost)) {
        base = kUnknownColor;
      } else {
        double value = 0.0;
        switch (layer) {
          case ColorLayer::kElevation:
            value = surface.cell_z(x, y);
            break;
          case ColorLayer::kSlope:
            value = slope.empty() ? 0.0 : slope[i];
            break;
          case ColorLayer::kCost:
            value = cost;
            break;
          case ColorLayer::kClass:
            break;
        }
        base = layer == ColorLayer::kClass ? kTraversableColor : sample(map, (value - lo) / (hi - lo));
      }
      double shade = 1.0;
      if (has_elevation) {
        const double dzdx = (z_at(x + 1, y) - z_at(x - 1, y)) / (2.0 * res);
        const double dzdy = (z_at(x, y + 1) - z_at(x, y - 1)) / (2.0 * res);
        const Eigen::Vector3d n = Eigen::Vector3d(-dzdx, -dzdy, 1.0).normalized();
        shade = std::clamp(0.3 + 0.7 * n.dot(light) / std::sin(alt), 0.25, 1.25);
      }
      std::uint8_t* px = &rgba[i * 4];
      for (int c = 0; c < 3; ++c) {
        px[c] = static_cast<std::uint8_t>(std::clamp(std::lround(base[static_cast<std::size_t>(c)] * shade), 0L, 255L));
      }
      px[3] = 255;
    }
  }
  return rgba;
}

}  // namespace ridgeline::render::detail
