#pragma once

#include <string>

#include "cli/Limits.hpp"
#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/grid/LayeredGrid.hpp"

namespace ridgeline::cli {

//! What the user passed as a map to plan on, as the planners need it.
struct MapInput {
  //! The cost grid to plan on.
  grid::CostGrid cost;
  //! Terrain layers (`elevation`, `slope`, ...) on the same geometry when the input was terrain;
  //! no layers for a 2D occupancy map.
  grid::LayeredGrid layers;
};

/**
 * Loads a map to plan on: a map_server YAML (.yaml/.yml), a Moving AI map (.map), a directory
 * written by `ridgeline grid` (its cost and elevation: `plan` uses no other layer, and reading
 * only these halves the load), or any terrain file `ridgeline grid` reads
 * (run through the terrain pipeline with the default vehicle; clouds and meshes on 0.5 m cells;
 * layers elevation, slope, roughness, step, gully, ... and obstacle_distance). Throws CliError
 * (bad input) with the loader's message on failure, or when an input is over one of `limits`
 * (cells, points, text file size).
 */
MapInput load_map_input(const std::string& path, const InputLimits& limits = {});

}  // namespace ridgeline::cli
