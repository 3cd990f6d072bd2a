#include "ridgeline/terrain/GridDirectory.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <optional>
#include <set>
#include <utility>

#include "ridgeline/terrain/OccupancyMap.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"

namespace ridgeline::terrain {
namespace {

namespace fs = std::filesystem;

// The file names a grid directory's summary.json lists under `files` (as written, paths of the
// directory's files), or nothing when it has no summary.json or no list (older directories).
std::optional<std::set<std::string>> listed_grid_files(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  if (!in) {
    return std::nullopt;
  }
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (!summary.is_object() || !summary.contains("files") || !summary["files"].is_array()) {
    return std::nullopt;
  }
  std::set<std::string> names;
  for (const auto& f : summary["files"]) {
    if (f.is_string()) {
      names.insert(fs::path(f.get<std::string>()).filename().string());
    }
  }
  return names;
}

}  // namespace

Expected<GridDirectory> read_grid_directory(const std::string& dir, std::size_t max_cells,
                                            const std::vector<std::string>& layer_names) {
  const std::optional<std::set<std::string>> listed = listed_grid_files(dir);
  auto present = [&](const std::string& name) {
    return (!listed || listed->count(name) > 0) && fs::exists(dir + "/" + name);
  };
  std::string ext;
  for (const char* e : {"tif", "asc", "yaml"}) {
    if (present(std::string("cost.") + e)) {
      ext = e;
      break;
    }
  }
  if (ext.empty()) {
    return Error{ErrorCode::kIo, dir + ": not a grid directory (no cost.tif, cost.asc or cost.yaml" +
                                     std::string(listed ? " listed in its summary.json" : "") +
                                     "; write one with `ridgeline grid`)"};
  }
  const std::string layer_ext = ext == "yaml" ? "tif" : ext;  // `grid --format ros`: layers as GeoTIFF
  // Every file is read on a thread of its own: GDAL decodes each dataset on one core.
  std::vector<std::pair<std::string, std::future<Expected<grid::Raster>>>> layers;
  for (const std::string& name : layer_names) {
    if (present(name + "." + layer_ext)) {
      const std::string path = dir + "/" + name + "." + layer_ext;
      layers.emplace_back(path,
                          std::async(std::launch::async, [path, max_cells] { return read_raster(path, max_cells); }));
    }
  }
  GridDirectory ground;
  if (ext == "yaml") {
    // `grid --format ros`: the cost as map_server cost.yaml + cost.pgm, the layers as GeoTIFF.
    Expected<grid::CostGrid> cost = load_map_server(dir + "/cost.yaml", max_cells);
    if (!cost) {
      return cost.error();
    }
    ground.cost = std::move(*cost);
  } else {
    Expected<grid::Raster> cost = read_raster(dir + "/cost." + ext, max_cells);
    if (!cost) {
      return cost.error();
    }
    ground.cost.geometry = cost->geometry;
    ground.cost.cost = std::move(cost->values);
    for (float& c : ground.cost.cost) {
      if (c < 0.0F) {
        c = grid::CostGrid::kLethal;
      }
    }
  }
  std::vector<std::pair<std::string, std::vector<float>>> loaded;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    Expected<grid::Raster> layer = layers[i].second.get();
    const std::string& path = layers[i].first;
    if (!layer) {
      return layer.error();  // the futures still running are waited for by their destructors
    }
    if (layer->geometry != ground.cost.geometry) {
      return Error{ErrorCode::kParse, path + ": its geometry differs from the cost grid's"};
    }
    if (!ground.cost.geometry.crs.known()) {  // cost.yaml has no CRS: the GeoTIFF layers carry it
      ground.cost.geometry.crs = layer->geometry.crs;
    }
    loaded.emplace_back(fs::path(path).stem().string(), std::move(layer->values));
  }
  ground.layers = grid::LayeredGrid(ground.cost.geometry);
  for (auto& [name, values] : loaded) {
    ground.layers.add(name, std::move(values));
  }
  return ground;
}

}  // namespace ridgeline::terrain
