#include "ridgeline/terrain/PointCloud.hpp"

namespace ridgeline::terrain {
namespace {

Bounds3 bounds_of_points(const Eigen::Vector3d& offset, const std::vector<Eigen::Vector3f>& points) {
  Bounds3 b;
  if (points.empty()) {
    return b;
  }
  Eigen::Vector3f lo = points.front();
  Eigen::Vector3f hi = lo;
  for (const auto& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  b.min_m = offset + lo.cast<double>();
  b.max_m = offset + hi.cast<double>();
  return b;
}

}  // namespace

Bounds3 bounds_of(const PointCloud& cloud) { return bounds_of_points(cloud.offset_m, cloud.points); }
Bounds3 bounds_of(const TriangleMesh& mesh) { return bounds_of_points(mesh.offset_m, mesh.vertices); }

}  // namespace ridgeline::terrain
