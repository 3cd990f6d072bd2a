#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"
#include "ridgeline/grid/Limits.hpp"
#include "ridgeline/grid/Progress.hpp"
#include "ridgeline/terrain/CloudFilter.hpp"
#include "ridgeline/terrain/PointCloud.hpp"
#include "ridgeline/terrain/Rasterize.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"
#include "ridgeline/terrain/Traversability.hpp"

namespace ridgeline::terrain {

//! Everything the terrain pipeline needs: the grid, the loaders' limits and the vehicle.
struct PipelineParams {
  //! Cell size of the grid; 0 keeps a raster's or OcTree's own resolution (clouds and meshes need
  //! one) [m].
  double cell_size_m{0.0};
  //! When set, clouds and meshes are gridded on this geometry (its resolution wins over
  //! cell_size_m) instead of one from their extent; samples outside it are ignored.
  bool use_geometry{false};
  grid::GridGeometry geometry;
  //! Refuse grids with more cells than this before allocating them: the pipeline holds its ~13
  //! output layers (grid, features, cost, distance) and at most about 2 more float layers at a
  //! time, so 2^28 cells (16 k x 16 k) take about 15 GiB besides the input [cells].
  std::size_t max_cells{kDefaultMaxCells};
  //! Refuse clouds and meshes with more points or vertices than this [points].
  std::size_t max_points{std::size_t{1} << 30};
  //! Refuse text inputs (XYZ) larger than this [bytes].
  std::size_t max_file_bytes{std::size_t{8} << 30};
  //! Give up on a mesh or PLY import (run in a child process) after this long [s].
  double import_timeout_s{300.0};
  bool skip_invalid_points{false};
  //! LAS: the classes to keep (empty: all but noise) and whether withheld points stay (LoadOptions).
  std::vector<int> classes;
  bool keep_withheld{false};
  //! Meshes: the file's up axis (LoadOptions::up_axis).
  UpAxis up_axis{UpAxis::kAuto};
  //! Called with the cloud or mesh as read (LoadOptions::on_cloud, on_mesh).
  std::function<void(const PointCloud&)> on_cloud;
  std::function<void(const TriangleMesh&)> on_mesh;
  //! Rasterisation's ground band [m] (the clearance comes from `vehicle`).
  double ground_band_m{0.2};
  //! When > 0, clouds go through an OcTree of this voxel size and its ground extraction (so that
  //! bridges and overhangs in a cloud keep the ground under them) instead of plain binning [m].
  double octree_resolution_m{0.0};
  //! Rasters: the kernel that resamples them to cell_size_m or reprojects them (`--resample`).
  Resample resample{Resample::kBilinear};
  //! Taken as the input's CRS instead of the file's own (`--s-srs`).
  grid::Crs source_crs;
  //! The CRS of the grid (`--t-srs`). Unknown: a metric input CRS is kept, and one in degrees or
  //! feet is reprojected to the WGS 84 / UTM zone of the data's centre.
  grid::Crs target_crs;
  //! PCL preprocessing of point clouds (none by default).
  CloudFilterParams filter;
  TraversabilityParams vehicle;
  grid::ProgressCallback progress;
};

//! The largest roughness and step window radius the pipeline computes, in cells: each cell's
//! window costs its area, so larger ones are refused (kLimitExceeded naming the parameter).
inline constexpr double kMaxWindowCells = 128.0;

//! Wall-clock time of one pipeline stage [s] and the process's peak memory at its end.
struct StageTiming {
  std::string stage;
  double seconds{0.0};
  //! The process's peak resident memory so far (getrusage ru_maxrss) when the stage ended [MiB].
  double peak_rss_mib{0.0};
};

//! The process's peak resident memory so far [MiB] (0 when the system does not say).
double peak_rss_mib();

//! The pipeline's result: the layers, the cost grid and distance field, and what it took.
struct TerrainMap {
  grid::LayeredGrid grid;
  TraversabilityResult traversability;
  std::vector<StageTiming> timings;
  //! What the input was ("point cloud", "mesh", "octree", "raster") and its size (points, vertices,
  //! occupied voxels or cells).
  std::string input_kind;
  std::size_t input_samples{0};
  std::size_t filled_cells{0};
  //! Point counts through the cloud filters (input only when none ran).
  CloudFilterStats filter_stats;
  //! Clouds: the spacing of the points in xy [m]; 0 for other inputs.
  double point_spacing_m{0.0};
  //! What the pipeline did to the input beyond gridding it (reprojection, unit conversion,
  //! resampling), one line each, for the caller to show.
  std::vector<std::string> notes;
  //! Whether each feature could be judged at this cell size (see FeatureResolution).
  ResolutionReport resolution;
  //! Problems with the result a user should hear about (most cells lethal or unknown, ...).
  std::vector<std::string> warnings;
};

/**
 * Reads a terrain file (by extension, see terrain_kind_of) and runs the whole pipeline: grid,
 * cloud filters (clouds only), hole filling (vehicle.hole_fill_radius_m), features, cost,
 * inflation. Timings: read, filter (when any), grid, fill, features, cost.
 */
Expected<TerrainMap> build_terrain_map(const std::string& path, const PipelineParams& params);

//! The pipeline from an in-memory cloud (no read stage). The geometry comes from its extent.
Expected<TerrainMap> build_terrain_map(const PointCloud& cloud, const PipelineParams& params);

//! The pipeline's stages after gridding: hole filling, features and cost on `grid` (timed).
Expected<TerrainMap> finish_terrain_map(grid::LayeredGrid grid, const PipelineParams& params,
                                        std::vector<StageTiming> timings);

}  // namespace ridgeline::terrain
