#pragma once

#include <cstddef>
#include <string>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"
#include "ridgeline/grid/Progress.hpp"
#include "ridgeline/terrain/PointCloud.hpp"

namespace ridgeline::terrain {

//! How the ground of each column is found in an OcTree.
struct OctreeGroundParams {
  //! Free space the vehicle needs above the ground it stands on [m].
  double clearance_height_m{2.0};
  //! Grid cell size; 0 takes the OcTree's resolution [m].
  double cell_size_m{0.0};
  //! Refuse grids with more cells than this [cells].
  std::size_t max_cells{std::size_t{1} << 26};
  grid::ProgressCallback progress;
};

/**
 * The ground surface of an OctoMap (`.bt` binary or `.ot` full OcTree, read through OctoMap).
 *
 * In every grid column the occupied voxels are sorted by height; the ground is the top of the
 * lowest occupied voxel that has no occupied voxel starting within clearance_height_m above it,
 * so that tree canopies, overhangs and bridges above a drivable surface do not become walls. If no
 * voxel of a column has that clearance, the top of the highest one is the ground (nothing above it).
 * Layers: elevation (that ground) [m], min and max (lowest and highest occupied height) [m],
 * count (occupied voxels in the column), clutter (height above the ground of the highest occupied
 * voxel below ground + clearance, 0 if none) [m]. Columns without occupied voxels are NaN.
 */
Expected<grid::LayeredGrid> read_octree_ground(const std::string& path, const OctreeGroundParams& params = {});

/**
 * Inserts a cloud's points into an OcTree of the given resolution (each point marks its voxel
 * occupied; no ray casting, so free space stays unknown) and writes it as a `.bt` file.
 */
Status write_octree(const std::string& path, const PointCloud& cloud, double resolution_m);

//! The same ground extraction on a cloud inserted into an in-memory OcTree of `resolution_m`.
Expected<grid::LayeredGrid> octree_ground_from_cloud(const PointCloud& cloud, double resolution_m,
                                                     const OctreeGroundParams& params = {});

}  // namespace ridgeline::terrain
