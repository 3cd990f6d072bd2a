#pragma once

#include <cstddef>
#include <cstdint>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/LayerNames.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"
#include "ridgeline/grid/Progress.hpp"
#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/PointCloud.hpp"

namespace ridgeline::terrain {

//! How samples become cells.
struct RasterizeParams {
  //! Samples more than this above a cell's lowest sample do not belong to its ground [m].
  double ground_band_m{0.2};
  //! Samples above ground + ground_band and up to ground + clearance are clutter (trunks, rocks,
  //! bushes); higher ones (canopies, overhangs) are ignored for traversability [m].
  double clearance_height_m{2.0};
  //! Judge the ground band and clutter of cells of kMinPlaneSamples or more samples about the
  //! least-squares plane through them instead of the horizontal, so that a sloping cell's high
  //! side is not clutter; also gives their in-cell roughness (layer point_roughness).
  bool fit_cell_planes{true};
  static constexpr std::uint32_t kMinPlaneSamples = 8;
  grid::ProgressCallback progress;
};

//! A cell of `count` samples is dense when it has at least kMinPlaneSamples of them, spaced at
//! most `spacing_m` apart on average (cell_m / sqrt(count)).
inline bool is_dense_cell(double count, double cell_m, double spacing_m) {
  return count >= RasterizeParams::kMinPlaneSamples && cell_m * cell_m <= spacing_m * spacing_m * count;
}

/**
 * The grid geometry covering `bounds` with square cells of `cell_size_m`, its origin snapped to a
 * multiple of the cell size. Fails with kInvalidArgument for a bad cell size, with kParse for
 * empty or non-finite bounds (bad data) and with kLimitExceeded when the grid would have more than
 * `max_cells` cells.
 */
Expected<grid::GridGeometry> geometry_from_bounds(const Bounds3& bounds, double cell_size_m,
                                                  std::size_t max_cells = std::size_t{1} << 26);

/**
 * Bins a cloud into `geometry` (points outside are ignored), O(points + cells).
 * Layers: min, max, count, elevation = mean of the samples within ground_band_m of the lowest,
 * clutter (see RasterizeParams). In cells of 4 or more samples, a single sample lying more than
 * ground_band_m below all others (a multipath or noise return) is ignored for the ground and the
 * clutter (min still shows it). Cells of kMinPlaneSamples or more samples spread over the cell are
 * measured about the plane through their samples (fit_cell_planes): "lowest" and "above" are then
 * heights above that plane, the elevation is the ground samples' plane at the cell centre, and
 * point_roughness their RMS residual about it, so coarse cells over dense points keep a sloping
 * ground as ground and still see the rocks on it.
 * Cells without points are NaN (count 0).
 */
Expected<grid::LayeredGrid> rasterize(const PointCloud& cloud, const grid::GridGeometry& geometry,
                                      const RasterizeParams& params = {});

/**
 * Rasterises a mesh by its triangles: every cell centre inside a triangle's xy projection gets the
 * triangle's interpolated height (so a coarse mesh fills the grid), and every vertex is binned too
 * (so triangles smaller than a cell count). Then the same layers as for clouds.
 */
Expected<grid::LayeredGrid> rasterize(const TriangleMesh& mesh, const grid::GridGeometry& geometry,
                                      const RasterizeParams& params = {});

//! A raster as a grid: elevation = min = max = the raster, count 1 (0 where NaN), clutter 0.
grid::LayeredGrid grid_from_raster(const grid::Raster& raster);

/**
 * Fills unknown elevation cells whose nearest known cell is within `radius_m`, by inverse-distance
 * weighting of the known cells within that radius; farther cells stay unknown. Known cells are
 * not changed; min and max are set to the filled value and clutter to 0. Returns the cells filled.
 * `progress` is asked as the rows go (stage "fill"); false from it gives ErrorCode::kCancelled and
 * leaves the grid as it was.
 */
Expected<std::size_t> fill_holes(grid::LayeredGrid& grid, double radius_m, const grid::ProgressCallback& progress = {});

}  // namespace ridgeline::terrain
