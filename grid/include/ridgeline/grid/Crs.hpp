#pragma once

#include <string>

namespace ridgeline::grid {

/**
 * A coordinate reference system as plain data, so that grids, clouds and rasters can carry it
 * without depending on GDAL/PROJ (the operations on it live in Georeference.hpp).
 *
 * An empty `wkt` means "not known": a local metric frame (generated terrain, a map_server map,
 * a file without a CRS). Horizontal coordinates of grids are always in metres once the terrain
 * pipeline has run: inputs in degrees or feet are reprojected or scaled first.
 */
struct Crs {
  //! OGC WKT (WKT2:2019, as GDAL/PROJ export it); empty when unknown.
  std::string wkt;
  //! EPSG code of the CRS when it has one, else 0.
  int epsg{0};
  //! Name of the horizontal unit ("metre", "US survey foot", "degree").
  std::string linear_unit{"metre"};
  //! Metres per horizontal unit; 0 for a geographic (angular) CRS [m/unit].
  double linear_unit_m{1.0};
  //! Metres per unit of the z values (0.3048 for feet); 1 when the CRS says nothing [m/unit].
  double vertical_unit_m{1.0};
  //! Latitude/longitude in degrees rather than a projection.
  bool geographic{false};

  bool known() const { return !wkt.empty(); }
  //! Projected in metres (or unknown, which is taken as a local metric frame).
  bool metric() const { return !geographic && linear_unit_m == 1.0; }
  //! "EPSG:32632" when the code is known, else "custom CRS", or "none".
  std::string label() const {
    if (!known()) {
      return "none";
    }
    return epsg > 0 ? "EPSG:" + std::to_string(epsg) : std::string("custom CRS");
  }
};

}  // namespace ridgeline::grid
