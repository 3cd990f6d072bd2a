#include "ridgeline/terrain/SyntheticTerrain.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "ridgeline/grid/Random.hpp"
#include "ridgeline/grid/Units.hpp"

namespace ridgeline::terrain {
namespace {

constexpr double kBucketM = 10.0;

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  Random r(a * 0x9E3779B97F4A7C15ULL ^ (b + 0x632BE59BD9B4E019ULL));
  return r.next();
}

double smooth(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }

// Buckets of kBucketM x kBucketM holding the indices of the items that reach into them.
class Buckets {
 public:
  void insert(int item, double x0, double y0, double x1, double y1) {
    for (long by = key(y0); by <= key(y1); ++by) {
      for (long bx = key(x0); bx <= key(x1); ++bx) {
        map_[bucket_id(bx, by)].push_back(item);
      }
    }
  }
  const std::vector<int>* at(double x, double y) const {
    const auto it = map_.find(bucket_id(key(x), key(y)));
    return it == map_.end() ? nullptr : &it->second;
  }

 private:
  static long key(double v) { return static_cast<long>(std::floor(v / kBucketM)); }
  // Both keys in one: shifting the (negative) key itself is undefined behaviour (UBSan found it),
  // so the bits are shifted as unsigned.
  static long bucket_id(long bx, long by) {
    return static_cast<long>((static_cast<std::uint64_t>(bx) << 32) ^ (static_cast<std::uint64_t>(by) & 0xFFFFFFFFULL));
  }
  std::unordered_map<long, std::vector<int>> map_;
};

double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

}  // namespace

// The lookup structures live beside the class to keep the header light.
struct SyntheticIndex {
  Buckets segments;  // item = gully * 1024 + segment
  Buckets rocks;
  Buckets gaps;
  std::vector<Eigen::Vector3d> gap_circles;  // x, y, radius
};

SyntheticTerrain::SyntheticTerrain(const SyntheticTerrainParams& params) : params_(params) {
  Random rng(params.seed);
  const double size = params.size_m;
  for (int g = 0; g < params.gullies; ++g) {
    Gully gully;
    // Drawn y first, then x: the order gcc evaluated these as constructor arguments, made explicit so
    // that every compiler gives the same terrain for a seed.
    const double py = rng.uniform(0.1, 0.9) * size;
    const double px = rng.uniform(0.1, 0.9) * size;
    Eigen::Vector2d p(px, py);
    double heading = rng.uniform(0.0, 2.0 * kPi);
    const int segments = std::min(1000, std::max(8, static_cast<int>(size / 8.0)));
    gully.polyline.push_back(p);
    for (int s = 0; s < segments; ++s) {
      heading += rng.normal(0.0, 0.35);
      p += 4.0 * Eigen::Vector2d(std::cos(heading), std::sin(heading));
      gully.polyline.push_back(p);
    }
    gullies_.push_back(std::move(gully));
  }
  const double ha = size * size / 1e4;
  const int rocks = static_cast<int>(std::round(params.rocks_per_ha * ha));
  for (int i = 0; i < rocks; ++i) {
    rocks_.push_back({{rng.uniform(0.0, size), rng.uniform(0.0, size)}, rng.uniform(0.3, 1.2), rng.uniform(0.3, 1.0)});
  }
  const int trees = static_cast<int>(std::round(params.trees_per_ha * ha));
  for (int i = 0; i < trees; ++i) {
    trees_.push_back({{rng.uniform(0.0, size), rng.uniform(0.0, size)}, rng.uniform(1.5, 3.0), rng.uniform(6.0, 12.0)});
  }
  auto built = std::make_shared<SyntheticIndex>();
  SyntheticIndex& index = *built;
  const double reach = params.gully_width_m;
  for (std::size_t g = 0; g < gullies_.size(); ++g) {
    const auto& line = gullies_[g].polyline;
    for (std::size_t s = 0; s + 1 < line.size(); ++s) {
      const Eigen::Vector2d lo = line[s].cwiseMin(line[s + 1]);
      const Eigen::Vector2d hi = line[s].cwiseMax(line[s + 1]);
      index.segments.insert(static_cast<int>(g * 1024 + s), lo.x() - reach, lo.y() - reach, hi.x() + reach,
                            hi.y() + reach);
    }
  }
  for (std::size_t r = 0; r < rocks_.size(); ++r) {
    const Blob& b = rocks_[r];
    index.rocks.insert(static_cast<int>(r), b.center.x() - b.radius_m, b.center.y() - b.radius_m,
                       b.center.x() + b.radius_m, b.center.y() + b.radius_m);
  }
  const int gaps = static_cast<int>(std::round(params.gaps_per_ha * ha));
  for (int i = 0; i < gaps; ++i) {
    const double cz = rng.uniform(1.0, 3.0);  // z, y, x: see the gully start above
    const double cy = rng.uniform(0.0, size);
    const double cx = rng.uniform(0.0, size);
    const Eigen::Vector3d c(cx, cy, cz);
    index.gaps.insert(i, c.x() - c.z(), c.y() - c.z(), c.x() + c.z(), c.y() + c.z());
    index.gap_circles.push_back(c);
  }
  index_ = std::move(built);
}

double SyntheticTerrain::value_noise(double x, double y, int octave) const {
  const double fx = std::floor(x);
  const double fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx);
  const auto iy = static_cast<std::int64_t>(fy);
  auto lattice = [&](std::int64_t a, std::int64_t b) {
    const std::uint64_t h = mix(mix(params_.seed, static_cast<std::uint64_t>(octave)),
                                (static_cast<std::uint64_t>(a) << 32) ^ static_cast<std::uint64_t>(b & 0xFFFFFFFF));
    return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;  // [-1, 1)
  };
  const double tx = smooth(x - fx);
  const double ty = smooth(y - fy);
  const double v00 = lattice(ix, iy);
  const double v10 = lattice(ix + 1, iy);
  const double v01 = lattice(ix, iy + 1);
  const double v11 = lattice(ix + 1, iy + 1);
  return (v00 * (1 - tx) + v10 * tx) * (1 - ty) + (v01 * (1 - tx) + v11 * tx) * ty;
}

double SyntheticTerrain::relief(double x, double y) const {
  // Ridged multifractal: sharp crests where the noise crosses zero, smoother valleys.
  double sum = 0.0;
  double amp = 1.0;
  double norm = 0.0;
  double freq = 1.0 / params_.feature_wavelength_m;
  for (int o = 0; o < 6; ++o) {
    // Each octave turned by a different angle so that the lattice of the value noise does not
    // line up into visible terraces.
    const double a = 0.6 + 1.1 * o;
    const double u = std::cos(a) * x - std::sin(a) * y;
    const double v = std::sin(a) * x + std::cos(a) * y;
    const double n = 1.0 - std::abs(value_noise(u * freq, v * freq, o));
    sum += amp * n * n;
    norm += amp;
    amp *= 0.45;
    freq *= 2.0;
  }
  const double base =
      0.5 * (value_noise(x * 0.5 / params_.feature_wavelength_m, y * 0.5 / params_.feature_wavelength_m, 99) + 1.0);
  return params_.relief_m * (0.7 * sum / norm + 0.3 * base);
}

double SyntheticTerrain::height(double x, double y) const {
  double h = relief(x, y);
  const SyntheticIndex& index = *index_;
  const Eigen::Vector2d p(x, y);
  if (const auto* segs = index.segments.at(x, y)) {
    double d = INFINITY;
    for (int item : *segs) {
      const auto& line = gullies_[static_cast<std::size_t>(item / 1024)].polyline;
      const auto s = static_cast<std::size_t>(item % 1024);
      d = std::min(d, segment_distance(p, line[s], line[s + 1]));
    }
    // Steep walls (a negative obstacle): full depth inside half the width, a 0.2 m lip outside it.
    const double half = 0.5 * params_.gully_width_m;
    if (d < half) {
      h -= params_.gully_depth_m;
    } else if (d < half + 0.2) {
      h -= params_.gully_depth_m * (1.0 - (d - half) / 0.2);
    }
  }
  if (const auto* rocks = index.rocks.at(x, y)) {
    double top = 0.0;
    for (int r : *rocks) {
      const Blob& b = rocks_[static_cast<std::size_t>(r)];
      const double q = (p - b.center).squaredNorm() / (b.radius_m * b.radius_m);
      if (q < 1.0) {
        top = std::max(top, b.height_m * std::sqrt(1.0 - q));
      }
    }
    h += top;
  }
  return h;
}

PointCloud SyntheticTerrain::point_cloud() const {
  const SyntheticIndex& index = *index_;
  Random rng(mix(params_.seed, 0xC10D));
  PointCloud cloud;
  const double spacing = 1.0 / std::sqrt(std::max(params_.points_per_m2, 1e-6));
  const auto n = static_cast<long>(std::ceil(params_.size_m / spacing));
  cloud.points.reserve(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (long j = 0; j < n; ++j) {
    for (long i = 0; i < n; ++i) {
      const double x = (static_cast<double>(i) + rng.uniform()) * spacing;
      const double y = (static_cast<double>(j) + rng.uniform()) * spacing;
      if (x >= params_.size_m || y >= params_.size_m) {
        continue;
      }
      bool in_gap = false;
      if (const auto* gaps = index.gaps.at(x, y)) {
        for (int g : *gaps) {
          const Eigen::Vector3d& c = index.gap_circles[static_cast<std::size_t>(g)];
          in_gap = in_gap || (Eigen::Vector2d(x, y) - c.head<2>()).squaredNorm() < c.z() * c.z();
        }
      }
      if (in_gap) {
        continue;
      }
      const double z = height(x, y) + rng.normal(0.0, params_.noise_sigma_m);
      cloud.points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
    }
  }
  for (const Blob& t : trees_) {
    const double ground = height(t.center.x(), t.center.y());
    const double top = t.height_m;
    const double crown_base = 0.45 * top;
    const int trunk_points = static_cast<int>(top * 10.0 * std::sqrt(params_.points_per_m2));
    for (int k = 0; k < trunk_points; ++k) {
      const double a = rng.uniform(0.0, 2.0 * kPi);
      const double z = rng.uniform(0.0, crown_base);
      cloud.points.emplace_back(static_cast<float>(t.center.x() + 0.15 * std::cos(a)),
                                static_cast<float>(t.center.y() + 0.15 * std::sin(a)), static_cast<float>(ground + z));
    }
    const int crown_points = static_cast<int>(params_.points_per_m2 * kPi * t.radius_m * t.radius_m);
    for (int k = 0; k < crown_points; ++k) {
      const double a = rng.uniform(0.0, 2.0 * kPi);
      const double r = t.radius_m * std::sqrt(rng.uniform());
      const double z = crown_base + (top - crown_base) * rng.uniform();
      cloud.points.emplace_back(static_cast<float>(t.center.x() + r * std::cos(a)),
                                static_cast<float>(t.center.y() + r * std::sin(a)), static_cast<float>(ground + z));
    }
  }
  return cloud;
}

TriangleMesh SyntheticTerrain::mesh(double spacing_m) const {
  TriangleMesh mesh;
  const int n = std::max(1, static_cast<int>(std::round(params_.size_m / spacing_m)));
  const double s = params_.size_m / n;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const double x = i * s;
      const double y = j * s;
      mesh.vertices.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(height(x, y)));
    }
  }
  const auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      mesh.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      mesh.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return mesh;
}

grid::Raster SyntheticTerrain::raster(double cell_size_m) const {
  grid::Raster r;
  r.geometry.resolution_m = cell_size_m;
  r.geometry.width = std::max(1, static_cast<int>(std::round(params_.size_m / cell_size_m)));
  r.geometry.height = r.geometry.width;
  r.values.resize(r.geometry.cell_count());
  for (int y = 0; y < r.geometry.height; ++y) {
    for (int x = 0; x < r.geometry.width; ++x) {
      const grid::Position c = r.geometry.center(grid::Index(x, y));
      r.values[static_cast<std::size_t>(y) * r.geometry.width + x] = static_cast<float>(height(c.x(), c.y()));
    }
  }
  return r;
}

}  // namespace ridgeline::terrain
