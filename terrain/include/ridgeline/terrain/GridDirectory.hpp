#pragma once
// The directory `ridgeline grid` writes, read back: the cost grid and the terrain layers.

#include <string>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"
#include "ridgeline/grid/Limits.hpp"

namespace ridgeline::terrain {

//! A grid directory's contents: the cost grid (lethal, unknown) and the terrain layers read.
struct GridDirectory {
  grid::CostGrid cost;
  grid::LayeredGrid layers;
};

/**
 * Reads a directory written by `ridgeline grid`: cost.tif or cost.asc (lethal -1, unknown nodata),
 * or cost.yaml + cost.pgm (`--format ros`), and the terrain layers beside it in the same format
 * (GeoTIFF for `--format ros`). When its summary.json lists `files`, only those are read (stale
 * files of an earlier run are ignored). Of the terrain layers only those in `layers` are read
 * (`plan` needs just the elevation), each on a thread of its own. Every file is refused past
 * `max_cells` before it is decoded (kLimitExceeded); a layer whose geometry differs from the cost
 * grid's is kParse; a directory without a cost grid is kIo. Errors name the directory or file.
 */
Expected<GridDirectory> read_grid_directory(const std::string& dir, std::size_t max_cells = kDefaultMaxCells,
                                            const std::vector<std::string>& layers = {"elevation", "slope", "roughness",
                                                                                      "step", "gully"});

}  // namespace ridgeline::terrain
