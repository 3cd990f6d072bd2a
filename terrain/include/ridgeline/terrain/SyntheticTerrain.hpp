#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/PointCloud.hpp"

namespace ridgeline::terrain {

struct SyntheticIndex;

//! The densest rocks_per_ha, trees_per_ha and gaps_per_ha the scene parser and terrain-gen accept
//! (one per m^2): each object is kept in memory [1/ha].
inline constexpr double kMaxObjectsPerHa = 10000.0;

//! Parameters of the synthetic mountain generator.
struct SyntheticTerrainParams {
  std::uint64_t seed{1};
  //! Edge of the square area, origin at (0, 0) [m].
  double size_m{200.0};
  //! Peak-to-valley scale of the fractal relief [m].
  double relief_m{25.0};
  //! Wavelength of the largest relief features [m].
  double feature_wavelength_m{150.0};
  int gullies{3};
  double gully_depth_m{1.5};
  double gully_width_m{1.5};
  //! Rocks and trees per hectare.
  double rocks_per_ha{15.0};
  double trees_per_ha{20.0};
  //! Ground samples per square metre of the point cloud.
  double points_per_m2{4.0};
  //! Gaussian range noise of the cloud [m].
  double noise_sigma_m{0.03};
  //! Circular gaps (occlusions) per hectare, each a few metres across.
  double gaps_per_ha{3.0};
};

/**
 * Deterministic (seeded, ridgeline::Random) mountainous terrain: ridged fractal value noise for
 * ridges and valleys, gullies carved along random meandering lines, rocks (ground bumps) and trees
 * (trunks with canopies above the ground, only in the cloud). The same params give the same bytes
 * on every platform.
 */
class SyntheticTerrain {
 public:
  explicit SyntheticTerrain(const SyntheticTerrainParams& params);

  //! Ground height (relief, gullies and rocks) at a map-frame position [m].
  double height(double x_m, double y_m) const;
  //! A cloud of ground samples with noise and gaps, plus tree trunks and canopies.
  PointCloud point_cloud() const;
  //! The ground as a regular triangulated heightfield with `spacing_m` between vertices.
  TriangleMesh mesh(double spacing_m = 1.0) const;
  //! The ground as an elevation raster with cells of cell_size_m.
  grid::Raster raster(double cell_size_m) const;

  const SyntheticTerrainParams& params() const { return params_; }

 private:
  struct Gully {
    std::vector<Eigen::Vector2d> polyline;
  };
  struct Blob {
    Eigen::Vector2d center;
    double radius_m;
    double height_m;
  };
  double relief(double x, double y) const;
  double value_noise(double x, double y, int octave) const;

  SyntheticTerrainParams params_;
  std::vector<Gully> gullies_;
  std::vector<Blob> rocks_;
  std::vector<Blob> trees_;
  //! Spatial lookup of gullies, rocks and gaps (immutable, shared by copies).
  std::shared_ptr<const SyntheticIndex> index_;
};

}  // namespace ridgeline::terrain
