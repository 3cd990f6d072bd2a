#pragma once

#include <array>
#include <optional>
#include <string>

#include "ridgeline/planning/Simulation.hpp"
#include "ridgeline/terrain/Expected.hpp"

namespace ridgeline::cli {

//! A parsed scene file (see README.md, "Scene files"): what to simulate, with paths made absolute.
struct SceneFile {
  std::string path;                 //!< the scene file itself
  std::string map;                  //!< map_server YAML or Moving AI map
  std::string elevation;            //!< optional ESRI ASCII elevation [m] ("" when absent)
  std::string slope;                //!< optional ESRI ASCII slope [deg] ("" when absent)
  planning::SimulationScene scene;  //!< start, goal, heading, moving obstacles (grid not loaded yet)
  //! The fixed camera of `ridgeline render --camera fixed`, from the scene's `camera:` key.
  struct Camera {
    std::array<double, 3> eye_m{};
    std::array<double, 3> target_m{};
    double fov_deg{45.0};
  };
  std::optional<Camera> camera;
  planning::SimulationParams params;
};

/**
 * Parses a scene YAML file (yaml-cpp). Unknown keys, wrong types and missing required keys are
 * ErrorCode::kParse errors naming the file, the key and its line; paths are taken relative to the
 * scene file's folder. Does not load the map (see load_scene_map).
 */
Expected<SceneFile> read_scene_file(const std::string& path);

//! Loads the scene's map (and terrain layers) into file.scene.grid / file.scene.layers. Throws
//! CliError (bad input) when a file cannot be read or the layers do not match the map.
void load_scene_map(SceneFile& file);

}  // namespace ridgeline::cli
