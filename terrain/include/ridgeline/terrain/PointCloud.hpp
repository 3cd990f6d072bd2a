#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ridgeline/grid/Crs.hpp"
#include "ridgeline/grid/TriangleMesh.hpp"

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
  grid::Crs crs;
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
