#pragma once
// ESRI ASCII grids as text alone (library ridgeline::raster: no GDAL, no PROJ). EsriAscii.hpp adds
// the `.prj` beside a grid, its CRS (library ridgeline::terrain).

#include <string>
#include <vector>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/Raster.hpp"

namespace ridgeline::raster {

/**
 * Reads an ESRI ASCII grid (.asc): `ncols`, `nrows`, `xllcorner`/`xllcenter`, `yllcorner`/
 * `yllcenter`, `cellsize`, optional `NODATA_value`, then nrows rows of ncols numbers, north first.
 * Cells equal to NODATA_value become NaN. Errors name the file, the line and what was expected;
 * grids over `max_cells` are refused before allocation. A `.prj` beside the file is not read
 * (geometry.crs stays unknown): read_esri_ascii() reads it.
 */
Expected<grid::Raster> read_esri_ascii_grid(const std::string& path, std::size_t max_cells = std::size_t{1} << 28);

/**
 * Writes an ESRI ASCII grid (NaN as `nodata`), atomically (see AtomicFile). Values are written
 * with 7 significant digits, which round-trips floats of terrain magnitude to 1e-6 relative. No
 * `.prj` is written or removed: write_esri_ascii() does that.
 */
Status write_esri_ascii_grid(const std::string& path, const grid::Raster& raster, double nodata = -9999.0);

//! The `.prj` file that belongs to a grid file: the same path with the extension `.prj`.
std::string prj_path_of(const std::string& path);

}  // namespace ridgeline::raster
