#pragma once

#include <string>

#include "ridgeline/terrain/CostGrid.hpp"

namespace ridgeline::cli {

/**
 * Loads whatever the user passed as a map to plan on and returns its cost grid: a map_server YAML
 * or a Moving AI map. Throws CliError (bad input) with the loader's message on failure.
 */
terrain::CostGrid load_map_input(const std::string& path);

}  // namespace ridgeline::cli
