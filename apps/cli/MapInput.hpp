#pragma once

#include <string>

#include "ridgeline/terrain/CostGrid.hpp"
#include "ridgeline/terrain/LayeredGrid.hpp"

namespace ridgeline::cli {

//! What the user passed as a map to plan on, as the planners need it.
struct MapInput {
  //! The cost grid to plan on.
  terrain::CostGrid cost;
  //! Terrain layers (`elevation`, `slope`, ...) on the same geometry when the input was terrain;
  //! no layers for a 2D occupancy map.
  terrain::LayeredGrid layers;
};

/**
 * Loads a map to plan on: a map_server YAML or a Moving AI map (terrain inputs are added by the
 * terrain pipeline). Throws CliError (bad input) with the loader's message on failure.
 */
MapInput load_map_input(const std::string& path);

}  // namespace ridgeline::cli
