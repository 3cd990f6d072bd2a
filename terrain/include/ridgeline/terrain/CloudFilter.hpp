#pragma once

#include <cstddef>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/terrain/PointCloud.hpp"

namespace ridgeline::terrain {

//! Optional preprocessing of a point cloud through PCL, applied in the order of the fields.
struct CloudFilterParams {
  //! Keep only the points inside [crop_min_m, crop_max_m] (map frame) when `crop` is set [m].
  bool crop{false};
  Eigen::Vector3d crop_min_m{-1e300, -1e300, -1e300};
  Eigen::Vector3d crop_max_m{1e300, 1e300, 1e300};
  //! Voxel-grid downsampling (pcl::VoxelGrid, centroid per voxel) when > 0 [m].
  double voxel_size_m{0.0};
  //! Statistical outlier removal (pcl::StatisticalOutlierRemoval) when > 0: neighbours per point
  //! and the standard-deviation multiplier of the mean distance beyond which a point is dropped.
  int outlier_neighbours{0};
  double outlier_stddev{1.0};
  //! Ground extraction for vegetated scans: pcl::ProgressiveMorphologicalFilter (Zhang et al. 2003,
  //! "A progressive morphological filter for removing nonground measurements from airborne LIDAR
  //! data"); only the ground points are kept. Slow on millions of points (crop or downsample first).
  bool extract_ground{false};
  int pmf_max_window_cells{16};
  double pmf_slope{1.0};
  double pmf_initial_distance_m{0.15};
  double pmf_max_distance_m{2.5};
  double pmf_cell_size_m{1.0};
};

//! Point counts after each filter that ran.
struct CloudFilterStats {
  std::size_t input{0};
  std::size_t after_crop{0};
  std::size_t after_voxel{0};
  std::size_t after_outliers{0};
  std::size_t after_ground{0};
};

struct FilteredCloud {
  PointCloud cloud;
  CloudFilterStats stats;
};

//! True when the params ask for any filtering at all.
bool any_filter(const CloudFilterParams& params);

/**
 * Runs the requested filters. Fails with kInvalidArgument for bad parameters (a crop box with
 * min > max, a negative size) and with kParse when no point survives.
 */
Expected<FilteredCloud> filter_cloud(const PointCloud& cloud, const CloudFilterParams& params);

}  // namespace ridgeline::terrain
