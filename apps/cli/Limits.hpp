#pragma once

#include <cstddef>
#include <string>

#include "ridgeline/grid/Limits.hpp"

namespace CLI {
class App;
}

namespace ridgeline::pipeline {
struct SceneLimits;
}

namespace ridgeline::cli {

/**
 * The input limits a command enforces (docs/limits.md). Each has a default and an option;
 * going over one is ErrorCode::kLimitExceeded (exit code 3) with a message that names the file,
 * the limit, the value and the option that raises it.
 */
struct InputLimits {
  std::size_t max_points{kDefaultMaxPoints};             //!< --max-points [points]
  std::size_t max_cells{kDefaultMaxCells};               //!< --max-cells [cells]
  std::size_t max_image_pixels{kDefaultMaxImagePixels};  //!< --max-image-pixels [pixels]
  std::size_t max_file_mb{kDefaultMaxFileBytes >> 20};   //!< --max-file-mb [MiB]
  std::size_t max_path_cells{std::size_t{1} << 24};      //!< --max-path-cells [cells]
  std::size_t max_frames{1000000};                       //!< --max-frames [frames]
  double import_timeout_s{300.0};                        //!< --import-timeout [s]
  std::size_t max_yaml_mb{kDefaultMaxYamlBytes >> 20};   //!< --max-yaml-mb [MiB]
  std::size_t max_obstacles{1000};                       //!< --max-obstacles [moving obstacles]
  std::size_t max_obstacle_states{25000000};             //!< --max-obstacle-states [states]

  std::size_t max_file_bytes() const { return max_file_mb << 20; }
  std::size_t max_yaml_bytes() const { return max_yaml_mb << 20; }
};

//! Which options add_limit_options() adds.
enum LimitOption : unsigned {
  kLimitPoints = 1U << 0,
  kLimitCells = 1U << 1,
  kLimitImagePixels = 1U << 2,
  kLimitFileSize = 1U << 3,
  kLimitPathCells = 1U << 4,
  kLimitFrames = 1U << 5,
  kLimitImportTime = 1U << 6,
  kLimitYamlSize = 1U << 7,   //!< --max-yaml-mb
  kLimitObstacles = 1U << 8,  //!< --max-obstacles and --max-obstacle-states
};

//! Adds the `--max-...` options named by `which` (LimitOption bits) to a subcommand.
void add_limit_options(CLI::App& sub, InputLimits& limits, unsigned which);

//! The command-line option that raises the library limit `limit` (Error::limit), e.g.
//! "max_points" -> "--max-points"; empty for an unknown name.
std::string option_for_limit(const std::string& limit);

//! The scene and suite limits these options set.
pipeline::SceneLimits scene_limits(const InputLimits& limits);

//! Throws CliError (bad input) naming the option --max-file-mb when `path` is larger than allowed.
void check_file_size_or_exit(const std::string& path, const InputLimits& limits);

//! Throws CliError (bad input) naming `what`, the value and --max-path-cells when a path has more
//! cells than allowed.
void check_path_cells_or_exit(std::size_t cells, const InputLimits& limits, const std::string& what);

}  // namespace ridgeline::cli
