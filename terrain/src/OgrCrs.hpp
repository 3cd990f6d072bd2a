#pragma once
// The bridge between OGRSpatialReference and Crs, for the .cpp files that include GDAL.

#include <ogr_spatialref.h>

#include <string>

#include "ridgeline/grid/Crs.hpp"
#include "ridgeline/grid/Expected.hpp"

namespace ridgeline::terrain::detail {

//! Fills a Crs from an OGR spatial reference (WKT2, EPSG code, units).
grid::Crs crs_of(const OGRSpatialReference& srs);
//! An OGR spatial reference from a known Crs, in traditional GIS axis order (x east, y north).
Expected<OGRSpatialReference> srs_of(const grid::Crs& crs);
//! Registers GDAL's drivers once.
void register_gdal();

//! Keeps GDAL quiet (libraries never print) while it lives; last() is GDAL's last message.
class QuietGdal {
 public:
  QuietGdal();
  ~QuietGdal();
  QuietGdal(const QuietGdal&) = delete;
  QuietGdal& operator=(const QuietGdal&) = delete;
  //! ": <GDAL's last error message>", or "" when there is none.
  static std::string last();
};

}  // namespace ridgeline::terrain::detail
