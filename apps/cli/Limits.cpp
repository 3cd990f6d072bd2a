#include "cli/Limits.hpp"

#include <CLI/CLI.hpp>

#include "cli/Checks.hpp"
#include "cli/Cli.hpp"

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
    sub.add_option("--max-file-mb", limits.max_file_mb, "Refuse text inputs (XYZ, maps, scenarios) larger than this [MiB]")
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
  if ((which & kLimitFrames) != 0) {
    sub.add_option("--max-frames", limits.max_frames, "Refuse to render more frames than this")
        ->capture_default_str()
        ->check(finite_number(NumberRange::kPositive));
  }
}

std::string option_for_limit(const std::string& limit) {
  if (limit == "max_pixels") {
    return "--max-image-pixels";
  }
  if (limit == "max_file_bytes") {
    return "--max-file-mb";
  }
  if (limit == "import_timeout_s") {
    return "--import-timeout";
  }
  if (limit == "max_points" || limit == "max_cells" || limit == "max_path_cells" || limit == "max_frames") {
    std::string option = "--" + limit;
    for (char& c : option) {
      c = c == '_' ? '-' : c;
    }
    return option;
  }
  return {};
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
