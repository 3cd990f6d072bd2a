#pragma once

#include <Eigen/Core>

namespace ridgeline::grid {

//! Cell index (x = column, y = row); (0, 0) is the cell at the grid's origin corner [cells].
using Index = Eigen::Array2i;
//! Position in the map frame [m].
using Position = Eigen::Vector2d;
//! Size of a grid in cells (x = width, y = height) [cells].
using Size = Eigen::Array2i;

}  // namespace ridgeline::grid
