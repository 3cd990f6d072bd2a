#pragma once

#include <cstdint>
#include <vector>

#include "ridgeline/grid/CostGrid.hpp"

namespace ridgeline::grid {

/**
 * Exact Euclidean distance transform (Felzenszwalb and Huttenlocher, "Distance Transforms of
 * Sampled Functions", Theory of Computing 2012): for every cell, the distance between its centre
 * and the centre of the nearest cell with `is_obstacle[i] != 0` [m]. Obstacle cells
 * give 0; with no obstacle at all every distance is +infinity. O(cells).
 */
std::vector<float> distance_transform(const GridGeometry& geometry, const std::vector<std::uint8_t>& is_obstacle);

//! Distance to the nearest lethal cell of a cost grid (unknown cells count as obstacles when
//! `unknown_is_obstacle`) [m].
std::vector<float> obstacle_distance(const CostGrid& grid, bool unknown_is_obstacle = true);

/**
 * Inflates the lethal cells of a cost grid by `radius_m`: every cell whose centre lies within
 * radius_m of a lethal cell's centre becomes lethal. Unknown cells are left as they are.
 */
CostGrid inflate_lethal(const CostGrid& grid, double radius_m);

}  // namespace ridgeline::grid
