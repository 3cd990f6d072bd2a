#include "ridgeline/raster/EsriAsciiGrid.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "ridgeline/grid/AtomicFile.hpp"

namespace ridgeline::raster {
namespace {

Error parse_error(const std::string& path, int line, const std::string& what) {
  return Error{ErrorCode::kParse, path + ":" + std::to_string(line) + ": " + what};
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

}  // namespace

std::string prj_path_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return path + ".prj";
  }
  return path.substr(0, dot) + ".prj";
}

Expected<grid::Raster> read_esri_ascii_grid(const std::string& path, std::size_t max_cells) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Error{ErrorCode::kIo, path + ": " + std::strerror(errno)};
  }
  long ncols = -1;
  long nrows = -1;
  double x0 = NAN;
  double y0 = NAN;
  bool x_center = false;
  bool y_center = false;
  double cellsize = NAN;
  double nodata = NAN;
  bool has_nodata = false;
  int line_no = 0;
  std::string line;
  std::streampos data_start = in.tellg();
  // Header lines are "key value"; the first line that starts with a number begins the data.
  while (true) {
    data_start = in.tellg();
    if (!std::getline(in, line)) {
      break;
    }
    ++line_no;
    std::istringstream words(line);
    std::string key;
    std::string value;
    words >> key;
    if (key.empty()) {
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(key[0])) != 0 || key[0] == '-' || key[0] == '+' || key[0] == '.') {
      --line_no;
      break;
    }
    words >> value;
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v)) {
      return parse_error(path, line_no, "header '" + key + "' needs a finite number, got '" + value + "'");
    }
    const std::string k = lower(key);
    if (k == "ncols" || k == "nrows") {
      if (v != std::floor(v) || v <= 0 || v > 1e9) {
        return parse_error(path, line_no, k + " must be a positive whole number");
      }
      (k == "ncols" ? ncols : nrows) = static_cast<long>(v);
    } else if (k == "xllcorner" || k == "xllcenter") {
      x0 = v;
      x_center = k == "xllcenter";
    } else if (k == "yllcorner" || k == "yllcenter") {
      y0 = v;
      y_center = k == "yllcenter";
    } else if (k == "cellsize") {
      if (!(v > 0.0)) {
        return parse_error(path, line_no, "cellsize must be positive");
      }
      cellsize = v;
    } else if (k == "nodata_value") {
      nodata = v;
      has_nodata = true;
    } else {
      return parse_error(path, line_no, "unknown header key '" + key + "'");
    }
  }
  if (ncols < 0 || nrows < 0 || std::isnan(x0) || std::isnan(y0) || std::isnan(cellsize)) {
    return parse_error(path, line_no, "incomplete header: expected ncols, nrows, xllcorner, yllcorner, cellsize");
  }
  if (static_cast<double>(ncols) * static_cast<double>(nrows) > static_cast<double>(max_cells)) {
    return Error{ErrorCode::kLimitExceeded,
                 path + ": grid of " + std::to_string(ncols) + "x" + std::to_string(nrows) +
                     " cells exceeds the limit of " + std::to_string(max_cells) + " cells",
                 "max_cells"};
  }
  grid::Raster r;
  r.geometry.width = static_cast<int>(ncols);
  r.geometry.height = static_cast<int>(nrows);
  r.geometry.resolution_m = cellsize;
  r.geometry.origin_m = grid::Position(x_center ? x0 - 0.5 * cellsize : x0, y_center ? y0 - 0.5 * cellsize : y0);
  r.values.assign(r.geometry.cell_count(), NAN);
  in.clear();
  in.seekg(data_start);
  // Numbers may wrap across lines; count lines for error messages.
  std::size_t count = 0;
  const std::size_t total = r.values.size();
  ++line_no;
  std::string token;
  while (std::getline(in, line)) {
    const char* p = line.c_str();
    while (true) {
      while (*p == ' ' || *p == '\t' || *p == '\r' || *p == ',') {
        ++p;
      }
      if (*p == '\0') {
        break;
      }
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p) {
        return parse_error(
            path, line_no,
            "expected a number, found '" + std::string(p, std::min<std::size_t>(16, std::strlen(p))) + "'");
      }
      if (count >= total) {
        return parse_error(path, line_no, "more than ncols * nrows = " + std::to_string(total) + " values");
      }
      const std::size_t row_from_top = count / static_cast<std::size_t>(ncols);
      const std::size_t col = count % static_cast<std::size_t>(ncols);
      const std::size_t y = static_cast<std::size_t>(nrows) - 1 - row_from_top;
      float value = static_cast<float>(v);
      if ((has_nodata && v == nodata) || !std::isfinite(v)) {
        if (!(has_nodata && v == nodata)) {
          return parse_error(path, line_no, "non-finite value");
        }
        value = NAN;
      }
      r.values[y * static_cast<std::size_t>(ncols) + col] = value;
      ++count;
      p = end;
    }
    ++line_no;
  }
  if (count != total) {
    return parse_error(path, line_no - 1,
                       "truncated data: expected " + std::to_string(total) + " values (" + std::to_string(ncols) + "x" +
                           std::to_string(nrows) + "), found " + std::to_string(count));
  }
  return r;
}

Status write_esri_ascii_grid(const std::string& path, const grid::Raster& raster, double nodata) {
  const auto& g = raster.geometry;
  if (raster.values.size() != g.cell_count() || g.empty()) {
    return Error{ErrorCode::kInvalidArgument, path + ": raster values do not match its geometry"};
  }
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.temp_path().c_str(), "w");
  if (f == nullptr) {
    return Error{ErrorCode::kIo, path + ": cannot open for writing: " + std::strerror(errno)};
  }
  std::fprintf(f, "ncols %d\nnrows %d\nxllcorner %.10g\nyllcorner %.10g\ncellsize %.10g\nNODATA_value %.10g\n", g.width,
               g.height, g.origin_m.x(), g.origin_m.y(), g.resolution_m, nodata);
  for (int y = g.height - 1; y >= 0; --y) {
    for (int x = 0; x < g.width; ++x) {
      const float v = raster.values[static_cast<std::size_t>(y) * g.width + x];
      std::fprintf(f, x == 0 ? "%.7g" : " %.7g", std::isnan(v) ? nodata : static_cast<double>(v));
    }
    std::fputc('\n', f);
  }
  const bool ok = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !ok) {
    return Error{ErrorCode::kIo, path + ": write failed"};
  }
  return file.commit();
}

}  // namespace ridgeline::raster
