#pragma once
// ESRI ASCII grids with their CRS (the `.prj` beside them, through OGR); the text alone is in
// EsriAsciiGrid.hpp (library ridgeline::raster).

#include <string>

#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/raster/EsriAsciiGrid.hpp"

namespace ridgeline::terrain {

/**
 * read_esri_ascii_grid(), and a `.prj` beside the file (same stem) gives the CRS (geometry.crs);
 * one that does not parse is an error naming it.
 */
Expected<grid::Raster> read_esri_ascii(const std::string& path, std::size_t max_cells = std::size_t{1} << 28);

/**
 * write_esri_ascii_grid(), and with a known geometry.crs a `.prj` (ESRI WKT) is written beside
 * it; without one, a stale `.prj` of that name is removed.
 */
Status write_esri_ascii(const std::string& path, const grid::Raster& raster, double nodata = -9999.0);

}  // namespace ridgeline::terrain
