#include "ridgeline/report/RouteProfile.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>

#include "ridgeline/grid/Bilinear.hpp"
#include "ridgeline/grid/Slope.hpp"
#include "ridgeline/grid/Units.hpp"
#include "ridgeline/raster/EsriAsciiGrid.hpp"
#include "ridgeline/run/RunRecord.hpp"

namespace ridgeline::report {
namespace {

namespace fs = std::filesystem;
using grid::Raster;

// Value of cell (x, y), or NaN outside the grid.
double cell_value(const Raster& r, int x, int y) {
  const auto& g = r.geometry;
  if (x < 0 || y < 0 || x >= g.width || y >= g.height) {
    return NAN;
  }
  return r.values[static_cast<std::size_t>(y) * g.width + x];
}

// Slope of an elevation cell as the terrain pipeline's slope layer has it (Horn's method); NaN off
// the grid or where unknown [deg].
double slope_of_cell(const Raster& elevation, int x, int y) {
  const auto& g = elevation.geometry;
  if (x < 0 || y < 0 || x >= g.width || y >= g.height) {
    return NAN;
  }
  return grid::slope_deg_at(g, elevation.values, x, y);
}

// Bilinear sample between cell centres of `value(x, y)`; the nearest cell where one of the four
// is no data; NaN outside the grid.
template <class CellValue>
double sample(const grid::GridGeometry& g, double px, double py, CellValue value) {
  const double u = (px - g.origin_m.x()) / g.resolution_m;
  const double v = (py - g.origin_m.y()) / g.resolution_m;
  if (!(u >= 0.0 && v >= 0.0 && u <= g.width && v <= g.height)) {
    return NAN;
  }
  const int nx = std::min(static_cast<int>(u), g.width - 1);
  const int ny = std::min(static_cast<int>(v), g.height - 1);
  const grid::BilinearStencil s = grid::bilinear_stencil(g, u - 0.5, v - 0.5);
  const auto at = [&](std::size_t i) {
    return value(static_cast<int>(i % static_cast<std::size_t>(g.width)), static_cast<int>(i / g.width));
  };
  const double v00 = at(s.cell[0]);
  const double v10 = at(s.cell[1]);
  const double v01 = at(s.cell[2]);
  const double v11 = at(s.cell[3]);
  if (!(std::isfinite(v00) && std::isfinite(v10) && std::isfinite(v01) && std::isfinite(v11))) {
    return value(nx, ny);
  }
  return s.weight[0] * v00 + s.weight[1] * v10 + s.weight[2] * v01 + s.weight[3] * v11;
}

Expected<std::optional<Raster>> read_optional_grid(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    return std::optional<Raster>();
  }
  Expected<Raster> raster = raster::read_esri_ascii_grid(path.string());
  if (!raster) {
    return raster.error();
  }
  return std::optional<Raster>(std::move(raster.value()));
}

}  // namespace

Expected<RouteProfile> read_route_profile(const std::string& run_dir) {
  RouteProfile profile;
  const fs::path dir(run_dir);
  const fs::path csv_path = dir / "trajectory.csv";
  std::error_code ec;
  if (!fs::exists(csv_path, ec)) {
    return profile;
  }
  // The one trajectory.csv reader (ridgeline::run); the report needs only x and y.
  Expected<run::TrajectoryTable> table = run::read_trajectory_csv(csv_path.string(), {"x", "y"});
  if (!table) {
    return table.error();
  }
  const bool has_z = table->has("z");
  const bool has_speed = table->has("speed");
  const bool has_t = table->has("t");
  const bool has_attitude = table->has("pitch") && table->has("roll");

  std::vector<double> xs;
  std::vector<double> ys;
  std::vector<double> zs;
  for (const run::TrajectorySample& row : table->rows) {
    const double step = xs.empty() ? 0.0 : std::hypot(row.x_m - xs.back(), row.y_m - ys.back());
    profile.distance_m.push_back(profile.distance_m.empty() ? 0.0 : profile.distance_m.back() + step);
    xs.push_back(row.x_m);
    ys.push_back(row.y_m);
    zs.push_back(has_z ? row.z_m : NAN);
    if (has_speed) {
      profile.speed_mps.push_back(row.speed_mps);
    }
    if (has_t) {
      profile.time_s.push_back(row.t_s);
    }
    if (has_attitude) {
      profile.pitch_deg.push_back(row.pitch_deg);
      profile.roll_deg.push_back(row.roll_deg);
    }
  }

  Expected<std::optional<Raster>> slope = read_optional_grid(dir / "grid" / "slope.asc");
  if (!slope) {
    return slope.error();
  }
  Expected<std::optional<Raster>> elevation = read_optional_grid(dir / "grid" / "elevation.asc");
  if (!elevation) {
    return elevation.error();
  }
  if (has_z) {
    profile.elevation_m = zs;
  } else if (elevation->has_value()) {
    const Raster& e = **elevation;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      profile.elevation_m.push_back(
          sample(e.geometry, xs[i], ys[i], [&](int cx, int cy) { return cell_value(e, cx, cy); }));
    }
  }
  if (slope->has_value()) {
    profile.slope_source = SlopeSource::kSlopeGrid;
    const Raster& s = **slope;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      profile.slope_deg.push_back(
          sample(s.geometry, xs[i], ys[i], [&](int cx, int cy) { return cell_value(s, cx, cy); }));
    }
  } else if (elevation->has_value()) {
    profile.slope_source = SlopeSource::kElevationGrid;
    const Raster& e = **elevation;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      profile.slope_deg.push_back(
          sample(e.geometry, xs[i], ys[i], [&](int cx, int cy) { return slope_of_cell(e, cx, cy); }));
    }
  }
  return profile;
}

}  // namespace ridgeline::report
