#include "cli/MapInput.hpp"

#include "cli/Cli.hpp"
#include "ridgeline/terrain/OccupancyMap.hpp"

namespace ridgeline::cli {

terrain::CostGrid load_map_input(const std::string& path) { return value_or_exit(terrain::load_planning_map(path)); }

}  // namespace ridgeline::cli
