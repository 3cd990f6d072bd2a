#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "ridgeline/grid/Crs.hpp"
#include "ridgeline/grid/Expected.hpp"

namespace ridgeline::terrain {

/**
 * CRS operations through GDAL/OGR and PROJ. Every function is thread-safe; none prints.
 */

//! A CRS from what a user types: "EPSG:32632", a WKT (OGC or ESRI), a PROJ string, or a path to a
//! `.prj`/WKT file (as `gdalwarp -t_srs` accepts). kInvalidArgument names the text when unknown.
Expected<grid::Crs> crs_from_user_input(const std::string& text);
//! The CRS of an EPSG code (kInvalidArgument for an unknown code).
Expected<grid::Crs> crs_from_epsg(int code);
//! A CRS from OGC or ESRI WKT (kParse when it does not parse).
Expected<grid::Crs> crs_from_wkt(const std::string& wkt);
//! WGS 84 / UTM zone of a longitude and latitude (EPSG 326zz north, 327zz south).
grid::Crs utm_crs_for(double lon_deg, double lat_deg);
//! The WGS 84 / UTM zone at a position given in `crs` (fails when `crs` is unknown or PROJ cannot
//! transform the position).
Expected<grid::Crs> utm_crs_at(const grid::Crs& crs, const Eigen::Vector2d& xy);
//! The CRS as ESRI WKT (for a `.prj` beside an ESRI ASCII grid); empty for an unknown CRS.
std::string crs_to_esri_wkt(const grid::Crs& crs);
//! Writes `<path>` as a `.prj` (ESRI WKT), atomically. A no-op for an unknown CRS.
Status write_prj(const std::string& path, const grid::Crs& crs);
//! Reads a `.prj` (ESRI or OGC WKT); kIo when missing.
Expected<grid::Crs> read_prj(const std::string& path);

/**
 * Transforms points from one CRS to another, in place (x, y in the CRS's axis units, in
 * traditional GIS order: easting/longitude first; z is passed through unchanged). Fails when either
 * CRS is unknown or PROJ cannot transform a point (which is named by its index).
 */
Status transform_points(const grid::Crs& from, const grid::Crs& to, std::vector<Eigen::Vector3d>& points);
//! Longitude and latitude (WGS 84, degrees) of map positions in `crs`.
Expected<std::vector<Eigen::Vector2d>> to_lon_lat(const grid::Crs& crs, const std::vector<Eigen::Vector2d>& xy);

}  // namespace ridgeline::terrain

namespace ridgeline::terrain {

struct PointCloud;

/**
 * Puts a cloud into metres: `source` (when known) overrides the cloud's own crs; a CRS in degrees
 * or feet is reprojected to `target` or, when that is unknown, to the WGS 84 / UTM zone of the
 * cloud's centre; a metric CRS is reprojected only to a known `target` different from it. z is
 * scaled by the CRS's vertical unit. The cloud's crs is then the CRS of its coordinates. Adds one
 * line to `notes` per step taken. Fails (kInvalidArgument) when a target is asked for but the
 * cloud has no CRS, naming what to give.
 */
Status georeference_cloud(PointCloud& cloud, const grid::Crs& source, const grid::Crs& target,
                          std::vector<std::string>* notes);

}  // namespace ridgeline::terrain
