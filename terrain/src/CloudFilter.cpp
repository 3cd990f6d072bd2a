// PCL filters and ground segmentation (the only file of ridgeline::terrain that includes them).
#include "ridgeline/terrain/CloudFilter.hpp"

#include <pcl/console/print.h>
#include <pcl/filters/crop_box.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/progressive_morphological_filter.h>

#include <cmath>

#include "ridgeline/grid/Format.hpp"

namespace ridgeline::terrain {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Error invalid(const std::string& what) { return Error{ErrorCode::kInvalidArgument, "cloud filter: " + what}; }

}  // namespace

bool any_filter(const CloudFilterParams& p) {
  return p.crop || p.voxel_size_m > 0.0 || p.outlier_neighbours > 0 || p.extract_ground;
}

Expected<FilteredCloud> filter_cloud(const PointCloud& input, const CloudFilterParams& p) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  if (p.crop && (p.crop_min_m.array() > p.crop_max_m.array()).any()) {
    return invalid("the crop box's minimum exceeds its maximum");
  }
  if (!(p.voxel_size_m >= 0.0) || p.outlier_neighbours < 0 || !(p.outlier_stddev > 0.0)) {
    return invalid("voxel size, neighbour count and stddev multiplier must be non-negative (stddev positive)");
  }
  if (p.extract_ground && (p.pmf_max_window_cells < 1 || !(p.pmf_slope >= 0.0) || !(p.pmf_initial_distance_m >= 0.0) ||
                           !(p.pmf_max_distance_m >= p.pmf_initial_distance_m) || !(p.pmf_cell_size_m > 0.0))) {
    return invalid("progressive morphological filter parameters out of range");
  }
  FilteredCloud result;
  result.stats.input = input.size();
  Cloud::Ptr cloud(new Cloud);
  cloud->points.reserve(input.size());
  for (const auto& q : input.points) {
    cloud->points.emplace_back(q.x(), q.y(), q.z());
  }
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  cloud->height = 1;
  cloud->is_dense = true;
  if (p.crop) {
    const Eigen::Vector3d lo = (p.crop_min_m - input.offset_m).cwiseMax(Eigen::Vector3d::Constant(-1e30));
    const Eigen::Vector3d hi = (p.crop_max_m - input.offset_m).cwiseMin(Eigen::Vector3d::Constant(1e30));
    pcl::CropBox<pcl::PointXYZ> box;
    box.setInputCloud(cloud);
    box.setMin(
        Eigen::Vector4f(static_cast<float>(lo.x()), static_cast<float>(lo.y()), static_cast<float>(lo.z()), 1.0F));
    box.setMax(
        Eigen::Vector4f(static_cast<float>(hi.x()), static_cast<float>(hi.y()), static_cast<float>(hi.z()), 1.0F));
    Cloud::Ptr out(new Cloud);
    box.filter(*out);
    cloud = out;
    result.stats.after_crop = cloud->size();
  }
  if (p.voxel_size_m > 0.0 && !cloud->empty()) {
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(cloud);
    const auto leaf = static_cast<float>(p.voxel_size_m);
    grid.setLeafSize(leaf, leaf, leaf);
    Cloud::Ptr out(new Cloud);
    grid.filter(*out);
    if (out->empty() && !cloud->empty()) {
      return invalid("voxel size " + compact_number(p.voxel_size_m) +
                     " m is too small for the cloud's extent (PCL's voxel "
                     "index would overflow): crop the cloud or use larger voxels");
    }
    cloud = out;
    result.stats.after_voxel = cloud->size();
  }
  if (p.outlier_neighbours > 0 && !cloud->empty()) {
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(cloud);
    sor.setMeanK(p.outlier_neighbours);
    sor.setStddevMulThresh(p.outlier_stddev);
    Cloud::Ptr out(new Cloud);
    sor.filter(*out);
    cloud = out;
    result.stats.after_outliers = cloud->size();
  }
  if (p.extract_ground && !cloud->empty()) {
    pcl::ProgressiveMorphologicalFilter<pcl::PointXYZ> pmf;
    pmf.setInputCloud(cloud);
    pmf.setMaxWindowSize(p.pmf_max_window_cells);
    pmf.setSlope(static_cast<float>(p.pmf_slope));
    pmf.setInitialDistance(static_cast<float>(p.pmf_initial_distance_m));
    pmf.setMaxDistance(static_cast<float>(p.pmf_max_distance_m));
    pmf.setCellSize(static_cast<float>(p.pmf_cell_size_m));
    pcl::PointIndicesPtr ground(new pcl::PointIndices);
    pmf.extract(ground->indices);
    pcl::ExtractIndices<pcl::PointXYZ> extract;
    extract.setInputCloud(cloud);
    extract.setIndices(ground);
    Cloud::Ptr out(new Cloud);
    extract.filter(*out);
    cloud = out;
    result.stats.after_ground = cloud->size();
  }
  if (cloud->empty()) {
    return Error{ErrorCode::kParse, "cloud filter: no point is left after filtering"};
  }
  result.cloud.offset_m = input.offset_m;
  result.cloud.points.reserve(cloud->size());
  for (const auto& q : cloud->points) {
    result.cloud.points.emplace_back(q.x, q.y, q.z);
  }
  return result;
}

}  // namespace ridgeline::terrain
