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

namespace ridgeline::report {
namespace {

namespace fs = std::filesystem;
using grid::Raster;

std::string trim(std::string s) {
  const auto not_space = [](unsigned char c) { return std::isspace(c) == 0; };
  while (!s.empty() && !not_space(static_cast<unsigned char>(s.back()))) {
    s.pop_back();
  }
  std::size_t i = 0;
  while (i < s.size() && !not_space(static_cast<unsigned char>(s[i]))) {
    ++i;
  }
  return s.substr(i);
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) {
      return fields;
    }
    start = comma + 1;
  }
}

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
  const std::string name = csv_path.string();
  std::ifstream in(csv_path, std::ios::binary);
  if (!in) {
    return Error{ErrorCode::kIo, name + ": " + std::strerror(errno)};
  }
  std::string line;
  if (!std::getline(in, line)) {
    return Error{ErrorCode::kParse, name + ": line 1: empty file, expected a header line"};
  }
  const std::vector<std::string> header = split_csv(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) {
    column.emplace(header[i], i);
  }
  for (const char* required : {"x", "y"}) {
    if (column.count(required) == 0) {
      return Error{ErrorCode::kParse, name + ": line 1: missing column '" + required + "'"};
    }
  }
  const bool has_z = column.count("z") != 0;
  const bool has_speed = column.count("speed") != 0;
  const bool has_t = column.count("t") != 0;
  const bool has_attitude = column.count("pitch") != 0 && column.count("roll") != 0;

  std::vector<double> xs;
  std::vector<double> ys;
  std::vector<double> zs;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty()) {
      continue;
    }
    const std::vector<std::string> fields = split_csv(line);
    if (fields.size() != header.size()) {
      return Error{ErrorCode::kParse, name + ": line " + std::to_string(line_number) + ": expected " +
                                          std::to_string(header.size()) + " fields, got " +
                                          std::to_string(fields.size())};
    }
    const auto number = [&](const std::string& col, double& out) -> Status {
      const std::string& text = fields[column.at(col)];
      char* end = nullptr;
      out = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0') {
        return Error{ErrorCode::kParse, name + ": line " + std::to_string(line_number) + ": column '" + col + "': '" +
                                            text + "' is not a number"};
      }
      return Status();
    };
    double x = 0.0;
    double y = 0.0;
    double z = NAN;
    double speed = NAN;
    double t = NAN;
    double pitch = NAN;
    double roll = NAN;
    for (const Status& s :
         {number("x", x), number("y", y), has_z ? number("z", z) : Status(),
          has_speed ? number("speed", speed) : Status(), has_t ? number("t", t) : Status(),
          has_attitude ? number("pitch", pitch) : Status(), has_attitude ? number("roll", roll) : Status()}) {
      if (!s) {
        return s.error();
      }
    }
    if (!std::isfinite(x) || !std::isfinite(y)) {
      return Error{ErrorCode::kParse, name + ": line " + std::to_string(line_number) + ": x and y must be finite"};
    }
    const double step = xs.empty() ? 0.0 : std::hypot(x - xs.back(), y - ys.back());
    profile.distance_m.push_back(profile.distance_m.empty() ? 0.0 : profile.distance_m.back() + step);
    xs.push_back(x);
    ys.push_back(y);
    zs.push_back(z);
    if (has_speed) {
      profile.speed_mps.push_back(speed);
    }
    if (has_t) {
      profile.time_s.push_back(t);
    }
    if (has_attitude) {
      profile.pitch_deg.push_back(pitch);
      profile.roll_deg.push_back(roll);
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
