#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ridgeline/grid/Crs.hpp"
#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/GridGeometry.hpp"

namespace ridgeline::terrain {

//! One point of a route: map-frame position, height and, when the map's CRS is known, WGS 84.
struct RoutePoint {
  //! Map-frame position (easting, northing in the map's CRS when it has one) [m].
  grid::Position xy_m{0.0, 0.0};
  //! Height from the elevation layer; NaN without one or outside the grid [m].
  double z_m{std::numeric_limits<double>::quiet_NaN()};
  //! WGS 84 longitude and latitude; NaN when the map has no CRS [deg].
  double lon_deg{std::numeric_limits<double>::quiet_NaN()};
  double lat_deg{std::numeric_limits<double>::quiet_NaN()};

  bool has_z() const { return !std::isnan(z_m); }
  bool has_lon_lat() const { return !std::isnan(lon_deg) && !std::isnan(lat_deg); }
};

//! A polyline of a route: the planned path (or a replan) or the driven trajectory.
struct RouteLine {
  enum class Kind { kPlanned, kDriven };
  Kind kind{Kind::kPlanned};
  //! "path", "replan_1", "driven", ...: the feature's name in every format.
  std::string name;
  std::vector<RoutePoint> points;
};

//! A route to export: its waypoints (the pruned sub-goals) and its lines, in one map frame.
struct Route {
  //! The map frame's CRS; unknown for a local frame (then no point has lon/lat).
  grid::Crs crs;
  std::vector<RoutePoint> waypoints;
  std::vector<RouteLine> lines;
};

/**
 * Route points at map positions: z is the `elevation` value of the cell holding each position
 * (NaN when `elevation` is null or empty, the cell lies outside `geometry` or is unknown), lon/lat
 * come from `geometry.crs` (NaN when it is unknown). Fails only when PROJ cannot transform a point.
 */
Expected<std::vector<RoutePoint>> route_points(const grid::GridGeometry& geometry, const std::vector<float>* elevation,
                                               const std::vector<grid::Position>& xy);

/**
 * Writes a route through GDAL/OGR, atomically, in the format of the path's extension:
 *  - `.geojson`/`.json` (RFC 7946): one feature collection; waypoints are Point features
 *    (`kind` "waypoint", `index`, `x`, `y`, `z`), lines LineString features (`kind` "planned" or
 *    "driven", `name`). With a CRS the coordinates are WGS 84 lon/lat (and z as the third); without
 *    one they are map-frame metres and the file has no CRS (a local frame GIS tools cannot place).
 *  - `.gpx`: waypoints as `wpt`, planned lines as `rte`, the driven line as `trk`, `ele` = z.
 *  - `.kml`: one folder of placemarks (waypoints and lines), lon/lat/z.
 *  - `.csv`: `kind,index,x,y,z,lon,lat`, one row per point (kind "waypoint" or the line's name);
 *    unknown values are empty.
 * GPX and KML need lon/lat: without a CRS they fail (kUnsupported, naming the file and saying a
 * CRS is needed), as does an unknown extension.
 */
Status write_route(const std::string& path, const Route& route);

//! True for the extensions write_route() knows (geojson, json, gpx, kml, csv; any case).
bool is_route_extension(const std::string& path);

}  // namespace ridgeline::terrain
