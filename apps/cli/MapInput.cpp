#include "cli/MapInput.hpp"

#include <sys/stat.h>

#include <cmath>

#include "cli/Cli.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"
#include "ridgeline/terrain/TerrainPipeline.hpp"

namespace ridgeline::cli {
namespace {

bool is_directory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool exists(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0;
}

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) {
    return "";
  }
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return ext;
}

// A directory written by `ridgeline grid`: cost.(tif|asc) (lethal -1, unknown nodata), or with
// `--format ros` cost.yaml + cost.pgm (map_server), and the terrain layers beside it.
MapInput load_grid_directory(const std::string& dir, const InputLimits& limits) {
  std::string ext;
  for (const char* e : {"tif", "asc", "yaml"}) {
    if (exists(dir + "/cost." + e)) {
      ext = e;
      break;
    }
  }
  if (ext.empty()) {
    throw CliError(kExitBadInput, dir +
                                      ": not a grid directory (no cost.tif, cost.asc or cost.yaml; write one with "
                                      "`ridgeline grid`)");
  }
  MapInput input;
  if (ext == "yaml") {
    check_file_size_or_exit(dir + "/cost.yaml", limits);
    input.cost = value_or_exit(terrain::load_map_server(dir + "/cost.yaml", limits.max_cells));
    ext = "tif";
  } else {
    terrain::Raster cost = value_or_exit(terrain::read_raster(dir + "/cost." + ext, limits.max_cells));
    input.cost.geometry = cost.geometry;
    input.cost.cost = std::move(cost.values);
    for (float& c : input.cost.cost) {
      if (c < 0.0F) {
        c = terrain::CostGrid::kLethal;
      }
    }
  }
  input.layers = terrain::LayeredGrid(input.cost.geometry);
  for (const char* name : {"elevation", "slope", "roughness", "step", "gully"}) {
    const std::string path = dir + "/" + name + "." + ext;
    if (!exists(path)) {
      continue;
    }
    terrain::Raster layer = value_or_exit(terrain::read_raster(path, limits.max_cells));
    if (layer.geometry != input.cost.geometry) {
      throw CliError(kExitBadInput, path + ": its geometry differs from the cost grid's");
    }
    if (!input.cost.geometry.crs.known()) {  // cost.yaml has no CRS: the GeoTIFF layers carry it
      input.cost.geometry.crs = layer.geometry.crs;
    }
    input.layers.add(name, NAN) = std::move(layer.values);
  }
  if (input.layers.geometry().crs.wkt != input.cost.geometry.crs.wkt) {
    terrain::LayeredGrid layers(input.cost.geometry);
    for (const std::string& name : input.layers.names()) {
      layers.add(name, NAN) = std::move(input.layers.layer(name));
    }
    input.layers = std::move(layers);
  }
  return input;
}

}  // namespace

MapInput load_map_input(const std::string& path, const InputLimits& limits) {
  if (is_directory(path)) {
    return load_grid_directory(path, limits);
  }
  const std::string ext = lower_extension(path);
  if (ext == "yaml" || ext == "yml" || ext == "map") {
    MapInput input;
    check_file_size_or_exit(path, limits);
    input.cost = value_or_exit(terrain::load_planning_map(path, limits.max_cells));
    input.layers = terrain::LayeredGrid(input.cost.geometry);
    return input;
  }
  // Terrain: the whole pipeline with the default vehicle; clouds and meshes on 0.5 m cells,
  // rasters and OcTrees on their own resolution.
  const terrain::TerrainKind kind = value_or_exit(terrain::terrain_kind_of(path));
  terrain::PipelineParams params;
  params.max_cells = limits.max_cells;
  params.max_points = limits.max_points;
  params.max_file_bytes = limits.max_file_bytes();
  params.import_timeout_s = limits.import_timeout_s;
  if (kind == terrain::TerrainKind::kPointCloud || kind == terrain::TerrainKind::kMesh) {
    params.cell_size_m = 0.5;
  }
  terrain::TerrainMap map = value_or_exit(terrain::build_terrain_map(path, params));
  MapInput input;
  input.cost = std::move(map.traversability.cost);
  input.layers = std::move(map.grid);
  input.layers.add("obstacle_distance", NAN) = std::move(map.traversability.obstacle_distance_m);
  return input;
}

}  // namespace ridgeline::cli
