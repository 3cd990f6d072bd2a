#include "cli/Limits.hpp"

#include <CLI/CLI.hpp>
#include <map>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"
#include "ridgeline/pipeline/Scene.hpp"

namespace ridgeline::cli {

void add_limit_options(CLI::App& sub, InputLimits& limits, unsigned which) {
  if ((which & kLimitPoints) != 0) {
    sub.add_option("--max-points", limits.max_points, "Refuse clouds and meshes with more points or vertices")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
  }
  if ((which & kLimitCells) != 0) {
    sub.add_option("--max-cells", limits.max_cells, "Refuse grids, rasters and maps with more cells")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
  }
  if ((which & kLimitImagePixels) != 0) {
    sub.add_option("--max-image-pixels", limits.max_image_pixels, "Refuse images with more pixels")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
  }
  if ((which & kLimitFileSize) != 0) {
    sub.add_option("--max-file-mb", limits.max_file_mb,
                   "Refuse text inputs (XYZ, maps, scenarios) larger than this [MiB]")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
  }
  if ((which & kLimitPathCells) != 0) {
    sub.add_option("--max-path-cells", limits.max_path_cells, "Refuse planned paths longer than this [cells]")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
  }
  if ((which & kLimitImportTime) != 0) {
    sub.add_option("--import-timeout", limits.import_timeout_s,
                   "Give up on a mesh or PLY import (assimp, PCL; run in a child process) after this long [s]")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
  }
  if ((which & kLimitYamlSize) != 0) {
    sub.add_option("--max-yaml-mb", limits.max_yaml_mb,
                   "Refuse YAML settings files (scene, suite, vehicle, map_server YAML) larger than this [MiB]")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive))
        ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20));
  }
  if ((which & kLimitObstacles) != 0) {
    sub.add_option("--max-obstacles", limits.max_obstacles, "Refuse scenes with more moving obstacles")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
    sub.add_option("--max-obstacle-states", limits.max_obstacle_states,
                   "Refuse scenes whose moving obstacles x (max_time_s / dt_s) exceed this (each state is logged)")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
  }
  if ((which & kLimitFrames) != 0) {
    sub.add_option("--max-frames", limits.max_frames, "Refuse to render more frames than this")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
  }
}

std::string option_for_limit(const std::string& limit) {
  static const std::map<std::string, std::string> options{{"max_pixels", "--max-image-pixels"},
                                                          {"max_file_bytes", "--max-file-mb"},
                                                          {"import_timeout_s", "--import-timeout"},
                                                          {"max_yaml_bytes", "--max-yaml-mb"},
                                                          {"max_moving_obstacles", "--max-obstacles"},
                                                          {"max_obstacle_states", "--max-obstacle-states"},
                                                          {"max_points", "--max-points"},
                                                          {"max_cells", "--max-cells"},
                                                          {"max_path_cells", "--max-path-cells"},
                                                          {"max_frames", "--max-frames"}};
  const auto it = options.find(limit);
  return it == options.end() ? std::string() : it->second;
}

pipeline::SceneLimits scene_limits(const InputLimits& limits) {
  pipeline::SceneLimits s;
  s.max_yaml_bytes = limits.max_yaml_bytes();
  s.max_moving_obstacles = limits.max_obstacles;
  s.max_obstacle_states = limits.max_obstacle_states;
  return s;
}

void check_file_size_or_exit(const std::string& path, const InputLimits& limits) {
  check_or_exit(check_file_size(path, limits.max_file_bytes()));
}

void check_path_cells_or_exit(std::size_t cells, const InputLimits& limits, const std::string& what) {
  if (cells > limits.max_path_cells) {
    throw CliError(kExitBadInput, what + ": the path has " + std::to_string(cells) + " cells, over the limit of " +
                                      std::to_string(limits.max_path_cells) + " (raise it with --max-path-cells)");
  }
}

}  // namespace ridgeline::cli
