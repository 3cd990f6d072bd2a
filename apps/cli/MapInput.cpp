#include "cli/MapInput.hpp"

#include "cli/Cli.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"

namespace ridgeline::cli {

MapInput load_map_input(const std::string& path) {
  MapInput input;
  input.cost = value_or_exit(terrain::load_planning_map(path));
  input.layers = terrain::LayeredGrid(input.cost.geometry);
  return input;
}

}  // namespace ridgeline::cli
