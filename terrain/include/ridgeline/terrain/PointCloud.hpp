#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ridgeline/terrain/Crs.hpp"

namespace ridgeline::terrain {

/**
 * The offset_m to store a cloud or mesh whose first coordinate is `first`: that point rounded to
 * whole kilometres, so that every stored float stays small (and precise) for data within a few km.
 */
inline Eigen::Vector3d float_origin_for(const Eigen::Vector3d& first) {
  return (first / 1000.0).array().round().matrix() * 1000.0;
}

/**
 * What a reader learned about the classes of a cloud's points (LAS classification codes, ASPRS
 * LAS 1.4 R15 table 17) and which points it dropped. Empty for formats without classes.
 */
struct ClassCounts {
  //! Points of each class in the file, before any was dropped (withheld ones included) [points].
  std::map<int, std::size_t> counts;
  //! Points dropped because they are flagged withheld [points].
  std::size_t dropped_withheld{0};
  //! Points dropped because their class is a noise class (7 low noise, 18 high noise) [points].
  std::size_t dropped_noise{0};
  //! Points dropped because their class is not among the kept ones (other than noise) [points].
  std::size_t dropped_class{0};
};

/**
 * A plain 3D point cloud. Points are stored as floats relative to `offset_m` (double), so that
 * georeferenced data (UTM eastings of 1e5-1e6 m) keep millimetre precision: the map-frame position
 * of point i is offset_m + points[i].cast<double>() [m].
 */
struct PointCloud {
  //! Map-frame origin of the stored coordinates [m].
  Eigen::Vector3d offset_m{0.0, 0.0, 0.0};
  //! Points relative to offset_m [m].
  std::vector<Eigen::Vector3f> points;
  //! The CRS the file declared (LAS GeoKey/WKT VLRs), unknown otherwise. While it is not metric
  //! (degrees, feet) the coordinates are in its units, not metres: the terrain pipeline
  //! reprojects such clouds before gridding.
  Crs crs;
  //! Class counts and dropped points (LAS).
  ClassCounts classes;
  //! What the reader could not take from the file, for the user (e.g. why the CRS is unknown).
  std::vector<std::string> warnings;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  Eigen::Vector3d position(std::size_t i) const { return offset_m + points[i].cast<double>(); }
  //! Appends a point given in the map frame [m]. The first point of an empty cloud sets offset_m
  //! (float_origin_for), so readers without an origin of their own just add points.
  void add_map_point(const Eigen::Vector3d& p) {
    if (points.empty()) {
      offset_m = float_origin_for(p);
    }
    points.emplace_back((p - offset_m).cast<float>());
  }
};

/**
 * A triangle mesh (vertices relative to offset_m as in PointCloud, and triangles as three vertex
 * indices, counter-clockwise seen from above for an upward-facing surface).
 */
struct TriangleMesh {
  //! A run of triangles that came from one mesh of the file, with its material's colour.
  struct Part {
    std::size_t first_triangle{0};
    std::size_t triangle_count{0};
    //! The material's diffuse colour (glTF: its base colour), RGB in [0, 1]; 0.8 grey without one.
    Eigen::Vector3f color{0.8F, 0.8F, 0.8F};
  };

  Eigen::Vector3d offset_m{0.0, 0.0, 0.0};
  std::vector<Eigen::Vector3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  //! What the reader found doubtful, for the user (e.g. a mesh taller than wide: a y-up export?).
  std::vector<std::string> warnings;
  //! read_mesh: the file's meshes in order, covering `triangles`; empty for meshes built in memory.
  std::vector<Part> parts;

  Eigen::Vector3d position(std::size_t i) const { return offset_m + vertices[i].cast<double>(); }
};

//! Axis-aligned bounds of a cloud in the map frame [m]; empty clouds give min > max.
struct Bounds3 {
  Eigen::Vector3d min_m{1.0, 1.0, 1.0};
  Eigen::Vector3d max_m{0.0, 0.0, 0.0};
  bool empty() const { return (min_m.array() > max_m.array()).any(); }
};

Bounds3 bounds_of(const PointCloud& cloud);
Bounds3 bounds_of(const TriangleMesh& mesh);

/**
 * The median distance in xy from a point to its nearest neighbour with a different xy position,
 * in metres: coordinates in feet are scaled by cloud.crs.linear_unit_m, degrees (a geographic CRS)
 * by the local metres per degree at the cloud's centre. The median runs over a deterministic
 * sample of at most `max_samples` points (every k-th); the neighbours are searched among all
 * points through a bucket grid of about one point per bucket, so the cost is O(n) for data that
 * are not strongly clustered. NaN when the cloud has fewer than two distinct xy positions [m].
 */
double median_point_spacing_m(const PointCloud& cloud, std::size_t max_samples = 100000);

}  // namespace ridgeline::terrain
