#include "cli/MapInput.hpp"

#include <sys/stat.h>

#include <cmath>

#include "cli/Cli.hpp"
#include "ridgeline/pipeline/SceneRunner.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"
#include "ridgeline/terrain/TerrainIo.hpp"
#include "ridgeline/terrain/TerrainPipeline.hpp"

namespace ridgeline::cli {
namespace {

bool is_directory(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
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

}  // namespace

MapInput load_map_input(const std::string& path, const InputLimits& limits) {
  if (is_directory(path)) {
    pipeline::GroundMap ground = value_or_exit(pipeline::load_grid_directory(path, limits.max_cells, {"elevation"}));
    return {std::move(ground.cost), std::move(ground.layers)};
  }
  const std::string ext = lower_extension(path);
  if (ext == "yaml" || ext == "yml" || ext == "map") {
    MapInput input;
    check_file_size_or_exit(path, limits);
    input.cost = value_or_exit(
        terrain::load_planning_map(path, limits.max_cells, limits.max_file_bytes(), limits.max_yaml_bytes()));
    input.layers = grid::LayeredGrid(input.cost.geometry);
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
  input.layers.add("obstacle_distance", std::move(map.traversability.obstacle_distance_m));
  return input;
}

}  // namespace ridgeline::cli
