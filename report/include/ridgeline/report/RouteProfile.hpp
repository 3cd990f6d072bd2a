#pragma once

#include <string>
#include <vector>

#include "ridgeline/grid/Expected.hpp"

namespace ridgeline::report {

//! Where RouteProfile::slope_deg came from.
enum class SlopeSource {
  kNone,           //!< neither grid/slope.asc nor grid/elevation.asc: no slope
  kSlopeGrid,      //!< bilinear samples of grid/slope.asc
  kElevationGrid,  //!< slope of grid/elevation.asc (Horn's method, as the slope layer), sampled bilinearly
};

//! Elevation, slope and speed along the driven route, one entry per trajectory.csv row.
struct RouteProfile {
  //! trajectory.csv `t`; empty when the column is missing [s].
  std::vector<double> time_s;
  //! Cumulative xy distance driven since the first row [m].
  std::vector<double> distance_m;
  //! Vehicle elevation: trajectory.csv `z`, else grid/elevation.asc under (x, y); empty when
  //! neither exists; NaN where the route leaves the grid [m].
  std::vector<double> elevation_m;
  //! Ground slope under (x, y); empty when there is no grid; NaN off the grid or on no-data [deg].
  std::vector<double> slope_deg;
  //! trajectory.csv `speed`; empty when the column is missing [m/s].
  std::vector<double> speed_mps;
  //! trajectory.csv `pitch` (climbing > 0) and `roll`, the vehicle's attitude along the route as the
  //! run computed it from the elevation; empty when the columns are missing [deg].
  std::vector<double> pitch_deg;
  std::vector<double> roll_deg;
  SlopeSource slope_source{SlopeSource::kNone};
};

/**
 * Reads run_dir/trajectory.csv (columns x and y required, t, z, speed, pitch and roll optional) and samples the
 * slope under each row from grid/slope.asc, or, without it, from grid/elevation.asc (the slope the
 * terrain pipeline's slope layer would have: grid::slope_deg_at, Horn's method). Samples are
 * bilinear between cell centres; where one of the four cells has no data, the nearest cell is used.
 * A missing trajectory.csv gives an empty profile. Errors name the file and line (kParse) or the
 * file (kIo).
 */
Expected<RouteProfile> read_route_profile(const std::string& run_dir);

}  // namespace ridgeline::report
