#pragma once

#include <string>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/grid/Expected.hpp"
#include "ridgeline/grid/Limits.hpp"

namespace ridgeline::terrain {

/**
 * Loads a 2D occupancy map in the ROS map_server convention: a YAML file with `image`,
 * `resolution`, `origin` [x, y, yaw], `negate`, `occupied_thresh`, `free_thresh` and optionally
 * `mode` (trinary, scale or raw), and the PGM or PNG image it names (relative to the YAML file).
 *
 * Occupied cells become CostGrid::kLethal, free cells 0, unknown cells CostGrid::kUnknown; in
 * `scale` mode cells between the thresholds get a cost in (0, 1), and in `raw` mode a pixel value
 * v in [0, 100] gives cost v / 100 (100 is lethal, above 100 unknown). The image's top row is the
 * grid's last row. A rotated origin (yaw != 0) is refused. Images of more than `max_cells` pixels are
 * refused before they are decoded (kLimitExceeded, Error::limit "max_cells"), and so is a YAML file
 * of more than `max_yaml_bytes` (read with that bound, so a FIFO fails too: "max_yaml_bytes").
 */
Expected<grid::CostGrid> load_map_server(const std::string& yaml_path, std::size_t max_cells = kDefaultMaxCells,
                                         std::size_t max_yaml_bytes = kDefaultMaxYamlBytes);

//! How write_map_server() encodes costs (map_server's `mode`).
enum class MapServerMode {
  //! Lethal 0 (black, occupied), every known cost 254 (white, free), unknown 205 (grey).
  kTrinary,
  //! The cost x 100 as the pixel (0-99; lethal 100, unknown 255), as map_server's `raw` mode reads it.
  kRaw,
};

/**
 * Writes a cost grid as map_server writes maps (map_saver): `<yaml_path>` (image, mode,
 * resolution, origin [x, y, 0], negate 0, occupied_thresh 0.65, free_thresh 0.196) and the PGM it
 * names beside it (same name with `.pgm`), the top image row the grid's last (north) row. Both
 * files are written atomically; load_map_server() reads them back to the same lethal, free and
 * unknown cells (raw: costs within 1/100). The CRS is not written (map_server has none).
 */
Status write_map_server(const std::string& yaml_path, const grid::CostGrid& grid,
                        MapServerMode mode = MapServerMode::kTrinary);

/**
 * Loads a Moving AI benchmark map (`type octile`, `height`, `width`, `map` and the rows).
 * `.`, `G` and `S` are free; `@`, `O`, `T` and `W` are lethal; anything else is an error that
 * names its row and column. Resolution 1 m, origin (0, 0). Moving AI's (x, y) counts y from the
 * top: it is grid cell (x, height - 1 - y), see movingai_to_cell(). Maps of more than `max_cells`
 * cells are refused before allocation (kLimitExceeded, Error::limit "max_cells"). The file is
 * read with bounded lines and at most `max_file_bytes` (kLimitExceeded, "max_file_bytes"), so a
 * FIFO or /dev/zero fails too.
 */
Expected<grid::CostGrid> load_movingai_map(const std::string& path, std::size_t max_cells = kDefaultMaxCells,
                                           std::size_t max_file_bytes = kDefaultMaxFileBytes);

//! Converts a Moving AI (x, y) (y from the top row) to a grid cell, and back.
inline grid::Index movingai_to_cell(int x, int y, int height) { return grid::Index(x, height - 1 - y); }
inline grid::Index cell_to_movingai(const grid::Index& c, int height) { return grid::Index(c.x(), height - 1 - c.y()); }

//! One problem of a Moving AI scenario file, in Moving AI coordinates.
struct MovingAiProblem {
  int bucket{0};
  std::string map;
  int map_width{0};
  int map_height{0};
  grid::Index start{0, 0};
  grid::Index goal{0, 0};
  double optimal_length{0.0};
};

//! Loads a Moving AI `.scen` file (`version 1` followed by one problem per line), with lines of
//! at most 4096 characters and at most `max_file_bytes` in all (kLimitExceeded, "max_file_bytes").
Expected<std::vector<MovingAiProblem>> load_movingai_scenario(const std::string& path,
                                                              std::size_t max_file_bytes = kDefaultMaxFileBytes);

//! Loads a 2D planning map by its extension: `.yaml`/`.yml` (map_server) or `.map` (Moving AI).
Expected<grid::CostGrid> load_planning_map(const std::string& path, std::size_t max_cells = kDefaultMaxCells,
                                           std::size_t max_file_bytes = kDefaultMaxFileBytes,
                                           std::size_t max_yaml_bytes = kDefaultMaxYamlBytes);

}  // namespace ridgeline::terrain
