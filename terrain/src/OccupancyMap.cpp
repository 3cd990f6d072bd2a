#include "ridgeline/terrain/OccupancyMap.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "IoUtil.hpp"
#include "ridgeline/grid/AtomicFile.hpp"
#include "ridgeline/grid/Limits.hpp"
#include "ridgeline/raster/Image.hpp"

namespace ridgeline::terrain {
namespace {

//! The longest header, scenario or trailing line of a Moving AI file read [characters].
constexpr std::size_t kMaxHeaderLine = 4096;

Error parse_error(const std::string& path, const std::string& what) {
  return Error{ErrorCode::kParse, path + ": " + what};
}

std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string lowercase_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return {};
  }
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

std::string where(const YAML::Node& node) {
  return node.Mark().is_null() ? std::string() : " (line " + std::to_string(node.Mark().line + 1) + ")";
}

template <class T>
Expected<T> scalar(const std::string& path, const YAML::Node& root, const char* key) {
  const YAML::Node node = root[key];
  if (!node) {
    return parse_error(path, std::string("missing key '") + key + "'");
  }
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    return parse_error(path, std::string("key '") + key + "'" + where(node) + " has a wrong type");
  }
}

}  // namespace

Expected<grid::CostGrid> load_map_server(const std::string& yaml_path, std::size_t max_cells,
                                         std::size_t max_yaml_bytes) {
  YAML::Node root;
  try {
    Expected<std::string> text = read_text_file(yaml_path, max_yaml_bytes, "max_yaml_bytes");  // bounded: may be a FIFO
    if (!text) {
      return text.error();
    }
    root = YAML::Load(*text);
  } catch (const YAML::Exception& e) {
    return parse_error(yaml_path, "invalid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) {
    return parse_error(yaml_path, "expected a map_server YAML mapping with keys image, resolution, origin, ...");
  }
  auto image_name = scalar<std::string>(yaml_path, root, "image");
  auto resolution = scalar<double>(yaml_path, root, "resolution");
  auto negate = scalar<int>(yaml_path, root, "negate");
  auto occupied = scalar<double>(yaml_path, root, "occupied_thresh");
  auto free_thresh = scalar<double>(yaml_path, root, "free_thresh");
  for (const Error* e : {image_name ? nullptr : &image_name.error(), resolution ? nullptr : &resolution.error(),
                         negate ? nullptr : &negate.error(), occupied ? nullptr : &occupied.error(),
                         free_thresh ? nullptr : &free_thresh.error()}) {
    if (e != nullptr) {
      return *e;
    }
  }
  std::string mode = "trinary";
  if (root["mode"]) {
    auto m = scalar<std::string>(yaml_path, root, "mode");
    if (!m) {
      return m.error();
    }
    mode = *m;
  }
  if (mode != "trinary" && mode != "scale" && mode != "raw") {
    return parse_error(yaml_path, "unknown mode '" + mode + "' (expected trinary, scale or raw)");
  }
  if (!(*resolution > 0.0) || !std::isfinite(*resolution)) {
    return parse_error(yaml_path, "resolution must be a positive number of metres per cell");
  }
  if (!(*free_thresh >= 0.0 && *free_thresh < *occupied && *occupied <= 1.0)) {
    return parse_error(yaml_path, "thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1");
  }
  const YAML::Node origin = root["origin"];
  if (!origin || !origin.IsSequence() || origin.size() != 3) {
    return parse_error(yaml_path, "key 'origin'" + where(origin) + " must be a list [x, y, yaw]");
  }
  double ox = 0.0;
  double oy = 0.0;
  double yaw = 0.0;
  try {
    ox = origin[0].as<double>();
    oy = origin[1].as<double>();
    yaw = origin[2].as<double>();
  } catch (const YAML::Exception&) {
    return parse_error(yaml_path, "key 'origin'" + where(origin) + " must hold three numbers");
  }
  if (!std::isfinite(ox) || !std::isfinite(oy) || !std::isfinite(yaw)) {
    return parse_error(yaml_path, "origin must be finite");
  }
  if (std::abs(yaw) > 1e-9) {
    return Error{ErrorCode::kUnsupported, yaml_path + ": rotated maps (origin yaw != 0) are not supported"};
  }
  std::string image_path = *image_name;
  if (image_path.empty()) {
    return parse_error(yaml_path, "key 'image' is empty");
  }
  if (image_path.front() != '/') {
    image_path = directory_of(yaml_path) + image_path;
  }
  auto image = raster::read_image(image_path, max_cells);
  if (!image) {
    // The image of a map is its grid: its pixel limit is the map's cell limit.
    return Error{image.error().code, yaml_path + ": image: " + image.error().message,
                 image.error().limit.empty() ? std::string() : std::string("max_cells")};
  }

  grid::GridGeometry geometry;
  geometry.origin_m = grid::Position(ox, oy);
  geometry.resolution_m = *resolution;
  geometry.width = image->width;
  geometry.height = image->height;
  grid::CostGrid grid(geometry);
  const int ch = image->channels;
  const bool has_alpha = ch == 2 || ch == 4;
  const int color_channels = has_alpha ? ch - 1 : ch;
  for (int r = 0; r < image->height; ++r) {
    const int y = image->height - 1 - r;
    for (int x = 0; x < image->width; ++x) {
      const std::uint8_t* px = image->at(x, r);
      int sum = 0;
      for (int c = 0; c < color_channels; ++c) {
        sum += px[c];
      }
      const double value = static_cast<double>(sum) / color_channels;
      float& cost = grid.at(grid::Index(x, y));
      if (mode == "raw") {
        cost = value > 100.0 ? grid::CostGrid::kUnknown
                             : (value >= 100.0 ? grid::CostGrid::kLethal : static_cast<float>(value / 100.0));
        continue;
      }
      if (mode == "scale" && has_alpha && px[ch - 1] == 0) {
        cost = grid::CostGrid::kUnknown;
        continue;
      }
      const double occ = *negate != 0 ? value / 255.0 : (255.0 - value) / 255.0;
      if (occ > *occupied) {
        cost = grid::CostGrid::kLethal;
      } else if (occ < *free_thresh) {
        cost = grid::CostGrid::kFree;
      } else if (mode == "scale") {
        cost = static_cast<float>((occ - *free_thresh) / (*occupied - *free_thresh));
      } else {
        cost = grid::CostGrid::kUnknown;
      }
    }
  }
  return grid;
}

namespace {

// The shortest decimal text that reads back to exactly `v` (0.1, not 0.10000000000000001).
std::string shortest(double v) {
  char buf[40];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) {
      break;
    }
  }
  return buf;
}

}  // namespace

Status write_map_server(const std::string& yaml_path, const grid::CostGrid& grid, MapServerMode mode) {
  const grid::GridGeometry& g = grid.geometry;
  if (g.empty() || grid.cost.size() != g.cell_count()) {
    return Error{ErrorCode::kInvalidArgument, yaml_path + ": the cost grid does not match its geometry"};
  }
  const std::string ext = lowercase_extension(yaml_path);
  const std::string stem = ext.empty() ? yaml_path : yaml_path.substr(0, yaml_path.size() - ext.size() - 1);
  const std::string image_path = stem + ".pgm";
  const bool raw = mode == MapServerMode::kRaw;
  std::string pgm = "P5\n# ridgeline cost grid, map_server " + std::string(raw ? "raw" : "trinary") + " mode\n" +
                    std::to_string(g.width) + " " + std::to_string(g.height) + "\n255\n";
  const std::size_t header = pgm.size();
  pgm.resize(header + g.cell_count());
  for (int r = 0; r < g.height; ++r) {
    const int y = g.height - 1 - r;  // the image's top row is the grid's north row
    for (int x = 0; x < g.width; ++x) {
      const float c = grid.at(grid::Index(x, y));
      int v = 0;
      if (grid::CostGrid::is_unknown(c)) {
        v = raw ? 255 : 205;
      } else if (grid::CostGrid::is_lethal(c)) {
        v = raw ? 100 : 0;
      } else {
        v = raw ? std::clamp(static_cast<int>(std::lround(c * 100.0F)), 0, 99) : 254;
      }
      pgm[header + static_cast<std::size_t>(r) * g.width + x] = static_cast<char>(v);
    }
  }
  const auto slash = image_path.find_last_of('/');
  std::ostringstream yaml;
  yaml << "image: " << (slash == std::string::npos ? image_path : image_path.substr(slash + 1)) << "\n"
       << "mode: " << (raw ? "raw" : "trinary") << "\n"
       << "resolution: " << shortest(g.resolution_m) << "\n"
       << "origin: [" << shortest(g.origin_m.x()) << ", " << shortest(g.origin_m.y()) << ", 0]\n"
       << "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  if (Status s = write_file_atomically(image_path, pgm); !s) {
    return s;
  }
  return write_file_atomically(yaml_path, yaml.str());
}

Expected<grid::CostGrid> load_movingai_map(const std::string& path, std::size_t max_cells, std::size_t max_file_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Error{ErrorCode::kIo, path + ": " + std::strerror(errno)};
  }
  // Bounded lines and bytes: a FIFO or /dev/zero given as a map fails instead of filling the memory.
  detail::LineReader reader(in, path, kMaxHeaderLine, max_file_bytes);
  std::string line;
  int width = -1;
  int height = -1;
  bool seen_type = false;
  while (reader.next(line)) {
    const std::size_t line_no = reader.line_no();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key.empty()) {
      continue;
    }
    if (key == "map") {
      break;
    }
    std::string value;
    words >> value;
    if (key == "type") {
      seen_type = true;
      if (value != "octile") {
        return parse_error(
            path, "line " + std::to_string(line_no) + ": unsupported map type '" + value + "' (expected octile)");
      }
    } else if (key == "height" || key == "width") {
      char* end = nullptr;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (value.empty() || *end != '\0' || v <= 0 || v > (1 << 20)) {
        return parse_error(path, "line " + std::to_string(line_no) + ": invalid " + key + " '" + value + "'");
      }
      (key == "height" ? height : width) = static_cast<int>(v);
    } else {
      return parse_error(path, "line " + std::to_string(line_no) + ": unexpected header key '" + key + "'");
    }
  }
  if (reader.error()) {
    return *reader.error();
  }
  if (!seen_type || width < 0 || height < 0) {
    return parse_error(path, "truncated header: expected 'type octile', 'height H', 'width W' and 'map'");
  }
  if (static_cast<double>(width) * height > static_cast<double>(max_cells)) {
    return Error{ErrorCode::kLimitExceeded,
                 path + ": map of " + std::to_string(width) + "x" + std::to_string(height) +
                     " cells exceeds the limit of " + std::to_string(max_cells) + " cells",
                 "max_cells"};
  }
  grid::GridGeometry geometry;
  geometry.width = width;
  geometry.height = height;
  grid::CostGrid grid(geometry);
  reader.set_max_line(static_cast<std::size_t>(width) + 4096);  // a row a little long is reported as such
  for (int row = 0; row < height; ++row) {
    if (!reader.next(line)) {
      if (reader.error()) {
        return *reader.error();
      }
      return parse_error(path,
                         "truncated map: expected " + std::to_string(height) + " rows, found " + std::to_string(row));
    }
    const std::size_t line_no = reader.line_no();
    if (static_cast<int>(line.size()) != width) {
      return parse_error(path, "line " + std::to_string(line_no) + ": row " + std::to_string(row) + " has " +
                                   std::to_string(line.size()) + " cells, expected " + std::to_string(width));
    }
    for (int x = 0; x < width; ++x) {
      float cost = 0.0F;
      switch (line[static_cast<std::size_t>(x)]) {
        case '.':
        case 'G':
        case 'S':
          cost = grid::CostGrid::kFree;
          break;
        case '@':
        case 'O':
        case 'T':
        case 'W':
          cost = grid::CostGrid::kLethal;
          break;
        default:
          return parse_error(path, "line " + std::to_string(line_no) + ", column " + std::to_string(x + 1) +
                                       ": unknown terrain character '" + std::string(1, line[x]) + "'");
      }
      grid.at(movingai_to_cell(x, row, height)) = cost;
    }
  }
  reader.set_max_line(kMaxHeaderLine);
  while (reader.next(line)) {
    if (line.find_first_not_of(" \t\r") != std::string::npos) {
      return parse_error(path, "line " + std::to_string(reader.line_no()) + ": unexpected data after the last map row");
    }
  }
  if (reader.error()) {
    return *reader.error();
  }
  return grid;
}

Expected<std::vector<MovingAiProblem>> load_movingai_scenario(const std::string& path, std::size_t max_file_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    return Error{ErrorCode::kIo, path + ": " + std::strerror(errno)};
  }
  detail::LineReader reader(in, path, kMaxHeaderLine, max_file_bytes);
  std::string line;
  if (!reader.next(line)) {
    if (reader.error()) {
      return *reader.error();
    }
    return parse_error(path, "empty file (expected 'version 1')");
  }
  {
    std::istringstream words(line);
    std::string word;
    double version = 0.0;
    if (!(words >> word >> version) || word != "version") {
      return parse_error(path, "line 1: expected 'version 1'");
    }
  }
  std::vector<MovingAiProblem> problems;
  while (reader.next(line)) {
    const std::size_t line_no = reader.line_no();
    if (line.find_first_not_of(" \t\r") == std::string::npos) {
      continue;
    }
    std::istringstream words(line);
    MovingAiProblem p;
    int sx = 0;
    int sy = 0;
    int gx = 0;
    int gy = 0;
    std::string extra;
    if (!(words >> p.bucket >> p.map >> p.map_width >> p.map_height >> sx >> sy >> gx >> gy >> p.optimal_length) ||
        (words >> extra)) {
      return parse_error(path, "line " + std::to_string(line_no) +
                                   ": expected 'bucket map width height start_x start_y goal_x goal_y length'");
    }
    if (p.map_width <= 0 || p.map_height <= 0 || sx < 0 || sy < 0 || gx < 0 || gy < 0 || sx >= p.map_width ||
        gx >= p.map_width || sy >= p.map_height || gy >= p.map_height || !std::isfinite(p.optimal_length) ||
        p.optimal_length < 0.0) {
      return parse_error(path, "line " + std::to_string(line_no) + ": coordinates or length out of range");
    }
    p.start = grid::Index(sx, sy);
    p.goal = grid::Index(gx, gy);
    problems.push_back(std::move(p));
  }
  if (reader.error()) {
    return *reader.error();
  }
  return problems;
}

Expected<grid::CostGrid> load_planning_map(const std::string& path, std::size_t max_cells, std::size_t max_file_bytes,
                                           std::size_t max_yaml_bytes) {
  const std::string ext = lowercase_extension(path);
  if (ext == "yaml" || ext == "yml") {
    return load_map_server(path, max_cells, max_yaml_bytes);
  }
  if (ext == "map") {
    return load_movingai_map(path, max_cells, max_file_bytes);
  }
  return Error{ErrorCode::kUnsupported,
               path + ": unknown map format '." + ext + "' (expected .yaml/.yml map_server or .map Moving AI)"};
}

}  // namespace ridgeline::terrain
