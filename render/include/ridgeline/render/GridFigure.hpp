#pragma once

#include <cstdint>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"
#include "ridgeline/render/Canvas.hpp"

namespace ridgeline::render {

//! What a top-down grid figure shows, in grid cells.
struct GridFigureContent {
  //! Linear cell indices to shade as "expanded by the search".
  std::vector<std::uint32_t> expanded;
  //! The raw planned path (drawn red) and the pruned waypoints (drawn yellow).
  std::vector<grid::Index> path;
  std::vector<grid::Index> pruned;
  const grid::Index* start{nullptr};
  const grid::Index* goal{nullptr};
  //! The grid after inflation by the vehicle's radius, if any: cells lethal only there are grey.
  const grid::CostGrid* inflated{nullptr};
};

struct GridFigureStyle {
  //! Pixels per cell; 0 chooses one that makes the longer side about 720 px [px].
  int cell_px{0};
  //! Draw thin grid lines between cells (only when cells are at least 8 px).
  bool grid_lines{true};
};

/**
 * A figure in the style of Chen et al.'s Figure 2: free cells white (cost shaded grey), expanded
 * cells blue, lethal cells black, unknown cells light brown, the path red, the pruned path yellow,
 * the start a red and the goal a blue marker. The grid's last row is the image's top row.
 */
raster::Image draw_grid_figure(const grid::CostGrid& grid, const GridFigureContent& content,
                               const GridFigureStyle& style = {});

}  // namespace ridgeline::render
