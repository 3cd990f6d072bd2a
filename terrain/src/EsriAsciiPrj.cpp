#include <cstdio>
#include <string>
#include <utility>

#include "ridgeline/terrain/EsriAscii.hpp"
#include "ridgeline/terrain/Georeference.hpp"

namespace ridgeline::terrain {

Expected<grid::Raster> read_esri_ascii(const std::string& path, std::size_t max_cells) {
  Expected<grid::Raster> r = raster::read_esri_ascii_grid(path, max_cells);
  if (!r) {
    return r;
  }
  // The CRS, when a .prj file stands beside the grid (as ArcGIS and GDAL write it).
  const std::string prj = raster::prj_path_of(path);
  if (std::FILE* f = std::fopen(prj.c_str(), "rb"); f != nullptr) {
    std::fclose(f);
    auto crs = read_prj(prj);
    if (!crs) {
      return crs.error();
    }
    r->geometry.crs = std::move(*crs);
  }
  return r;
}

Status write_esri_ascii(const std::string& path, const grid::Raster& raster, double nodata) {
  if (Status s = raster::write_esri_ascii_grid(path, raster, nodata); !s) {
    return s;
  }
  // A .prj beside the grid carries its CRS; a stale one from an earlier grid must not stay.
  const std::string prj = raster::prj_path_of(path);
  if (raster.geometry.crs.known()) {
    return write_prj(prj, raster.geometry.crs);
  }
  std::remove(prj.c_str());
  return {};
}

}  // namespace ridgeline::terrain
